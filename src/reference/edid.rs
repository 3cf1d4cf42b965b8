//! EDID 1.3 (VESA E-EDID, 128-byte base block) for the board's HDMI input (SPEC §10):
//! the sink a PC reads over DDC before it sends video. Digital input, sRGB
//! signalled (its chromaticities are sRGB's: `edid-decode --check` fails an EDID
//! that lists them without the flag), preferred timing = the first detailed
//! timing (the first mode given: the mode the top is built for), any further mode
//! as the next detailed timing, then range limits covering exactly the listed
//! modes, the monitor name, checksum 0 mod 256. No extension block: the PC sees a
//! DVI sink and sends DVI (no HDMI data islands).

use super::video_timing::{default_format, VideoFormat, VideoMode};
use crate::error::{Error, Result};

/// A mode as EDID lists it: the raster and its pixel clock.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct EdidMode {
    pub mode: VideoMode,
    /// Pixel clock in units of 10 kHz (EDID's unit): 7425 = 74.25 MHz.
    pub pixel_10khz: u16,
}

impl EdidMode {
    /// CEA-861 VIC 4, 1280 × 720 @ 60 Hz, 74.25 MHz.
    pub const P720_60: EdidMode = EdidMode {
        mode: VideoMode::CEA_720P60,
        pixel_10khz: 7425,
    };
    /// CEA-861 VIC 34, 1920 × 1080 @ 30 Hz, 74.25 MHz (2200 × 1125 total).
    pub const P1080_30: EdidMode = EdidMode {
        mode: VideoMode {
            h_active: 1920,
            h_front: 88,
            h_sync: 44,
            h_back: 148,
            v_active: 1080,
            v_front: 4,
            v_sync: 5,
            v_back: 36,
            hsync_pos: true,
            vsync_pos: true,
        },
        pixel_10khz: 7425,
    };

    fn hz(&self) -> f64 {
        self.pixel_10khz as f64 * 1e4 / self.mode.frame_cycles() as f64
    }
    fn line_khz(&self) -> f64 {
        self.pixel_10khz as f64 * 10.0 / self.mode.h_total() as f64
    }
}

/// EDID manufacturer ID "RFH" (three letters, 5 bits each, big-endian).
const VENDOR: [u8; 3] = *b"RFH";
/// Display name in the monitor-name descriptor (≤ 13 bytes).
pub const MONITOR_NAME: &str = "refocus-hdl";

fn detailed_timing(m: &EdidMode) -> Result<[u8; 18]> {
    let v = &m.mode;
    let (ha, hb) = (v.h_active, v.h_front + v.h_sync + v.h_back);
    let (va, vb) = (v.v_active, v.v_front + v.v_sync + v.v_back);
    if ha > 4095 || hb > 4095 || va > 4095 || vb > 4095 || v.h_front > 1023 || v.h_sync > 1023 {
        return Err(Error::usage(format!(
            "EDID: mode {ha} x {va} does not fit the detailed timing descriptor"
        )));
    }
    if v.v_front > 63 || v.v_sync > 63 {
        return Err(Error::usage(format!(
            "EDID: vertical sync offset/width {}/{} exceed 63 lines",
            v.v_front, v.v_sync
        )));
    }
    // image size in mm for a 16:9 panel of 48 cm width (informative only)
    let (wmm, hmm) = (480u32, 480 * va / ha);
    let mut d = [0u8; 18];
    d[0..2].copy_from_slice(&m.pixel_10khz.to_le_bytes());
    d[2] = ha as u8;
    d[3] = hb as u8;
    d[4] = ((ha >> 8) << 4 | hb >> 8) as u8;
    d[5] = va as u8;
    d[6] = vb as u8;
    d[7] = ((va >> 8) << 4 | vb >> 8) as u8;
    d[8] = v.h_front as u8;
    d[9] = v.h_sync as u8;
    d[10] = ((v.v_front & 15) << 4 | (v.v_sync & 15)) as u8;
    d[11] = ((v.h_front >> 8) << 6 | (v.h_sync >> 8) << 4 | (v.v_front >> 4) << 2 | v.v_sync >> 4)
        as u8;
    d[12] = wmm as u8;
    d[13] = hmm as u8;
    d[14] = ((wmm >> 8) << 4 | hmm >> 8) as u8;
    // non-interlaced, digital separate sync (bits 4:3 = 11), polarities in bits 2, 1
    d[17] = 0x18 | (v.vsync_pos as u8) << 2 | (v.hsync_pos as u8) << 1;
    Ok(d)
}

fn range_limits(modes: &[EdidMode]) -> [u8; 18] {
    let vmin = modes
        .iter()
        .map(|m| m.hz().floor() as u8)
        .min()
        .unwrap_or(24);
    let vmax = modes
        .iter()
        .map(|m| m.hz().ceil() as u8)
        .max()
        .unwrap_or(60);
    let hmin = modes
        .iter()
        .map(|m| m.line_khz().floor() as u8)
        .min()
        .unwrap_or(15);
    let hmax = modes
        .iter()
        .map(|m| m.line_khz().ceil() as u8)
        .max()
        .unwrap_or(70);
    let pmax = modes
        .iter()
        .map(|m| m.pixel_10khz.div_ceil(1000) as u8)
        .max()
        .unwrap_or(8);
    let mut d = [0u8; 18];
    d[3] = 0xfd;
    d[5] = vmin;
    d[6] = vmax;
    d[7] = hmin;
    d[8] = hmax;
    d[9] = pmax;
    d[10] = 0x00; // no secondary timing formula
    d[11] = 0x0a;
    d[12..].fill(0x20);
    d
}

fn monitor_name() -> [u8; 18] {
    let mut d = [0u8; 18];
    d[3] = 0xfc;
    d[5..].fill(0x20);
    let n = MONITOR_NAME.as_bytes();
    d[5..5 + n.len()].copy_from_slice(n);
    d[5 + n.len()] = 0x0a;
    d
}

fn dummy() -> [u8; 18] {
    let mut d = [0u8; 18];
    d[3] = 0x10;
    d
}

/// The 128-byte EDID listing `modes` (one or two) as detailed timings, the first
/// one preferred.
pub fn edid_bytes(modes: &[EdidMode]) -> Result<[u8; 128]> {
    if modes.is_empty() || modes.len() > 2 {
        return Err(Error::usage(format!(
            "EDID: lists one or two detailed timings, got {}",
            modes.len()
        )));
    }
    let mut e = [0u8; 128];
    e[0..8].copy_from_slice(&[0x00, 0xff, 0xff, 0xff, 0xff, 0xff, 0xff, 0x00]);
    let id = VENDOR
        .iter()
        .fold(0u16, |a, &c| a << 5 | (c - b'A' + 1) as u16);
    e[8..10].copy_from_slice(&id.to_be_bytes());
    e[10..12].copy_from_slice(&0x0001u16.to_le_bytes()); // product code
                                                         // serial 0, week 0 (unknown), year 2026
    e[17] = (2026 - 1990) as u8;
    e[18] = 1; // version 1.3
    e[19] = 3;
    e[20] = 0x80; // digital input
    e[21] = 48; // cm
    e[22] = 27;
    e[23] = 120; // gamma 2.2
                 // RGB colour display (bits 4:3 = 01), sRGB default colour space (bit 2; the
                 // chromaticities below are sRGB's), preferred timing = first detailed timing
    e[24] = 0x0e;
    // sRGB chromaticity (red, green, blue, white D65), 10-bit fractions
    e[25..35].copy_from_slice(&[0xee, 0x91, 0xa3, 0x54, 0x4c, 0x99, 0x26, 0x0f, 0x50, 0x54]);
    // no established timings (35..38), standard timings unused
    for i in 0..8 {
        e[38 + 2 * i] = 0x01;
        e[39 + 2 * i] = 0x01;
    }
    let mut desc: Vec<[u8; 18]> = Vec::new();
    for m in modes {
        desc.push(detailed_timing(m)?);
    }
    desc.push(range_limits(modes));
    desc.push(monitor_name());
    while desc.len() < 4 {
        desc.push(dummy());
    }
    for (i, d) in desc.iter().enumerate() {
        e[54 + 18 * i..72 + 18 * i].copy_from_slice(d);
    }
    e[126] = 0; // no extension blocks
    let sum = e[..127].iter().fold(0u8, |a, &b| a.wrapping_add(b));
    e[127] = sum.wrapping_neg();
    Ok(e)
}

/// `hdl_out/edid.hex`: `//` header lines ($readmemh skips them), then one byte a
/// line as two hex digits.
pub fn edid_hex(bytes: &[u8; 128], header: &[String]) -> String {
    let mut s = String::new();
    for h in header {
        s.push_str(&format!("// {h}\n"));
    }
    for b in bytes {
        s.push_str(&format!("{b:02x}\n"));
    }
    s
}

/// The modes the EDID lists: exactly the mode the top is built for (`--video`),
/// the only one it takes (`InputRaster::mode_ok` checks the generated raster), so
/// a source sends that mode. The tiny simulation raster is never served (a board
/// refuses `--input hdmi --video tiny`); its EDID only feeds the simulations.
pub fn edid_modes_for(video: &VideoFormat) -> Vec<EdidMode> {
    vec![EdidMode {
        mode: video.mode,
        pixel_10khz: (video.pixel_mhz * 100.0).round() as u16,
    }]
}

/// The modes of the default generation (720p60).
pub fn edid_modes() -> Vec<EdidMode> {
    edid_modes_for(&default_format())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn refuses_bad_mode_lists() {
        assert!(edid_bytes(&[]).is_err());
        assert!(edid_bytes(&[EdidMode::P720_60; 3]).is_err());
        let mut big = EdidMode::P720_60;
        big.mode.h_active = 5000;
        assert!(edid_bytes(&[big]).is_err());
    }

    #[test]
    fn second_mode_is_the_second_descriptor() {
        let one = edid_bytes(&[EdidMode::P720_60]).unwrap();
        let two = edid_bytes(&[EdidMode::P720_60, EdidMode::P1080_30]).unwrap();
        assert_eq!(one[54..72], two[54..72]);
        assert_eq!(two[72..90], detailed_timing(&EdidMode::P1080_30).unwrap());
        assert_eq!(one[72 + 3], 0xfd);
    }
}
