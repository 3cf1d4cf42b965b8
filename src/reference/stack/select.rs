//! The focus measure and the selection of SPEC §11 ([`crate::reference::focus`],
//! [`super`]) on nearest slices as [`super::slices`] streams them:
//! rows phase-major and channel-planar (`(p·C + ch)·n_s + L` for column
//! `L·m + p`), so that no slice is interleaved back to sensor order and every
//! step is a contiguous, vectorisable pass over rows. Bit-exact to
//! [`crate::reference::focus::Focus`] and the strict-greater selection (tests below).
//!
//! In `u16` throughout: `g ≤ 510`, a window sum `≤ 510·(2r+1)²`, which fits
//! for `r ≤` [`MAX_FAST_RADIUS`]; larger windows take the plain path.
//!
//! - `Y` of a row: `(77R + 150G + 29B) >> 8` per lane (`≤ 65280`).
//! - `g`: the right neighbour of phase `p` is phase `p + 1` at the same lens,
//!   that of phase `m − 1` is phase 0 of the next lens; 0 past the last column.
//! - Window: column sums over the last `2r + 1` rows of `g` (a ring, one row
//!   in and one out per row), then per phase the horizontal `2r + 1` — phase 0
//!   in full, each later phase from the one before (one in, one out) — over
//!   column sums padded with zero lenses, which is the clipping.

use super::slices::interleave;
use crate::reference::frame::Frame;

/// Largest radius the `u16` measure holds (`510·11² < 2^16`).
pub const MAX_FAST_RADIUS: usize = 5;

/// The running choice over the slices so far, in the planar layout.
pub struct PlanarChoice {
    m: usize,
    c: usize,
    ns: usize,
    best: Vec<u16>,
    depth: Vec<u8>,
    image: Vec<u8>,
    mask: Vec<u8>,
    /// No slice offered yet (the first one is taken whatever its measure).
    pub empty: bool,
}

impl PlanarChoice {
    pub fn new(m: usize, c: usize, ns: usize, nt: usize) -> Self {
        let n1 = m * ns * m * nt;
        PlanarChoice {
            m,
            c,
            ns,
            best: vec![0; n1],
            depth: vec![0; n1],
            image: vec![0; n1 * c],
            mask: vec![0; m * ns],
            empty: true,
        }
    }

    /// Folds row `y` (measure `f`, pixels `row`) of slice `index` in.
    #[inline(always)]
    fn offer(&mut self, first: bool, index: u8, y: usize, f: &[u16], row: &[u8]) {
        let n1 = f.len();
        let n = row.len();
        let best = &mut self.best[y * n1..(y + 1) * n1];
        let depth = &mut self.depth[y * n1..(y + 1) * n1];
        let image = &mut self.image[y * n..(y + 1) * n];
        if first {
            best.copy_from_slice(f);
            depth.fill(index);
            image.copy_from_slice(row);
            return;
        }
        select(
            &mut self.mask,
            best,
            depth,
            image,
            f,
            |_| index,
            row,
            self.ns,
            self.c,
        );
    }

    /// Merges a choice over later indices (ties keep `self`).
    pub fn merge(&mut self, later: PlanarChoice) {
        if later.empty {
            return;
        }
        if self.empty {
            *self = later;
            return;
        }
        let n1 = self.m * self.ns;
        let n = n1 * self.c;
        for y in 0..self.best.len() / n1 {
            let ld = &later.depth[y * n1..(y + 1) * n1];
            select(
                &mut self.mask,
                &mut self.best[y * n1..(y + 1) * n1],
                &mut self.depth[y * n1..(y + 1) * n1],
                &mut self.image[y * n..(y + 1) * n],
                &later.best[y * n1..(y + 1) * n1],
                |i| ld[i],
                &later.image[y * n..(y + 1) * n],
                self.ns,
                self.c,
            );
        }
    }

    /// Depth (one channel) and composite in sensor order, the rows shared
    /// among `threads` threads.
    pub fn into_frames(self, threads: usize) -> (Frame, Frame) {
        let (m, c, ns) = (self.m, self.c, self.ns);
        let n1 = m * ns;
        let h = self.best.len() / n1;
        let mut depth = Frame::new(n1, h, 1);
        let mut image = Frame::new(n1, h, c);
        let per = h.div_ceil(threads.clamp(1, h.max(1))).max(1);
        let work = |d: &[u8], i: &[u8], od: &mut [u8], oi: &mut [u8]| {
            let rows = d.chunks_exact(n1).zip(i.chunks_exact(n1 * c));
            let outs = od.chunks_exact_mut(n1).zip(oi.chunks_exact_mut(n1 * c));
            for ((d, i), (od, oi)) in rows.zip(outs) {
                interleave(d, m, ns, 1, od);
                interleave(i, m, ns, c, oi);
            }
        };
        std::thread::scope(|sc| {
            let ins = self
                .depth
                .chunks(per * n1)
                .zip(self.image.chunks(per * n1 * c));
            let outs = depth
                .data
                .chunks_mut(per * n1)
                .zip(image.data.chunks_mut(per * n1 * c));
            let mut parts = ins.zip(outs);
            // The first run on this thread, the others on their own.
            let first = parts.next();
            for ((d, i), (od, oi)) in parts {
                let work = &work;
                sc.spawn(move || work(d, i, od, oi));
            }
            if let Some(((d, i), (od, oi))) = first {
                work(d, i, od, oi);
            }
        });
        (depth, image)
    }
}

/// Strictly greater `f` wins: best, depth (`index(i)`) and every channel.
/// Branch-free (a byte mask), as whether a later slice wins is close to random.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn select(
    mask: &mut [u8],
    best: &mut [u16],
    depth: &mut [u8],
    image: &mut [u8],
    f: &[u16],
    index: impl Fn(usize) -> u8,
    row: &[u8],
    ns: usize,
    c: usize,
) {
    for (i, (((k, b), d), &fv)) in mask.iter_mut().zip(best).zip(depth).zip(f).enumerate() {
        let take = fv > *b;
        *k = 0u8.wrapping_sub(take as u8);
        *b = (*b).max(fv);
        *d = (*d & !*k) | (index(i) & *k);
    }
    for (pc, (o, s)) in image
        .chunks_exact_mut(ns)
        .zip(row.chunks_exact(ns))
        .enumerate()
    {
        let p = pc / c;
        let k = &mask[p * ns..(p + 1) * ns];
        for ((o, &s), &k) in o.iter_mut().zip(s).zip(k) {
            *o = (*o & !k) | (s & k);
        }
    }
}

/// The streaming measure of one slice at a time (buffers reused across slices).
pub struct PlanarMeasure {
    m: usize,
    c: usize,
    ns: usize,
    h: usize,
    r: usize,
    /// Zero lenses on each side of the column sums.
    pl: usize,
    yprev: Vec<u16>,
    ynew: Vec<u16>,
    g: Vec<u16>,
    col: Vec<u16>,
    f: Vec<u16>,
    rows: Vec<u8>,
}

impl PlanarMeasure {
    /// For slices of `m·n_s × m·n_t` pixels of `c` channels; `r ≤ MAX_FAST_RADIUS`.
    pub fn new(m: usize, c: usize, ns: usize, nt: usize, r: usize) -> Self {
        assert!(r <= MAX_FAST_RADIUS);
        let n1 = m * ns;
        let pl = r.div_ceil(m);
        PlanarMeasure {
            m,
            c,
            ns,
            h: m * nt,
            r,
            pl,
            yprev: vec![0; n1],
            ynew: vec![0; n1],
            g: vec![0; (2 * r + 1) * n1],
            col: vec![0; m * (ns + 2 * pl)],
            f: vec![0; n1],
            rows: vec![0; (r + 2) * n1 * c],
        }
    }

    /// Where row `y` of a slice is to be written before [`Self::push`].
    #[inline(always)]
    pub fn slot(&mut self, y: usize) -> &mut [u8] {
        let n = self.m * self.ns * self.c;
        let s = y % (self.r + 2);
        &mut self.rows[s * n..(s + 1) * n]
    }

    /// Row `y` of slice `index`, written into [`Self::slot`] (rows in order
    /// `0..H`, then [`Self::finish`]).
    #[inline(always)]
    pub fn push(&mut self, ch: &mut PlanarChoice, first: bool, index: u8, y: usize) {
        let n = self.m * self.ns * self.c;
        let s = y % (self.r + 2);
        luma(
            &self.rows[s * n..(s + 1) * n],
            self.c,
            self.ns,
            &mut self.ynew,
        );
        if y == 0 {
            self.col.fill(0);
        } else {
            self.step(ch, first, index, y - 1, true);
        }
        std::mem::swap(&mut self.yprev, &mut self.ynew);
    }

    /// The last rows of the slice's measure, after row `H − 1` was pushed.
    #[inline(always)]
    pub fn finish(&mut self, ch: &mut PlanarChoice, first: bool, index: u8) {
        self.ynew.copy_from_slice(&self.yprev);
        self.step(ch, first, index, self.h - 1, true);
        for j in self.h..self.h + self.r {
            self.step(ch, first, index, j, false);
        }
    }

    /// Row `j` of `g` enters the column sums (`Y(j)` in `yprev`, `Y(j+1)` in
    /// `ynew`), row `j − 2r − 1` leaves, and row `j − r` of the measure is offered.
    #[inline(always)]
    fn step(&mut self, ch: &mut PlanarChoice, first: bool, index: u8, j: usize, enter: bool) {
        let (m, ns, r, pl) = (self.m, self.ns, self.r, self.pl);
        let n1 = m * ns;
        let span = 2 * r + 1;
        let slot = j % span;
        let cw = ns + 2 * pl;
        let g = &mut self.g[slot * n1..(slot + 1) * n1];
        if j >= span {
            for (cr, gr) in self.col.chunks_exact_mut(cw).zip(g.chunks_exact(ns)) {
                for (a, &b) in cr[pl..pl + ns].iter_mut().zip(gr) {
                    *a -= b;
                }
            }
        }
        if enter {
            gradient(&self.yprev, &self.ynew, m, ns, g);
            for (cr, gr) in self.col.chunks_exact_mut(cw).zip(g.chunks_exact(ns)) {
                for (a, &b) in cr[pl..pl + ns].iter_mut().zip(gr) {
                    *a += b;
                }
            }
        }
        if j < r {
            return;
        }
        window(&self.col, m, ns, r, pl, &mut self.f);
        let y = j - r;
        let n = n1 * self.c;
        let s = y % (r + 2);
        ch.offer(first, index, y, &self.f, &self.rows[s * n..(s + 1) * n]);
    }
}

/// `Y` of a planar row (`(p, ch, L)`) in `(p, L)` order.
#[inline(always)]
fn luma(row: &[u8], c: usize, ns: usize, y: &mut [u16]) {
    for (yp, px) in y.chunks_exact_mut(ns).zip(row.chunks_exact(c * ns)) {
        if c == 3 {
            let (r, g, b) = (&px[..ns], &px[ns..2 * ns], &px[2 * ns..]);
            for (((o, &r), &g), &b) in yp.iter_mut().zip(r).zip(g).zip(b) {
                // ≤ 256·255: fits u16.
                *o = (77 * r as u16 + 150 * g as u16 + 29 * b as u16) >> 8;
            }
        } else {
            for (o, &v) in yp.iter_mut().zip(&px[..ns]) {
                *o = v as u16;
            }
        }
    }
}

/// `g` of one row (planar `Y` of it and of the next row).
#[inline(always)]
fn gradient(cur: &[u16], next: &[u16], m: usize, ns: usize, g: &mut [u16]) {
    for p in 0..m {
        let (yc, yn) = (&cur[p * ns..(p + 1) * ns], &next[p * ns..(p + 1) * ns]);
        let o = &mut g[p * ns..(p + 1) * ns];
        if p + 1 < m {
            let yr = &cur[(p + 1) * ns..(p + 2) * ns];
            for (((o, &a), &b), &d) in o.iter_mut().zip(yc).zip(yr).zip(yn) {
                *o = a.abs_diff(b) + a.abs_diff(d);
            }
        } else {
            // Phase m − 1's right neighbour: phase 0 of the next lens.
            let yr = &cur[1..ns];
            for (((o, &a), &b), &d) in o[..ns - 1].iter_mut().zip(yc).zip(yr).zip(yn) {
                *o = a.abs_diff(b) + a.abs_diff(d);
            }
            o[ns - 1] = yc[ns - 1].abs_diff(yn[ns - 1]);
        }
    }
}

/// The horizontal window sums of the (zero-padded) column sums, per phase.
#[inline(always)]
fn window(col: &[u16], m: usize, ns: usize, r: usize, pl: usize, f: &mut [u16]) {
    let cw = ns + 2 * pl;
    // Column x + e of phase p: phase (p + e) mod m, lens offset ⌊(p + e)/m⌋.
    let at = |pe: i64| {
        let (ph, dl) = (pe.rem_euclid(m as i64) as usize, pe.div_euclid(m as i64));
        let s = ph * cw + (pl as i64 + dl) as usize;
        &col[s..s + ns]
    };
    let r = r as i64;
    let f0 = &mut f[..ns];
    f0.copy_from_slice(at(-r));
    for e in -r + 1..=r {
        for (a, &b) in f0.iter_mut().zip(at(e)) {
            *a += b;
        }
    }
    for p in 1..m {
        let (before, rest) = f.split_at_mut(p * ns);
        let prev = &before[(p - 1) * ns..];
        let (i, o) = (at(p as i64 + r), at(p as i64 - 1 - r));
        for (((a, &b), &x), &z) in rest[..ns].iter_mut().zip(prev).zip(i).zip(o) {
            *a = b.wrapping_add(x).wrapping_sub(z);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::reference::focus::focus_measure;

    /// Sensor order → the planar rows `stack_slices` streams.
    fn planar_row(f: &Frame, m: usize, y: usize) -> Vec<u8> {
        let (ns, c) = (f.width / m, f.channels);
        let mut out = vec![0; f.width * c];
        for p in 0..m {
            for ch in 0..c {
                for l in 0..ns {
                    out[(p * c + ch) * ns + l] = f.get(l * m + p, y, ch);
                }
            }
        }
        out
    }

    /// Against the plain measure (`focus_measure`, itself checked against the
    /// definition) and a first-maximum scan; also split in two and merged.
    #[test]
    fn equals_the_plain_measure_and_argmax() {
        let seed = 0x51ec7_u32;
        println!("seed {seed:#x}");
        let mut st = seed;
        let mut next = move || {
            st ^= st << 13;
            st ^= st >> 17;
            st ^= st << 5;
            st
        };
        let cases = [
            (2, 1, 1, 3, 0),
            (3, 3, 5, 2, 1),
            (5, 1, 2, 4, 2),
            (7, 3, 3, 2, 3),
            (6, 2, 4, 3, 4),
            (3, 3, 1, 5, 5),
            (2, 3, 9, 6, 5),
            (6, 3, 7, 4, 3),
        ];
        for (case, &(m, c, ns, nt, r)) in cases.iter().enumerate() {
            let k = 2 + next() as usize % 5;
            let (w, h) = (m * ns, m * nt);
            let slices: Vec<Frame> = (0..k)
                .map(|j| {
                    let mode = next() % 4;
                    let v: Vec<u8> = (0..w * h * c).map(|_| (next() >> 24) as u8).collect();
                    Frame::from_fn(w, h, c, |x, y, ch| match (mode, j % 2) {
                        // All-255 and a slice equal to another (ties).
                        (0, _) => 255,
                        (1, 1) => 0,
                        _ => v[((y / 2 * 2) * w + x) * c + ch],
                    })
                })
                .collect();
            let fs: Vec<Vec<u32>> = slices.iter().map(|s| focus_measure(s, r)).collect();
            let mut depth = Frame::new(w, h, 1);
            let mut image = Frame::new(w, h, c);
            for px in 0..w * h {
                let max = fs.iter().map(|f| f[px]).max().unwrap();
                let j = fs.iter().position(|f| f[px] == max).unwrap();
                depth.data[px] = j as u8;
                image.data[px * c..(px + 1) * c]
                    .copy_from_slice(&slices[j].data[px * c..(px + 1) * c]);
            }
            let run = |range: std::ops::Range<usize>| {
                let mut ch = PlanarChoice::new(m, c, ns, nt);
                let mut ms = PlanarMeasure::new(m, c, ns, nt, r);
                for j in range {
                    let first = ch.empty;
                    for y in 0..h {
                        ms.slot(y).copy_from_slice(&planar_row(&slices[j], m, y));
                        ms.push(&mut ch, first, j as u8, y);
                    }
                    ms.finish(&mut ch, first, j as u8);
                    ch.empty = false;
                }
                ch
            };
            let want = (depth, image);
            assert_eq!(
                run(0..k).into_frames(1),
                want,
                "case {case}: m={m} c={c} ns={ns} nt={nt} r={r} k={k}"
            );
            let cut = 1 + next() as usize % (k - 1);
            let mut a = run(0..cut);
            a.merge(run(cut..k));
            assert_eq!(a.into_frames(3), want, "case {case} merged at {cut}");
        }
    }
}
