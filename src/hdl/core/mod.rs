//! `refocus_core`: the SPEC §4 streaming core — input registers, the shared
//! horizontal and vertical control, and one [`Channel`] per colour channel.

pub mod adder_tree;
pub mod channel;
pub mod divider;
pub mod hfir;
pub mod hlin;
pub mod input_raster;
pub mod lut_rom;
pub mod plan;
pub mod row_ram;
pub mod vctl;
pub mod vfir;
pub mod vlin;
pub mod vlin_chan;

use crate::device::Device;
use crate::error::{Error, Result};
use crate::hdl::video::resize::Resize;
use crate::reference::refocus::{M_MAX, M_MIN};
use crate::reference::{Anchor, Interp, Model};
use channel::{Channel, LinChannel};
use hfir::{HCtl, H_PIPE};
use hlin::H_PIPE_LIN;
use lut_rom::WORD;
use plan::{design_weight_parity, HPlan, VPlan};
use rust_hdl::prelude::*;
use vfir::{VCtl, V_PIPE};
use vlin::{lin_word_bits, V_PIPE_LIN};

/// Generation-time parameters of a core.
#[derive(Clone, Debug, PartialEq)]
pub struct CoreConfig {
    pub m: usize,
    /// `n_s × n_t` micro lenses.
    pub lenses: (usize, usize),
    /// 1 (mono) or 3 (RGB).
    pub channels: usize,
    /// Shifts `a'` selectable at run time through `shift_sel` (one: no `shift_sel`).
    pub shifts: Vec<i64>,
    pub model: Model,
    /// Upsampling between lenses: nearest (SPEC §2, the paper's) or linear (§9).
    pub interp: Interp,
    /// Which view stays in place (SPEC §2): `centre` (default) or `first` (eq. 13).
    pub anchor: Anchor,
}

impl CoreConfig {
    /// The paper's configuration: m = 6, 190 × 120 lenses, RGB, shift 4, lut F = 4.
    pub fn paper() -> Self {
        CoreConfig {
            m: 6,
            lenses: (190, 120),
            channels: 3,
            shifts: vec![4],
            model: Model::Lut { frac_bits: 4 },
            interp: Interp::Nearest,
            anchor: Anchor::Centre,
        }
    }
    pub fn width(&self) -> usize {
        self.m * self.lenses.0
    }
    pub fn height(&self) -> usize {
        self.m * self.lenses.1
    }

    /// Checks every parameter; the error says which and why.
    pub fn validate(&self) -> Result<()> {
        if !(M_MIN..=M_MAX).contains(&self.m) {
            return Err(Error::usage(format!(
                "m = {} is out of range {M_MIN}..={M_MAX}",
                self.m
            )));
        }
        if self.channels != 1 && self.channels != 3 {
            return Err(Error::usage(format!(
                "channels = {} (must be 1 or 3)",
                self.channels
            )));
        }
        if self.lenses.0 == 0 || self.lenses.1 == 0 {
            return Err(Error::usage("lens counts must be at least 1"));
        }
        if self.shifts.is_empty() || self.shifts.len() > 16 {
            return Err(Error::usage(format!(
                "{} shifts given: a core selects among 1..=16",
                self.shifts.len()
            )));
        }
        match self.model {
            Model::Float => {
                return Err(Error::usage(
                    "the float model is the accuracy yardstick and is never synthesised: use exact or lut",
                ))
            }
            Model::Lut { frac_bits } => {
                Model::frac_bits_in_range(frac_bits.into(), &format!("frac-bits = {frac_bits}"))
                    .map_err(Error::usage)?;
            }
            _ => {}
        }
        if self.interp == Interp::Linear && self.model == Model::Exact && self.m > 11 {
            return Err(Error::DoesNotFit(format!(
                "exact linear keeps 16-bit row sums (510·m² ≤ 65535) and a 24-bit 4m⁴ sum: m = {} \
                 exceeds 11 (use --model lut or a smaller m)",
                self.m
            )));
        }
        Ok(())
    }
}

/// The core's fixed timing, derived from its plan.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CoreTiming {
    /// Horizontal lead (steps).
    pub dh: usize,
    /// Vertical lead (rows).
    pub dv: usize,
    /// Least idle cycles between the last pixel of a line and the next line.
    pub min_line_idle: usize,
    /// Least idle lines between frames: none. The next frame's first line may
    /// follow the last line one line period later (like any line); the stage
    /// outputs the previous frame's last `dv` rows at the next frame's row
    /// starts while writing it (paced at the last measured line period until
    /// it arrives), so a regular input gives a regular output.
    pub min_frame_idle_lines: usize,
    /// Cycles from input pixel `(x, y + dv)` to output pixel `(x, y)`: an input
    /// sampled at clock edge `n` shows at the output after edge `n + L`.
    pub pixel_latency: usize,
}

impl CoreTiming {
    /// Cycles from input pixel `(x, y)` to output pixel `(x, y)` for a regular
    /// input with `line_period` cycles per line.
    pub fn latency_cycles(&self, line_period: usize) -> usize {
        self.dv * line_period + self.pixel_latency
    }
    /// Least idle cycles after a frame's last pixel for that line period.
    pub fn min_frame_idle(&self, line_period: usize) -> usize {
        self.min_frame_idle_lines * line_period
    }
}

/// Plans and timing for a configuration, without building the hardware.
pub fn plan(cfg: &CoreConfig) -> Result<(HPlan, VPlan, CoreTiming)> {
    plan_for(cfg, "the core refocus_core", "--shifts")
}

/// [`plan`], its refusals naming `design` (the core, or a board top's core) and
/// the parameter `param` that sets its shifts.
pub fn plan_for(cfg: &CoreConfig, design: &str, param: &str) -> Result<(HPlan, VPlan, CoreTiming)> {
    plan_on(cfg, crate::device::DEFAULT, design, param)
}

/// [`plan_for`] on the part `dev` (its block RAM is the budget the row banks
/// are refused against).
pub fn plan_on(
    cfg: &CoreConfig,
    dev: &Device,
    design: &str,
    param: &str,
) -> Result<(HPlan, VPlan, CoreTiming)> {
    cfg.validate()?;
    if cfg.interp == Interp::Linear {
        design_weight_parity(cfg.m, &cfg.shifts, cfg.anchor, design)?;
    }
    let (m, a, i) = (cfg.m, cfg.anchor, cfg.interp);
    let hp = HPlan::with_interp(m, cfg.lenses.0, &cfg.shifts, i, a)?;
    let vp = VPlan::with_interp(m, cfg.lenses.1, cfg.width(), &cfg.shifts, i, a)?;
    if cfg.width() + hp.dh > 4095 || cfg.height() + vp.dv > 4095 {
        return Err(Error::DoesNotFit(format!(
            "{design}: {} x {} plus the filter leads ({} columns, {} rows) exceeds the 12-bit counters; change --lenses or {param}",
            cfg.width(),
            cfg.height(),
            hp.dh,
            vp.dv
        )));
    }
    let bram = bram_estimate(&vp, cfg);
    let cap = dev.capacity.ramb16;
    if bram > cap as f64 {
        let fits = largest_fitting_shift(cfg, cap);
        return Err(Error::DoesNotFit(format!(
            "{design} does not fit: its row banks need about {bram:.1} {} ({} channel(s), banks of {:?} rows of {} words); the {} has {cap}. {}",
            dev.bram_name(),
            cfg.channels,
            vp.slots,
            vp.width,
            dev.name,
            match fits {
                Some(a) => format!("The largest shift of this sign that fits is {a}: change {param}."),
                None => format!("No shift of this sign fits: change {param} or --lenses."),
            }
        )));
    }
    let timing = CoreTiming {
        dh: hp.dh,
        dv: vp.dv,
        min_line_idle: hp.dh,
        min_frame_idle_lines: 0,
        pixel_latency: hp.dh + pipes(cfg).0 + pipes(cfg).1,
    };
    Ok((hp, vp, timing))
}

/// Pipeline lengths `(horizontal, vertical)` of the channels for `cfg.interp`.
pub fn pipes(cfg: &CoreConfig) -> (usize, usize) {
    match cfg.interp {
        Interp::Nearest => (H_PIPE, V_PIPE),
        Interp::Linear => (H_PIPE_LIN, V_PIPE_LIN),
    }
}

/// 18 Kb block RAMs of the default part ([`crate::device::DEFAULT`]), for the
/// callers that plan without a board.
pub const DEFAULT_RAMB16: usize = crate::device::DEFAULT.capacity.ramb16;

/// Block RAM the row banks take, in RAMB16 equivalents: each bank is packed in
/// RAMB8BWER halves (1024 × 9 or 512 × 18), as Yosys and XST map them.
/// Linear banks are two halves (even / odd slots) of half the words each.
pub fn bram_estimate(vp: &VPlan, cfg: &CoreConfig) -> f64 {
    let bits = match cfg.interp {
        Interp::Nearest if matches!(cfg.model, Model::Exact) => 12,
        Interp::Nearest => 8,
        Interp::Linear => lin_word_bits(cfg.m, cfg.model),
    };
    let per_half = if bits > 9 { 512 } else { 1024 };
    let parts = if cfg.interp == Interp::Linear { 2 } else { 1 };
    let halves: usize = vp
        .bank_words()
        .iter()
        .map(|w| parts * (w / parts).div_ceil(per_half))
        .sum();
    (halves * cfg.channels) as f64 / 2.0
}

/// The largest `|a'|` of the sign of the config's extreme shift whose banks fit.
fn largest_fitting_shift(cfg: &CoreConfig, cap: usize) -> Option<i64> {
    let worst = *cfg.shifts.iter().max_by_key(|a| a.abs())?;
    let sign = if worst < 0 { -1 } else { 1 };
    let mut best = None;
    for mag in 0..=worst.abs() {
        let a = sign * mag;
        let vp = VPlan::with_interp(
            cfg.m,
            cfg.lenses.1,
            cfg.width(),
            &[a],
            cfg.interp,
            cfg.anchor,
        )
        .ok()?;
        if bram_estimate(&vp, cfg) <= cap as f64 {
            best = Some(a);
        }
    }
    best
}

/// The refocusing core; `DW = 8·C` is the pixel bus width.
#[derive(LogicBlock)]
pub struct RefocusCore<const DW: usize> {
    pub clock: Signal<In, Clock>,
    pub reset: Signal<In, Bit>,
    pub in_valid: Signal<In, Bit>,
    pub in_sof: Signal<In, Bit>,
    pub in_data: Signal<In, Bits<DW>>,
    pub shift_sel: Signal<In, Bits<4>>,
    pub out_valid: Signal<Out, Bit>,
    pub out_sof: Signal<Out, Bit>,
    pub out_data: Signal<Out, Bits<DW>>,
    iv: DFF<Bit>,
    isof: DFF<Bit>,
    idata: DFF<Bits<WORD>>,
    inw: Resize<DW, WORD>,
    outw: Resize<WORD, DW>,
    hctl: HCtl,
    vctl: VCtl,
    /// Nearest channels, or (linear) none and `lchan` instead.
    chan: Vec<Channel>,
    lchan: Vec<LinChannel>,
    cat: Signal<Local, Bits<WORD>>,
    c_off: Vec<Constant<Bits<5>>>,
    c_last: Vec<Constant<Bit>>,
    c_zero: Constant<Bits<WORD>>,
    _nch: usize,
    _nlin: usize,
    /// 1 if `chan` (`lchan`) is not empty: its first channel starts the byte chain.
    _nch1: usize,
    _nlin1: usize,
    _timing: CoreTiming,
}

impl<const DW: usize> RefocusCore<DW> {
    pub fn new(cfg: &CoreConfig) -> Result<Self> {
        assert_eq!(DW, 8 * cfg.channels, "bus width must be 8 x channels");
        let (hp, vp, timing) = plan(cfg)?;
        let c = cfg.channels;
        let lin = cfg.interp == Interp::Linear;
        let (hpipe, vpipe) = pipes(cfg);
        let (nch, nlin) = if lin { (0, c) } else { (c, 0) };
        Ok(RefocusCore {
            clock: Default::default(),
            reset: Default::default(),
            in_valid: Default::default(),
            in_sof: Default::default(),
            in_data: Default::default(),
            shift_sel: Default::default(),
            out_valid: Default::default(),
            out_sof: Default::default(),
            out_data: Default::default(),
            iv: Default::default(),
            isof: Default::default(),
            idata: Default::default(),
            inw: Default::default(),
            outw: Default::default(),
            hctl: HCtl::new(&hp, hpipe),
            vctl: VCtl::new(&vp, vpipe),
            chan: (0..nch)
                .map(|_| Channel::new(&hp, &vp, cfg.model))
                .collect::<Result<_>>()?,
            lchan: (0..nlin)
                .map(|_| LinChannel::new(&hp, &vp, cfg.model))
                .collect::<Result<_>>()?,
            // Channel 0 (R) is the top byte of the bus.
            cat: Default::default(),
            c_off: (0..c)
                .map(|i| Constant::new(((8 * (c - 1 - i)) as u64).into()))
                .collect(),
            c_last: (0..c).map(|i| Constant::new(i == c - 1)).collect(),
            c_zero: Constant::new(0.into()),
            _nch: nch,
            _nlin: nlin,
            _nch1: nch.min(1),
            _nlin1: nlin.min(1),
            _timing: timing,
        })
    }
    pub fn timing(&self) -> &CoreTiming {
        &self._timing
    }
    /// Cycles from input pixel `(x, y)` to output pixel `(x, y)` at `line_period`.
    pub fn latency_cycles(&self, line_period: usize) -> usize {
        self._timing.latency_cycles(line_period)
    }
}

impl<const DW: usize> Logic for RefocusCore<DW> {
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
        self.vctl.hsel.next = self.hctl.sel.val();
        self.cat.next = self.c_zero.val();
        for c in 0..self._nch {
            self.chan[c].clock.next = self.clock.val();
            self.chan[c].data_in.next = self
                .idata
                .q
                .val()
                .get_bits::<8>(self.c_off[c].val().index());
            self.chan[c].h_step.next = self.hctl.step.val();
            self.chan[c].h_first.next = self.hctl.first.val();
            self.chan[c].h_sel.next = self.hctl.sel.val();
            self.chan[c].h_u.next = self.hctl.u.val();
            self.chan[c].h_s.next = self.hctl.s.val();
            self.chan[c].v_step.next = self.vctl.step.val();
            self.chan[c].v_we.next = self.vctl.we.val();
            self.chan[c].v_kcol.next = self.vctl.kcol.val();
            self.chan[c].v_wkcol.next = self.vctl.wkcol.val();
            self.chan[c].v_vrow.next = self.vctl.vrow.val();
            self.chan[c].v_row_done.next = self.vctl.row_done.val();
            self.chan[c].v_advance.next = self.vctl.advance.val();
            self.chan[c].v_nphase.next = self.vctl.nphase.val();
            self.chan[c].v_nlens.next = self.vctl.nlens.val();
            self.chan[c].v_frame_start.next = self.vctl.frame_start.val();
            self.chan[c].v_rinit.next = self.vctl.rinit.val();
            self.chan[c].v_frame_reset.next = self.vctl.frame_reset.val();
            self.chan[c].v_sel.next = self.vctl.sel.val();
            if self.c_last[c].val() {
                self.cat.next = self.chan[c].cat_out.val();
            }
        }
        for c in 0..self._nlin {
            self.lchan[c].clock.next = self.clock.val();
            self.lchan[c].data_in.next = self
                .idata
                .q
                .val()
                .get_bits::<8>(self.c_off[c].val().index());
            self.lchan[c].h_step.next = self.hctl.step.val();
            self.lchan[c].h_first.next = self.hctl.first.val();
            self.lchan[c].h_sel.next = self.hctl.sel.val();
            self.lchan[c].h_u.next = self.hctl.u.val();
            self.lchan[c].h_s.next = self.hctl.s.val();
            self.lchan[c].v_step.next = self.vctl.step.val();
            self.lchan[c].v_we.next = self.vctl.we.val();
            self.lchan[c].v_kcol.next = self.vctl.kcol.val();
            self.lchan[c].v_wkcol.next = self.vctl.wkcol.val();
            self.lchan[c].v_vrow.next = self.vctl.vrow.val();
            self.lchan[c].v_row_done.next = self.vctl.row_done.val();
            self.lchan[c].v_advance.next = self.vctl.advance.val();
            self.lchan[c].v_nphase.next = self.vctl.nphase.val();
            self.lchan[c].v_nlens.next = self.vctl.nlens.val();
            self.lchan[c].v_phase.next = self.vctl.phase.val();
            self.lchan[c].v_frame_start.next = self.vctl.frame_start.val();
            self.lchan[c].v_rinit.next = self.vctl.rinit.val();
            self.lchan[c].v_frame_reset.next = self.vctl.frame_reset.val();
            self.lchan[c].v_sel.next = self.vctl.sel.val();
            if self.c_last[c].val() {
                self.cat.next = self.lchan[c].cat_out.val();
            }
        }
        for c in 0..self._nch1 {
            self.chan[c].cat_in.next = self.c_zero.val();
        }
        for c in 1..self._nch {
            self.chan[c].cat_in.next = self.chan[c - 1].cat_out.val();
        }
        for c in 0..self._nlin1 {
            self.lchan[c].cat_in.next = self.c_zero.val();
        }
        for c in 1..self._nlin {
            self.lchan[c].cat_in.next = self.lchan[c - 1].cat_out.val();
        }
        self.outw.din.next = self.cat.val();
        self.out_data.next = self.outw.dout.val();
        self.out_valid.next = self.vctl.out_valid.val();
        self.out_sof.next = self.vctl.out_sof.val();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn too_large_shift_is_refused_with_the_numbers() {
        let mut cfg = CoreConfig::paper();
        cfg.shifts = vec![-40];
        match plan(&cfg) {
            Err(Error::DoesNotFit(msg)) => {
                assert!(
                    msg.contains("RAMB16") && msg.contains("largest shift"),
                    "{msg}"
                );
            }
            other => panic!("expected DoesNotFit, got {other:?}"),
        }
    }

    #[test]
    fn paper_config_fits() {
        // Centre halves the vertical lead: the views reach ±(m − 1)·a'/2 = ±10
        // around the output instead of 0 … 20.
        for (anchor, dv) in [(Anchor::First, 20), (Anchor::Centre, 10)] {
            let cfg = CoreConfig {
                anchor,
                ..CoreConfig::paper()
            };
            let (_, vp, t) = plan(&cfg).unwrap();
            assert!(bram_estimate(&vp, &cfg) < 116.0);
            assert_eq!(t.dv, dv, "{anchor}");
        }
    }
}
