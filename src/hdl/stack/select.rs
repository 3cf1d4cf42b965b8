//! The per-pixel choice (SPEC §11): the slice with the largest focus measure,
//! ties → the lower index, and the view the output shows — the all-in-focus
//! pixel, the depth index, or one slice.
//!
//! A pipelined chain, one comparison per register stage (the LUT depth stays
//! that of one compare and mux whatever `K`): stage `s` takes slice `s` only
//! when its measure is strictly greater than the best so far, as the
//! reference does. Slice `s`'s measure and pixel are delayed `s` cycles to
//! meet stage `s`.

use super::delay::Delay;
use crate::hdl::core::lut_rom::WORD;
use rust_hdl::prelude::*;

#[derive(LogicBlock)]
pub struct Select {
    pub clock: Signal<In, Clock>,
    pub valid: Signal<In, Bit>,
    pub sof: Signal<In, Bit>,
    /// 0 all-in-focus, 1 depth, `2 + j` slice `j`.
    pub view: Signal<In, Bits<4>>,
    pub f: Vec<Signal<In, Bits<WORD>>>,
    pub pix: Vec<Signal<In, Bits<WORD>>>,
    pub out_valid: Signal<Out, Bit>,
    pub out_sof: Signal<Out, Bit>,
    pub out_data: Signal<Out, Bits<WORD>>,
    pub out_depth: Signal<Out, Bits<8>>,
    best: Vec<DFF<Bits<WORD>>>,
    idx: Vec<DFF<Bits<WORD>>>,
    aif: Vec<DFF<Bits<WORD>>>,
    vpx: Vec<DFF<Bits<WORD>>>,
    /// Slice `s`'s measure and pixel, `s` cycles late (meeting stage `s`).
    fd: Vec<Delay>,
    pd: Vec<Delay>,
    vpipe: Vec<DFF<Bit>>,
    spipe: Vec<DFF<Bit>>,
    odata: DFF<Bits<WORD>>,
    odepth: DFF<Bits<8>>,
    ovalid: DFF<Bit>,
    osof: DFF<Bit>,
    depthw: Signal<Local, Bits<WORD>>,
    c_idx: Vec<Constant<Bits<WORD>>>,
    c_view: Vec<Constant<Bits<4>>>,
    c_rgb: Constant<Bit>,
    c_s8: Constant<Bits<5>>,
    c_s16: Constant<Bits<5>>,
    c_v0: Constant<Bits<4>>,
    c_v1: Constant<Bits<4>>,
    _k: usize,
}

impl Select {
    pub fn new(k: usize, channels: usize) -> Self {
        let regs = |n: usize| (0..n).map(|_| DFF::default()).collect::<Vec<_>>();
        Select {
            clock: Default::default(),
            valid: Default::default(),
            sof: Default::default(),
            view: Default::default(),
            f: (0..k).map(|_| Default::default()).collect(),
            pix: (0..k).map(|_| Default::default()).collect(),
            out_valid: Default::default(),
            out_sof: Default::default(),
            out_data: Default::default(),
            out_depth: Default::default(),
            best: regs(k),
            idx: (0..k).map(|_| DFF::default()).collect(),
            aif: regs(k),
            vpx: regs(k),
            fd: (0..k).map(Delay::new).collect(),
            pd: (0..k).map(Delay::new).collect(),
            vpipe: (0..k).map(|_| DFF::default()).collect(),
            spipe: (0..k).map(|_| DFF::default()).collect(),
            odata: Default::default(),
            odepth: Default::default(),
            ovalid: Default::default(),
            osof: Default::default(),
            depthw: Default::default(),
            c_idx: (0..k).map(|j| Constant::new((j as u64).into())).collect(),
            c_view: (0..k)
                .map(|j| Constant::new((j as u64 + 2).into()))
                .collect(),
            c_rgb: Constant::new(channels == 3),
            c_s8: Constant::new(8.into()),
            c_s16: Constant::new(16.into()),
            c_v0: Constant::new(0.into()),
            c_v1: Constant::new(1.into()),
            _k: k,
        }
    }
}

impl Logic for Select {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, clock, odata, odepth, ovalid, osof);
        for s in 0..self._k {
            self.best[s].clock.next = self.clock.val();
            self.idx[s].clock.next = self.clock.val();
            self.aif[s].clock.next = self.clock.val();
            self.vpx[s].clock.next = self.clock.val();
            self.vpipe[s].clock.next = self.clock.val();
            self.spipe[s].clock.next = self.clock.val();
        }
        for i in 0..self._k {
            self.fd[i].clock.next = self.clock.val();
            self.pd[i].clock.next = self.clock.val();
            self.fd[i].d.next = self.f[i].val();
            self.pd[i].d.next = self.pix[i].val();
        }
        // Stage 0: slice 0 is taken whatever its measure.
        self.best[0].d.next = self.fd[0].q.val();
        self.idx[0].d.next = self.c_idx[0].val();
        self.aif[0].d.next = self.pd[0].q.val();
        self.vpx[0].d.next = self.pd[0].q.val();
        self.vpipe[0].d.next = self.valid.val();
        self.spipe[0].d.next = self.sof.val();
        // Stage s: slice s (riding in stage s − 1) against the best so far.
        for s in 1..self._k {
            self.vpipe[s].d.next = self.vpipe[s - 1].q.val();
            self.spipe[s].d.next = self.spipe[s - 1].q.val();
            self.best[s].d.next = self.best[s - 1].q.val();
            self.idx[s].d.next = self.idx[s - 1].q.val();
            self.aif[s].d.next = self.aif[s - 1].q.val();
            if self.fd[s].q.val() > self.best[s - 1].q.val() {
                self.best[s].d.next = self.fd[s].q.val();
                self.idx[s].d.next = self.c_idx[s].val();
                self.aif[s].d.next = self.pd[s].q.val();
            }
            self.vpx[s].d.next = self.vpx[s - 1].q.val();
            if self.view.val() == self.c_view[s].val() {
                self.vpx[s].d.next = self.pd[s].q.val();
            }
        }
        // The last stage (the loop leaves its last assignment): the view.
        for s in 0..self._k {
            self.depthw.next = self.idx[s].q.val();
            self.odepth.d.next = self.idx[s].q.val().get_bits::<8>(0);
            self.ovalid.d.next = self.vpipe[s].q.val();
            self.osof.d.next = self.spipe[s].q.val();
            self.odata.d.next = self.vpx[s].q.val();
        }
        if self.c_rgb.val() {
            self.depthw.next = (self.depthw.val() << self.c_s16.val())
                | (self.depthw.val() << self.c_s8.val())
                | self.depthw.val();
        }
        if self.view.val() == self.c_v1.val() {
            self.odata.d.next = self.depthw.val();
        }
        for s in 0..self._k {
            if self.view.val() == self.c_v0.val() {
                self.odata.d.next = self.aif[s].q.val();
            }
        }
        self.out_valid.next = self.ovalid.q.val();
        self.out_sof.next = self.osof.q.val();
        self.out_data.next = self.odata.q.val();
        self.out_depth.next = self.odepth.q.val();
    }
}
