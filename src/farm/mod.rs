//! The distributed render as the renderer sees it (rpiece and ranimate's
//! part of Radiance; DESIGN.md sections 1 and 5): the seam between the
//! ray tracer and the actor system of `radfarm-actors`.
//!
//! Files, each importing only those before it:
//! - `error`: [`FarmError`] and [`CostMapError`], what can stop a farm render.
//! - `settings`: [`RenderSettings`], every rpict option a render client
//!   needs, as typed data made once by the command line.
//! - `costmap`: per-pixel and per-piece cost maps (`--cost-map`,
//!   `render simulate`).
//! - `renderer`: [`FarmRenderer`], the actors' `PieceRenderer` over rpict's
//!   pixel sampling, and the actors' bar layout.
//! - `estimate`: the `static` strategy's cost estimate of each scanbar.
//! - `setup`: [`JobSetup`], the scene bundle and settings a worker receives,
//!   and the worker's renderer made from it.
//! - `transport`: the transport configuration server and worker share, and
//!   the listening server.
//! - `job`: [`render_farm`], one job of the actor system from a plain
//!   [`FarmConfig`].
//!
//! Coordinates: the actors count rows from the top, rpict's `pict` counts
//! y from the bottom; [`crate::image::flip_y`] converts either way.

mod costmap;
mod error;
mod estimate;
mod job;
mod renderer;
mod settings;
mod setup;
#[cfg(feature = "test-hooks")]
mod slowed;
mod transport;

pub use costmap::{
    thread_cpu_seconds, BarEstimate, CostMapFile, CostRecorder, PieceCost, PixelCosts,
};
pub use error::{CostMapError, FarmError};
pub use estimate::bar_estimates;
pub use job::{render_farm, FarmConfig, FarmResult, Strategy};
pub use renderer::{actor_bars, FarmRenderer};
pub use settings::RenderSettings;
pub use setup::JobSetup;
#[cfg(feature = "test-hooks")]
pub use slowed::Slowed;
pub use transport::{run_listening, transport_config, ListenConfig, TRANSPORT_QUEUE};

/// The seed of the `random` window order (`--order random`), the same on
/// every run so that a render can be repeated.
pub const WINDOW_ORDER_SEED: u64 = 0x5eed;
