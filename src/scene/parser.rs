//! Reading primitives from scene text (Radiance's readobj.c `getobject`
//! and readfargs.c): `modifier type identifier`, then `N s1..sN`,
//! `N i1..iN`, `N r1..rN`; `modifier alias new old` takes one word instead.
//! Inline commands are handed to [`super::command`]. The result is a stream
//! of [`RawPrim`]s whose modifiers are still names; [`super::resolve`]
//! turns them into a [`super::SceneDescription`].

use super::args::check_counts;
use super::command;
use super::lexer::{Lexer, Start, Token};
use super::{PrimType, SceneError, SceneErrorKind as K, Span};
use std::path::Path;
use std::sync::Arc;

/// A primitive as written, before its modifier is resolved.
#[derive(Clone, Debug, PartialEq)]
pub struct RawPrim {
    pub modifier: String,
    pub ptype: PrimType,
    pub name: String,
    /// For `alias`, the one word naming the original.
    pub sargs: Vec<String>,
    pub iargs: Vec<i64>,
    pub rargs: Vec<f64>,
    pub span: Span,
}

/// Where parsed primitives go.
pub type Sink<'s> = dyn FnMut(RawPrim) -> Result<(), SceneError> + 's;

/// Which inline commands may run.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum CommandPolicy {
    /// `xform` and `genbox` in-process, anything else through `sh -c`.
    All,
    /// Only the in-process `xform` and `genbox`; others are an error.
    InProcessOnly,
    /// No inline command at all (a worker reading a shipped, expanded scene).
    Refuse,
}

/// How deep inline commands and the files they read may nest.
pub const MAX_DEPTH: usize = 32;

/// The state of one load: the command policy and the primitive budget.
pub struct Reader {
    pub policy: CommandPolicy,
    /// What successful inline commands wrote to stderr, one line each.
    pub warnings: Vec<String>,
    /// Where an in-process `xform` finds the files it names.
    pub raypath: super::RayPath,
    limit: usize,
    made: usize,
}

impl Reader {
    /// A reader that allows at most `limit` primitives (counting copies made
    /// by xform arrays).
    pub fn new(policy: CommandPolicy, limit: usize) -> Self {
        Reader {
            policy,
            warnings: Vec::new(),
            raypath: super::RayPath::default(),
            limit,
            made: 0,
        }
    }

    /// Count `n` more primitives (or array copies) against the budget.
    pub fn charge(&mut self, n: usize, span: &Span) -> Result<(), SceneError> {
        self.made = self.made.saturating_add(n);
        if self.made > self.limit {
            return Err(SceneError::new(
                span.clone(),
                K::TooMany { limit: self.limit },
            ));
        }
        Ok(())
    }

    /// Read all primitives of `text` (named `file` in spans); inline commands
    /// run with `dir` as their working directory.
    pub fn read_text(
        &mut self,
        text: &str,
        file: Arc<str>,
        dir: &Path,
        depth: usize,
        sink: &mut Sink,
    ) -> Result<(), SceneError> {
        let mut lx = Lexer::new(text, file);
        loop {
            match lx.next_start() {
                Start::Eof => return Ok(()),
                Start::Command(cmd, span) => {
                    for p in command::run(self, &cmd, &span, dir, depth)? {
                        sink(p)?;
                    }
                }
                Start::Primitive => {
                    let p = read_primitive(&mut lx)?;
                    self.charge(1, &p.span)?;
                    sink(p)?;
                }
            }
        }
    }

    /// Read the scene file at `path`; `at` is where it was named (for the
    /// error if it cannot be read).
    pub fn read_file(
        &mut self,
        path: &Path,
        at: &Span,
        depth: usize,
        sink: &mut Sink,
    ) -> Result<(), SceneError> {
        let text = read_scene_file(path, at)?;
        let dir = path.parent().unwrap_or(Path::new(""));
        let name: Arc<str> = Arc::from(path.to_string_lossy().as_ref());
        self.read_text(&text, name, dir, depth, sink)
    }
}

/// The text of a scene file (bytes that are not UTF-8 become U+FFFD).
pub fn read_scene_file(path: &Path, at: &Span) -> Result<String, SceneError> {
    let shown = path.to_string_lossy().into_owned();
    match std::fs::read(path) {
        Ok(bytes) => Ok(String::from_utf8_lossy(&bytes).into_owned()),
        Err(e) if e.kind() == std::io::ErrorKind::NotFound => {
            Err(SceneError::new(at.clone(), K::FileNotFound { path: shown }))
        }
        Err(e) => Err(SceneError::new(
            at.clone(),
            K::FileUnreadable {
                path: shown,
                reason: e.to_string(),
            },
        )),
    }
}

/// The primitive whose words follow, for error messages.
struct Ctx {
    ptype: PrimType,
    name: String,
}

fn need(lx: &mut Lexer, expected: &str, ctx: Option<&Ctx>) -> Result<Token, SceneError> {
    lx.word().ok_or_else(|| {
        let prim = ctx.map(|c| (c.ptype, c.name.clone()));
        SceneError::new(
            lx.span(),
            K::UnexpectedEof {
                expected: expected.to_string(),
                prim,
            },
        )
    })
}

/// Read one primitive; the lexer stands at its modifier word.
fn read_primitive(lx: &mut Lexer) -> Result<RawPrim, SceneError> {
    let m = need(lx, "a modifier", None)?;
    let t = need(lx, "a type", None)?;
    let Some(ptype) = PrimType::from_name(&t.text) else {
        let name = lx.word().map(|w| w.text);
        return Err(SceneError::new(
            t.span,
            K::UnknownType { word: t.text, name },
        ));
    };
    let n = need(lx, &format!("an identifier for {ptype}"), None)?;
    let ctx = Ctx {
        ptype,
        name: n.text,
    };
    let mut p = RawPrim {
        modifier: m.text,
        ptype,
        name: String::new(),
        sargs: Vec::new(),
        iargs: Vec::new(),
        rargs: Vec::new(),
        span: m.span,
    };
    if ctx.ptype == PrimType::Alias {
        p.sargs
            .push(need(lx, "the name of the original", Some(&ctx))?.text);
    } else {
        read_args(lx, &ctx, &mut p)?;
        check_layout(&ctx, &p)?;
    }
    p.name = ctx.name;
    Ok(p)
}

fn read_args(lx: &mut Lexer, ctx: &Ctx, p: &mut RawPrim) -> Result<(), SceneError> {
    let ns = read_count(lx, ctx, "string")?;
    for _ in 0..ns {
        p.sargs.push(need(lx, "a string", Some(ctx))?.text);
    }
    let ni = read_count(lx, ctx, "integer")?;
    for _ in 0..ni {
        let tok = need(lx, "an integer", Some(ctx))?;
        match parse_int(&tok.text) {
            Some(v) => p.iargs.push(v),
            None => return Err(not_number(tok, "an integer", ctx)),
        }
    }
    let nr = read_count(lx, ctx, "real")?;
    for _ in 0..nr {
        let tok = need(lx, "a real number", Some(ctx))?;
        p.rargs.push(real_arg(tok, ctx)?);
    }
    Ok(())
}

fn read_count(lx: &mut Lexer, ctx: &Ctx, what: &'static str) -> Result<usize, SceneError> {
    let tok = need(lx, &format!("a {what} count"), Some(ctx))?;
    parse_count(&tok.text).ok_or_else(|| {
        SceneError::new(
            tok.span,
            K::BadCount {
                what,
                word: tok.text,
                ptype: ctx.ptype,
                name: ctx.name.clone(),
            },
        )
    })
}

/// Counts are checked as soon as they are read, so that a wrong count is
/// reported before anything about modifiers.
fn check_layout(ctx: &Ctx, p: &RawPrim) -> Result<(), SceneError> {
    check_counts(ctx.ptype, p.sargs.len(), p.iargs.len(), p.rargs.len())
        .map_err(|e| e.at(&p.span, ctx.ptype, &ctx.name))
}

fn not_number(tok: Token, expected: &'static str, ctx: &Ctx) -> SceneError {
    SceneError::new(
        tok.span,
        K::NotANumber {
            expected,
            word: tok.text,
            ptype: ctx.ptype,
            name: ctx.name.clone(),
        },
    )
}

fn real_arg(tok: Token, ctx: &Ctx) -> Result<f64, SceneError> {
    match parse_real(&tok.text) {
        Real::Finite(v) => Ok(v),
        Real::NonFinite => Err(SceneError::new(
            tok.span,
            K::NonFinite {
                word: tok.text,
                ptype: ctx.ptype,
                name: ctx.name.clone(),
            },
        )),
        Real::NotANumber => Err(not_number(tok, "a real number", ctx)),
    }
}

/// A count: digits with an optional `+` (Radiance's `isint`, not negative).
pub fn parse_count(word: &str) -> Option<usize> {
    let digits = word.strip_prefix('+').unwrap_or(word);
    if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    digits.parse().ok()
}

/// An integer: digits with an optional sign.
pub fn parse_int(word: &str) -> Option<i64> {
    let digits = word.strip_prefix(['+', '-']).unwrap_or(word);
    if digits.is_empty() || !digits.bytes().all(|b| b.is_ascii_digit()) {
        return None;
    }
    word.parse().ok()
}

/// The result of reading a real number.
#[derive(Debug, PartialEq)]
pub enum Real {
    Finite(f64),
    NonFinite,
    NotANumber,
}

/// A real in Radiance's syntax (`[+-]digits[.digits][e[+-]digits]`, with
/// digits before or after the point); `inf`, `nan` and overflow are
/// `NonFinite`.
pub fn parse_real(word: &str) -> Real {
    if is_real_syntax(word) {
        match word.parse::<f64>() {
            Ok(v) if v.is_finite() => Real::Finite(v),
            Ok(_) => Real::NonFinite,
            Err(_) => Real::NotANumber,
        }
    } else if word.parse::<f64>().is_ok_and(|v| !v.is_finite()) {
        Real::NonFinite
    } else {
        Real::NotANumber
    }
}

fn is_real_syntax(word: &str) -> bool {
    let b = word.as_bytes();
    let mut i = usize::from(matches!(b.first(), Some(b'+' | b'-')));
    let digits = |i: &mut usize| {
        let start = *i;
        while b.get(*i).is_some_and(u8::is_ascii_digit) {
            *i += 1;
        }
        *i - start
    };
    let mut mantissa = digits(&mut i);
    if b.get(i) == Some(&b'.') {
        i += 1;
        mantissa += digits(&mut i);
    }
    if mantissa == 0 {
        return false;
    }
    if matches!(b.get(i), Some(b'e' | b'E')) {
        i += 1;
        if matches!(b.get(i), Some(b'+' | b'-')) {
            i += 1;
        }
        if digits(&mut i) == 0 {
            return false;
        }
    }
    i == b.len()
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn numbers() {
        assert_eq!(parse_real("1.e5"), Real::Finite(1e5));
        assert_eq!(parse_real("-.5"), Real::Finite(-0.5));
        assert_eq!(parse_real("+3E-2"), Real::Finite(0.03));
        assert_eq!(parse_real("1e999"), Real::NonFinite);
        assert_eq!(parse_real("inf"), Real::NonFinite);
        assert_eq!(parse_real("NaN"), Real::NonFinite);
        assert_eq!(parse_real("."), Real::NotANumber);
        assert_eq!(parse_real("1e"), Real::NotANumber);
        assert_eq!(parse_real("0x10"), Real::NotANumber);
        assert_eq!(parse_count("12"), Some(12));
        assert_eq!(parse_count("-1"), None);
        assert_eq!(parse_count("99999999999999999999999"), None);
        assert_eq!(parse_int("-7"), Some(-7));
        assert_eq!(parse_int("7.5"), None);
    }
}
