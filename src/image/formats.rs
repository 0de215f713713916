//! Picture files by extension: Radiance `.hdr`, OpenEXR (f32 RGB, the
//! `exr` crate, values as they are) and tone-mapped 8-bit sRGB PNG (the
//! `image` crate), with exposure given as Radiance's tools take it or
//! chosen automatically.
//!
//! For PNG, Radiance's RGB primaries (close to sRGB's) are used as they
//! are: each channel is multiplied by the exposure, clipped to [0, 1] and
//! encoded with the sRGB transfer curve.

use std::io::Write;
use std::path::Path;

use image::ImageEncoder;

use super::hdr::{read_hdr, write_hdr, HdrHeader};
use super::{Image, ImageError};
use crate::color::{bright, Color};

/// Writes `img` in the format named by `path`'s extension: `.hdr`, `.pic`
/// (Radiance RGBE, with the `header` lines), `.exr` (f32 RGB) or `.png`
/// (8-bit sRGB, with `exposure` as a multiplier or, if `None`, the
/// automatic one of [`auto_exposure`]). A path of `-` writes `.hdr` to
/// standard output, as rpict does. The extension is not case sensitive.
pub fn write_by_extension(
    path: &Path,
    img: &Image,
    header: &[String],
    exposure: Option<f64>,
) -> Result<(), ImageError> {
    if path.as_os_str() == "-" {
        let stdout = std::io::stdout().lock();
        return write_hdr(std::io::BufWriter::new(stdout), img, header);
    }
    let shown = path.display().to_string();
    let in_file = |error| ImageError::InFile {
        path: shown.clone(),
        error: Box::new(error),
    };
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .unwrap_or_default();
    let create =
        || -> Result<_, ImageError> { Ok(std::io::BufWriter::new(std::fs::File::create(path)?)) };
    match ext.as_str() {
        "hdr" | "pic" => write_hdr(create().map_err(in_file)?, img, header).map_err(in_file),
        "exr" => write_exr(path, img).map_err(in_file),
        "png" => write_png(create().map_err(in_file)?, img, exposure).map_err(in_file),
        _ => Err(ImageError::Extension(shown.clone())),
    }
}

/// Reads a Radiance picture file (see [`read_hdr`]).
pub fn read_hdr_file(path: &Path) -> Result<(Image, HdrHeader), ImageError> {
    let in_file = |error| ImageError::InFile {
        path: path.display().to_string(),
        error: Box::new(error),
    };
    let file = std::fs::File::open(path).map_err(|e| in_file(e.into()))?;
    read_hdr(std::io::BufReader::new(file)).map_err(in_file)
}

/// Writes `img` as an OpenEXR file with f32 R, G and B channels.
pub fn write_exr(path: &Path, img: &Image) -> Result<(), ImageError> {
    if img.width == 0 || img.height == 0 {
        return Err(ImageError::Exr("cannot write an empty picture".into()));
    }
    exr::prelude::write_rgb_file(path, img.width, img.height, |x, y| {
        let [r, g, b] = img.get(x, y);
        (r, g, b)
    })
    .map_err(|e| ImageError::Exr(e.to_string()))
}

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
