//! Generated files of the DVI receiver (SPEC §10): `hdl_out/dvi_rx_decoder.v`, the
//! pixel-domain decoder exported alone, and `hdl_out/edid.hex`.

use crate::cli::generate::Generated;
use crate::error::Result;
use crate::hdl::dvi_rx::decoder::DviRxDecoder;
use crate::hdl::dvi_rx::decoder_header;
use rust_hdl::prelude::*;
use std::path::PathBuf;

/// Module name of the exported decoder.
pub const DECODER_TOP: &str = "dvi_rx_decoder";

/// The decoder's Verilog, module `dvi_rx_decoder`.
pub fn decoder_verilog() -> Result<String> {
    let mut uut = DviRxDecoder::default();
    uut.connect_all();
    crate::gen::verilog::export_verilog(&uut, DECODER_TOP, &decoder_header())
}

/// The receiver's generated files.
pub fn dvi_rx_files() -> Result<Vec<Generated>> {
    Ok(vec![Generated {
        path: PathBuf::from(format!("hdl_out/{DECODER_TOP}.v")),
        text: decoder_verilog()?,
    }])
}
