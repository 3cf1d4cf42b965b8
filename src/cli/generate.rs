//! `refocus-hdl generate`: the core's Verilog, its testbench, and (for a board)
//! the Spartan-6 top level, its UCF and ISE build scripts — then a resource
//! report from Yosys.

use crate::boards::BoardConfig;
use crate::error::{Error, Result};
use crate::gen::core::{core_verilog, regenerate_command, CORE_TOP};
use crate::gen::header::{regenerate_line, GenerateOptions};
use crate::gen::testbench::{core_testbench, write_tb_data};
use crate::gen::Generated;
use crate::hdl::core::{plan_on, CoreConfig};
use crate::hdl::stack::{StackHwConfig, STACK_TOP};
use crate::hdl::video::tmds::{tmds_header, TmdsEncoder};
use crate::outln;
use crate::reference::video_timing::video_format;
use crate::reference::{Anchor, Interp, Model, ModelKind};
use crate::sim::tools::available;
use crate::sim::yosys::synth_xc6s;
use rust_hdl::prelude::*;
use std::path::{Path, PathBuf};

/// Boards the generator has a top level for.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Board {
    /// Digilent Atlys (XC6SLX45-3CSG324), HDMI out on J2.
    Atlys,
    /// Radiona ULX3S (LFE5U-85F/45F/25F/12F, speed 6), TMDS out on GPDI.
    Ulx3s,
    /// The core and its testbench only.
    None,
}

/// Generate synthesizable Verilog for a refocusing core (default: the paper's
/// configuration, m = 6, 190 × 120 lenses, RGB, shift 4, lut F = 4), its
/// self-checking testbench, and the Atlys top level with UCF and ISE scripts.
/// The top is built from the same `--m`, `--lenses`, `--channels`, `--model`
/// and `--frac-bits` as the core, with `--board-shifts` on its switches, for
/// `--video`.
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
    /// Fraction bits F of the lut model (0..=12, default 4; lut only).
    #[arg(long)]
    pub frac_bits: Option<u32>,
    /// Upsampling between lenses: nearest (the paper's) or linear (SPEC §9).
    #[arg(long, default_value = "nearest")]
    pub interp: Interp,
    /// Which view stays in place (SPEC §2): centre (the picture stays put when
    /// the shift changes) or first (eq. 13 exactly).
    #[arg(long, default_value = "centre")]
    pub anchor: Anchor,
    /// Board top level to generate as well.
    #[arg(long, value_enum, default_value = "atlys")]
    pub board: Board,
    /// The part: for --board ulx3s 85k (default), 45k, 25k or 12k; for --board
    /// none the part the core's plan is checked against (xc6slx45, lfe5u-85f, ...;
    /// default xc6slx45); the Atlys carries only the xc6slx45.
    #[arg(long)]
    pub device: Option<String>,
    /// Shifts the board's slide switches choose among (index = switch value;
    /// default 0,2,4,6; not with --stack, whose views the switches choose).
    #[arg(long, allow_hyphen_values = true)]
    pub board_shifts: Option<String>,
    /// Video mode of the board top: 720p60 or 1080p30 (both 74.25 MHz), or tiny
    /// (a 24 x 12 raster for simulation).
    #[arg(long, default_value = "720p60")]
    pub video: String,
    /// The board top's video source: the built-in test pattern, or HDMI in
    /// (Atlys J3; the frame centred in --video's raster).
    #[arg(long, value_enum, default_value = "pattern")]
    pub input: InputKind,
    /// Directory the `hdl_out/`, `constraints/`, `testbench/` trees go into.
    #[arg(long, default_value = ".")]
    pub out: PathBuf,
    /// Skip the Yosys resource report.
    #[arg(long)]
    pub no_synth: bool,
    /// Also write the testbench's input.hex and golden.hex into this directory.
    #[arg(long)]
    pub tb_data: Option<PathBuf>,
    /// Also write the focal-stack core `hdl_out/refocus_stack.v` for these
    /// slices: `A0..=A1[:STEP]` or a list `A,B,C` (from --m, --lenses,
    /// --channels, --model, --frac-bits, --interp, --focus-radius); with
    /// --board atlys the board top carries the stack, its switches choosing
    /// the view (0 all-in-focus, 1 depth, 2 + j slice j).
    #[arg(long, allow_hyphen_values = true)]
    pub stack: Option<String>,
    /// Focus window radius of the stack core (`(2r+1)²`; default 3; needs --stack).
    #[arg(long)]
    pub focus_radius: Option<usize>,
}

use super::args::parse_lenses;

/// `--board-shifts` when not given.
pub const DEFAULT_BOARD_SHIFTS: &str = "0,2,4,6";

/// `--input`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum InputKind {
    Pattern,
    Hdmi,
}
pub use super::args::parse_shift_list;

impl Args {
    /// `--model` with `--frac-bits` (refused unless lut).
    pub fn model(&self) -> Result<Model> {
        super::args::model(self.model, self.frac_bits)
    }
    pub fn core_config(&self) -> Result<CoreConfig> {
        let lenses = parse_lenses(&self.lenses, "--lenses")?;
        super::args::check_core_frame(self.m, lenses, "--lenses")?;
        let cfg = CoreConfig {
            m: self.m,
            lenses,
            channels: self.channels,
            shifts: parse_shift_list(&self.shifts)?,
            model: self.model()?,
            interp: self.interp,
            anchor: self.anchor,
        };
        cfg.validate()?;
        Ok(cfg)
    }

    /// `--board-shifts` as given, or its default.
    pub fn board_shifts(&self) -> &str {
        self.board_shifts.as_deref().unwrap_or(DEFAULT_BOARD_SHIFTS)
    }

    /// `--stack` and `--focus-radius` as the stack core's configuration (the
    /// core's other options), `None` without `--stack`.
    pub fn stack_config(&self) -> Result<Option<StackHwConfig>> {
        let Some(spec) = &self.stack else {
            if self.focus_radius.is_some() {
                return Err(Error::usage(
                    "--focus-radius sets the stack core's focus window: it needs --stack",
                ));
            }
            return Ok(None);
        };
        let core = self.core_config()?;
        if core.anchor != crate::reference::Anchor::First {
            return Err(Error::usage(
                "--stack: the stack core refocus_stack is not registered yet (anchor first only: its slices share view 0's delay line, which anchor centre makes shift-dependent); pass --anchor first",
            ));
        }
        Ok(Some(StackHwConfig {
            m: core.m,
            lenses: core.lenses,
            channels: core.channels,
            shifts: super::args::parse_stack(spec)?,
            model: core.model,
            interp: core.interp,
            radius: self
                .focus_radius
                .unwrap_or(crate::reference::focus::DEFAULT_RADIUS),
        }))
    }

    /// The board top's configuration: the core's options with `--board-shifts`
    /// (or, with `--stack`, the stack core), at `--video`.
    pub fn board_config(&self) -> Result<BoardConfig> {
        let stack = self.stack_config()?;
        let shifts = match &stack {
            Some(s) => s.shifts.clone(),
            None => parse_shift_list(self.board_shifts())?,
        };
        let core = CoreConfig {
            shifts,
            ..self.core_config()?
        };
        let b = self
            .board_data()?
            .ok_or_else(|| Error::usage("--board none has no top level"))?;
        if self.input == InputKind::Hdmi && !b.hdmi_input {
            return Err(Error::usage(format!(
                "--input hdmi: the {} has no HDMI input; use --input pattern",
                b.title
            )));
        }
        let mut cfg = BoardConfig::new(b, video_format(&self.video)?, core)?;
        if let Some(s) = &stack {
            cfg = cfg.with_stack(&s.shifts, s.radius);
        }
        if self.input == InputKind::Hdmi {
            cfg = cfg.with_hdmi_input();
        }
        if stack.is_some() && self.board_shifts.is_some() {
            return Err(Error::usage(format!(
                "{}: its switches choose the stack's views (0 all-in-focus, 1 depth, 2 + j slice j); \
                 --board-shifts does not apply with --stack: drop it",
                cfg.design()
            )));
        }
        cfg.validate()?;
        Ok(cfg)
    }

    /// The board `--board` and `--device` name (`None` for `--board none`).
    pub fn board_data(&self) -> Result<Option<&'static crate::boards::Board>> {
        Ok(match self.board {
            Board::Atlys => {
                let b = &crate::boards::atlys::ATLYS;
                if let Some(d) = &self.device {
                    if !crate::device::by_id(d)?.id.eq(b.device.id) {
                        return Err(Error::usage(format!(
                            "--device {d}: the {} carries only the {}",
                            b.title, b.device.id
                        )));
                    }
                }
                Some(b)
            }
            Board::Ulx3s => Some(crate::boards::ulx3s::board_for(self.device.as_deref())?),
            Board::None => None,
        })
    }

    /// The part plans and refusals are checked against: the board's, or
    /// `--device` with `--board none` (default: the Atlys's part).
    pub fn device(&self) -> Result<&'static crate::device::Device> {
        match (self.board_data()?, &self.device) {
            (Some(b), _) => Ok(b.device),
            (None, Some(d)) => crate::device::by_id(d),
            (None, None) => Ok(crate::device::DEFAULT),
        }
    }

    /// Every option, as the regenerate line of every file's header.
    pub fn options(&self) -> Result<GenerateOptions> {
        let cfg = self.core_config()?;
        Ok(GenerateOptions {
            m: cfg.m,
            lenses: cfg.lenses,
            channels: cfg.channels,
            shifts: cfg.shifts,
            model: cfg.model,
            interp: cfg.interp,
            anchor: cfg.anchor,
            board: self.board_data()?.map(|b| b.name.to_string()),
            device: self.device.as_ref().map(|d| d.to_ascii_lowercase()),
            board_shifts: parse_shift_list(self.board_shifts())?,
            video: self.video.clone(),
            input: format!("{:?}", self.input).to_lowercase(),
            stack: self.stack_config()?.map(|s| (s.shifts, s.radius)),
        })
    }
}

/// Every file `generate` writes for these arguments (nothing is written).
pub fn generate_files(args: &Args) -> Result<Vec<Generated>> {
    let cfg = args.core_config()?;
    let regen = args.options()?.command();
    // the board top is checked before anything is built
    let board = match args.board {
        Board::Atlys | Board::Ulx3s => Some(args.board_config()?),
        Board::None if args.input == InputKind::Hdmi => {
            return Err(Error::usage(
                "--input hdmi is a board top's source: it needs --board atlys",
            ))
        }
        Board::None => {
            args.device()?;
            None
        }
    };
    let (core, t) = core_verilog(&cfg)?;
    // the core's own header names its own options; every file gets all of them
    let core = core.replacen(&regenerate_command(&cfg), &regen, 1);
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
    if let Some(sc) = args.stack_config()? {
        let mut st = crate::gen::stack::stack_file(&sc)?;
        // as the core's: its header's command carries every option
        st.text = st
            .text
            .replacen(&crate::gen::stack::regenerate_command(&sc), &regen, 1);
        files.push(st);
    }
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
                regenerate_line(&regen),
            ],
        )?,
    });
    // HDMI input: the receiver's decoder and the EDID.
    files.extend(crate::gen::dvi_rx::dvi_rx_files(
        &video_format(&args.video)?,
        &regen,
    )?);
    if let Some(b) = &board {
        files.extend(crate::gen::board_files::project_files(b, &regen)?);
    }
    Ok(files)
}

/// The whole tree, all or nothing (see [`crate::output`]).
fn tree(out: &Path, files: &[Generated]) -> crate::output::Tree {
    let mut t = crate::output::Tree::new(out, "--out");
    for f in files {
        t.add(&f.path, f.text.as_bytes());
    }
    t
}

pub fn run(args: Args) -> Result<()> {
    // Until the board plug-ins land, generate plans for the XC6SLX45 only
    // (`build --board none --device lfe5u-85f` places the core on an ECP5).
    if let Some(d) = args
        .device
        .as_deref()
        .filter(|d| !d.eq_ignore_ascii_case("xc6slx45"))
    {
        return Err(Error::usage(format!(
            "--device {d}: generate checks plans against the xc6slx45 only; use `build --board none --device {d}`"
        )));
    }
    let cfg = args.core_config()?;
    // Checked even when no board uses them: a bad value is never ignored.
    super::args::shifts(
        args.board_shifts(),
        "--board-shifts",
        super::args::MAX_CORE_SHIFTS,
    )?;
    let dev = args.device()?;
    let (_, vp, t) = plan_on(&cfg, dev, "the core refocus_core", "--shifts")?;
    // Everything is built in memory first: a bad configuration writes nothing.
    let files = generate_files(&args)?;
    // Every output path is checked before the (slow) synthesis.
    let tree = tree(&args.out, &files);
    tree.validate()?;
    if let Some(d) = &args.tb_data {
        crate::output::validate(
            d,
            "--tb-data",
            &[PathBuf::from("input.hex"), PathBuf::from("golden.hex")],
        )?;
    }
    outln!(
        "core: m = {}, {} x {} lenses, {} channel(s), shifts {:?}, {}",
        cfg.m,
        cfg.lenses.0,
        cfg.lenses.1,
        cfg.channels,
        cfg.shifts,
        cfg.model
    )?;
    outln!(
        "  latency {} line periods + {} cycles; least idle {} cycles a line, {} line periods a frame",
        t.dv, t.pixel_latency, t.min_line_idle, t.min_frame_idle_lines
    )?;
    outln!(
        "  row banks: {:?} rows of {} ({} words per channel)",
        vp.slots,
        vp.width,
        vp.bank_words().iter().sum::<usize>()
    )?;
    if !args.no_synth && dev.kind != crate::device::Family::Spartan6 {
        outln!(
            "(no Yosys report for the {}: its resources and timing come from the open flow, \
             make -C hdl_out/ulx3s)",
            dev.name
        )?;
    } else if !args.no_synth {
        if available("yosys") {
            let board_top = args.board_data()?.map(|b| b.top);
            // Removed on every path out, errors included.
            let scratch = crate::output::TempDir::new("refocus-hdl-synth")?;
            let dir = scratch.path();
            for f in &files {
                let top = match f.path.file_stem().and_then(|s| s.to_str()) {
                    Some(t) if t == CORE_TOP || Some(t) == board_top || t == STACK_TOP => t,
                    _ => continue,
                };
                outln!("synthesising {top} with yosys synth_xilinx -flatten -family xc6s ...")?;
                let r = synth_xc6s(&f.text, top, &dir.join(top), &[])?;
                outln!("  {}", r.summary(&dev.capacity))?;
                if r.latches > 0 || r.undriven > 0 {
                    return Err(Error::Tool(format!(
                        "{} latches and {} undriven nets in {top}",
                        r.latches, r.undriven
                    )));
                }
                if let Some(over) = r.does_not_fit(&dev.capacity) {
                    let what = if top == STACK_TOP {
                        "the stack core refocus_stack (change --stack, --channels or --focus-radius)"
                    } else if top == CORE_TOP {
                        "the core refocus_core (change --shifts, --lenses or --model)"
                    } else if args.stack.is_some() {
                        &format!("the board top {top} with the stack (change --stack, --channels or --focus-radius)")
                    } else {
                        &format!("the board top {top} (change --board-shifts, --lenses or --model)")
                    };
                    return Err(Error::DoesNotFit(format!(
                        "{what} does not fit the {}: {over}",
                        dev.name
                    )));
                }
            }
        } else {
            outln!("(yosys not installed: no resource report; install it or pass --no-synth)")?;
        }
    }
    // The testbench data is computed and staged before the tree moves in.
    let tb = match &args.tb_data {
        Some(d) => {
            let scratch = crate::output::TempDir::new("refocus-hdl-tb-data")?;
            write_tb_data(&cfg, scratch.path())?;
            let mut t = crate::output::Tree::new(d, "--tb-data");
            for n in ["input.hex", "golden.hex"] {
                let p = scratch.path().join(n);
                t.add(n, std::fs::read(&p).map_err(|e| Error::io(&p, e))?);
            }
            Some(t)
        }
        None => None,
    };
    for p in tree.commit()? {
        outln!("wrote {}", p.display())?;
    }
    if let Some(t) = tb {
        let d = t.root().to_path_buf();
        t.commit()?;
        outln!("wrote {}/input.hex and golden.hex", d.display())?;
    }
    Ok(())
}
