//! Character (word) sync for one TMDS lane: finds the bit phase of the 10-bit
//! symbols in the front end's words (XAPP495 `phsaligner`, litevideo `charsync`).
//!
//! The last two raw words form a 20-bit window (older word in bits 0..9); the
//! symbol at phase `p` (1..=10) is window bits `p..p+9`, so every phase ends in the
//! newest word and the latency does not depend on the phase. Each phase has its own
//! run counter of consecutive control tokens; a run of [`SYNC_RUN`] at one phase
//! (re)acquires that phase. DVI sends ≥ 128 blanking tokens a line, HDMI's shortest
//! control period is 8, so `SYNC_RUN` = 8 works for both (and for the 8-pixel
//! blanking of the tiny test mode). Back-to-back tokens never match at a wrong phase
//! (`reference::dvi_rx` unit test), so a clean stream never moves the phase.
//!
//! Sync is lost on a second invalid word (`reference::dvi_rx::symbol_valid`)
//! between two blanking runs at the locked phase, or when no such run came for
//! [`WATCHDOG`] clocks (the input stopped). `relock` pulses when the phase is
//! (re)acquired, so channel sync measures the skew again.

use super::symbol_check::SymbolCheck;
use super::token_window::TokenWindow;
use crate::reference::tmds::CTRL_TOKENS;
use rust_hdl::prelude::*;

/// Consecutive control tokens at one phase that lock it.
pub const SYNC_RUN: usize = 8;
/// Clocks without a blanking run at the locked phase before sync is dropped
/// (longer than any line up to 1080p's 2200 clocks).
pub const WATCHDOG: usize = 4095;

#[derive(LogicBlock)]
pub struct CharSync {
    pub clock: Signal<In, Clock>,
    pub reset: Signal<In, Bit>,
    pub raw: Signal<In, Bits<10>>,
    /// The symbol at the locked phase (ends in the raw word of two clocks ago).
    pub sym: Signal<Out, Bits<10>>,
    /// `sym` is one of the four control tokens.
    pub ctl: Signal<Out, Bit>,
    pub synced: Signal<Out, Bit>,
    /// One-clock pulse: a phase was (re)acquired.
    pub relock: Signal<Out, Bit>,
    /// `sym` is not a symbol a DVI encoder emits (only while synced).
    pub err: Signal<Out, Bit>,
    prev: DFF<Bits<10>>,
    tw: TokenWindow,
    w1: DFF<Bits<20>>,
    hits1: DFF<Bits<10>>,
    run: Vec<DFF<Bits<3>>>,
    good: Vec<Signal<Local, Bit>>,
    any_good: Signal<Local, Bit>,
    good_here: Signal<Local, Bit>,
    cand: Signal<Local, Bits<5>>,
    ph: DFF<Bits<5>>,
    sync_r: DFF<Bit>,
    errs: DFF<Bit>,
    wd: DFF<Bits<12>>,
    sym_r: DFF<Bits<10>>,
    relock_r: DFF<Bit>,
    valid: SymbolCheck,
    bad: Signal<Local, Bit>,
    offs: Vec<Constant<Bits<5>>>,
    k_run_max: Constant<Bits<3>>,
    k_run1: Constant<Bits<3>>,
    k_run0: Constant<Bits<3>>,
    k_wd0: Constant<Bits<12>>,
    k_wd_max: Constant<Bits<12>>,
    k_wd1: Constant<Bits<12>>,
    k_ph1: Constant<Bits<5>>,
    tok: Vec<Constant<Bits<10>>>,
}

impl Default for CharSync {
    fn default() -> Self {
        Self {
            clock: Default::default(),
            reset: Default::default(),
            raw: Default::default(),
            sym: Default::default(),
            ctl: Default::default(),
            synced: Default::default(),
            relock: Default::default(),
            err: Default::default(),
            prev: Default::default(),
            tw: Default::default(),
            w1: Default::default(),
            hits1: Default::default(),
            run: (0..10).map(|_| DFF::default()).collect(),
            good: (0..10).map(|_| Default::default()).collect(),
            any_good: Default::default(),
            good_here: Default::default(),
            cand: Default::default(),
            ph: Default::default(),
            sync_r: Default::default(),
            errs: Default::default(),
            wd: Default::default(),
            sym_r: Default::default(),
            relock_r: Default::default(),
            valid: Default::default(),
            bad: Default::default(),
            offs: (1..=10u64).map(|p| Constant::new(p.into())).collect(),
            k_run_max: Constant::new(((SYNC_RUN - 1) as u64).into()),
            k_run1: Constant::new(1u64.into()),
            k_run0: Constant::new(0u64.into()),
            k_wd0: Constant::new(0u64.into()),
            k_wd_max: Constant::new((WATCHDOG as u64).into()),
            k_wd1: Constant::new(1u64.into()),
            k_ph1: Constant::new(1u64.into()),
            tok: CTRL_TOKENS
                .iter()
                .map(|&t| Constant::new((t as u64).into()))
                .collect(),
        }
    }
}

impl Logic for CharSync {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, clock, prev, w1, hits1, ph, sync_r, errs, wd, sym_r, relock_r);
        for j in 0..10 {
            self.run[j].clock.next = self.clock.val();
            self.run[j].d.next = self.run[j].q.val();
        }
        // ---- stage 1: window and per-phase token hits ----
        self.prev.d.next = self.raw.val();
        self.tw.lo.next = self.prev.q.val();
        self.tw.hi.next = self.raw.val();
        self.w1.d.next = self.tw.win.val();
        self.hits1.d.next = self.tw.hits.val();
        // ---- stage 2: runs, phase choice, the aligned symbol ----
        self.any_good.next = false;
        for j in 0..10 {
            self.good[j].next =
                self.hits1.q.val().get_bit(j) & (self.run[j].q.val() == self.k_run_max.val());
            self.any_good.next = self.any_good.val() | self.good[j].val();
            if !self.hits1.q.val().get_bit(j) {
                self.run[j].d.next = self.k_run0.val();
            } else if self.run[j].q.val() != self.k_run_max.val() {
                self.run[j].d.next = self.run[j].q.val() + self.k_run1.val();
            }
        }
        self.cand.next = self.ph.q.val();
        self.good_here.next = false;
        for j in 0..10 {
            if self.good[9 - j].val() {
                self.cand.next = self.offs[9 - j].val();
            }
            if self.good[j].val() & (self.ph.q.val() == self.offs[j].val()) {
                self.good_here.next = true;
            }
        }
        self.sym_r.d.next = self.w1.q.val().get_bits::<10>(self.ph.q.val().index());
        self.valid.sym.next = self.sym_r.q.val();
        // the symbol of the clock the phase changed was taken at the old phase
        self.bad.next = self.sync_r.q.val() & !self.relock_r.q.val() & !self.valid.ok.val();
        self.relock_r.d.next = false;
        if self.sync_r.q.val() {
            self.wd.d.next = self.wd.q.val() + self.k_wd1.val();
        }
        if self.any_good.val() & (!self.sync_r.q.val() | !self.good_here.val()) {
            self.ph.d.next = self.cand.val();
            self.sync_r.d.next = true;
            self.errs.d.next = false;
            self.wd.d.next = self.k_wd0.val();
            self.relock_r.d.next = true;
        } else if self.good_here.val() {
            self.errs.d.next = false;
            self.wd.d.next = self.k_wd0.val();
        } else if self.sync_r.q.val() {
            if self.bad.val() {
                self.errs.d.next = true;
                if self.errs.q.val() {
                    self.sync_r.d.next = false;
                }
            }
            if self.wd.q.val() == self.k_wd_max.val() {
                self.sync_r.d.next = false;
            }
        }
        if self.reset.val() {
            self.sync_r.d.next = false;
            self.errs.d.next = false;
            self.wd.d.next = self.k_wd0.val();
            self.relock_r.d.next = false;
            self.ph.d.next = self.k_ph1.val();
            for j in 0..10 {
                self.run[j].d.next = self.k_run0.val();
            }
        }
        self.sym.next = self.sym_r.q.val();
        self.ctl.next = (self.sym_r.q.val() == self.tok[0].val())
            | (self.sym_r.q.val() == self.tok[1].val())
            | (self.sym_r.q.val() == self.tok[2].val())
            | (self.sym_r.q.val() == self.tok[3].val());
        self.synced.next = self.sync_r.q.val();
        self.relock.next = self.relock_r.q.val();
        self.err.next = self.bad.val();
    }
}
