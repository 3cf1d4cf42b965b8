//! SPEC §2 "Anchor" and §9's centre form written out from the formulas, one
//! tap per view, for the stack tests to compare the fused paths with (the
//! arithmetic is the reference's tap engine, `refocus_taps`, checked against
//! `refocus` and `refocus_linear` in their own tests; what is new here is only
//! which sensor columns and weights each view takes).

use refocus_hdl::reference::linear::refocus_taps;
use refocus_hdl::reference::{Anchor, Frame, Interp, Model};

/// `[k][i]` taps for `lenses` lenses: nearest `src(k − d, i)` with weight `2m`
/// (`d = ⌊(m−1)·a'/2⌋` for centre, 0 for first), linear SPEC §9 with
/// `P = 2(k + i·a') − (m−1)·a' − (m−1)` (centre) or without the `(m−1)·a'`.
pub fn taps(
    m: usize,
    a: i64,
    lenses: usize,
    interp: Interp,
    anchor: Anchor,
) -> Vec<[(usize, u32); 2]> {
    let (mi, n) = (m as i64, lenses as i64);
    let centre = anchor == Anchor::Centre;
    let col = |i: i64, lens: i64| ((mi - 1 - i) + mi * lens.max(0).min(n - 1)) as usize;
    let mut t = vec![];
    for k in 0..mi * n {
        for i in 0..mi {
            t.push(match interp {
                Interp::Nearest => {
                    let d = if centre {
                        ((mi - 1) * a).div_euclid(2)
                    } else {
                        0
                    };
                    let s = col(i, (k + i * a - d).div_euclid(mi));
                    [(s, 2 * m as u32), (s, 0)]
                }
                Interp::Linear => {
                    let half = if centre { (mi - 1) * a } else { 0 };
                    let p = 2 * (k + i * a) - half - (mi - 1);
                    let j = p.div_euclid(2 * mi);
                    let w = p - 2 * mi * j;
                    [(col(i, j), (2 * mi - w) as u32), (col(i, j + 1), w as u32)]
                }
            });
        }
    }
    t
}

/// The refocused frame at `a'` under `anchor`, from [`taps`].
pub fn slice(f: &Frame, m: usize, a: i64, model: Model, interp: Interp, anchor: Anchor) -> Frame {
    let h = taps(m, a, f.width / m, interp, anchor);
    let v = taps(m, a, f.height / m, interp, anchor);
    refocus_taps(f, m, &h, &v, model).unwrap()
}
