//! The vertical stage of every slice and channel ([`VChan`], banks sized for
//! the slice's own shift at the shared lead), fed by [`super::hshare::HShared`],
//! and each slice's bytes packed as the bus.
//!
//! One block holding flat vectors (`v[j·C + c]`): rust-hdl 0.46 exports only
//! the first index of a name, so a vector of blocks with vector ports would
//! come out unindexed (see `hshare`).

use super::sigs;
use crate::error::Result;
use crate::hdl::core::lut_rom::WORD;
use crate::hdl::core::plan::VPlan;
use crate::hdl::core::vfir::VChan;
use crate::reference::Model;
use rust_hdl::prelude::*;

#[derive(LogicBlock)]
pub struct VSlices {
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
    /// `h[j·C + c]`: slice `j`'s horizontal stage output, channel `c`.
    pub h: Vec<Signal<In, Bits<WORD>>>,
    /// `pixel[j]`: slice `j`'s pixel, channel 0 (R) in the top byte.
    pub pixel: Vec<Signal<Out, Bits<WORD>>>,
    v: Vec<VChan>,
    cat: Vec<Signal<Local, Bits<WORD>>>,
    c_ff: Constant<Bits<WORD>>,
    c_s8: Constant<Bits<5>>,
    c_zero4: Constant<Bits<4>>,
    _k: usize,
    _c: usize,
    _c1: usize,
    _kc: usize,
}

impl VSlices {
    /// One vertical plan per slice.
    pub fn new(slices: &[VPlan], channels: usize, model: Model) -> Result<Self> {
        let (k, c) = (slices.len(), channels);
        Ok(VSlices {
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
            h: sigs(k * c),
            pixel: sigs(k),
            v: (0..k * c)
                .map(|q| VChan::new(&slices[q / c], model))
                .collect::<Result<_>>()?,
            cat: sigs(k * c),
            c_ff: Constant::new(0xFF.into()),
            c_s8: Constant::new(8.into()),
            c_zero4: Constant::new(0.into()),
            _k: k,
            _c: c,
            _c1: c + 1,
            _kc: k * c,
        })
    }
}

impl Logic for VSlices {
    #[hdl_gen]
    fn update(&mut self) {
        for q in 0..self._kc {
            self.v[q].clock.next = self.clock.val();
            self.v[q].step.next = self.step.val();
            self.v[q].we.next = self.we.val();
            self.v[q].kcol.next = self.kcol.val();
            self.v[q].wkcol.next = self.wkcol.val();
            self.v[q].vrow.next = self.vrow.val();
            self.v[q].row_done.next = self.row_done.val();
            self.v[q].advance.next = self.advance.val();
            self.v[q].nphase.next = self.nphase.val();
            self.v[q].nlens.next = self.nlens.val();
            self.v[q].frame_start.next = self.frame_start.val();
            self.v[q].rinit.next = self.rinit.val();
            self.v[q].frame_reset.next = self.frame_reset.val();
            // The banks hold their slice's shift only (index 0).
            self.v[q].sel.next = self.c_zero4.val();
            self.v[q].sel_in.next = self.c_zero4.val();
            self.v[q].data_in.next = self.h[q].val();
        }
        // One-pass loop: `cc = C` as the index stride.
        for cc in self._c..self._c1 {
            for j in 0..self._k {
                self.cat[j * cc].next = self.v[j * cc].data_out.val() & self.c_ff.val();
                for c in 1..self._c {
                    self.cat[j * cc + c].next = (self.cat[j * cc + c - 1].val() << self.c_s8.val())
                        | (self.v[j * cc + c].data_out.val() & self.c_ff.val());
                }
                self.pixel[j].next = self.cat[j * cc + cc - 1].val();
            }
        }
    }
}
