//! A client's render threads: plain std threads fed through a channel, so
//! that no CPU work ever runs on an actix arbiter thread (actix's own advice:
//! `SyncArbiter` in examples/fibonacci.rs). Each thread runs the renderer on
//! one piece at a time and reports back to the client actor by message.

use std::collections::HashMap;
use std::sync::Arc;
use std::time::{Duration, Instant};

use actix::{Actor, Addr, Handler, Message};
use crossbeam_channel::{Receiver, Sender};
use parking_lot::Mutex;

use crate::messages::SharedLine;
use crate::renderer::{Piece, PieceError, PieceIo, PieceOutput, PieceRenderer};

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
}

/// The worker threads of one client. Dropping it lets the threads end once
/// their current item is done.
pub struct WorkerPool {
    tx: Sender<WorkItem>,
}

impl WorkerPool {
    /// Starts `threads` threads rendering with `renderer`, reporting to
    /// `client` and handing ambient records to `store`.
    pub fn start<R, C, S>(
        threads: u32,
        renderer: Arc<R>,
        lines: LineCache,
        client: Addr<C>,
        store: Addr<S>,
    ) -> WorkerPool
    where
        R: PieceRenderer,
        C: Actor + Handler<Published> + Handler<WorkDone>,
        C::Context: actix::dev::ToEnvelope<C, Published> + actix::dev::ToEnvelope<C, WorkDone>,
        S: Actor + Handler<LocalRecords<R::Ambient>>,
        S::Context: actix::dev::ToEnvelope<S, LocalRecords<R::Ambient>>,
    {
        let (tx, rx) = crossbeam_channel::unbounded::<WorkItem>();
        for i in 0..threads.max(1) {
            let (rx, renderer, lines) = (rx.clone(), renderer.clone(), lines.clone());
            let (client, store) = (client.clone(), store.clone());
            std::thread::Builder::new()
                .name(format!("radfarm-worker-{i}"))
                .spawn(move || work(&rx, &*renderer, &lines, &client, &store))
                .expect("spawn a worker thread");
        }
        WorkerPool { tx }
    }

    /// Queues an item for the next free thread.
    pub fn submit(&self, item: WorkItem) {
        // The threads only end when the pool is dropped, so this cannot fail.
        let _ = self.tx.send(item);
    }
}

fn work<R, C, S>(rx: &Receiver<WorkItem>, renderer: &R, lines: &LineCache, client: &Addr<C>, store: &Addr<S>)
where
    R: PieceRenderer,
    C: Actor + Handler<Published> + Handler<WorkDone>,
    C::Context: actix::dev::ToEnvelope<C, Published> + actix::dev::ToEnvelope<C, WorkDone>,
    S: Actor + Handler<LocalRecords<R::Ambient>>,
    S::Context: actix::dev::ToEnvelope<S, LocalRecords<R::Ambient>>,
{
    while let Ok(item) = rx.recv() {
        let t0 = Instant::now();
        let (piece, reconcile, result) = match item {
            WorkItem::Render(piece) => {
                let mut io = WorkerIo { piece: &piece, lines, client, store };
                let r = renderer.render(&piece, &mut io);
                (piece, false, r)
            }
            WorkItem::Reconcile(piece, line, output) => {
                let mut io = WorkerIo { piece: &piece, lines, client, store };
                let r = renderer.reconcile(&piece, &line, output, &mut io);
                (piece, true, r)
            }
        };
        let busy = t0.elapsed();
        client.do_send(WorkDone { piece, reconcile, result, busy });
    }
}
