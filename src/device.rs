//! The one FPGA description every check and report uses: the XC6SLX45 (SPEC
//! §6) and the LFE5U ECP5 parts of the ULX3S (SPEC §12), with capacities and
//! the speed grade's clock limits. The refusals (`hdl::core::plan_on`, the board
//! top), the Yosys report (`sim::yosys`), the clock plans
//! (`reference::clock_plan`, `reference::ecp5_pll`) and the build scripts all
//! read it from here; `--device` names one of [`DEVICES`].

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
    /// LUT6 (Spartan-6) or LUT4 (ECP5): see [`Device::lut_name`].
    pub lut: usize,
    pub ff: usize,
    /// 18 Kb block RAMs: RAMB16BWER (a RAMB8BWER is half of one) or DP16KD,
    /// both 1 K × 18 at their widest; the estimates count in these.
    pub ramb16: usize,
    /// DSP48A1 or MULT18X18D.
    pub dsp: usize,
}

/// The FPGA family: which primitives, constraint format and flow a part takes.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Family {
    /// Xilinx Spartan-6: UCF, ISE (or Yosys `synth_xilinx -family xc6s`).
    Spartan6,
    /// Lattice ECP5: LPF, Yosys `synth_ecp5` → nextpnr-ecp5 → ecppack.
    Ecp5,
}

/// A part's PLL limits (MHz), of whichever family it is.
#[derive(Clone, Copy, Debug)]
pub enum ClockLimits {
    Spartan6(Limits),
    Ecp5(Ecp5PllLimits),
}

/// ECP5 `EHXPLLL` limits (MHz) as Project Trellis's `ecppll` searches them
/// (`libtrellis/tools/ecppll.cpp`: input 8–400, PFD 3.125–400, VCO 400–800,
/// outputs 10–400, CLKI_DIV and output dividers 1–128, CLKFB_DIV 1–80); the
/// fast clock (CLKOP, the `ODDRX1F` clock) is held to the same 400 MHz output
/// limit, i.e. at most 800 Mb/s a lane.
#[derive(Clone, Copy, Debug)]
pub struct Ecp5PllLimits {
    pub clki: (f64, f64),
    pub pfd: (f64, f64),
    pub vco: (f64, f64),
    pub out: (f64, f64),
    pub clki_div_max: u32,
    pub clkfb_div_max: u32,
    pub out_div_max: u32,
    pub fast_max: f64,
}

/// The ECP5 PLL limits (every LFE5U speed grade: the search uses ecppll's).
pub const ECP5_PLL: Ecp5PllLimits = Ecp5PllLimits {
    clki: (8.0, 400.0),
    pfd: (3.125, 400.0),
    vco: (400.0, 800.0),
    out: (10.0, 400.0),
    clki_div_max: 128,
    clkfb_div_max: 80,
    out_div_max: 128,
    fast_max: 400.0,
};

/// One FPGA part: its name in reports, the part triple, capacities and the
/// clocking limits of its speed grade.
#[derive(Clone, Copy, Debug)]
pub struct Device {
    /// As reports print it (`XC6SLX45`, `LFE5U-85F`).
    pub name: &'static str,
    /// `--device` (`xc6slx45`, `lfe5u-85f`).
    pub id: &'static str,
    pub kind: Family,
    /// ISE `family` property (`Spartan6`), or `ECP5`.
    pub family: &'static str,
    /// ISE `device`, `package`, `speed` properties.
    pub part: &'static str,
    pub package: &'static str,
    pub speed: &'static str,
    pub capacity: Capacity,
    pub plls: usize,
    pub dcms: usize,
    /// DCM_CLKGEN / PLL_BASE / BUFPLL limits of the speed grade (MHz): the
    /// Spartan-6 clock plan's (on an ECP5 part unused; [`Self::pll`] rules).
    pub clock: Limits,
    /// The PLL limits of the family (the Spartan-6 ones repeat [`Self::clock`]).
    pub pll: ClockLimits,
}

impl Device {
    /// `xc6slx45-3csg324` as ISE spells the part; `lfe5u-85f-6bg381` for ECP5.
    pub fn part_name(&self) -> String {
        match self.kind {
            Family::Spartan6 => format!("{}{}{}", self.part, self.speed, self.package),
            Family::Ecp5 => format!("{}-{}{}", self.part, self.speed, self.package),
        }
    }
    /// What a LUT, a block RAM and a multiplier are called on this family.
    pub fn lut_name(&self) -> &'static str {
        match self.kind {
            Family::Spartan6 => "LUT6",
            Family::Ecp5 => "LUT4",
        }
    }
    pub fn bram_name(&self) -> &'static str {
        match self.kind {
            Family::Spartan6 => "RAMB16",
            Family::Ecp5 => "DP16KD",
        }
    }
    pub fn dsp_name(&self) -> &'static str {
        match self.kind {
            Family::Spartan6 => "DSP48A1",
            Family::Ecp5 => "MULT18X18D",
        }
    }
}

/// The part of plans made without a board or `--device` (the Atlys's).
pub const DEFAULT: &Device = &XC6SLX45;

/// Every part `--device` knows.
pub const DEVICES: &[&Device] = &[&XC6SLX45, &LFE5U_12F, &LFE5U_25F, &LFE5U_45F, &LFE5U_85F];

/// The part `--device` names (case-insensitive), or a one-line refusal listing them.
pub fn by_id(id: &str) -> crate::error::Result<&'static Device> {
    DEVICES
        .iter()
        .copied()
        .find(|d| d.id.eq_ignore_ascii_case(id))
        .ok_or_else(|| {
            let ids: Vec<&str> = DEVICES.iter().map(|d| d.id).collect();
            crate::error::Error::usage(format!(
                "--device {id}: unknown part; choose one of {}",
                ids.join(", ")
            ))
        })
}

/// Spartan-6 XC6SLX45, speed grade −3, CSG324 (the Atlys): SPEC §6, DS160/DS162.
pub const XC6SLX45: Device = Device {
    name: "XC6SLX45",
    id: "xc6slx45",
    kind: Family::Spartan6,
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
    clock: XC6SLX45_CLOCK,
    pll: ClockLimits::Spartan6(XC6SLX45_CLOCK),
};

const XC6SLX45_CLOCK: Limits = Limits {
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
};

/// An LFE5U ECP5 part in the ULX3S's CABGA381, speed grade 6 (FPGA-DS-02012
/// table 1.1: LUT4 = 1,000 × kLUTs as Lattice counts them, FF = LUT4 count,
/// DP16KD 18 Kb block RAMs, 18 × 18 multipliers, 2 PLLs on the 12F/25F, 4 on
/// the 45F/85F).
const fn lfe5u(
    name: &'static str,
    id: &'static str,
    part: &'static str,
    lut: usize,
    ramb16: usize,
    dsp: usize,
    plls: usize,
) -> Device {
    Device {
        name,
        id,
        kind: Family::Ecp5,
        family: "ECP5",
        part,
        package: "bg381c",
        speed: "6",
        capacity: Capacity {
            lut,
            ff: lut,
            ramb16,
            dsp,
        },
        plls,
        dcms: 0,
        clock: XC6SLX45_CLOCK,
        pll: ClockLimits::Ecp5(ECP5_PLL),
    }
}

pub const LFE5U_12F: Device = lfe5u("LFE5U-12F", "lfe5u-12f", "lfe5u-12f", 12_288, 32, 28, 2);
pub const LFE5U_25F: Device = lfe5u("LFE5U-25F", "lfe5u-25f", "lfe5u-25f", 24_288, 56, 28, 2);
pub const LFE5U_45F: Device = lfe5u("LFE5U-45F", "lfe5u-45f", "lfe5u-45f", 43_848, 108, 72, 4);
/// The ULX3S's default part: 83,640 LUT4, 208 DP16KD (SPEC §12), 156 MULT18.
pub const LFE5U_85F: Device = lfe5u("LFE5U-85F", "lfe5u-85f", "lfe5u-85f", 83_640, 208, 156, 4);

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

    #[test]
    fn ecp5_parts_and_device_ids() {
        assert_eq!(LFE5U_85F.capacity.ramb16, 208);
        assert_eq!(LFE5U_85F.part_name(), "lfe5u-85f-6bg381c");
        assert_eq!(by_id("LFE5U-85F").unwrap().name, "LFE5U-85F");
        let e = by_id("xc7a35t").unwrap_err().to_string();
        assert!(e.contains("--device") && e.contains("lfe5u-45f"), "{e}");
    }
}
