//! The stack core with its shared horizontal stage (`hdl::stack::hshare`) as
//! exported Verilog in RGB — the channel strides of the shared delay lines
//! and trees are what rust-hdl's own simulation cannot vouch for: every view
//! of consecutive frames (ties, all-255, edge lenses) against the software
//! reference, and cycle for cycle against rust-hdl's simulation.

mod common;

use common::{test_frame, workdir, Lfsr};
use refocus_hdl::gen::stack::stack_verilog;
use refocus_hdl::hdl::stack::expected::expected_view;
use refocus_hdl::hdl::stack::{plan, StackHwConfig, STACK_TOP};
use refocus_hdl::reference::{Frame, Interp, Model};
use refocus_hdl::sim::rusthdl::run_stack_cfg;
use refocus_hdl::sim::stimulus::{assemble, build, first_mismatch, StreamTiming};
use refocus_hdl::sim::verilog_sim::{run_stream, Dut, Simulator};

#[test]
fn rgb_stack_verilog_matches_reference() {
    if !refocus_hdl::sim::tools::require("iverilog").unwrap() {
        return;
    }
    let seed = std::env::var("STACK_SEED")
        .ok()
        .and_then(|v| v.parse().ok())
        .unwrap_or(7u32);
    println!("seed {seed} (rerun with STACK_SEED={seed})");
    let cf = StackHwConfig {
        m: 3,
        lenses: (4, 3),
        channels: 3,
        shifts: vec![-2, 0, 3],
        model: Model::Lut { frac_bits: 4 },
        interp: Interp::Nearest,
        radius: 1,
    };
    let (w, h) = (cf.width(), cf.height());
    let mut r = Lfsr::new(seed);
    let views: Vec<u8> = (0..cf.shifts.len() as u8 + 2).collect();
    let frames: Vec<Frame> = (0..views.len())
        .map(|i| match i {
            // A flat patch (every slice ties there) on texture.
            0 => Frame::from_fn(w, h, 3, |x, y, _| {
                if x < w / 2 && y < h / 3 {
                    77
                } else {
                    (r.next() >> 24) as u8
                }
            }),
            1 => Frame::filled(w, h, 3, 255),
            k => test_frame(w, h, 3, k + 2, seed + k as u32),
        })
        .collect();
    let p = plan(&cf).unwrap();
    let t = &p.timing;
    let st = StreamTiming::tight(w, h, t.min_line_idle, t.min_frame_idle_lines);
    let stim = build(&frames, &views, &st);
    let drain = t.latency_cycles(st.line_period) + 2 * st.line_period;
    let (v, _) = stack_verilog(&cf).unwrap();
    let dut = Dut {
        verilog: &v,
        top: STACK_TOP,
        dw: 24,
        multi: true,
    };
    let px = run_stream(
        Simulator::Icarus,
        &workdir("stack_share_icarus_rgb"),
        &dut,
        &stim,
        drain,
    )
    .unwrap();
    let got = assemble(&px, w, h, 3).unwrap();
    let want: Vec<Frame> = frames
        .iter()
        .zip(&views)
        .map(|(f, &view)| expected_view(&cf, f, view as usize).unwrap())
        .collect();
    assert_eq!(first_mismatch(&want, &got, "icarus"), None);
    // The same stream in rust-hdl: the same pixels in the same cycles.
    let sim: Vec<_> = run_stack_cfg(&cf, &stim, drain)
        .unwrap()
        .into_iter()
        .map(|o| o.pixel)
        .collect();
    assert_eq!(sim.len(), px.len());
    for (a, b) in sim.iter().zip(&px) {
        assert_eq!((a.cycle, a.sof, a.data), (b.cycle, b.sof, b.data));
    }
}
