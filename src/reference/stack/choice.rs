//! The slice-by-slice path of the focal stack ([`super`]): each slice
//! refocused by the reference, measured with [`Focus`] and folded into a
//! running per-pixel [`Choice`] (strictly greater measure replaces: ties → the
//! lower index). Used for linear stacks and windows too wide for the fused path.

use super::{slice, AllInFocus, StackConfig};
use crate::error::Result;
use crate::reference::focus::Focus;
use crate::reference::frame::Frame;

/// The running per-pixel choice: best measure so far, its slice index, its pixel.
pub(super) struct Choice {
    best: Vec<u32>,
    depth: Vec<u8>,
    image: Vec<u8>,
    /// No slice offered yet (the first one is taken whatever its measure).
    empty: bool,
}

impl Choice {
    pub(super) fn new(n: usize, c: usize) -> Self {
        Choice {
            best: vec![0; n],
            depth: vec![0; n],
            image: vec![0; n * c],
            empty: true,
        }
    }

    /// Folds row `y` of slice `index` (pixels `slice`, measure `f`) in:
    /// strictly greater wins, the first slice is taken whatever its measure.
    #[inline(always)]
    fn offer_row(&mut self, first: bool, index: u8, y: usize, slice: &[u8], f: &[u32], c: usize) {
        let w = f.len();
        let (best, depth) = (
            &mut self.best[y * w..(y + 1) * w],
            &mut self.depth[y * w..(y + 1) * w],
        );
        let image = &mut self.image[y * w * c..(y + 1) * w * c];
        if first {
            best.copy_from_slice(f);
            depth.fill(index);
            image.copy_from_slice(slice);
            return;
        }
        // Branch-free selects: whether a later slice wins is close to random
        // on textured areas, which a branch predicts badly.
        match c {
            3 => select_row::<3>(best, depth, image, index, slice, f),
            1 => select_row::<1>(best, depth, image, index, slice, f),
            _ => {
                let it = best
                    .iter_mut()
                    .zip(depth)
                    .zip(f)
                    .zip(image.chunks_exact_mut(c).zip(slice.chunks_exact(c)));
                for (((b, d), &fv), (o, s)) in it {
                    if fv > *b {
                        *b = fv;
                        *d = index;
                        o.copy_from_slice(s);
                    }
                }
            }
        }
    }

    /// Merges a choice over later indices (ties keep `self`).
    pub(super) fn merge(&mut self, later: Choice, c: usize) {
        if later.empty {
            return;
        }
        if self.empty {
            *self = later;
            return;
        }
        let it = self
            .best
            .iter_mut()
            .zip(&mut self.depth)
            .zip(later.best.iter().zip(&later.depth))
            .zip(
                self.image
                    .chunks_exact_mut(c)
                    .zip(later.image.chunks_exact(c)),
            );
        for (((b, d), (&lb, &ld)), (o, s)) in it {
            if lb > *b {
                *b = lb;
                *d = ld;
                o.copy_from_slice(s);
            }
        }
    }
}

#[inline(always)]
fn select_row<const C: usize>(
    best: &mut [u32],
    depth: &mut [u8],
    image: &mut [u8],
    index: u8,
    slice: &[u8],
    f: &[u32],
) {
    let it = best
        .iter_mut()
        .zip(depth)
        .zip(f)
        .zip(image.chunks_exact_mut(C).zip(slice.chunks_exact(C)));
    for (((b, d), &fv), (o, s)) in it {
        let take = fv > *b;
        *b = if take { fv } else { *b };
        *d = if take { index } else { *d };
        for ch in 0..C {
            o[ch] = if take { s[ch] } else { o[ch] };
        }
    }
}

/// Slices `range` of the stack into one choice; `on_slice(j, I_j)` sees each one.
pub(super) fn run(
    frame: &Frame,
    m: usize,
    cfg: &StackConfig,
    range: std::ops::Range<usize>,
    on_slice: impl FnMut(usize, &Frame) -> Result<()>,
) -> Result<Choice> {
    #[cfg(target_arch = "x86_64")]
    if std::arch::is_x86_feature_detected!("avx2") {
        // SAFETY: the CPU has AVX2 (checked just above); the code is the same
        // safe integer Rust, only compiled for 256-bit vectors.
        return unsafe { run_avx2(frame, m, cfg, range, on_slice) };
    }
    run_body(frame, m, cfg, range, on_slice)
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2")]
fn run_avx2(
    frame: &Frame,
    m: usize,
    cfg: &StackConfig,
    range: std::ops::Range<usize>,
    on_slice: impl FnMut(usize, &Frame) -> Result<()>,
) -> Result<Choice> {
    run_body(frame, m, cfg, range, on_slice)
}

#[inline(always)]
fn run_body(
    frame: &Frame,
    m: usize,
    cfg: &StackConfig,
    range: std::ops::Range<usize>,
    mut on_slice: impl FnMut(usize, &Frame) -> Result<()>,
) -> Result<Choice> {
    let (w, h, c) = (frame.width, frame.height, frame.channels);
    let mut choice = Choice::new(w * h, c);
    let mut focus = Focus::new(cfg.radius);
    for j in range {
        let buf = slice(frame, m, cfg.shifts[j], cfg)?;
        let s = &buf;
        on_slice(j, s)?;
        let first = choice.empty;
        let n = w * c;
        focus.measure_rows(s, |y, f| {
            choice.offer_row(first, j as u8, y, &s.data[y * n..(y + 1) * n], f, c)
        });
        choice.empty = false;
    }
    Ok(choice)
}

pub(super) fn finish(frame: &Frame, choice: Choice) -> AllInFocus {
    let (w, h, c) = (frame.width, frame.height, frame.channels);
    AllInFocus {
        depth: Frame {
            width: w,
            height: h,
            channels: 1,
            data: choice.depth,
        },
        image: Frame {
            width: w,
            height: h,
            channels: c,
            data: choice.image,
        },
    }
}
