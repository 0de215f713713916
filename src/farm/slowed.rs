//! A test hook, built only with the `test-hooks` feature (which `cargo
//! test` turns on): a renderer whose pieces take longer, so that tests of
//! lost and frozen workers can act while a worker holds its pieces
//! (`render worker --slow-pieces MS`). No Radiance part.

use super::FarmRenderer;
use radfarm_actors::{
    BarSpan, CostMeasure, Piece, PieceError, PieceIo, PieceOutput, PieceRenderer, SharedLine,
};
use std::sync::Arc;
use std::time::Duration;

/// A renderer whose pieces take `delay` longer.
pub struct Slowed {
    pub inner: Arc<FarmRenderer>,
    pub delay: Duration,
}

impl PieceRenderer for Slowed {
    type Ambient = <FarmRenderer as PieceRenderer>::Ambient;

    fn render(
        &self,
        piece: &Piece,
        io: &mut dyn PieceIo<Self::Ambient>,
    ) -> Result<PieceOutput, PieceError> {
        std::thread::sleep(self.delay);
        self.inner.render(piece, io)
    }

    fn reconcile(
        &self,
        piece: &Piece,
        line: &SharedLine,
        output: PieceOutput,
        io: &mut dyn PieceIo<Self::Ambient>,
    ) -> Result<PieceOutput, PieceError> {
        self.inner.reconcile(piece, line, output, io)
    }

    fn estimate_cost(&self, frame: u32, bars: &[BarSpan], k: u32, by: CostMeasure) -> Vec<f64> {
        self.inner.estimate_cost(frame, bars, k, by)
    }

    fn add_ambient(&self, records: &[Self::Ambient]) {
        self.inner.add_ambient(records)
    }
}
