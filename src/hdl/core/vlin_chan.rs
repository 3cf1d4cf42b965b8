//! One channel of the linear vertical stage (SPEC §9): the `m` views
//! ([`VLinTap`], `vlin.rs`), the adder tree and the final rounding.

use super::adder_tree::AdderTree;
use super::divider::WideDiv;
use super::hfir::{stage_rounding, TREE};
use super::lut_rom::WORD;
use super::plan::VPlan;
use super::vlin::VLinTap;
use crate::error::Result;
use crate::reference::Model;
use rust_hdl::prelude::*;

/// One channel of the linear vertical stage: `m` views, tree, final rounding.
#[derive(LogicBlock)]
pub struct VLinChan {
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
    pub data_out: Signal<Out, Bits<WORD>>,
    taps: Vec<VLinTap>,
    tree: AdderTree,
    rounded: Signal<Local, Bits<WORD>>,
    lut1: DFF<Bits<WORD>>,
    lut2: DFF<Bits<WORD>>,
    div: WideDiv,
    c_round: Constant<Bits<WORD>>,
    c_fbits: Constant<Bits<WORD>>,
    c_exact: Constant<Bit>,
    c_255: Constant<Bits<WORD>>,
    c_zero: Constant<Bits<WORD>>,
    _m: usize,
}

impl VLinChan {
    pub fn new(plan: &VPlan, model: Model) -> Result<Self> {
        let (round, fbits, _) = stage_rounding(model);
        let m = plan.m;
        let d4 = 4 * (m as u64).pow(4);
        Ok(VLinChan {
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
            data_out: Default::default(),
            taps: (0..m).map(|g| VLinTap::new(plan, g, model)).collect(),
            tree: AdderTree::default(),
            rounded: Default::default(),
            lut1: Default::default(),
            lut2: Default::default(),
            div: WideDiv::new(d4, 255 * d4)?,
            c_round: Constant::new(round.into()),
            c_fbits: Constant::new(fbits.into()),
            c_exact: Constant::new(matches!(model, Model::Exact)),
            c_255: Constant::new(255.into()),
            c_zero: Constant::new(0.into()),
            _m: m,
        })
    }
}

impl Logic for VLinChan {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, clock, lut1, lut2);
        self.div.clock.next = self.clock.val();
        self.tree.clock.next = self.clock.val();
        for g in 0..self._m {
            self.taps[g].clock.next = self.clock.val();
            self.taps[g].step.next = self.step.val();
            self.taps[g].we.next = self.we.val();
            self.taps[g].kcol.next = self.kcol.val();
            self.taps[g].wkcol.next = self.wkcol.val();
            self.taps[g].vrow.next = self.vrow.val();
            self.taps[g].row_done.next = self.row_done.val();
            self.taps[g].advance.next = self.advance.val();
            self.taps[g].nphase.next = self.nphase.val();
            self.taps[g].nlens.next = self.nlens.val();
            self.taps[g].phase.next = self.phase.val();
            self.taps[g].frame_start.next = self.frame_start.val();
            self.taps[g].rinit.next = self.rinit.val();
            self.taps[g].frame_reset.next = self.frame_reset.val();
            self.taps[g].sel.next = self.sel.val();
            self.taps[g].sel_in.next = self.sel_in.val();
            self.taps[g].data_in.next = self.data_in.val();
        }
        for i in 0..TREE {
            self.tree.x[i].next = self.c_zero.val();
        }
        for g in 0..self._m {
            self.tree.x[g].next = self.taps[g].sum.val();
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
