//! The renderer as the actors see it: [`radfarm_actors::PieceRenderer`]
//! over rpict's pixel sampling (`pict`), one frame's primary rays per view
//! (rpiece's part of Radiance: each process renders the pieces it is
//! given with rpict's own code).
//!
//! This is the seam of DESIGN.md section 1: the actors hand out pieces
//! (runs of scanbars, or windows), relay shared base lines as opaque blobs
//! and broadcast ambient records; this module turns each piece into pixels
//! with the same `pict` code the sequential render uses. Coordinates: the
//! actors count rows from the top, `pict` counts rpict's y from the bottom;
//! [`flip_y`] converts.

use super::costmap::{thread_cpu_seconds, PieceCost, PixelCosts};
use super::{FarmError, RenderSettings};
use crate::ambient::AmbientRecord;
use crate::color::Color;
use crate::image::flip_y;
use crate::pict::{self, BarsOutput, BaseLine, Memo, PictParams};
use crate::raytrace::{take_counts, RayCounts};
use crate::render::{FrameRays, Renderer};
use crate::view::View;
use radfarm_actors::AmbientSink;
use radfarm_actors::{
    BarSpan, Blob, CostMeasure, Piece, PieceCounters, PieceError, PieceIo, PieceKind, PieceOutput,
    PieceRenderer, PixelBlock, Rect, SharedLine, Speculation,
};
use std::collections::HashMap;
use std::sync::{Arc, Mutex, OnceLock};

/// The actors' bar layout for `params`: the rows each of pict's scanbars
/// delivers, top first.
pub fn actor_bars(params: &PictParams) -> Vec<BarSpan> {
    let h = params.height;
    pict::scanbars(params)
        .iter()
        .map(|b| {
            let rows = b.rows();
            BarSpan {
                y0: flip_y(h, *rows.end()),
                y1: flip_y(h, *rows.start()) + 1,
            }
        })
        .collect()
}

/// A speculated piece kept on this client until its line above arrives.
struct Pending {
    output: BarsOutput,
    memo: Memo,
}

/// One client's renderer: the scene, the frames' views and the sampling
/// settings, shared by the client's worker threads.
pub struct FarmRenderer {
    pub renderer: Arc<Renderer>,
    /// The views, sampling and ambient sharing of the render.
    pub settings: RenderSettings,
    pending: Mutex<HashMap<u64, Pending>>,
    /// Every ray this client traced for pieces, by kind.
    totals: Mutex<RayCounts>,
    /// Rays traced for `static`'s cost estimate (not part of the picture).
    pub(super) estimate: Mutex<RayCounts>,
    /// Ambient records this client made and has not yet handed out.
    outbox: Arc<Mutex<Vec<AmbientRecord>>>,
    /// The ambient-store's sink, once the first piece has given it: records
    /// then leave in batches of `ambient_batch` while pieces render.
    sink: Arc<OnceLock<AmbientSink<AmbientRecord>>>,
    /// Where to record what each piece (and each pixel of a window) cost,
    /// for `--cost-map`.
    pub costs: Option<Arc<PixelCosts>>,
}

impl FarmRenderer {
    /// A client's renderer: `renderer` with the views and sampling of
    /// `settings`.
    pub fn new(renderer: Arc<Renderer>, settings: RenderSettings) -> Self {
        FarmRenderer {
            renderer,
            settings,
            pending: Mutex::new(HashMap::new()),
            totals: Mutex::new(RayCounts::default()),
            estimate: Mutex::new(RayCounts::default()),
            outbox: Arc::new(Mutex::new(Vec::new())),
            sink: Arc::new(OnceLock::new()),
            costs: None,
        }
    }

    /// Hands every ambient record this client's cache makes to the other
    /// clients (the paper's ambient broadcast). Replaces any other
    /// subscriber of the cache. Records go out every `ambient_batch` records
    /// while a piece renders (if above 0) and at the end of every piece, so
    /// that clients rendering neighbouring pieces at the same time do not
    /// each compute the same records.
    pub fn share_ambient(&self) {
        if let Some(calc) = &self.renderer.ambient {
            let (outbox, sink) = (Arc::clone(&self.outbox), Arc::clone(&self.sink));
            let live = self.settings.ambient_batch;
            calc.cache.set_subscriber(move |r| {
                let mut out = outbox.lock().unwrap_or_else(|e| e.into_inner());
                out.push(*r);
                if live > 0 && out.len() >= live {
                    if let Some(sink) = sink.get() {
                        let records = std::mem::take(&mut *out);
                        drop(out);
                        sink(records);
                    }
                }
            });
        }
    }

    /// Keeps the piece io's ambient sink for records made during pieces.
    fn take_sink(&self, io: &dyn PieceIo<AmbientRecord>) {
        if self.settings.ambient_batch > 0 && self.sink.get().is_none() {
            if let Some(s) = io.ambient_sink() {
                let _ = self.sink.set(s);
            }
        }
    }

    /// Sends the records made since the last piece through the piece's io.
    fn flush_ambient(&self, io: &mut dyn PieceIo<AmbientRecord>) {
        let records = std::mem::take(&mut *self.outbox.lock().unwrap_or_else(|e| e.into_inner()));
        if !records.is_empty() {
            io.publish_ambient(records);
        }
    }

    /// The sampling of the render.
    pub fn params(&self) -> &PictParams {
        &self.settings.pict
    }

    /// The view of frame `frame`.
    fn view(&self, frame: u32) -> Result<&View, FarmError> {
        let views = &self.settings.views;
        views.get(frame as usize).ok_or(FarmError::NoView(frame))
    }

    pub(super) fn rays(&self, frame: u32) -> Result<FrameRays<'_>, FarmError> {
        let s = &self.settings;
        Ok(FrameRays {
            renderer: &self.renderer,
            view: self.view(frame)?,
            width: s.pict.width,
            height: s.pict.height,
            jitter: s.jitter,
            frame: s.keyed_frame(frame),
        })
    }

    /// The pixels of `rect` (rows from the top) read with `get(x, rpict_y)`.
    fn block(
        &self,
        rect: Rect,
        get: impl Fn(u32, u32) -> Option<Color>,
    ) -> Result<PixelBlock, FarmError> {
        let h = self.params().height;
        let mut rgb = Vec::with_capacity(rect.area() as usize);
        for row in rect.y0..rect.y1 {
            for x in rect.x0..rect.x1 {
                let c = get(x, flip_y(h, row)).ok_or(FarmError::PixelMissing { x, row })?;
                rgb.push([c.x as f32, c.y as f32, c.z as f32]);
            }
        }
        Ok(PixelBlock::from_rgb(rect, &rgb))
    }

    /// Rays traced by this client so far, by kind.
    pub fn totals(&self) -> RayCounts {
        *self.totals.lock().expect("totals lock")
    }

    /// Rays traced for the cost estimate, by kind.
    pub fn estimate_totals(&self) -> RayCounts {
        *self.estimate.lock().expect("estimate lock")
    }

    /// This thread's counts since the piece began, added to the totals.
    fn counters(&self) -> PieceCounters {
        let c = take_counts();
        self.totals.lock().expect("totals lock").merge(&c);
        PieceCounters {
            rays: c.total(),
            primary_rays: c.primary,
            reconciled_pixels: 0,
        }
    }

    fn bars_output(
        &self,
        piece: &Piece,
        out: &BarsOutput,
        io: &mut dyn PieceIo<AmbientRecord>,
    ) -> Result<PixelBlock, FarmError> {
        if piece.boundary_below().is_some() {
            let data = rmp_serde::to_vec(&out.bottom)?;
            io.publish_line(SharedLine {
                frame: piece.frame,
                boundary: piece.boundary_below().unwrap_or_default(),
                data: Blob(data),
            });
        }
        self.block(piece.rect, |x, y| out.get(x, y))
    }
}

fn fail(piece: &Piece, reason: impl ToString) -> PieceError {
    PieceError::Render {
        piece: piece.id.0,
        reason: reason.to_string(),
    }
}

fn decode_line(piece: &Piece, line: &SharedLine) -> Result<BaseLine, PieceError> {
    rmp_serde::from_slice(&line.data.0).map_err(|e| PieceError::BadData {
        piece: piece.id.0,
        reason: e.to_string(),
    })
}

impl FarmRenderer {
    fn render_piece(
        &self,
        piece: &Piece,
        io: &mut dyn PieceIo<AmbientRecord>,
    ) -> Result<PieceOutput, PieceError> {
        let _ = take_counts();
        self.take_sink(io);
        let rays = self.rays(piece.frame).map_err(|e| fail(piece, e))?;
        let params = self.params();
        let mut memo = Memo::for_area(params, piece.rect.width(), piece.rect.height());
        match &piece.kind {
            PieceKind::Window => {
                let r = piece.rect;
                let h = params.height;
                let w = pict::Rect {
                    x0: r.x0,
                    y0: flip_y(h, r.y1 - 1),
                    width: r.width(),
                    height: r.height(),
                };
                let out = match &self.costs {
                    Some(c) => pict::render_window(params, w, &c.recorder(&rays), &mut memo),
                    None => pict::render_window(params, w, &rays, &mut memo),
                };
                let width = r.width();
                let pixels = self
                    .block(r, |x, y| {
                        let row = flip_y(h, y) - r.y0; // rows from the window's top
                        out.pixels.get((row * width + (x - r.x0)) as usize).copied()
                    })
                    .map_err(|e| fail(piece, e))?;
                self.flush_ambient(io);
                Ok(PieceOutput {
                    pixels,
                    counters: self.counters(),
                    speculated: None,
                })
            }
            PieceKind::Bars { first, spans, .. } => {
                let bars = *first as usize..*first as usize + spans.len();
                let above = match piece.boundary_above() {
                    Some(_) => io
                        .line_above()
                        .map(|l| decode_line(piece, &l))
                        .transpose()?,
                    None => None,
                };
                let out = pict::render_bars(params, bars, above.as_ref(), &rays, &mut memo);
                if out.speculation.is_some() {
                    let pixels = self
                        .block(piece.rect, |x, y| out.get(x, y))
                        .map_err(|e| fail(piece, e))?;
                    let boundary = piece.boundary_above().unwrap_or_default();
                    self.pending
                        .lock()
                        .expect("pending lock")
                        .insert(piece.id.0, Pending { output: out, memo });
                    let speculated = Some(Speculation {
                        boundary,
                        memo: Blob(Vec::new()),
                    });
                    self.flush_ambient(io);
                    return Ok(PieceOutput {
                        pixels,
                        counters: self.counters(),
                        speculated,
                    });
                }
                let pixels = self
                    .bars_output(piece, &out, io)
                    .map_err(|e| fail(piece, e))?;
                self.flush_ambient(io);
                Ok(PieceOutput {
                    pixels,
                    counters: self.counters(),
                    speculated: None,
                })
            }
        }
    }
}

impl PieceRenderer for FarmRenderer {
    type Ambient = AmbientRecord;

    fn render(
        &self,
        piece: &Piece,
        io: &mut dyn PieceIo<AmbientRecord>,
    ) -> Result<PieceOutput, PieceError> {
        let start = thread_cpu_seconds();
        let out = self.render_piece(piece, io);
        if let (Some(costs), Ok(out)) = (&self.costs, &out) {
            let seconds = thread_cpu_seconds() - start;
            costs.add_piece(PieceCost::of(&piece.rect, &out.counters, seconds));
        }
        out
    }

    fn reconcile(
        &self,
        piece: &Piece,
        line: &SharedLine,
        _output: PieceOutput,
        io: &mut dyn PieceIo<AmbientRecord>,
    ) -> Result<PieceOutput, PieceError> {
        let _ = take_counts();
        let above = decode_line(piece, line)?;
        let Pending { output, mut memo } = self
            .pending
            .lock()
            .expect("pending lock")
            .remove(&piece.id.0)
            .ok_or_else(|| fail(piece, "reconcile of a piece that did not speculate"))?;
        let rays = self.rays(piece.frame).map_err(|e| fail(piece, e))?;
        let rec = pict::reconcile(self.params(), &output, &above, &rays, &mut memo);
        let pixels = self
            .bars_output(piece, &rec.output, io)
            .map_err(|e| fail(piece, e))?;
        let mut counters = self.counters();
        counters.reconciled_pixels = rec.added;
        self.flush_ambient(io);
        Ok(PieceOutput {
            pixels,
            counters,
            speculated: None,
        })
    }

    fn estimate_cost(
        &self,
        frame: u32,
        bars: &[BarSpan],
        rays_per_bar: u32,
        by: CostMeasure,
    ) -> Vec<f64> {
        self.estimate_bars(frame, bars, rays_per_bar, by)
    }

    fn add_ambient(&self, records: &[AmbientRecord]) {
        if let Some(calc) = &self.renderer.ambient {
            for r in records {
                // Validated on insertion; records from elsewhere are not re-published.
                calc.cache.insert(*r);
            }
        }
    }
}
