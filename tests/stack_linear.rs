//! The fast linear focal stack (`reference::stack::linear`) against the plain
//! path written out here: every slice from `refocus_linear` (the SPEC §9
//! reference), the focus measure of `focus_measure`, and the strict-greater
//! scan (ties → the lower index). Exact, float and lut (F = 8 overflows the
//! fast path's 16-bit sums for some `m` and takes the plain path; so does
//! radius 6), odd and even `m`, both shift signs
//! beyond `2m`, mono and RGB, edge lenses, all-255 and impulse frames, every
//! window radius of the fused path and beyond, one and two threads, and the
//! slices handed out by `all_in_focus_with`.

#[path = "common/anchor_taps.rs"]
mod anchor_taps;

use refocus_hdl::reference::focus::focus_measure;
use refocus_hdl::reference::stack::{all_in_focus, all_in_focus_with, AllInFocus, StackConfig};
use refocus_hdl::reference::{Anchor, Frame, Interp, Model};

struct Lfsr(u32);
impl Lfsr {
    fn next(&mut self) -> u32 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 17;
        self.0 ^= self.0 << 5;
        self.0
    }
}

/// The plain path: slices kept (SPEC §9 under the stack's anchor, its taps
/// written out in `anchor_taps`; `first` is `refocus_linear`, checked in
/// tests/stack.rs), measured, the first strict maximum chosen.
fn plain(frame: &Frame, m: usize, cfg: &StackConfig) -> (AllInFocus, Vec<Frame>) {
    let slices: Vec<Frame> = cfg
        .shifts
        .iter()
        .map(|&a| anchor_taps::slice(frame, m, a, cfg.model, Interp::Linear, cfg.anchor))
        .collect();
    let (w, h, c) = (frame.width, frame.height, frame.channels);
    let mut best = vec![0u32; w * h];
    let mut depth = Frame::new(w, h, 1);
    let mut image = Frame::new(w, h, c);
    for (j, s) in slices.iter().enumerate() {
        let f = focus_measure(s, cfg.radius);
        for p in 0..w * h {
            if j == 0 || f[p] > best[p] {
                best[p] = f[p];
                depth.data[p] = j as u8;
                image.data[p * c..(p + 1) * c].copy_from_slice(&s.data[p * c..(p + 1) * c]);
            }
        }
    }
    (AllInFocus { depth, image }, slices)
}

/// Random blocks (so focus varies), a share of saturated samples.
fn frame(m: usize, ns: usize, nt: usize, c: usize, seed: u32, kind: &str) -> Frame {
    let mut r = Lfsr(seed.wrapping_mul(2654435761) | 1);
    let (w, h) = (m * ns, m * nt);
    let block = 1 + seed as usize % 3;
    let vals: Vec<u8> = (0..w * h * c)
        .map(|_| {
            let v = r.next();
            if v.is_multiple_of(9) {
                255
            } else {
                (v >> 24) as u8
            }
        })
        .collect();
    Frame::from_fn(w, h, c, |x, y, ch| match kind {
        "255" => 255,
        // One bright sample in an edge lens (top-right corner) and one inside.
        "impulse" => {
            if (x == w - 1 && y == 0) || (x == w / 2 && y == h / 2 && ch == 0) {
                255
            } else {
                0
            }
        }
        _ => vals[((y / block * block) * w + x / block * block) * c + ch],
    })
}

fn check(f: &Frame, m: usize, cfg: &StackConfig, what: &str) {
    let (want, slices) = plain(f, m, cfg);
    for t in [1, 2] {
        let got = all_in_focus(f, m, cfg, t).unwrap();
        assert!(got == want, "{what}, threads = {t}: all_in_focus differs");
    }
    let mut seen = vec![];
    let got = all_in_focus_with(f, m, cfg, |j, s| {
        assert!(
            *s == slices[j],
            "{what}: slice {j} differs from the plain slice"
        );
        seen.push(j);
        Ok(())
    })
    .unwrap();
    assert_eq!(seen, (0..cfg.shifts.len()).collect::<Vec<_>>(), "{what}");
    assert!(got == want, "{what}: all_in_focus_with differs");
}

#[test]
fn linear_stack_equals_the_plain_path() {
    let seed = 0x5eed_u32;
    println!("seed {seed:#x}");
    // (m, c, lenses across, lenses down, frame kind)
    let cases = [
        (2, 1, 7, 5, "random"),
        (3, 3, 5, 4, "random"),
        (4, 3, 4, 3, "random"),
        (5, 1, 4, 4, "random"),
        (6, 3, 4, 3, "random"),
        (7, 3, 3, 3, "random"),
        (8, 1, 3, 2, "random"),
        (6, 3, 3, 3, "255"),
        (5, 3, 3, 4, "impulse"),
        (3, 1, 1, 1, "random"),
    ];
    let models = [
        Model::Exact,
        Model::Float,
        Model::Lut { frac_bits: 4 },
        Model::Lut { frac_bits: 0 },
        Model::Lut { frac_bits: 7 },
        Model::Lut { frac_bits: 8 },
    ];
    for (n, &(m, c, ns, nt, kind)) in cases.iter().enumerate() {
        let f = frame(m, ns, nt, c, seed + n as u32, kind);
        let a = 2 * m as i64 + 1;
        let shifts: Vec<i64> = (-a..=a).collect();
        for (i, &model) in models.iter().enumerate() {
            // Radius 0..=5 (the fused path) and 6 (the plain path), spread over the models.
            for (ri, radius) in [(n + i) % 6, 6 * (n % 2)].into_iter().enumerate() {
                // Both anchors, alternating over the models (centre's odd
                // half offsets (m−1)·a' are new weights for lut).
                let anchor = Anchor::ALL[(n + i + ri) % 2];
                let cfg = StackConfig {
                    shifts: shifts.clone(),
                    model,
                    interp: Interp::Linear,
                    radius,
                    anchor,
                };
                check(
                    &f,
                    m,
                    &cfg,
                    &format!("m={m} c={c} {kind} {model} r={radius} {anchor}"),
                );
            }
        }
    }
}

#[test]
fn unordered_and_repeated_shifts_and_every_radius() {
    let seed = 0xab_u32;
    println!("seed {seed:#x}");
    let f = frame(6, 5, 4, 3, seed, "random");
    for radius in 0..=5 {
        let cfg = StackConfig {
            shifts: vec![3, -13, 0, 3, 14, -1, 1],
            model: Model::Exact,
            interp: Interp::Linear,
            radius,
            anchor: Anchor::ALL[radius % 2],
        };
        check(&f, 6, &cfg, &format!("unordered r={radius}"));
    }
}
