//! Images as the commands write them: 8- or 16-bit PNG with the provenance in
//! `tEXt` chunks, float32 TIFF with it in the ImageDescription tag, and an
//! animated PNG of a focal stack.

use crate::error::{Error, Result};
use crate::reference::Frame;
use std::path::Path;

/// What made an image: `key = value` pairs (`command`, `input`, `m`, `shift`,
/// `anchor`, `model`, `interp`, `frac_bits`, ...), written into every file.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct Provenance(pub Vec<(String, String)>);

impl Provenance {
    /// The command line and the input file.
    pub fn new(input: &Path) -> Provenance {
        let command: Vec<String> = std::env::args().collect();
        Provenance(vec![
            (
                "Software".into(),
                format!("refocus-hdl {}", env!("CARGO_PKG_VERSION")),
            ),
            ("command".into(), command.join(" ")),
            ("input".into(), input.display().to_string()),
        ])
    }
    pub fn with(mut self, key: &str, value: impl ToString) -> Provenance {
        self.0.push((key.into(), value.to_string()));
        self
    }
    /// One `key=value` a line (the TIFF description).
    pub fn text(&self) -> String {
        self.0.iter().map(|(k, v)| format!("{k}={v}\n")).collect()
    }
}

/// Samples of one image: 8-bit, 16-bit or float32 (0..=255 scale).
pub enum Samples<'a> {
    U8(&'a [u8]),
    U16(&'a [u16]),
    F32(&'a [f32]),
}

fn png_err(e: impl std::fmt::Display) -> Error {
    Error::input(format!("cannot encode PNG: {e}"))
}

fn png_encoder<'a>(
    out: &'a mut Vec<u8>,
    w: usize,
    h: usize,
    c: usize,
    bits: u32,
    p: &Provenance,
) -> Result<png::Encoder<'a, &'a mut Vec<u8>>> {
    let mut e = png::Encoder::new(out, w as u32, h as u32);
    e.set_color(match c {
        1 => png::ColorType::Grayscale,
        3 => png::ColorType::Rgb,
        c => {
            return Err(Error::input(format!(
                "cannot write a {c}-channel image as PNG (1 or 3 channels)"
            )))
        }
    });
    e.set_depth(if bits == 16 {
        png::BitDepth::Sixteen
    } else {
        png::BitDepth::Eight
    });
    for (k, v) in &p.0 {
        // tEXt is Latin-1; iTXt carries anything else (paths, the ′ of a').
        if v.is_ascii() {
            e.add_text_chunk(k.clone(), v.clone()).map_err(png_err)?;
        } else {
            e.add_itxt_chunk(k.clone(), v.clone()).map_err(png_err)?;
        }
    }
    Ok(e)
}

/// A PNG of `bits` (8 or 16) per sample; 16-bit samples are big-endian in the file.
pub fn encode_png(w: usize, h: usize, c: usize, s: Samples, p: &Provenance) -> Result<Vec<u8>> {
    let (bits, bytes): (u32, Vec<u8>) = match s {
        Samples::U8(d) => (8, d.to_vec()),
        Samples::U16(d) => (16, d.iter().flat_map(|v| v.to_be_bytes()).collect()),
        Samples::F32(_) => return Err(Error::input("float samples are written as TIFF, not PNG")),
    };
    let mut out = vec![];
    {
        let e = png_encoder(&mut out, w, h, c, bits, p)?;
        let mut wr = e.write_header().map_err(png_err)?;
        wr.write_image_data(&bytes).map_err(png_err)?;
        wr.finish().map_err(png_err)?;
    }
    Ok(out)
}

/// An 8-bit frame as PNG with its provenance.
pub fn frame_png(f: &Frame, p: &Provenance) -> Result<Vec<u8>> {
    encode_png(f.width, f.height, f.channels, Samples::U8(&f.data), p)
}

/// A TIFF (8-bit, 16-bit or float32, grey or RGB) whose ImageDescription
/// tag holds the provenance, one `key=value` a line.
pub fn encode_tiff(w: usize, h: usize, c: usize, s: Samples, p: &Provenance) -> Result<Vec<u8>> {
    use tiff::encoder::{colortype as ct, TiffEncoder};
    use tiff::tags::Tag;
    let err = |e: tiff::TiffError| Error::input(format!("cannot encode TIFF: {e}"));
    let mut cur = std::io::Cursor::new(Vec::new());
    let (w, h) = (w as u32, h as u32);
    let desc = p.text();
    macro_rules! put {
        ($ty:ty, $data:expr) => {{
            let mut enc = TiffEncoder::new(&mut cur).map_err(err)?;
            let mut img = enc.new_image::<$ty>(w, h).map_err(err)?;
            img.encoder()
                .write_tag(Tag::ImageDescription, desc.as_str())
                .map_err(err)?;
            img.write_data($data).map_err(err)?;
        }};
    }
    match (c, s) {
        (1, Samples::U8(d)) => put!(ct::Gray8, d),
        (3, Samples::U8(d)) => put!(ct::RGB8, d),
        (1, Samples::U16(d)) => put!(ct::Gray16, d),
        (3, Samples::U16(d)) => put!(ct::RGB16, d),
        (1, Samples::F32(d)) => put!(ct::Gray32Float, d),
        (3, Samples::F32(d)) => put!(ct::RGB32Float, d),
        (c, _) => {
            return Err(Error::input(format!(
                "cannot write a {c}-channel image as TIFF (1 or 3 channels)"
            )))
        }
    }
    Ok(cur.into_inner())
}

/// An animated PNG (APNG) of same-sized 8-bit frames, `delay_ms` each,
/// looping, with the provenance in text chunks.
pub fn encode_apng(frames: &[Frame], delay_ms: u16, p: &Provenance) -> Result<Vec<u8>> {
    let f0 = frames
        .first()
        .ok_or_else(|| Error::usage("an animation needs at least one image"))?;
    let mut out = vec![];
    {
        let mut e = png_encoder(&mut out, f0.width, f0.height, f0.channels, 8, p)?;
        e.set_animated(frames.len() as u32, 0).map_err(png_err)?;
        e.set_frame_delay(delay_ms, 1000).map_err(png_err)?;
        let mut wr = e.write_header().map_err(png_err)?;
        for f in frames {
            wr.write_image_data(&f.data).map_err(png_err)?;
        }
        wr.finish().map_err(png_err)?;
    }
    Ok(out)
}

/// The file kind an output path asks for: PNG, or TIFF for `.tif`/`.tiff`.
pub fn is_tiff(p: &Path) -> bool {
    matches!(
        p.extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase)
            .as_deref(),
        Some("tif") | Some("tiff")
    )
}
