//! Horizontal FIR: shift and integrate along each line (paper §3.1.1).
//!
//! One product per input pixel is read from the LUT ROM and shifted into a line
//! of registers. Each of the `m` taps is a hold register that loads from a fixed
//! delay-line position at its phase event (the paper's per-phase switch) and
//! holds between events — the nearest-neighbour upsampling by `m` — so there is
//! no wide multiplexer: see [`super::plan`] for the schedule and its proof.
//! The `m` held products are summed by a pipelined adder tree and rounded.
//!
//! Blocks: [`HCtl`] (counters, shared by the channels), [`HTap`] (one tap's
//! constants and load condition), [`HChan`] (one colour channel's datapath).

use super::adder_tree::AdderTree;
pub use super::adder_tree::TREE;
use super::lut_rom::{lut_rom, WORD};
use super::plan::HPlan;
use crate::reference::Model;
use rust_hdl::prelude::*;

/// Cycles from a step to its product's stage output: hold, 4 tree levels, round.
pub const H_PIPE: usize = 6;

/// One tap's constants for every generated shift, and its load condition.
#[derive(LogicBlock)]
pub struct HTap {
    pub sel: Signal<In, Bits<4>>,
    pub u: Signal<In, Bits<5>>,
    pub s: Signal<In, Bits<12>>,
    pub pos_event: Signal<Out, Bits<12>>,
    pub pos_start: Signal<Out, Bits<12>>,
    pub load_event: Signal<Out, Bit>,
    c_pos_event: Vec<Constant<Bits<12>>>,
    c_pos_start: Vec<Constant<Bits<12>>>,
    c_phase: Vec<Constant<Bits<5>>>,
    c_lo: Vec<Constant<Bits<12>>>,
    c_hi: Vec<Constant<Bits<12>>>,
    c_sidx: Vec<Constant<Bits<4>>>,
    _nshift: usize,
}

impl HTap {
    pub fn new(plan: &HPlan, tap: usize) -> Self {
        let n = plan.shifts.len();
        let k12 = |v: usize| Constant::new(Bits::<12>::from(v as u64));
        HTap {
            sel: Default::default(),
            u: Default::default(),
            s: Default::default(),
            pos_event: Default::default(),
            pos_start: Default::default(),
            load_event: Default::default(),
            c_pos_event: (0..n).map(|q| k12(plan.pos_event[q][tap])).collect(),
            c_pos_start: (0..n).map(|q| k12(plan.pos_start[q][tap])).collect(),
            c_phase: (0..n)
                .map(|q| Constant::new((plan.taps[q][tap].phase as u64).into()))
                .collect(),
            c_lo: (0..n).map(|q| k12(plan.taps[q][tap].lo)).collect(),
            c_hi: (0..n).map(|q| k12(plan.taps[q][tap].hi)).collect(),
            c_sidx: (0..n).map(|q| Constant::new((q as u64).into())).collect(),
            _nshift: n,
        }
    }
}

impl Logic for HTap {
    #[hdl_gen]
    fn update(&mut self) {
        self.pos_event.next = self.c_pos_event[0].val();
        self.pos_start.next = self.c_pos_start[0].val();
        self.load_event.next = false;
        for q in 0..self._nshift {
            if self.sel.val() == self.c_sidx[q].val() {
                self.pos_event.next = self.c_pos_event[q].val();
                self.pos_start.next = self.c_pos_start[q].val();
                self.load_event.next = (self.u.val() == self.c_phase[q].val())
                    & (self.s.val() >= self.c_lo[q].val())
                    & (self.s.val() <= self.c_hi[q].val());
            }
        }
    }
}

/// Counters of the horizontal stage, shared by every channel.
#[derive(LogicBlock)]
pub struct HCtl {
    pub clock: Signal<In, Clock>,
    pub reset: Signal<In, Bit>,
    pub in_valid: Signal<In, Bit>,
    pub in_sof: Signal<In, Bit>,
    pub shift_sel: Signal<In, Bits<4>>,
    /// The delay line shifts (input pixel or line flush).
    pub step: Signal<Out, Bit>,
    /// This step produces output column 0 (line-start loads).
    pub first: Signal<Out, Bit>,
    pub u: Signal<Out, Bits<5>>,
    pub s: Signal<Out, Bits<12>>,
    pub sel: Signal<Out, Bits<4>>,
    /// The stage output of the channels is valid / is pixel (0, 0).
    pub out_valid: Signal<Out, Bit>,
    pub out_sof: Signal<Out, Bit>,
    armed: DFF<Bit>,
    active: DFF<Bit>,
    first_line: DFF<Bit>,
    t: DFF<Bits<12>>,
    ru: DFF<Bits<5>>,
    rs: DFF<Bits<12>>,
    rsel: DFF<Bits<4>>,
    vpipe: Vec<DFF<Bit>>,
    spipe: Vec<DFF<Bit>>,
    in_step: Signal<Local, Bit>,
    c_w: Constant<Bits<12>>,
    c_dh: Constant<Bits<12>>,
    c_last: Constant<Bits<12>>,
    c_m1: Constant<Bits<5>>,
    c_zero5: Constant<Bits<5>>,
    c_one5: Constant<Bits<5>>,
    c_zero12: Constant<Bits<12>>,
    c_one12: Constant<Bits<12>>,
    _pipe: usize,
}

impl HCtl {
    /// `pipe`: cycles from a step to the channels' output ([`H_PIPE`] for nearest).
    pub fn new(plan: &HPlan, pipe: usize) -> Self {
        let w = plan.m * plan.lenses;
        HCtl {
            clock: Default::default(),
            reset: Default::default(),
            in_valid: Default::default(),
            in_sof: Default::default(),
            shift_sel: Default::default(),
            step: Default::default(),
            first: Default::default(),
            u: Default::default(),
            s: Default::default(),
            sel: Default::default(),
            out_valid: Default::default(),
            out_sof: Default::default(),
            armed: Default::default(),
            active: Default::default(),
            first_line: Default::default(),
            t: Default::default(),
            ru: Default::default(),
            rs: Default::default(),
            rsel: Default::default(),
            vpipe: (0..pipe).map(|_| Default::default()).collect(),
            spipe: (0..pipe).map(|_| Default::default()).collect(),
            in_step: Default::default(),
            c_w: Constant::new((w as u64).into()),
            c_dh: Constant::new((plan.dh as u64).into()),
            c_last: Constant::new(((w + plan.dh - 1) as u64).into()),
            c_m1: Constant::new(((plan.m - 1) as u64).into()),
            c_zero5: Constant::new(0.into()),
            c_one5: Constant::new(1.into()),
            c_zero12: Constant::new(0.into()),
            c_one12: Constant::new(1.into()),
            _pipe: pipe,
        }
    }
}

impl Logic for HCtl {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, clock, armed, active, first_line, t, ru, rs, rsel);
        for i in 0..self._pipe {
            self.vpipe[i].clock.next = self.clock.val();
            self.spipe[i].clock.next = self.clock.val();
            self.vpipe[i].d.next = false;
            self.spipe[i].d.next = false;
        }
        // Pixels of a line drive the steps; after the last one the line flushes.
        self.in_step.next = self.in_valid.val() & (self.armed.q.val() | self.in_sof.val());
        self.step.next =
            self.in_step.val() | (self.active.q.val() & (self.t.q.val() >= self.c_w.val()));
        self.first.next = self.step.val() & (self.t.q.val() == self.c_dh.val());
        self.u.next = self.ru.q.val();
        self.s.next = self.rs.q.val();
        self.sel.next = self.rsel.q.val();
        if self.in_valid.val() & self.in_sof.val() {
            self.armed.d.next = true;
            self.first_line.d.next = true;
            self.rsel.d.next = self.shift_sel.val();
        }
        if self.step.val() {
            self.active.d.next = true;
            self.t.d.next = self.t.q.val() + self.c_one12.val();
            if self.t.q.val() >= self.c_dh.val() {
                self.vpipe[0].d.next = true;
                self.spipe[0].d.next =
                    self.first_line.q.val() & (self.t.q.val() == self.c_dh.val());
                if self.ru.q.val() == self.c_m1.val() {
                    self.ru.d.next = self.c_zero5.val();
                    self.rs.d.next = self.rs.q.val() + self.c_one12.val();
                } else {
                    self.ru.d.next = self.ru.q.val() + self.c_one5.val();
                }
            }
            if self.t.q.val() == self.c_last.val() {
                self.active.d.next = false;
                self.first_line.d.next = false;
                self.t.d.next = self.c_zero12.val();
                self.ru.d.next = self.c_zero5.val();
                self.rs.d.next = self.c_zero12.val();
            }
        }
        for i in 1..self._pipe {
            self.vpipe[i].d.next = self.vpipe[i - 1].q.val();
            self.spipe[i].d.next = self.spipe[i - 1].q.val();
        }
        // The last stage of the pipe (the loop leaves its last assignment).
        for i in 0..self._pipe {
            self.out_valid.next = self.vpipe[i].q.val();
            self.out_sof.next = self.spipe[i].q.val();
        }
        if self.reset.val() {
            self.armed.d.next = false;
            self.active.d.next = false;
            self.first_line.d.next = false;
            self.t.d.next = self.c_zero12.val();
            self.ru.d.next = self.c_zero5.val();
            self.rs.d.next = self.c_zero12.val();
            for i in 0..self._pipe {
                self.vpipe[i].d.next = false;
                self.spipe[i].d.next = false;
            }
        }
    }
}

/// One channel of the horizontal stage: ROM, delay line, hold taps, adder tree.
#[derive(LogicBlock)]
pub struct HChan {
    pub clock: Signal<In, Clock>,
    pub step: Signal<In, Bit>,
    pub first: Signal<In, Bit>,
    pub sel: Signal<In, Bits<4>>,
    pub u: Signal<In, Bits<5>>,
    pub s: Signal<In, Bits<12>>,
    pub data_in: Signal<In, Bits<8>>,
    /// Stage output: 8 bits for `lut`, the exact 12-bit sum for `exact`.
    pub data_out: Signal<Out, Bits<WORD>>,
    rom: ROM<Bits<WORD>, 8>,
    taps: Vec<HTap>,
    line: Vec<DFF<Bits<WORD>>>,
    hold: Vec<DFF<Bits<WORD>>>,
    tree: AdderTree,
    rounded: Signal<Local, Bits<WORD>>,
    out: DFF<Bits<WORD>>,
    c_round: Constant<Bits<WORD>>,
    c_fbits: Constant<Bits<WORD>>,
    c_saturate: Constant<Bit>,
    c_255: Constant<Bits<WORD>>,
    /// `c_idx[j] = j`: delay-line positions as width-exact constants.
    c_idx: Vec<Constant<Bits<12>>>,
    _m: usize,
    _depth: usize,
}

/// `(rounding constant, shift, saturate)` of a stage's output under `model`.
pub fn stage_rounding(model: Model) -> (u64, u64, bool) {
    match model {
        Model::Lut { frac_bits: 0 } => (0, 0, true),
        Model::Lut { frac_bits } => (1 << (frac_bits - 1), frac_bits as u64, true),
        _ => (0, 0, false),
    }
}

impl HChan {
    pub fn new(plan: &HPlan, model: Model) -> Self {
        let (round, fbits, sat) = stage_rounding(model);
        let regs = |n: usize| (0..n).map(|_| DFF::default()).collect::<Vec<_>>();
        HChan {
            clock: Default::default(),
            step: Default::default(),
            first: Default::default(),
            sel: Default::default(),
            u: Default::default(),
            s: Default::default(),
            data_in: Default::default(),
            data_out: Default::default(),
            rom: lut_rom(plan.m, model),
            taps: (0..plan.m).map(|i| HTap::new(plan, i)).collect(),
            line: regs(plan.depth),
            hold: regs(TREE),
            tree: AdderTree::default(),
            rounded: Default::default(),
            out: Default::default(),
            c_round: Constant::new(round.into()),
            c_fbits: Constant::new(fbits.into()),
            c_saturate: Constant::new(sat),
            c_255: Constant::new(255.into()),
            c_idx: (0..plan.depth)
                .map(|j| Constant::new((j as u64).into()))
                .collect(),
            _m: plan.m,
            _depth: plan.depth,
        }
    }
}

impl Logic for HChan {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, clock, out);
        self.rom.address.next = self.data_in.val();
        for i in 0..self._m {
            self.taps[i].sel.next = self.sel.val();
            self.taps[i].u.next = self.u.val();
            self.taps[i].s.next = self.s.val();
        }
        for j in 0..self._depth {
            self.line[j].clock.next = self.clock.val();
            self.line[j].d.next = self.line[j].q.val();
        }
        for i in 0..TREE {
            self.hold[i].clock.next = self.clock.val();
            self.hold[i].d.next = self.hold[i].q.val();
        }
        if self.step.val() {
            self.line[0].d.next = self.rom.data.val();
            for j in 1..self._depth {
                self.line[j].d.next = self.line[j - 1].q.val();
            }
            for i in 0..self._m {
                for j in 0..self._depth {
                    if self.taps[i].load_event.val()
                        & (self.taps[i].pos_event.val() == self.c_idx[j].val())
                    {
                        self.hold[i].d.next = self.line[j].q.val();
                    }
                    if self.first.val() & (self.taps[i].pos_start.val() == self.c_idx[j].val()) {
                        self.hold[i].d.next = self.line[j].q.val();
                    }
                }
            }
        }
        // Pipelined adder tree over the (zero-padded) 16 holds.
        self.tree.clock.next = self.clock.val();
        for i in 0..TREE {
            self.tree.x[i].next = self.hold[i].q.val();
        }
        // LUT stage: min(255, (Σ + 2^(F−1)) >> F); exact: the sum itself.
        self.rounded.next = (self.tree.sum.val() + self.c_round.val()) >> self.c_fbits.val();
        self.out.d.next = self.rounded.val();
        if self.c_saturate.val() & (self.rounded.val() > self.c_255.val()) {
            self.out.d.next = self.c_255.val();
        }
        self.data_out.next = self.out.q.val();
    }
}
