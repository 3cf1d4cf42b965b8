//! `refocus_stack`: the focal-stack core. The ports are the refocusing core's
//! (SPEC §4) with `shift_sel` choosing the view per frame (sampled at
//! `in_sof`: 0 all-in-focus, 1 depth index in every byte, `2 + j` slice `j`)
//! and `out_depth`, the depth index of every output pixel. Nearest slices are
//! `HShared` + `VSlices`; linear ones (`--interp linear`) `LinSlice`s, the
//! other pair then built empty.

use super::focus::FocusSlice;
use super::focus_ctl::FCtl;
use super::hshare::HShared;
use super::lin::LinSlice;
use super::select::Select;
use super::slice::VSlices;
use super::{plan, slice_hplan, StackHwConfig, StackPlan};
use crate::error::Result;
use crate::hdl::core::hfir::HCtl;
use crate::hdl::core::lut_rom::WORD;
use crate::hdl::core::plan::HPlan;
use crate::hdl::core::vfir::VCtl;
use crate::hdl::video::resize::Resize;
use crate::reference::Interp;
use rust_hdl::prelude::*;

#[derive(LogicBlock)]
pub struct StackCore<const DW: usize> {
    pub clock: Signal<In, Clock>,
    pub reset: Signal<In, Bit>,
    pub in_valid: Signal<In, Bit>,
    pub in_sof: Signal<In, Bit>,
    pub in_data: Signal<In, Bits<DW>>,
    pub shift_sel: Signal<In, Bits<4>>,
    pub out_valid: Signal<Out, Bit>,
    pub out_sof: Signal<Out, Bit>,
    pub out_data: Signal<Out, Bits<DW>>,
    pub out_depth: Signal<Out, Bits<8>>,
    iv: DFF<Bit>,
    isof: DFF<Bit>,
    idata: DFF<Bits<WORD>>,
    inw: Resize<DW, WORD>,
    outw: Resize<WORD, DW>,
    hctl: HCtl,
    vctl: VCtl,
    /// Every nearest slice's horizontal stage (one ROM and delay line per
    /// channel); empty (no slices, no channels) for linear.
    hs: HShared,
    /// Every nearest slice's vertical stage; empty for linear.
    vs: VSlices,
    /// Linear: one per slice; nearest: none.
    ls: Vec<LinSlice>,
    fctl: FCtl,
    fs: Vec<FocusSlice>,
    sel: Select,
    /// Nearest slices × channels.
    _kc: usize,
    /// Slices of the nearest (`_kn`) or linear (`_kl`) path: `K` and 0 or 0 and `K`.
    _kn: usize,
    _kl: usize,
    _plan: StackPlan,
}

impl<const DW: usize> StackCore<DW> {
    pub fn new(cfg: &StackHwConfig) -> Result<Self> {
        assert_eq!(DW, 8 * cfg.channels, "bus width must be 8 x channels");
        let p = plan(cfg)?;
        let (k, c) = (cfg.shifts.len(), cfg.channels);
        let lin = cfg.interp == Interp::Linear;
        let (kn, kl) = if lin { (0, k) } else { (k, 0) };
        let (hs, vs) = if lin {
            let none = HPlan {
                shifts: vec![],
                taps: vec![],
                pos_event: vec![],
                pos_start: vec![],
                ..p.hp.clone()
            };
            (
                HShared::new(&none, 0, cfg.model),
                VSlices::new(&[], 0, cfg.model)?,
            )
        } else {
            (
                HShared::new(&p.hp, c, cfg.model),
                VSlices::new(&p.slices, c, cfg.model)?,
            )
        };
        let ls = (0..kl)
            .map(|j| LinSlice::new(&slice_hplan(&p.hp, j), &p.slices[j], c, cfg.model))
            .collect::<Result<_>>()?;
        Ok(StackCore {
            clock: Default::default(),
            reset: Default::default(),
            in_valid: Default::default(),
            in_sof: Default::default(),
            in_data: Default::default(),
            shift_sel: Default::default(),
            out_valid: Default::default(),
            out_sof: Default::default(),
            out_data: Default::default(),
            out_depth: Default::default(),
            iv: Default::default(),
            isof: Default::default(),
            idata: Default::default(),
            inw: Default::default(),
            outw: Default::default(),
            hctl: HCtl::new(&p.hp, p.pipes.0),
            vctl: VCtl::new(&p.vp, p.pipes.1),
            hs,
            vs,
            ls,
            fctl: FCtl::new(cfg.width(), cfg.height(), cfg.radius),
            fs: (0..k)
                .map(|_| FocusSlice::new(cfg.width(), cfg.radius, c))
                .collect(),
            sel: Select::new(k, c),
            _kc: kn * c,
            _kn: kn,
            _kl: kl,
            _plan: p,
        })
    }
    pub fn plan(&self) -> &StackPlan {
        &self._plan
    }
}

impl<const DW: usize> Logic for StackCore<DW> {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, clock, iv, isof, idata);
        self.iv.d.next = self.in_valid.val() & !self.reset.val();
        self.isof.d.next = self.in_sof.val();
        self.inw.din.next = self.in_data.val();
        self.idata.d.next = self.inw.dout.val();
        self.hctl.clock.next = self.clock.val();
        self.hctl.reset.next = self.reset.val();
        self.hctl.in_valid.next = self.iv.q.val();
        self.hctl.in_sof.next = self.isof.q.val();
        self.hctl.shift_sel.next = self.shift_sel.val();
        self.vctl.clock.next = self.clock.val();
        self.vctl.reset.next = self.reset.val();
        self.vctl.hv.next = self.hctl.out_valid.val();
        self.vctl.hsof.next = self.hctl.out_sof.val();
        // The view rides along with the frame as the cores' shift index does.
        self.vctl.hsel.next = self.hctl.sel.val();
        self.hs.clock.next = self.clock.val();
        self.hs.step.next = self.hctl.step.val();
        self.hs.first.next = self.hctl.first.val();
        self.hs.u.next = self.hctl.u.val();
        self.hs.s.next = self.hctl.s.val();
        self.hs.data_in.next = self.idata.q.val();
        self.vs.clock.next = self.clock.val();
        self.vs.step.next = self.vctl.step.val();
        self.vs.we.next = self.vctl.we.val();
        self.vs.kcol.next = self.vctl.kcol.val();
        self.vs.wkcol.next = self.vctl.wkcol.val();
        self.vs.vrow.next = self.vctl.vrow.val();
        self.vs.row_done.next = self.vctl.row_done.val();
        self.vs.advance.next = self.vctl.advance.val();
        self.vs.nphase.next = self.vctl.nphase.val();
        self.vs.nlens.next = self.vctl.nlens.val();
        self.vs.frame_start.next = self.vctl.frame_start.val();
        self.vs.rinit.next = self.vctl.rinit.val();
        self.vs.frame_reset.next = self.vctl.frame_reset.val();
        for q in 0..self._kc {
            self.vs.h[q].next = self.hs.data_out[q].val();
        }
        for j in 0..self._kl {
            self.ls[j].clock.next = self.clock.val();
            self.ls[j].data_in.next = self.idata.q.val();
            self.ls[j].h_step.next = self.hctl.step.val();
            self.ls[j].h_first.next = self.hctl.first.val();
            self.ls[j].h_u.next = self.hctl.u.val();
            self.ls[j].h_s.next = self.hctl.s.val();
            self.ls[j].v_step.next = self.vctl.step.val();
            self.ls[j].v_we.next = self.vctl.we.val();
            self.ls[j].v_kcol.next = self.vctl.kcol.val();
            self.ls[j].v_wkcol.next = self.vctl.wkcol.val();
            self.ls[j].v_vrow.next = self.vctl.vrow.val();
            self.ls[j].v_row_done.next = self.vctl.row_done.val();
            self.ls[j].v_advance.next = self.vctl.advance.val();
            self.ls[j].v_nphase.next = self.vctl.nphase.val();
            self.ls[j].v_nlens.next = self.vctl.nlens.val();
            self.ls[j].v_phase.next = self.vctl.phase.val();
            self.ls[j].v_frame_start.next = self.vctl.frame_start.val();
            self.ls[j].v_rinit.next = self.vctl.rinit.val();
            self.ls[j].v_frame_reset.next = self.vctl.frame_reset.val();
        }
        self.fctl.clock.next = self.clock.val();
        self.fctl.reset.next = self.reset.val();
        self.fctl.sv.next = self.vctl.out_valid.val();
        self.fctl.ssof.next = self.vctl.out_sof.val();
        self.fctl.view_in.next = self.vctl.sel.val();
        for j in 0..self._kn {
            self.fs[j].clock.next = self.clock.val();
            self.fs[j].data_in.next = self.vs.pixel[j].val();
            self.fs[j].y_raddr.next = self.fctl.y_raddr.val();
            self.fs[j].fl1.next = self.fctl.fl1.val();
            self.fs[j].fl2.next = self.fctl.fl2.val();
            self.fs[j].fl3.next = self.fctl.fl3.val();
            self.fs[j].fl4.next = self.fctl.fl4.val();
            self.fs[j].flp.next = self.fctl.flp.val();
            self.fs[j].y_waddr.next = self.fctl.y_waddr.val();
            self.fs[j].c_raddr.next = self.fctl.c_raddr.val();
            self.fs[j].c_waddr.next = self.fctl.c_waddr.val();
            self.fs[j].g_raddr.next = self.fctl.g_raddr.val();
            self.fs[j].g_waddr.next = self.fctl.g_waddr.val();
            self.fs[j].p_addr.next = self.fctl.p_addr.val();
            self.sel.f[j].next = self.fs[j].f.val();
            self.sel.pix[j].next = self.fs[j].pix.val();
        }
        // The same wiring, the pixels from the linear slices.
        for j in 0..self._kl {
            self.fs[j].clock.next = self.clock.val();
            self.fs[j].data_in.next = self.ls[j].pixel.val();
            self.fs[j].y_raddr.next = self.fctl.y_raddr.val();
            self.fs[j].fl1.next = self.fctl.fl1.val();
            self.fs[j].fl2.next = self.fctl.fl2.val();
            self.fs[j].fl3.next = self.fctl.fl3.val();
            self.fs[j].fl4.next = self.fctl.fl4.val();
            self.fs[j].flp.next = self.fctl.flp.val();
            self.fs[j].y_waddr.next = self.fctl.y_waddr.val();
            self.fs[j].c_raddr.next = self.fctl.c_raddr.val();
            self.fs[j].c_waddr.next = self.fctl.c_waddr.val();
            self.fs[j].g_raddr.next = self.fctl.g_raddr.val();
            self.fs[j].g_waddr.next = self.fctl.g_waddr.val();
            self.fs[j].p_addr.next = self.fctl.p_addr.val();
            self.sel.f[j].next = self.fs[j].f.val();
            self.sel.pix[j].next = self.fs[j].pix.val();
        }
        self.sel.clock.next = self.clock.val();
        self.sel.valid.next = self.fctl.fl5.val().get_bit(10);
        self.sel.sof.next = self.fctl.fl5.val().get_bit(11);
        self.sel.view.next = self.fctl.view.val();
        self.outw.din.next = self.sel.out_data.val();
        self.out_data.next = self.outw.dout.val();
        self.out_valid.next = self.sel.out_valid.val();
        self.out_sof.next = self.sel.out_sof.val();
        self.out_depth.next = self.sel.out_depth.val();
    }
}
