//! Error statistics between an 8-bit result and a real-valued (or 8-bit) yardstick.

/// Accumulated absolute errors over a set of samples.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ErrorStats {
    /// Samples compared (pixels × channels).
    pub n: usize,
    pub max_abs: f64,
    pub sum_abs: f64,
    pub sum_sq: f64,
}

impl ErrorStats {
    pub fn add(&mut self, got: f64, want: f64) {
        let d = (got - want).abs();
        self.n += 1;
        self.max_abs = self.max_abs.max(d);
        self.sum_abs += d;
        self.sum_sq += d * d;
    }
    /// Pools two sets of samples.
    pub fn merge(&mut self, o: &ErrorStats) {
        self.n += o.n;
        self.max_abs = self.max_abs.max(o.max_abs);
        self.sum_abs += o.sum_abs;
        self.sum_sq += o.sum_sq;
    }
    pub fn mean_abs(&self) -> f64 {
        if self.n == 0 {
            0.0
        } else {
            self.sum_abs / self.n as f64
        }
    }
    pub fn mse(&self) -> f64 {
        if self.n == 0 {
            0.0
        } else {
            self.sum_sq / self.n as f64
        }
    }
    /// `10·log10(255² / MSE)` in dB; infinite when identical.
    pub fn psnr(&self) -> f64 {
        let mse = self.mse();
        if mse == 0.0 {
            f64::INFINITY
        } else {
            10.0 * (255.0f64 * 255.0 / mse).log10()
        }
    }
}

/// Every sample of `got` against `want` (same layout).
pub fn compare(got: &[u8], want: &[f64]) -> ErrorStats {
    let mut s = ErrorStats::default();
    for (&g, &w) in got.iter().zip(want) {
        s.add(g as f64, w);
    }
    s
}

/// Samples of pixels whose `mask[pixel]` is set (`channels` samples per pixel).
pub fn compare_masked(got: &[u8], want: &[f64], mask: &[bool], channels: usize) -> ErrorStats {
    let mut s = ErrorStats::default();
    for (p, &ok) in mask.iter().enumerate() {
        if ok {
            for c in 0..channels {
                let i = p * channels + c;
                s.add(got[i] as f64, want[i]);
            }
        }
    }
    s
}

/// PSNR formatted for tables: `inf` when identical.
pub fn fmt_psnr(p: f64) -> String {
    if p.is_infinite() {
        "inf".into()
    } else {
        format!("{p:.2}")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn stats() {
        let s = compare(&[0, 10, 255], &[0.5, 10.0, 250.0]);
        assert_eq!(s.n, 3);
        assert_eq!(s.max_abs, 5.0);
        assert!((s.mean_abs() - 5.5 / 3.0).abs() < 1e-12);
        assert!((s.psnr() - 10.0 * (255.0f64 * 255.0 / (25.25 / 3.0)).log10()).abs() < 1e-9);
        assert!(compare(&[3], &[3.0]).psnr().is_infinite());
        let m = compare_masked(&[1, 2, 3, 4], &[0.0; 4], &[false, true], 2);
        assert_eq!((m.n, m.max_abs), (2, 4.0));
    }
}
