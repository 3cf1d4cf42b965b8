//! The RustHDL core in rust-hdl's simulator against the software reference.

use refocus_hdl::hdl::core::{plan, CoreConfig, RefocusCore};
use refocus_hdl::reference::{refocus, Frame, Model};
use refocus_hdl::sim::rusthdl::run_core;
use refocus_hdl::sim::stimulus::{assemble, build, first_mismatch, StreamTiming};
use rust_hdl::prelude::*;

fn noise_frame(w: usize, h: usize, c: usize, seed: u32) -> Frame {
    let mut s = seed.wrapping_mul(2654435761).wrapping_add(1);
    Frame::from_fn(w, h, c, |_, _, _| {
        s ^= s << 13;
        s ^= s >> 17;
        s ^= s << 5;
        (s >> 24) as u8
    })
}

fn check<const DW: usize>(cfg: &CoreConfig, frames: &[Frame], sels: &[u8]) {
    let (_, _, timing) = plan(cfg).unwrap();
    let t = StreamTiming::tight(
        cfg.width(),
        cfg.height(),
        timing.min_line_idle,
        timing.min_frame_idle_lines,
    );
    let stim = build(frames, sels, &t);
    let mut core = RefocusCore::<DW>::new(cfg).unwrap();
    core.connect_all();
    let drain = timing.latency_cycles(t.line_period) + t.line_period * 2;
    let out = run_core(&mut core, &stim, drain).unwrap();
    let got = assemble(&out, cfg.width(), cfg.height(), cfg.channels).unwrap();
    let expected: Vec<Frame> = frames
        .iter()
        .zip(sels)
        .map(|(f, &s)| refocus(f, cfg.m, cfg.shifts[s as usize], cfg.model).unwrap())
        .collect();
    if let Some(msg) = first_mismatch(&expected, &got, "rusthdl") {
        panic!("{cfg:?}: {msg}");
    }
}

#[test]
fn small_rgb_lut() {
    let cfg = CoreConfig {
        m: 3,
        lenses: (4, 3),
        channels: 3,
        shifts: vec![1],
        model: Model::Lut { frac_bits: 4 },
    };
    let f = vec![noise_frame(12, 9, 3, 1), noise_frame(12, 9, 3, 2)];
    check::<24>(&cfg, &f, &[0, 0]);
}

#[test]
fn sweep_m_shift_model() {
    let mut n = 0;
    for m in 2..=8usize {
        let lenses = (3 + m % 3, 2 + m % 2);
        for model in [
            Model::Exact,
            Model::Lut { frac_bits: 0 },
            Model::Lut { frac_bits: 4 },
            Model::Lut { frac_bits: 8 },
        ] {
            for a in -2 * m as i64..=2 * m as i64 {
                let ch = if (a + m as i64) % 2 == 0 { 3 } else { 1 };
                let cfg = CoreConfig {
                    m,
                    lenses,
                    channels: ch,
                    shifts: vec![a],
                    model,
                };
                let (w, h) = (cfg.width(), cfg.height());
                let f = vec![
                    noise_frame(w, h, ch, a as u32 + 7 * m as u32),
                    noise_frame(w, h, ch, 99),
                ];
                if ch == 3 {
                    check::<24>(&cfg, &f, &[0, 0]);
                } else {
                    check::<8>(&cfg, &f, &[0, 0]);
                }
                n += 1;
            }
        }
    }
    assert!(n > 300);
}
