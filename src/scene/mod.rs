//! Radiance scene description files (Radiance's readobj.c, readfargs.c).
//!
//! A scene is a list of primitives, each `modifier type identifier` followed
//! by counted string, integer and real arguments. Modifiers are resolved to
//! the most recent earlier definition of that name, as Radiance does.

mod error;

pub use error::{SceneError, SceneErrorKind};

use std::fmt;
use std::sync::Arc;

/// Where something was read: file, 1-based line and column.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Span {
    /// The file name as the user gave it (or as an inline command named it).
    pub file: Arc<str>,
    pub line: u32,
    pub col: u32,
}

impl fmt::Display for Span {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        write!(f, "{}:{}:{}", self.file, self.line, self.col)
    }
}

/// Index of a primitive in [`SceneDescription::primitives`].
pub type PrimIndex = usize;

/// One primitive as read from a scene file (Radiance's `OBJREC`).
#[derive(Clone, Debug, PartialEq)]
pub struct Primitive {
    /// The modifier this primitive uses, resolved at read time; `None` is `void`.
    pub modifier: Option<PrimIndex>,
    /// The type keyword (`polygon`, `plastic`, ...).
    pub ptype: String,
    /// The identifier.
    pub name: String,
    pub sargs: Vec<String>,
    pub iargs: Vec<i64>,
    pub rargs: Vec<f64>,
    /// Where the primitive starts (its modifier token).
    pub span: Span,
}

/// The primitives of all scene files, in the order read.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SceneDescription {
    pub primitives: Vec<Primitive>,
}
