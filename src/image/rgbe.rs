//! Radiance's 4-byte RGBE pixels and their scanline encodings (color.c:
//! `setcolr`, `colr_color`, `fwritecolrs`, `freadcolrs`, `oldreadcolrs`).
//!
//! A scanline is stored one of three ways: new-style run-length encoding
//! (a `2 2 hi lo` marker, then each of the four bytes run-length coded
//! separately), flat (4 bytes a pixel), or old-style run-length encoding
//! (flat, where a pixel `1 1 1 n` repeats the previous pixel `n` times, `n`
//! shifted 8 bits more for each consecutive such pixel).

use std::io::{Read, Write};

/// One RGBE pixel: three mantissas and a shared exponent (Radiance's `COLR`).
pub type Rgbe = [u8; 4];

/// Exponent bias of the E byte (Radiance's `COLXS`).
const COLXS: i32 = 128;
/// Scanlines shorter than this, or longer than [`MAXELEN`], are stored flat.
const MINELEN: usize = 8;
/// Longest scanline the new-style encoding can mark.
pub(crate) const MAXELEN: usize = 0x7fff;
/// Shortest run the encoder codes as a run.
const MINRUN: usize = 4;

/// `(m, e)` with `d = m * 2^e`, `m` in [0.5, 1), for finite `d` > 0 (C's frexp).
fn frexp(d: f64) -> (f64, i32) {
    let bits = d.to_bits();
    let exp = ((bits >> 52) & 0x7ff) as i32;
    debug_assert!(
        exp != 0 && exp != 0x7ff,
        "frexp of a subnormal or non-finite"
    );
    let mantissa = f64::from_bits((bits & !(0x7ff << 52)) | (1022 << 52));
    (mantissa, exp - 1022)
}

/// A colour as RGBE (Radiance's `setcolr`): mantissas are truncated, as
/// Radiance does, and the reader adds half a unit back. Negative, NaN and
/// infinite components become 0; a colour whose largest component is at
/// most 1e-32 is black; one at or above 2^127 saturates.
pub fn to_rgbe(c: [f32; 3]) -> Rgbe {
    let c = c.map(|v| {
        if v.is_finite() && v > 0.0 {
            f64::from(v)
        } else {
            0.0
        }
    });
    let d = c[0].max(c[1]).max(c[2]);
    if d <= 1e-32 {
        return [0; 4];
    }
    let (m, e) = frexp(d);
    let (scale, e) = if e + COLXS > 255 {
        (256.0 / 2f64.powi(127), 127)
    } else {
        (m * 256.0 / d, e)
    };
    let byte = |v: f64| (v * scale).min(255.0) as u8;
    [byte(c[0]), byte(c[1]), byte(c[2]), (e + COLXS) as u8]
}

/// An RGBE pixel as a colour (Radiance's `colr_color`).
pub fn from_rgbe(p: Rgbe) -> [f32; 3] {
    if p[3] == 0 {
        return [0.0; 3];
    }
    let f = 2f64.powi(i32::from(p[3]) - (COLXS + 8));
    [0, 1, 2].map(|i| ((f64::from(p[i]) + 0.5) * f) as f32)
}

/// Writes one scanline: new-style run-length encoded when its length
/// allows, flat otherwise (as Radiance's `fwritecolrs`).
pub fn write_scanline<W: Write>(
    w: &mut W,
    line: &[Rgbe],
    buf: &mut Vec<u8>,
) -> std::io::Result<()> {
    buf.clear();
    let len = line.len();
    if !(MINELEN..=MAXELEN).contains(&len) {
        line.iter().for_each(|p| buf.extend_from_slice(p));
        return w.write_all(buf);
    }
    buf.extend_from_slice(&[2, 2, (len >> 8) as u8, (len & 0xff) as u8]);
    for i in 0..4 {
        encode_component(line, i, buf);
    }
    w.write_all(buf)
}

/// Run-length codes byte `i` of every pixel: runs of at least [`MINRUN`]
/// equal bytes as `128 + n, byte` (n up to 127), the rest as literal
/// chunks `n, bytes...` (n up to 128).
fn encode_component(line: &[Rgbe], i: usize, buf: &mut Vec<u8>) {
    let len = line.len();
    let run_at = |beg: usize| {
        let v = line[beg][i];
        let mut n = 1;
        while n < 127 && beg + n < len && line[beg + n][i] == v {
            n += 1;
        }
        n
    };
    let mut j = 0;
    while j < len {
        let mut beg = j;
        let mut cnt = 0;
        while beg < len {
            cnt = run_at(beg);
            if cnt >= MINRUN {
                break;
            }
            beg += cnt;
        }
        for chunk in line[j..beg].chunks(128) {
            buf.push(chunk.len() as u8);
            buf.extend(chunk.iter().map(|p| p[i]));
        }
        if beg < len {
            buf.extend_from_slice(&[128 + cnt as u8, line[beg][i]]);
            j = beg + cnt;
        } else {
            j = len;
        }
    }
}

/// What is wrong with a scanline being read.
#[derive(Debug, PartialEq)]
pub enum ScanlineError {
    /// The input ended inside the scanline.
    Truncated,
    /// The data cannot be a scanline; the text says why.
    Corrupt(&'static str),
}

fn read_byte<R: Read>(r: &mut R) -> Result<u8, ScanlineError> {
    let mut b = [0u8];
    match r.read_exact(&mut b) {
        Ok(()) => Ok(b[0]),
        Err(_) => Err(ScanlineError::Truncated),
    }
}

fn read_pixel<R: Read>(r: &mut R) -> Result<Rgbe, ScanlineError> {
    let mut p = [0u8; 4];
    r.read_exact(&mut p).map_err(|_| ScanlineError::Truncated)?;
    Ok(p)
}

/// Reads one scanline into `line` in any of the three encodings (as
/// Radiance's `freadcolrs`). `prev` is the last pixel of the previous
/// scanline, which an old-style run at the start of a line repeats.
pub fn read_scanline<R: Read>(
    r: &mut R,
    line: &mut [Rgbe],
    prev: Option<Rgbe>,
) -> Result<(), ScanlineError> {
    let len = line.len();
    if !(MINELEN..=MAXELEN).contains(&len) {
        return read_old(r, line, prev, None);
    }
    let first = read_pixel(r)?;
    if first[0] != 2 || first[1] != 2 || first[2] & 0x80 != 0 {
        return read_old(r, line, prev, Some(first));
    }
    if (usize::from(first[2]) << 8 | usize::from(first[3])) != len {
        return Err(ScanlineError::Corrupt("scanline length mismatch"));
    }
    for i in 0..4 {
        let mut j = 0;
        while j < len {
            let code = usize::from(read_byte(r)?);
            if code > 128 {
                let n = code & 127;
                let v = read_byte(r)?;
                if j + n > len {
                    return Err(ScanlineError::Corrupt("run overruns the scanline"));
                }
                line[j..j + n].iter_mut().for_each(|p| p[i] = v);
                j += n;
            } else {
                if j + code > len {
                    return Err(ScanlineError::Corrupt("literal overruns the scanline"));
                }
                for p in &mut line[j..j + code] {
                    p[i] = read_byte(r)?;
                }
                j += code;
            }
        }
    }
    Ok(())
}

/// Flat pixels with old-style runs (Radiance's `oldreadcolrs`); `pending`
/// is a pixel already read, to be taken first.
fn read_old<R: Read>(
    r: &mut R,
    line: &mut [Rgbe],
    mut prev: Option<Rgbe>,
    mut pending: Option<Rgbe>,
) -> Result<(), ScanlineError> {
    let (mut j, mut shift) = (0, 0u32);
    while j < line.len() {
        let p = match pending.take() {
            Some(p) => p,
            None => read_pixel(r)?,
        };
        if p[..3] == [1, 1, 1] {
            let last = prev.ok_or(ScanlineError::Corrupt("run with no pixel before it"))?;
            let count = if shift >= 48 {
                usize::MAX
            } else {
                usize::from(p[3]) << shift
            };
            let n = count.min(line.len() - j);
            line[j..j + n].iter_mut().for_each(|q| *q = last);
            j += n;
            shift += 8;
        } else {
            line[j] = p;
            prev = Some(p);
            j += 1;
            shift = 0;
        }
    }
    Ok(())
}
