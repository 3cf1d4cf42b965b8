//! `refocus-hdl generate`: the core's Verilog, its testbench, and (for a board)
//! the Spartan-6 top level, its UCF and ISE build scripts — then a resource
//! report from Yosys.

use crate::cli::refocus::parse_shifts;
use crate::error::{Error, Result};
use crate::gen::core::{core_verilog, regenerate_command, CORE_TOP};
use crate::gen::testbench::{core_testbench, write_tb_data};
use crate::hdl::atlys::{AtlysConfig, RefocusAtlys};
use crate::hdl::core::{plan, CoreConfig};
use crate::hdl::tmds::{tmds_header, TmdsEncoder};
use crate::reference::{Model, ModelKind};
use crate::sim::tools::available;
use crate::sim::yosys::{synth_xc6s, XC6SLX45};
use rust_hdl::prelude::*;
use std::path::{Path, PathBuf};

/// Boards the generator has a top level for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Board {
    /// Digilent Atlys (XC6SLX45-3CSG324), HDMI out on J2.
    Atlys,
    /// The core and its testbench only.
    None,
}

/// Generate synthesizable Verilog for a refocusing core (default: the paper's
/// configuration, m = 6, 190 × 120 lenses, RGB, shift 4, lut F = 4), its
/// self-checking testbench, and the Atlys top level with UCF and ISE scripts.
///
/// Writes `hdl_out/refocus_core.v`, `hdl_out/tmds_encoder.v`,
/// `testbench/refocus_core_tb.v` and, for `--board atlys`,
/// `hdl_out/refocus_atlys.v`, `constraints/atlys.ucf`, `hdl_out/ise/build.tcl`,
/// `hdl_out/ise/Makefile`, all under `--out`. Same parameters, same bytes.
#[derive(clap::Args, Debug)]
pub struct Args {
    /// Pixels per side of one micro image (2..=16).
    #[arg(long, default_value_t = 6)]
    pub m: usize,
    /// Micro lenses `n_s,n_t`.
    #[arg(long, default_value = "190,120")]
    pub lenses: String,
    /// 1 (mono) or 3 (RGB).
    #[arg(long, default_value_t = 3)]
    pub channels: usize,
    /// Shift(s) a' of the core: `4`, `0,2,4,6` (run-time `shift_sel`) or `A0..=A1`.
    #[arg(long, alias = "shift", default_value = "4", allow_hyphen_values = true)]
    pub shifts: String,
    /// Arithmetic: exact or lut (float is never synthesised).
    #[arg(long, default_value = "lut")]
    pub model: ModelKind,
    /// Fraction bits F of the lut model (0..=12).
    #[arg(long, default_value_t = 4)]
    pub frac_bits: u32,
    /// Board top level to generate as well.
    #[arg(long, value_enum, default_value = "atlys")]
    pub board: Board,
    /// Shifts the board's slide switches choose among (index = switch value).
    #[arg(long, default_value = "0,2,4,6", allow_hyphen_values = true)]
    pub board_shifts: String,
    /// Directory the `hdl_out/`, `constraints/`, `testbench/` trees go into.
    #[arg(long, default_value = ".")]
    pub out: PathBuf,
    /// Skip the Yosys resource report.
    #[arg(long)]
    pub no_synth: bool,
    /// Also write the testbench's input.hex and golden.hex into this directory.
    #[arg(long)]
    pub tb_data: Option<PathBuf>,
}

/// A shift list: `4`, `0,2,4,6`, or `A0..=A1`.
pub fn parse_shift_list(s: &str) -> Result<Vec<i64>> {
    if s.contains(',') {
        s.split(',')
            .map(|t| {
                t.trim()
                    .parse::<i64>()
                    .map_err(|_| Error::usage(format!("shift list '{s}': '{t}' is not an integer")))
            })
            .collect()
    } else {
        parse_shifts(s)
    }
}

fn parse_lenses(s: &str) -> Result<(usize, usize)> {
    let bad = || Error::usage(format!("--lenses '{s}': expected two counts, e.g. 190,120"));
    let (a, b) = s.split_once(',').ok_or_else(bad)?;
    Ok((
        a.trim().parse().map_err(|_| bad())?,
        b.trim().parse().map_err(|_| bad())?,
    ))
}

impl Args {
    pub fn core_config(&self) -> Result<CoreConfig> {
        let cfg = CoreConfig {
            m: self.m,
            lenses: parse_lenses(&self.lenses)?,
            channels: self.channels,
            shifts: parse_shift_list(&self.shifts)?,
            model: Model::new(self.model, self.frac_bits),
        };
        cfg.validate()?;
        Ok(cfg)
    }
}

/// One generated file: path relative to `--out`, and its text.
pub struct Generated {
    pub path: PathBuf,
    pub text: String,
}

/// Every file `generate` writes for these arguments (nothing is written).
pub fn generate_files(args: &Args) -> Result<Vec<Generated>> {
    let cfg = args.core_config()?;
    let regen = regenerate_command(&cfg);
    let (core, t) = core_verilog(&cfg)?;
    let mut files = vec![
        Generated {
            path: PathBuf::from(format!("hdl_out/{CORE_TOP}.v")),
            text: core,
        },
        Generated {
            path: PathBuf::from(format!("testbench/{CORE_TOP}_tb.v")),
            text: core_testbench(&cfg, &t, &regen)?,
        },
    ];
    let mut enc = TmdsEncoder::default();
    enc.connect_all();
    files.push(Generated {
        path: PathBuf::from("hdl_out/tmds_encoder.v"),
        text: crate::gen::verilog::export_verilog(
            &enc,
            "tmds_encoder",
            &[
                tmds_header().trim_start_matches("//").trim().to_string(),
                "DVI 1.0 TMDS encoder (SPEC §5): clock, de, ctrl[1:0] (bit 1 = c1), data[7:0], tmds[9:0] (bit 0 first).".into(),
                "Generated by refocus-hdl; do not edit. Regenerate with: refocus-hdl generate".into(),
            ],
        )?,
    });
    // HDMI input (issue 10, dvirx): the receiver's decoder and the EDID.
    files.extend(crate::gen::dvi_rx::dvi_rx_files()?);
    if args.board == Board::Atlys {
        files.extend(atlys_files(args)?);
    }
    Ok(files)
}

fn atlys_files(args: &Args) -> Result<Vec<Generated>> {
    let mut acfg = AtlysConfig::paper(&parse_shift_list(&args.board_shifts)?)?;
    acfg.model = Model::new(args.model, args.frac_bits);
    acfg.validate()?;
    let shifts: Vec<String> = acfg.shifts.iter().map(|s| s.to_string()).collect();
    let regen = format!(
        "refocus-hdl generate --board atlys --board-shifts={} --model {} --frac-bits {}",
        shifts.join(","),
        args.model,
        args.frac_bits
    );
    let header = format!("Generated by refocus-hdl; do not edit. Regenerate with: {regen}");
    let mut top = RefocusAtlys::new(&acfg)?;
    top.connect_all();
    let v = crate::gen::verilog::export_verilog(
        &top,
        "refocus_atlys",
        &[
            "refocus_atlys: Digilent Atlys (XC6SLX45-3CSG324) top level: built-in plenoptic test source,".into(),
            format!(
                "refocusing core (shifts [{}] by slide switches sw[3:0]), 1140 x 720 centred in 720p60, HDMI out on J2.",
                shifts.join(", ")
            ),
            format!(
                "Pixel clock {:.6} MHz ({:+.3} ppm), serial {:.3} Mb/s per lane.",
                acfg.clock.pixel_mhz(),
                acfg.clock.ppm(),
                acfg.clock.serial_mhz()
            ),
            header.clone(),
        ],
    )?;
    let top_name = "refocus_atlys";
    let ucf = "../../constraints/atlys.ucf";
    let sources = vec![format!("../{top_name}.v")];
    Ok(vec![
        Generated {
            path: PathBuf::from(format!("hdl_out/{top_name}.v")),
            text: v,
        },
        Generated {
            path: PathBuf::from("constraints/atlys.ucf"),
            text: crate::gen::ucf::atlys_ucf(&top, &acfg, top_name, &header),
        },
        Generated {
            path: PathBuf::from("hdl_out/ise/build.tcl"),
            text: crate::gen::ise::build_tcl(top_name, &sources, ucf, &header),
        },
        Generated {
            path: PathBuf::from("hdl_out/ise/Makefile"),
            text: crate::gen::ise::makefile(top_name, &sources, ucf, &header),
        },
    ])
}

fn write(out: &Path, files: &[Generated]) -> Result<()> {
    for f in files {
        let p = out.join(&f.path);
        if let Some(d) = p.parent() {
            std::fs::create_dir_all(d).map_err(|e| Error::io(d, e))?;
        }
        std::fs::write(&p, &f.text).map_err(|e| Error::io(&p, e))?;
        println!("wrote {}", p.display());
    }
    Ok(())
}

pub fn run(args: Args) -> Result<()> {
    let cfg = args.core_config()?;
    let (_, vp, t) = plan(&cfg)?;
    // Everything is built in memory first: a bad configuration writes nothing.
    let files = generate_files(&args)?;
    println!(
        "core: m = {}, {} x {} lenses, {} channel(s), shifts {:?}, {}",
        cfg.m, cfg.lenses.0, cfg.lenses.1, cfg.channels, cfg.shifts, cfg.model
    );
    println!(
        "  latency {} line periods + {} cycles; least idle {} cycles a line, {} line periods a frame",
        t.dv, t.pixel_latency, t.min_line_idle, t.min_frame_idle_lines
    );
    println!(
        "  row banks: {:?} rows of {} ({} words per channel)",
        vp.slots,
        vp.width,
        vp.bank_words().iter().sum::<usize>()
    );
    if !args.no_synth {
        if available("yosys") {
            let dir =
                std::env::temp_dir().join(format!("refocus-hdl-synth-{}", std::process::id()));
            for f in &files {
                let top = match f.path.file_stem().and_then(|s| s.to_str()) {
                    Some(t) if t == CORE_TOP || t == "refocus_atlys" => t,
                    _ => continue,
                };
                println!("synthesising {top} with yosys synth_xilinx -flatten -family xc6s ...");
                let r = synth_xc6s(&f.text, top, &dir, &[])?;
                println!("  {}", r.summary(&XC6SLX45));
                if r.latches > 0 || r.undriven > 0 {
                    return Err(Error::Tool(format!(
                        "{} latches and {} undriven nets in {top}",
                        r.latches, r.undriven
                    )));
                }
                if let Some(over) = r.does_not_fit(&XC6SLX45) {
                    return Err(Error::DoesNotFit(format!(
                        "{top} does not fit the XC6SLX45: {over}"
                    )));
                }
            }
            let _ = std::fs::remove_dir_all(&dir);
        } else {
            println!("(yosys not installed: no resource report; install it or pass --no-synth)");
        }
    }
    write(&args.out, &files)?;
    if let Some(d) = &args.tb_data {
        write_tb_data(&cfg, d)?;
        println!("wrote {}/input.hex and golden.hex", d.display());
    }
    Ok(())
}
