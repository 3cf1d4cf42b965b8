//! Sensor effects. Only those the scene's `[effects]` lists are applied, and
//! [`apply`] returns their names so a caller can prove it.

use super::{Camera, Effects};
use rand_chacha::rand_core::{RngCore, SeedableRng};

/// Vignetting gain of view `(u, v)` inside every micro image:
/// `1 − strength · ρ²`, where `ρ²` is the squared distance from the micro
/// image's centre `((m−1)/2, (m−1)/2)` normalised to 1 at its corners.
pub fn vignetting_gain(m: usize, u: usize, v: usize, strength: f64) -> f64 {
    let c = (m as f64 - 1.0) / 2.0;
    let (du, dv) = (u as f64 - c, v as f64 - c);
    1.0 - strength * (du * du + dv * dv) / (2.0 * c * c)
}

/// A reproducible standard normal sequence: ChaCha8 seeded from `seed`,
/// Box–Muller (both outputs used).
pub struct Gaussian {
    rng: rand_chacha::ChaCha8Rng,
    spare: Option<f64>,
}

impl Gaussian {
    pub fn new(seed: u64) -> Self {
        Gaussian {
            rng: rand_chacha::ChaCha8Rng::seed_from_u64(seed),
            spare: None,
        }
    }
    fn uniform(&mut self) -> f64 {
        // 53 random bits in [0, 1).
        (self.rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
    }
    pub fn sample(&mut self) -> f64 {
        if let Some(z) = self.spare.take() {
            return z;
        }
        let u1 = 1.0 - self.uniform(); // (0, 1]: ln is finite
        let u2 = self.uniform();
        let r = (-2.0 * u1.ln()).sqrt();
        let t = std::f64::consts::TAU * u2;
        self.spare = Some(r * t.sin());
        r * t.cos()
    }
}

/// Applies the listed effects to real-valued samples (raster order, channels
/// interleaved): vignetting first (optics), then noise (sensor), which is added
/// to every sample in raster order. Clipping to `0..=255` is left to the final
/// rounding. Returns a description of each effect applied, in order.
pub fn apply(effects: &Effects, cam: &Camera, values: &mut [f64]) -> Vec<String> {
    let mut applied = vec![];
    let (w, c, m) = (cam.width(), cam.channels, cam.m);
    if let Some(v) = effects.vignetting {
        let gain: Vec<f64> = (0..m * m)
            .map(|i| vignetting_gain(m, i % m, i / m, v.strength))
            .collect();
        for (p, px) in values.chunks_exact_mut(c).enumerate() {
            let (x, y) = (p % w, p / w);
            let g = gain[(y % m) * m + x % m];
            px.iter_mut().for_each(|s| *s *= g);
        }
        applied.push(format!("vignetting(strength={})", v.strength));
    }
    if let Some(n) = effects.noise {
        let mut g = Gaussian::new(n.seed);
        for s in values.iter_mut() {
            *s += n.sigma * g.sample();
        }
        applied.push(format!("noise(sigma={}, seed={})", n.sigma, n.seed));
    }
    applied
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn gaussian_is_reproducible_and_standard() {
        let a: Vec<f64> = {
            let mut g = Gaussian::new(7);
            (0..20000).map(|_| g.sample()).collect()
        };
        let mut g = Gaussian::new(7);
        assert!(a.iter().all(|&x| x == g.sample()));
        let mean = a.iter().sum::<f64>() / a.len() as f64;
        let var = a.iter().map(|x| (x - mean) * (x - mean)).sum::<f64>() / a.len() as f64;
        assert!(mean.abs() < 0.03, "{mean}");
        assert!((var - 1.0).abs() < 0.05, "{var}");
        let mut other = Gaussian::new(8);
        assert_ne!(a[0], other.sample());
    }

    #[test]
    fn vignetting_is_one_at_centre_and_falls_to_corners() {
        assert_eq!(vignetting_gain(5, 2, 2, 0.3), 1.0);
        assert!((vignetting_gain(5, 0, 0, 0.3) - 0.7).abs() < 1e-12);
        assert!((vignetting_gain(6, 5, 0, 0.3) - 0.7).abs() < 1e-12);
    }
}
