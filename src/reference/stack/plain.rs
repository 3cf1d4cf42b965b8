//! One slice of the plain (slice-by-slice) stack path under an anchor
//! (SPEC §2, §9). `first` is the reference refocus itself; `centre` is the same
//! rule with every view read relative to the central view, written as the tap
//! tables of [`crate::reference::linear::refocus_taps`] (the engine the linear reference
//! and its nearest-as-taps check share), so no second refocus is written here.

use crate::error::Result;
use crate::reference::anchor::Anchor;
use crate::reference::frame::Frame;
use crate::reference::interp::Interp;
use crate::reference::linear::{refocus_interp, refocus_taps};
use crate::reference::model::Model;

/// One tap table `[k][i]` (columns, or rows with `lenses = n_t`): nearest
/// `src_c(k, i)` with weight `2m` (SPEC §2), or linear's two lenses around
/// `P = 2(k + i·a') − (m − 1)·a' − (m − 1)` (SPEC §9), both for `centre`.
pub fn centre_taps(m: usize, shift: i64, lenses: usize, interp: Interp) -> Vec<[(usize, u32); 2]> {
    let (mi, n) = (m as i64, lenses as i64);
    let col = |i: usize, l: i64| (m - 1 - i) + m * l.clamp(0, n - 1) as usize;
    let mut t = Vec::with_capacity(m * lenses * m);
    for k in 0..(m * lenses) as i64 {
        for i in 0..m {
            let ia = i as i64 * shift;
            t.push(match interp {
                Interp::Nearest => {
                    let d = Anchor::Centre.offset(m, shift);
                    let c = col(i, (k + ia - d).div_euclid(mi));
                    [(c, 2 * m as u32), (c, 0)]
                }
                Interp::Linear => {
                    let p = 2 * (k + ia) - Anchor::Centre.half_offset(m, shift) - (mi - 1);
                    let j = p.div_euclid(2 * mi);
                    let w = p - 2 * mi * j;
                    [(col(i, j), (2 * mi - w) as u32), (col(i, j + 1), w as u32)]
                }
            });
        }
    }
    t
}

/// The reference refocus at `a'` under `anchor`.
pub fn slice(
    frame: &Frame,
    m: usize,
    shift: i64,
    model: Model,
    interp: Interp,
    anchor: Anchor,
) -> Result<Frame> {
    match anchor {
        Anchor::First => refocus_interp(frame, m, shift, model, interp),
        Anchor::Centre => {
            crate::reference::refocus::check_geometry(frame.width, frame.height, m)?;
            let h = centre_taps(m, shift, frame.width / m, interp);
            let v = centre_taps(m, shift, frame.height / m, interp);
            refocus_taps(frame, m, &h, &v, model)
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn centre_taps_of_spec2_check() {
        // SPEC §2, m = 3, a' = 3, centre: k = 3 → {2, 4, 6}; k = 0 → {2, 1, 3}.
        let t = centre_taps(3, 3, 4, Interp::Nearest);
        let src = |k: usize| (0..3).map(|i| t[k * 3 + i][0].0).collect::<Vec<_>>();
        assert_eq!(src(3), [2, 4, 6]);
        assert_eq!(src(0), [2, 1, 3]);
        // Linear, a' = 0: the same taps as `first` (no offset).
        let l = centre_taps(4, 0, 3, Interp::Linear);
        assert_eq!(l, crate::reference::linear::linear_tap_table(4, 0, 3));
    }
}
