//! The core slot of a board's pixel domain ([`super::video_pipe::VideoPipe`],
//! [`super::hdmi_pipe::HdmiPipe`]): the refocusing core or, for `generate
//! --stack`, the focal-stack core with its board views, behind one set of SPEC
//! §4 stream ports. rust-hdl's `#[hdl_gen]` reads child fields by name, so the
//! slot holds a `Vec` of each kind, one of them empty (an empty `Vec` exports
//! nothing): the pipes stay one type for both.
//!
//! The stack's views on the board (`shift_sel`, sampled at `in_sof`): 0
//! all-in-focus, 1 depth, `2 + j` slice `j`. The depth view is shown as a grey
//! ramp, [`depth_grey`]: index `j` of `K` slices is `⌊255·j / (K − 1)⌋` in
//! every byte (0 for `K = 1`), so the nearest slice is black and the farthest
//! white; [`expected_board_view`] is its software twin.

use crate::error::{Error, Result};
use crate::hdl::core::RefocusCore;
use crate::hdl::stack::expected::expected_view;
use crate::hdl::stack::top::StackCore;
use crate::hdl::stack::StackHwConfig;
use crate::hdl::video::pipe_config::PipeConfig;
use crate::hdl::video::stream::Latency;
use crate::reference::Frame;
use rust_hdl::prelude::*;

/// The stack's view the board shows as the depth ramp.
pub const DEPTH_VIEW: usize = 1;

/// Grey level of depth index `j` among `k` slices: `⌊255·j / (k − 1)⌋`, 0 for
/// `k = 1` (the board's depth view; the stack core's own view 1 is `j`).
pub fn depth_grey(j: usize, k: usize) -> u8 {
    if k < 2 {
        0
    } else {
        (255 * j.min(k - 1) / (k - 1)) as u8
    }
}

/// What the board shows for stack view `view` (clamped to the views that exist,
/// as the switches are) of input `frame`: the stack core's view by the
/// reference, the depth view as [`depth_grey`] in every channel.
pub fn expected_board_view(cfg: &StackHwConfig, frame: &Frame, view: usize) -> Result<Frame> {
    let k = cfg.shifts.len();
    let view = view.min(k + 1);
    let f = expected_view(cfg, frame, view)?;
    if view != DEPTH_VIEW {
        return Ok(f);
    }
    Ok(Frame::from_fn(f.width, f.height, f.channels, |x, y, c| {
        depth_grey(f.get(x, y, c) as usize, k)
    }))
}

/// The stack core with the board's view handling: the view is taken at
/// `in_sof` and held for the frame (the core samples it one cycle later), kept
/// with the frame until its output starts, and in the depth view the pixel is
/// the grey ramp of `out_depth`. Combinational after the core: the core's
/// latency.
#[derive(LogicBlock)]
pub struct StackView<const DW: usize> {
    pub clock: Signal<In, Clock>,
    pub reset: Signal<In, Bit>,
    pub in_valid: Signal<In, Bit>,
    pub in_sof: Signal<In, Bit>,
    pub in_data: Signal<In, Bits<DW>>,
    pub shift_sel: Signal<In, Bits<4>>,
    pub out_valid: Signal<Out, Bit>,
    pub out_sof: Signal<Out, Bit>,
    pub out_data: Signal<Out, Bits<DW>>,
    pub stack: StackCore<DW>,
    /// Depth index → grey in every byte.
    grey: ROM<Bits<DW>, 4>,
    /// The view of the newest input frame.
    view_in: DFF<Bits<4>>,
    /// The view of the frame being output.
    view_out: DFF<Bits<4>>,
    is_depth: Signal<Local, Bit>,
    depth_view: Constant<Bits<4>>,
}

impl<const DW: usize> StackView<DW> {
    pub fn new(cfg: &StackHwConfig) -> Result<Self> {
        let k = cfg.shifts.len();
        let per_byte = if DW == 24 { 0x01_01_01u64 } else { 1 };
        let rom = (0..16u64)
            .map(|j| {
                let g = if (j as usize) < k {
                    depth_grey(j as usize, k) as u64
                } else {
                    0
                };
                (Bits::<4>::from(j), Bits::<DW>::from(g * per_byte))
            })
            .collect();
        Ok(StackView {
            clock: Default::default(),
            reset: Default::default(),
            in_valid: Default::default(),
            in_sof: Default::default(),
            in_data: Default::default(),
            shift_sel: Default::default(),
            out_valid: Default::default(),
            out_sof: Default::default(),
            out_data: Default::default(),
            stack: StackCore::new(cfg)?,
            grey: ROM::new(rom),
            view_in: Default::default(),
            view_out: Default::default(),
            is_depth: Default::default(),
            depth_view: Constant::new((DEPTH_VIEW as u64).into()),
        })
    }
}

impl<const DW: usize> Logic for StackView<DW> {
    #[hdl_gen]
    fn update(&mut self) {
        dff_setup!(self, clock, view_in, view_out);
        self.stack.clock.next = self.clock.val();
        self.stack.reset.next = self.reset.val();
        self.stack.in_valid.next = self.in_valid.val();
        self.stack.in_sof.next = self.in_sof.val();
        self.stack.in_data.next = self.in_data.val();
        if self.in_valid.val() & self.in_sof.val() {
            self.view_in.d.next = self.shift_sel.val();
        }
        // the core samples its view one cycle after in_sof: give it the held one
        self.stack.shift_sel.next = self.view_in.q.val();
        if self.stack.out_valid.val() & self.stack.out_sof.val() {
            self.view_out.d.next = self.view_in.q.val();
            self.is_depth.next = self.view_in.q.val() == self.depth_view.val();
        } else {
            self.is_depth.next = self.view_out.q.val() == self.depth_view.val();
        }
        self.grey.address.next = self.stack.out_depth.val().get_bits::<4>(0);
        if self.is_depth.val() {
            self.out_data.next = self.grey.data.val();
        } else {
            self.out_data.next = self.stack.out_data.val();
        }
        self.out_valid.next = self.stack.out_valid.val();
        self.out_sof.next = self.stack.out_sof.val();
    }
}

/// The pixel domain's core slot: exactly one of `core` (the refocusing core,
/// `shift_sel` = shift index) and `stack` (`shift_sel` = view) is present.
#[derive(LogicBlock)]
pub struct PipeCore<const DW: usize> {
    pub clock: Signal<In, Clock>,
    pub reset: Signal<In, Bit>,
    pub in_valid: Signal<In, Bit>,
    pub in_sof: Signal<In, Bit>,
    pub in_data: Signal<In, Bits<DW>>,
    pub shift_sel: Signal<In, Bits<4>>,
    pub out_valid: Signal<Out, Bit>,
    pub out_sof: Signal<Out, Bit>,
    pub out_data: Signal<Out, Bits<DW>>,
    pub core: Vec<RefocusCore<DW>>,
    pub stack: Vec<StackView<DW>>,
    _n_core: usize,
    _n_stack: usize,
    _selections: usize,
    _latency: usize,
}

impl<const DW: usize> PipeCore<DW> {
    /// The core `cfg` asks for (the stack with `cfg.stack`), for `cfg`'s raster.
    pub fn new(cfg: &PipeConfig) -> Result<Self> {
        let line = cfg.video.mode.h_total() as usize;
        let (core, stack, selections, latency) = match &cfg.stack {
            None => {
                let c = RefocusCore::<DW>::new(&cfg.core)?;
                let lat = Latency::latency_cycles(&c, line);
                (vec![c], vec![], cfg.core.shifts.len(), lat)
            }
            Some(sc) => {
                let s = StackView::<DW>::new(sc)?;
                let lat = Latency::latency_cycles(&s.stack, line);
                // The view rides from in_sof to out_sof in one register pair:
                // a frame's output must start before the next frame's input.
                let frame = cfg.video.mode.frame_cycles() as usize;
                if lat >= frame {
                    return Err(Error::DoesNotFit(format!(
                        "{}: the stack's latency ({lat} cycles) is not shorter than a {} frame ({frame} cycles); change --stack or --focus-radius",
                        cfg.design,
                        cfg.video.name
                    )));
                }
                (vec![], vec![s], sc.shifts.len() + 2, lat)
            }
        };
        Ok(PipeCore {
            clock: Default::default(),
            reset: Default::default(),
            in_valid: Default::default(),
            in_sof: Default::default(),
            in_data: Default::default(),
            shift_sel: Default::default(),
            out_valid: Default::default(),
            out_sof: Default::default(),
            out_data: Default::default(),
            _n_core: core.len(),
            _n_stack: stack.len(),
            core,
            stack,
            _selections: selections,
            _latency: latency,
        })
    }
    /// How many values `shift_sel` selects among (shifts, or the stack's views).
    pub fn selections(&self) -> usize {
        self._selections
    }
}

impl<const DW: usize> Latency for PipeCore<DW> {
    fn latency_cycles(&self, line_period: usize) -> usize {
        match (self.core.first(), self.stack.first()) {
            (Some(c), _) => Latency::latency_cycles(c, line_period),
            (_, Some(s)) => Latency::latency_cycles(&s.stack, line_period),
            _ => self._latency,
        }
    }
}

impl<const DW: usize> Logic for PipeCore<DW> {
    #[hdl_gen]
    fn update(&mut self) {
        for i in 0..self._n_core {
            self.core[i].clock.next = self.clock.val();
            self.core[i].reset.next = self.reset.val();
            self.core[i].in_valid.next = self.in_valid.val();
            self.core[i].in_sof.next = self.in_sof.val();
            self.core[i].in_data.next = self.in_data.val();
            self.core[i].shift_sel.next = self.shift_sel.val();
            self.out_valid.next = self.core[i].out_valid.val();
            self.out_sof.next = self.core[i].out_sof.val();
            self.out_data.next = self.core[i].out_data.val();
        }
        for i in 0..self._n_stack {
            self.stack[i].clock.next = self.clock.val();
            self.stack[i].reset.next = self.reset.val();
            self.stack[i].in_valid.next = self.in_valid.val();
            self.stack[i].in_sof.next = self.in_sof.val();
            self.stack[i].in_data.next = self.in_data.val();
            self.stack[i].shift_sel.next = self.shift_sel.val();
            self.out_valid.next = self.stack[i].out_valid.val();
            self.out_sof.next = self.stack[i].out_sof.val();
            self.out_data.next = self.stack[i].out_data.val();
        }
    }
}
