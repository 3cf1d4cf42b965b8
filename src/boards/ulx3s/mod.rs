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

use crate::boards::{join, Board, BoardConfig, ConstraintFormat, ProjectFile};
use crate::device::{Device, LFE5U_12F, LFE5U_25F, LFE5U_45F, LFE5U_85F};
use crate::error::{Error, Result};
use crate::hdl::video_pipe::VideoPipe;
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
        top_verilog: top_verilog_with,
        project_files,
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
            video: VideoPipe::new(cfg)?,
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

/// Header lines of the exported top (before the regenerate line).
pub fn describe(cfg: &BoardConfig) -> Result<Vec<String>> {
    let (x0, y0) = cfg.window();
    let c = &cfg.core;
    let p = cfg.clock.ecp5(TOP)?;
    let core = match &cfg.stack {
        None => format!(
            "refocusing core (m = {}, {} x {} lenses, {} channel(s), {}, {}; shifts [{}] by DIP switches sw[3:0]),",
            c.m,
            c.lenses.0,
            c.lenses.1,
            c.channels,
            c.model,
            c.interp,
            join(&c.shifts).replace(',', ", ")
        ),
        Some(s) => format!(
            "focal-stack core (m = {}, {} x {} lenses, {} channel(s), {}, {}; slices a' = [{}], focus radius {}; \
             views by DIP switches sw[3:0], shown on led[5:2]: 0 = all-in-focus, 1 = depth, 2 + j = slice j),",
            c.m,
            c.lenses.0,
            c.lenses.1,
            c.channels,
            c.model,
            c.interp,
            join(&s.shifts).replace(',', ", "),
            s.radius
        ),
    };
    Ok(vec![
        format!(
            "{TOP}: {} ({}) top level: built-in plenoptic test source,",
            cfg.board.title,
            cfg.board.device.part_name().to_uppercase()
        ),
        core,
        format!(
            "{} x {} input at ({x0}, {y0}) in {} ({}), TMDS out on GPDI (gpdi_dp[3:0], LVCMOS33D).",
            c.width(),
            c.height(),
            cfg.video.name,
            cfg.video.raster()
        ),
        format!(
            "Pixel clock {:.6} MHz ({:+.1} ppm), gearbox {:.6} MHz, ODDRX1F {:.6} MHz, serial {:.3} Mb/s per lane.",
            p.pixel_mhz(),
            p.ppm(),
            p.half_mhz(),
            p.fast_mhz(),
            p.serial_mhz()
        ),
        "led[0] PLL lock, led[1] sync error, led[5:2] selection; btn[0] (active low) resets.".into(),
    ])
}

/// Builds the top for `cfg` (bus width from the channel count) and exports it.
fn export(cfg: &BoardConfig, header: &[String]) -> Result<String> {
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
            crate::gen::verilog::export_verilog(&top, TOP, header)
        }
        1 => {
            let mut top = RefocusUlx3s::<8>::new(cfg)?;
            top.connect_all();
            crate::gen::verilog::export_verilog(&top, TOP, header)
        }
        c => Err(Error::usage(format!(
            "{}: channels = {c} (must be 1 or 3)",
            cfg.design()
        ))),
    }
}

/// The exported top's Verilog for `cfg`, with `regenerate` in its header.
pub fn top_verilog_with(cfg: &BoardConfig, regenerate: &str) -> Result<String> {
    let mut h = describe(cfg)?;
    h.push(crate::gen::header::regenerate_line(regenerate));
    export(cfg, &h)
}

/// The top's Verilog, its LPF and the open-flow Makefile (`hdl_out/refocus_ulx3s.v`,
/// `constraints/ulx3s.lpf`, `hdl_out/ulx3s/Makefile`).
pub fn project_files(cfg: &BoardConfig, regenerate: &str) -> Result<Vec<ProjectFile>> {
    let header = crate::gen::header::regenerate_line(regenerate);
    let v = top_verilog_with(cfg, regenerate)?;
    let p = cfg.clock.ecp5(TOP)?;
    Ok(vec![
        ProjectFile {
            path: format!("hdl_out/{TOP}.v").into(),
            text: v,
        },
        ProjectFile {
            path: LPF_PATH.into(),
            text: crate::gen::lpf::board_lpf(cfg.board, p, &header),
        },
        ProjectFile {
            path: "hdl_out/ulx3s/Makefile".into(),
            text: crate::gen::ecp5_make::makefile(
                cfg.board.device,
                TOP,
                &[format!("../{TOP}.v")],
                &format!("../../{LPF_PATH}"),
                &header,
            ),
        },
    ])
}
