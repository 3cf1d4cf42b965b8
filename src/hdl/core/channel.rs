//! One colour channel of the refocusing core: the horizontal FIR feeding the
//! vertical FIR, nearest ([`Channel`]) or linear ([`LinChannel`]). Channels
//! never mix (SPEC §1); the control is shared.

use super::hfir::HChan;
use super::hlin::HLin;
use super::lut_rom::WORD;
use super::plan::{HPlan, VPlan};
use super::vfir::VChan;
use super::vlin_chan::VLinChan;
use crate::error::Result;
use crate::reference::Model;
use rust_hdl::prelude::*;

#[derive(LogicBlock)]
pub struct Channel {
    pub clock: Signal<In, Clock>,
    pub data_in: Signal<In, Bits<8>>,
    // Horizontal control.
    pub h_step: Signal<In, Bit>,
    pub h_first: Signal<In, Bit>,
    pub h_sel: Signal<In, Bits<4>>,
    pub h_u: Signal<In, Bits<5>>,
    pub h_s: Signal<In, Bits<12>>,
    // Vertical control.
    pub v_step: Signal<In, Bit>,
    pub v_we: Signal<In, Bit>,
    pub v_kcol: Signal<In, Bits<16>>,
    pub v_wkcol: Signal<In, Bits<16>>,
    pub v_vrow: Signal<In, Bits<5>>,
    pub v_row_done: Signal<In, Bit>,
    pub v_advance: Signal<In, Bit>,
    pub v_nphase: Signal<In, Bits<5>>,
    pub v_nlens: Signal<In, Bits<12>>,
    pub v_frame_start: Signal<In, Bit>,
    pub v_rinit: Signal<In, Bit>,
    pub v_frame_reset: Signal<In, Bit>,
    pub v_sel: Signal<In, Bits<4>>,
    /// Output bytes of the channels before this one; `cat_out` appends this one's.
    pub cat_in: Signal<In, Bits<WORD>>,
    pub cat_out: Signal<Out, Bits<WORD>>,
    h: HChan,
    v: VChan,
    c_8: Constant<Bits<5>>,
    c_ff: Constant<Bits<WORD>>,
}

impl Channel {
    pub fn new(hp: &HPlan, vp: &VPlan, model: Model) -> Result<Self> {
        Ok(Channel {
            clock: Default::default(),
            data_in: Default::default(),
            h_step: Default::default(),
            h_first: Default::default(),
            h_sel: Default::default(),
            h_u: Default::default(),
            h_s: Default::default(),
            v_step: Default::default(),
            v_we: Default::default(),
            v_kcol: Default::default(),
            v_wkcol: Default::default(),
            v_vrow: Default::default(),
            v_row_done: Default::default(),
            v_advance: Default::default(),
            v_nphase: Default::default(),
            v_nlens: Default::default(),
            v_frame_start: Default::default(),
            v_rinit: Default::default(),
            v_frame_reset: Default::default(),
            v_sel: Default::default(),
            cat_in: Default::default(),
            cat_out: Default::default(),
            h: HChan::new(hp, model),
            v: VChan::new(vp, model)?,
            c_8: Constant::new(8.into()),
            c_ff: Constant::new(0xFF.into()),
        })
    }
}

impl Logic for Channel {
    #[hdl_gen]
    fn update(&mut self) {
        self.h.clock.next = self.clock.val();
        self.h.step.next = self.h_step.val();
        self.h.first.next = self.h_first.val();
        self.h.sel.next = self.h_sel.val();
        self.h.u.next = self.h_u.val();
        self.h.s.next = self.h_s.val();
        self.h.data_in.next = self.data_in.val();
        self.v.clock.next = self.clock.val();
        self.v.step.next = self.v_step.val();
        self.v.we.next = self.v_we.val();
        self.v.kcol.next = self.v_kcol.val();
        self.v.wkcol.next = self.v_wkcol.val();
        self.v.vrow.next = self.v_vrow.val();
        self.v.row_done.next = self.v_row_done.val();
        self.v.advance.next = self.v_advance.val();
        self.v.nphase.next = self.v_nphase.val();
        self.v.nlens.next = self.v_nlens.val();
        self.v.frame_start.next = self.v_frame_start.val();
        self.v.rinit.next = self.v_rinit.val();
        self.v.frame_reset.next = self.v_frame_reset.val();
        self.v.sel.next = self.v_sel.val();
        self.v.sel_in.next = self.h_sel.val();
        self.v.data_in.next = self.h.data_out.val();
        self.cat_out.next =
            (self.cat_in.val() << self.c_8.val()) | (self.v.data_out.val() & self.c_ff.val());
    }
}

/// One colour channel with linear interpolation in both stages (SPEC §9).
#[derive(LogicBlock)]
pub struct LinChannel {
    pub clock: Signal<In, Clock>,
    pub data_in: Signal<In, Bits<8>>,
    pub h_step: Signal<In, Bit>,
    pub h_first: Signal<In, Bit>,
    pub h_sel: Signal<In, Bits<4>>,
    pub h_u: Signal<In, Bits<5>>,
    pub h_s: Signal<In, Bits<12>>,
    pub v_step: Signal<In, Bit>,
    pub v_we: Signal<In, Bit>,
    pub v_kcol: Signal<In, Bits<16>>,
    pub v_wkcol: Signal<In, Bits<16>>,
    pub v_vrow: Signal<In, Bits<5>>,
    pub v_row_done: Signal<In, Bit>,
    pub v_advance: Signal<In, Bit>,
    pub v_nphase: Signal<In, Bits<5>>,
    pub v_nlens: Signal<In, Bits<12>>,
    pub v_phase: Signal<In, Bits<5>>,
    pub v_frame_start: Signal<In, Bit>,
    pub v_rinit: Signal<In, Bit>,
    pub v_frame_reset: Signal<In, Bit>,
    pub v_sel: Signal<In, Bits<4>>,
    pub cat_in: Signal<In, Bits<WORD>>,
    pub cat_out: Signal<Out, Bits<WORD>>,
    h: HLin,
    v: VLinChan,
    c_8: Constant<Bits<5>>,
    c_ff: Constant<Bits<WORD>>,
}

impl LinChannel {
    pub fn new(hp: &HPlan, vp: &VPlan, model: Model) -> Result<Self> {
        Ok(LinChannel {
            clock: Default::default(),
            data_in: Default::default(),
            h_step: Default::default(),
            h_first: Default::default(),
            h_sel: Default::default(),
            h_u: Default::default(),
            h_s: Default::default(),
            v_step: Default::default(),
            v_we: Default::default(),
            v_kcol: Default::default(),
            v_wkcol: Default::default(),
            v_vrow: Default::default(),
            v_row_done: Default::default(),
            v_advance: Default::default(),
            v_nphase: Default::default(),
            v_nlens: Default::default(),
            v_phase: Default::default(),
            v_frame_start: Default::default(),
            v_rinit: Default::default(),
            v_frame_reset: Default::default(),
            v_sel: Default::default(),
            cat_in: Default::default(),
            cat_out: Default::default(),
            h: HLin::new(hp, model),
            v: VLinChan::new(vp, model)?,
            c_8: Constant::new(8.into()),
            c_ff: Constant::new(0xFF.into()),
        })
    }
}

impl Logic for LinChannel {
    #[hdl_gen]
    fn update(&mut self) {
        self.h.clock.next = self.clock.val();
        self.h.step.next = self.h_step.val();
        self.h.first.next = self.h_first.val();
        self.h.sel.next = self.h_sel.val();
        self.h.u.next = self.h_u.val();
        self.h.s.next = self.h_s.val();
        self.h.data_in.next = self.data_in.val();
        self.v.clock.next = self.clock.val();
        self.v.step.next = self.v_step.val();
        self.v.we.next = self.v_we.val();
        self.v.kcol.next = self.v_kcol.val();
        self.v.wkcol.next = self.v_wkcol.val();
        self.v.vrow.next = self.v_vrow.val();
        self.v.row_done.next = self.v_row_done.val();
        self.v.advance.next = self.v_advance.val();
        self.v.nphase.next = self.v_nphase.val();
        self.v.nlens.next = self.v_nlens.val();
        self.v.phase.next = self.v_phase.val();
        self.v.frame_start.next = self.v_frame_start.val();
        self.v.rinit.next = self.v_rinit.val();
        self.v.frame_reset.next = self.v_frame_reset.val();
        self.v.sel.next = self.v_sel.val();
        self.v.sel_in.next = self.h_sel.val();
        self.v.data_in.next = self.h.data_out.val();
        self.cat_out.next =
            (self.cat_in.val() << self.c_8.val()) | (self.v.data_out.val() & self.c_ff.val());
    }
}
