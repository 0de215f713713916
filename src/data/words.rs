//! The words of a data file as Radiance's `fgetval` (fgetval.c) reads
//! them, with `line:col` positions: white space is C's `isspace`, a `#`
//! anywhere starts a comment to the end of the line (and ends a word
//! before it), and numbers pass Radiance's `isint`/`isflt` (words.c)
//! before they are converted, integers as `atoi` and reals as `atof`
//! rounded to single precision.

use super::{DataError, DataErrorKind, Field};
use crate::scene::Span;
use std::sync::Arc;

/// Radiance's word buffer holds 63 characters and a NUL.
const MAX_WORD: usize = 63;

/// One word and where it starts.
pub(super) struct Word<'a> {
    pub text: &'a str,
    pub line: u32,
    pub col: u32,
}

/// Reads words from one text, tracking line and column (1-based; a column
/// counts characters).
pub(super) struct Words<'a> {
    text: &'a str,
    pos: usize,
    line: u32,
    col: u32,
    file: Arc<str>,
}

/// C's `isspace` in the C locale.
fn is_space(c: char) -> bool {
    matches!(c, ' ' | '\t' | '\n' | '\x0b' | '\x0c' | '\r')
}

/// Radiance's `iskip` without leading space: the rest after `[+-]?digits`.
fn skip_int(s: &[u8]) -> Option<&[u8]> {
    let s = s.strip_prefix(b"-").or(s.strip_prefix(b"+")).unwrap_or(s);
    let n = s.iter().take_while(|c| c.is_ascii_digit()).count();
    (n > 0).then(|| &s[n..])
}

/// Radiance's `isint`.
fn is_int(w: &str) -> bool {
    skip_int(w.as_bytes()).is_some_and(|rest| rest.is_empty())
}

/// Radiance's `isflt`: `[+-]? (d+ | d+. d* | . d+) ([eE] [+-]? d+)?`.
pub(super) fn is_flt(w: &str) -> bool {
    let s = w.as_bytes();
    let s = s.strip_prefix(b"-").or(s.strip_prefix(b"+")).unwrap_or(s);
    let int = s.iter().take_while(|c| c.is_ascii_digit()).count();
    let mut rest = &s[int..];
    let mut frac = 0;
    if let Some(r) = rest.strip_prefix(b".") {
        frac = r.iter().take_while(|c| c.is_ascii_digit()).count();
        rest = &r[frac..];
    }
    if int + frac == 0 {
        return false;
    }
    match rest.first() {
        None => true,
        Some(b'e' | b'E') => skip_int(&rest[1..]).is_some_and(|r| r.is_empty()),
        Some(_) => false,
    }
}

impl<'a> Words<'a> {
    pub fn new(text: &'a str, file: &str) -> Self {
        Words {
            text,
            pos: 0,
            line: 1,
            col: 1,
            file: file.into(),
        }
    }

    /// The place `line:col` in this file.
    pub fn span(&self, line: u32, col: u32) -> Span {
        Span {
            file: self.file.clone(),
            line,
            col,
        }
    }

    /// An error at `line:col`.
    pub fn error(&self, line: u32, col: u32, kind: DataErrorKind) -> DataError {
        DataError::Format {
            at: self.span(line, col),
            kind,
        }
    }

    fn bump(&mut self) -> Option<char> {
        let c = self.text[self.pos..].chars().next()?;
        self.pos += c.len_utf8();
        if c == '\n' {
            self.line = self.line.saturating_add(1);
            self.col = 1;
        } else {
            self.col = self.col.saturating_add(1);
        }
        Some(c)
    }

    fn peek(&self) -> Option<char> {
        self.text[self.pos..].chars().next()
    }

    /// The next word, or `None` at the end (with the end's position).
    pub fn next_word(&mut self) -> Result<Word<'a>, (u32, u32)> {
        while let Some(c) = self.peek() {
            if is_space(c) {
                self.bump();
            } else if c == '#' {
                while self.bump().is_some_and(|c| c != '\n') {}
            } else {
                break;
            }
        }
        let (start, line, col) = (self.pos, self.line, self.col);
        while self.peek().is_some_and(|c| !is_space(c) && c != '#') {
            self.bump();
        }
        if self.pos == start {
            return Err((line, col));
        }
        Ok(Word {
            text: &self.text[start..self.pos],
            line,
            col,
        })
    }

    /// The next word, which must be there and no longer than Radiance's.
    fn word(&mut self, field: Field) -> Result<Word<'a>, DataError> {
        let w = self
            .next_word()
            .map_err(|(l, c)| self.error(l, c, DataErrorKind::EarlyEnd { field }))?;
        if w.text.len() > MAX_WORD {
            let len = w.text.chars().count();
            return Err(self.error(w.line, w.col, DataErrorKind::LongWord { field, len }));
        }
        Ok(w)
    }

    /// An integer, as `fgetval(fp, 'i', ..)` reads one; values beyond a C
    /// `int` are refused rather than wrapped.
    pub fn int(&mut self, field: Field) -> Result<(i64, u32, u32), DataError> {
        let w = self.word(field)?;
        let word = w.text.to_string();
        if !is_int(w.text) {
            return Err(self.error(w.line, w.col, DataErrorKind::BadInteger { field, word }));
        }
        match w.text.parse::<i32>() {
            Ok(v) => Ok((i64::from(v), w.line, w.col)),
            Err(_) => Err(self.error(w.line, w.col, DataErrorKind::OutOfRange { field, word })),
        }
    }

    /// A real, as `fgetval(fp, 'f', ..)` reads one: `atof`, then rounded
    /// to a float. One that overflows a float is refused.
    /// With the place of its word.
    pub fn real(&mut self, field: Field) -> Result<(f32, u32, u32), DataError> {
        let w = self.word(field)?;
        let word = w.text.to_string();
        if !is_flt(w.text) {
            return Err(self.error(w.line, w.col, DataErrorKind::BadNumber { field, word }));
        }
        let v = w.text.parse::<f64>().unwrap_or(f64::NAN) as f32;
        if !v.is_finite() {
            return Err(self.error(w.line, w.col, DataErrorKind::OutOfRange { field, word }));
        }
        Ok((v, w.line, w.col))
    }
}
