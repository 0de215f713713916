//! Tone-mapped 8-bit sRGB PNG output (the `image` crate), with exposure
//! given as Radiance's tools take it, or chosen automatically.
//!
//! Radiance's RGB primaries are close to sRGB's and are used as they are;
//! each channel is multiplied by the exposure, clipped to [0, 1] and
//! encoded with the sRGB transfer curve.

use std::io::Write;

use image::ImageEncoder;

use super::{Image, ImageError};
use crate::color::{bright, Color};

/// The grey that [`auto_exposure`] maps the picture's log-average to.
pub const KEY_GREY: f64 = 0.18;

/// An exposure as Radiance's pfilt and ximage read `-e`: with a sign it is
/// in f-stops (`+2` multiplies by 4, `-1` by 0.5), without one it is a
/// multiplier (`4`).
pub fn parse_exposure(s: &str) -> Result<f64, ImageError> {
    let bad = || ImageError::Exposure(s.to_string());
    let v: f64 = s.trim().parse().map_err(|_| bad())?;
    let m = if s.trim_start().starts_with(['+', '-']) {
        2f64.powf(v)
    } else {
        v
    };
    if m.is_finite() && m > 0.0 {
        Ok(m)
    } else {
        Err(bad())
    }
}

/// The automatic exposure: the multiplier that maps the geometric mean of
/// the brightness (Radiance's `bright`) of the pixels brighter than 0 to
/// [`KEY_GREY`] (Reinhard's "key"). A black picture gets 1.
pub fn auto_exposure(img: &Image) -> f64 {
    let (mut sum, mut n) = (0.0, 0usize);
    for p in &img.pixels {
        let b = bright(Color::new(p[0].into(), p[1].into(), p[2].into()));
        if b > 0.0 && b.is_finite() {
            sum += b.ln();
            n += 1;
        }
    }
    if n == 0 {
        return 1.0;
    }
    KEY_GREY / (sum / n as f64).exp()
}

/// The sRGB encoding of a linear value in [0, 1], as an 8-bit code.
pub fn srgb8(v: f64) -> u8 {
    let v = if v.is_nan() { 0.0 } else { v.clamp(0.0, 1.0) };
    let e = if v <= 0.003_130_8 {
        12.92 * v
    } else {
        1.055 * v.powf(1.0 / 2.4) - 0.055
    };
    (e * 255.0 + 0.5) as u8
}

/// Writes `img` as an 8-bit sRGB PNG, multiplied by `exposure` or, if
/// `None`, by [`auto_exposure`].
pub fn write_png<W: Write>(w: W, img: &Image, exposure: Option<f64>) -> Result<(), ImageError> {
    let scale = exposure.unwrap_or_else(|| auto_exposure(img));
    let bytes: Vec<u8> = img
        .pixels
        .iter()
        .flat_map(|p| p.map(|c| srgb8(f64::from(c) * scale)))
        .collect();
    let (width, height) = (img.width as u32, img.height as u32);
    image::codecs::png::PngEncoder::new(w)
        .write_image(&bytes, width, height, image::ExtendedColorType::Rgb8)
        .map_err(|e| ImageError::Png(e.to_string()))
}
