//! A client's render threads: every piece runs on a thread of tokio's
//! blocking pool, so that no CPU work ever runs on an actix arbiter thread
//! (actix's own advice, `SyncArbiter` in examples/fibonacci.rs, for the same
//! reason). A thread runs the renderer on one piece and reports back to the
//! client actor by message.

use std::collections::HashMap;
use std::sync::Arc;
use std::time::{Duration, Instant};

use actix::{Actor, Addr, Handler, Message};
use parking_lot::Mutex;

use crate::messages::SharedLine;
use crate::renderer::{AmbientSink, Piece, PieceError, PieceIo, PieceOutput, PieceRenderer};

/// Lines a client has (published by its own pieces or relayed to it), keyed
/// by (frame, boundary). Read by the worker threads without the actor.
pub type LineCache = Arc<Mutex<HashMap<(u32, u32), SharedLine>>>;

/// What a worker thread is asked to do.
pub enum WorkItem {
    /// Render a piece.
    Render(Piece),
    /// Settle a speculated piece with its line above.
    Reconcile(Piece, SharedLine, PieceOutput),
}

/// A worker's result, sent to the client actor.
pub struct WorkDone {
    /// The piece.
    pub piece: Piece,
    /// Whether this was a reconciliation.
    pub reconcile: bool,
    /// The renderer's answer.
    pub result: Result<PieceOutput, PieceError>,
    /// Thread time spent.
    pub busy: Duration,
}

impl Message for WorkDone {
    type Result = ();
}

/// A line a piece published, sent to the client actor.
pub struct Published(pub SharedLine);

impl Message for Published {
    type Result = ();
}

/// Ambient records a piece made, sent to the client's ambient-store.
pub struct LocalRecords<A>(pub Vec<A>);

impl<A: 'static> Message for LocalRecords<A> {
    type Result = ();
}

struct WorkerIo<'a, C: Actor, S: Actor> {
    piece: &'a Piece,
    lines: &'a LineCache,
    client: &'a Addr<C>,
    store: &'a Addr<S>,
}

impl<A, C, S> PieceIo<A> for WorkerIo<'_, C, S>
where
    A: Send + 'static,
    C: Actor + Handler<Published>,
    C::Context: actix::dev::ToEnvelope<C, Published>,
    S: Actor + Handler<LocalRecords<A>>,
    S::Context: actix::dev::ToEnvelope<S, LocalRecords<A>>,
{
    fn line_above(&mut self) -> Option<SharedLine> {
        let b = self.piece.boundary_above()?;
        self.lines.lock().get(&(self.piece.frame, b)).cloned()
    }

    fn publish_line(&mut self, line: SharedLine) {
        self.client.do_send(Published(line));
    }

    fn publish_ambient(&mut self, records: Vec<A>) {
        if !records.is_empty() {
            self.store.do_send(LocalRecords(records));
        }
    }

    fn ambient_sink(&self) -> Option<AmbientSink<A>> {
        let store = self.store.clone();
        Some(Arc::new(move |records: Vec<A>| {
            if !records.is_empty() {
                store.do_send(LocalRecords(records));
            }
        }))
    }
}

/// The render threads of one client: each work item runs as one task on
/// tokio's blocking pool (std threads beside the actix arbiter), and the
/// client keeps at most `threads` of them running. Under tokio's paused test
/// clock a running blocking task also holds virtual time still, so a client
/// busy rendering never looks silent to the server.
pub struct WorkerPool<R: PieceRenderer, C: Actor, S: Actor> {
    renderer: Arc<R>,
    lines: LineCache,
    client: Addr<C>,
    store: Addr<S>,
}

impl<R, C, S> WorkerPool<R, C, S>
where
    R: PieceRenderer,
    C: Actor + Handler<Published> + Handler<WorkDone>,
    C::Context: actix::dev::ToEnvelope<C, Published> + actix::dev::ToEnvelope<C, WorkDone>,
    S: Actor + Handler<LocalRecords<R::Ambient>>,
    S::Context: actix::dev::ToEnvelope<S, LocalRecords<R::Ambient>>,
{
    /// A pool rendering with `renderer`, reporting to `client` and handing
    /// ambient records to `store`.
    pub fn new(renderer: Arc<R>, lines: LineCache, client: Addr<C>, store: Addr<S>) -> Self {
        WorkerPool {
            renderer,
            lines,
            client,
            store,
        }
    }

    /// Runs an item on a blocking thread; its result comes back to the
    /// client as [`WorkDone`]. Must be called inside a tokio runtime.
    pub fn submit(&self, item: WorkItem) {
        let (renderer, lines) = (self.renderer.clone(), self.lines.clone());
        let (client, store) = (self.client.clone(), self.store.clone());
        tokio::task::spawn_blocking(move || {
            let done = work(item, &*renderer, &lines, &client, &store);
            client.do_send(done);
        });
    }
}

fn work<R, C, S>(
    item: WorkItem,
    renderer: &R,
    lines: &LineCache,
    client: &Addr<C>,
    store: &Addr<S>,
) -> WorkDone
where
    R: PieceRenderer,
    C: Actor + Handler<Published>,
    C::Context: actix::dev::ToEnvelope<C, Published>,
    S: Actor + Handler<LocalRecords<R::Ambient>>,
    S::Context: actix::dev::ToEnvelope<S, LocalRecords<R::Ambient>>,
{
    let t0 = Instant::now();
    let (piece, reconcile, result) = match item {
        WorkItem::Render(piece) => {
            let mut io = WorkerIo {
                piece: &piece,
                lines,
                client,
                store,
            };
            let r = renderer.render(&piece, &mut io);
            (piece, false, r)
        }
        WorkItem::Reconcile(piece, line, output) => {
            let mut io = WorkerIo {
                piece: &piece,
                lines,
                client,
                store,
            };
            let r = renderer.reconcile(&piece, &line, output, &mut io);
            (piece, true, r)
        }
    };
    WorkDone {
        piece,
        reconcile,
        result,
        busy: t0.elapsed(),
    }
}
