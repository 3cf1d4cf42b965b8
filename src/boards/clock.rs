//! A board top's clock plan, of whichever family its part is: the Spartan-6
//! `DCM_CLKGEN → PLL_BASE → BUFPLL` plan (`reference::clock_plan`) or the ECP5
//! `EHXPLLL → ECLKSYNCB → CLKDIVF` plan (`reference::ecp5_pll`), chosen by the
//! device's PLL limits.

use crate::device::ClockLimits;
use crate::error::{Error, Result};
use crate::reference::clock_plan::{self, ClockPlan};
use crate::reference::ecp5_pll::{self, Ecp5Plan};

/// Largest pixel clock error a plan may have: ±0.5 %, the tolerance HDMI /
/// CEA-861 allow a source's pixel clock.
pub const MAX_PPM: f64 = 5000.0;

#[derive(Clone, Copy, Debug, PartialEq)]
pub enum BoardClock {
    Spartan6(ClockPlan),
    Ecp5(Ecp5Plan),
}

impl BoardClock {
    /// The best plan for `pixel_mhz` from a `input_mhz` oscillator on a part
    /// with these limits; a plan beyond ±0.5 % is refused.
    pub fn plan(input_mhz: f64, pixel_mhz: f64, limits: &ClockLimits) -> Result<Self> {
        let c = match limits {
            ClockLimits::Spartan6(l) => {
                BoardClock::Spartan6(clock_plan::plan(input_mhz, pixel_mhz, l)?)
            }
            ClockLimits::Ecp5(l) => BoardClock::Ecp5(ecp5_pll::plan(input_mhz, pixel_mhz, l)?),
        };
        if c.ppm().is_nan() || c.ppm().abs() > MAX_PPM {
            return Err(Error::usage(format!(
                "a {pixel_mhz} MHz pixel clock from {input_mhz} MHz: the nearest plan makes {:.6} MHz \
                 ({:+.3e} ppm), beyond the ±{MAX_PPM} ppm (0.5 %) a display accepts",
                c.pixel_mhz(),
                c.ppm()
            )));
        }
        Ok(c)
    }
    pub fn input_mhz(&self) -> f64 {
        match self {
            BoardClock::Spartan6(p) => p.input_mhz,
            BoardClock::Ecp5(p) => p.input_mhz,
        }
    }
    pub fn pixel_mhz(&self) -> f64 {
        match self {
            BoardClock::Spartan6(p) => p.pixel_mhz(),
            BoardClock::Ecp5(p) => p.pixel_mhz(),
        }
    }
    /// Bit rate a lane (Mb/s).
    pub fn serial_mhz(&self) -> f64 {
        match self {
            BoardClock::Spartan6(p) => p.serial_mhz(),
            BoardClock::Ecp5(p) => p.serial_mhz(),
        }
    }
    pub fn ppm(&self) -> f64 {
        match self {
            BoardClock::Spartan6(p) => p.ppm(),
            BoardClock::Ecp5(p) => p.ppm(),
        }
    }
    pub fn describe(&self) -> String {
        match self {
            BoardClock::Spartan6(p) => p.describe(),
            BoardClock::Ecp5(p) => p.describe(),
        }
    }
    /// The Spartan-6 plan, or an error naming `who` (a Spartan-6 top given an
    /// ECP5 plan is a bug, not a user error).
    pub fn spartan6(&self, who: &str) -> Result<&ClockPlan> {
        match self {
            BoardClock::Spartan6(p) => Ok(p),
            BoardClock::Ecp5(_) => Err(Error::Tool(format!("{who}: needs a Spartan-6 clock plan"))),
        }
    }
    pub fn ecp5(&self, who: &str) -> Result<&Ecp5Plan> {
        match self {
            BoardClock::Ecp5(p) => Ok(p),
            BoardClock::Spartan6(_) => Err(Error::Tool(format!("{who}: needs an ECP5 clock plan"))),
        }
    }
}
