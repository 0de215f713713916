//! The ambient-store: one per client, it holds the client's side of the
//! shared ambient cache (the paper's "parallel task to update the local
//! ambient values", section 4; Radiance's own sharing is ambient.c writing
//! `-af` files that other processes read). It batches the records its own
//! pieces make and sends them out, and inserts the batches of other clients
//! into the renderer on a thread of its own, so rendering never waits for an
//! insertion. A batch is delivered at most once, whatever the network does.

use std::collections::{HashMap, HashSet};
use std::sync::Arc;

use actix::prelude::*;
use crossbeam_channel::Sender;

use crate::messages::{AmbientBatch, Blob, ClientId, ToServer};
use crate::remote::Address;
use crate::renderer::PieceRenderer;
use crate::stats::wire_size;
use crate::worker::LocalRecords;

/// A batch from another client, forwarded by the client actor.
pub struct Incoming(pub AmbientBatch);

impl Message for Incoming {
    type Result = ();
}

/// Send what is in the outbox now.
pub struct Flush;

impl Message for Flush {
    type Result = ();
}

/// The job is done: send everything, then tell the server `Drained`.
pub struct Drain;

impl Message for Drain {
    type Result = ();
}

/// Stop: wait until every received batch is inserted, return the counts.
pub struct Finish;

/// What the store counted.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct StoreCounts {
    /// Records sent out.
    pub sent: u64,
    /// Records received and inserted.
    pub received: u64,
    /// Batches dropped as already seen.
    pub duplicates: u64,
    /// Batches dropped as undecodable or inconsistent.
    pub invalid: u64,
    /// Messages and bytes sent.
    pub messages: u64,
    /// Bytes sent.
    pub bytes: u64,
}

impl Message for Finish {
    type Result = StoreCounts;
}

/// One client's ambient-store.
pub struct AmbientStore<R: PieceRenderer> {
    client: ClientId,
    server: Address<ToServer>,
    outbox: Vec<R::Ambient>,
    batch: usize,
    next_seq: u64,
    seen: HashMap<ClientId, HashSet<u64>>,
    inserter: Option<Sender<Vec<R::Ambient>>>,
    inserted: Option<tokio::sync::oneshot::Receiver<()>>,
    counts: StoreCounts,
}

impl<R: PieceRenderer> AmbientStore<R> {
    /// A store for `client`, sending batches of `batch` records (or fewer
    /// on a flush) to `server`, inserting into `renderer`.
    pub fn new(
        client: ClientId,
        renderer: Arc<R>,
        server: Address<ToServer>,
        batch: usize,
    ) -> Self {
        let (tx, rx) = crossbeam_channel::unbounded::<Vec<R::Ambient>>();
        let (done_tx, done_rx) = tokio::sync::oneshot::channel();
        std::thread::Builder::new()
            .name(format!("radfarm-ambient-{}", client.0))
            .spawn(move || {
                while let Ok(records) = rx.recv() {
                    renderer.add_ambient(&records);
                }
                let _ = done_tx.send(());
            })
            .expect("spawn the ambient inserter thread");
        AmbientStore {
            client,
            server,
            outbox: Vec::new(),
            batch: batch.max(1),
            next_seq: 0,
            seen: HashMap::new(),
            inserter: Some(tx),
            inserted: Some(done_rx),
            counts: StoreCounts::default(),
        }
    }

    fn flush(&mut self) {
        if self.outbox.is_empty() {
            return;
        }
        let records = std::mem::take(&mut self.outbox);
        let payload = match rmp_serde::to_vec(&records) {
            Ok(p) => p,
            Err(e) => {
                tracing::error!(
                    "client {}: cannot encode ambient records: {e}",
                    self.client.0
                );
                return;
            }
        };
        let batch = AmbientBatch {
            origin: self.client,
            seq: self.next_seq,
            count: records.len() as u32,
            payload: Blob(payload),
        };
        self.next_seq += 1;
        self.counts.sent += records.len() as u64;
        let msg = ToServer::Ambient(batch);
        self.counts.messages += 1;
        self.counts.bytes += wire_size(&msg);
        self.server.tell(msg);
    }

    /// Checks and decodes a batch from another client; `None` to drop it.
    fn accept(&mut self, batch: &AmbientBatch) -> Option<Vec<R::Ambient>> {
        if batch.origin == self.client {
            return None;
        }
        if !self.seen.entry(batch.origin).or_default().insert(batch.seq) {
            self.counts.duplicates += 1;
            return None;
        }
        match rmp_serde::from_slice::<Vec<R::Ambient>>(&batch.payload.0) {
            Ok(records) if records.len() == batch.count as usize => Some(records),
            _ => {
                tracing::warn!(
                    "client {}: dropped a bad ambient batch from {}",
                    self.client.0,
                    batch.origin.0
                );
                self.counts.invalid += 1;
                None
            }
        }
    }
}

impl<R: PieceRenderer> Actor for AmbientStore<R> {
    type Context = Context<Self>;
}

impl<R: PieceRenderer> Handler<LocalRecords<R::Ambient>> for AmbientStore<R> {
    type Result = ();
    fn handle(&mut self, msg: LocalRecords<R::Ambient>, _: &mut Context<Self>) {
        self.outbox.extend(msg.0);
        if self.outbox.len() >= self.batch {
            self.flush();
        }
    }
}

impl<R: PieceRenderer> Handler<Flush> for AmbientStore<R> {
    type Result = ();
    fn handle(&mut self, _: Flush, _: &mut Context<Self>) {
        self.flush();
    }
}

impl<R: PieceRenderer> Handler<Incoming> for AmbientStore<R> {
    type Result = ();
    fn handle(&mut self, msg: Incoming, _: &mut Context<Self>) {
        if let Some(records) = self.accept(&msg.0) {
            self.counts.received += records.len() as u64;
            if let Some(tx) = &self.inserter {
                let _ = tx.send(records);
            }
        }
    }
}

impl<R: PieceRenderer> Handler<Drain> for AmbientStore<R> {
    type Result = ();
    fn handle(&mut self, _: Drain, _: &mut Context<Self>) {
        self.flush();
        self.server.tell(ToServer::Drained {
            client: self.client,
            batches: self.next_seq,
        });
    }
}

impl<R: PieceRenderer> Handler<Finish> for AmbientStore<R> {
    type Result = ResponseFuture<StoreCounts>;
    fn handle(&mut self, _: Finish, _: &mut Context<Self>) -> Self::Result {
        self.inserter = None;
        let done = self.inserted.take();
        let counts = self.counts;
        Box::pin(async move {
            if let Some(done) = done {
                let _ = done.await;
            }
            counts
        })
    }
}
