//! The renderer as the actors see it: something that turns a piece into
//! pixels, reading and publishing shared base lines and ambient records.
//!
//! This is the boundary between the distributed system and rpict's pixel
//! loop (rpict.c `render`/`fillscanbar`, ambient.c for the records). The
//! actors call it on worker threads, never on an actix arbiter thread.

use serde::de::DeserializeOwned;
use serde::Serialize;

use crate::layout::BarSpan;
use crate::messages::{Blob, PieceCounters, PixelBlock, SharedLine};

pub use crate::messages::Piece;

/// How the `static` strategy's cost estimate counts work (`--estimate-by`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub enum CostMeasure {
    /// Total rays spawned by the sample rays.
    Rays,
    /// Ray/object intersection tests made by the sample rays.
    Intersections,
}

/// Why a piece failed. The piece goes back to the pool.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum PieceError {
    /// The renderer refused or could not finish the piece.
    #[error("piece {piece}: {reason}")]
    Render {
        /// The piece's id.
        piece: u64,
        /// What went wrong.
        reason: String,
    },
    /// A shared line or ambient record could not be decoded.
    #[error("piece {piece}: bad shared data: {reason}")]
    BadData {
        /// The piece's id.
        piece: u64,
        /// What went wrong.
        reason: String,
    },
}

/// That a piece went on without its base line above, and what it needs to
/// settle its pixels once the line arrives.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct Speculation {
    /// The boundary whose line the piece did not have.
    pub boundary: u32,
    /// The renderer's own notes (memoised samples, guessed density), handed
    /// back to [`PieceRenderer::reconcile`] unchanged.
    pub memo: Blob,
}

/// What [`PieceRenderer::render`] returns.
#[derive(Clone, Debug, PartialEq)]
pub struct PieceOutput {
    /// The piece's pixels (exactly `piece.rect`).
    pub pixels: PixelBlock,
    /// Rays and reconciliation counts.
    pub counters: PieceCounters,
    /// `Some` if the line above was missing and the piece speculated; the
    /// client then calls `reconcile` when the line arrives and only sends the
    /// reconciled pixels.
    pub speculated: Option<Speculation>,
}

/// A handle that sends ambient records to a client's ambient-store from any
/// thread, at any time (not only between pieces): see
/// [`PieceIo::ambient_sink`].
pub type AmbientSink<A> = std::sync::Arc<dyn Fn(Vec<A>) + Send + Sync>;

/// A piece's connection to the rest of the system while it renders.
pub trait PieceIo<A> {
    /// The base line above the piece, if it has arrived. Never blocks: if it
    /// returns `None`, the piece speculates and returns a [`Speculation`].
    fn line_above(&mut self) -> Option<SharedLine>;

    /// Publishes the base line below the piece (sent on at once, so the
    /// neighbour can start with it). Call at most once per piece.
    fn publish_line(&mut self, line: SharedLine);

    /// Hands new ambient records to this client's ambient-store, which
    /// batches them out to the other clients.
    fn publish_ambient(&mut self, records: Vec<A>);

    /// A sink into the same ambient-store that outlives the piece, so a
    /// renderer can hand out records the moment it makes them, while a
    /// long piece is still rendering (the other clients then need not
    /// recompute them). `None` if this io has no store behind it.
    fn ambient_sink(&self) -> Option<AmbientSink<A>> {
        None
    }
}

/// A renderer the actors can drive. One instance per client, shared by its
/// worker threads.
pub trait PieceRenderer: Send + Sync + 'static {
    /// One ambient record (Radiance's `AMBVAL`), as broadcast to other clients.
    type Ambient: Serialize + DeserializeOwned + Clone + Send + Unpin + 'static;

    /// Renders `piece`. For a bar piece with `LineAbove::Relay`, asks
    /// `io.line_above()`; if absent, speculates and says so in the output.
    /// Publishes the line below through `io` when the piece asks for it.
    fn render(
        &self,
        piece: &Piece,
        io: &mut dyn PieceIo<Self::Ambient>,
    ) -> Result<PieceOutput, PieceError>;

    /// Settles a speculated piece now that `line` (its line above) is here.
    /// Returns the final output with `speculated: None`; may publish the
    /// piece's line below now if it held it back.
    fn reconcile(
        &self,
        piece: &Piece,
        line: &SharedLine,
        output: PieceOutput,
        io: &mut dyn PieceIo<Self::Ambient>,
    ) -> Result<PieceOutput, PieceError>;

    /// Estimated cost of each of `bars` of `frame`, from `rays_per_bar`
    /// random primary rays per bar counted `by` rays or intersections.
    fn estimate_cost(
        &self,
        frame: u32,
        bars: &[BarSpan],
        rays_per_bar: u32,
        by: CostMeasure,
    ) -> Vec<f64>;

    /// Inserts ambient records computed by other clients. Called from the
    /// ambient-store's own thread while pieces render.
    fn add_ambient(&self, records: &[Self::Ambient]);
}

/// Cost estimates for every frame, as the `static` strategy needs them.
pub fn estimate_frames<R: PieceRenderer>(
    renderer: &R,
    frames: u32,
    bars: &[BarSpan],
    rays_per_bar: u32,
    by: CostMeasure,
) -> Vec<Vec<f64>> {
    (0..frames)
        .map(|f| renderer.estimate_cost(f, bars, rays_per_bar, by))
        .collect()
}
