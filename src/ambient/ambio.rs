//! Radiance's ambient files (`-af`; ambio.c, ambient.c's `initambfile`):
//! a text header (`#?RADIANCE`, the command line with the ambient options,
//! `SOFTWARE=`, `CAPDATE=`/`GMT=`, `WAVELENGTH_SPLITS=`, `NCOMP=3`,
//! `FORMAT=Radiance_ambval`, a blank line), the 2-byte magic number, then
//! 67-byte portable records: level (1 byte), weight, position (3), normal
//! and u direction as 4-byte direction codes, radii (2), position and
//! direction gradients (2 each), corral flags (4 bytes), and the value as
//! an RGBE colour. Numbers are big-endian; each float is a 4-byte signed
//! mantissa (of 2³¹−1) and a signed exponent byte (portio.c's `putflt`).
//! Radiance 6 (magic 561) puts the colour last; Radiance 5 (magic 559)
//! put it after the u direction. Both are read; 561 is written.

use super::dircode::{decode_dir, encode_dir};
use super::params::AmbientParams;
use super::record::AmbientRecord;
use super::AmbientError;
use crate::color::Color;
use crate::image::rgbe::{from_rgbe, to_rgbe};
use std::io::{BufWriter, Read, Seek, SeekFrom, Write};

/// Bytes in one portable record (`AMBVALSIZ`).
pub const RECORD_SIZE: usize = 67;
/// Radiance 6's magic number (`AMBMAGIC`).
pub const MAGIC: u16 = 561;
/// Radiance 5's magic number, colour stored after the u direction.
pub const MAGIC_V5: u16 = 559;
/// The format line's value (`AMBFMT`).
pub const FORMAT: &str = "Radiance_ambval";

/// An ambient file as read.
#[derive(Clone, Debug, Default)]
pub struct AmbientFile {
    /// The header text (every line before the blank line).
    pub header: String,
    /// The valid records, in file order.
    pub records: Vec<AmbientRecord>,
    /// Records dropped at the end: truncated or failing the validity check.
    pub dropped: usize,
}

/// `(m, e)` with `v = m * 2^e`, `0.5 <= |m| < 1` (C's `frexp`); (0, 0) for 0.
fn frexp(v: f64) -> (f64, i32) {
    if v == 0.0 || !v.is_finite() {
        return (v, 0);
    }
    let (v, bias) = if v.abs() < f64::MIN_POSITIVE {
        (v * 2f64.powi(54), -54)
    } else {
        (v, 0)
    };
    let bits = v.to_bits();
    let exp = ((bits >> 52) & 0x7ff) as i32 - 1022;
    let m = f64::from_bits((bits & !(0x7ff << 52)) | (1022 << 52));
    (m, exp + bias)
}

/// Portable float (`putflt`).
fn put_flt(out: &mut Vec<u8>, f: f64) {
    let (m, e) = frexp(f);
    let (mut m, mut e) = ((m * f64::from(0x7fff_ffff)) as i64, e);
    if e > 127 {
        m = if m > 0 { 0x7fff_ffff } else { -0x7fff_ffff };
        e = 127;
    } else if e < -128 {
        m = 0;
        e = 0;
    }
    out.extend_from_slice(&(m as i32).to_be_bytes());
    out.push(e as i8 as u8);
}

/// Portable float (`getflt`).
fn get_flt(b: &[u8]) -> f64 {
    let l = i32::from_be_bytes([b[0], b[1], b[2], b[3]]);
    if l == 0 {
        return 0.0;
    }
    let d = (f64::from(l) + 0.5 - f64::from(u8::from(l < 0))) / f64::from(0x7fff_ffff);
    d * 2f64.powi(i32::from(b[4] as i8))
}

/// A record in the portable layout of Radiance 6.
pub(crate) fn encode_record(r: &AmbientRecord) -> [u8; RECORD_SIZE] {
    let mut out = Vec::with_capacity(RECORD_SIZE);
    out.push(r.level.min(255) as u8);
    put_flt(&mut out, r.weight);
    r.pos.to_array().iter().for_each(|&c| put_flt(&mut out, c));
    out.extend_from_slice(&encode_dir(r.normal).to_be_bytes());
    out.extend_from_slice(&encode_dir(r.up).to_be_bytes());
    for v in r.radii.iter().chain(&r.pos_gradient).chain(&r.dir_gradient) {
        put_flt(&mut out, *v);
    }
    out.extend_from_slice(&r.corral.to_be_bytes());
    out.extend_from_slice(&to_rgbe(r.value.as_vec3().to_array()));
    out.try_into().expect("67 bytes")
}

/// A record from either portable layout; `None` when it fails the check.
pub(crate) fn decode_record(b: &[u8; RECORD_SIZE], magic: u16) -> Option<AmbientRecord> {
    let flt = |at: usize| get_flt(&b[at..at + 5]);
    let int = |at: usize| i32::from_be_bytes([b[at], b[at + 1], b[at + 2], b[at + 3]]);
    let (colour_at, rest) = if magic == MAGIC_V5 {
        (29, 33)
    } else {
        (63, 29)
    };
    let c = from_rgbe([
        b[colour_at],
        b[colour_at + 1],
        b[colour_at + 2],
        b[colour_at + 3],
    ]);
    let mut normal = decode_dir(int(21));
    let mut up = decode_dir(int(25));
    // Direction codes are accurate to 1e-4; make the frame exact again.
    up = (up - normal * normal.dot(up)).normalize_or_zero();
    normal = normal.normalize_or_zero();
    let rec = AmbientRecord {
        pos: glam::DVec3::new(flt(6), flt(11), flt(16)),
        normal,
        up,
        level: u32::from(b[0]),
        weight: flt(1),
        radii: [flt(rest), flt(rest + 5)],
        value: Color::new(f64::from(c[0]), f64::from(c[1]), f64::from(c[2])),
        pos_gradient: [flt(rest + 10), flt(rest + 15)],
        dir_gradient: [flt(rest + 20), flt(rest + 25)],
        corral: int(rest + 30) as u32,
    };
    rec.validate().is_ok().then_some(rec)
}

/// The header lines Radiance writes, for our options.
fn header_text(params: &AmbientParams, scene: &str) -> String {
    let now = std::time::SystemTime::now()
        .duration_since(std::time::UNIX_EPOCH)
        .map(|d| d.as_secs() as i64)
        .unwrap_or(0);
    let t = capdate(now);
    format!(
        "#?RADIANCE\nrender {} {scene}\nSOFTWARE= radfarm {}\nCAPDATE= {t}\nGMT= {t}\n\
         WAVELENGTH_SPLITS= 780 588 480 380\nNCOMP=3\nFORMAT={FORMAT}\n\n",
        params.header_options(),
        env!("CARGO_PKG_VERSION"),
    )
}

/// `YYYY:MM:DD HH:MM:SS` (UTC) of a Unix time, as Radiance's `fputnow`.
fn capdate(secs: i64) -> String {
    let (days, rem) = (secs.div_euclid(86_400), secs.rem_euclid(86_400));
    let z = days + 719_468;
    let era = z.div_euclid(146_097);
    let doe = z - era * 146_097;
    let yoe = (doe - doe / 1460 + doe / 36_524 - doe / 146_096) / 365;
    let doy = doe - (365 * yoe + yoe / 4 - yoe / 100);
    let mp = (5 * doy + 2) / 153;
    let d = doy - (153 * mp + 2) / 5 + 1;
    let m = if mp < 10 { mp + 3 } else { mp - 9 };
    let y = yoe + era * 400 + i64::from(m <= 2);
    format!(
        "{y:04}:{m:02}:{d:02} {:02}:{:02}:{:02}",
        rem / 3600,
        rem / 60 % 60,
        rem % 60
    )
}

fn io_err(path: &str) -> impl Fn(std::io::Error) -> AmbientError + '_ {
    move |source| AmbientError::Io {
        path: path.to_string(),
        source,
    }
}

fn bad(path: &str, reason: impl Into<String>) -> AmbientError {
    AmbientError::BadFile {
        path: path.to_string(),
        reason: reason.into(),
    }
}

/// Splits a file into header, magic number and the offset of the first
/// record, checking `FORMAT=` and `NCOMP=`.
fn parse_header<'a>(path: &str, data: &'a [u8]) -> Result<(&'a str, u16, usize), AmbientError> {
    let end = data
        .windows(2)
        .position(|w| w == b"\n\n")
        .ok_or_else(|| bad(path, "no end of header"))?;
    let header =
        std::str::from_utf8(&data[..end + 1]).map_err(|_| bad(path, "header is not text"))?;
    let mut format_ok = false;
    for line in header.lines() {
        if let Some(f) = line.strip_prefix("FORMAT=") {
            if f.trim() != FORMAT {
                return Err(bad(
                    path,
                    format!("format \"{}\" is not {FORMAT}", f.trim()),
                ));
            }
            format_ok = true;
        } else if let Some(n) = line.strip_prefix("NCOMP=") {
            if n.trim() != "3" {
                return Err(bad(
                    path,
                    format!("{} colour components (only 3 supported)", n.trim()),
                ));
            }
        }
    }
    if !format_ok {
        return Err(bad(path, format!("no FORMAT={FORMAT} line")));
    }
    let at = end + 2;
    let m = data
        .get(at..at + 2)
        .ok_or_else(|| bad(path, "no magic number"))?;
    let magic = u16::from_be_bytes([m[0], m[1]]);
    if magic != MAGIC && magic != MAGIC_V5 {
        return Err(bad(
            path,
            format!("magic number {magic}, expected {MAGIC} or {MAGIC_V5}"),
        ));
    }
    Ok((header, magic, at + 2))
}

/// Reads an ambient file. A truncated last record, or records from the
/// first one that fails the validity check on, are dropped with a
/// warning (as Radiance's `setambient` ignores them); a bad header is an
/// error.
pub fn read_ambient_file(path: &str) -> Result<AmbientFile, AmbientError> {
    let data = std::fs::read(path).map_err(io_err(path))?;
    let (header, magic, start) = parse_header(path, &data)?;
    let mut records = Vec::with_capacity((data.len() - start) / RECORD_SIZE);
    let mut chunks = data[start..].chunks(RECORD_SIZE);
    let mut dropped = 0;
    for chunk in chunks.by_ref() {
        let rec = <&[u8; RECORD_SIZE]>::try_from(chunk)
            .ok()
            .and_then(|b| decode_record(b, magic));
        match rec {
            Some(r) => records.push(r),
            None => {
                dropped = 1;
                break;
            }
        }
    }
    dropped += chunks.count();
    if dropped > 0 {
        tracing::warn!(
            "ignoring last {dropped} values in ambient file \"{path}\" (truncated or corrupted)"
        );
    }
    Ok(AmbientFile {
        header: header.to_string(),
        records,
        dropped,
    })
}

/// Writes a whole ambient file: header for `params` and `scene`, magic
/// number, records.
pub fn write_ambient_file(
    path: &str,
    params: &AmbientParams,
    scene: &str,
    records: &[AmbientRecord],
) -> Result<(), AmbientError> {
    let mut w = AmbientFileWriter::create(path, params, scene)?;
    records.iter().try_for_each(|r| w.write(r))?;
    w.flush()
}

/// Appends records to an ambient file as they are made (Radiance's
/// `avsave` and `ambsync`), e.g. from the cache's subscriber.
pub struct AmbientFileWriter {
    out: BufWriter<std::fs::File>,
    path: String,
}

impl AmbientFileWriter {
    /// Creates (or replaces) a file and writes its header and magic number.
    pub fn create(path: &str, params: &AmbientParams, scene: &str) -> Result<Self, AmbientError> {
        let f = std::fs::File::create(path).map_err(io_err(path))?;
        let mut out = BufWriter::new(f);
        out.write_all(header_text(params, scene).as_bytes())
            .map_err(io_err(path))?;
        out.write_all(&MAGIC.to_be_bytes()).map_err(io_err(path))?;
        Ok(AmbientFileWriter {
            out,
            path: path.to_string(),
        })
    }

    /// Opens an existing Radiance 6 file to append to, after checking its
    /// header; a partial last record is cut off first.
    pub fn append(path: &str) -> Result<Self, AmbientError> {
        let mut f = std::fs::OpenOptions::new()
            .read(true)
            .write(true)
            .open(path)
            .map_err(io_err(path))?;
        let mut data = Vec::new();
        f.read_to_end(&mut data).map_err(io_err(path))?;
        let (_, magic, start) = parse_header(path, &data)?;
        if magic != MAGIC {
            return Err(bad(path, "cannot append to a Radiance 5 ambient file"));
        }
        let whole = start + (data.len() - start) / RECORD_SIZE * RECORD_SIZE;
        f.set_len(whole as u64).map_err(io_err(path))?;
        f.seek(SeekFrom::Start(whole as u64))
            .map_err(io_err(path))?;
        Ok(AmbientFileWriter {
            out: BufWriter::new(f),
            path: path.to_string(),
        })
    }

    /// Writes one record.
    pub fn write(&mut self, r: &AmbientRecord) -> Result<(), AmbientError> {
        self.out
            .write_all(&encode_record(r))
            .map_err(io_err(&self.path))
    }

    /// Flushes what was written to the file.
    pub fn flush(&mut self) -> Result<(), AmbientError> {
        self.out.flush().map_err(io_err(&self.path))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ambient::record::sample_record;

    #[test]
    fn portable_floats_as_portio() {
        for v in [0.0, 1.0, -1.0, 0.5, 3.25e-7, -1234.5678, 1e30, 1e-30] {
            let mut b = Vec::new();
            put_flt(&mut b, v);
            assert_eq!(b.len(), 5);
            let back = get_flt(&b);
            assert!((back - v).abs() <= v.abs() * 1e-9, "{v} -> {back}");
        }
        // 1.0 = 0.5 * 2^1: mantissa 0x3fffffff, exponent 1 (as in rtrace's files).
        let mut b = Vec::new();
        put_flt(&mut b, 1.0);
        assert_eq!(b, [0x3f, 0xff, 0xff, 0xff, 0x01]);
        assert_eq!(capdate(0), "1970:01:01 00:00:00");
        assert_eq!(capdate(1_797_000_000), "2026:12:11 14:40:00");
        assert_eq!(capdate(951_782_400), "2000:02:29 00:00:00");
    }

    #[test]
    fn append_cuts_a_partial_record_then_adds() {
        let dir = tempfile::tempdir().unwrap();
        let path = dir.path().join("a.amb");
        let path = path.to_str().unwrap();
        let r = sample_record();
        write_ambient_file(path, &AmbientParams::default(), "s", &[r, r, r]).unwrap();
        let data = std::fs::read(path).unwrap();
        std::fs::write(path, &data[..data.len() - 30]).unwrap();
        let mut w = AmbientFileWriter::append(path).unwrap();
        w.write(&AmbientRecord {
            level: 2,
            weight: 0.25,
            ..r
        })
        .unwrap();
        w.flush().unwrap();
        drop(w);
        let f = read_ambient_file(path).unwrap();
        assert_eq!((f.records.len(), f.dropped), (3, 0));
        assert_eq!(f.records[2].level, 2);
    }
}
