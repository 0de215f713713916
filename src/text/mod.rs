//! Radiance's text patterns and mixtures (text.c) and the vector fonts
//! they draw with (font.c): `brighttext`, `colortext` and `mixtext`
//! paint lines of text, in a `.fnt` font, onto any surface they modify.
//!
//! - [`Font::parse`] reads a `.fnt` file (`font.rs`);
//! - [`TextArgs::parse`] reads a text primitive's string arguments (font
//!   file, text file or the words of one line, and mixtext's two
//!   modifiers);
//! - [`TextPattern::new`] takes the font, the lines and the real
//!   arguments, and computes each line's character spacing once
//!   ([`spacing`]: fixed, squeezed or proportional);
//! - [`TextPattern::inside`] is text.c's `intext`, per ray and without
//!   allocation; [`TextPattern::value`] what the pattern gives there.
//!
//! This module finds no file: the caller looks the font and text files up
//! (along `RAYPATH`) and hands over their text.

mod font;
#[cfg(test)]
mod font_tests;
mod pattern;
#[cfg(test)]
mod pattern_tests;
#[cfg(test)]
mod peer_tests;
pub mod spacing;
#[cfg(test)]
mod spacing_tests;

pub use font::{Font, Glyph};
pub use pattern::{text_file_lines, Site, TextArgs, TextKind, TextPattern, TextSource, TextValue};

use crate::scene::{PrimType, Span};

/// An error reading a font or setting up a text primitive; the `Display`
/// text is part of the user interface and is tested exactly.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
pub enum TextError {
    /// A glyph number that is no integer.
    #[error("{at}: non-integer {word:?} in font file")]
    NonInteger { at: Span, word: String },
    /// A glyph number outside 1 to 255.
    #[error("{at}: illegal character ({glyph}) in font file: glyph numbers are 1 to 255")]
    IllegalGlyph { at: Span, glyph: i32 },
    /// A glyph number given twice.
    #[error("{at}: duplicate character ({glyph}) in font file")]
    DuplicateGlyph { at: Span, glyph: i32 },
    /// A vertex count that is no integer from 0 to 32000.
    #[error("{at}: bad # vertices for character ({glyph}) in font file: found {found}, expected 0 to 32000")]
    BadVertexCount { at: Span, glyph: i32, found: String },
    /// A coordinate that is no integer from 0 to 255.
    #[error(
        "{at}: bad vertex for character ({glyph}) in font file: found {found}, expected 0 to 255"
    )]
    BadVertex { at: Span, glyph: i32, found: String },
    /// A primitive of another type handed to the text pattern.
    #[error("{at}: {ptype} \"{name}\" is not a text pattern")]
    NotText {
        at: Span,
        ptype: PrimType,
        name: String,
    },
    /// Too few or too many string or real arguments.
    #[error(
        "{at}: wrong number of {what} for {ptype} \"{name}\": found {found}, expected {expected}"
    )]
    WrongCount {
        at: Span,
        what: &'static str,
        ptype: PrimType,
        name: String,
        found: usize,
        expected: &'static str,
    },
    /// Right and down vectors that span no plane.
    #[error("{at}: illegal motion vector for {ptype} \"{name}\": the down vector is zero or parallel to the right vector")]
    IllegalMotion {
        at: Span,
        ptype: PrimType,
        name: String,
    },
}
