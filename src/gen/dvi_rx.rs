//! Generated files of the DVI receiver (SPEC §10): `hdl_out/dvi_rx_decoder.v`, the
//! pixel-domain decoder exported alone, and `hdl_out/edid.hex`.

use crate::error::Result;
use crate::gen::header::regenerate_line;
use crate::gen::Generated;
use crate::hdl::dvi_rx::decoder::DviRxDecoder;
use crate::hdl::dvi_rx::decoder_header;
use crate::reference::edid::{edid_bytes, edid_hex, edid_modes_for, EdidMode};
use crate::reference::video_timing::VideoFormat;
use rust_hdl::prelude::*;
use std::path::PathBuf;

/// Module name of the exported decoder.
pub const DECODER_TOP: &str = "dvi_rx_decoder";

/// The decoder's Verilog, module `dvi_rx_decoder` (header: `refocus-hdl generate`).
pub fn decoder_verilog() -> Result<String> {
    decoder_verilog_with("refocus-hdl generate")
}

fn decoder_verilog_with(regen: &str) -> Result<String> {
    let mut uut = DviRxDecoder::default();
    uut.connect_all();
    let mut header = decoder_header();
    if let Some(last) = header.last_mut() {
        *last = regenerate_line(regen);
    }
    crate::gen::verilog::export_verilog(&uut, DECODER_TOP, &header)
}

/// `hdl_out/edid.hex` for `modes`.
pub fn edid_hex_file(modes: &[EdidMode]) -> Result<String> {
    edid_hex_file_with(modes, "refocus-hdl generate")
}

fn edid_hex_file_with(modes: &[EdidMode], regen: &str) -> Result<String> {
    let bytes = edid_bytes(modes)?;
    let names: Vec<String> = modes
        .iter()
        .map(|m| format!("{}x{}", m.mode.h_active, m.mode.v_active))
        .collect();
    Ok(edid_hex(
        &bytes,
        &[
            format!(
                "EDID 1.3 served on DDC at 0x50 (SPEC §10): 128 bytes, one a line; detailed timings {}.",
                names.join(", ")
            ),
            regenerate_line(regen),
        ],
    ))
}

/// The receiver's generated files for the `generate` run `regen` (its command
/// line) at video format `video`.
pub fn dvi_rx_files(video: &VideoFormat, regen: &str) -> Result<Vec<Generated>> {
    Ok(vec![
        Generated {
            path: PathBuf::from(format!("hdl_out/{DECODER_TOP}.v")),
            text: decoder_verilog_with(regen)?,
        },
        Generated {
            path: PathBuf::from("hdl_out/edid.hex"),
            text: edid_hex_file_with(&edid_modes_for(video), regen)?,
        },
    ])
}
