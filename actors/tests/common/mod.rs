//! A synthetic renderer for the actor tests: pixels are a pure function of
//! (frame, x, y), base lines encode their own (frame, boundary), every piece
//! makes a few ambient records with unique ids, and a per-pixel cost map
//! decides how long a piece spins. Hooks make chosen pieces fail once or hang.
#![allow(dead_code)]

use std::collections::{HashMap, HashSet};
use std::sync::Arc;

use crossbeam_channel::{Receiver, Sender};
use parking_lot::Mutex;
use radfarm_actors::layout::BarSpan;
use radfarm_actors::{
    Blob, CostMeasure, LineAbove, Piece, PieceCounters, PieceError, PieceIo, PieceKind,
    PieceOutput, PieceRenderer, PixelBlock, SharedLine, Speculation,
};
use rand::{Rng, SeedableRng};
use serde::{Deserialize, Serialize};

/// The value every sequential render gives pixel (x, y) of `frame`.
pub fn pixel(frame: u32, x: u32, y: u32) -> [f32; 3] {
    [x as f32 + 0.25, y as f32, frame as f32 * 1000.0 + 0.5]
}

/// One synthetic ambient record.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct Amb {
    pub origin: u32,
    pub n: u64,
}

/// What all renderers of one run saw, shared between them.
#[derive(Default)]
pub struct Tally {
    /// (frame, boundary) -> times published.
    pub published: Mutex<HashMap<(u32, u32), u32>>,
    /// Records made, by origin renderer.
    pub made: Mutex<Vec<Amb>>,
    /// (receiving renderer, record) -> times added.
    pub added: Mutex<HashMap<(u32, Amb), u32>>,
    /// Pieces that went on without their line above.
    pub speculated: Mutex<u64>,
}

/// Hang on the renderer's `nth` render call (0-based), or on piece `piece`
/// if given: tell `started` the piece id, wait on `release`, then go on.
pub struct Hang {
    pub nth: u64,
    pub piece: Option<u64>,
    pub started: tokio::sync::mpsc::UnboundedSender<u64>,
    pub release: Receiver<()>,
}

pub struct Synth {
    pub idx: u32,
    pub width: u32,
    pub cost: Arc<Vec<u32>>,
    pub tally: Arc<Tally>,
    pub records_per_piece: u64,
    pub fail_once: Mutex<HashSet<u64>>,
    pub fail_always: HashSet<u64>,
    pub hang: Option<Hang>,
    /// Told the id of every piece rendered.
    pub on_render: Option<tokio::sync::mpsc::UnboundedSender<u64>>,
    counter: Mutex<u64>,
    calls: Mutex<u64>,
}

/// A random per-pixel cost map (spin iterations), constant per 4x4 block.
pub fn random_costs(width: u32, height: u32, seed: u64, max: u32) -> Arc<Vec<u32>> {
    let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
    let blocks: Vec<u32> = (0..(width / 4 + 1) * (height / 4 + 1))
        .map(|_| rng.random_range(0..max))
        .collect();
    let bw = width / 4 + 1;
    Arc::new(
        (0..width * height)
            .map(|i| blocks[((i / width / 4) * bw + (i % width) / 4) as usize])
            .collect(),
    )
}

/// `n` renderers sharing one tally.
pub fn renderers(n: u32, width: u32, cost: &Arc<Vec<u32>>, tally: &Arc<Tally>) -> Vec<Synth> {
    (0..n)
        .map(|idx| Synth {
            idx,
            width,
            cost: cost.clone(),
            tally: tally.clone(),
            records_per_piece: 2,
            fail_once: Mutex::new(HashSet::new()),
            fail_always: HashSet::new(),
            hang: None,
            on_render: None,
            counter: Mutex::new(0),
            calls: Mutex::new(0),
        })
        .collect()
}

fn line_data(frame: u32, boundary: u32) -> Blob {
    Blob(format!("line {frame}:{boundary}").into_bytes())
}

fn spin(n: u64) {
    let mut x = 0u64;
    for i in 0..n {
        x = std::hint::black_box(x.wrapping_mul(31).wrapping_add(i));
    }
    std::hint::black_box(x);
}

impl Synth {
    fn pixels(&self, piece: &Piece, wrong: bool) -> PixelBlock {
        let r = piece.rect;
        let mut rgb = Vec::with_capacity(r.area() as usize);
        let mut work = 0u64;
        for y in r.y0..r.y1 {
            for x in r.x0..r.x1 {
                work += self.cost[(y * self.width + x) as usize] as u64;
                let mut p = pixel(piece.frame, x, y);
                if wrong && y == r.y0 {
                    p[0] = -1.0; // the speculated first row is wrong until reconciled
                }
                rgb.push(p);
            }
        }
        spin(work * 20);
        PixelBlock::from_rgb(r, &rgb)
    }

    fn check_line(&self, piece: &Piece, line: &SharedLine) -> Result<(), PieceError> {
        let want = line_data(piece.frame, piece.boundary_above().unwrap_or(0));
        if line.data != want
            || Some(line.boundary) != piece.boundary_above()
            || line.frame != piece.frame
        {
            return Err(PieceError::BadData {
                piece: piece.id.0,
                reason: format!("wrong line {line:?}"),
            });
        }
        Ok(())
    }
}

impl PieceRenderer for Synth {
    type Ambient = Amb;

    fn render(&self, piece: &Piece, io: &mut dyn PieceIo<Amb>) -> Result<PieceOutput, PieceError> {
        let call = {
            let mut c = self.calls.lock();
            *c += 1;
            *c - 1
        };
        if let Some(h) = &self.hang {
            if h.piece.map_or(h.nth == call, |p| p == piece.id.0) {
                let _ = h.started.send(piece.id.0);
                let _ = h.release.recv();
            }
        }
        if self.fail_once.lock().remove(&piece.id.0) || self.fail_always.contains(&piece.id.0) {
            return Err(PieceError::Render {
                piece: piece.id.0,
                reason: "synthetic failure".into(),
            });
        }
        if let Some(b) = piece.boundary_below() {
            *self
                .tally
                .published
                .lock()
                .entry((piece.frame, b))
                .or_default() += 1;
            io.publish_line(SharedLine {
                frame: piece.frame,
                boundary: b,
                data: line_data(piece.frame, b),
            });
        }
        let records: Vec<Amb> = (0..self.records_per_piece)
            .map(|_| {
                let mut c = self.counter.lock();
                *c += 1;
                Amb {
                    origin: self.idx,
                    n: *c,
                }
            })
            .collect();
        self.tally.made.lock().extend(records.iter().cloned());
        io.publish_ambient(records);
        let mut speculated = None;
        if let PieceKind::Bars {
            line_above: LineAbove::Relay,
            first,
            ..
        } = &piece.kind
        {
            match io.line_above() {
                Some(line) => self.check_line(piece, &line)?,
                None => {
                    *self.tally.speculated.lock() += 1;
                    speculated = Some(Speculation {
                        boundary: *first,
                        memo: Blob(vec![7]),
                    });
                }
            }
        }
        let pixels = self.pixels(piece, speculated.is_some());
        if let Some(tx) = &self.on_render {
            let _ = tx.send(piece.id.0);
        }
        let counters = PieceCounters {
            rays: piece.rect.area(),
            primary_rays: piece.rect.area(),
            reconciled_pixels: 0,
        };
        Ok(PieceOutput {
            pixels,
            counters,
            speculated,
        })
    }

    fn reconcile(
        &self,
        piece: &Piece,
        line: &SharedLine,
        output: PieceOutput,
        _io: &mut dyn PieceIo<Amb>,
    ) -> Result<PieceOutput, PieceError> {
        self.check_line(piece, line)?;
        assert_eq!(
            output.speculated.as_ref().map(|s| s.memo.clone()),
            Some(Blob(vec![7]))
        );
        let mut counters = output.counters;
        counters.reconciled_pixels += piece.rect.width() as u64;
        Ok(PieceOutput {
            pixels: self.pixels(piece, false),
            counters,
            speculated: None,
        })
    }

    fn estimate_cost(
        &self,
        _frame: u32,
        bars: &[BarSpan],
        _rays: u32,
        _by: CostMeasure,
    ) -> Vec<f64> {
        bars.iter()
            .map(|b| {
                (b.y0 * self.width..b.y1 * self.width)
                    .map(|i| self.cost[i as usize] as f64 + 1.0)
                    .sum()
            })
            .collect()
    }

    fn add_ambient(&self, records: &[Amb]) {
        let mut added = self.tally.added.lock();
        for r in records {
            *added.entry((self.idx, r.clone())).or_default() += 1;
        }
    }
}

/// Keeps the sender that releases hung pieces when dropped.
pub fn hang_channel() -> (Sender<()>, Receiver<()>) {
    crossbeam_channel::unbounded()
}

/// A hand-made client for server tests: forwards every message it gets to
/// the test's channel.
pub struct Probe(pub tokio::sync::mpsc::UnboundedSender<radfarm_actors::messages::ToClient>);

impl actix::Actor for Probe {
    type Context = actix::Context<Self>;
}

impl actix::Handler<radfarm_actors::messages::ToClient> for Probe {
    type Result = ();
    fn handle(&mut self, msg: radfarm_actors::messages::ToClient, _: &mut actix::Context<Self>) {
        let _ = self.0.send(msg);
    }
}
