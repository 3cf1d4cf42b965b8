//! White image → lenslet grid, refusing with one line what is not a
//! rectangular grid (flat, noise, hexagonal, too few micro images).

use super::grid::Grid;
use super::grid_fit::{self, Layout};
use super::{centroids, pitch, Plane};
use crate::error::{Error, Result};

/// What calibration found.
#[derive(Clone, Debug)]
pub struct Found {
    /// Lens (0, 0) is the first whole micro image at the top left.
    pub grid: Grid,
    /// RMS distance of the centroids from the fitted grid.
    pub residual: f64,
    /// `(i, j, centroid)` of the micro images used (indices of `grid`).
    pub centroids: Vec<(i64, i64, [f64; 2])>,
    /// The spectral pitch estimate the search started from.
    pub estimate: [f64; 2],
    /// Centroids left out (partial micro images at the border, outliers).
    pub outliers: usize,
}

/// Spectral peak over the median power needed to call the image periodic.
pub const MIN_PROMINENCE: f64 = 30.0;

/// Finds the grid in a (dark-subtracted) white image.
pub fn calibrate(white: &Plane) -> Result<Found> {
    let no = |why: String| Err(Error::input(format!("no lenslet grid found: {why}")));
    let (w, h) = (white.width, white.height);
    let lo = centroids::percentile(white, 0.01);
    let hi = centroids::percentile(white, 0.99);
    if hi - lo <= 1e-3 * hi.abs().max(1.0) || hi.is_nan() || lo.is_nan() {
        return no(format!("the image is flat (levels {lo}..{hi})"));
    }
    let mut est = [0.0; 2];
    for axis in 0..2 {
        let Some(e) = pitch::estimate(white, axis) else {
            return no(format!(
                "the {w} × {h} image is too small for a pitch search"
            ));
        };
        if e.prominence < MIN_PROMINENCE {
            return no(format!(
                "no periodic structure along {} (spectral peak {:.1}× the median, needs {MIN_PROMINENCE}×)",
                ["x", "y"][axis],
                e.prominence
            ));
        }
        est[axis] = e.pitch;
    }
    let pts = centroids::find(white, est);
    if pts.len() < 9 {
        return no(format!(
            "only {} micro images detected (pitch estimate {:.2} × {:.2} px)",
            pts.len(),
            est[0],
            est[1]
        ));
    }
    if grid_fit::layout(&pts, est[0].max(est[1])) == Layout::Hexagonal {
        return Err(Error::input(
            "hexagonal lenslet grid detected (6 nearest neighbours per micro image): only rectangular grids are supported",
        ));
    }
    let Some(fit) = grid_fit::fit(&pts, est, (w, h)) else {
        return no(format!(
            "{} micro images do not form a rectangular grid of pitch ≈ {:.2} × {:.2} px",
            pts.len(),
            est[0],
            est[1]
        ));
    };
    let pmin = fit.grid.pitch[0].min(fit.grid.pitch[1]);
    if fit.residual > 0.1 * pmin || pmin < 2.0 {
        return no(format!(
            "centroids scatter {:.2} px RMS about the best rectangular grid (pitch {:.2} px)",
            fit.residual, pmin
        ));
    }
    let Some((i0, j0, nx, ny)) = fit.grid.whole_window(w, h) else {
        return no("the reference micro image is not whole".into());
    };
    if nx < 3 || ny < 3 {
        return no(format!("only {nx} × {ny} whole micro images"));
    }
    if fit.points.len() * 2 < nx * ny {
        return no(format!(
            "only {} centroids for {nx} × {ny} lenses",
            fit.points.len()
        ));
    }
    let grid = fit.grid.reindexed(i0, j0, [nx, ny]);
    let centroids = fit
        .points
        .iter()
        .map(|&(i, j, p)| (i - i0, j - j0, p))
        .collect();
    Ok(Found {
        grid,
        residual: fit.residual,
        centroids,
        estimate: est,
        outliers: fit.outliers,
    })
}
