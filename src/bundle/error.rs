//! Bundle errors. The `Display` texts are part of the interface (a worker
//! reports them to the server) and are tested exactly.

use crate::scene::{FileKind, PrimType, SceneError, Span};
use std::fmt;

/// What is wrong with a path named in a bundle (or by a scene that is to
/// be bundled).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PathProblem {
    Empty,
    Nul,
    Absolute,
    ParentDir,
    /// An empty (`a//b`, trailing `/`) or `.` component.
    NotNormal,
    /// Longer than [`super::MAX_PATH_BYTES`] or a component longer than
    /// [`super::MAX_COMPONENT_BYTES`].
    TooLong,
}

impl fmt::Display for PathProblem {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            PathProblem::Empty => "is empty",
            PathProblem::Nul => "contains a NUL byte",
            PathProblem::Absolute => "is absolute",
            PathProblem::ParentDir => "contains \"..\"",
            PathProblem::NotNormal => "has an empty or \".\" component",
            PathProblem::TooLong => "is too long",
        })
    }
}

/// An error making, decoding, checking or unpacking a bundle.
#[derive(Debug, thiserror::Error)]
pub enum BundleError {
    /// An entry path that could escape the bundle's directory or is not in
    /// the one normal form a bundle allows.
    #[error("bundle entry path {path:?} {problem}")]
    BadPath { path: String, problem: PathProblem },
    /// Two entries (or an entry and the main scene file) with one path.
    #[error("bundle entry path {path:?} appears twice")]
    Duplicate { path: String },
    /// An entry below another entry that is a file.
    #[error("bundle entry path {path:?} is inside the file {file:?}")]
    Nested { path: String, file: String },
    /// The bytes do not hash to the hash they carry (or that was expected).
    #[error("bundle hash mismatch: expected {expected}, found {found}")]
    HashMismatch { expected: String, found: String },
    /// A data file whose bytes do not hash to its content address.
    #[error("bundle file {path:?} does not match its sha256 {expected} (found {found})")]
    FileHashMismatch {
        path: String,
        expected: String,
        found: String,
    },
    /// A content address that no entry uses, or an entry whose content is
    /// absent.
    #[error("bundle content {sha256} {problem}")]
    Content {
        sha256: String,
        problem: &'static str,
    },
    /// Bytes that are no bundle.
    #[error("bundle does not decode: {0}")]
    Decode(String),
    /// A bundle written in another encoding than the one canonical form
    /// (its hash would not be the hash of its contents).
    #[error("bundle is not in canonical form: {0}")]
    NotCanonical(&'static str),
    /// A bundle of a format version this build does not read.
    #[error("bundle version {found} is not supported (this build reads version {expected})")]
    Version { found: u32, expected: u32 },
    /// A file a primitive names, found along RAYPATH, that cannot be read.
    #[error("{span}: {ptype} \"{name}\": cannot read {what} \"{file}\" ({path}): {source}")]
    FileUnreadable {
        span: Span,
        ptype: PrimType,
        name: String,
        what: FileKind,
        file: String,
        /// Where RAYPATH found it.
        path: String,
        source: std::io::Error,
    },
    /// A name of the bundle's RAYPATH table that is empty, holds a NUL
    /// byte, or stands for no entry.
    #[error("bundle file name {name:?} {problem}")]
    BadName { name: String, problem: &'static str },
    /// Loading the scene (server) or the unpacked scene (worker) failed.
    #[error(transparent)]
    Scene(#[from] SceneError),
    /// Reading or writing the cache directory failed.
    #[error("{path}: {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
    /// Something in the cache directory that is not what unpacking made.
    #[error("{path}: {what} in the bundle cache; it is never followed or overwritten")]
    Unexpected { path: String, what: &'static str },
}

impl BundleError {
    /// An I/O error about `path`.
    pub(crate) fn io(path: &std::path::Path, source: std::io::Error) -> Self {
        BundleError::Io {
            path: path.display().to_string(),
            source,
        }
    }
}
