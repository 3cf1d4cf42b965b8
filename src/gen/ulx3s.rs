//! The ULX3S project's generated files: the top's Verilog with its header, its
//! LPF and the open-flow Makefile (the top itself is built in `boards::ulx3s`).

use super::ecp5_make::makefile;
use super::header::regenerate_line;
use super::lpf::board_lpf;
use super::verilog::export_verilog;
use super::Generated;
use crate::boards::ulx3s::{with_top, LPF_PATH, TOP};
use crate::boards::{join, BoardConfig};
use crate::error::Result;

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

/// The exported top's Verilog for `cfg`, with `regenerate` in its header.
pub fn top_verilog_with(cfg: &BoardConfig, regenerate: &str) -> Result<String> {
    let mut h = describe(cfg)?;
    h.push(regenerate_line(regenerate));
    with_top(cfg, |top| export_verilog(top, TOP, &h))
}

/// The top's Verilog, its LPF and the open-flow Makefile (`hdl_out/refocus_ulx3s.v`,
/// `constraints/ulx3s.lpf`, `hdl_out/ulx3s/Makefile`).
pub fn project_files(cfg: &BoardConfig, regenerate: &str) -> Result<Vec<Generated>> {
    let header = regenerate_line(regenerate);
    let v = top_verilog_with(cfg, regenerate)?;
    let p = cfg.clock.ecp5(TOP)?;
    Ok(vec![
        Generated {
            path: format!("hdl_out/{TOP}.v").into(),
            text: v,
        },
        Generated {
            path: LPF_PATH.into(),
            text: board_lpf(cfg.board, p, &header),
        },
        Generated {
            path: "hdl_out/ulx3s/Makefile".into(),
            text: makefile(
                cfg.board.device,
                TOP,
                &[format!("../{TOP}.v")],
                &format!("../../{LPF_PATH}"),
                &header,
            ),
        },
    ])
}
