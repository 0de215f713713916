//! A picture as data: the three 2-D arrays, one per channel, that
//! `colorpict` and `mixpict` interpolate (Radiance's `getpict` in data.c).
//!
//! As Radiance lays it out, dimension 1 is the picture's y (rows from the
//! bottom, `yres` points) and dimension 2 its x (`xres` points). Both start
//! at 0; the shorter side, in units of the pixel aspect (`PIXASPECT=`
//! header lines, multiplied), spans 0 to 1 and the longer one its ratio to
//! it. The pixels are the grid points, so the picture's first and last
//! pixels sit on 0 and on the end of each range. Values are the pixels as
//! stored, without the header's `EXPOSURE=`. Any of the eight scanline
//! orders is read. Like Radiance 6's getpict, only RGBE pictures are data
//! (`FORMAT=32-bit_rle_rgbe`, or no format line): an XYZE one is refused
//! (Radiance 5 took its X, Y, Z as red, green, blue).

use super::{DataArray, DataError, Dim};
use crate::image::hdr::RGBE_FORMAT;
use crate::image::{read_hdr, HdrHeader, Image, ImageError};
use std::path::Path;

/// Radiance's `FTINY`: a smaller pixel aspect is no picture.
const FTINY: f64 = 1e-6;

/// A picture's channels as data arrays (Radiance's three `DATARRAY`s of
/// type `RED`, `GRN`, `BLU`).
#[derive(Clone, Debug, PartialEq)]
pub struct Picture {
    /// Red, green and blue, each over (y, x).
    pub channels: [DataArray; 3],
}

impl Picture {
    /// Channel `channel` (0 to 2) at picture coordinates (`x`, `y`), what
    /// `colorpict`'s `vx` and `vy` give: Radiance's `datavalue` at (y, x).
    pub fn value(&self, channel: usize, x: f64, y: f64) -> f64 {
        self.channels[channel].value(&[y, x])
    }

    /// The x and y ranges: the coordinates of the last column and row.
    pub fn size(&self) -> (f64, f64) {
        let end = |d: &Dim| match d {
            Dim::Regular { org, siz, .. } => f64::from(*org) + f64::from(*siz),
            Dim::Explicit { points } => f64::from(points[points.len() - 1]),
        };
        let dims = self.channels[0].dims();
        (end(&dims[1]), end(&dims[0]))
    }
}

/// Reads the picture at `path` (`.hdr`, `.pic`, whatever its name) as
/// data; a file that is not a Radiance RGBE picture is an error naming it.
pub fn read_pict(path: &Path) -> Result<Picture, DataError> {
    let file = path.display().to_string();
    let bytes = std::fs::read(path).map_err(|error| DataError::Io {
        file: file.clone(),
        error,
    })?;
    parse_pict(&bytes, &file)
}

/// A picture's bytes (as a scene bundle carries them) as data; `file`
/// names it in errors.
pub fn parse_pict(bytes: &[u8], file: &str) -> Result<Picture, DataError> {
    let (img, header) = read_hdr(bytes).map_err(|e| DataError::NotPicture {
        file: file.to_string(),
        reason: match e {
            ImageError::Format(f) => {
                format!("its format is \"{f}\"; Radiance reads only {RGBE_FORMAT} as data")
            }
            e => e.to_string(),
        },
    })?;
    pict_from_image(&img, &header, file)
}

/// C's `atof`: the longest number at the start of `s` (after white
/// space), or 0.
fn atof(s: &str) -> f64 {
    let s = s.trim_start_matches([' ', '\t', '\n', '\x0b', '\x0c', '\r']);
    (1..=s.len())
        .rev()
        .filter(|&n| s.is_char_boundary(n) && super::words::is_flt(&s[..n]))
        .find_map(|n| s[..n].parse().ok())
        .unwrap_or(0.0)
}

/// The arrays of a picture already read (`file` names it in errors).
pub fn pict_from_image(img: &Image, header: &HdrHeader, file: &str) -> Result<Picture, DataError> {
    let not = |reason: String| DataError::NotPicture {
        file: file.to_string(),
        reason,
    };
    let aspect: f64 = header
        .lines
        .iter()
        .filter_map(|l| l.strip_prefix("PIXASPECT="))
        .map(atof)
        .product();
    if aspect <= FTINY {
        return Err(not(format!("pixel aspect {aspect} in its header")));
    }
    let (xr, yr) = (img.width, img.height);
    if xr < 2 || yr < 2 {
        return Err(not(format!(
            "{xr}x{yr} pixels; data needs at least 2 each way"
        )));
    }
    let (ysiz, xsiz) = if xr as f64 <= yr as f64 * aspect {
        (aspect * yr as f64 / xr as f64, 1.0)
    } else {
        (1.0, xr as f64 / yr as f64 / aspect)
    };
    let dims = vec![
        Dim::Regular {
            org: 0.0,
            siz: ysiz as f32,
            ne: yr,
        },
        Dim::Regular {
            org: 0.0,
            siz: xsiz as f32,
            ne: xr,
        },
    ];
    let channel = |c: usize| {
        let mut v = Vec::with_capacity(xr * yr);
        // Rows from the bottom; the image's rows run from the top.
        for y in 0..yr {
            v.extend((0..xr).map(|x| img.get(x, yr - 1 - y)[c]));
        }
        DataArray::new(dims.clone(), v)
    };
    Ok(Picture {
        channels: [channel(0), channel(1), channel(2)],
    })
}
