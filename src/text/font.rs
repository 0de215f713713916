//! Radiance's polygonal fonts (font.c, font.h): a `.fnt` file is a list
//! of glyphs, each a character number (1 to 255), a vertex count and that
//! many `x y` pairs on a 0..255 grid, one closed polygon per glyph (a
//! glyph with holes joins them to the outline by seams). Words are read as
//! Radiance's `fgetval` reads them: white space separates words, `#`
//! starts a comment to the end of the line, a word of 64 or more
//! characters is no number. [`Glyph::contains`] is text.c's `inglyph`.

use super::TextError;
use crate::scene::Span;
use std::sync::Arc;

/// One character of a font (Radiance's `GLYPH`): its polygon and extent.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Glyph {
    /// The vertices, `[x, y]` on the 0..255 grid.
    pub verts: Box<[[u8; 2]]>,
    /// The extent as font.c keeps it: it starts at 128 on every side, so
    /// it always holds the grid's centre (a glyph with no vertex, a
    /// space, has all four at 128).
    pub left: u8,
    pub right: u8,
    pub top: u8,
    pub bottom: u8,
}

/// A loaded font (Radiance's `FONT`): up to 255 glyphs and the mean glyph
/// size over the glyphs with an area.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Font {
    /// The file name as given, for messages.
    pub name: Arc<str>,
    glyphs: Box<[Option<Glyph>]>,
    /// Mean width of the glyphs whose extent has a width and a height.
    pub mwidth: i16,
    /// Mean height of the same glyphs.
    pub mheight: i16,
}

/// One word as `fgetval(fp, 'i', ...)` sees it.
enum Word<'a> {
    End,
    NotInt(&'a str),
    Int(i32),
}

/// The words of a font file with their places.
struct Words<'a> {
    text: &'a str,
    at: usize,
    file: Arc<str>,
}

/// C's `isspace` in the C locale.
fn is_space(b: u8) -> bool {
    b == b' ' || (b'\t'..=b'\r').contains(&b)
}

/// The value of a word as `isint` and `atoi` take it (up to a NUL byte;
/// `atoi` is `strtol` cast to `int`), or `None` when it is no integer.
fn c_int(word: &str) -> Option<i32> {
    let w = word.split('\0').next().unwrap_or("");
    let digits = w.strip_prefix(['-', '+']).unwrap_or(w);
    if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    let v = digits.bytes().fold(0i128, |v, b| {
        (v * 10 + i128::from(b - b'0')).min(i128::from(i64::MAX) + 1)
    });
    let v = if w.starts_with('-') { -v } else { v };
    let long = v.clamp(i128::from(i64::MIN), i128::from(i64::MAX)) as i64;
    Some(long as i32)
}

impl<'a> Words<'a> {
    fn span(&self, at: usize) -> Span {
        let before = &self.text.as_bytes()[..at];
        let line = before.iter().filter(|&&b| b == b'\n').count() + 1;
        let start = before
            .iter()
            .rposition(|&b| b == b'\n')
            .map_or(0, |k| k + 1);
        let col = String::from_utf8_lossy(&before[start..]).chars().count() + 1;
        Span {
            file: self.file.clone(),
            line: line as u32,
            col: col as u32,
        }
    }

    /// The next word and where it starts.
    fn next(&mut self) -> (Word<'a>, usize) {
        let b = self.text.as_bytes();
        loop {
            while self.at < b.len() && is_space(b[self.at]) {
                self.at += 1;
            }
            if self.at < b.len() && b[self.at] == b'#' {
                while self.at < b.len() && b[self.at] != b'\n' {
                    self.at += 1;
                }
                continue;
            }
            break;
        }
        let start = self.at;
        if start == b.len() {
            return (Word::End, start);
        }
        while self.at < b.len() && !is_space(b[self.at]) && b[self.at] != b'#' {
            self.at += 1;
        }
        // Words are cut at ASCII bytes, so this is a whole `str`.
        let word = &self.text[start..self.at];
        if self.at - start >= 64 {
            return (Word::NotInt(word), start);
        }
        match c_int(word) {
            Some(v) => (Word::Int(v), start),
            None => (Word::NotInt(word), start),
        }
    }
}

/// What a number that is not one is, for messages.
fn found(w: &Word) -> String {
    match w {
        Word::End => "end of file".into(),
        Word::NotInt(s) => format!("\"{s}\""),
        Word::Int(v) => v.to_string(),
    }
}

impl Font {
    /// Read a font file's text, as font.c's `getfont` does; `file` names
    /// it in errors.
    pub fn parse(text: &str, file: &str) -> Result<Font, TextError> {
        let file: Arc<str> = Arc::from(file);
        let mut words = Words {
            text,
            at: 0,
            file: file.clone(),
        };
        let mut glyphs: Vec<Option<Glyph>> = vec![None; 256];
        let (mut wsum, mut hsum, mut ngly) = (0u32, 0u32, 0u32);
        loop {
            let (w, at) = words.next();
            let gn = match w {
                Word::End => break,
                Word::NotInt(word) => {
                    let word = word.to_string();
                    return Err(TextError::NonInteger {
                        at: words.span(at),
                        word,
                    });
                }
                Word::Int(v) => v,
            };
            let glyph_at = words.span(at);
            if !(1..=255).contains(&gn) {
                return Err(TextError::IllegalGlyph {
                    at: glyph_at,
                    glyph: gn,
                });
            }
            if glyphs[gn as usize].is_some() {
                return Err(TextError::DuplicateGlyph {
                    at: glyph_at,
                    glyph: gn,
                });
            }
            let (w, at) = words.next();
            let nv = match w {
                Word::Int(v) if (0..=32000).contains(&v) => v as usize,
                w => {
                    let found = found(&w);
                    return Err(TextError::BadVertexCount {
                        at: words.span(at),
                        glyph: gn,
                        found,
                    });
                }
            };
            let g = read_glyph(&mut words, gn, nv)?;
            if g.right > g.left && g.top > g.bottom {
                ngly += 1;
                wsum += u32::from(g.right - g.left);
                hsum += u32::from(g.top - g.bottom);
            }
            glyphs[gn as usize] = Some(g);
        }
        let (mwidth, mheight) = match ngly {
            0 => (0, 0),
            n => ((wsum / n) as i16, (hsum / n) as i16),
        };
        Ok(Font {
            name: file,
            glyphs: glyphs.into_boxed_slice(),
            mwidth,
            mheight,
        })
    }

    /// The glyph for byte `c` (none for 0 or a character the font lacks).
    #[inline]
    pub fn glyph(&self, c: u8) -> Option<&Glyph> {
        self.glyphs[c as usize].as_ref()
    }
}

/// The `nv` vertices of glyph `gn`, keeping font.c's extent.
fn read_glyph(words: &mut Words, gn: i32, nv: usize) -> Result<Glyph, TextError> {
    let mut verts = Vec::with_capacity(nv);
    let (mut left, mut right, mut top, mut bottom) = (128u8, 128u8, 128u8, 128u8);
    for _ in 0..nv {
        let mut xy = [0u8; 2];
        for v in &mut xy {
            let (w, at) = words.next();
            *v = match w {
                Word::Int(v) if (0..=255).contains(&v) => v as u8,
                w => {
                    let found = found(&w);
                    return Err(TextError::BadVertex {
                        at: words.span(at),
                        glyph: gn,
                        found,
                    });
                }
            };
        }
        left = left.min(xy[0]);
        right = right.max(xy[0]);
        bottom = bottom.min(xy[1]);
        top = top.max(xy[1]);
        verts.push(xy);
    }
    Ok(Glyph {
        verts: verts.into_boxed_slice(),
        left,
        right,
        top,
        bottom,
    })
}

impl Glyph {
    /// Is `(x, y)`, on the glyph grid (0 to 255), inside the polygon?
    /// text.c's `inglyph`: outside the extent of the grid cell the point
    /// is in is outside; else edges are counted that cross the ray from
    /// the point towards +x, with the cell's centre standing in for the
    /// point where an edge lies wholly to one side (so no comparison is
    /// ever equal), and the point itself where the edge straddles it.
    pub fn contains(&self, x: f64, y: f64) -> bool {
        let (xc, yc) = (x as i32, y as i32);
        if i32::from(self.left) > xc
            || i32::from(self.right) <= xc
            || i32::from(self.bottom) > yc
            || i32::from(self.top) <= yc
        {
            return false;
        }
        // Twice the cell's centre, in integers.
        let (x2, y2) = (xc << 1 | 1, yc << 1 | 1);
        let Some(&last) = self.verts.last() else {
            return false;
        };
        let mut p0 = last;
        let mut crossings = 0u32;
        for &p1 in self.verts.iter() {
            let [x0, y0] = p0.map(i32::from);
            let [x1, y1] = p1.map(i32::from);
            if (y0 << 1 > y2) != (y1 << 1 > y2) {
                let right0 = x0 << 1 > x2;
                let right1 = x1 << 1 > x2;
                if right0 && right1 {
                    crossings += 1;
                } else if right0 || right1 {
                    let side = (f64::from(y0) - y) * (f64::from(x1) - x)
                        > (f64::from(x0) - x) * (f64::from(y1) - y);
                    crossings += u32::from((y1 > y0) != side);
                }
            }
            p0 = p1;
        }
        crossings & 1 == 1
    }
}
