//! Shift → refocus distance of a standard plenoptic camera (SPEC §13): the ray
//! model of Hahne et al., Optics Express 24(19) 21521 (2016), written from the
//! paper's geometry (plenoptisign 1.1.3 was read for understanding only).
//!
//! Two chief rays leave the outermost pixels `±(M−1)/2` of two micro images
//! `a·(M−1)` lenses apart (the pixel pair refocusing at `a` sums). Behind the
//! micro lenses each ray runs straight through its lens centre, so on the
//! image side they meet `z` before the micro-lens plane (toward the main lens):
//!
//! ```text
//! z = Δs / (Δs/dA − (M−1)·pp/fs),   Δs = a·(M−1)·pm
//! ```
//!
//! (`M` cancels: every pixel pair of that disparity meets there). The main lens
//! images that point, `b = bU − z` behind it, to `d = (1/fU − 1/b)⁻¹ + bU + HH`
//! in front of the micro lenses (`bU`: the image distance of the focus plane).
//! The depth-of-field borders are the same with the rays through the pixels'
//! and lenses' edges: near `z = (Δs + pm)/(Δs/dA − (M−2)·pp/fs)`, far
//! `z = (Δs − pm)/(Δs/dA − M·pp/fs)`. A border whose image lies at or inside
//! the focal length is at infinity; a refocus plane whose image does (`b < fU`,
//! "beyond infinity"), or whose rays no longer meet in front of the micro lenses
//! (`a ≥ pp·dA/(pm·fs)`), or `a ≥ M`, is outside the model's range.

use super::optics::Optics;

/// How prepared views relate to sensor pixels (SPEC §13 "Units of the shift").
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Units {
    /// Each prepared view is one sensor pixel (`prepare`, or the paper's
    /// crop): `a = a'/m`.
    Cropped { m: usize },
    /// `m` samples resampled from a pitch of `p` sensor pixels: each view spans
    /// `p/m` sensor pixels, `a = a'/p`.
    Resampled { m: usize, pitch_px: f64 },
}

impl Units {
    /// The model's `a` (lenses per sensor-pixel view) of a shift `a'`.
    pub fn a(&self, shift: f64) -> f64 {
        match *self {
            Units::Cropped { m } => shift / m as f64,
            Units::Resampled { pitch_px, .. } => shift / pitch_px,
        }
    }
    /// The rule, for the user.
    pub fn describe(&self) -> String {
        match *self {
            Units::Cropped { m } => {
                format!("cropped views (one sensor pixel each): a = a'/m = a'/{m}")
            }
            Units::Resampled { m, pitch_px } => format!(
                "{m} samples resampled from a {pitch_px} px pitch: a = a'/p = a'/{pitch_px}"
            ),
        }
    }
}

/// Where a refocus plane lies, in mm from the micro-lens plane (plenoptisign's
/// origin); `f64::INFINITY` where the model says infinity.
#[derive(Clone, Debug, PartialEq)]
pub enum Slice {
    InRange {
        distance_mm: f64,
        near_mm: f64,
        far_mm: f64,
    },
    /// Outside the model's range; the reason, for the user.
    OutOfRange(String),
}

/// The refocus distance and depth-of-field borders at `a` (lenses per view)
/// for views `view_px` sensor pixels wide (`pp·view_px` each) and an aperture
/// of `aperture` views (`M`: the pixels across the micro image the rays use).
pub fn slice(o: &Optics, a: f64, aperture: f64, view_px: f64) -> Slice {
    let pp = o.pixel_pitch * view_px;
    let (fs, pm, da, fu, hh) = (
        o.ml_focal_length,
        o.ml_pitch,
        o.exit_pupil_distance,
        o.focal_length,
        o.principal_spacing,
    );
    let m = aperture;
    let bu = o.image_distance();
    let ds = a * (m - 1.0) * pm;
    let a_max = pp * da / (pm * fs);
    if a >= m {
        return Slice::OutOfRange(format!(
            "a = {a} is not below the micro image's {m} views (the model traces rays within one micro image's reach)"
        ));
    }
    let den = ds / da - (m - 1.0) * pp / fs;
    if a >= a_max || den >= 0.0 {
        return Slice::OutOfRange(format!(
            "a = {a} is too large: the rays no longer meet in front of the micro lenses (the model needs a < pp·dA/(pm·fs) = {a_max:.4})"
        ));
    }
    // 1/b of each plane's image, so that b → ∞ (a border past its pole) is safe.
    let inv_b = |z: f64| 1.0 / (bu - z);
    let object = |ib: f64| {
        let w = 1.0 / fu - ib;
        if w <= 0.0 {
            f64::INFINITY
        } else {
            1.0 / w + bu + hh
        }
    };
    let ib = inv_b(ds / den);
    if ib > 1.0 / fu || ib < 0.0 {
        return Slice::OutOfRange(format!(
            "a = {a} focuses beyond infinity for this optics (its image lies inside the main lens's focal length)"
        ));
    }
    let near = object(inv_b((ds + pm) / (ds / da - (m - 2.0) * pp / fs)));
    let far = object(inv_b((ds - pm) / (ds / da - m * pp / fs)));
    Slice::InRange {
        distance_mm: object(ib),
        near_mm: near,
        far_mm: far,
    }
}

/// Which pixels bound the depth of field.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Aperture {
    /// The `m` views refocusing sums (the synthetic aperture of the image made).
    Views,
    /// The whole micro image of `M` sensor pixels (plenoptisign's figure).
    MicroImage(f64),
}

/// The slice of shift `a'` for data of these units.
pub fn shift_slice(o: &Optics, units: Units, aperture: Aperture, shift: f64) -> Slice {
    match (aperture, units) {
        (Aperture::MicroImage(m), u) => slice(o, u.a(shift), m, 1.0),
        // m views of one (cropped) or p/m (resampled) sensor pixels each: the
        // same rays, counted in lenses per view (a'/m).
        (Aperture::Views, Units::Cropped { m }) => slice(o, shift / m as f64, m as f64, 1.0),
        (Aperture::Views, Units::Resampled { m, pitch_px }) => {
            slice(o, shift / m as f64, m as f64, pitch_px / m as f64)
        }
    }
}

/// A length for the user: `inf`, or mm with two decimals.
pub fn mm(x: f64) -> String {
    if x.is_infinite() {
        "inf".into()
    } else {
        format!("{x:.2}")
    }
}

/// `[[slice]]` tables (SPEC §13): `shift`, `a`, `distance_mm`, `near_mm`,
/// `far_mm` (TOML `inf` for infinity), or `range = "out"` and `note`.
pub fn slices_toml(rows: &[(i64, f64, Slice)]) -> String {
    let num = |x: f64| {
        if x.is_infinite() {
            "inf".to_string()
        } else {
            format!("{x:.4}")
        }
    };
    let mut s = String::new();
    for (shift, a, sl) in rows {
        s += &format!(
            "[[slice]]\nshift = {shift}\na = {}\n",
            toml::Value::from(*a)
        );
        match sl {
            Slice::InRange {
                distance_mm,
                near_mm,
                far_mm,
            } => {
                s += &format!(
                    "distance_mm = {}\nnear_mm = {}\nfar_mm = {}\n",
                    num(*distance_mm),
                    num(*near_mm),
                    num(*far_mm)
                );
            }
            Slice::OutOfRange(why) => {
                s += &format!(
                    "range = \"out\"\nnote = {}\n",
                    toml::Value::from(why.as_str())
                );
            }
        }
        s += "\n";
    }
    s
}

/// `depth_mm.png`'s level for infinity.
pub const DEPTH_MM_INF: u16 = u16::MAX;

/// The 16-bit level of a slice in `depth_mm.png`: its refocus distance in
/// whole mm (rounded, at most 65534), [`DEPTH_MM_INF`] for infinity, 0 for a
/// slice outside the model's range.
pub fn depth_mm_level(s: &Slice) -> u16 {
    match s {
        Slice::InRange { distance_mm, .. } if distance_mm.is_infinite() => DEPTH_MM_INF,
        Slice::InRange { distance_mm, .. } => distance_mm.round().clamp(0.0, 65534.0) as u16,
        Slice::OutOfRange(_) => 0,
    }
}

/// A depth-index map (one byte a pixel: the slice index) as distances:
/// [`depth_mm_level`] of each pixel's slice.
pub fn depth_mm(depth_index: &[u8], slices: &[Slice]) -> Vec<u16> {
    let levels: Vec<u16> = slices.iter().map(depth_mm_level).collect();
    depth_index.iter().map(|&j| levels[j as usize]).collect()
}
