//! Scene errors: every one says where (`file:line:col`), which primitive
//! (type and identifier) and what is wrong, like Radiance's `objerror`.

use super::Span;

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
}

/// What went wrong; the `Display` text is part of the user interface and is
/// tested exactly.
#[derive(Debug, thiserror::Error)]
pub enum SceneErrorKind {
    /// Geometry that encloses no area or volume.
    #[error("degenerate {ptype} \"{name}\": {reason}")]
    Degenerate {
        ptype: String,
        name: String,
        reason: String,
    },
    /// Arguments that are present but wrong for the primitive.
    #[error("bad arguments for {ptype} \"{name}\": {reason}")]
    BadArguments {
        ptype: String,
        name: String,
        reason: String,
    },
}
