//! Radiance `.hdr` pictures: the information header, the resolution line
//! and RGBE scanlines (Radiance's header.c, resolu.c and color.c).
//!
//! Written files are `#?RADIANCE`, `SOFTWARE=radfarm <version>`, the
//! caller's lines (such as `VIEW= ...`), `FORMAT=32-bit_rle_rgbe`, a blank
//! line, `-Y height +X width`, then run-length encoded scanlines, top first.

use std::io::{BufRead, Write};

use super::rgbe::{from_rgbe, read_scanline, to_rgbe, write_scanline, Rgbe, ScanlineError};
use super::{Image, ImageError};

/// The format of RGBE pictures (Radiance's `COLRFMT`).
pub const RGBE_FORMAT: &str = "32-bit_rle_rgbe";
/// Longest header line read before giving up (Radiance's `MAXLINE` is 2048).
const MAX_LINE: usize = 1 << 16;
/// Largest picture read, in pixels: refuses absurd resolution lines.
const MAX_PIXELS: usize = 1 << 28;

/// What a picture's header said.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct HdrHeader {
    /// The header's lines without the `#?` line and `FORMAT=`, in order.
    pub lines: Vec<String>,
    /// The `FORMAT=` value, if the header gave one.
    pub format: Option<String>,
    /// The product of all `EXPOSURE=` values (1 when none): the pixels hold
    /// radiance times this.
    pub exposure: f64,
}

/// Writes `img` as a Radiance picture. `header` lines go between
/// `SOFTWARE=` and `FORMAT=`; a line that is empty, holds a newline or is
/// itself a `FORMAT=` line is refused, since it would break the header; so
/// is an empty picture, which the resolution line cannot express.
pub fn write_hdr<W: Write>(mut w: W, img: &Image, header: &[String]) -> Result<(), ImageError> {
    assert_eq!(
        img.pixels.len(),
        img.width * img.height,
        "Image pixels do not match its size"
    );
    if img.width == 0 || img.height == 0 {
        return Err(ImageError::Resolution(format!(
            "-Y {} +X {}",
            img.height, img.width
        )));
    }
    if let Some(bad) = header
        .iter()
        .find(|l| l.trim().is_empty() || l.contains('\n') || l.starts_with("FORMAT="))
    {
        return Err(ImageError::HeaderLine(bad.clone()));
    }
    let mut text = format!(
        "#?RADIANCE\nSOFTWARE=radfarm {}\n",
        env!("CARGO_PKG_VERSION")
    );
    for line in header {
        text.push_str(line);
        text.push('\n');
    }
    text.push_str(&format!(
        "FORMAT={RGBE_FORMAT}\n\n-Y {} +X {}\n",
        img.height, img.width
    ));
    w.write_all(text.as_bytes())?;
    let (mut line, mut buf) = (Vec::with_capacity(img.width), Vec::new());
    for row in img.pixels.chunks(img.width) {
        line.clear();
        line.extend(row.iter().map(|&c| to_rgbe(c)));
        write_scanline(&mut w, &line, &mut buf)?;
    }
    w.flush()?;
    Ok(())
}

/// Reads one header line without its newline; `None` at end of input.
fn read_line<R: BufRead>(r: &mut R) -> Result<Option<String>, ImageError> {
    let mut bytes = Vec::new();
    let n = std::io::Read::take(&mut *r, MAX_LINE as u64).read_until(b'\n', &mut bytes)?;
    if n == 0 {
        return Ok(None);
    }
    if bytes.last() != Some(&b'\n') && n == MAX_LINE {
        return Err(ImageError::NotRadiance("header line too long".into()));
    }
    let text = String::from_utf8_lossy(&bytes);
    Ok(Some(text.trim_end_matches(['\n', '\r']).to_string()))
}

/// Reads the header up to its blank line.
pub fn read_header<R: BufRead>(r: &mut R) -> Result<HdrHeader, ImageError> {
    let first = read_line(r)?.unwrap_or_default();
    if !first.starts_with("#?") {
        return Err(ImageError::NotRadiance("no #? line at the start".into()));
    }
    let mut header = HdrHeader {
        exposure: 1.0,
        ..HdrHeader::default()
    };
    loop {
        let Some(line) = read_line(r)? else {
            return Err(ImageError::NotRadiance("the header has no end".into()));
        };
        if line.is_empty() {
            break;
        }
        if let Some(fmt) = line.strip_prefix("FORMAT=") {
            header.format = Some(fmt.trim().to_string());
            continue;
        }
        if let Some(value) = line.strip_prefix("EXPOSURE=") {
            let v: f64 = value
                .trim()
                .parse()
                .map_err(|_| ImageError::HeaderLine(line.clone()))?;
            header.exposure *= v;
        }
        header.lines.push(line);
    }
    match header.format.as_deref() {
        None | Some(RGBE_FORMAT) => Ok(header),
        Some(other) => Err(ImageError::Format(other.to_string())),
    }
}

/// Scanline order of a resolution line (Radiance's `RESOLU`).
#[derive(Clone, Copy, Debug, PartialEq)]
struct Resolution {
    width: usize,
    height: usize,
    /// Scanlines run along X (the line starts with Y).
    y_major: bool,
    x_decreasing: bool,
    y_decreasing: bool,
}

/// Parses any of the eight resolution lines, e.g. `-Y 480 +X 640`.
fn parse_resolution(line: &str) -> Option<Resolution> {
    let w: Vec<&str> = line.split_whitespace().collect();
    let [a, n1, b, n2] = w[..] else { return None };
    let axis = |s: &str| match s {
        "+X" | "-X" | "+Y" | "-Y" => Some((s.as_bytes()[1], s.starts_with('-'))),
        _ => None,
    };
    let ((ax1, dec1), (ax2, dec2)) = (axis(a)?, axis(b)?);
    let (n1, n2): (usize, usize) = (n1.parse().ok()?, n2.parse().ok()?);
    if ax1 == ax2 || n1 == 0 || n2 == 0 {
        return None;
    }
    let y_major = ax1 == b'Y';
    let (height, width, yd, xd) = if y_major {
        (n1, n2, dec1, dec2)
    } else {
        (n2, n1, dec2, dec1)
    };
    Some(Resolution {
        width,
        height,
        y_major,
        x_decreasing: xd,
        y_decreasing: yd,
    })
}

/// Reads a whole picture: header, resolution line (any orientation; the
/// image is turned to the standard one) and scanlines in new-style
/// run-length, flat or old-style run-length encoding.
pub fn read_hdr<R: BufRead>(mut r: R) -> Result<(Image, HdrHeader), ImageError> {
    let header = read_header(&mut r)?;
    let line = read_line(&mut r)?.unwrap_or_default();
    let res = parse_resolution(&line).ok_or_else(|| ImageError::Resolution(line.clone()))?;
    if res.width.saturating_mul(res.height) > MAX_PIXELS {
        return Err(ImageError::TooLarge {
            width: res.width,
            height: res.height,
        });
    }
    let (scanlen, nscans) = if res.y_major {
        (res.width, res.height)
    } else {
        (res.height, res.width)
    };
    // Grown a scanline at a time, so a truncated file fails before a
    // large allocation.
    let mut data: Vec<Rgbe> = Vec::new();
    for sc in 0..nscans {
        let prev = data.last().copied();
        data.resize(data.len() + scanlen, [0; 4]);
        let start = data.len() - scanlen;
        read_scanline(&mut r, &mut data[start..], prev).map_err(|e| match e {
            ScanlineError::Truncated => ImageError::Truncated {
                scanline: sc,
                scanlines: nscans,
            },
            ScanlineError::Corrupt(why) => ImageError::Corrupt {
                scanline: sc,
                reason: why,
            },
        })?;
    }
    let mut img = Image::new(res.width, res.height);
    for (k, &p) in data.iter().enumerate() {
        let (sc, si) = (k / scanlen, k % scanlen);
        let (mut x, mut y) = if res.y_major { (si, sc) } else { (sc, si) };
        if res.x_decreasing {
            x = res.width - 1 - x;
        }
        if res.y_decreasing {
            y = res.height - 1 - y;
        }
        // Radiance's y counts up from the bottom; our rows go down.
        img.set(x, res.height - 1 - y, from_rgbe(p));
    }
    Ok((img, header))
}
