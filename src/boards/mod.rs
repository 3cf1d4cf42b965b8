//! Boards as plug-ins (after rust-hdl's `OpalKellyBSP` trait with its per-board
//! `pins.rs`, and litex-boards' platform files): a [`Board`] (`board.rs`) says
//! which part it carries, its pins, its oscillator, clocking primitives,
//! serialiser and constraint format, and which functions build its files; a
//! [`BoardConfig`] is one top level to build on it — video mode, the core's
//! geometry, channels, model and switch-selectable shifts, the test source and
//! the clock plan. A new board is one folder here (`atlys`, `ulx3s`) and one
//! line in [`BOARDS`]; nothing generic names a board or a part.

pub mod atlys;
pub mod board;
pub mod clock;
pub mod ulx3s;

pub use board::{Board, ConstraintFormat, Pin};
pub use clock::BoardClock;

use crate::error::{Error, Result};
use crate::hdl::core::{self, CoreConfig};
use crate::hdl::stack::{self, StackHwConfig};
use crate::hdl::video::pipe_config::PipeConfig;
use crate::reference::test_source::TestSourceConfig;
use crate::reference::tmds::TmdsEncoder;
use crate::reference::video_timing::{default_format, VideoFormat};
use crate::reference::{video_pipe, Frame};

/// The board top's video source (`generate --input`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub enum Input {
    /// The built-in plenoptic test pattern.
    #[default]
    Pattern,
    /// HDMI input (Atlys J3, SPEC §10): the received frame, centred.
    Hdmi,
}

impl Input {
    pub fn name(self) -> &'static str {
        match self {
            Input::Pattern => "pattern",
            Input::Hdmi => "hdmi",
        }
    }
}

/// `generate --stack` on a board: the focal-stack core's slices and focus
/// window; the switches then choose its views (0 all-in-focus, 1 depth,
/// `2 + j` slice `j`).
#[derive(Clone, Debug, PartialEq)]
pub struct BoardStack {
    pub shifts: Vec<i64>,
    pub radius: usize,
}

/// Block RAM of a board top's own logic (test source, receiver, EDID,
/// transmitter), RAMB16 equivalents: none (Yosys `synth_xilinx -family xc6s`
/// of the pattern and HDMI-input tops maps exactly the core's estimate).
pub const BOARD_OWN_RAMB16: f64 = 0.0;

/// One top level for a board: what `generate --board ...` builds it from.
#[derive(Clone, Debug)]
pub struct BoardConfig {
    pub board: &'static Board,
    pub video: VideoFormat,
    /// The top's core: `--m`, `--lenses`, `--channels`, `--model`, `--frac-bits`,
    /// and as `shifts` the switch-selectable `--board-shifts`.
    pub core: CoreConfig,
    /// The built-in source's picture (its geometry is the core's).
    pub source: TestSourceConfig,
    pub clock: BoardClock,
    /// `--input`: the test pattern or HDMI in.
    pub input: Input,
    /// `--stack`: the focal-stack core in place of the refocusing core.
    pub stack: Option<BoardStack>,
}

impl BoardConfig {
    /// A top for `board` at `video` with `core`; the test source renders its two
    /// planes for the core's `m` and window, clocks from the board's oscillator.
    pub fn new(board: &'static Board, video: VideoFormat, core: CoreConfig) -> Result<Self> {
        let clock = BoardClock::plan(board.clock_mhz, video.pixel_mhz, &board.device.pll)?;
        Ok(BoardConfig {
            board,
            video,
            source: TestSourceConfig::for_window(core.m, core.lenses.0, core.lenses.1),
            core,
            clock,
            input: Input::Pattern,
            stack: None,
        })
    }
    /// The Atlys at 720p60 with the paper's core (m = 6, 190 × 120, RGB, lut
    /// F = 4) and the given switch-selectable shifts.
    pub fn paper(shifts: &[i64]) -> Result<Self> {
        let core = CoreConfig {
            shifts: shifts.to_vec(),
            ..CoreConfig::paper()
        };
        Self::new(&atlys::ATLYS, default_format(), core)
    }
    /// The Atlys in the tiny test mode (24 × 12 cycles a frame): m = 2, 6 × 3
    /// lenses, RGB, shifts {0, 2}, a test picture with features at this size.
    pub fn tiny() -> Result<Self> {
        let core = CoreConfig {
            m: 2,
            lenses: (6, 3),
            shifts: vec![0, 2],
            ..CoreConfig::paper()
        };
        let mut cfg = Self::new(
            &atlys::ATLYS,
            crate::reference::video_timing::video_format("tiny")?,
            core,
        )?;
        cfg.source = TestSourceConfig {
            m: 2,
            n_s: 6,
            n_t: 3,
            back_shift: 1,
            front_shift: 2,
            back_log2: 1,
            front_log2: 0,
            front_rect: [3, 1, 8, 4],
            ..TestSourceConfig::default()
        };
        Ok(cfg)
    }

    /// The design refusals name: `refocus_atlys (720p60)`, with
    /// `, --input hdmi` for the HDMI-input top and `, --stack` for the stack top.
    pub fn design(&self) -> String {
        let input = match self.input {
            Input::Pattern => "",
            Input::Hdmi => ", --input hdmi",
        };
        let stack = if self.stack.is_some() {
            ", --stack"
        } else {
            ""
        };
        format!(
            "the {} top refocus_{} ({}{input}{stack})",
            self.board.title, self.board.name, self.video.name
        )
    }

    /// This config with the focal-stack core for `shifts` (the core's other
    /// options kept; its shift list becomes the stack's).
    pub fn with_stack(mut self, shifts: &[i64], radius: usize) -> Self {
        self.core.shifts = shifts.to_vec();
        self.stack = Some(BoardStack {
            shifts: shifts.to_vec(),
            radius,
        });
        self
    }

    /// The stack core's configuration (`None` without `--stack`).
    pub fn stack_config(&self) -> Option<StackHwConfig> {
        self.stack.as_ref().map(|s| StackHwConfig {
            m: self.core.m,
            lenses: self.core.lenses,
            channels: self.core.channels,
            shifts: s.shifts.clone(),
            model: self.core.model,
            interp: self.core.interp,
            radius: s.radius,
        })
    }

    /// How many settings the switches choose among: the shifts, or the stack's
    /// views (all-in-focus, depth, each slice).
    pub fn selections(&self) -> usize {
        match &self.stack {
            Some(s) => s.shifts.len() + 2,
            None => self.core.shifts.len(),
        }
    }

    /// This config with HDMI input (the board's pins and asynchronous inputs
    /// gain the input's).
    pub fn with_hdmi_input(mut self) -> Self {
        self.input = Input::Hdmi;
        self.board = atlys::hdmi_in_board();
        self
    }

    /// This config on another board (pins, part and clock plan are the new
    /// board's; the core, video mode and source are kept).
    pub fn on_board(mut self, board: &'static Board) -> Result<Self> {
        self.clock = BoardClock::plan(board.clock_mhz, self.video.pixel_mhz, &board.device.pll)?;
        self.board = board;
        Ok(self)
    }

    /// The pixel domain's configuration, after every check of [`Self::validate`].
    pub fn pipe(&self) -> Result<PipeConfig> {
        self.validate()?;
        Ok(PipeConfig {
            design: self.design(),
            video: self.video,
            core: self.core.clone(),
            source: self.source.clone(),
            stack: self.stack_config(),
            window: self.window(),
        })
    }

    /// The refocused frame the top shows for shift index `sel` (clamped to the
    /// list, as the switches are), by the reference.
    pub fn expected_frame(&self, sel: usize) -> Result<Frame> {
        let shift = self.core.shifts[sel.min(self.core.shifts.len() - 1)];
        video_pipe::expected_frame(
            &self.source,
            self.core.channels,
            shift,
            self.core.model,
            self.core.interp,
            self.core.anchor,
        )
    }

    /// The TMDS symbols for display raster position (x, y) showing `frame`
    /// ([`video_pipe::expected_symbols`] in this top's window).
    pub fn expected_symbols(
        &self,
        frame: &Frame,
        enc: &mut [TmdsEncoder; 3],
        x: u32,
        y: u32,
    ) -> [u16; 3] {
        video_pipe::expected_symbols(&self.video.mode, self.window(), frame, enc, x, y)
    }

    /// Top-left corner of the input window, centred in the active area.
    pub fn window(&self) -> (usize, usize) {
        let m = &self.video.mode;
        (
            (m.h_active as usize).saturating_sub(self.core.width()) / 2,
            (m.v_active as usize).saturating_sub(self.core.height()) / 2,
        )
    }

    /// Every check before any hardware is built; each refusal names this top,
    /// the limit with its numbers, and the parameter to change.
    pub fn validate(&self) -> Result<()> {
        let d = self.design();
        if self.input == Input::Hdmi && self.video.vic.is_none() {
            return Err(Error::usage(format!(
                "{d}: a source sends only a standard mode (the EDID lists the mode the top is \
                 built for); --video {} is for simulation: choose --video 720p60 or 1080p30",
                self.video.name
            )));
        }
        self.source.validate()?;
        if (self.source.m, self.source.n_s, self.source.n_t)
            != (self.core.m, self.core.lenses.0, self.core.lenses.1)
        {
            return Err(Error::usage(format!(
                "{d}: the test source's geometry differs from the core's"
            )));
        }
        let mode = &self.video.mode;
        let (w, h) = (self.core.width(), self.core.height());
        if w > mode.h_active as usize || h > mode.v_active as usize {
            return Err(Error::DoesNotFit(format!(
                "{d}: the {w} x {h} input (m = {}, {} x {} lenses) does not fit the {} x {} active area; \
                 change --lenses or --m, or choose a larger --video",
                self.core.m, self.core.lenses.0, self.core.lenses.1, mode.h_active, mode.v_active
            )));
        }
        if let Some(sc) = self.stack_config() {
            return self.validate_stack(&sc);
        }
        if self.core.shifts.is_empty() || self.core.shifts.len() > 16 {
            return Err(Error::usage(format!(
                "{d}: the 4 slide switches select among 1 to 16 shifts; --board-shifts gives {}",
                self.core.shifts.len()
            )));
        }
        let design = format!("{d}'s multi-shift core (a' in {:?})", self.core.shifts);
        let (_, _, t) = core::plan_on(&self.core, self.board.device, &design, "--board-shifts")?;
        let line_idle = mode.h_total() as usize - w;
        let blank = mode.v_total() as usize - h;
        if t.min_line_idle > line_idle {
            return Err(Error::DoesNotFit(format!(
                "{d}: the core needs {} idle cycles after each line; the {} raster leaves {line_idle} \
                 ({} - {w} input pixels); change --lenses or --m",
                t.min_line_idle,
                self.video.raster(),
                mode.h_total()
            )));
        }
        // The core needs no idle lines between frames (it outputs a frame's last
        // rows while the next is written): any blank suffices. Kept as a check
        // should a core ever need some.
        if t.min_frame_idle_lines > blank {
            let fits = self.largest_shift_within_blank();
            return Err(Error::DoesNotFit(format!(
                "{d}: its core for --board-shifts {} needs {} idle lines per frame; \
                 the {} raster gives {blank} ({} - {h} input lines). {}",
                join(&self.core.shifts),
                t.min_frame_idle_lines,
                self.video.raster(),
                mode.v_total(),
                match fits {
                    Some(a) => format!(
                        "The largest shift of this sign that fits is {a}: change --board-shifts."
                    ),
                    None => "No shift of this sign fits: change --board-shifts or --lenses.".into(),
                }
            )));
        }
        Ok(())
    }

    /// [`Self::validate`]'s checks of a stack top: the stack's plan (block RAM,
    /// LUT estimate, options it refuses) plus the board's own block RAM, and
    /// the idle time its control needs against the raster.
    fn validate_stack(&self, sc: &StackHwConfig) -> Result<()> {
        let d = self.design();
        let mode = &self.video.mode;
        let (w, h) = (self.core.width(), self.core.height());
        let p = stack::plan_on(sc, self.board.device).map_err(|e| match e {
            Error::DoesNotFit(m) => Error::DoesNotFit(format!("{d}: {m}")),
            Error::Usage(m) => Error::Usage(format!("{d}: {m}")),
            other => other,
        })?;
        let dev = self.board.device;
        let cap = dev.capacity.ramb16 as f64;
        let total = p.bram.total + BOARD_OWN_RAMB16;
        if total > cap {
            return Err(Error::DoesNotFit(format!(
                "{d}: its {} slices need about {:.1} {bram} and the board's own logic {BOARD_OWN_RAMB16:.1}: \
                 {total:.1} of the {}'s {cap}; change --stack (fewer or smaller shifts), --channels, \
                 --focus-radius or --lenses",
                sc.shifts.len(),
                p.bram.total,
                dev.name,
                bram = dev.bram_name()
            )));
        }
        let t = &p.timing;
        let line_idle = mode.h_total() as usize - w;
        let blank = mode.v_total() as usize - h;
        if t.min_line_idle > line_idle {
            return Err(Error::DoesNotFit(format!(
                "{d}: its stack needs {} idle cycles after each line; the {} raster leaves {line_idle}; \
                 change --lenses or --m",
                t.min_line_idle,
                self.video.raster()
            )));
        }
        if t.min_frame_idle_lines > blank {
            return Err(Error::DoesNotFit(format!(
                "{d}: its stack for --stack {} needs {} idle lines per frame; the {} raster gives \
                 {blank} ({} - {h} input lines); change --stack (smaller shifts), --focus-radius or --lenses",
                join(&sc.shifts),
                t.min_frame_idle_lines,
                self.video.raster(),
                mode.v_total()
            )));
        }
        Ok(())
    }

    /// The largest `|a'|` (of the sign of the extreme board shift) whose core's
    /// idle-line need fits the raster's blank lines.
    pub fn largest_shift_within_blank(&self) -> Option<i64> {
        let worst = *self.core.shifts.iter().max_by_key(|a| a.abs())?;
        let sign = if worst < 0 { -1 } else { 1 };
        let blank = (self.video.mode.v_total() as usize).checked_sub(self.core.height())?;
        (0..=worst.abs()).rev().map(|mag| sign * mag).find(|&a| {
            let c = CoreConfig {
                shifts: vec![a],
                ..self.core.clone()
            };
            core::plan_on(&c, self.board.device, "the core", "--board-shifts")
                .is_ok_and(|(_, _, t)| t.min_frame_idle_lines <= blank)
        })
    }
}

/// Every board `--board` names (besides `none`).
pub fn boards() -> [&'static Board; 2] {
    [&atlys::ATLYS, ulx3s::default_board()]
}

/// `0,2,4,6`.
pub fn join(shifts: &[i64]) -> String {
    shifts
        .iter()
        .map(|s| s.to_string())
        .collect::<Vec<_>>()
        .join(",")
}
