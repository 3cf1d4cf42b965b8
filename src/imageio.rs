//! PNG/TIFF in and out, converted to and from [`crate::reference::Frame`].
//!
//! Loading: gray → 1 channel, RGB → 3 channels; palette PNGs are expanded to RGB by
//! the decoder; alpha is dropped (gray + alpha → gray, RGBA → RGB). 16-bit samples
//! are reduced to 8 bits by rounding to the nearest level, `(v·255 + 32767) / 65535`
//! (= `round(v·255/65535)`, halves up), and floating-point samples by
//! `round(clamp(v, 0, 1)·255)`; each such conversion is reported as one warning.
//!
//! Saving: 8-bit PNG, gray or RGB, written to a temporary file beside the target
//! and renamed into place, so a failed run leaves no partial file.

use crate::error::{Error, Result};
use crate::reference::Frame;
use image::DynamicImage;
use std::path::Path;

/// `round(v · 255 / 65535)`, halves up.
pub fn reduce16(v: u16) -> u8 {
    ((v as u32 * 255 + 32767) / 65535) as u8
}

fn reduce_f32(v: f32) -> u8 {
    (v.clamp(0.0, 1.0) * 255.0 + 0.5).floor() as u8
}

/// Loads an image, printing any conversion warning (16-bit input, alpha dropped)
/// as one line on stderr.
pub fn load(path: &Path) -> Result<Frame> {
    let (frame, warnings) = load_quiet(path)?;
    for w in warnings {
        eprintln!("warning: {w}");
    }
    Ok(frame)
}

/// Loads an image; conversion notes are returned instead of printed.
pub fn load_quiet(path: &Path) -> Result<(Frame, Vec<String>)> {
    let shown = path.display();
    if path.is_dir() {
        return Err(Error::input(format!(
            "{shown}: is a directory, not an image file"
        )));
    }
    if !path.is_file() {
        return Err(Error::input(format!("{shown}: no such image file")));
    }
    // Refuse a frame beyond the memory budget from its header, before decoding.
    if let Ok((w, h)) = image::image_dimensions(path) {
        crate::reference::limits::check_frame_budget(w as u64, h as u64, 3, &shown.to_string())?;
    }
    let reader = image::ImageReader::open(path)
        .map_err(|e| Error::input(format!("{shown}: cannot open: {e}")))?
        .with_guessed_format()
        .map_err(|e| Error::input(format!("{shown}: cannot read: {e}")))?;
    if reader.format().is_none() {
        return Err(Error::input(format!(
            "{shown}: not a PNG or TIFF image (unrecognised format)"
        )));
    }
    let img = reader
        .decode()
        .map_err(|e| Error::input(format!("{shown}: cannot decode image: {e}")))?;
    Ok(from_dynamic(img, &shown.to_string()))
}

/// Converts a decoded image to a frame (see the module documentation).
pub fn from_dynamic(img: DynamicImage, name: &str) -> (Frame, Vec<String>) {
    let (w, h) = (img.width() as usize, img.height() as usize);
    let mut warnings = vec![];
    let depth16 = || format!("{name}: 16-bit samples reduced to 8 bits (rounded to nearest)");
    let alpha = || format!("{name}: alpha channel ignored");
    let (channels, data): (usize, Vec<u8>) = match img {
        DynamicImage::ImageLuma8(b) => (1, b.into_raw()),
        DynamicImage::ImageRgb8(b) => (3, b.into_raw()),
        DynamicImage::ImageLumaA8(b) => {
            warnings.push(alpha());
            (1, b.into_raw().chunks_exact(2).map(|p| p[0]).collect())
        }
        DynamicImage::ImageRgba8(b) => {
            warnings.push(alpha());
            (3, strip_alpha(&b.into_raw()))
        }
        DynamicImage::ImageLuma16(b) => {
            warnings.push(depth16());
            (1, b.into_raw().into_iter().map(reduce16).collect())
        }
        DynamicImage::ImageLumaA16(b) => {
            warnings.push(depth16());
            warnings.push(alpha());
            let v = b.into_raw();
            (1, v.chunks_exact(2).map(|p| reduce16(p[0])).collect())
        }
        DynamicImage::ImageRgb16(b) => {
            warnings.push(depth16());
            (3, b.into_raw().into_iter().map(reduce16).collect())
        }
        DynamicImage::ImageRgba16(b) => {
            warnings.push(depth16());
            warnings.push(alpha());
            let v: Vec<u16> = b.into_raw();
            let rgb: Vec<u8> = v
                .chunks_exact(4)
                .flat_map(|p| [reduce16(p[0]), reduce16(p[1]), reduce16(p[2])])
                .collect();
            (3, rgb)
        }
        other => {
            // Floating-point (TIFF) or anything newer: go through RGB32F.
            warnings.push(format!(
                "{name}: floating-point samples reduced to 8 bits (rounded to nearest)"
            ));
            let gray = !other.color().has_color();
            let f = other.to_rgb32f().into_raw();
            if gray {
                (1, f.chunks_exact(3).map(|p| reduce_f32(p[0])).collect())
            } else {
                (3, f.into_iter().map(reduce_f32).collect())
            }
        }
    };
    (
        Frame {
            width: w,
            height: h,
            channels,
            data,
        },
        warnings,
    )
}

/// An image with its samples as recorded (8 or 16 bits per sample), for raws
/// that must be calibrated before they are reduced to 8 bits (SPEC §8).
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct RawImage {
    pub width: usize,
    pub height: usize,
    pub channels: usize,
    /// 8 or 16: the range of `data` is `0..2^bits`.
    pub bits: u32,
    pub data: Vec<u16>,
}

impl RawImage {
    /// The channel mean of every pixel, as `f32`, raster order.
    pub fn gray_f32(&self) -> Vec<f32> {
        let c = self.channels;
        self.data
            .chunks_exact(c)
            .map(|p| p.iter().map(|&v| v as f32).sum::<f32>() / c as f32)
            .collect()
    }
}

/// Loads a PNG/TIFF keeping 8- or 16-bit samples (alpha dropped, floating
/// point refused). Unlike [`load`], nothing is reduced.
pub fn load_raw(path: &Path) -> Result<RawImage> {
    let shown = path.display();
    if !path.is_file() {
        return Err(Error::input(format!("{shown}: no such image file")));
    }
    let img = image::ImageReader::open(path)
        .map_err(|e| Error::input(format!("{shown}: cannot open: {e}")))?
        .with_guessed_format()
        .map_err(|e| Error::input(format!("{shown}: cannot read: {e}")))?
        .decode()
        .map_err(|e| Error::input(format!("{shown}: cannot decode image: {e}")))?;
    let (width, height) = (img.width() as usize, img.height() as usize);
    let keep = |v: Vec<u16>, n: usize, c: usize| -> Vec<u16> {
        v.chunks_exact(n).flat_map(|p| p[..c].to_vec()).collect()
    };
    let wide = |v: Vec<u8>| v.into_iter().map(u16::from).collect::<Vec<u16>>();
    let (channels, bits, data) = match img {
        DynamicImage::ImageLuma8(b) => (1, 8, wide(b.into_raw())),
        DynamicImage::ImageLumaA8(b) => (1, 8, keep(wide(b.into_raw()), 2, 1)),
        DynamicImage::ImageRgb8(b) => (3, 8, wide(b.into_raw())),
        DynamicImage::ImageRgba8(b) => (3, 8, keep(wide(b.into_raw()), 4, 3)),
        DynamicImage::ImageLuma16(b) => (1, 16, b.into_raw()),
        DynamicImage::ImageLumaA16(b) => (1, 16, keep(b.into_raw(), 2, 1)),
        DynamicImage::ImageRgb16(b) => (3, 16, b.into_raw()),
        DynamicImage::ImageRgba16(b) => (3, 16, keep(b.into_raw(), 4, 3)),
        _ => {
            return Err(Error::input(format!(
                "{shown}: floating-point samples are not supported for raws (8 or 16 bit)"
            )))
        }
    };
    Ok(RawImage {
        width,
        height,
        channels,
        bits,
        data,
    })
}

/// Encodes a raw as a gray or RGB PNG of its own depth (8 or 16 bits).
pub fn encode_raw_png(raw: &RawImage) -> Result<Vec<u8>> {
    use image::ImageEncoder;
    let color = match (raw.channels, raw.bits) {
        (1, 8) => image::ExtendedColorType::L8,
        (3, 8) => image::ExtendedColorType::Rgb8,
        (1, 16) => image::ExtendedColorType::L16,
        (3, 16) => image::ExtendedColorType::Rgb16,
        (c, b) => {
            return Err(Error::input(format!(
                "cannot write a {c}-channel {b}-bit image as PNG"
            )))
        }
    };
    let bytes: Vec<u8> = if raw.bits == 8 {
        raw.data.iter().map(|&v| v.min(255) as u8).collect()
    } else {
        // The encoder takes native-endian 16-bit samples.
        raw.data.iter().flat_map(|v| v.to_ne_bytes()).collect()
    };
    let mut out = vec![];
    image::codecs::png::PngEncoder::new(&mut out)
        .write_image(&bytes, raw.width as u32, raw.height as u32, color)
        .map_err(|e| Error::input(format!("cannot encode PNG: {e}")))?;
    Ok(out)
}

fn strip_alpha(v: &[u8]) -> Vec<u8> {
    v.chunks_exact(4).flat_map(|p| [p[0], p[1], p[2]]).collect()
}

/// Encodes a 1- or 3-channel frame as an 8-bit PNG.
pub fn encode_png(frame: &Frame) -> Result<Vec<u8>> {
    use image::ImageEncoder;
    let color = match frame.channels {
        1 => image::ExtendedColorType::L8,
        3 => image::ExtendedColorType::Rgb8,
        c => {
            return Err(Error::input(format!(
                "cannot write a {c}-channel image as PNG (1 or 3 channels)"
            )))
        }
    };
    let mut out = vec![];
    image::codecs::png::PngEncoder::new(&mut out)
        .write_image(&frame.data, frame.width as u32, frame.height as u32, color)
        .map_err(|e| Error::input(format!("cannot encode PNG: {e}")))?;
    Ok(out)
}

/// Saves an 8-bit PNG atomically (temporary file beside `path`, then rename).
pub fn save_png(frame: &Frame, path: &Path) -> Result<()> {
    let bytes = encode_png(frame)?;
    write_atomic(path, &bytes)
}

/// Writes `bytes` to `path` through a temporary file and a rename: `path` either
/// gets the whole content or is left as it was (see [`crate::output::write_atomic`]).
pub fn write_atomic(path: &Path, bytes: &[u8]) -> Result<()> {
    crate::output::write_atomic(path, bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reduce16_rounds_to_nearest() {
        assert_eq!(reduce16(0), 0);
        assert_eq!(reduce16(65535), 255);
        assert_eq!(reduce16(257 * 100), 100);
        for v in [1u16, 128, 129, 32767, 32768, 65407, 65408] {
            let exact = v as f64 * 255.0 / 65535.0;
            assert!((reduce16(v) as f64 - exact).abs() <= 0.5, "{v}");
        }
    }

    #[test]
    fn png_round_trip_gray_and_rgb() {
        let dir = std::env::temp_dir().join(format!("refocus-imageio-{}", std::process::id()));
        std::fs::create_dir_all(&dir).unwrap();
        for c in [1, 3] {
            let f = Frame::from_fn(12, 6, c, |x, y, ch| (x * 20 + y * 3 + ch * 50) as u8);
            let p = dir.join(format!("t{c}.png"));
            save_png(&f, &p).unwrap();
            let (g, w) = load_quiet(&p).unwrap();
            assert_eq!(g, f);
            assert!(w.is_empty());
        }
        std::fs::remove_dir_all(&dir).unwrap();
    }
}
