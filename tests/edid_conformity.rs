//! EDID conformity by a peer's checker (issue 21): every EDID a board serves —
//! the checked-in `hdl_out/edid.hex` and what `generate --input hdmi` writes for
//! each standard `--video` mode — passes `edid-decode --check` (the Linux video
//! tools' conformity checker, Debian package `edid-decode`), and edid-decode's
//! own reading of it says: the preferred (first detailed) timing is the mode the
//! top is built for, no other timing is listed (the top takes only that mode),
//! and the range limits cover exactly that mode.

use refocus_hdl::reference::video_timing::{VideoFormat, VIDEO_FORMATS};
use refocus_hdl::sim::tools::{require, scratch};
use std::path::{Path, PathBuf};
use std::process::Command;

fn root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

/// The bytes of an `edid.hex` (`//` lines skipped, one byte a line).
fn hex_bytes(path: &Path) -> Vec<u8> {
    std::fs::read_to_string(path)
        .unwrap()
        .lines()
        .filter(|l| !l.starts_with("//"))
        .map(|l| u8::from_str_radix(l.trim(), 16).unwrap())
        .collect()
}

/// `edid-decode --check` and `--preferred-timings` on `bytes`: (exit code, text).
fn edid_decode(bytes: &[u8], dir: &Path, name: &str) -> (i32, String) {
    let bin = dir.join(format!("{name}.bin"));
    std::fs::write(&bin, bytes).unwrap();
    let o = Command::new("edid-decode")
        .args(["--check", "--preferred-timings", "--skip-hex-dump"])
        .arg(&bin)
        .output()
        .unwrap();
    let text = String::from_utf8_lossy(&o.stdout).to_string() + &String::from_utf8_lossy(&o.stderr);
    (o.status.code().unwrap_or(-1), text)
}

/// What edid-decode's text must say for an EDID served by a top built for `f`.
fn assert_conforms(f: &VideoFormat, code: i32, text: &str, who: &str) {
    let m = f.mode;
    assert!(
        text.lines().any(|l| l.trim() == "EDID conformity: PASS"),
        "{who}: edid-decode --check does not pass:\n{text}"
    );
    assert_eq!(code, 0, "{who}: edid-decode exit code\n{text}");
    assert!(!text.contains("Warnings:"), "{who}: warnings\n{text}");
    // "DTD 1:  1280x720    60.000000 Hz  16:9  45.000 kHz  74.250000 MHz ..."
    let dtds: Vec<&str> = text
        .lines()
        .map(str::trim)
        .filter(|l| l.starts_with("DTD "))
        .collect();
    let hz = f.pixel_mhz * 1e6 / m.frame_cycles() as f64;
    let want = format!("{}x{} {:.6} Hz", m.h_active, m.v_active, hz);
    let squash = |l: &str| l.split_whitespace().collect::<Vec<_>>().join(" ");
    // the descriptor list, then the preferred-timings report: the same one mode
    assert_eq!(
        dtds.len(),
        2,
        "{who}: one detailed timing (+ preferred):\n{text}"
    );
    for d in &dtds {
        assert!(
            squash(d).starts_with(&format!("DTD 1: {want}")),
            "{who}: preferred timing {d:?}, built for {want}"
        );
        assert!(
            squash(d).contains(&format!("{:.6} MHz", f.pixel_mhz)),
            "{who}: {d}"
        );
    }
    let pre = text
        .split("Preferred Video Timing")
        .nth(1)
        .expect("preferred report");
    assert!(
        pre.contains("DTD   1:") || pre.contains("DTD 1:"),
        "{who}: {pre}"
    );
    let porch = |kind: &str| -> Vec<u32> {
        text.lines()
            .find(|l| l.trim_start().starts_with(kind))
            .unwrap_or_else(|| panic!("{who}: no {kind} line"))
            .split_whitespace()
            .filter_map(|w| w.parse().ok())
            .collect()
    };
    assert_eq!(
        porch("Hfront"),
        vec![m.h_front, m.h_sync, m.h_back],
        "{who}"
    );
    assert_eq!(
        porch("Vfront"),
        vec![m.v_front, m.v_sync, m.v_back],
        "{who}"
    );
    let pol = |p: bool| if p { "P" } else { "N" };
    assert!(
        squash(text).contains(&format!("Hpol {}", pol(m.hsync_pos)))
            && squash(text).contains(&format!("Vpol {}", pol(m.vsync_pos))),
        "{who}: polarities"
    );
    // "Monitor ranges (GTF): 60-60 Hz V, 45-45 kHz H, max dotclock 80 MHz"
    let r = text
        .lines()
        .find(|l| l.contains("Monitor ranges"))
        .unwrap_or_else(|| panic!("{who}: no range limits"));
    let nums: Vec<f64> = r
        .split(|c: char| !c.is_ascii_digit() && c != '.')
        .filter_map(|w| w.parse().ok())
        .collect();
    let khz = f.pixel_mhz * 1e3 / m.h_total() as f64;
    assert_eq!(nums.len(), 5, "{who}: {r}");
    let (v0, v1, h0, h1, dot) = (nums[0], nums[1], nums[2], nums[3], nums[4]);
    assert!(
        v0 <= hz && hz <= v1 && v1 - v0 <= 1.0,
        "{who}: {r} for {hz} Hz"
    );
    assert!(
        h0 <= khz && khz <= h1 && h1 - h0 <= 1.0,
        "{who}: {r} for {khz} kHz"
    );
    assert!(
        dot >= f.pixel_mhz && dot - f.pixel_mhz < 10.0,
        "{who}: {r} for {} MHz",
        f.pixel_mhz
    );
}

fn standard_formats() -> Vec<VideoFormat> {
    VIDEO_FORMATS
        .iter()
        .filter(|f| f.vic.is_some())
        .copied()
        .collect()
}

/// The checked-in EDID (the default top, 720p60) conforms.
#[test]
fn checked_in_edid_hex_passes_edid_decode() {
    if !require("edid-decode").unwrap() {
        return;
    }
    let dir = scratch(PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("edid_conf_hex")).unwrap();
    let bytes = hex_bytes(&root().join("hdl_out/edid.hex"));
    assert_eq!(bytes.len(), 128);
    let (code, text) = edid_decode(&bytes, &dir, "edid");
    assert_conforms(&VIDEO_FORMATS[0], code, &text, "hdl_out/edid.hex");
}

/// `generate --input hdmi --video V` for every standard mode writes an EDID that
/// conforms and prefers V (1080p30 with the 320 × 180 lenses of issue 21).
#[test]
fn generated_edid_of_every_standard_mode_passes_edid_decode() {
    if !require("edid-decode").unwrap() {
        return;
    }
    let exe = env!("CARGO_BIN_EXE_refocus-hdl");
    let dir = scratch(PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("edid_conf_gen")).unwrap();
    let formats = standard_formats();
    assert!(formats.len() >= 2, "720p60 and 1080p30 at least");
    for f in formats {
        let out = dir.join(f.name);
        let lenses = if f.mode.h_active >= 1920 {
            "320,180"
        } else {
            "190,120"
        };
        let o = Command::new(exe)
            .args([
                "generate",
                "--input",
                "hdmi",
                "--no-synth",
                "--video",
                f.name,
            ])
            .args(["--lenses", lenses, "--out"])
            .arg(&out)
            .output()
            .unwrap();
        assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
        let bytes = hex_bytes(&out.join("hdl_out/edid.hex"));
        let (code, text) = edid_decode(&bytes, &dir, f.name);
        assert_conforms(&f, code, &text, &format!("generate --video {}", f.name));
    }
}

/// The checker is not blind: the EDID as it was before (sRGB chromaticities
/// without the sRGB flag) fails it.
#[test]
fn edid_decode_fails_srgb_not_signalled() {
    if !require("edid-decode").unwrap() {
        return;
    }
    let dir = scratch(PathBuf::from(env!("CARGO_TARGET_TMPDIR")).join("edid_conf_bad")).unwrap();
    let mut bytes = hex_bytes(&root().join("hdl_out/edid.hex"));
    bytes[24] &= !0x04;
    bytes[127] = bytes[127].wrapping_add(0x04);
    let (code, text) = edid_decode(&bytes, &dir, "no_srgb");
    assert!(text.contains("EDID conformity: FAIL"), "{text}");
    assert!(text.contains("sRGB is not signaled"), "{text}");
    assert_ne!(code, 0);
}
