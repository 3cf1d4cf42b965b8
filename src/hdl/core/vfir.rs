//! Vertical FIR: shift and integrate down each column (paper §3.1.2).
//!
//! The horizontal stage's lines are stored in block RAM, no off-chip memory.
//! Rows of view `v` are only ever read by tap `g = m − 1 − v`, so each tap owns a
//! bank: a circular buffer of its view's most recent rows (`plan.slots[g]` of
//! them). Tap `g` reads its current lens' row at the column being produced and
//! advances one row slot at each of its phase events — the same hold rule as
//! the horizontal taps, one line at a time. A tap that reads the row being
//! written in the same cycle takes the input word instead of the RAM's (bypass),
//! which saves a row of latency and of storage. The `m` words go through the LUT
//! ROMs (`lut`) or straight (`exact`), a pipelined adder tree, and the final
//! rounding: the LUT stage, or the exact division by `m²`.
//!
//! A frame's last `dv` output rows are read while the next frame is written
//! (no idle lines between frames): the control, [`VCtl`] in `vctl.rs`, runs a
//! write and a read side; the write bases run on across frames.
//!
//! Blocks: [`VCtl`] (re-exported), [`VTap`] (one bank's write and read row
//! bases), [`VChan`] (one colour channel's banks and datapath).

use super::adder_tree::AdderTree;
use super::divider::{ExactDiv, Reciprocal};
use super::hfir::{stage_rounding, TREE};
use super::lut_rom::{lut_rom, WORD};
use super::plan::VPlan;
use super::row_ram::RowRam;
pub use super::vctl::VCtl;
use crate::error::Result;
use crate::reference::Model;
use rust_hdl::prelude::*;

/// Cycles from a step to the stage output: RAM read, ROM, 4 tree levels, 2 rounding.
pub const V_PIPE: usize = 8;

/// One bank's row bases: where its view's next row is written, and which row
/// slot the tap reads for the current output row.
///
/// The write base runs on across frames; at a frame's first write the tap notes
/// it (`fb`) and, over the next three cycles, the frame's first read base
/// `(fb + slot0·W) mod (slots·W)`, loaded while `rinit` holds (16-bit sums wrap
/// as the bank's address does: `fb + b` either stays below `slots·W`, or
/// `fb > slots·W − b − 1` and `fb + b − slots·W` is taken).
#[derive(LogicBlock)]
pub struct VTap {
    pub clock: Signal<In, Clock>,
    pub step: Signal<In, Bit>,
    pub we: Signal<In, Bit>,
    pub vrow: Signal<In, Bits<5>>,
    pub row_done: Signal<In, Bit>,
    pub advance: Signal<In, Bit>,
    pub nphase: Signal<In, Bits<5>>,
    pub nlens: Signal<In, Bits<12>>,
    pub frame_start: Signal<In, Bit>,
    pub rinit: Signal<In, Bit>,
    pub frame_reset: Signal<In, Bit>,
    pub sel: Signal<In, Bits<4>>,
    pub sel_in: Signal<In, Bits<4>>,
    pub wen: Signal<Out, Bit>,
    pub wbase: Signal<Out, Bits<16>>,
    pub rbase: Signal<Out, Bits<16>>,
    rw: DFF<Bits<16>>,
    rr: DFF<Bits<16>>,
    fb: DFF<Bits<16>>,
    bq: DFF<Bits<16>>,
    bt: DFF<Bits<16>>,
    s1: DFF<Bits<16>>,
    d1: DFF<Bits<16>>,
    ge: DFF<Bit>,
    nb: Signal<Local, Bits<16>>,
    c_view: Constant<Bits<5>>,
    c_w: Constant<Bits<16>>,
    c_wrap: Constant<Bits<16>>,
    c_sw: Constant<Bits<16>>,
    c_base0: Vec<Constant<Bits<16>>>,
    c_thr: Vec<Constant<Bits<16>>>,
    c_phase: Vec<Constant<Bits<5>>>,
    c_lo: Vec<Constant<Bits<12>>>,
    c_hi: Vec<Constant<Bits<12>>>,
    c_sidx: Vec<Constant<Bits<4>>>,
    c_zero16: Constant<Bits<16>>,
    _nshift: usize,
}

/// `v mod 2^16` as a 16-bit constant (a bank of 65536 words wraps to 0).
pub(crate) fn k16w(v: usize) -> Constant<Bits<16>> {
    Constant::new(((v & 0xFFFF) as u64).into())
}

impl VTap {
    pub fn new(plan: &VPlan, g: usize) -> Self {
        let n = plan.shifts.len();
        let w = plan.width;
        let sw = plan.slots[g] * w;
        VTap {
            clock: Default::default(),
            step: Default::default(),
            we: Default::default(),
            vrow: Default::default(),
            row_done: Default::default(),
            advance: Default::default(),
            nphase: Default::default(),
            nlens: Default::default(),
            frame_start: Default::default(),
            rinit: Default::default(),
            frame_reset: Default::default(),
            sel: Default::default(),
            sel_in: Default::default(),
            wen: Default::default(),
            wbase: Default::default(),
            rbase: Default::default(),
            rw: Default::default(),
            rr: Default::default(),
            fb: Default::default(),
            bq: Default::default(),
            bt: Default::default(),
            s1: Default::default(),
            d1: Default::default(),
            ge: Default::default(),
            nb: Default::default(),
            c_view: Constant::new(((plan.m - 1 - g) as u64).into()),
            c_w: Constant::new((w as u64).into()),
            c_wrap: Constant::new((((plan.slots[g] - 1) * w) as u64).into()),
            c_sw: k16w(sw),
            c_base0: (0..n).map(|q| k16w(plan.slot0(q, g) * w)).collect(),
            c_thr: (0..n)
                .map(|q| k16w(sw - plan.slot0(q, g) * w - 1))
                .collect(),
            c_phase: (0..n)
                .map(|q| Constant::new((plan.taps[q][g].phase as u64).into()))
                .collect(),
            c_lo: (0..n)
                .map(|q| Constant::new((plan.taps[q][g].lo as u64).into()))
                .collect(),
            c_hi: (0..n)
                .map(|q| Constant::new((plan.taps[q][g].hi as u64).into()))
                .collect(),
            c_sidx: (0..n).map(|q| Constant::new((q as u64).into())).collect(),
            c_zero16: Constant::new(0.into()),
            _nshift: n,
        }
    }
}

impl Logic for VTap {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, clock, rw, rr, fb, bq, bt, s1, d1, ge);
        self.wen.next = self.we.val() & (self.vrow.val() == self.c_view.val());
        self.wbase.next = self.rw.q.val();
        self.rbase.next = self.rr.q.val();
        if self.wen.val() & self.row_done.val() {
            if self.rw.q.val() == self.c_wrap.val() {
                self.rw.d.next = self.c_zero16.val();
            } else {
                self.rw.d.next = self.rw.q.val() + self.c_w.val();
            }
        }
        // The next read frame's first read base, settled three cycles after its start.
        for q in 0..self._nshift {
            if self.frame_start.val() & (self.sel_in.val() == self.c_sidx[q].val()) {
                self.bq.d.next = self.c_base0[q].val();
                self.bt.d.next = self.c_thr[q].val();
            }
        }
        if self.frame_start.val() {
            self.fb.d.next = self.rw.q.val();
        }
        self.s1.d.next = self.fb.q.val() + self.bq.q.val();
        self.d1.d.next = self.s1.q.val() - self.c_sw.val();
        self.ge.d.next = self.fb.q.val() > self.bt.q.val();
        self.nb.next = self.s1.q.val();
        if self.ge.q.val() {
            self.nb.next = self.d1.q.val();
        }
        for q in 0..self._nshift {
            if (self.sel.val() == self.c_sidx[q].val())
                & self.advance.val()
                & (self.nphase.val() == self.c_phase[q].val())
                & (self.nlens.val() >= self.c_lo[q].val())
                & (self.nlens.val() <= self.c_hi[q].val())
            {
                if self.rr.q.val() == self.c_wrap.val() {
                    self.rr.d.next = self.c_zero16.val();
                } else {
                    self.rr.d.next = self.rr.q.val() + self.c_w.val();
                }
            }
        }
        if self.rinit.val() {
            self.rr.d.next = self.nb.val();
        }
        if self.frame_reset.val() {
            self.rw.d.next = self.c_zero16.val();
        }
    }
}

/// One channel of the vertical stage: banks, ROMs, adder tree, final rounding.
#[derive(LogicBlock)]
pub struct VChan {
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
    pub frame_start: Signal<In, Bit>,
    pub rinit: Signal<In, Bit>,
    pub frame_reset: Signal<In, Bit>,
    pub sel: Signal<In, Bits<4>>,
    pub sel_in: Signal<In, Bits<4>>,
    pub data_in: Signal<In, Bits<WORD>>,
    pub data_out: Signal<Out, Bits<WORD>>,
    taps: Vec<VTap>,
    banks: Vec<RowRam>,
    roms: Vec<ROM<Bits<WORD>, 8>>,
    /// The input word, one cycle late, for taps reading the row being written.
    wreg: DFF<Bits<WORD>>,
    byp: Vec<DFF<Bit>>,
    word: Vec<Signal<Local, Bits<WORD>>>,
    prod: Vec<DFF<Bits<WORD>>>,
    tree: AdderTree,
    rounded: Signal<Local, Bits<WORD>>,
    lut1: DFF<Bits<WORD>>,
    lut2: DFF<Bits<WORD>>,
    div: ExactDiv,
    c_round: Constant<Bits<WORD>>,
    c_fbits: Constant<Bits<WORD>>,
    c_exact: Constant<Bit>,
    c_255: Constant<Bits<WORD>>,
    c_zero5: Constant<Bits<5>>,
    _m: usize,
}

impl VChan {
    pub fn new(plan: &VPlan, model: Model) -> Result<Self> {
        let (round, fbits, _) = stage_rounding(model);
        let exact = matches!(model, Model::Exact);
        // Stored word: the 8-bit LUT stage output, or the exact 12-bit row sum.
        let bits = if exact { 12 } else { 8 };
        let regs = |n: usize| (0..n).map(|_| DFF::default()).collect::<Vec<_>>();
        Ok(VChan {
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
            frame_start: Default::default(),
            rinit: Default::default(),
            frame_reset: Default::default(),
            sel: Default::default(),
            sel_in: Default::default(),
            data_in: Default::default(),
            data_out: Default::default(),
            taps: (0..plan.m).map(|g| VTap::new(plan, g)).collect(),
            banks: plan
                .bank_words()
                .iter()
                .map(|&d| RowRam::new(d, bits))
                .collect(),
            roms: (0..plan.m).map(|_| lut_rom(plan.m, model)).collect(),
            wreg: Default::default(),
            byp: (0..plan.m).map(|_| DFF::default()).collect(),
            word: (0..plan.m).map(|_| Default::default()).collect(),
            prod: regs(TREE),
            tree: AdderTree::default(),
            rounded: Default::default(),
            lut1: Default::default(),
            lut2: Default::default(),
            div: ExactDiv::new(Reciprocal::new(plan.m)?),
            c_round: Constant::new(round.into()),
            c_fbits: Constant::new(fbits.into()),
            c_exact: Constant::new(exact),
            c_255: Constant::new(255.into()),
            c_zero5: Constant::new(0.into()),
            _m: plan.m,
        })
    }
}

impl Logic for VChan {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, clock, wreg, lut1, lut2);
        self.wreg.d.next = self.data_in.val();
        self.div.clock.next = self.clock.val();
        for g in 0..self._m {
            self.taps[g].clock.next = self.clock.val();
            self.taps[g].step.next = self.step.val();
            self.taps[g].we.next = self.we.val();
            self.taps[g].vrow.next = self.vrow.val();
            self.taps[g].row_done.next = self.row_done.val();
            self.taps[g].advance.next = self.advance.val();
            self.taps[g].nphase.next = self.nphase.val();
            self.taps[g].nlens.next = self.nlens.val();
            self.taps[g].frame_start.next = self.frame_start.val();
            self.taps[g].rinit.next = self.rinit.val();
            self.taps[g].frame_reset.next = self.frame_reset.val();
            self.taps[g].sel.next = self.sel.val();
            self.taps[g].sel_in.next = self.sel_in.val();
            self.banks[g].clock.next = self.clock.val();
            self.banks[g].write_enable.next = self.taps[g].wen.val();
            self.banks[g].write_address.next = self.taps[g].wbase.val() + self.wkcol.val();
            self.banks[g].write_data.next = self.data_in.val();
            self.banks[g].read_address.next = self.taps[g].rbase.val() + self.kcol.val();
            // Reading the row being written: take the input word, not the RAM's old one.
            self.byp[g].clock.next = self.clock.val();
            self.byp[g].d.next =
                self.taps[g].wen.val() & (self.taps[g].rbase.val() == self.taps[g].wbase.val());
            self.word[g].next = self.banks[g].read_data.val();
            if self.byp[g].q.val() {
                self.word[g].next = self.wreg.q.val();
            }
            self.roms[g].address.next =
                self.word[g].val().get_bits::<8>(self.c_zero5.val().index());
        }
        for i in 0..TREE {
            self.prod[i].clock.next = self.clock.val();
            self.prod[i].d.next = self.prod[i].q.val();
        }
        for g in 0..self._m {
            if self.c_exact.val() {
                self.prod[g].d.next = self.word[g].val();
            } else {
                self.prod[g].d.next = self.roms[g].data.val();
            }
        }
        // Pipelined adder tree over the (zero-padded) 16 products.
        self.tree.clock.next = self.clock.val();
        for i in 0..TREE {
            self.tree.x[i].next = self.prod[i].q.val();
        }
        self.rounded.next = (self.tree.sum.val() + self.c_round.val()) >> self.c_fbits.val();
        self.lut1.d.next = self.rounded.val();
        if self.rounded.val() > self.c_255.val() {
            self.lut1.d.next = self.c_255.val();
        }
        self.lut2.d.next = self.lut1.q.val();
        self.div.sum.next = self.tree.sum.val();
        if self.c_exact.val() {
            self.data_out.next = self.div.quotient.val();
        } else {
            self.data_out.next = self.lut2.q.val();
        }
    }
}
