//! What can stop a farm render, on the server or on a worker, and what can
//! be wrong with a cost map: one variant per failure, each with its own
//! message (rpiece's counterpart is `error(SYSTEM, ...)` and its text).

use radfarm_actors::remote::{AdmissionError, TransportError};
use radfarm_actors::JobError;
use std::path::PathBuf;

/// Why a farm render, or a worker's part of one, cannot go on.
#[derive(Debug, thiserror::Error)]
pub enum FarmError {
    /// The scene could not be loaded (on a worker: the unpacked bundle).
    #[error("{0}")]
    Scene(#[from] crate::scene::SceneError),
    /// The scene could not be bundled, or a received bundle is bad.
    #[error("{0}")]
    Bundle(#[from] crate::bundle::BundleError),
    /// A received view does not set up (Radiance's `setview` checks).
    #[error("bad view of frame {frame}: {source}")]
    View {
        frame: usize,
        source: crate::view::ViewError,
    },
    /// A job setup that does not decode as one.
    #[error("undecodable job setup: {0}")]
    SetupDecode(#[from] rmp_serde::decode::Error),
    /// A piece of a frame there is no view for.
    #[error("no view for frame {0}")]
    NoView(u32),
    /// A pixel a piece delivers that its sampling did not render.
    #[error("pixel ({x}, row {row}) not rendered")]
    PixelMissing { x: u32, row: u32 },
    /// A shared base line that does not encode.
    #[error("cannot encode a shared line: {0}")]
    LineEncode(#[from] rmp_serde::encode::Error),
    /// The job itself is malformed (the actors' checks).
    #[error("{0}")]
    Job(#[from] JobError),
    /// The shared secret could not be had, or listening is refused.
    #[error("{0}")]
    Admission(#[from] AdmissionError),
    /// The transport's runtime did not start.
    #[error("cannot start the transport: {0}")]
    Runtime(std::io::Error),
    /// The server could not listen on its address.
    #[error("cannot listen on {addr}: {source}")]
    Listen {
        addr: std::net::SocketAddr,
        source: TransportError,
    },
}

/// What is wrong with a cost map file (`render --cost-map`'s output, read
/// by `render simulate`).
#[derive(Debug, thiserror::Error)]
pub enum CostMapError {
    #[error("{}: {source}", path.display())]
    Read {
        path: PathBuf,
        source: std::io::Error,
    },
    #[error("{}: not a cost map: {source}", path.display())]
    Parse {
        path: PathBuf,
        source: serde_json::Error,
    },
    #[error("{}: {costs} costs for a {width}x{height} map", path.display())]
    Size {
        path: PathBuf,
        costs: usize,
        width: u32,
        height: u32,
    },
    #[error("{}: not the cost map of a window render", path.display())]
    NotWindows { path: PathBuf },
    #[error("{}: a {found_width}x{found_height} picture, the sequential map is {width}x{height}", path.display())]
    OtherPicture {
        path: PathBuf,
        found_width: u32,
        found_height: u32,
        width: u32,
        height: u32,
    },
    #[error("{}: its pieces are not the {windows} windows of a {width}x{height} picture", path.display())]
    NotTheWindows {
        path: PathBuf,
        windows: u32,
        width: u32,
        height: u32,
    },
}
