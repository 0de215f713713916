//! radfarm-actors: the distributed system (server, client, ambient-store,
//! scanline-relay and one supervisor per partitioning strategy). It knows
//! pieces, scanlines, ambient records and clients, and never a ray.
//!
//! The design follows Villatoro, Nebro & Fernández, "Distributed
//! implementation of Radiance using PVM": the strategies are pure policies
//! ([`policy`]) run either by the actors or by the simulator ([`sim`]).
//!
//! Layout: [`messages`] holds every wire message (plain serde data, no actor
//! addresses); [`renderer`] the [`PieceRenderer`] trait the radfarm crate
//! implements; [`server`], [`client`], [`ambient`] and [`relay`] the actors;
//! [`local`] starts a server and K clients in one process; [`remote`] is the
//! transport across hosts. Pieces render on
//! tokio's blocking pool ([`worker`]), never on an actix arbiter thread.

pub mod ambient;
pub mod assembly;
pub mod client;
pub mod job;
pub mod layout;
pub mod link;
pub mod local;
pub mod messages;
pub mod policy;
pub mod relay;
pub mod remote;
pub mod renderer;
pub mod server;
pub mod sim;
pub mod stats;
pub mod worker;

pub use assembly::FrameImage;
pub use client::{Client, ClientConfig};
pub use job::{Job, JobError, StrategyConfig};
pub use layout::{BarSpan, Rect};
pub use link::{ClientExit, JoinVia, ServerLink};
pub use local::{run_local, LocalJob};
pub use messages::{
    AmbientBatch, Blob, ClientId, LineAbove, Piece, PieceCounters, PieceId, PieceKind, PixelBlock,
    Refusal, SharedLine,
};
pub use policy::window::WindowOrder;
pub use renderer::{
    AmbientSink, CostMeasure, PieceError, PieceIo, PieceOutput, PieceRenderer, Speculation,
};
pub use server::{JobOutput, Server, ServerConfig};
pub use stats::{ClientStats, JobStats};
