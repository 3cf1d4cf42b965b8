//! One slice, every colour channel: the horizontal stage ([`HChan`] of the
//! shared plan with the shift index fixed to the slice's) and the vertical
//! stage ([`VChan`], banks sized for its own shift at the shared lead), the
//! bytes packed as the bus.
//!
//! The product ROM and delay line are per slice: sharing them across slices
//! needs a vector port on a vector of blocks, which rust-hdl 0.46's Verilog
//! generator does not index (it emits `slices__0__line[d]`).

use crate::error::Result;
use crate::hdl::hfir::HChan;
use crate::hdl::lut_rom::WORD;
use crate::hdl::plan::{HPlan, VPlan};
use crate::hdl::vfir::VChan;
use crate::reference::Model;
use rust_hdl::prelude::*;

#[derive(LogicBlock)]
pub struct VSlice {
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
    pub h_step: Signal<In, Bit>,
    pub h_first: Signal<In, Bit>,
    pub h_u: Signal<In, Bits<5>>,
    pub h_s: Signal<In, Bits<12>>,
    /// The input pixel (all channels, R in the top byte).
    pub data_in: Signal<In, Bits<WORD>>,
    /// The slice pixel, channel 0 (R) in the top byte.
    pub pixel: Signal<Out, Bits<WORD>>,
    h: Vec<HChan>,
    v: Vec<VChan>,
    cat: Vec<Signal<Local, Bits<WORD>>>,
    c_ff: Constant<Bits<WORD>>,
    c_s8: Constant<Bits<5>>,
    c_zero4: Constant<Bits<4>>,
    c_sel: Constant<Bits<4>>,
    c_off: Vec<Constant<Bits<5>>>,
    _c: usize,
}

impl VSlice {
    /// Slice `j` of the shared horizontal plan `hp`, with its vertical plan `vp`.
    pub fn new(hp: &HPlan, j: usize, vp: &VPlan, channels: usize, model: Model) -> Result<Self> {
        Ok(VSlice {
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
            h_step: Default::default(),
            h_first: Default::default(),
            h_u: Default::default(),
            h_s: Default::default(),
            data_in: Default::default(),
            pixel: Default::default(),
            h: (0..channels).map(|_| HChan::new(hp, model)).collect(),
            v: (0..channels)
                .map(|_| VChan::new(vp, model))
                .collect::<Result<_>>()?,
            cat: (0..channels).map(|_| Default::default()).collect(),
            c_ff: Constant::new(0xFF.into()),
            c_s8: Constant::new(8.into()),
            c_zero4: Constant::new(0.into()),
            c_sel: Constant::new((j as u64).into()),
            c_off: (0..channels)
                .map(|i| Constant::new(((8 * (channels - 1 - i)) as u64).into()))
                .collect(),
            _c: channels,
        })
    }
}

impl Logic for VSlice {
    #[hdl_gen]
    fn update(&mut self) {
        for c in 0..self._c {
            self.v[c].clock.next = self.clock.val();
            self.v[c].step.next = self.step.val();
            self.v[c].we.next = self.we.val();
            self.v[c].kcol.next = self.kcol.val();
            self.v[c].wkcol.next = self.wkcol.val();
            self.v[c].vrow.next = self.vrow.val();
            self.v[c].row_done.next = self.row_done.val();
            self.v[c].advance.next = self.advance.val();
            self.v[c].nphase.next = self.nphase.val();
            self.v[c].nlens.next = self.nlens.val();
            self.v[c].frame_start.next = self.frame_start.val();
            self.v[c].rinit.next = self.rinit.val();
            self.v[c].frame_reset.next = self.frame_reset.val();
            // The banks hold this slice's shift only (index 0).
            self.v[c].sel.next = self.c_zero4.val();
            self.v[c].sel_in.next = self.c_zero4.val();
            self.h[c].clock.next = self.clock.val();
            self.h[c].step.next = self.h_step.val();
            self.h[c].first.next = self.h_first.val();
            self.h[c].sel.next = self.c_sel.val();
            self.h[c].u.next = self.h_u.val();
            self.h[c].s.next = self.h_s.val();
            self.h[c].data_in.next = self
                .data_in
                .val()
                .get_bits::<8>(self.c_off[c].val().index());
            self.v[c].data_in.next = self.h[c].data_out.val();
        }
        self.cat[0].next = self.v[0].data_out.val() & self.c_ff.val();
        for c in 1..self._c {
            self.cat[c].next = (self.cat[c - 1].val() << self.c_s8.val())
                | (self.v[c].data_out.val() & self.c_ff.val());
        }
        for c in 0..self._c {
            self.pixel.next = self.cat[c].val();
        }
    }
}
