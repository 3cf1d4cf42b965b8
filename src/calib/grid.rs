//! The lenslet grid model of SPEC §8: the centre of lens `(i, j)` is
//! `origin + i·pitch_x·(cos θ, sin θ) + j·pitch_y·(−sin θ, cos θ)`.

/// A rectangular lenslet grid in sensor pixels (pixel centres at integers).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Grid {
    /// Distance between neighbouring centres along the grid's x and y axes.
    pub pitch: [f64; 2],
    /// Angle from the sensor's +x axis to the grid's +x axis, toward +y.
    pub rotation_deg: f64,
    /// Centre of lens (0, 0).
    pub origin: [f64; 2],
    /// Lenses along x and y (whole micro images inside the sensor).
    pub lenses: [usize; 2],
}

impl Grid {
    fn cs(&self) -> (f64, f64) {
        let t = self.rotation_deg.to_radians();
        (t.cos(), t.sin())
    }
    /// Centre of lens `(i, j)` (indices may be fractional or negative).
    pub fn centre(&self, i: f64, j: f64) -> [f64; 2] {
        let (c, s) = self.cs();
        let (a, b) = (i * self.pitch[0], j * self.pitch[1]);
        [
            self.origin[0] + a * c - b * s,
            self.origin[1] + a * s + b * c,
        ]
    }
    /// `R(θ)·(du, dv)`: a grid-axis offset in sensor pixels.
    pub fn turn(&self, du: f64, dv: f64) -> [f64; 2] {
        let (c, s) = self.cs();
        [du * c - dv * s, du * s + dv * c]
    }
    /// Sensor point → `(i, j)` as real lens indices (inverse of [`Grid::centre`]).
    pub fn index_of(&self, x: f64, y: f64) -> [f64; 2] {
        let (c, s) = self.cs();
        let (dx, dy) = (x - self.origin[0], y - self.origin[1]);
        [
            (dx * c + dy * s) / self.pitch[0],
            (-dx * s + dy * c) / self.pitch[1],
        ]
    }
    /// Whether the pitch-sized box of lens `(i, j)` lies inside a `w × h` sensor.
    pub fn is_whole(&self, i: i64, j: i64, w: usize, h: usize) -> bool {
        let c = self.centre(i as f64, j as f64);
        // Half-extents of the rotated pitch box on the sensor axes.
        let (co, si) = self.cs();
        let (hx, hy) = (self.pitch[0] / 2.0, self.pitch[1] / 2.0);
        let ex = hx * co.abs() + hy * si.abs();
        let ey = hx * si.abs() + hy * co.abs();
        c[0] - ex >= -0.5
            && c[0] + ex <= w as f64 - 0.5
            && c[1] - ey >= -0.5
            && c[1] + ey <= h as f64 - 0.5
    }
    /// The same grid re-indexed so that lens `(i0, j0)` becomes `(0, 0)`, with
    /// `lenses` counts.
    pub fn reindexed(&self, i0: i64, j0: i64, lenses: [usize; 2]) -> Grid {
        Grid {
            origin: self.centre(i0 as f64, j0 as f64),
            lenses,
            ..*self
        }
    }
    /// The largest rectangle of lens indices around `(0, 0)` whose lenses are all
    /// whole in a `w × h` sensor, as `(i0, j0, nx, ny)`; `None` if lens (0, 0) is not.
    pub fn whole_window(&self, w: usize, h: usize) -> Option<(i64, i64, usize, usize)> {
        if !self.is_whole(0, 0, w, h) {
            return None;
        }
        let (mut i0, mut i1, mut j0, mut j1) = (0i64, 0i64, 0i64, 0i64);
        // Grow each side while the new row/column of lenses is whole.
        loop {
            let mut grew = false;
            if (j0..=j1).all(|j| self.is_whole(i0 - 1, j, w, h)) {
                i0 -= 1;
                grew = true;
            }
            if (j0..=j1).all(|j| self.is_whole(i1 + 1, j, w, h)) {
                i1 += 1;
                grew = true;
            }
            if (i0..=i1).all(|i| self.is_whole(i, j0 - 1, w, h)) {
                j0 -= 1;
                grew = true;
            }
            if (i0..=i1).all(|i| self.is_whole(i, j1 + 1, w, h)) {
                j1 += 1;
                grew = true;
            }
            if !grew {
                break;
            }
        }
        Some((i0, j0, (i1 - i0 + 1) as usize, (j1 - j0 + 1) as usize))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn centre_and_index_are_inverse_and_follow_the_formula() {
        let g = Grid {
            pitch: [15.37, 16.6],
            rotation_deg: 0.8,
            origin: [9.2, 7.7],
            lenses: [10, 10],
        };
        let t = 0.8f64.to_radians();
        let c = g.centre(3.0, -2.0);
        let want = [
            9.2 + 3.0 * 15.37 * t.cos() + 2.0 * 16.6 * t.sin(),
            7.7 + 3.0 * 15.37 * t.sin() - 2.0 * 16.6 * t.cos(),
        ];
        assert!((c[0] - want[0]).abs() < 1e-12 && (c[1] - want[1]).abs() < 1e-12);
        let ij = g.index_of(c[0], c[1]);
        assert!((ij[0] - 3.0).abs() < 1e-12 && (ij[1] + 2.0).abs() < 1e-12);
    }

    #[test]
    fn whole_window_of_an_axis_aligned_grid() {
        // Lens boxes [x − 5, x + 5): centres 4.5, 14.5, ... in a 100 px sensor.
        let g = Grid {
            pitch: [10.0, 10.0],
            rotation_deg: 0.0,
            origin: [44.5, 44.5],
            lenses: [1, 1],
        };
        assert_eq!(g.whole_window(100, 60), Some((-4, -4, 10, 6)));
    }
}
