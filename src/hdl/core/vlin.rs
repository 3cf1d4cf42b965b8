//! Vertical FIR with linear interpolation (SPEC §9), one colour channel.
//!
//! View `g`'s two sub-taps read lens `j` and lens `j + 1` of the same view,
//! i.e. two adjacent slots of one row bank, in the same cycle. A block RAM has
//! one read port left beside the write port, so instead of duplicating every
//! bank, each bank is split by slot parity: even slots in one half, odd slots
//! in the other (the plan makes the slot count even). Adjacent slots are always
//! in different halves, and when both sub-taps are clamped to the same edge lens
//! they read the same word; so each half serves one read per cycle and the
//! storage is the same as nearest's (plus at most one row per bank).
//!
//! The weights depend on the output row's phase only, so they are fixed for a
//! whole row: each sub-tap's product is `L_ρ[x]` from one ROM of the `np`
//! tables addressed by `{ρ, x}` (`lut`), or `(2ρ + e)·x` through a multiplier
//! (`exact`). Blocks: [`VLinTap`] (one view: bank halves, row trackers, the
//! pair of products); the channel (the views, the tree, the rounding) is
//! `vlin_chan.rs`.

use super::hlin::weight_table;
use super::lut_rom::WORD;
use super::plan::{weight_parity, VPlan};
use super::row_ram::RowRam;
use super::vfir::k16w;
use crate::hdl::video::resize::{Mul16, Resize};
use crate::reference::Model;
use rust_hdl::prelude::*;

/// Cycles from a step to the stage output: RAM read, pair of products, 4 tree
/// levels, 2 rounding (the same as nearest's).
pub const V_PIPE_LIN: usize = 8;

/// Bits of a stored row word: the 8-bit `lut` stage output, or the exact
/// horizontal sum `Σ w·x ≤ 510·m²`.
pub fn lin_word_bits(m: usize, model: Model) -> usize {
    match model {
        Model::Exact => (u64::BITS - (510 * (m * m) as u64).leading_zeros()) as usize,
        _ => 8,
    }
}

/// The `{ρ, x}`-addressed ROM of every weight table of `m`.
fn weight_rom(m: usize, model: Model) -> ROM<Bits<WORD>, 12> {
    let e = weight_parity(m);
    let mut map = std::collections::BTreeMap::new();
    for r in 0..=m - e {
        let t = weight_table(m, 2 * r + e, model);
        for (x, &val) in t.iter().enumerate() {
            map.insert(
                Bits::<12>::from(((r << 8) | x) as u64),
                Bits::<WORD>::from(val as u64),
            );
        }
    }
    ROM::new(map)
}

/// One view's bank (two halves), its write tracker, the read trackers of its
/// two sub-taps and their products.
#[derive(LogicBlock)]
pub struct VLinTap {
    pub clock: Signal<In, Clock>,
    pub step: Signal<In, Bit>,
    pub we: Signal<In, Bit>,
    pub kcol: Signal<In, Bits<16>>,
    pub wkcol: Signal<In, Bits<16>>,
    pub vrow: Signal<In, Bits<5>>,
    pub row_done: Signal<In, Bit>,
    pub advance: Signal<In, Bit>,
    pub nphase: Signal<In, Bits<5>>,
    pub nlens: Signal<In, Bits<12>>,
    pub phase: Signal<In, Bits<5>>,
    pub frame_start: Signal<In, Bit>,
    pub rinit: Signal<In, Bit>,
    pub frame_reset: Signal<In, Bit>,
    pub sel: Signal<In, Bits<4>>,
    pub sel_in: Signal<In, Bits<4>>,
    pub data_in: Signal<In, Bits<WORD>>,
    /// `L_{2m−w}[x0] + L_w[x1]` of the column read two cycles before (the
    /// products are formed combinationally from the RAM word and summed).
    pub sum: Signal<Out, Bits<WORD>>,
    wen: Signal<Local, Bit>,
    wpar: DFF<Bit>,
    whb: DFF<Bits<16>>,
    rpar0: DFF<Bit>,
    rhb0: DFF<Bits<16>>,
    rpar1: DFF<Bit>,
    rhb1: DFF<Bits<16>>,
    /// The next read frame's first read slots (see `vfir::VTap`).
    fhb: DFF<Bits<16>>,
    bq0: DFF<Bits<16>>,
    bt0: DFF<Bits<16>>,
    np0: DFF<Bit>,
    s10: DFF<Bits<16>>,
    d10: DFF<Bits<16>>,
    ge0: DFF<Bit>,
    nb0: Signal<Local, Bits<16>>,
    bq1: DFF<Bits<16>>,
    bt1: DFF<Bits<16>>,
    np1: DFF<Bit>,
    s11: DFF<Bits<16>>,
    d11: DFF<Bits<16>>,
    ge1: DFF<Bit>,
    nb1: Signal<Local, Bits<16>>,
    ev0: Signal<Local, Bit>,
    ev1: Signal<Local, Bit>,
    rb_e: Signal<Local, Bits<16>>,
    rb_o: Signal<Local, Bits<16>>,
    bank_e: RowRam,
    bank_o: RowRam,
    wreg: DFF<Bits<WORD>>,
    byp_e: DFF<Bit>,
    byp_o: DFF<Bit>,
    dpar0: DFF<Bit>,
    dpar1: DFF<Bit>,
    rw: Signal<Local, Bits<5>>,
    rho1: Signal<Local, Bits<5>>,
    rho0: Signal<Local, Bits<5>>,
    drho0: DFF<Bits<5>>,
    drho1: DFF<Bits<5>>,
    word_e: Signal<Local, Bits<WORD>>,
    word_o: Signal<Local, Bits<WORD>>,
    x0: Signal<Local, Bits<WORD>>,
    x1: Signal<Local, Bits<WORD>>,
    a0: Resize<5, 12>,
    a1: Resize<5, 12>,
    xa0: Resize<8, 12>,
    xa1: Resize<8, 12>,
    rom0: ROM<Bits<WORD>, 12>,
    rom1: ROM<Bits<WORD>, 12>,
    w0: Resize<5, 16>,
    w1: Resize<5, 16>,
    mul0: Mul16,
    mul1: Mul16,
    p0: Resize<32, WORD>,
    p1: Resize<32, WORD>,
    rsum: DFF<Bits<WORD>>,
    c_view: Constant<Bits<5>>,
    c_w: Constant<Bits<16>>,
    c_wrap: Constant<Bits<16>>,
    c_m: Constant<Bits<5>>,
    c_me: Constant<Bits<5>>,
    c_e16: Constant<Bits<16>>,
    c_one16: Constant<Bits<16>>,
    c_8: Constant<Bits<4>>,
    c_zero5: Constant<Bits<5>>,
    c_zero16: Constant<Bits<16>>,
    c_exact: Constant<Bit>,
    c_sidx: Vec<Constant<Bits<4>>>,
    c_roff: Vec<Constant<Bits<5>>>,
    c_ph0: Vec<Constant<Bits<5>>>,
    c_lo0: Vec<Constant<Bits<12>>>,
    c_hi0: Vec<Constant<Bits<12>>>,
    c_par0: Vec<Constant<Bit>>,
    c_hbe0: Vec<Constant<Bits<16>>>,
    c_hbo0: Vec<Constant<Bits<16>>>,
    c_the0: Vec<Constant<Bits<16>>>,
    c_tho0: Vec<Constant<Bits<16>>>,
    c_ph1: Vec<Constant<Bits<5>>>,
    c_lo1: Vec<Constant<Bits<12>>>,
    c_hi1: Vec<Constant<Bits<12>>>,
    c_par1: Vec<Constant<Bit>>,
    c_hbe1: Vec<Constant<Bits<16>>>,
    c_hbo1: Vec<Constant<Bits<16>>>,
    c_the1: Vec<Constant<Bits<16>>>,
    c_tho1: Vec<Constant<Bits<16>>>,
    c_hw: Constant<Bits<16>>,
    _nshift: usize,
}

impl VLinTap {
    pub fn new(plan: &VPlan, g: usize, model: Model) -> Self {
        let m = plan.m;
        let n = plan.shifts.len();
        let w = plan.width;
        let half = plan.slots[g] / 2;
        let bits = lin_word_bits(m, model);
        let e = weight_parity(m);
        let k5 = |v: usize| Constant::new(Bits::<5>::from(v as u64));
        let k12 = |v: usize| Constant::new(Bits::<12>::from(v as u64));
        let k16 = |v: usize| Constant::new(Bits::<16>::from(v as u64));
        let tp = |q: usize, b: usize| &plan.taps[q][g + b * m];
        let s0 = |q: usize, b: usize| plan.slot0(q, g + b * m);
        // Half-bank offset of slot `fb + s0` from the frame base `fb`'s half
        // row: one more row when `s0` is odd and `fb` is an odd slot.
        let hw = half * w;
        let hb = |q: usize, b: usize, odd_fb: bool| {
            let s = s0(q, b);
            (s / 2 + usize::from(odd_fb && s % 2 == 1)) % half * w
        };
        VLinTap {
            clock: Default::default(),
            step: Default::default(),
            we: Default::default(),
            kcol: Default::default(),
            wkcol: Default::default(),
            vrow: Default::default(),
            row_done: Default::default(),
            advance: Default::default(),
            nphase: Default::default(),
            nlens: Default::default(),
            phase: Default::default(),
            frame_start: Default::default(),
            rinit: Default::default(),
            frame_reset: Default::default(),
            sel: Default::default(),
            sel_in: Default::default(),
            data_in: Default::default(),
            sum: Default::default(),
            wen: Default::default(),
            wpar: Default::default(),
            whb: Default::default(),
            rpar0: Default::default(),
            rhb0: Default::default(),
            rpar1: Default::default(),
            rhb1: Default::default(),
            fhb: Default::default(),
            bq0: Default::default(),
            bt0: Default::default(),
            np0: Default::default(),
            s10: Default::default(),
            d10: Default::default(),
            ge0: Default::default(),
            nb0: Default::default(),
            bq1: Default::default(),
            bt1: Default::default(),
            np1: Default::default(),
            s11: Default::default(),
            d11: Default::default(),
            ge1: Default::default(),
            nb1: Default::default(),
            ev0: Default::default(),
            ev1: Default::default(),
            rb_e: Default::default(),
            rb_o: Default::default(),
            bank_e: RowRam::new(half * w, bits),
            bank_o: RowRam::new(half * w, bits),
            wreg: Default::default(),
            byp_e: Default::default(),
            byp_o: Default::default(),
            dpar0: Default::default(),
            dpar1: Default::default(),
            rw: Default::default(),
            rho1: Default::default(),
            rho0: Default::default(),
            drho0: Default::default(),
            drho1: Default::default(),
            word_e: Default::default(),
            word_o: Default::default(),
            x0: Default::default(),
            x1: Default::default(),
            a0: Default::default(),
            a1: Default::default(),
            xa0: Default::default(),
            xa1: Default::default(),
            rom0: weight_rom(m, model),
            rom1: weight_rom(m, model),
            w0: Default::default(),
            w1: Default::default(),
            mul0: Default::default(),
            mul1: Default::default(),
            p0: Default::default(),
            p1: Default::default(),
            rsum: Default::default(),
            c_view: k5(m - 1 - g),
            c_w: k16(w),
            c_wrap: k16((half - 1) * w),
            c_m: k5(m),
            c_me: k5(m - e),
            c_e16: k16(e),
            c_one16: k16(1),
            c_8: Constant::new(8.into()),
            c_zero5: k5(0),
            c_zero16: k16(0),
            c_exact: Constant::new(matches!(model, Model::Exact)),
            c_sidx: (0..n).map(|q| Constant::new((q as u64).into())).collect(),
            c_roff: (0..n)
                .map(|q| {
                    k5((g as i64 * plan.shifts[q] - (m / 2) as i64).rem_euclid(m as i64) as usize)
                })
                .collect(),
            c_ph0: (0..n).map(|q| k5(tp(q, 0).phase)).collect(),
            c_lo0: (0..n).map(|q| k12(tp(q, 0).lo)).collect(),
            c_hi0: (0..n).map(|q| k12(tp(q, 0).hi)).collect(),
            c_par0: (0..n).map(|q| Constant::new(s0(q, 0) % 2 == 1)).collect(),
            c_hbe0: (0..n).map(|q| k16w(hb(q, 0, false))).collect(),
            c_hbo0: (0..n).map(|q| k16w(hb(q, 0, true))).collect(),
            c_the0: (0..n).map(|q| k16w(hw - hb(q, 0, false) - 1)).collect(),
            c_tho0: (0..n).map(|q| k16w(hw - hb(q, 0, true) - 1)).collect(),
            c_ph1: (0..n).map(|q| k5(tp(q, 1).phase)).collect(),
            c_lo1: (0..n).map(|q| k12(tp(q, 1).lo)).collect(),
            c_hi1: (0..n).map(|q| k12(tp(q, 1).hi)).collect(),
            c_par1: (0..n).map(|q| Constant::new(s0(q, 1) % 2 == 1)).collect(),
            c_hbe1: (0..n).map(|q| k16w(hb(q, 1, false))).collect(),
            c_hbo1: (0..n).map(|q| k16w(hb(q, 1, true))).collect(),
            c_the1: (0..n).map(|q| k16w(hw - hb(q, 1, false) - 1)).collect(),
            c_tho1: (0..n).map(|q| k16w(hw - hb(q, 1, true) - 1)).collect(),
            c_hw: k16w(hw),
            _nshift: n,
        }
    }
}

impl Logic for VLinTap {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(
            self, clock, wpar, whb, rpar0, rhb0, rpar1, rhb1, fhb, bq0, bt0, np0, s10, d10, ge0,
            bq1, bt1, np1, s11, d11, ge1, wreg, byp_e, byp_o, dpar0, dpar1, drho0, drho1, rsum
        );
        self.bank_e.clock.next = self.clock.val();
        self.bank_o.clock.next = self.clock.val();
        // Write side: the view's rows go to alternate halves, in lens order.
        self.wen.next = self.we.val() & (self.vrow.val() == self.c_view.val());
        if self.wen.val() & self.row_done.val() {
            if self.wpar.q.val() {
                self.wpar.d.next = false;
                if self.whb.q.val() == self.c_wrap.val() {
                    self.whb.d.next = self.c_zero16.val();
                } else {
                    self.whb.d.next = self.whb.q.val() + self.c_w.val();
                }
            } else {
                self.wpar.d.next = true;
            }
        }
        if self.frame_reset.val() {
            self.wpar.d.next = false;
            self.whb.d.next = self.c_zero16.val();
        }
        // Read side: each sub-tap advances one slot at its phase events.
        self.ev0.next = false;
        self.ev1.next = false;
        for q in 0..self._nshift {
            if (self.sel.val() == self.c_sidx[q].val())
                & self.advance.val()
                & (self.nphase.val() == self.c_ph0[q].val())
                & (self.nlens.val() >= self.c_lo0[q].val())
                & (self.nlens.val() <= self.c_hi0[q].val())
            {
                self.ev0.next = true;
            }
            if (self.sel.val() == self.c_sidx[q].val())
                & self.advance.val()
                & (self.nphase.val() == self.c_ph1[q].val())
                & (self.nlens.val() >= self.c_lo1[q].val())
                & (self.nlens.val() <= self.c_hi1[q].val())
            {
                self.ev1.next = true;
            }
        }
        if self.ev0.val() {
            if self.rpar0.q.val() {
                self.rpar0.d.next = false;
                if self.rhb0.q.val() == self.c_wrap.val() {
                    self.rhb0.d.next = self.c_zero16.val();
                } else {
                    self.rhb0.d.next = self.rhb0.q.val() + self.c_w.val();
                }
            } else {
                self.rpar0.d.next = true;
            }
        }
        if self.ev1.val() {
            if self.rpar1.q.val() {
                self.rpar1.d.next = false;
                if self.rhb1.q.val() == self.c_wrap.val() {
                    self.rhb1.d.next = self.c_zero16.val();
                } else {
                    self.rhb1.d.next = self.rhb1.q.val() + self.c_w.val();
                }
            } else {
                self.rpar1.d.next = true;
            }
        }
        // The next read frame's first read slots: frame base (the write slot
        // at its start) plus each sub-tap's slot0, in halves, mod the half size.
        if self.frame_start.val() {
            self.fhb.d.next = self.whb.q.val();
        }
        for q in 0..self._nshift {
            if self.frame_start.val() & (self.sel_in.val() == self.c_sidx[q].val()) {
                self.np0.d.next = self.wpar.q.val() ^ self.c_par0[q].val();
                self.np1.d.next = self.wpar.q.val() ^ self.c_par1[q].val();
                if self.wpar.q.val() & self.c_par0[q].val() {
                    self.bq0.d.next = self.c_hbo0[q].val();
                    self.bt0.d.next = self.c_tho0[q].val();
                } else {
                    self.bq0.d.next = self.c_hbe0[q].val();
                    self.bt0.d.next = self.c_the0[q].val();
                }
                if self.wpar.q.val() & self.c_par1[q].val() {
                    self.bq1.d.next = self.c_hbo1[q].val();
                    self.bt1.d.next = self.c_tho1[q].val();
                } else {
                    self.bq1.d.next = self.c_hbe1[q].val();
                    self.bt1.d.next = self.c_the1[q].val();
                }
            }
        }
        self.s10.d.next = self.fhb.q.val() + self.bq0.q.val();
        self.d10.d.next = self.s10.q.val() - self.c_hw.val();
        self.ge0.d.next = self.fhb.q.val() > self.bt0.q.val();
        self.s11.d.next = self.fhb.q.val() + self.bq1.q.val();
        self.d11.d.next = self.s11.q.val() - self.c_hw.val();
        self.ge1.d.next = self.fhb.q.val() > self.bt1.q.val();
        self.nb0.next = self.s10.q.val();
        if self.ge0.q.val() {
            self.nb0.next = self.d10.q.val();
        }
        self.nb1.next = self.s11.q.val();
        if self.ge1.q.val() {
            self.nb1.next = self.d11.q.val();
        }
        if self.rinit.val() {
            self.rpar0.d.next = self.np0.q.val();
            self.rhb0.d.next = self.nb0.val();
            self.rpar1.d.next = self.np1.q.val();
            self.rhb1.d.next = self.nb1.val();
        }
        // Each half is read for the sub-tap whose slot it holds.
        self.rb_e.next = self.rhb1.q.val();
        self.rb_o.next = self.rhb1.q.val();
        if !self.rpar0.q.val() {
            self.rb_e.next = self.rhb0.q.val();
        } else {
            self.rb_o.next = self.rhb0.q.val();
        }
        self.bank_e.write_enable.next = self.wen.val() & !self.wpar.q.val();
        self.bank_o.write_enable.next = self.wen.val() & self.wpar.q.val();
        self.bank_e.write_address.next = self.whb.q.val() + self.wkcol.val();
        self.bank_o.write_address.next = self.whb.q.val() + self.wkcol.val();
        self.bank_e.write_data.next = self.data_in.val();
        self.bank_o.write_data.next = self.data_in.val();
        self.bank_e.read_address.next = self.rb_e.val() + self.kcol.val();
        self.bank_o.read_address.next = self.rb_o.val() + self.kcol.val();
        // Reading the row being written: take the input word (one cycle late).
        self.wreg.d.next = self.data_in.val();
        self.byp_e.d.next =
            self.wen.val() & !self.wpar.q.val() & (self.rb_e.val() == self.whb.q.val());
        self.byp_o.d.next =
            self.wen.val() & self.wpar.q.val() & (self.rb_o.val() == self.whb.q.val());
        self.dpar0.d.next = self.rpar0.q.val();
        self.dpar1.d.next = self.rpar1.q.val();
        // This row's weight indices: ρ1 = (phase + roff) mod m, ρ0 = m − e − ρ1.
        self.rw.next = self.phase.val();
        for q in 0..self._nshift {
            if self.sel.val() == self.c_sidx[q].val() {
                self.rw.next = self.phase.val() + self.c_roff[q].val();
            }
        }
        self.rho1.next = self.rw.val();
        if self.rw.val() >= self.c_m.val() {
            self.rho1.next = self.rw.val() - self.c_m.val();
        }
        self.rho0.next = self.c_me.val() - self.rho1.val();
        self.drho0.d.next = self.rho0.val();
        self.drho1.d.next = self.rho1.val();
        // One cycle later: the two words and their products.
        self.word_e.next = self.bank_e.read_data.val();
        if self.byp_e.q.val() {
            self.word_e.next = self.wreg.q.val();
        }
        self.word_o.next = self.bank_o.read_data.val();
        if self.byp_o.q.val() {
            self.word_o.next = self.wreg.q.val();
        }
        self.x0.next = self.word_e.val();
        if self.dpar0.q.val() {
            self.x0.next = self.word_o.val();
        }
        self.x1.next = self.word_e.val();
        if self.dpar1.q.val() {
            self.x1.next = self.word_o.val();
        }
        self.a0.din.next = self.drho0.q.val();
        self.a1.din.next = self.drho1.q.val();
        self.xa0.din.next = self.x0.val().get_bits::<8>(self.c_zero5.val().index());
        self.xa1.din.next = self.x1.val().get_bits::<8>(self.c_zero5.val().index());
        self.rom0.address.next = (self.a0.dout.val() << self.c_8.val()) | self.xa0.dout.val();
        self.rom1.address.next = (self.a1.dout.val() << self.c_8.val()) | self.xa1.dout.val();
        // exact: the weight 2ρ + e times the exact row sum.
        self.w0.din.next = self.drho0.q.val();
        self.w1.din.next = self.drho1.q.val();
        self.mul0.a.next = self.x0.val().get_bits::<16>(self.c_zero5.val().index());
        self.mul1.a.next = self.x1.val().get_bits::<16>(self.c_zero5.val().index());
        self.mul0.b.next = (self.w0.dout.val() << self.c_one16.val()) + self.c_e16.val();
        self.mul1.b.next = (self.w1.dout.val() << self.c_one16.val()) + self.c_e16.val();
        self.p0.din.next = self.mul0.p.val();
        self.p1.din.next = self.mul1.p.val();
        // The ROMs feed the adder, not a register: a registered ROM output
        // would let Yosys map the 1.5 K-entry ROMs to block RAM (the banks'
        // scarce resource); in LUTs the path is mux, ROM, add (≤ 6 levels).
        if self.c_exact.val() {
            self.rsum.d.next = self.p0.dout.val() + self.p1.dout.val();
        } else {
            self.rsum.d.next = self.rom0.data.val() + self.rom1.data.val();
        }
        self.sum.next = self.rsum.q.val();
    }
}
