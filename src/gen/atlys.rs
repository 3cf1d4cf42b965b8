//! The Atlys project's generated files: the top's Verilog with its header, its
//! UCF and the ISE build script and Makefile (the top itself is built in
//! `boards::atlys`).

use super::header::{regenerate_line, GenerateOptions};
use super::ise::{build_tcl, makefile};
use super::ucf::board_ucf;
use super::verilog::export_verilog;
use super::Generated;
use crate::boards::atlys::{with_top, TOP};
use crate::boards::{join, BoardConfig, Input};
use crate::error::Result;

/// Header lines of the exported top (before the regenerate line).
pub fn describe(cfg: &BoardConfig) -> Vec<String> {
    let (x0, y0) = cfg.window();
    let c = &cfg.core;
    let source = match cfg.input {
        Input::Pattern => "built-in plenoptic test source".to_string(),
        Input::Hdmi => format!(
            "HDMI input on J3 (a {} source; EDID on its DDC; black unless locked, LD6)",
            cfg.video.name
        ),
    };
    let core = match &cfg.stack {
        None => format!(
            "refocusing core (m = {}, {} x {} lenses, {} channel(s), {}; shifts [{}] by slide switches sw[3:0]),",
            c.m,
            c.lenses.0,
            c.lenses.1,
            c.channels,
            c.model,
            join(&c.shifts).replace(',', ", ")
        ),
        Some(s) => format!(
            "focal-stack core (m = {}, {} x {} lenses, {} channel(s), {}; slices a' = [{}], focus radius {}; \
             views by slide switches sw[3:0], shown on LD2-5: 0 = all-in-focus, 1 = depth as grey \
             floor(255 j / (K - 1)) for slice j of K, 2 + j = slice j; larger settings show the last),",
            c.m,
            c.lenses.0,
            c.lenses.1,
            c.channels,
            c.model,
            join(&s.shifts).replace(',', ", "),
            s.radius
        ),
    };
    vec![
        format!(
            "{TOP}: {} ({}) top level: {source},",
            cfg.board.title,
            cfg.board.device.part_name().to_uppercase()
        ),
        core,
        format!(
            "{} x {} input at ({x0}, {y0}) in {} ({}), HDMI out on J2.",
            c.width(),
            c.height(),
            cfg.video.name,
            cfg.video.raster()
        ),
        format!(
            "Pixel clock {:.6} MHz ({:+.3} ppm), serial {:.3} Mb/s per lane.",
            cfg.clock.pixel_mhz(),
            cfg.clock.ppm(),
            cfg.clock.serial_mhz()
        ),
    ]
}

/// The exported top's Verilog for `cfg`, with `regenerate` (a command line) in
/// its header: the stable entry point for simulating or synthesising the top.
pub fn top_verilog_with(cfg: &BoardConfig, regenerate: &str) -> Result<String> {
    with_top(cfg, |top| {
        let mut h = describe(cfg);
        h.push(regenerate_line(regenerate));
        export_verilog(top.block(), TOP, &h)
    })
}

/// [`top_verilog_with`] with the `generate` command line that makes `cfg`.
pub fn top_verilog(cfg: &BoardConfig) -> Result<String> {
    top_verilog_with(cfg, &regenerate_command(cfg))
}

/// The `generate` command line for a board config (core options as the top's,
/// `--shifts` left at its default).
pub fn regenerate_command(cfg: &BoardConfig) -> String {
    let c = &cfg.core;
    GenerateOptions {
        m: c.m,
        lenses: c.lenses,
        channels: c.channels,
        shifts: vec![4],
        model: c.model,
        interp: c.interp,
        anchor: c.anchor,
        board: Some(cfg.board.name.to_string()),
        device: None,
        board_shifts: c.shifts.clone(),
        video: cfg.video.name.to_string(),
        input: cfg.input.name().to_string(),
        stack: cfg.stack.as_ref().map(|s| (s.shifts.clone(), s.radius)),
    }
    .command()
}

/// Where the UCF goes, relative to the output root.
pub const UCF_PATH: &str = "constraints/atlys.ucf";

/// The top's Verilog, its UCF and the ISE build script and Makefile
/// (`hdl_out/refocus_atlys.v`, `constraints/atlys.ucf`, `hdl_out/ise/build.tcl`,
/// `hdl_out/ise/Makefile`), each with `regenerate` in its header.
pub fn project_files(cfg: &BoardConfig, regenerate: &str) -> Result<Vec<Generated>> {
    let header = regenerate_line(regenerate);
    let (v, ucf) = with_top(cfg, |top| {
        let mut h = describe(cfg);
        h.push(header.clone());
        Ok((
            export_verilog(top.block(), TOP, &h)?,
            board_ucf(cfg, &top.ucf_lines(), TOP, &header),
        ))
    })?;
    let ucf_rel = format!("../../{UCF_PATH}");
    let sources = vec![format!("../{TOP}.v")];
    let dev = cfg.board.device;
    Ok(vec![
        Generated {
            path: format!("hdl_out/{TOP}.v").into(),
            text: v,
        },
        Generated {
            path: UCF_PATH.into(),
            text: ucf,
        },
        Generated {
            path: "hdl_out/ise/build.tcl".into(),
            text: build_tcl(dev, TOP, &sources, &ucf_rel, &header),
        },
        Generated {
            path: "hdl_out/ise/Makefile".into(),
            text: makefile(dev, TOP, &sources, &ucf_rel, &header),
        },
    ])
}
