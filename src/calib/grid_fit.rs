//! From centroids to a rectangular grid: neighbour statistics give the layout
//! (rectangular or hexagonal), rotation and pitch; each centroid gets integer
//! indices; then the exact least-squares fit of the SPEC §8 model (two pitches,
//! one rotation, origin), with outliers dropped (after Dansereau's
//! `LFBuildLensletGridModel`, which also fits a rotated, scaled grid to
//! detected centres).

use super::grid::Grid;

/// `(i, j, centroid)`: a centroid with its lens indices.
pub type Indexed = (i64, i64, [f64; 2]);

/// Layout of the micro images, judged from each centre's nearest neighbours.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Layout {
    Rectangular,
    Hexagonal,
}

/// A fitted grid and the centroids that made it.
#[derive(Clone, Debug)]
pub struct Fit {
    /// Lens (0, 0) is an arbitrary reference lens here (see [`Grid::whole_window`]).
    pub grid: Grid,
    /// `(i, j, centroid)` of every inlier.
    pub points: Vec<(i64, i64, [f64; 2])>,
    /// RMS distance of the inliers from the model.
    pub residual: f64,
    pub outliers: usize,
}

/// Indices of points in a hash of `cell`-sized squares.
struct Hash {
    cell: f64,
    map: std::collections::HashMap<(i64, i64), Vec<usize>>,
}

impl Hash {
    fn new(pts: &[[f64; 2]], cell: f64) -> Self {
        let mut map: std::collections::HashMap<(i64, i64), Vec<usize>> = Default::default();
        for (k, p) in pts.iter().enumerate() {
            map.entry(((p[0] / cell).floor() as i64, (p[1] / cell).floor() as i64))
                .or_default()
                .push(k);
        }
        Hash { cell, map }
    }
    /// Points within `r` of `q` (r ≤ cell).
    fn near<'a>(
        &'a self,
        pts: &'a [[f64; 2]],
        q: [f64; 2],
        r: f64,
    ) -> impl Iterator<Item = usize> + 'a {
        let (cx, cy) = (
            (q[0] / self.cell).floor() as i64,
            (q[1] / self.cell).floor() as i64,
        );
        (-1..=1)
            .flat_map(move |dy| (-1..=1).map(move |dx| (cx + dx, cy + dy)))
            .filter_map(|c| self.map.get(&c))
            .flatten()
            .copied()
            .filter(move |&k| (pts[k][0] - q[0]).hypot(pts[k][1] - q[1]) <= r)
    }
}

fn median(mut v: Vec<f64>) -> Option<f64> {
    if v.is_empty() {
        return None;
    }
    v.sort_by(|a, b| a.total_cmp(b));
    Some(v[v.len() / 2])
}

/// Rectangular (4 nearest neighbours at right angles) or hexagonal (6 at 60°):
/// the median count of neighbours within 1.2× each centre's nearest distance.
pub fn layout(pts: &[[f64; 2]], pitch_guess: f64) -> Layout {
    let hash = Hash::new(pts, 1.5 * pitch_guess);
    let counts: Vec<f64> = pts
        .iter()
        .enumerate()
        .filter_map(|(k, &p)| {
            let d: Vec<f64> = hash
                .near(pts, p, 1.5 * pitch_guess)
                .filter(|&q| q != k)
                .map(|q| (pts[q][0] - p[0]).hypot(pts[q][1] - p[1]))
                .collect();
            let d1 = d.iter().copied().fold(f64::MAX, f64::min);
            (d1 < f64::MAX).then(|| d.iter().filter(|&&x| x <= 1.2 * d1).count() as f64)
        })
        .collect();
    if median(counts).unwrap_or(0.0) >= 5.0 {
        Layout::Hexagonal
    } else {
        Layout::Rectangular
    }
}

/// Rotation and pitches from neighbour vectors near `(±px, 0)` and `(0, ±py)`.
fn neighbour_estimate(pts: &[[f64; 2]], pitch: [f64; 2]) -> Option<(f64, [f64; 2])> {
    let cell = 1.5 * pitch[0].max(pitch[1]);
    let hash = Hash::new(pts, cell);
    let (mut angles, mut lx, mut ly) = (vec![], vec![], vec![]);
    for &p in pts {
        for axis in 0..2 {
            let q = if axis == 0 {
                [p[0] + pitch[0], p[1]]
            } else {
                [p[0], p[1] + pitch[1]]
            };
            let r = 0.3 * pitch[axis];
            if let Some(k) = hash.near(pts, q, r).next() {
                let (vx, vy) = (pts[k][0] - p[0], pts[k][1] - p[1]);
                if axis == 0 {
                    angles.push(vy.atan2(vx));
                    lx.push(vx.hypot(vy));
                } else {
                    angles.push((-vx).atan2(vy));
                    ly.push(vx.hypot(vy));
                }
            }
        }
    }
    Some((median(angles)?, [median(lx)?, median(ly)?]))
}

/// The least-squares origin and pitches for a fixed rotation, and the sum of
/// squared residuals.
fn solve_for(theta: f64, pts: &[(i64, i64, [f64; 2])]) -> ([f64; 2], [f64; 2], f64) {
    let (c, s) = (theta.cos(), theta.sin());
    // In grid axes: x' = ox + i·px, y' = oy + j·py — two line fits.
    let line = |idx: &dyn Fn(&Indexed) -> (f64, f64)| {
        let n = pts.len() as f64;
        let (mut si, mut sv, mut sii, mut siv) = (0.0, 0.0, 0.0, 0.0);
        for p in pts {
            let (i, v) = idx(p);
            si += i;
            sv += v;
            sii += i * i;
            siv += i * v;
        }
        let den = n * sii - si * si;
        let slope = if den.abs() > 0.0 {
            (n * siv - si * sv) / den
        } else {
            0.0
        };
        ((sv - slope * si) / n, slope)
    };
    let (ox, px) = line(&|p| (p.0 as f64, p.2[0] * c + p.2[1] * s));
    let (oy, py) = line(&|p| (p.1 as f64, -p.2[0] * s + p.2[1] * c));
    let mut ss = 0.0;
    for p in pts {
        let (xr, yr) = (p.2[0] * c + p.2[1] * s, -p.2[0] * s + p.2[1] * c);
        ss += (xr - ox - p.0 as f64 * px).powi(2) + (yr - oy - p.1 as f64 * py).powi(2);
    }
    // Back to sensor axes: origin = R(θ)·(ox, oy).
    ([ox * c - oy * s, ox * s + oy * c], [px, py], ss)
}

/// The exact constrained fit: golden-section search on the rotation around `t0`.
fn fit_grid(t0: f64, pts: &[(i64, i64, [f64; 2])]) -> (Grid, f64) {
    let f = |t: f64| solve_for(t, pts).2;
    let (mut a, mut b) = (t0 - 0.02, t0 + 0.02);
    let g = (5f64.sqrt() - 1.0) / 2.0;
    let (mut c, mut d) = (b - g * (b - a), a + g * (b - a));
    let (mut fc, mut fd) = (f(c), f(d));
    for _ in 0..60 {
        if fc < fd {
            b = d;
            d = c;
            fd = fc;
            c = b - g * (b - a);
            fc = f(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + g * (b - a);
            fd = f(d);
        }
    }
    let t = (a + b) / 2.0;
    let (origin, pitch, ss) = solve_for(t, pts);
    let grid = Grid {
        pitch,
        rotation_deg: t.to_degrees(),
        origin,
        lenses: [0, 0],
    };
    (grid, (ss / pts.len().max(1) as f64).sqrt())
}

/// Fits a rectangular grid to `pts` given pitch estimates; `None` when fewer
/// than 9 centroids agree on one.
pub fn fit(pts: &[[f64; 2]], pitch: [f64; 2], size: (usize, usize)) -> Option<Fit> {
    let (theta0, p0) = neighbour_estimate(pts, pitch)?;
    // Reference lens: the centroid nearest the sensor centre.
    let mid = [size.0 as f64 / 2.0, size.1 as f64 / 2.0];
    let refp = *pts.iter().min_by(|a, b| {
        let da = (a[0] - mid[0]).hypot(a[1] - mid[1]);
        let db = (b[0] - mid[0]).hypot(b[1] - mid[1]);
        da.total_cmp(&db)
    })?;
    let mut grid = Grid {
        pitch: p0,
        rotation_deg: theta0.to_degrees(),
        origin: refp,
        lenses: [0, 0],
    };
    let mut result = None;
    // Assign indices from the current model, fit, repeat: the model improves
    // outward from the reference lens.
    for round in 0..4 {
        let tol = if round < 2 { 0.3 } else { 0.2 };
        let mut best: std::collections::HashMap<(i64, i64), (f64, [f64; 2])> = Default::default();
        for &p in pts {
            let ij = grid.index_of(p[0], p[1]);
            let (i, j) = (ij[0].round(), ij[1].round());
            let off = (ij[0] - i).hypot(ij[1] - j);
            if off > tol {
                continue;
            }
            let e = best.entry((i as i64, j as i64)).or_insert((f64::MAX, p));
            if off < e.0 {
                *e = (off, p);
            }
        }
        let mut inl: Vec<(i64, i64, [f64; 2])> =
            best.into_iter().map(|((i, j), (_, p))| (i, j, p)).collect();
        inl.sort_by_key(|p| (p.1, p.0));
        if inl.len() < 9 {
            return None;
        }
        let (g, rms) = fit_grid(grid.rotation_deg.to_radians(), &inl);
        // Drop centroids far from the model (a dust speck, a clipped lens).
        let limit = (4.0 * rms).max(0.02 * g.pitch[0].min(g.pitch[1]));
        let n0 = inl.len();
        let resid = |p: &(i64, i64, [f64; 2])| {
            let c = g.centre(p.0 as f64, p.1 as f64);
            (c[0] - p.2[0]).hypot(c[1] - p.2[1])
        };
        inl.retain(|p| resid(p) <= limit);
        let (g, rms) = fit_grid(g.rotation_deg.to_radians(), &inl);
        grid = g;
        result = Some(Fit {
            grid,
            outliers: pts.len() - inl.len(),
            points: inl,
            residual: rms,
        });
        let _ = n0;
    }
    result
}
