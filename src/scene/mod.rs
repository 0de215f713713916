//! Radiance scene description files (Radiance's readobj.c, readfargs.c).
//!
//! A scene is a list of primitives, each `modifier type identifier` followed
//! by counted string, integer and real arguments. Modifiers are resolved to
//! the most recent earlier definition of that name, as Radiance does.
//!
//! Files: `lexer` (words with spans), `parser` (primitives and their
//! argument lists), `command` (inline `!` commands), `xf` (transform
//! matrices), `xform` and `genbox` (those two commands in-process),
//! `resolve` (modifiers, alias, skipping unsupported types), `types`
//! (Radiance's type list, [`PrimType`]), `args` (each primitive's arguments
//! counted and decoded once, [`SurfaceArgs`]), `check` (degenerate
//! geometry), `write` (scene text back out).

mod args;
mod check;
mod command;
mod error;
mod genbox;
mod lexer;
mod parser;
pub mod raypath;
mod resolve;
pub mod types;
mod write;
pub mod xf;
mod xform;

pub use args::{ArgList, CountError, SurfaceArgs};
pub use error::{SceneError, SceneErrorKind};
pub use parser::CommandPolicy;
pub use raypath::{FileKind, RayPath};
pub use types::{Kind, PrimType};
pub use write::write_rad;

use parser::Reader;
use resolve::Resolver;
use std::fmt;
use std::path::Path;
use std::sync::Arc;

/// How to load a scene.
#[derive(Clone, Debug, Default)]
pub struct LoadOptions {
    /// Leave out primitives of types radfarm does not render (one warning
    /// per type) instead of failing.
    pub skip_unsupported: bool,
    /// Where `!xform` finds the scene files it names (Radiance's xform
    /// searches RAYPATH); the default is the file's directory alone.
    pub raypath: RayPath,
}

/// A loaded scene and the warnings loading it gave.
#[derive(Clone, Debug, Default)]
pub struct Loaded {
    pub scene: SceneDescription,
    pub warnings: Vec<String>,
}

/// At most this many primitives per load (counting xform array copies).
pub const MAX_PRIMITIVES: usize = 50_000_000;

/// At most this many with [`CommandPolicy::InProcessOnly`] (untrusted text).
pub const MAX_PRIMITIVES_SANDBOXED: usize = 1_000_000;

/// Read scene files in the order given, as `rpict scene1.rad scene2.rad`
/// does: a modifier must be defined, in this file or an earlier one, before
/// it is used. Inline commands run in the directory of their file.
/// `warnings` holds one line per skipped type and the first stderr line of
/// each inline command that succeeded but wrote one.
pub fn load_files(paths: &[impl AsRef<Path>], opts: &LoadOptions) -> Result<Loaded, SceneError> {
    let mut reader = Reader::new(CommandPolicy::All, MAX_PRIMITIVES);
    reader.raypath = opts.raypath.clone();
    let mut resolver = Resolver::new(opts.skip_unsupported);
    for path in paths {
        let path = path.as_ref();
        let at = Span {
            file: Arc::from(path.to_string_lossy().as_ref()),
            line: 1,
            col: 1,
        };
        reader.read_file(path, &at, 0, &mut |p| resolver.add(p))?;
    }
    Ok(finish(reader, resolver))
}

/// The loaded scene; warnings from commands come before skip counts.
fn finish(reader: Reader, resolver: Resolver) -> Loaded {
    let (scene, skipped) = resolver.finish();
    let mut warnings = reader.warnings;
    warnings.extend(skipped);
    Loaded { scene, warnings }
}

/// Read scene text named `file` in spans; inline commands run in `file`'s
/// directory and may run any program.
pub fn parse_str(text: &str, file: &str, opts: &LoadOptions) -> Result<Loaded, SceneError> {
    parse_str_with(text, file, opts, CommandPolicy::All)
}

/// [`parse_str`] with a choice of which inline commands may run:
/// [`CommandPolicy::InProcessOnly`] runs no program (for fuzzing) and
/// allows fewer primitives; [`CommandPolicy::Refuse`] runs nothing at all
/// (for a worker reading the expanded scene [`write_rad`] made).
pub fn parse_str_with(
    text: &str,
    file: &str,
    opts: &LoadOptions,
    policy: CommandPolicy,
) -> Result<Loaded, SceneError> {
    let limit = match policy {
        CommandPolicy::All | CommandPolicy::Refuse => MAX_PRIMITIVES,
        CommandPolicy::InProcessOnly => MAX_PRIMITIVES_SANDBOXED,
    };
    let mut reader = Reader::new(policy, limit);
    reader.raypath = opts.raypath.clone();
    let mut resolver = Resolver::new(opts.skip_unsupported);
    let dir = Path::new(file).parent().unwrap_or(Path::new(""));
    reader.read_text(text, Arc::from(file), dir, 0, &mut |p| resolver.add(p))?;
    Ok(finish(reader, resolver))
}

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

/// One primitive as read from a scene file (Radiance's `OBJREC`), made by
/// [`Primitive::new`], which decodes and checks its arguments.
#[derive(Clone, Debug, PartialEq)]
pub struct Primitive {
    /// The modifier this primitive uses, resolved at read time; `None` is `void`.
    pub modifier: Option<PrimIndex>,
    /// The type (`polygon`, `plastic`, ...).
    pub ptype: PrimType,
    /// The identifier.
    pub name: String,
    pub sargs: Vec<String>,
    pub iargs: Vec<i64>,
    pub rargs: Vec<f64>,
    /// Where the primitive starts (its modifier token).
    pub span: Span,
    /// A surface's real arguments, decoded once ([`Primitive::surface`]).
    surface: Option<SurfaceArgs>,
}

/// The primitives of all scene files, in the order read (inline commands
/// expanded, aliases replaced by copies, modifiers resolved).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct SceneDescription {
    pub primitives: Vec<Primitive>,
}

#[cfg(test)]
mod tests;
