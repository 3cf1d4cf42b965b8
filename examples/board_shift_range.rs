//! The shift range a board top supports per video mode and channel count (the
//! paper's m = 6 geometry filling the mode's height), with the block RAM its
//! banks take: `cargo run --release --example board_shift_range`.

use refocus_hdl::boards::{atlys::ATLYS, BoardConfig};
use refocus_hdl::hdl::core::{bram_estimate, plan, CoreConfig};
use refocus_hdl::reference::video_timing::video_format;

fn main() -> refocus_hdl::Result<()> {
    println!("| mode | input | channels | a' range on the board (vblank) | RAMB16 at the ends | a' range of the core alone (BRAM) |");
    println!("|---|---|---|---|---|---|");
    for (mode, lenses) in [("720p60", (190, 120)), ("1080p30", (320, 180))] {
        for channels in [1, 3] {
            let core = |a: i64| CoreConfig {
                lenses,
                channels,
                shifts: vec![a],
                ..CoreConfig::paper()
            };
            let board_ok = |a: i64| {
                BoardConfig::new(&ATLYS, video_format(mode).unwrap(), core(a))
                    .and_then(|c| c.validate())
                    .is_ok()
            };
            let core_ok = |a: i64| plan(&core(a)).is_ok();
            let range = |ok: &dyn Fn(i64) -> bool| {
                let lo = (-40..=0).find(|&a| ok(a)).unwrap_or(0);
                let hi = (0..=40).rev().find(|&a| ok(a)).unwrap_or(0);
                (lo, hi)
            };
            let (blo, bhi) = range(&board_ok);
            let (clo, chi) = range(&core_ok);
            let bram = |a: i64| {
                let c = core(a);
                let (_, vp, _) = plan(&c).unwrap();
                bram_estimate(&vp, &c)
            };
            println!(
                "| {mode} | {} x {} | {channels} | {blo} … +{bhi} | {:.1} / {:.1} | {clo} … +{chi} |",
                6 * lenses.0,
                6 * lenses.1,
                bram(blo),
                bram(bhi)
            );
        }
    }
    Ok(())
}
