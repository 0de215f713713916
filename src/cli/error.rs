//! Everything that can stop a `render` command (`render`, `render worker`,
//! `render compare`), each with its own message, printed after the
//! command's name as rpict prints its errors (`rpict: ...`).

use crate::color::Color;
use std::path::PathBuf;

/// Why a `render` command stopped.
#[derive(Debug, thiserror::Error)]
pub enum RenderError {
    #[error("{0}")]
    Scene(#[from] crate::scene::SceneError),
    #[error("{0}")]
    View(#[from] crate::view::ViewError),
    #[error("{0}")]
    Image(#[from] crate::image::ImageError),
    #[error("{0}")]
    Ambient(#[from] crate::ambient::AmbientError),
    /// Boxed: the farm's errors are large, the others small.
    #[error("{0}")]
    Farm(Box<crate::farm::FarmError>),
    #[error("{0}")]
    Admission(#[from] radfarm_actors::remote::AdmissionError),
    #[error("{0}")]
    Worker(#[from] radfarm_actors::remote::WorkerError),
    #[error("cannot bundle the scene: {0}")]
    Bundle(#[from] crate::bundle::BundleError),
    #[error("cannot write statistics to \"{path}\": {source}")]
    Stats {
        path: String,
        source: std::io::Error,
    },
    /// A picture that cannot be read (`render compare`).
    #[error("{}: {source}", path.display())]
    Picture {
        path: PathBuf,
        source: crate::image::ImageError,
    },
    /// A word among the view options that is none.
    #[error("bad view option \"{0}\"")]
    BadViewOption(String),
    #[error("cannot read view sequence \"{}\": {source}", path.display())]
    ViewSequenceUnreadable {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{}:{line}: {source}", path.display())]
    ViewSequenceLine {
        path: PathBuf,
        line: usize,
        source: crate::view::ViewError,
    },
    #[error("view sequence \"{}\" has no views", path.display())]
    NoViews { path: PathBuf },
    #[error("resolution {width}x{height} has no pixels")]
    NoPixels { width: u32, height: u32 },
    #[error("-dr {0} is not supported: mirrors are not virtual light sources yet")]
    Relays(i32),
    #[error("{option} {value} is outside 0 to 1")]
    OutsideUnit { option: &'static str, value: f64 },
    #[error("-av {0} must be finite and not negative")]
    AmbientValue(Color),
    #[error("{frames} frames need -o with a frame number pattern such as frame%03d.hdr")]
    FramesNeedPattern { frames: usize },
    #[error(
        "-o \"{pattern}\" has no frame number pattern such as %03d (needed for {frames} frames)"
    )]
    NoFramePattern { pattern: String, frames: usize },
    #[error("-af with --clients above 1 is not supported yet: each client has its own cache")]
    AmbientFileWithClients,
    #[error("-af with --listen is not supported: each worker has its own cache")]
    AmbientFileWithListen,
    #[error("-ae/-ai/-aE/-aI with --listen are not supported yet")]
    AmbientListWithListen,
    #[error("--cost-map with --strategy needs --strategy window, one frame, --clients 1 and --client-threads 1")]
    CostMapNeedsWindow,
    #[error("bad {option} address \"{text}\": {source}")]
    BadAddress {
        option: &'static str,
        text: String,
        source: std::io::Error,
    },
    #[error("bad {option} address \"{text}\": it resolves to no address")]
    NoAddress { option: &'static str, text: String },
    #[error("{option} {value} must be a positive number of seconds")]
    NotSeconds { option: &'static str, value: f64 },
    #[error("cannot create the cache \"{}\": {source}", path.display())]
    CacheDir {
        path: PathBuf,
        source: std::io::Error,
    },
}

impl From<crate::farm::FarmError> for RenderError {
    fn from(e: crate::farm::FarmError) -> Self {
        RenderError::Farm(Box::new(e))
    }
}
