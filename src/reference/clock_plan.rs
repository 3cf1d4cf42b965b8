//! Spartan-6 clock plan: from the Atlys 100 MHz oscillator to the pixel clock (×1),
//! the 2× gearbox clock and the 10× serial clock (SPEC §6).
//!
//! Chain: `DCM_CLKGEN` (CLKFX = f_in · M / D) → `PLL_BASE` (VCO = f_dcm · MULT /
//! DIVCLK) → CLKOUT0 = VCO / O (serial, to BUFPLL), CLKOUT1 = VCO / 5O (2×, BUFG),
//! CLKOUT2 = VCO / 10O (pixel, BUFG). The search also reports the best plan through
//! the PLL alone, which cannot make 74.25 MHz from 100 MHz exactly.
//!
//! Limits for the −3 speed grade (DS162, Spartan-6 DC and switching characteristics;
//! the PLL and DCM_CLKGEN input/VCO figures as also tabulated in LiteX
//! `litex/soc/cores/clock/xilinx_s6.py`, speedgrade −3):
//! - PLL_BASE: CLKIN 19–540 MHz, VCO 400–1080 MHz, DIVCLK_DIVIDE 1–52,
//!   CLKFBOUT_MULT 1–64, CLKOUTn_DIVIDE 1–128; phase-detector input ≥ 19 MHz. We cap
//!   the phase-detector frequency at 400 MHz (at or below the DS162 maximum; the plan
//!   found uses 33.75 MHz).
//! - DCM_CLKGEN: CLKIN 0.5–375 MHz, CLKFX_MULTIPLY 2–256, CLKFX_DIVIDE 1–256,
//!   CLKFX 5–375 MHz.
//! - BUFPLL / OSERDES2 at 5:1 SDR: at most 1080 MHz (−3), i.e. 1080 Mb/s per lane;
//!   720p needs 742.5 Mb/s.

use crate::device::Limits;

/// Spartan-6 speed grade −3 (XC6SLX45-3CSG324 on the Atlys): the device
/// description's ([`crate::device::XC6SLX45`]).
pub const SPARTAN6_M3: Limits = crate::device::XC6SLX45.clock;

/// One clock plan.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ClockPlan {
    pub input_mhz: f64,
    /// DCM_CLKGEN (CLKFX_MULTIPLY, CLKFX_DIVIDE), or `None` when the PLL takes the
    /// oscillator directly.
    pub dcm: Option<(u32, u32)>,
    pub divclk: u32,
    pub mult: u32,
    /// CLKOUT0 divide (serial); CLKOUT1 = 5×, CLKOUT2 = 10× this.
    pub out_div: u32,
    pub target_mhz: f64,
}

impl ClockPlan {
    pub fn pll_in_mhz(&self) -> f64 {
        match self.dcm {
            Some((m, d)) => self.input_mhz * m as f64 / d as f64,
            None => self.input_mhz,
        }
    }
    pub fn pfd_mhz(&self) -> f64 {
        self.pll_in_mhz() / self.divclk as f64
    }
    pub fn vco_mhz(&self) -> f64 {
        self.pfd_mhz() * self.mult as f64
    }
    pub fn serial_mhz(&self) -> f64 {
        self.vco_mhz() / self.out_div as f64
    }
    pub fn pixel2x_mhz(&self) -> f64 {
        self.vco_mhz() / (5 * self.out_div) as f64
    }
    pub fn pixel_mhz(&self) -> f64 {
        self.vco_mhz() / (10 * self.out_div) as f64
    }
    /// Pixel clock error relative to the target, in parts per million (relative to an
    /// ideal oscillator: the Atlys crystal's own tolerance comes on top).
    pub fn ppm(&self) -> f64 {
        (self.pixel_mhz() / self.target_mhz - 1.0) * 1e6
    }
    /// The ratio pixel/input as an exact fraction (numerator, denominator).
    pub fn ratio(&self) -> (u64, u64) {
        let (m, d) = self.dcm.unwrap_or((1, 1));
        let num = m as u64 * self.mult as u64;
        let den = d as u64 * self.divclk as u64 * 10 * self.out_div as u64;
        let g = gcd(num, den);
        (num / g, den / g)
    }

    /// Human-readable plan (used by `refocus-hdl clocks`).
    pub fn describe(&self) -> String {
        let mut s = String::new();
        s.push_str(&format!("input            {:.6} MHz\n", self.input_mhz));
        if let Some((m, d)) = self.dcm {
            s.push_str(&format!(
                "DCM_CLKGEN       CLKFX_MULTIPLY = {m}, CLKFX_DIVIDE = {d}  ->  CLKFX {:.6} MHz\n",
                self.pll_in_mhz()
            ));
        }
        s.push_str(&format!(
            "PLL_BASE         DIVCLK_DIVIDE = {}, CLKFBOUT_MULT = {}  ->  PFD {:.6} MHz, VCO {:.6} MHz\n",
            self.divclk,
            self.mult,
            self.pfd_mhz(),
            self.vco_mhz()
        ));
        s.push_str(&format!(
            "  CLKOUT0 /{:<3}   serial (BUFPLL, OSERDES2 5:1)  {:.6} MHz\n",
            self.out_div,
            self.serial_mhz()
        ));
        s.push_str(&format!(
            "  CLKOUT1 /{:<3}   pixel x2 (BUFG, gearbox)       {:.6} MHz\n",
            5 * self.out_div,
            self.pixel2x_mhz()
        ));
        s.push_str(&format!(
            "  CLKOUT2 /{:<3}   pixel (BUFG)                   {:.6} MHz\n",
            10 * self.out_div,
            self.pixel_mhz()
        ));
        let (n, d) = self.ratio();
        s.push_str(&format!(
            "pixel clock      {:.6} MHz = input x {n}/{d}; target {:.6} MHz, error {:+.3} ppm\n",
            self.pixel_mhz(),
            self.target_mhz,
            self.ppm()
        ));
        s
    }
}

fn gcd(a: u64, b: u64) -> u64 {
    if b == 0 {
        a
    } else {
        gcd(b, a % b)
    }
}

fn within(x: f64, r: (f64, f64)) -> bool {
    x >= r.0 - 1e-9 && x <= r.1 + 1e-9
}

/// Best PLL settings for a given PLL input: the smallest pixel error; ties go to the
/// highest phase-detector frequency (least jitter), then the smallest dividers.
fn best_pll(
    input: f64,
    dcm: Option<(u32, u32)>,
    pll_in: f64,
    target: f64,
    l: &Limits,
) -> Option<ClockPlan> {
    if !within(pll_in, l.pll_clkin) {
        return None;
    }
    let mut best: Option<ClockPlan> = None;
    for divclk in 1..=l.pll_divclk_max {
        let pfd = pll_in / divclk as f64;
        if !within(pfd, l.pll_pfd) {
            continue;
        }
        for mult in 1..=l.pll_mult_max {
            let vco = pfd * mult as f64;
            if !within(vco, l.pll_vco) {
                continue;
            }
            for out_div in 1..=(l.pll_out_div_max / 10) {
                if vco / out_div as f64 > l.bufpll_max + 1e-9 {
                    continue;
                }
                let p = ClockPlan {
                    input_mhz: input,
                    dcm,
                    divclk,
                    mult,
                    out_div,
                    target_mhz: target,
                };
                let better = match &best {
                    None => true,
                    Some(b) => {
                        let (e, eb) = (p.ppm().abs(), b.ppm().abs());
                        e < eb - 1e-9
                            || ((e - eb).abs() <= 1e-9 && p.pfd_mhz() > b.pfd_mhz() + 1e-9)
                    }
                };
                if better {
                    best = Some(p);
                }
            }
        }
    }
    best
}

/// The best plan through PLL_BASE alone.
pub fn plan_pll_only(input_mhz: f64, pixel_mhz: f64, l: &Limits) -> crate::Result<ClockPlan> {
    best_pll(input_mhz, None, input_mhz, pixel_mhz, l).ok_or_else(|| {
        crate::Error::usage(format!(
            "no PLL_BASE setting makes {pixel_mhz} MHz (x10 = serial) from {input_mhz} MHz"
        ))
    })
}

/// The best plan through DCM_CLKGEN and PLL_BASE, or the PLL alone when that is at
/// least as good. Among equally accurate DCM plans the smallest CLKFX_MULTIPLY wins
/// (DCM_CLKGEN output jitter grows with M), then the highest phase-detector frequency.
pub fn plan(input_mhz: f64, pixel_mhz: f64, l: &Limits) -> crate::Result<ClockPlan> {
    if !pixel_mhz.is_finite() || !input_mhz.is_finite() || pixel_mhz <= 0.0 || input_mhz <= 0.0 {
        return Err(crate::Error::usage("clock frequencies must be positive"));
    }
    if pixel_mhz * 10.0 > l.bufpll_max {
        return Err(crate::Error::usage(format!(
            "pixel clock {pixel_mhz} MHz needs {} Mb/s per lane, above the BUFPLL/OSERDES2 \
             limit of {} Mb/s (Spartan-6 -3)",
            pixel_mhz * 10.0,
            l.bufpll_max
        )));
    }
    let mut best = plan_pll_only(input_mhz, pixel_mhz, l).ok();
    if within(input_mhz, l.dcm_clkin) {
        for m in l.dcm_m.0..=l.dcm_m.1 {
            for d in l.dcm_d.0..=l.dcm_d.1 {
                let f = input_mhz * m as f64 / d as f64;
                if !within(f, l.dcm_clkfx) || gcd(m as u64, d as u64) != 1 {
                    continue;
                }
                if let Some(p) = best_pll(input_mhz, Some((m, d)), f, pixel_mhz, l) {
                    let better = match &best {
                        None => true,
                        Some(b) => {
                            let (e, eb) = (p.ppm().abs(), b.ppm().abs());
                            e < eb - 1e-6
                                || ((e - eb).abs() <= 1e-6
                                    && b.dcm.map(|x| x.0) == Some(m)
                                    && p.pfd_mhz() > b.pfd_mhz() + 1e-9)
                        }
                    };
                    if better {
                        best = Some(p);
                    }
                }
            }
        }
    }
    best.ok_or_else(|| {
        crate::Error::usage(format!(
            "no DCM_CLKGEN/PLL_BASE setting makes {pixel_mhz} MHz from {input_mhz} MHz"
        ))
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn plan_720p_from_100mhz() {
        let p = plan(100.0, 74.25, &SPARTAN6_M3).unwrap();
        assert!(p.ppm().abs() < 1e-6, "{}", p.describe());
        assert_eq!(p.ratio(), (297, 400));
        let q = plan_pll_only(100.0, 74.25, &SPARTAN6_M3).unwrap();
        assert!(
            q.ppm().abs() > 1000.0,
            "one PLL_BASE cannot be exact: {}",
            q.describe()
        );
        for x in [p, q] {
            assert!(within(x.vco_mhz(), SPARTAN6_M3.pll_vco));
            assert!(within(x.pfd_mhz(), SPARTAN6_M3.pll_pfd));
            assert!(x.serial_mhz() <= SPARTAN6_M3.bufpll_max);
        }
    }
}
