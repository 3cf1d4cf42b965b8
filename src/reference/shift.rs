//! Source-index rule of SPEC §2 (paper eq. 13 with nearest-neighbour upsampling),
//! under either anchor (SPEC §2 "Anchor").

use super::anchor::Anchor;

/// Floor division rounding toward −∞ (negative shifts need it).
pub fn floor_div(a: i64, b: i64) -> i64 {
    a.div_euclid(b)
}

/// `src(k, i) = (m − 1 − i) + m · clamp(floor((k + i·a' − d) / m), 0, n − 1)`,
/// `d = anchor.offset(m, a')` (0 for `first`: eq. 13 exactly).
///
/// `k` is the output column (or row), `i` the view, `shift` is `a'` and `lenses`
/// is `n_s` (or `n_t`). Edge lenses are replicated: a view that would fall
/// outside the sensor is taken from the first or last lens at the same `u`.
pub fn src_index(k: usize, i: usize, m: usize, shift: i64, lenses: usize, anchor: Anchor) -> usize {
    let d = anchor.offset(m, shift);
    let lens = floor_div(k as i64 + i as i64 * shift - d, m as i64).clamp(0, lenses as i64 - 1);
    (m - 1 - i) + m * lens as usize
}

/// All `m` sources of every output position `0..m·lenses`, flattened `[k][i]`.
pub fn src_table(m: usize, shift: i64, lenses: usize, anchor: Anchor) -> Vec<usize> {
    let n = m * lenses;
    let mut t = Vec::with_capacity(n * m);
    for k in 0..n {
        for i in 0..m {
            t.push(src_index(k, i, m, shift, lenses, anchor));
        }
    }
    t
}

#[cfg(test)]
mod tests {
    use super::*;

    fn sources(k: usize, m: usize, shift: i64, lenses: usize) -> Vec<usize> {
        (0..m)
            .map(|i| src_index(k, i, m, shift, lenses, Anchor::First))
            .collect()
    }

    // The paper's worked cases for m = 3 (SPEC §2), far from the right edge.
    #[test]
    fn paper_eq16_17_focus_on_lens_plane() {
        assert_eq!(sources(0, 3, 0, 10), vec![2, 1, 0]);
        assert_eq!(sources(3, 3, 0, 10), vec![5, 4, 3]);
    }

    #[test]
    fn paper_eq18_integer_shift_one() {
        assert_eq!(sources(0, 3, 3, 10), vec![2, 4, 6]);
    }

    #[test]
    fn paper_eq19_integer_shift_two() {
        assert_eq!(sources(0, 3, 6, 10), vec![2, 7, 12]);
    }

    #[test]
    fn paper_eq22_subpixel_boxcar() {
        let mut s0 = sources(0, 3, 1, 10);
        s0.sort();
        assert_eq!(s0, vec![0, 1, 2]);
        let mut s1 = sources(1, 3, 1, 10);
        s1.sort();
        assert_eq!(s1, vec![1, 2, 3]);
    }

    #[test]
    fn clamp_replicates_edge_lens_at_same_view() {
        // Negative shift at the left edge: lens −1 becomes lens 0, same u.
        assert_eq!(src_index(0, 2, 3, -3, 4, Anchor::First), 0);
        // Positive shift at the right edge: lens 5 of 4 becomes lens 3.
        assert_eq!(src_index(11, 2, 3, 3, 4, Anchor::First), 9);
    }

    #[test]
    fn spec2_centre_check() {
        // SPEC §2: m = 3, a' = 3, centre (d = 3): k = 3 gives what `first` gives
        // at k = 0; k = 0 clamps view 0 to lens 0.
        let c = |k| {
            (0..3)
                .map(|i| src_index(k, i, 3, 3, 10, Anchor::Centre))
                .collect::<Vec<_>>()
        };
        assert_eq!(c(3), vec![2, 4, 6]);
        assert_eq!(c(0), vec![2, 1, 3]);
    }
}
