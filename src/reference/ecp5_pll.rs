//! ECP5 clock plan (SPEC §12): from the ULX3S's 25 MHz oscillator through one
//! `EHXPLLL` to the TMDS edge clock and the pixel clock.
//!
//! Chain: CLKOP = f_in · CLKFB_DIV / CLKI_DIV (feedback from CLKOP), VCO = CLKOP
//! · CLKOP_DIV (ecppll's model of the dividers, `libtrellis/tools/ecppll.cpp`).
//! CLKOP is the fast clock (half the bit rate: `ODDRX1F` sends a bit on each of
//! its edges); CLKOS2 = VCO / (2 · CLKOP_DIV) is the gearbox's half-rate clock
//! (4 bits a cycle); CLKOS = VCO / (5 · CLKOP_DIV) is the pixel clock (10 bits a
//! cycle): fast = 5 × pixel and half = 2.5 × pixel exactly, from one VCO.
//!
//! 25 MHz × CLKFB_DIV / CLKI_DIV cannot be 371.25 MHz exactly within the PFD
//! and divider limits (CLKI_DIV ≤ 8, CLKFB_DIV ≤ 80): for 720p it makes 370 MHz
//! and a 74.0 MHz pixel clock (−0.34 %, inside CEA-861's ±0.5 %). The search takes the smallest pixel error, ties to the
//! highest PFD (least jitter), then the VCO nearest 600 MHz (as ecppll).

use crate::device::Ecp5PllLimits;

/// One EHXPLLL setting and what it makes.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ecp5Plan {
    pub input_mhz: f64,
    pub clki_div: u32,
    pub clkfb_div: u32,
    /// CLKOP (edge clock) divider; CLKOS (pixel) divides by 5× this.
    pub clkop_div: u32,
    pub target_mhz: f64,
}

impl Ecp5Plan {
    pub fn pfd_mhz(&self) -> f64 {
        self.input_mhz / self.clki_div as f64
    }
    /// CLKOP: the `ODDRX1F` clock, half the bit rate.
    pub fn fast_mhz(&self) -> f64 {
        self.pfd_mhz() * self.clkfb_div as f64
    }
    pub fn vco_mhz(&self) -> f64 {
        self.fast_mhz() * self.clkop_div as f64
    }
    pub fn clkos_div(&self) -> u32 {
        5 * self.clkop_div
    }
    pub fn clkos2_div(&self) -> u32 {
        2 * self.clkop_div
    }
    /// CLKOS2: the gearbox's clock, a quarter of the bit rate.
    pub fn half_mhz(&self) -> f64 {
        self.vco_mhz() / self.clkos2_div() as f64
    }
    pub fn pixel_mhz(&self) -> f64 {
        self.vco_mhz() / self.clkos_div() as f64
    }
    /// Bit rate a lane (Mb/s): two bits a CLKOP period.
    pub fn serial_mhz(&self) -> f64 {
        2.0 * self.fast_mhz()
    }
    /// Pixel clock error in parts per million (of an ideal oscillator).
    pub fn ppm(&self) -> f64 {
        (self.pixel_mhz() / self.target_mhz - 1.0) * 1e6
    }

    /// Human-readable plan (`refocus-hdl clocks --board ulx3s`).
    pub fn describe(&self) -> String {
        let mut s = String::new();
        s.push_str(&format!("input            {:.6} MHz\n", self.input_mhz));
        s.push_str(&format!(
            "EHXPLLL          CLKI_DIV = {}, CLKFB_DIV = {} (feedback CLKOP)  ->  PFD {:.6} MHz, VCO {:.6} MHz\n",
            self.clki_div,
            self.clkfb_div,
            self.pfd_mhz(),
            self.vco_mhz()
        ));
        s.push_str(&format!(
            "  CLKOP /{:<3}     ODDRX1F clock (2 bits a cycle)          {:.6} MHz\n",
            self.clkop_div,
            self.fast_mhz()
        ));
        s.push_str(&format!(
            "  CLKOS2 /{:<3}    gearbox clock (4 bits a cycle)          {:.6} MHz\n",
            self.clkos2_div(),
            self.half_mhz()
        ));
        s.push_str(&format!(
            "  CLKOS /{:<3}     pixel                                   {:.6} MHz\n",
            self.clkos_div(),
            self.pixel_mhz()
        ));
        s.push_str(&format!(
            "serial           {:.6} Mb/s per lane (ODDRX1F)\n",
            self.serial_mhz()
        ));
        s.push_str(&format!(
            "pixel clock      {:.6} MHz = input x {}/{}; target {:.6} MHz, error {:+.3} ppm ({:+.4} %; CEA-861 allows +-0.5 %)\n",
            self.pixel_mhz(),
            self.clkfb_div,
            self.clki_div * 5,
            self.target_mhz,
            self.ppm(),
            self.ppm() / 1e4
        ));
        s
    }
}

fn within(x: f64, r: (f64, f64)) -> bool {
    x >= r.0 - 1e-9 && x <= r.1 + 1e-9
}

/// The best EHXPLLL setting for `pixel_mhz` from `input_mhz` within `l`, or a
/// one-line refusal when no setting is within the limits at all.
pub fn plan(input_mhz: f64, pixel_mhz: f64, l: &Ecp5PllLimits) -> crate::Result<Ecp5Plan> {
    if !within(input_mhz, l.clki) {
        return Err(crate::Error::usage(format!(
            "EHXPLLL input {input_mhz} MHz is outside {}..{} MHz",
            l.clki.0, l.clki.1
        )));
    }
    let mut best: Option<Ecp5Plan> = None;
    for clki_div in 1..=l.clki_div_max {
        let pfd = input_mhz / clki_div as f64;
        if !within(pfd, l.pfd) {
            continue;
        }
        for clkfb_div in 1..=l.clkfb_div_max {
            let eclk = pfd * clkfb_div as f64;
            if !within(eclk, l.out) || eclk > l.fast_max + 1e-9 {
                continue;
            }
            for clkop_div in 1..=(l.out_div_max / 5) {
                let p = Ecp5Plan {
                    input_mhz,
                    clki_div,
                    clkfb_div,
                    clkop_div,
                    target_mhz: pixel_mhz,
                };
                if !within(p.vco_mhz(), l.vco) || !within(p.pixel_mhz(), l.out) {
                    continue;
                }
                let better = match &best {
                    None => true,
                    Some(b) => {
                        let (e, eb) = (p.ppm().abs(), b.ppm().abs());
                        e < eb - 1e-6
                            || ((e - eb).abs() <= 1e-6
                                && (p.pfd_mhz() > b.pfd_mhz() + 1e-9
                                    || ((p.pfd_mhz() - b.pfd_mhz()).abs() <= 1e-9
                                        && (p.vco_mhz() - 600.0).abs()
                                            < (b.vco_mhz() - 600.0).abs() - 1e-9)))
                    }
                };
                if better {
                    best = Some(p);
                }
            }
        }
    }
    best.ok_or_else(|| {
        crate::Error::usage(format!(
            "no EHXPLLL setting makes a {pixel_mhz} MHz pixel clock from {input_mhz} MHz \
             (VCO {}..{} MHz, fast clock at most {} MHz)",
            l.vco.0, l.vco.1, l.fast_max
        ))
    })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::device::ECP5_PLL;

    /// Every setting the search may return, by brute force over the raw divider
    /// ranges with the datasheet limits checked one by one.
    fn legal(p: &Ecp5Plan) -> bool {
        let l = &ECP5_PLL;
        (1..=128).contains(&p.clki_div)
            && (1..=80).contains(&p.clkfb_div)
            && (1..=128).contains(&p.clkop_div)
            && p.clkos_div() <= 128
            && p.half_mhz() >= 10.0
            && p.pfd_mhz() >= 3.125 - 1e-9
            && p.vco_mhz() >= 400.0 - 1e-9
            && p.vco_mhz() <= 800.0 + 1e-9
            && p.fast_mhz() <= l.fast_max + 1e-9
            && p.pixel_mhz() >= 10.0 - 1e-9
    }

    #[test]
    fn ulx3s_720p_plan_is_within_limits_and_cea_tolerance() {
        let p = plan(25.0, 74.25, &ECP5_PLL).unwrap();
        assert!(legal(&p), "{p:?}");
        // hand-worked: 25 / 5 · 74 = 370 MHz ECLK (VCO 740), / 5 = 74.0 MHz,
        // -3367 ppm (SPEC §12's ready solution); 25 / 7 · 104 would be closer
        // but CLKFB_DIV stops at 80
        assert_eq!((p.clki_div, p.clkfb_div, p.clkop_div), (5, 74, 2));
        assert!((p.pixel_mhz() - 74.0).abs() < 1e-9, "{}", p.describe());
        assert!((p.vco_mhz() - 740.0).abs() < 1e-9);
        assert!(p.ppm().abs() < 5000.0);
        assert!((p.ppm() + 3367.0).abs() < 1.0, "{}", p.ppm());
        assert!((p.fast_mhz() / p.pixel_mhz() - 5.0).abs() < 1e-12);
        assert!((p.half_mhz() / p.pixel_mhz() - 2.5).abs() < 1e-12);
        // no legal setting is closer: brute force over every divider
        let mut best = f64::MAX;
        for i in 1..=8u32 {
            for fb in 1..=80u32 {
                for op in 1..=25u32 {
                    let q = Ecp5Plan {
                        clki_div: i,
                        clkfb_div: fb,
                        clkop_div: op,
                        ..p
                    };
                    if legal(&q) {
                        best = best.min(q.ppm().abs());
                    }
                }
            }
        }
        assert!((p.ppm().abs() - best).abs() < 1e-6, "{best} vs {}", p.ppm());
    }

    #[test]
    fn out_of_range_requests_are_refused_or_reported_far_off() {
        // below the 8 MHz input minimum: no setting at all
        assert!(plan(5.0, 74.25, &ECP5_PLL).is_err());
        // a 200 MHz pixel needs a 1000 MHz fast clock: the nearest legal plan
        // stops at 400 / 5 = 80 MHz and says how far off it is (callers refuse
        // beyond 0.5 %: `boards::BoardClock::plan`, `clocks`)
        let p = plan(25.0, 200.0, &ECP5_PLL).unwrap();
        assert!(legal(&p) && p.pixel_mhz() <= 80.0 + 1e-9, "{p:?}");
        assert!(p.ppm() < -5000.0);
    }
}
