//! Scene errors: every one says where (`file:line:col`), which primitive
//! (type and identifier) and what is wrong, like Radiance's `objerror`.

use super::raypath::FileKind;
use super::{PrimType, Primitive, Span};

/// An error reading or checking a scene.
#[derive(Debug, thiserror::Error)]
#[error("{span}: {kind}")]
pub struct SceneError {
    pub span: Span,
    pub kind: SceneErrorKind,
}

impl SceneError {
    pub fn new(span: Span, kind: SceneErrorKind) -> Self {
        SceneError { span, kind }
    }

    /// A [`SceneErrorKind::Degenerate`] error for `p`.
    pub fn degenerate(p: &Primitive, reason: impl Into<String>) -> Self {
        let kind = SceneErrorKind::Degenerate {
            ptype: p.ptype,
            name: p.name.clone(),
            reason: reason.into(),
        };
        SceneError::new(p.span.clone(), kind)
    }

    /// A [`SceneErrorKind::BadArguments`] error for `p`.
    pub fn bad_arguments(p: &Primitive, reason: impl Into<String>) -> Self {
        let kind = SceneErrorKind::BadArguments {
            ptype: p.ptype,
            name: p.name.clone(),
            reason: reason.into(),
        };
        SceneError::new(p.span.clone(), kind)
    }
}

/// What went wrong; the `Display` text is part of the user interface and is
/// tested exactly.
#[derive(Debug, thiserror::Error)]
pub enum SceneErrorKind {
    /// Geometry that encloses no area or volume.
    #[error("degenerate {ptype} \"{name}\": {reason}")]
    Degenerate {
        ptype: PrimType,
        name: String,
        reason: String,
    },
    /// Arguments that are present but wrong for the primitive.
    #[error("bad arguments for {ptype} \"{name}\": {reason}")]
    BadArguments {
        ptype: PrimType,
        name: String,
        reason: String,
    },
    /// A type word that is no Radiance primitive type.
    #[error("unknown type \"{word}\"{}", for_name(name))]
    UnknownType { word: String, name: Option<String> },
    /// A Radiance type radfarm does not render.
    #[error(
        "unsupported type \"{ptype}\" for \"{name}\" \
         (--skip-unsupported leaves such primitives out)"
    )]
    Unsupported { ptype: PrimType, name: String },
    /// A modifier name with no earlier definition.
    #[error("undefined modifier \"{modifier}\" for {ptype} \"{name}\"")]
    UndefinedModifier {
        modifier: String,
        ptype: PrimType,
        name: String,
    },
    /// `inherit` used anywhere but as the modifier of an `alias`.
    #[error("modifier \"inherit\" is only allowed for alias, not for {ptype} \"{name}\"")]
    MisplacedInherit { ptype: PrimType, name: String },
    /// The number of string, integer or real arguments is wrong for the type.
    #[error("wrong number of {what} for {ptype} \"{name}\": found {found}, expected {expected}")]
    WrongCount {
        what: &'static str,
        ptype: PrimType,
        name: String,
        found: usize,
        expected: String,
    },
    /// An argument count that is not a non-negative integer.
    #[error("bad {what} count \"{word}\" for {ptype} \"{name}\"")]
    BadCount {
        what: &'static str,
        word: String,
        ptype: PrimType,
        name: String,
    },
    /// A word where a number belongs.
    #[error("expected {expected} but found \"{word}\" in {ptype} \"{name}\"")]
    NotANumber {
        expected: &'static str,
        word: String,
        ptype: PrimType,
        name: String,
    },
    /// `inf`, `nan`, or a number too large for a double.
    #[error("non-finite number \"{word}\" in {ptype} \"{name}\"")]
    NonFinite {
        word: String,
        ptype: PrimType,
        name: String,
    },
    /// The file ended inside a primitive.
    #[error("unexpected end of file: expected {expected}{}", in_prim(prim))]
    UnexpectedEof {
        expected: String,
        prim: Option<(PrimType, String)>,
    },
    /// A scene file (given or named by an inline command) that does not exist.
    #[error("cannot open scene file \"{path}\": no such file")]
    FileNotFound { path: String },
    /// A file a primitive reads that is nowhere on the library path
    /// (Radiance's "cannot find function file" and its kin).
    #[error("{ptype} \"{name}\": cannot find {what} \"{file}\" ({searched})")]
    FileNotOnPath {
        ptype: PrimType,
        name: String,
        what: FileKind,
        file: String,
        /// `RAYPATH a:b`, or that a worker's bundle lacks it.
        searched: String,
    },
    /// `--skip-unsupported` would leave out a modifier a light depends on.
    #[error(
        "{light_type} \"{light}\" depends on {ptype} \"{name}\", which radfarm does not \
         render: --skip-unsupported never changes a light source"
    )]
    DroppedLightModifier {
        ptype: PrimType,
        name: String,
        light_type: PrimType,
        light: String,
    },
    /// A pattern's or material's functions that cannot be set up: a
    /// `.cal` error (with its own `file:line:col`), a bad transform, too
    /// few string arguments.
    #[error("{ptype} \"{name}\": {reason}")]
    Function {
        ptype: PrimType,
        name: String,
        reason: String,
    },
    /// A scene file an in-process command reads that is nowhere on the
    /// library path (xform's "cannot find file").
    #[error("{program}: cannot find scene file \"{file}\" ({searched})")]
    SceneFileNotOnPath {
        program: &'static str,
        file: String,
        searched: String,
    },
    /// A scene file that exists but cannot be read.
    #[error("cannot read scene file \"{path}\": {reason}")]
    FileUnreadable { path: String, reason: String },
    /// An inline command whose program is not installed (shell status 127).
    #[error("program \"{program}\" not found for inline command \"!{command}\"")]
    MissingProgram { program: String, command: String },
    /// An inline command that ran and failed.
    #[error(
        "inline command \"!{command}\" failed with {status}{}",
        first_line(stderr)
    )]
    CommandFailed {
        command: String,
        status: String,
        stderr: String,
    },
    /// Bad arguments to an in-process `xform` or `genbox`.
    #[error("{program}: {reason}")]
    CommandUsage {
        program: &'static str,
        reason: String,
    },
    /// A command refused by the [`super::CommandPolicy`] of this load.
    #[error("inline command \"!{command}\" is not allowed here")]
    CommandRefused { command: String },
    /// Inline commands nested too deep, e.g. a file that xforms itself.
    #[error("inline commands nested more than {limit} deep (does a file include itself?)")]
    TooDeep { limit: usize },
    /// More primitives than the load allows (guards against runaway arrays).
    #[error("scene has more than {limit} primitives")]
    TooMany { limit: usize },
}

fn for_name(name: &Option<String>) -> String {
    match name {
        Some(n) => format!(" for \"{n}\""),
        None => String::new(),
    }
}

fn in_prim(prim: &Option<(PrimType, String)>) -> String {
    match prim {
        Some((t, n)) => format!(" in {t} \"{n}\""),
        None => String::new(),
    }
}

fn first_line(stderr: &str) -> String {
    match stderr.lines().map(str::trim).find(|l| !l.is_empty()) {
        Some(l) => format!(": {l}"),
        None => String::new(),
    }
}
