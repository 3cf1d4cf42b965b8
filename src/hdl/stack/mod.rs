//! The focal-stack core (SPEC §11): `K` refocusing slices of one input stream
//! in lockstep, their focus measures, the per-pixel argmax (ties → lower
//! index) and the all-in-focus composite, bit-exact to
//! [`crate::reference::stack`].
//!
//! Shared by all slices: the input registers, the horizontal and vertical
//! control ([`super::core::hfir::HCtl`], [`super::core::vfir::VCtl`] built from the plan of
//! the whole shift list, so every slice has the same leads and comes out in
//! the same cycle), the product ROM and horizontal delay line of each channel
//! and tap 0's hold ([`hshare::HShared`]: each slice's taps read their own
//! positions of the one line), and the focus-stage control ([`focus::FCtl`]).
//! Per slice: the hold registers of taps `1..m` and the adder tree
//! (`hshare`), the vertical row banks (sized for that slice's shift at the
//! shared lead, [`slice_vplan`], in [`slice::VSlices`]), the focus measure's
//! row buffers and the pixel delay ([`focus::FocusSlice`]).
//!
//! With `--interp linear` (SPEC §9) the controls are built with the linear
//! pipes and each slice is a [`lin::LinSlice`]: per channel the single core's
//! `HLin` and `VLinChan`, from the slice's own plans ([`slice_hplan`],
//! [`slice_vplan`]); the focus and selection stages are the same.
//!
//! Blocks: [`hshare`], [`slice`], [`lin`], [`focus`], [`select`], [`delay`], [`top`];
//! the plan is here, the resource budget in [`budget`].

pub mod budget;
pub mod delay;
pub mod expected;
pub mod focus;
pub mod focus_ctl;
pub mod hshare;
pub mod lin;
pub mod select;
pub mod slice;
pub mod top;

pub use budget::*;

use super::core::plan::{sub_src, HPlan, VPlan};
use super::core::{bram_estimate, CoreConfig};
use crate::device::{Device, Family};
use crate::error::{Error, Result};
use crate::reference::focus::MAX_RADIUS;
use crate::reference::{Anchor, Interp, Model};

/// `n` default signals (or blocks): the blocks' flat vectors.
fn sigs<T: Default>(n: usize) -> Vec<T> {
    (0..n).map(|_| T::default()).collect()
}

/// Name of the exported stack core.
pub const STACK_TOP: &str = "refocus_stack";
/// Most slices: the 4-bit view select shows the composite, the depth or one slice.
pub const MAX_STACK_SLICES: usize = 14;

/// Generation-time parameters of a stack core.
#[derive(Clone, Debug, PartialEq)]
pub struct StackHwConfig {
    pub m: usize,
    pub lenses: (usize, usize),
    pub channels: usize,
    /// The slices' shifts, in depth-index order.
    pub shifts: Vec<i64>,
    pub model: Model,
    pub interp: Interp,
    /// Focus window radius (`(2r+1)²`).
    pub radius: usize,
}

impl StackHwConfig {
    pub fn width(&self) -> usize {
        self.m * self.lenses.0
    }
    pub fn height(&self) -> usize {
        self.m * self.lenses.1
    }
    /// The refocusing core these slices are built from (all shifts, one plan).
    pub fn core(&self) -> CoreConfig {
        CoreConfig {
            m: self.m,
            lenses: self.lenses,
            channels: self.channels,
            shifts: self.shifts.clone(),
            model: self.model,
            interp: self.interp,
            // The hardware stack is eq. 13's (`first`) for now: its slices share
            // view 0's hold and delay line (`hshare`), which only `first` makes
            // independent of the shift. `generate` refuses `centre` for it.
            anchor: Anchor::First,
        }
    }
}

/// What the stack core's view select (`shift_sel`, sampled at `in_sof`) shows.
pub fn view_name(view: usize, shifts: &[i64]) -> String {
    match view {
        0 => "all-in-focus".into(),
        1 => "depth index (in every byte)".into(),
        v if v - 2 < shifts.len() => format!("slice {} (a' = {})", v - 2, shifts[v - 2]),
        _ => "all-in-focus (unused view)".into(),
    }
}

/// Fixed timing of a stack core.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct StackTiming {
    /// Vertical lead of the slices (rows).
    pub dv: usize,
    /// Rows the focus window adds (`r + 1`).
    pub focus_rows: usize,
    pub min_line_idle: usize,
    /// Least idle after a frame, in line periods.
    pub min_frame_idle_lines: usize,
    /// Cycles from input pixel `(x, y + dv + r + 1)` to output pixel `(x, y)`.
    pub pixel_latency: usize,
}

impl StackTiming {
    pub fn latency_cycles(&self, line_period: usize) -> usize {
        (self.dv + self.focus_rows) * line_period + self.pixel_latency
    }
}

/// Cycles from a slice pixel to its focus measure and delayed pixel (see `focus`).
pub const FOCUS_PIPE: usize = 5;

/// The vertical plan of slice `j`: the shared plan's lead and its own shift's
/// taps, with banks only as deep as that shift needs at that lead.
pub fn slice_vplan(shared: &VPlan, j: usize) -> VPlan {
    let (m, n) = (shared.m, shared.lenses);
    let h = m * n;
    let a = shared.shifts[j];
    let taps = shared.taps[j].clone();
    let nt = taps.len();
    let mut slots = vec![1usize; m];
    let mut last_use = vec![None::<usize>; h];
    for r in 0..h {
        for t in 0..nt {
            let s = sub_src(r, t, m, a, n, shared.interp, shared.anchor);
            last_use[s] = Some(last_use[s].map_or(r, |x: usize| x.max(r)));
        }
    }
    for (row, lu) in last_use.iter().enumerate() {
        if let Some(r) = lu {
            let g = m - 1 - row % m;
            // Same rule as `VPlan`: row `row` is overwritten at row time
            // `row + m·slots`, last read at `r + dv`.
            let need = (r + shared.dv - row) / m + 1;
            slots[g] = slots[g].max(need);
        }
    }
    if shared.interp == Interp::Linear {
        // `vlin`'s bank halves: an even slot count, as `VPlan` makes it.
        for s in slots.iter_mut() {
            *s = s.div_ceil(2).max(1) * 2;
        }
    }
    VPlan {
        shifts: vec![a],
        taps: vec![taps],
        slots,
        ..shared.clone()
    }
}

/// The horizontal plan of slice `j` alone: the shared plan's lead and delay
/// line (so its positions and the shared control stay valid), shift `j`'s taps.
/// A linear slice's [`super::core::hlin::HLin`] is built from it (shift select 0).
pub fn slice_hplan(shared: &HPlan, j: usize) -> HPlan {
    HPlan {
        shifts: vec![shared.shifts[j]],
        taps: vec![shared.taps[j].clone()],
        pos_event: vec![shared.pos_event[j].clone()],
        pos_start: vec![shared.pos_start[j].clone()],
        ..shared.clone()
    }
}

/// The checked plan of a stack core.
#[derive(Clone, Debug)]
pub struct StackPlan {
    pub hp: HPlan,
    /// The shared vertical plan (lead and control).
    pub vp: VPlan,
    /// One per slice.
    pub slices: Vec<VPlan>,
    /// Pipelines `(horizontal, vertical)` of the slices' stages for the interp.
    pub pipes: (usize, usize),
    pub timing: StackTiming,
    pub bram: StackBram,
    pub lut_estimate: usize,
}

/// Plans a stack core; refusals name the stack core and the parameter to change.
pub fn plan(cfg: &StackHwConfig) -> Result<StackPlan> {
    plan_on(cfg, crate::device::DEFAULT)
}

/// [`plan`] against the capacities of `dev` (block RAM, LUTs, multipliers).
/// The LUT estimate counts LUT6; on a LUT4 part it is compared with half the
/// LUT4s (a conservative LUT6 equivalent until nextpnr's counts replace it).
pub fn plan_on(cfg: &StackHwConfig, dev: &Device) -> Result<StackPlan> {
    let name = "the stack core refocus_stack";
    if cfg.shifts.is_empty() || cfg.shifts.len() > MAX_STACK_SLICES {
        return Err(Error::usage(format!(
            "{name} takes 1..={MAX_STACK_SLICES} slices (a 4-bit view select: composite, depth, each slice), got {}; change --stack",
            cfg.shifts.len()
        )));
    }
    if cfg.radius > MAX_RADIUS {
        return Err(Error::usage(format!(
            "{name}: focus radius {} is out of range 0..={MAX_RADIUS}; change --focus-radius",
            cfg.radius
        )));
    }
    let core = cfg.core();
    core.validate()?;
    let mut uniq = cfg.shifts.clone();
    uniq.sort_unstable();
    uniq.dedup();
    if uniq.len() != cfg.shifts.len() {
        return Err(Error::usage(format!("{name}: the --stack shifts repeat")));
    }
    // Leads and the 12-bit counters, as the core checks them (no BRAM check:
    // the stack's banks are per slice, counted below).
    let (m, i, a) = (cfg.m, cfg.interp, core.anchor);
    let hp = HPlan::with_interp(m, cfg.lenses.0, &cfg.shifts, i, a)?;
    let vp = VPlan::with_interp(m, cfg.lenses.1, cfg.width(), &cfg.shifts, i, a)?;
    let (w, h) = (cfg.width(), cfg.height());
    let r = cfg.radius;
    if w + hp.dh > 4095 || h + vp.dv + r + 1 > 4095 || w + r > 4095 {
        return Err(Error::DoesNotFit(format!(
            "{name}: {w} x {h} plus the leads ({} columns, {} + {} rows) exceeds the 12-bit counters; change --lenses or --stack",
            hp.dh,
            vp.dv,
            r + 1
        )));
    }
    let slices: Vec<VPlan> = (0..cfg.shifts.len()).map(|j| slice_vplan(&vp, j)).collect();
    let one = CoreConfig {
        shifts: vec![0],
        ..core.clone()
    };
    let banks: Vec<f64> = slices.iter().map(|s| bram_estimate(s, &one)).collect();
    let focus_halves = ram_halves(w, 8)
        + ram_halves((2 * r + 1) * w, 9)
        + ram_halves(w, col_bits(r))
        + ram_halves((r + 1) * w, 8 * cfg.channels);
    let focus = focus_halves as f64 / 2.0;
    let k = cfg.shifts.len();
    let hrom = match cfg.interp {
        Interp::Linear => (cfg.channels * hlin_rom_halves(cfg.m, cfg.model)) as f64 / 2.0,
        Interp::Nearest => 0.0,
    };
    let total = banks.iter().sum::<f64>() + k as f64 * (focus + hrom);
    let bram = StackBram {
        banks,
        focus,
        hrom,
        total,
    };
    let bcap = dev.capacity.ramb16;
    if total > bcap as f64 {
        let roms = if hrom > 0.0 {
            format!(", product ROMs {hrom:.1} per slice")
        } else {
            String::new()
        };
        return Err(Error::DoesNotFit(format!(
            "{name} does not fit: {k} slices need about {total:.1} {} (row banks {:.1}, focus rows and pixel delay {:.1} per slice{roms}); the {} has {bcap}. Change --stack (fewer or smaller shifts), --channels, --focus-radius or --lenses",
            dev.bram_name(),
            bram.banks.iter().sum::<f64>(),
            focus,
            dev.name
        )));
    }
    let luts = lut_estimate(cfg);
    let cap = match dev.kind {
        Family::Spartan6 => dev.capacity.lut,
        Family::Ecp5 => dev.capacity.lut / 2,
    };
    if luts > cap {
        return Err(Error::DoesNotFit(format!(
            "{name} does not fit: {k} slices x {} channel(s) need about {luts} LUT6 (estimate); the {} has {cap}{}. Change --stack or --channels",
            cfg.channels,
            dev.name,
            if dev.kind == Family::Ecp5 { " LUT6 equivalents (half its LUT4)" } else { "" }
        )));
    }
    let dsp = dsp_estimate(cfg);
    let dcap = dev.capacity.dsp;
    if dsp > dcap {
        return Err(Error::DoesNotFit(format!(
            "{name} does not fit: {k} linear exact slices x {} channel(s) need {dsp} {} ({} each); the {} has {dcap}. Change --stack, --channels or --model",
            cfg.channels,
            dev.dsp_name(),
            2 * cfg.m + 4,
            dev.name
        )));
    }
    let focus_rows = r + 1;
    let pipes = crate::hdl::core::pipes(&core);
    let timing = StackTiming {
        dv: vp.dv,
        focus_rows,
        // The focus stage runs `r` steps past each line's last pixel.
        min_line_idle: hp.dh.max(r + 2),
        min_frame_idle_lines: vp.dv.max(focus_rows + 1),
        pixel_latency: hp.dh + pipes.0 + pipes.1 + r + FOCUS_PIPE + k + 1,
    };
    Ok(StackPlan {
        hp,
        vp,
        slices,
        pipes,
        timing,
        bram,
        lut_estimate: luts,
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::shift::src_index;

    #[test]
    fn slice_banks_reproduce_srcv_at_the_shared_lead() {
        for m in [2usize, 3, 5, 6] {
            for n in [1usize, 2, 4] {
                let shifts: Vec<i64> = vec![-2 * m as i64, -1, 0, 3, m as i64 + 1];
                let vp = VPlan::new(m, n, 4, &shifts, Anchor::First).unwrap();
                for (j, &a) in shifts.iter().enumerate() {
                    let sp = slice_vplan(&vp, j);
                    assert!(sp.slots.iter().zip(&vp.slots).all(|(a, b)| a <= b));
                    let got = sp.simulate_sources(0).unwrap();
                    for (r, taps) in got.iter().enumerate() {
                        for (g, &row) in taps.iter().enumerate() {
                            assert_eq!(
                                row,
                                src_index(r, g, m, a, n, Anchor::First),
                                "m={m} n={n} a={a}"
                            );
                        }
                    }
                }
            }
        }
    }

    /// SPEC §9's two source rows of output row `k`, view `i`: lenses `j` and
    /// `j + 1` with `j = ⌊(2(k + i·a') − (m − 1)) / 2m⌋`, clamped.
    fn spec9_rows(k: usize, i: usize, m: usize, a: i64, n: usize) -> [usize; 2] {
        let (m_, i_) = (m as i64, i as i64);
        let p = 2 * (k as i64 + i_ * a) - (m_ - 1);
        let j = p.div_euclid(2 * m_);
        let row = |l: i64| ((m_ - 1 - i_) + m_ * l.clamp(0, n as i64 - 1)) as usize;
        [row(j), row(j + 1)]
    }

    /// Linear slices: banks no larger than the shared plan's, an even slot
    /// count (vlin's halves), and the replayed schedule (which also checks
    /// that a bank's two reads hit different halves or one slot) reads SPEC
    /// §9's rows at the shared lead.
    #[test]
    fn linear_slice_banks_reproduce_spec9_rows_at_the_shared_lead() {
        for m in [2usize, 3, 5, 6] {
            for n in [1usize, 2, 4] {
                let shifts: Vec<i64> = vec![-2 * m as i64, -3, -1, 0, 2, m as i64 + 1];
                let vp =
                    VPlan::with_interp(m, n, 4, &shifts, Interp::Linear, Anchor::First).unwrap();
                for (j, &a) in shifts.iter().enumerate() {
                    let sp = slice_vplan(&vp, j);
                    assert!(sp.slots.iter().zip(&vp.slots).all(|(a, b)| a <= b));
                    assert!(sp.slots.iter().all(|s| s % 2 == 0), "{:?}", sp.slots);
                    let got = sp.simulate_sources(0).unwrap();
                    assert_eq!(got.len(), m * n);
                    for (r, taps) in got.iter().enumerate() {
                        assert_eq!(taps.len(), 2 * m);
                        for i in 0..m {
                            let want = spec9_rows(r, i, m, a, n);
                            assert_eq!([taps[i], taps[m + i]], want, "m={m} n={n} a={a} r={r}");
                        }
                    }
                }
            }
        }
    }

    /// Linear exact slices past the DSP48A1, and linear RGB slices past the
    /// LUT estimate, are refused with the numbers; the same stack nearest, or
    /// fewer slices, plans.
    #[test]
    fn linear_refusals() {
        let cfg = StackHwConfig {
            m: 6,
            lenses: (8, 6),
            channels: 1,
            shifts: vec![-2, 0, 2, 4],
            model: Model::Exact,
            interp: Interp::Linear,
            radius: 1,
        };
        match plan(&cfg) {
            Err(Error::DoesNotFit(msg)) => {
                assert!(
                    msg.contains("64 DSP48A1 (16 each)") && msg.contains("58"),
                    "{msg}"
                )
            }
            other => panic!("expected DoesNotFit, got {other:?}"),
        }
        let three = StackHwConfig {
            shifts: vec![-2, 0, 2],
            ..cfg.clone()
        };
        assert_eq!(plan(&three).unwrap().pipes, (8, 9));
        let near = StackHwConfig {
            interp: Interp::Nearest,
            ..cfg
        };
        assert_eq!(plan(&near).unwrap().pipes, (6, 9));
        let rgb = StackHwConfig {
            channels: 3,
            shifts: vec![0, 2],
            model: Model::Lut { frac_bits: 4 },
            ..three
        };
        match plan(&rgb) {
            Err(Error::DoesNotFit(msg)) => {
                assert!(msg.contains("34800 LUT6") && msg.contains("27288"), "{msg}")
            }
            other => panic!("expected DoesNotFit, got {other:?}"),
        }
        assert!(plan(&StackHwConfig {
            shifts: vec![2],
            ..rgb
        })
        .is_ok());
    }

    /// The linear budget counts what Yosys maps (m = 6 mono lut F = 4,
    /// a' ∈ {−2, 0, 2}: 87.0 RAMB16 eq. at 720p, 27.0 at 144 × 96).
    #[test]
    fn linear_bram_matches_yosys() {
        for (lenses, yosys) in [((190, 120), 87.0), ((24, 16), 27.0)] {
            let cfg = StackHwConfig {
                m: 6,
                lenses,
                channels: 1,
                shifts: vec![-2, 0, 2],
                model: Model::Lut { frac_bits: 4 },
                interp: Interp::Linear,
                radius: 3,
            };
            let p = plan(&cfg).unwrap();
            assert_eq!((p.bram.hrom, p.bram.total), (1.0, yosys));
        }
        assert_eq!(hlin_rom_halves(6, Model::Exact), 2);
    }

    #[test]
    fn ram_shapes() {
        assert_eq!(ram_halves(1140, 8), 2);
        assert_eq!(ram_halves(1024, 9), 1);
        assert_eq!(ram_halves(512, 36), 2);
        assert_eq!(col_bits(3), 12);
    }
}
