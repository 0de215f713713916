//! The client actor: one per host. It asks the server for pieces, keeps
//! several in flight on its worker threads, passes base lines between its
//! pieces and the relay, parks a piece that speculated until its line comes
//! and then has it reconciled, hands ambient batches to its ambient-store,
//! and sends heartbeats. This is the paper's PVM render task, which ran
//! rpict on the pieces the master sent.

use std::collections::HashMap;
use std::sync::Arc;
use std::time::Duration;

use actix::prelude::*;

use crate::ambient::{AmbientStore, Drain, Finish, Flush, Incoming};
pub use crate::link::{ClientExit, JoinVia, ServerLink};
use crate::messages::{
    ClientId, Hello, Piece, PieceId, SharedLine, ToClient, ToRelay, ToServer, PROTOCOL_VERSION,
};
use crate::relay::Relay;
use crate::remote::Address;
use crate::renderer::{PieceOutput, PieceRenderer};
use crate::server::Server;

use crate::stats::{wire_size, ClientStats};
use crate::worker::{LineCache, Published, WorkDone, WorkerPool};

/// Client settings.
#[derive(Clone, Debug)]
pub struct ClientConfig {
    /// A name for logs and stats.
    pub name: String,
    /// Worker threads.
    pub threads: u32,
    /// Pieces asked for beyond one per thread.
    pub prefetch: u32,
    /// How often to tell the server it is alive.
    pub heartbeat: Duration,
    /// Ambient records per batch.
    pub ambient_batch: usize,
}

impl Default for ClientConfig {
    fn default() -> Self {
        ClientConfig {
            name: "local".into(),
            threads: 1,
            prefetch: 1,
            heartbeat: Duration::from_millis(500),
            ambient_batch: 64,
        }
    }
}

/// Stops the client at once, as if its host died (for tests and for
/// `kill`); it says nothing to the server.
pub struct Kill;

impl Message for Kill {
    type Result = ();
}

/// The client actor.
pub struct Client<R: PieceRenderer> {
    renderer: Arc<R>,
    cfg: ClientConfig,
    link: ServerLink,
    exit: Option<(ClientExit, tokio::sync::oneshot::Sender<ClientExit>)>,
    id: Option<ClientId>,
    store: Option<Addr<AmbientStore<R>>>,
    pool: Option<WorkerPool<R, Client<R>, AmbientStore<R>>>,
    lines: LineCache,
    /// Pieces handed to the pool and not yet done (queued or rendering).
    renders: u32,
    asked: u32,
    parked: HashMap<(u32, u32), Vec<(Piece, PieceOutput)>>,
    stats: ClientStats,
    began: Option<std::time::Instant>,
}

impl<R: PieceRenderer> Client<R> {
    /// A client rendering with `renderer` for `server`, relaying through `relay`.
    pub fn new(
        renderer: Arc<R>,
        cfg: ClientConfig,
        server: Addr<Server>,
        relay: Addr<Relay>,
    ) -> Self {
        Self::with_link(renderer, cfg, ServerLink::local(server, relay))
    }

    /// Reports how the client ended on `tx` when it stops.
    pub fn on_exit(mut self, tx: tokio::sync::oneshot::Sender<ClientExit>) -> Self {
        self.exit = Some((ClientExit::Stopped, tx));
        self
    }

    fn set_exit(&mut self, how: ClientExit) {
        if let Some((e, _)) = &mut self.exit {
            *e = how;
        }
    }

    /// A client rendering with `renderer` for the server `link` reaches,
    /// in this process or remote: the same client either way.
    pub fn with_link(renderer: Arc<R>, cfg: ClientConfig, link: ServerLink) -> Self {
        let stats = ClientStats {
            name: cfg.name.clone(),
            threads: cfg.threads,
            ..ClientStats::default()
        };
        Client {
            renderer,
            cfg,
            link,
            exit: None,
            id: None,
            store: None,
            pool: None,
            lines: LineCache::default(),
            renders: 0,
            asked: 0,
            parked: HashMap::new(),
            stats,
            began: None,
        }
    }

    fn slots(&self) -> u32 {
        self.cfg.threads.max(1) + self.cfg.prefetch
    }

    fn send(&mut self, msg: ToServer) {
        self.stats.messages_sent += 1;
        self.stats.bytes_sent += wire_size(&msg);
        self.link.server.tell(msg);
    }

    /// Hands a settled speculation's reconciliation to the pool (which runs
    /// reconciliations before new pieces).
    fn reconcile(&mut self, piece: Piece, line: SharedLine, output: PieceOutput) {
        if let Some(pool) = &self.pool {
            pool.reconcile(piece, line, output);
        }
    }

    /// Asks for more pieces when fewer than `slots` are queued, rendering
    /// or asked for. Parked pieces do not count: they hold no thread.
    fn ask(&mut self) {
        let Some(client) = self.id else { return };
        let have = self.renders + self.asked;
        if have < self.slots() {
            let n = self.slots() - have;
            self.asked += n;
            self.send(ToServer::Want { client, n });
        }
    }

    fn line_arrived(&mut self, line: SharedLine) {
        let key = (line.frame, line.boundary);
        self.lines.lock().entry(key).or_insert_with(|| line.clone());
        for (piece, output) in self.parked.remove(&key).unwrap_or_default() {
            self.reconcile(piece, line.clone(), output);
        }
    }

    fn welcome(&mut self, id: ClientId, ctx: &mut Context<Self>) {
        self.id = Some(id);
        self.stats.client = id.0;
        self.began = Some(std::time::Instant::now());
        let server = self.link.server.clone();
        let store =
            AmbientStore::new(id, self.renderer.clone(), server, self.cfg.ambient_batch).start();
        let pool = WorkerPool::new(
            self.renderer.clone(),
            self.lines.clone(),
            ctx.address(),
            store.clone(),
            self.cfg.threads,
        );
        self.store = Some(store);
        self.pool = Some(pool);
        self.asked = self.slots(); // the server serves the first request itself
        ctx.run_interval(self.cfg.heartbeat, move |c, _| {
            c.send(ToServer::Heartbeat { client: id })
        });
    }

    fn shutdown(&mut self, ctx: &mut Context<Self>) {
        self.pool = None;
        let store = self.store.take();
        let elapsed = self.began.map_or(0.0, |t| t.elapsed().as_secs_f64());
        self.stats.idle_secs = (elapsed * self.cfg.threads as f64 - self.stats.busy_secs).max(0.0);
        let mut stats = self.stats.clone();
        let (server, client) = (
            self.link.server.clone(),
            self.id.unwrap_or(ClientId(u32::MAX)),
        );
        self.set_exit(ClientExit::Shutdown);
        ctx.spawn(
            async move {
                if let Some(store) = store {
                    if let Ok(c) = store.send(Finish).await {
                        stats.ambient_sent = c.sent;
                        stats.ambient_received = c.received;
                        stats.ambient_duplicates = c.duplicates;
                        stats.messages_sent += c.messages;
                        stats.bytes_sent += c.bytes;
                    }
                }
                stats.messages_sent += 1;
                server.tell(ToServer::Bye { client, stats });
            }
            .into_actor(self)
            .map(|_, _, ctx| ctx.stop()),
        );
    }
}

impl<R: PieceRenderer> Actor for Client<R> {
    type Context = Context<Self>;

    fn started(&mut self, ctx: &mut Context<Self>) {
        let hello = Hello {
            version: PROTOCOL_VERSION,
            name: self.cfg.name.clone(),
            threads: self.cfg.threads,
        };
        let slots = self.slots();
        let to = Address::Local(ctx.address().recipient());
        crate::link::join(self.link.join.clone(), hello, slots, to)
            .into_actor(self)
            .map(|res, client, ctx| {
                if let Err(e) = res {
                    tracing::error!("not admitted: {e}");
                    client.set_exit(ClientExit::NotAdmitted(e.0));
                    ctx.stop();
                }
            })
            .wait(ctx);
    }

    fn stopped(&mut self, _: &mut Context<Self>) {
        if let Some((how, tx)) = self.exit.take() {
            let _ = tx.send(how);
        }
    }
}

impl<R: PieceRenderer> Handler<ToClient> for Client<R> {
    type Result = ();

    fn handle(&mut self, msg: ToClient, ctx: &mut Context<Self>) {
        self.stats.messages_received += 1;
        self.stats.bytes_received += wire_size(&msg);
        match msg {
            ToClient::Welcome { client } => self.welcome(client, ctx),
            ToClient::Assign(pieces) => {
                self.asked = self.asked.saturating_sub(pieces.len() as u32);
                if let Some(pool) = &self.pool {
                    self.renders += pieces.len() as u32;
                    pieces.into_iter().for_each(|p| pool.render(p));
                }
                self.ask();
            }
            ToClient::Revoke(ids) => {
                let given: Vec<PieceId> =
                    self.pool.as_ref().map_or(Vec::new(), |p| p.take_back(&ids));
                self.renders -= given.len() as u32;
                self.stats.released += given.len() as u64;
                if let Some(client) = self.id {
                    self.send(ToServer::Released {
                        client,
                        pieces: given,
                    });
                }
                self.ask();
            }
            ToClient::Line(line) => self.line_arrived(line),
            ToClient::Ambient(batch) => {
                if let Some(s) = &self.store {
                    s.do_send(Incoming(batch));
                }
            }
            ToClient::Drain => {
                if let Some(s) = &self.store {
                    s.do_send(Drain);
                }
            }
            ToClient::Shutdown => self.shutdown(ctx),
        }
    }
}

impl<R: PieceRenderer> Handler<WorkDone> for Client<R> {
    type Result = ();

    fn handle(&mut self, msg: WorkDone, _: &mut Context<Self>) {
        if !msg.reconcile {
            self.renders -= 1;
        }
        self.stats.busy_secs += msg.busy.as_secs_f64();
        let Some(client) = self.id else { return };
        match msg.result {
            Ok(out) => match &out.speculated {
                Some(s) => {
                    self.stats.speculated += 1;
                    let key = (msg.piece.frame, s.boundary);
                    let line = self.lines.lock().get(&key).cloned();
                    match line {
                        Some(line) => self.reconcile(msg.piece, line, out),
                        None => self.parked.entry(key).or_default().push((msg.piece, out)),
                    }
                }
                None => {
                    self.stats.pieces += 1;
                    self.stats.rays += out.counters.rays;
                    self.stats.primary_rays += out.counters.primary_rays;
                    self.stats.reconciled_pixels += out.counters.reconciled_pixels;
                    if let Some(s) = &self.store {
                        s.do_send(Flush);
                    }
                    let (piece, pixels, counters) = (msg.piece.id, out.pixels, out.counters);
                    self.send(ToServer::Done {
                        client,
                        piece,
                        pixels,
                        counters,
                    });
                }
            },
            Err(e) => {
                self.stats.failed += 1;
                self.send(ToServer::Failed {
                    client,
                    piece: msg.piece.id,
                    error: e.to_string(),
                });
            }
        }
        self.ask();
    }
}

impl<R: PieceRenderer> Handler<Published> for Client<R> {
    type Result = ();

    fn handle(&mut self, msg: Published, _: &mut Context<Self>) {
        let Some(client) = self.id else { return };
        self.stats.lines_published += 1;
        let line = msg.0;
        let msg = ToRelay::Publish {
            client,
            line: line.clone(),
        };
        self.stats.messages_sent += 1;
        self.stats.bytes_sent += wire_size(&msg);
        self.link.relay.tell(msg);
        self.line_arrived(line);
    }
}

impl<R: PieceRenderer> Handler<Kill> for Client<R> {
    type Result = ();

    fn handle(&mut self, _: Kill, ctx: &mut Context<Self>) {
        self.pool = None;
        ctx.stop();
    }
}
