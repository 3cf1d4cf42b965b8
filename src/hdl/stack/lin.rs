//! One slice of a linear stack (SPEC §9, §11): per channel a
//! [`LinChannel`] (the single core's [`crate::hdl::core::hlin::HLin`] and
//! [`crate::hdl::core::vlin_chan::VLinChan`]), built from the slice's own plans
//! ([`super::slice_hplan`], [`super::slice_vplan`]: the shared leads, its own
//! shift's sub-taps and banks), its shift select tied to 0, and its channels'
//! bytes packed as the bus.
//!
//! Nothing is shared between linear slices but the controls: the product ROMs
//! and delay line of `HLin` live inside that leaf, one copy a slice (Yosys maps
//! each copy's ROMs to block RAM, as the plan counts; sharing them as nearest's
//! `HShared` does is not built). All ports are scalar, so a `Vec<LinSlice>`
//! exports correctly (rust-hdl 0.46, see `hshare`).

use crate::error::Result;
use crate::hdl::core::channel::LinChannel;
use crate::hdl::core::lut_rom::WORD;
use crate::hdl::core::plan::{HPlan, VPlan};
use crate::reference::Model;
use rust_hdl::prelude::*;

#[derive(LogicBlock)]
pub struct LinSlice {
    pub clock: Signal<In, Clock>,
    /// The input pixel (all channels, R in the top byte).
    pub data_in: Signal<In, Bits<WORD>>,
    pub h_step: Signal<In, Bit>,
    pub h_first: Signal<In, Bit>,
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
    /// The slice's pixel, channel 0 (R) in the top byte.
    pub pixel: Signal<Out, Bits<WORD>>,
    ch: Vec<LinChannel>,
    c_off: Vec<Constant<Bits<5>>>,
    c_last: Vec<Constant<Bit>>,
    c_zero: Constant<Bits<WORD>>,
    c_zero4: Constant<Bits<4>>,
    _c: usize,
}

impl LinSlice {
    /// `hp`, `vp`: the slice's own plans (one shift each).
    pub fn new(hp: &HPlan, vp: &VPlan, channels: usize, model: Model) -> Result<Self> {
        assert!(
            hp.shifts.len() == 1 && vp.shifts.len() == 1,
            "one shift a slice"
        );
        let c = channels;
        Ok(LinSlice {
            clock: Default::default(),
            data_in: Default::default(),
            h_step: Default::default(),
            h_first: Default::default(),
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
            pixel: Default::default(),
            ch: (0..c)
                .map(|_| LinChannel::new(hp, vp, model))
                .collect::<Result<_>>()?,
            c_off: (0..c)
                .map(|i| Constant::new(((8 * (c - 1 - i)) as u64).into()))
                .collect(),
            c_last: (0..c).map(|i| Constant::new(i == c - 1)).collect(),
            c_zero: Constant::new(0.into()),
            c_zero4: Constant::new(0.into()),
            _c: c,
        })
    }
}

impl Logic for LinSlice {
    #[hdl_gen]
    fn update(&mut self) {
        self.pixel.next = self.c_zero.val();
        for c in 0..self._c {
            self.ch[c].clock.next = self.clock.val();
            self.ch[c].data_in.next = self
                .data_in
                .val()
                .get_bits::<8>(self.c_off[c].val().index());
            self.ch[c].h_step.next = self.h_step.val();
            self.ch[c].h_first.next = self.h_first.val();
            // The slice's plans hold its shift only (index 0).
            self.ch[c].h_sel.next = self.c_zero4.val();
            self.ch[c].h_u.next = self.h_u.val();
            self.ch[c].h_s.next = self.h_s.val();
            self.ch[c].v_step.next = self.v_step.val();
            self.ch[c].v_we.next = self.v_we.val();
            self.ch[c].v_kcol.next = self.v_kcol.val();
            self.ch[c].v_wkcol.next = self.v_wkcol.val();
            self.ch[c].v_vrow.next = self.v_vrow.val();
            self.ch[c].v_row_done.next = self.v_row_done.val();
            self.ch[c].v_advance.next = self.v_advance.val();
            self.ch[c].v_nphase.next = self.v_nphase.val();
            self.ch[c].v_nlens.next = self.v_nlens.val();
            self.ch[c].v_phase.next = self.v_phase.val();
            self.ch[c].v_frame_start.next = self.v_frame_start.val();
            self.ch[c].v_rinit.next = self.v_rinit.val();
            self.ch[c].v_frame_reset.next = self.v_frame_reset.val();
            self.ch[c].v_sel.next = self.c_zero4.val();
            if self.c_last[c].val() {
                self.pixel.next = self.ch[c].cat_out.val();
            }
        }
        self.ch[0].cat_in.next = self.c_zero.val();
        for c in 1..self._c {
            self.ch[c].cat_in.next = self.ch[c - 1].cat_out.val();
        }
    }
}
