//! The server's book of pieces: which are in the pool, which client holds
//! which, which are done. Every strategy keeps one; it is what guarantees that
//! nothing is lost and nothing is accepted twice (the paper's server keeps the
//! same account to restart the work of a client that fails).

use std::collections::BTreeMap;

use crate::messages::{ClientId, Piece, PieceId};

/// Where one piece stands.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum PieceState {
    /// Waiting to be handed out.
    Pooled,
    /// Held by a client.
    Assigned(ClientId),
    /// Its pixels were accepted.
    Done,
}

/// The pieces of a job and their states. Piece ids are indices.
#[derive(Clone, Debug)]
pub struct Ledger {
    pieces: Vec<Piece>,
    state: Vec<PieceState>,
    failures: Vec<u32>,
    held: BTreeMap<ClientId, Vec<PieceId>>,
    left_in_frame: Vec<u64>,
    done: usize,
}

impl Ledger {
    /// A ledger over `pieces`, whose ids must be `0, 1, 2, ...` in order.
    pub fn new(pieces: Vec<Piece>, frames: u32) -> Ledger {
        for (i, p) in pieces.iter().enumerate() {
            assert_eq!(p.id, PieceId(i as u64), "piece ids must be their indices");
        }
        let mut left_in_frame = vec![0; frames as usize];
        for p in &pieces {
            left_in_frame[p.frame as usize] += 1;
        }
        let n = pieces.len();
        Ledger {
            pieces,
            state: vec![PieceState::Pooled; n],
            failures: vec![0; n],
            held: BTreeMap::new(),
            left_in_frame,
            done: 0,
        }
    }

    /// The piece with this id.
    pub fn piece(&self, id: PieceId) -> &Piece {
        &self.pieces[id.0 as usize]
    }

    /// All pieces.
    pub fn pieces(&self) -> &[Piece] {
        &self.pieces
    }

    /// The piece's state.
    pub fn state(&self, id: PieceId) -> PieceState {
        self.state[id.0 as usize]
    }

    /// The client holding the piece, if any.
    pub fn owner(&self, id: PieceId) -> Option<ClientId> {
        match self.state.get(id.0 as usize) {
            Some(PieceState::Assigned(c)) => Some(*c),
            _ => None,
        }
    }

    /// The pieces `client` holds, in the order they were assigned.
    pub fn held(&self, client: ClientId) -> &[PieceId] {
        self.held.get(&client).map_or(&[], |v| v.as_slice())
    }

    /// Clients holding pieces, in id order, with their pieces.
    pub fn holders(&self) -> impl Iterator<Item = (ClientId, &[PieceId])> {
        self.held
            .iter()
            .filter(|(_, v)| !v.is_empty())
            .map(|(&c, v)| (c, v.as_slice()))
    }

    /// Number of pieces `client` holds.
    pub fn outstanding(&self, client: ClientId) -> usize {
        self.held(client).len()
    }

    /// Marks a pooled piece as held by `client`.
    pub fn assign(&mut self, id: PieceId, client: ClientId) {
        let s = &mut self.state[id.0 as usize];
        assert_eq!(*s, PieceState::Pooled, "piece {id:?} assigned while {s:?}");
        *s = PieceState::Assigned(client);
        self.held.entry(client).or_default().push(id);
    }

    fn unhold(&mut self, id: PieceId, client: ClientId) {
        if let Some(v) = self.held.get_mut(&client) {
            v.retain(|&p| p != id);
        }
    }

    /// Accepts the piece's result if `client` holds it; `false` for a late
    /// or duplicate result, which the caller must discard.
    pub fn finish(&mut self, id: PieceId, client: ClientId) -> bool {
        if self.owner(id) != Some(client) {
            return false;
        }
        self.unhold(id, client);
        self.state[id.0 as usize] = PieceState::Done;
        self.left_in_frame[self.pieces[id.0 as usize].frame as usize] -= 1;
        self.done += 1;
        true
    }

    /// Returns a piece `client` holds to the pool (released, or failed if
    /// `failed`); `None` if it does not hold it, else the piece's failures
    /// so far. Pieces of lost clients do not count as failures.
    pub fn unassign(&mut self, id: PieceId, client: ClientId, failed: bool) -> Option<u32> {
        if self.owner(id) != Some(client) {
            return None;
        }
        self.unhold(id, client);
        self.state[id.0 as usize] = PieceState::Pooled;
        let f = &mut self.failures[id.0 as usize];
        *f += u32::from(failed);
        Some(*f)
    }

    /// Puts every piece of a lost client back in the pool and returns them.
    pub fn lose(&mut self, client: ClientId) -> Vec<PieceId> {
        let ids = self.held.remove(&client).unwrap_or_default();
        for &id in &ids {
            self.state[id.0 as usize] = PieceState::Pooled;
        }
        ids
    }

    /// Pieces of `frame` not yet done.
    pub fn left_in_frame(&self, frame: u32) -> u64 {
        self.left_in_frame.get(frame as usize).copied().unwrap_or(0)
    }

    /// The lowest frame with pieces not yet done.
    pub fn current_frame(&self) -> Option<u32> {
        self.left_in_frame
            .iter()
            .position(|&n| n > 0)
            .map(|f| f as u32)
    }

    /// Pieces done.
    pub fn done(&self) -> usize {
        self.done
    }

    /// Whether every piece is done.
    pub fn complete(&self) -> bool {
        self.done == self.pieces.len()
    }
}
