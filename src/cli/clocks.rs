//! `refocus-hdl clocks`: prints the Spartan-6 clock plan (DCM_CLKGEN → PLL_BASE →
//! BUFPLL/BUFG) for a pixel clock, with the achieved frequency and its error in ppm,
//! and for comparison the best plan through the PLL alone.

use crate::reference::clock_plan::{plan, plan_pll_only, SPARTAN6_M3};

/// Arguments of `refocus-hdl clocks`.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Pixel clock to make, in MHz (720p60: 74.25).
    #[arg(long, default_value_t = 74.25)]
    pub pixel: f64,
    /// Oscillator frequency in MHz (Atlys: 100).
    #[arg(long, default_value_t = 100.0)]
    pub input: f64,
}

pub fn run(args: Args) -> crate::Result<()> {
    print!("{}", report(args.input, args.pixel)?);
    Ok(())
}

/// The text `clocks` prints.
pub fn report(input: f64, pixel: f64) -> crate::Result<String> {
    let p = plan(input, pixel, &SPARTAN6_M3)?;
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
