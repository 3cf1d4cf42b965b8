//! `refocus-hdl clocks`: prints the Spartan-6 clock plan (DCM_CLKGEN → PLL_BASE →
//! BUFPLL/BUFG) for a pixel clock, with the achieved frequency and its error in ppm,
//! and for comparison the best plan through the PLL alone.

use crate::error::Error;
use crate::reference::clock_plan::{plan, plan_pll_only, SPARTAN6_M3};

/// Largest pixel clock error a plan may have: ±0.5 %, the tolerance HDMI /
/// CEA-861 allow a source's pixel clock. A "plan" beyond it makes another
/// clock than asked and is refused, not printed as a success.
pub const MAX_PPM: f64 = 5000.0;

/// Arguments of `refocus-hdl clocks`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Pixel clock to make, in MHz (720p60: 74.25).
    #[arg(long, default_value_t = 74.25, value_parser = super::args::positive_f64)]
    pub pixel: f64,
    /// Oscillator frequency in MHz (Atlys: 100).
    #[arg(long, default_value_t = 100.0, value_parser = super::args::positive_f64)]
    pub input: f64,
}

pub fn run(args: Args) -> crate::Result<()> {
    crate::output::out(&report(args.input, args.pixel)?)
}

/// The text `clocks` prints.
pub fn report(input: f64, pixel: f64) -> crate::Result<String> {
    let p = plan(input, pixel, &SPARTAN6_M3)?;
    if p.ppm().is_nan() || p.ppm().abs() > MAX_PPM {
        return Err(Error::usage(format!(
            "--pixel {pixel}: the nearest plan from a {input} MHz input makes {:.6} MHz ({:+.3e} ppm), beyond the ±{MAX_PPM} ppm (0.5 %) a display accepts; choose a pixel clock the PLL can reach",
            p.pixel_mhz(),
            p.ppm()
        )));
    }
    let mut s = String::from("Spartan-6 (-3) clock plan\n");
    s.push_str(&p.describe());
    if let Ok(q) = plan_pll_only(input, pixel, &SPARTAN6_M3) {
        if p.dcm.is_some() {
            s.push_str("\nfor comparison, PLL_BASE alone:\n");
            s.push_str(&q.describe());
        }
    }
    Ok(s)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn unreachable_pixel_clocks_are_refused_reachable_ones_planned() {
        for px in [0.000001, 0.5, 3.0] {
            let e = report(100.0, px).unwrap_err().to_string();
            assert!(e.contains("ppm") && e.contains("--pixel"), "{px}: {e}");
        }
        for px in [25.175, 74.25, 148.5 / 2.0] {
            let r = report(100.0, px).unwrap();
            assert!(r.contains("clock plan"), "{px}");
        }
    }
}
