//! `refocus_stack`: the focal-stack core. The ports are the refocusing core's
//! (SPEC §4) with `shift_sel` choosing the view per frame (sampled at
//! `in_sof`: 0 all-in-focus, 1 depth index in every byte, `2 + j` slice `j`)
//! and `out_depth`, the depth index of every output pixel.

use super::focus::{FCtl, FocusSlice};
use super::select::Select;
use super::slice::VSlice;
use super::{plan, StackHwConfig, StackPlan};
use crate::error::Result;
use crate::hdl::hfir::{HCtl, H_PIPE};
use crate::hdl::lut_rom::WORD;
use crate::hdl::resize::Resize;
use crate::hdl::vfir::{VCtl, V_PIPE};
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
    /// Slice `j`'s vertical stage (all channels).
    v: Vec<VSlice>,
    fctl: FCtl,
    fs: Vec<FocusSlice>,
    sel: Select,
    _k: usize,
    _c: usize,
    _plan: StackPlan,
}

impl<const DW: usize> StackCore<DW> {
    pub fn new(cfg: &StackHwConfig) -> Result<Self> {
        assert_eq!(DW, 8 * cfg.channels, "bus width must be 8 x channels");
        let p = plan(cfg)?;
        let (k, c) = (cfg.shifts.len(), cfg.channels);
        let v = p
            .slices
            .iter()
            .enumerate()
            .map(|(j, sp)| VSlice::new(&p.hp, j, sp, c, cfg.model))
            .collect::<Result<Vec<_>>>()?;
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
            hctl: HCtl::new(&p.hp, H_PIPE),
            vctl: VCtl::new(&p.vp, V_PIPE),
            v,
            fctl: FCtl::new(cfg.width(), cfg.height(), cfg.radius),
            fs: (0..k)
                .map(|_| FocusSlice::new(cfg.width(), cfg.radius, c))
                .collect(),
            sel: Select::new(k, c),
            _k: k,
            _c: c,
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
        for j in 0..self._k {
            self.v[j].clock.next = self.clock.val();
            self.v[j].step.next = self.vctl.step.val();
            self.v[j].we.next = self.vctl.we.val();
            self.v[j].kcol.next = self.vctl.kcol.val();
            self.v[j].wkcol.next = self.vctl.wkcol.val();
            self.v[j].vrow.next = self.vctl.vrow.val();
            self.v[j].row_done.next = self.vctl.row_done.val();
            self.v[j].advance.next = self.vctl.advance.val();
            self.v[j].nphase.next = self.vctl.nphase.val();
            self.v[j].nlens.next = self.vctl.nlens.val();
            self.v[j].frame_start.next = self.vctl.frame_start.val();
            self.v[j].rinit.next = self.vctl.rinit.val();
            self.v[j].frame_reset.next = self.vctl.frame_reset.val();
            self.v[j].h_step.next = self.hctl.step.val();
            self.v[j].h_first.next = self.hctl.first.val();
            self.v[j].h_u.next = self.hctl.u.val();
            self.v[j].h_s.next = self.hctl.s.val();
            self.v[j].data_in.next = self.idata.q.val();
        }
        self.fctl.clock.next = self.clock.val();
        self.fctl.reset.next = self.reset.val();
        self.fctl.sv.next = self.vctl.out_valid.val();
        self.fctl.ssof.next = self.vctl.out_sof.val();
        self.fctl.view_in.next = self.vctl.sel.val();
        for j in 0..self._k {
            self.fs[j].clock.next = self.clock.val();
            self.fs[j].data_in.next = self.v[j].pixel.val();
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
