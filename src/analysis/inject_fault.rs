//! `simulate --inject-fault [STAGE:]ENGINE:FRAME:X,Y` (test only): a bit
//! flipped into one engine's output, which the comparison must report — the
//! proof that a check can fail.

use crate::error::{Error, Result};
use crate::reference::Frame;
use crate::scene::Stage;
use crate::sim::engine::Engine;

/// Bit 0 of pixel (x, y), every channel, of output frame `frame` of engine
/// `engine`'s `stage` (refocus: frame = index into the shifts; stack: the
/// view, 0 all-in-focus, 1 depth, 2 + j slice j) is flipped.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Fault {
    /// [`Stage::Refocus`] (the default) or [`Stage::Stack`].
    pub stage: Stage,
    pub engine: String,
    pub frame: usize,
    pub x: usize,
    pub y: usize,
}

impl Fault {
    /// Refuses a fault that cannot land (engine or stage not run, frame or
    /// pixel outside). `frames`: output frames of the refocus stage (`None`:
    /// not run) and of the stack stage.
    pub fn check(
        &self,
        hw: &[Engine],
        refocus_frames: Option<usize>,
        stack_frames: Option<usize>,
        w: usize,
        h: usize,
    ) -> Result<()> {
        let (name, frames) = match self.stage {
            Stage::Stack => ("stack", stack_frames),
            _ => ("refocus", refocus_frames),
        };
        let frames = match frames {
            Some(n) if hw.iter().any(|e| e.name() == self.engine) => n,
            _ => {
                return Err(Error::usage(format!(
                    "--inject-fault: engine {} does not run a {name} stage in this scene",
                    self.engine
                )))
            }
        };
        if self.frame >= frames || self.x >= w || self.y >= h {
            return Err(Error::usage(format!(
                "--inject-fault: frame {} pixel ({}, {}) is outside the {frames} frame(s) of {w} x {h}",
                self.frame, self.x, self.y
            )));
        }
        Ok(())
    }

    /// The fault for `engine`'s `stage`, if it is one.
    pub fn on(fault: Option<&Fault>, stage: Stage, engine: Engine) -> Option<&Fault> {
        fault.filter(|f| f.stage == stage && f.engine == engine.name())
    }

    pub fn apply(&self, frames: &mut [Frame]) {
        if let Some(f) = frames.get_mut(self.frame) {
            let c = f.channels;
            let i = (self.y * f.width + self.x) * c;
            for v in &mut f.data[i..i + c] {
                *v ^= 1;
            }
        }
    }
}
