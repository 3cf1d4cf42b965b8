//! `refocus-hdl clocks`: prints a board's clock plan for a pixel clock, with the
//! achieved frequency and its error: the Spartan-6 plan (DCM_CLKGEN → PLL_BASE →
//! BUFPLL/BUFG) for the Atlys, with for comparison the best plan through the PLL
//! alone; the ECP5 plan (EHXPLLL → ECLKSYNCB → CLKDIVF) for the ULX3S.

use crate::boards::clock::BoardClock;
use crate::error::Error;
use crate::reference::clock_plan::{plan_pll_only, SPARTAN6_M3};

/// Largest pixel clock error a plan may have: ±0.5 %, the tolerance HDMI /
/// CEA-861 allow a source's pixel clock. A "plan" beyond it makes another
/// clock than asked and is refused, not printed as a success.
pub const MAX_PPM: f64 = crate::boards::clock::MAX_PPM;

/// Arguments of `refocus-hdl clocks`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Pixel clock to make, in MHz (720p60: 74.25).
    #[arg(long, default_value_t = 74.25, value_parser = super::args::positive_f64)]
    pub pixel: f64,
    /// Oscillator frequency in MHz (default: the board's, Atlys 100, ULX3S 25).
    #[arg(long, value_parser = super::args::positive_f64)]
    pub input: Option<f64>,
    /// The board whose clocking to plan: atlys or ulx3s.
    #[arg(long, default_value = "atlys")]
    pub board: String,
}

pub fn run(args: Args) -> crate::Result<()> {
    crate::output::out(&report_for(&args.board, args.input, args.pixel)?)
}

/// The text `clocks --board NAME` prints.
pub fn report_for(board: &str, input: Option<f64>, pixel: f64) -> crate::Result<String> {
    let b = crate::boards::boards()
        .into_iter()
        .find(|b| b.name == board)
        .ok_or_else(|| Error::usage(format!("--board {board}: choose atlys or ulx3s")))?;
    let input = input.unwrap_or(b.clock_mhz);
    let refuse = |achieved: f64, ppm: f64| {
        Error::usage(format!(
            "--pixel {pixel}: the nearest plan from a {input} MHz input makes {achieved:.6} MHz ({ppm:+.3e} ppm), beyond the ±{MAX_PPM} ppm (0.5 %) a display accepts; choose a pixel clock the PLL can reach"
        ))
    };
    match &b.device.pll {
        crate::device::ClockLimits::Spartan6(_) => report(input, pixel),
        crate::device::ClockLimits::Ecp5(l) => {
            let p = crate::reference::ecp5_pll::plan(input, pixel, l)
                .map_err(|e| Error::usage(format!("--pixel {pixel}: {e}")))?;
            if p.ppm().is_nan() || p.ppm().abs() > MAX_PPM {
                return Err(refuse(p.pixel_mhz(), p.ppm()));
            }
            let mut s = format!(
                "{} ({}) ECP5 clock plan: {}\n",
                b.title, b.device.name, b.clocking
            );
            s.push_str(&BoardClock::Ecp5(p).describe());
            Ok(s)
        }
    }
}

/// The text `clocks` prints for the Atlys.
pub fn report(input: f64, pixel: f64) -> crate::Result<String> {
    let p = crate::reference::clock_plan::plan(input, pixel, &SPARTAN6_M3)?;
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

    #[test]
    fn ulx3s_plan_prints_the_achieved_clock_and_its_error() {
        let r = report_for("ulx3s", None, 74.25).unwrap();
        assert!(r.contains("74.000000 MHz") && r.contains("-3367"), "{r}");
        assert!(r.contains("CLKOS2") && r.contains("185.000000"), "{r}");
        // 25 MHz cannot reach 100 MHz pixel (500 MHz edge clock > 400)
        let e = report_for("ulx3s", None, 100.0).unwrap_err().to_string();
        assert!(e.contains("--pixel"), "{e}");
        assert!(report_for("ice40", None, 74.25).is_err());
        assert_eq!(
            report_for("atlys", None, 74.25).unwrap(),
            report(100.0, 74.25).unwrap()
        );
    }
}
