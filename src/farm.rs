//! The renderer as the actors see it: [`radfarm_actors::PieceRenderer`]
//! over rpict's pixel sampling (`pict`), one frame's primary rays per view.
//!
//! This is the seam of DESIGN.md section 1: the actors hand out pieces
//! (runs of scanbars, or windows), relay shared base lines as opaque blobs
//! and broadcast ambient records; this module turns each piece into pixels
//! with the same `pict` code the sequential render uses. Coordinates: the
//! actors count rows from the top, `pict` counts rpict's y from the bottom.

use crate::ambient::AmbientRecord;
use crate::color::Color;
use crate::costmap::{thread_cpu_seconds, PieceCost, PixelCosts};
use crate::pict::{self, BarsOutput, BaseLine, Memo, PictParams};
use crate::random::RandomKey;
use crate::raytrace::{take_counts, RayCounts};
use crate::render::{FrameRays, Renderer};
use crate::view::View;
use radfarm_actors::AmbientSink;
use radfarm_actors::{
    Blob, CostMeasure, Piece, PieceCounters, PieceError, PieceIo, PieceKind, PieceOutput,
    PieceRenderer, PixelBlock, Rect, SharedLine, Speculation,
};
use std::collections::HashMap;
use std::sync::{Arc, Mutex, OnceLock};

/// The actors' bar layout for `params`: the rows each of pict's scanbars
/// delivers, top first.
pub fn actor_bars(params: &PictParams) -> Vec<radfarm_actors::BarSpan> {
    let h = params.height;
    pict::scanbars(params)
        .iter()
        .map(|b| {
            let rows = b.rows();
            radfarm_actors::BarSpan {
                y0: h - 1 - rows.end(),
                y1: h - rows.start(),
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
    pub views: Vec<View>,
    pub params: PictParams,
    pub jitter: f64,
    pending: Mutex<HashMap<u64, Pending>>,
    /// Every ray this client traced for pieces, by kind.
    totals: Mutex<RayCounts>,
    /// Rays traced for `static`'s cost estimate (not part of the picture).
    estimate: Mutex<RayCounts>,
    /// Ambient records this client made and has not yet handed out.
    outbox: Arc<Mutex<Vec<AmbientRecord>>>,
    /// The ambient-store's sink, once the first piece has given it: records
    /// then leave in batches of `live_batch` while pieces render.
    sink: Arc<OnceLock<AmbientSink<AmbientRecord>>>,
    /// Records per batch handed to the sink during a piece (0: only at the
    /// end of each piece).
    pub live_batch: usize,
    /// Where to record what each piece (and each pixel of a window) cost,
    /// for `--cost-map`.
    pub costs: Option<Arc<PixelCosts>>,
}

impl FarmRenderer {
    pub fn new(renderer: Arc<Renderer>, views: Vec<View>, params: PictParams, jitter: f64) -> Self {
        FarmRenderer {
            renderer,
            views,
            params,
            jitter,
            pending: Mutex::new(HashMap::new()),
            totals: Mutex::new(RayCounts::default()),
            estimate: Mutex::new(RayCounts::default()),
            outbox: Arc::new(Mutex::new(Vec::new())),
            sink: Arc::new(OnceLock::new()),
            live_batch: 0,
            costs: None,
        }
    }

    /// Hands every ambient record this client's cache makes to the other
    /// clients (the paper's ambient broadcast). Replaces any other
    /// subscriber of the cache. Records go out every `live_batch` records
    /// while a piece renders (if above 0) and at the end of every piece, so
    /// that clients rendering neighbouring pieces at the same time do not
    /// each compute the same records.
    pub fn share_ambient(&self) {
        if let Some(calc) = &self.renderer.ambient {
            let (outbox, sink) = (Arc::clone(&self.outbox), Arc::clone(&self.sink));
            let live = self.live_batch;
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
        if self.live_batch > 0 && self.sink.get().is_none() {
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

    fn rays(&self, frame: u32) -> Result<FrameRays<'_>, String> {
        let view = self
            .views
            .get(frame as usize)
            .ok_or_else(|| format!("no view for frame {frame}"))?;
        Ok(FrameRays {
            renderer: &self.renderer,
            view,
            width: self.params.width,
            height: self.params.height,
            jitter: self.jitter,
            frame,
        })
    }

    /// The pixels of `rect` (rows from the top) read with `get(x, rpict_y)`.
    fn block(
        &self,
        rect: Rect,
        get: impl Fn(u32, u32) -> Option<Color>,
    ) -> Result<PixelBlock, String> {
        let h = self.params.height;
        let mut rgb = Vec::with_capacity(rect.area() as usize);
        for row in rect.y0..rect.y1 {
            for x in rect.x0..rect.x1 {
                let c = get(x, h - 1 - row)
                    .ok_or_else(|| format!("pixel ({x}, row {row}) not rendered"))?;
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
    ) -> Result<PixelBlock, String> {
        if piece.boundary_below().is_some() {
            let data = rmp_serde::to_vec(&out.bottom).map_err(|e| e.to_string())?;
            io.publish_line(SharedLine {
                frame: piece.frame,
                boundary: piece.boundary_below().unwrap_or_default(),
                data: Blob(data),
            });
        }
        self.block(piece.rect, |x, y| out.get(x, y))
    }
}

fn fail(piece: &Piece, reason: impl Into<String>) -> PieceError {
    PieceError::Render {
        piece: piece.id.0,
        reason: reason.into(),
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
        let mut memo = Memo::for_area(&self.params, piece.rect.width(), piece.rect.height());
        match &piece.kind {
            PieceKind::Window => {
                let r = piece.rect;
                let h = self.params.height;
                let w = pict::Rect {
                    x0: r.x0,
                    y0: h - r.y1,
                    width: r.width(),
                    height: r.height(),
                };
                let out = match &self.costs {
                    Some(c) => pict::render_window(&self.params, w, &c.recorder(&rays), &mut memo),
                    None => pict::render_window(&self.params, w, &rays, &mut memo),
                };
                let width = r.width();
                let pixels = self
                    .block(r, |x, y| {
                        let row = (h - r.y0 - 1) - y; // rows from the window's top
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
                let out = pict::render_bars(&self.params, bars, above.as_ref(), &rays, &mut memo);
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
        let rec = pict::reconcile(&self.params, &output, &above, &rays, &mut memo);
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
        bars: &[radfarm_actors::BarSpan],
        rays_per_bar: u32,
        by: CostMeasure,
    ) -> Vec<f64> {
        let Ok(rays) = self.rays(frame) else {
            return vec![1.0; bars.len()];
        };
        let h = self.params.height;
        bars.iter()
            .enumerate()
            .map(|(i, b)| {
                let _ = take_counts();
                // The shadow cache saves intersections; start each bar
                // without it so its count is a function of the bar alone.
                crate::render::forget_blockers();
                for k in 0..rays_per_bar {
                    let key = RandomKey::pixel(frame, i as u32, k, u32::MAX);
                    let x = (key.get(0) * f64::from(self.params.width)) as u32;
                    let row = b.y0 + (key.get(1) * f64::from(b.y1 - b.y0)) as u32;
                    let y = h - 1 - row.min(b.y1 - 1);
                    if let Some((ray, tmax)) =
                        rays.primary_ray(key, x.min(self.params.width - 1), y)
                    {
                        self.renderer.trace_primary(&ray, tmax, key.child(1));
                    }
                }
                let c = take_counts();
                self.estimate.lock().expect("estimate lock").merge(&c);
                match by {
                    CostMeasure::Rays => c.total() as f64,
                    CostMeasure::Intersections => c.intersections as f64,
                }
            })
            .collect()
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
