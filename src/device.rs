//! The one FPGA description every check and report uses (SPEC §6): the
//! XC6SLX45's capacities and the −3 speed grade's clock limits. The refusals
//! (`hdl::core::plan`, the board top), the Yosys report (`sim::yosys`), the
//! clock plan (`reference::clock_plan`) and the ISE script all read it from here.

/// Datasheet limits used by the search (MHz).
#[derive(Clone, Copy, Debug)]
pub struct Limits {
    pub pll_clkin: (f64, f64),
    pub pll_pfd: (f64, f64),
    pub pll_vco: (f64, f64),
    pub pll_divclk_max: u32,
    pub pll_mult_max: u32,
    pub pll_out_div_max: u32,
    pub dcm_clkin: (f64, f64),
    pub dcm_clkfx: (f64, f64),
    pub dcm_m: (u32, u32),
    pub dcm_d: (u32, u32),
    pub bufpll_max: f64,
}

/// What a device can hold.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct Capacity {
    pub lut: usize,
    pub ff: usize,
    /// RAMB16BWER; a RAMB8BWER is half of one.
    pub ramb16: usize,
    pub dsp: usize,
}

/// One FPGA part: its name in reports, the ISE part triple, capacities and the
/// clocking limits of its speed grade.
#[derive(Clone, Copy, Debug)]
pub struct Device {
    /// As reports print it (`XC6SLX45`).
    pub name: &'static str,
    /// ISE `family` property.
    pub family: &'static str,
    /// ISE `device`, `package`, `speed` properties.
    pub part: &'static str,
    pub package: &'static str,
    pub speed: &'static str,
    pub capacity: Capacity,
    pub plls: usize,
    pub dcms: usize,
    /// DCM_CLKGEN / PLL_BASE / BUFPLL limits of the speed grade (MHz).
    pub clock: Limits,
}

impl Device {
    /// `xc6slx45-3csg324`, as ISE and the reports spell the part.
    pub fn part_name(&self) -> String {
        format!("{}{}{}", self.part, self.speed, self.package)
    }
}

/// Spartan-6 XC6SLX45, speed grade −3, CSG324 (the Atlys): SPEC §6, DS160/DS162.
pub const XC6SLX45: Device = Device {
    name: "XC6SLX45",
    family: "Spartan6",
    part: "xc6slx45",
    package: "csg324",
    speed: "-3",
    capacity: Capacity {
        lut: 27_288,
        ff: 54_576,
        ramb16: 116,
        dsp: 58,
    },
    plls: 4,
    dcms: 8,
    clock: Limits {
        pll_clkin: (19.0, 540.0),
        pll_pfd: (19.0, 400.0),
        pll_vco: (400.0, 1080.0),
        pll_divclk_max: 52,
        pll_mult_max: 64,
        pll_out_div_max: 128,
        dcm_clkin: (0.5, 375.0),
        dcm_clkfx: (5.0, 375.0),
        dcm_m: (2, 256),
        dcm_d: (1, 256),
        bufpll_max: 1080.0,
    },
};

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spec_section_6_numbers() {
        let c = XC6SLX45.capacity;
        assert_eq!((c.lut, c.ff, c.ramb16, c.dsp), (27_288, 54_576, 116, 58));
        assert_eq!((XC6SLX45.plls, XC6SLX45.dcms), (4, 8));
        assert_eq!(XC6SLX45.part_name(), "xc6slx45-3csg324");
    }
}
