//! The Radiona ULX3S (Lattice ECP5 LFE5U-85F/45F/25F/12F, CABGA381, speed
//! grade 6) and its top level `refocus_ulx3s` (SPEC §12): the same pixel domain
//! as every board ([`VideoPipe`]: test source → refocusing or focal-stack core →
//! DVI transmitter), clocking from the 25 MHz oscillator through one `EHXPLLL`
//! ([`clocking`]), TMDS out on GPDI through a gearbox and `ODDRX1F`
//! ([`gpdi_phy`]; the x2 gearing does not exist on GPDI's bank). DIP switches `sw[3:0]` choose the shift (or the stack's view);
//! `btn[0]` (power button, active low) resets; LEDs: 0 PLL lock, 1
//! `sync_error`, 2–5 the selection in use, 6–7 off.

pub mod clocking;
pub mod gpdi_phy;
pub mod pins;

use crate::boards::{Board, BoardConfig, ConstraintFormat};
use crate::device::{Device, LFE5U_12F, LFE5U_25F, LFE5U_45F, LFE5U_85F};
use crate::error::{Error, Result};
use crate::hdl::video::video_pipe::VideoPipe;
use clocking::Ulx3sClocking;
use gpdi_phy::GpdiPhy;
use rust_hdl::prelude::*;

/// Name of the exported top module.
pub const TOP: &str = "refocus_ulx3s";
/// Where the LPF goes, relative to the output root.
pub const LPF_PATH: &str = "constraints/ulx3s.lpf";

const fn ulx3s(device: &'static Device) -> Board {
    Board {
        name: "ulx3s",
        title: "Radiona ULX3S",
        device,
        clock_port: pins::CLOCK_PORT,
        clock_mhz: pins::CLOCK_MHZ,
        pins: pins::PINS,
        async_inputs: pins::ASYNC_INPUTS,
        config_lines: pins::CONFIG_LINES,
        hdmi_input: false,
        top: TOP,
        constraints: ConstraintFormat::Lpf,
        constraints_path: LPF_PATH,
        clocking: "EHXPLLL: CLKOP (ODDRX1F, bit rate / 2), CLKOS2 (gearbox, / 4), CLKOS (pixel)",
        serialiser: "10:4 gearbox, 4:2 last stage, ODDRX1F per lane (LVCMOS33D)",
    }
}

pub const ULX3S_85F: Board = ulx3s(&LFE5U_85F);
pub const ULX3S_45F: Board = ulx3s(&LFE5U_45F);
pub const ULX3S_25F: Board = ulx3s(&LFE5U_25F);
pub const ULX3S_12F: Board = ulx3s(&LFE5U_12F);

/// The default ULX3S (85F).
pub fn default_board() -> &'static Board {
    &ULX3S_85F
}

/// The ULX3S for `--device` (`85k`, `45k`, `25k`, `12k`, or the part name
/// `lfe5u-85f`, ...; none = 85k).
pub fn board_for(device: Option<&str>) -> Result<&'static Board> {
    let Some(d) = device else {
        return Ok(default_board());
    };
    let all: [&'static Board; 4] = [&ULX3S_85F, &ULX3S_45F, &ULX3S_25F, &ULX3S_12F];
    let want = d.to_ascii_lowercase();
    all.into_iter()
        .find(|b| {
            let id = b.device.id; // lfe5u-85f
            want == id || want == format!("{}k", &id[6..8])
        })
        .ok_or_else(|| {
            Error::usage(format!(
                "--device {d}: the ULX3S carries an LFE5U-85F, -45F, -25F or -12F: choose 85k, 45k, 25k or 12k"
            ))
        })
}

/// The ULX3S top level; `DW = 8·C` is the core's bus width.
#[derive(LogicBlock)]
pub struct RefocusUlx3s<const DW: usize> {
    pub clk_25mhz: Signal<In, Clock>,
    pub btn: Signal<In, Bits<7>>,
    pub sw: Signal<In, Bits<4>>,
    pub led: Signal<Out, Bits<8>>,
    pub gpdi_dp: Signal<Out, Bits<4>>,
    pub clocking: Ulx3sClocking,
    pub video: VideoPipe<DW>,
    pub phy: GpdiPhy,
    zero8: Constant<Bits<8>>,
}

impl<const DW: usize> RefocusUlx3s<DW> {
    pub fn new(cfg: &BoardConfig) -> Result<Self> {
        Ok(RefocusUlx3s {
            clk_25mhz: Default::default(),
            btn: Default::default(),
            sw: Default::default(),
            led: Default::default(),
            gpdi_dp: Default::default(),
            clocking: Ulx3sClocking::new(cfg.clock.ecp5(TOP)?),
            video: VideoPipe::new(&cfg.pipe()?)?,
            phy: Default::default(),
            zero8: Constant::new(0.into()),
        })
    }
}

impl<const DW: usize> Logic for RefocusUlx3s<DW> {
    #[hdl_gen]
    fn update(&mut self) {
        self.clocking.clk_25mhz.next = self.clk_25mhz.val();
        self.clocking.reset_n.next = self.btn.val().get_bit(0);
        self.video.clock.next = self.clocking.pclk.val();
        self.video.reset.next = self.clocking.rst_pclk.val();
        self.video.sw.next = self.sw.val();
        self.phy.pclk.next = self.clocking.pclk.val();
        self.phy.half.next = self.clocking.half.val();
        self.phy.fast.next = self.clocking.fast.val();
        self.phy.rst_pclk.next = self.clocking.rst_pclk.val();
        self.phy.rst_half.next = self.clocking.rst_half.val();
        self.phy.rst_fast.next = self.clocking.rst_fast.val();
        self.phy.tmds0.next = self.video.tmds0.val();
        self.phy.tmds1.next = self.video.tmds1.val();
        self.phy.tmds2.next = self.video.tmds2.val();
        self.gpdi_dp.next = self.phy.dp.val();
        self.led.next = (self.zero8.val() | (bit_cast::<8, 4>(self.video.shift_index.val()) << 2))
            .replace_bit(0, self.clocking.locked.val())
            .replace_bit(1, self.video.sync_error.val());
    }
}

/// Builds the top for `cfg` (bus width from the channel count) and hands it to
/// `f` (the Verilog export is `gen::ulx3s`'s).
pub fn with_top<R>(cfg: &BoardConfig, f: impl FnOnce(&dyn Block) -> Result<R>) -> Result<R> {
    cfg.validate()?;
    if cfg.input != crate::boards::Input::Pattern {
        return Err(Error::usage(format!(
            "{}: the ULX3S has no HDMI input; use --input pattern",
            cfg.design()
        )));
    }
    match cfg.core.channels {
        3 => {
            let mut top = RefocusUlx3s::<24>::new(cfg)?;
            top.connect_all();
            f(&top)
        }
        1 => {
            let mut top = RefocusUlx3s::<8>::new(cfg)?;
            top.connect_all();
            f(&top)
        }
        c => Err(Error::usage(format!(
            "{}: channels = {c} (must be 1 or 3)",
            cfg.design()
        ))),
    }
}
