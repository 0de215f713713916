//! A text primitive set up once and asked per ray (text.c's `gettext`,
//! `intext` and `do_text`). Argument layouts, as text.c reads them:
//!
//! ```text
//! mod brighttext id            mod colortext id           mod mixtext id
//! 2 fontfile textfile          2 fontfile textfile        4 foremod backmod fontfile textfile
//!  or N+2 fontfile . words      or N+2 fontfile . words    or N+4 foremod backmod fontfile . words
//! 0                            0                          0
//! 11+ Ox Oy Oz Rx Ry Rz        15+ Ox Oy Oz Rx Ry Rz      9+ Ox Oy Oz Rx Ry Rz
//!     Dx Dy Dz fore back           Dx Dy Dz fr fg fb          Dx Dy Dz [spacing]
//!     [spacing]                    br bg bb [spacing]
//! ```
//!
//! `O` is the top left corner of the text, `R` one character cell to the
//! right, `D` one line down. With more than one word after the font
//! file, the word in the text file's place is skipped and the words are
//! one line, joined by single spaces. Spacing: absent is fixed spacing
//! (a cell per character); present, a character's advance along `R` is
//! `mwidth + 255 |spacing|` grid units, and a negative spacing packs the
//! glyphs by their extents (`-spacing` cells apart), a positive one
//! spaces them proportionally (`spacing` cells apart on average), and
//! one that is 0 in whole 255ths keeps the fixed spacing of the cells.
//! radfarm refuses real arguments past the spacing, which Radiance would
//! leave unread.

use super::font::Font;
use super::spacing::{self, Spacing};
use super::TextError;
use crate::color::Color;
use crate::scene::{PrimType, Primitive, Span};
use glam::DVec3;
use std::sync::Arc;

/// Radiance's `FTINY`.
const FTINY: f64 = 1e-6;

/// The primitive a text pattern comes from, for its errors.
#[derive(Clone, Debug, PartialEq)]
pub struct Site {
    /// Where the primitive starts.
    pub at: Span,
    /// `brighttext`, `colortext` or `mixtext` (any other is refused).
    pub ptype: PrimType,
    /// The primitive's identifier.
    pub name: String,
}

impl Site {
    /// The site of a primitive read from a scene.
    pub fn of(p: &Primitive) -> Site {
        Site {
            at: p.span.clone(),
            ptype: p.ptype,
            name: p.name.clone(),
        }
    }

    fn wrong(&self, what: &'static str, found: usize, expected: &'static str) -> TextError {
        TextError::WrongCount {
            at: self.at.clone(),
            what,
            ptype: self.ptype,
            name: self.name.clone(),
            found,
            expected,
        }
    }
}

/// Where the text comes from.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum TextSource {
    /// A file, looked up along `RAYPATH`; [`text_file_lines`] splits it.
    File(String),
    /// One line given in the arguments.
    Line(String),
}

/// A text primitive's string arguments.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct TextArgs {
    /// mixtext's foreground and background modifiers.
    pub modifiers: Option<(String, String)>,
    /// The font file, looked up along `RAYPATH`.
    pub font_file: String,
    pub text: TextSource,
}

impl TextArgs {
    /// Read the string arguments of `site`'s type.
    pub fn parse(site: &Site, sargs: &[String]) -> Result<TextArgs, TextError> {
        let first = match site.ptype {
            PrimType::Mixtext => 2,
            PrimType::Brighttext | PrimType::Colortext => 0,
            _ => return Err(not_text(site)),
        };
        if sargs.len() < first + 2 {
            let expected = if first == 2 {
                "at least 4"
            } else {
                "at least 2"
            };
            return Err(site.wrong("string arguments", sargs.len(), expected));
        }
        let modifiers = (first == 2).then(|| (sargs[0].clone(), sargs[1].clone()));
        let text = match &sargs[first + 1..] {
            [file] => TextSource::File(file.clone()),
            [_, words @ ..] => TextSource::Line(words.join(" ")),
            [] => unreachable!("counted above"),
        };
        Ok(TextArgs {
            modifiers,
            font_file: sargs[first].clone(),
            text,
        })
    }
}

fn not_text(site: &Site) -> TextError {
    TextError::NotText {
        at: site.at.clone(),
        ptype: site.ptype,
        name: site.name.clone(),
    }
}

/// The lines of a text file as text.c reads them with `fgets` into 512
/// bytes: a line longer than 511 bytes goes on as the next line, the
/// newline is dropped, and a line ends at a NUL byte.
pub fn text_file_lines(text: &[u8]) -> Vec<Vec<u8>> {
    let mut lines = Vec::new();
    let mut rest = text;
    while !rest.is_empty() {
        let mut n = rest
            .iter()
            .take(511)
            .position(|&b| b == b'\n')
            .map_or(rest.len().min(511), |k| k + 1);
        let chunk = &rest[..n];
        rest = &rest[n..];
        n = chunk.iter().position(|&b| b == 0).unwrap_or(chunk.len());
        let mut line = &chunk[..n];
        if n == chunk.len() {
            line = line.strip_suffix(b"\n").unwrap_or(line);
        }
        lines.push(line.to_vec());
    }
    lines
}

/// What a text primitive gives inside and outside its glyphs.
#[derive(Clone, Debug, PartialEq)]
pub enum TextKind {
    /// brighttext: the pattern's colour is scaled by one of two brightnesses.
    Bright { fore: f64, back: f64 },
    /// colortext: the pattern's colour is multiplied by one of two colours.
    Color { fore: Color, back: Color },
    /// mixtext: one of two modifiers shades the surface (`void` is none).
    Mix { fore: String, back: String },
}

/// The value of a text primitive at a point.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum TextValue<'a> {
    /// brighttext's factor for the pattern's colour (`scalecolor`).
    Bright(f64),
    /// colortext's colour to multiply the pattern's by (`multcolor`).
    Color(Color),
    /// The modifier's name, `None` for `void`.
    Modifier(Option<&'a str>),
}

/// One line of text with its spacing (text.c's `TLINE`).
#[derive(Clone, Debug)]
struct TextLine {
    chars: Box<[u8]>,
    steps: Box<[i16]>,
    width: i32,
}

/// A text primitive, ready for [`TextPattern::inside`] (text.c's `TEXT`).
#[derive(Clone, Debug)]
pub struct TextPattern {
    pub kind: TextKind,
    origin: DVec3,
    /// Dual vectors of `R` and `D` in their plane: `p · right` counts
    /// cells along `R`, `p · down` lines along `D`.
    right: DVec3,
    down: DVec3,
    /// Glyph grid units per cell along `R`.
    advance: f64,
    font: Arc<Font>,
    lines: Box<[TextLine]>,
}

/// C's cross product (`fcross`), term by term.
fn cross(a: DVec3, b: DVec3) -> DVec3 {
    DVec3::new(
        a.y * b.z - a.z * b.y,
        a.z * b.x - a.x * b.z,
        a.x * b.y - a.y * b.x,
    )
}

/// C's `DOT`, summed left to right.
fn dot(a: DVec3, b: DVec3) -> f64 {
    a.x * b.x + a.y * b.y + a.z * b.z
}

impl TextPattern {
    /// Set up `site`'s text pattern from its string arguments, its font,
    /// its lines (the one of [`TextSource::Line`], or
    /// [`text_file_lines`] of the file) and its real arguments. A line
    /// ends at a NUL byte, as in C.
    pub fn new(
        site: &Site,
        args: &TextArgs,
        font: Arc<Font>,
        lines: Vec<Vec<u8>>,
        rargs: &[f64],
    ) -> Result<TextPattern, TextError> {
        let (nspacing, expected) = match site.ptype {
            PrimType::Brighttext => (11, "11 or 12"),
            PrimType::Colortext => (15, "15 or 16"),
            PrimType::Mixtext => (9, "9 or 10"),
            _ => return Err(not_text(site)),
        };
        if rargs.len() < nspacing || rargs.len() > nspacing + 1 {
            return Err(site.wrong("real arguments", rargs.len(), expected));
        }
        let v = |k: usize| DVec3::new(rargs[k], rargs[k + 1], rargs[k + 2]);
        let (r, d) = (v(3), v(6));
        let dxr = cross(d, r);
        let mut right = cross(dxr, d);
        let rr = dot(right, right);
        if rr <= FTINY * FTINY * FTINY * FTINY {
            return Err(TextError::IllegalMotion {
                at: site.at.clone(),
                ptype: site.ptype,
                name: site.name.clone(),
            });
        }
        right *= dot(d, d) / rr;
        let mut down = cross(r, dxr);
        down *= dot(r, r) / dot(down, down);
        let kind = match site.ptype {
            PrimType::Brighttext => TextKind::Bright {
                fore: rargs[9],
                back: rargs[10],
            },
            PrimType::Colortext => TextKind::Color {
                fore: v(9),
                back: v(12),
            },
            _ => {
                let (fore, back) = args.modifiers.clone().ok_or_else(|| not_text(site))?;
                TextKind::Mix { fore, back }
            }
        };
        let spacing = rargs.get(nspacing).copied();
        let advance = spacing.map_or(255.0, |s| f64::from(font.mwidth) + 255.0 * s.abs());
        let cells = (spacing.unwrap_or(0.0) * 255.0) as i32;
        let lines = lines
            .into_iter()
            .map(|mut chars| {
                if let Some(nul) = chars.iter().position(|&b| b == 0) {
                    chars.truncate(nul);
                }
                let Spacing { steps, width } = match cells {
                    c if c < 0 => spacing::squeeze(&chars, &font, c.wrapping_neg()),
                    c if c > 0 => spacing::proportional(&chars, &font, c, 3),
                    _ => spacing::uniform(&chars, &font),
                };
                TextLine {
                    chars: chars.into(),
                    steps: steps.into(),
                    width,
                }
            })
            .collect();
        Ok(TextPattern {
            kind,
            origin: v(0),
            right,
            down,
            advance,
            font,
            lines,
        })
    }

    /// Is `p` (in the pattern's coordinates) inside a glyph? text.c's
    /// `intext`: `p`'s place along `R` and `D` gives the line and the
    /// position in it, the line's spacing the character and the position
    /// in its cell, and the glyph's polygon the answer.
    pub fn inside(&self, p: DVec3) -> bool {
        let v = p - self.origin;
        let x = dot(v, self.right) * self.advance;
        let y = dot(v, self.down);
        let mut h = x as i32;
        let line = y as i32;
        if x < 0.0 || y < 0.0 {
            return false;
        }
        let fx = x - f64::from(h);
        let gy = (f64::from(line) + 1.0 - y) * 255.0;
        let Some(tl) = self.lines.get(line as usize) else {
            return false;
        };
        if h >= tl.width {
            return false;
        }
        for (k, &step) in tl.steps.iter().enumerate() {
            h = h.wrapping_sub(i32::from(step));
            if h < 0 {
                break;
            }
            if h < 255 {
                let glyph = tl.chars.get(k).and_then(|&c| self.font.glyph(c));
                if glyph.is_some_and(|g| g.contains(f64::from(h) + fx, gy)) {
                    return true;
                }
            }
        }
        false
    }

    /// What the pattern gives at `p`: brighttext's and colortext's factor,
    /// mixtext's modifier (text.c's `do_text`).
    pub fn value(&self, p: DVec3) -> TextValue<'_> {
        let fore = self.inside(p);
        match &self.kind {
            TextKind::Bright { fore: f, back: b } => TextValue::Bright(if fore { *f } else { *b }),
            TextKind::Color { fore: f, back: b } => TextValue::Color(if fore { *f } else { *b }),
            TextKind::Mix { fore: f, back: b } => {
                let m = if fore { f } else { b };
                TextValue::Modifier((m != "void").then_some(m.as_str()))
            }
        }
    }
}
