//! The shift range a board top supports per video mode and channel count (the
//! paper's m = 6 geometry filling the mode's height), with the block RAM its
//! banks take and the core's vertical lead against the raster's blank lines
//! (shifts past the blank work: the core outputs a frame's last rows while the
//! next is written), for both anchors (SPEC §2): `cargo run --release --example
//! board_shift_range`.

use refocus_hdl::boards::{atlys::ATLYS, BoardConfig};
use refocus_hdl::hdl::core::{bram_estimate, plan, CoreConfig};
use refocus_hdl::reference::video_timing::video_format;
use refocus_hdl::reference::Anchor;

fn main() -> refocus_hdl::Result<()> {
    println!("| anchor | mode | input | channels | blank lines | a' on the board | RAMB16 at the ends | dv (lines) at the ends | a' of the core alone (BRAM) |");
    println!("|---|---|---|---|---|---|---|---|---|");
    let cases = Anchor::ALL.into_iter().flat_map(|an| {
        [("720p60", (190, 120)), ("1080p30", (320, 180))]
            .into_iter()
            .flat_map(move |v| [1, 3].map(|c| (an, v, c)))
    });
    for (anchor, (mode, lenses), channels) in cases {
        {
            let video = video_format(mode)?;
            let core = |a: i64| CoreConfig {
                lenses,
                channels,
                shifts: vec![a],
                anchor,
                ..CoreConfig::paper()
            };
            let board_ok = |a: i64| {
                BoardConfig::new(&ATLYS, video, core(a))
                    .and_then(|c| c.validate())
                    .is_ok()
            };
            let core_ok = |a: i64| plan(&core(a)).is_ok();
            let range = |ok: &dyn Fn(i64) -> bool| {
                let lo = (-80..=0).find(|&a| ok(a)).unwrap_or(0);
                let hi = (0..=80).rev().find(|&a| ok(a)).unwrap_or(0);
                (lo, hi)
            };
            let (blo, bhi) = range(&board_ok);
            let (clo, chi) = range(&core_ok);
            let at = |a: i64| {
                let c = core(a);
                let (_, vp, t) = plan(&c).unwrap();
                (bram_estimate(&vp, &c), t.dv)
            };
            let ((rlo, dlo), (rhi, dhi)) = (at(blo), at(bhi));
            let blank = video.mode.v_total() as usize - 6 * lenses.1;
            println!(
                "| {anchor} | {mode} | {} x {} | {channels} | {blank} | {blo} … +{bhi} | {rlo:.1} / {rhi:.1} | {dlo} / {dhi} | {clo} … +{chi} |",
                6 * lenses.0,
                6 * lenses.1,
            );
        }
    }
    Ok(())
}
