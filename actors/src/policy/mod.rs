//! The four partitioning strategies of the paper (sections 5 and 6) as pure,
//! synchronous state machines: events in, commands out, no clock, no I/O.
//!
//! One driver ([`Core`]) does what all strategies share (demand, loss,
//! failure, the ledger); each strategy is a [`Pool`] that decides which piece
//! goes to whom. The same policies run under the server's supervisor and
//! under the discrete-event simulator ([`crate::sim`]).

pub mod ledger;
pub mod scanbar;
pub mod static_split;
pub mod steal;
pub mod window;

use std::collections::{BTreeMap, BTreeSet};

use crate::messages::{ClientId, Piece, PieceId};
pub use ledger::{Ledger, PieceState};
pub use steal::Thefts;

/// Something that happened, as the policy sees it.
#[derive(Clone, Debug, PartialEq)]
pub enum Event {
    /// A client was admitted.
    Joined(ClientId),
    /// A client can take `n` more pieces.
    Want { client: ClientId, n: u32 },
    /// A client's piece was accepted (the server checked the owner first).
    Finished { client: ClientId, piece: PieceId },
    /// A client's piece failed.
    Failed { client: ClientId, piece: PieceId },
    /// A client gave back these revoked pieces (those it had not started).
    Released {
        client: ClientId,
        pieces: Vec<PieceId>,
    },
    /// A client stopped answering or left.
    Lost(ClientId),
    /// A clock tick (policies may use it; none needs it yet).
    Tick,
}

/// What the policy wants done.
#[derive(Clone, Debug, PartialEq)]
pub enum Command {
    /// Send these pieces to the client, to render in this order.
    Assign {
        client: ClientId,
        pieces: Vec<Piece>,
    },
    /// Ask the client to give these pieces back if not started.
    Revoke {
        client: ClientId,
        pieces: Vec<PieceId>,
    },
    /// The job cannot finish.
    Abort(String),
}

/// Appends `id` to the commands as an assignment to `client`, merging with
/// the previous command when it is for the same client.
pub fn assign(ledger: &mut Ledger, out: &mut Vec<Command>, client: ClientId, id: PieceId) {
    ledger.assign(id, client);
    let piece = ledger.piece(id).clone();
    if let Some(Command::Assign { client: c, pieces }) = out.last_mut() {
        if *c == client {
            pieces.push(piece);
            return;
        }
    }
    out.push(Command::Assign {
        client,
        pieces: vec![piece],
    });
}

/// A strategy's choice of pieces. Hooks get the ledger to read and assign.
pub trait Pool {
    /// The next pooled piece for `client`, or `None`.
    fn pick(&mut self, ledger: &Ledger, client: ClientId) -> Option<PieceId>;
    /// Pieces back in the pool (failed, released or of a lost client).
    fn requeue(&mut self, ledger: &Ledger, ids: &[PieceId]);
    /// A client joined (the static strategy hands out a partition here).
    fn joined(&mut self, _ledger: &mut Ledger, _client: ClientId, _out: &mut Vec<Command>) {}
    /// These clients want work, hold nothing, and nothing is pooled for
    /// them (in client order). A pool may assign, or ask busy clients for
    /// pieces they have not started through `thefts`. By default they take
    /// over pieces others have queued behind the one they render (the end
    /// of a frame, [`Thefts::ask_for_queued`]); the static strategy
    /// balances its own way.
    fn idle(
        &mut self,
        ledger: &mut Ledger,
        thefts: &mut Thefts,
        idle: &[ClientId],
        out: &mut Vec<Command>,
    ) {
        thefts.ask_for_queued(ledger, idle, out);
    }
    /// A piece was accepted.
    fn finished(&mut self, _ledger: &Ledger, _client: ClientId, _piece: PieceId) {}
    /// A client was lost (its pieces are already back in the ledger's pool).
    fn lost(&mut self, _ledger: &Ledger, _client: ClientId) {}
}

/// How many times a piece may fail before the job gives up.
pub const MAX_ATTEMPTS: u32 = 4;

/// The shared driver of every strategy.
#[derive(Clone, Debug)]
pub struct Core<P> {
    /// The book of pieces.
    pub ledger: Ledger,
    /// The strategy.
    pub pool: P,
    demand: BTreeMap<ClientId, u32>,
    live: BTreeSet<ClientId>,
    thefts: Thefts,
    aborted: bool,
}

impl<P: Pool> Core<P> {
    /// A driver over `ledger` with strategy `pool`.
    pub fn new(ledger: Ledger, pool: P) -> Core<P> {
        Core {
            ledger,
            pool,
            demand: BTreeMap::new(),
            live: BTreeSet::new(),
            thefts: Thefts::default(),
            aborted: false,
        }
    }

    /// Feeds one event; appends the resulting commands to `out`.
    pub fn handle(&mut self, event: Event, out: &mut Vec<Command>) {
        if self.aborted {
            return;
        }
        match event {
            Event::Joined(c) => {
                if self.live.insert(c) {
                    self.pool.joined(&mut self.ledger, c, out);
                }
            }
            Event::Want { client, n } => {
                if self.live.contains(&client) {
                    *self.demand.entry(client).or_default() += n;
                    self.serve(client, out);
                    self.idle_pass(out);
                }
            }
            Event::Finished { client, piece } => {
                if self.ledger.finish(piece, client) {
                    self.thefts.finished(client);
                    self.pool.finished(&self.ledger, client, piece);
                    self.serve_all(out);
                }
            }
            Event::Failed { client, piece } => {
                if let Some(tries) = self.ledger.unassign(piece, client, true) {
                    if tries >= MAX_ATTEMPTS {
                        self.aborted = true;
                        out.push(Command::Abort(format!(
                            "piece {} failed {tries} times",
                            piece.0
                        )));
                        return;
                    }
                    self.pool.requeue(&self.ledger, &[piece]);
                    self.serve_all(out);
                }
            }
            Event::Released { client, pieces } => {
                let ids: Vec<PieceId> = pieces
                    .into_iter()
                    .filter(|&p| self.ledger.unassign(p, client, false).is_some())
                    .collect();
                let back = self.thefts.released(&mut self.ledger, client, ids, out);
                self.pool.requeue(&self.ledger, &back);
                self.serve_all(out);
            }
            Event::Lost(c) => {
                if self.live.remove(&c) {
                    self.demand.remove(&c);
                    let ids = self.ledger.lose(c);
                    self.pool.requeue(&self.ledger, &ids);
                    self.thefts.lost(c);
                    self.pool.lost(&self.ledger, c);
                    self.serve_all(out);
                }
            }
            Event::Tick => {}
        }
    }

    /// Whether every piece is done.
    pub fn complete(&self) -> bool {
        self.ledger.complete()
    }

    /// Clients admitted and not lost.
    pub fn live(&self) -> &BTreeSet<ClientId> {
        &self.live
    }

    fn serve(&mut self, client: ClientId, out: &mut Vec<Command>) {
        let mut want = self.demand.get(&client).copied().unwrap_or(0);
        while want > 0 {
            match self.pool.pick(&self.ledger, client) {
                Some(id) => {
                    assign(&mut self.ledger, out, client, id);
                    want -= 1;
                }
                None => break,
            }
        }
        self.demand.insert(client, want);
    }

    /// Lets the pool act for clients that want work and hold none (the
    /// static strategy's load balancing).
    fn idle_pass(&mut self, out: &mut Vec<Command>) {
        let idle: Vec<ClientId> = self
            .demand
            .iter()
            .filter(|&(c, &n)| n > 0 && self.ledger.outstanding(*c) == 0)
            .map(|(&c, _)| c)
            .collect();
        if idle.is_empty() {
            return;
        }
        self.pool
            .idle(&mut self.ledger, &mut self.thefts, &idle, out);
        for c in idle {
            if self.ledger.outstanding(c) > 0 {
                self.demand.insert(c, 0);
            }
        }
    }

    fn serve_all(&mut self, out: &mut Vec<Command>) {
        let clients: Vec<ClientId> = self
            .demand
            .iter()
            .filter(|&(_, &n)| n > 0)
            .map(|(&c, _)| c)
            .collect();
        for c in clients {
            self.serve(c, out);
        }
        self.idle_pass(out);
    }
}

/// The strategies, one closed set (`--strategy`).
#[derive(Clone, Debug)]
pub enum Policy {
    /// `static`: contiguous groups of bars of equal estimated cost.
    Static(Core<static_split::StaticPool>),
    /// `scanbar`: a pool of scanbars.
    Scanbar(Core<scanbar::ScanbarPool>),
    /// `window` and `animation`: a pool of windows.
    Window(Core<window::WindowPool>),
}

impl Policy {
    /// Feeds one event and returns the commands it causes.
    pub fn handle(&mut self, event: Event) -> Vec<Command> {
        let mut out = Vec::new();
        match self {
            Policy::Static(c) => c.handle(event, &mut out),
            Policy::Scanbar(c) => c.handle(event, &mut out),
            Policy::Window(c) => c.handle(event, &mut out),
        }
        out
    }

    /// The ledger (read-only).
    pub fn ledger(&self) -> &Ledger {
        match self {
            Policy::Static(c) => &c.ledger,
            Policy::Scanbar(c) => &c.ledger,
            Policy::Window(c) => &c.ledger,
        }
    }

    /// Whether every piece is done.
    pub fn complete(&self) -> bool {
        self.ledger().complete()
    }
}
