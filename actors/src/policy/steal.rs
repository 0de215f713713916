//! Taking back work that waits: an idle client makes the server ask a busy
//! client to give up pieces it has not started (`Revoke`, answered by
//! `Released`), and the pieces go to the idle client. The driver ([`super::Core`])
//! keeps this book for every strategy: which revokes are unanswered, and
//! which clients gave nothing back last time. The pools only choose whom to
//! ask: the `static` strategy's load balancing (paper, section 5) and the
//! window pool's end of frame.

use std::collections::{BTreeMap, BTreeSet};

use super::{assign, Command, Ledger};
use crate::messages::{ClientId, PieceId};

/// Revokes under way and clients to leave alone.
#[derive(Clone, Debug, Default)]
pub struct Thefts {
    /// victim -> thief, for revokes not yet answered.
    pending: BTreeMap<ClientId, ClientId>,
    /// Clients whose last revoke gave nothing back; spared until they finish
    /// a piece.
    spared: BTreeSet<ClientId>,
}

impl Thefts {
    /// Whether a revoke for `thief` is under way.
    pub fn waiting(&self, thief: ClientId) -> bool {
        self.pending.values().any(|&t| t == thief)
    }

    /// Whether `victim` may be asked: no revoke of it is unanswered and its
    /// last one gave something back.
    pub fn may_rob(&self, victim: ClientId) -> bool {
        !self.pending.contains_key(&victim) && !self.spared.contains(&victim)
    }

    /// Asks `victim` to give `pieces` back, for `thief`.
    pub fn revoke(
        &mut self,
        victim: ClientId,
        thief: ClientId,
        pieces: Vec<PieceId>,
        out: &mut Vec<Command>,
    ) {
        self.pending.insert(victim, thief);
        out.push(Command::Revoke {
            client: victim,
            pieces,
        });
    }

    /// `victim` gave back `pieces` (already unassigned in the ledger). They
    /// go to the thief that asked, if it still holds nothing; otherwise, or
    /// when nobody asked, they are returned for the pool to requeue. A
    /// victim that gave nothing is spared.
    pub fn released(
        &mut self,
        ledger: &mut Ledger,
        victim: ClientId,
        pieces: Vec<PieceId>,
        out: &mut Vec<Command>,
    ) -> Vec<PieceId> {
        let Some(thief) = self.pending.remove(&victim) else {
            return pieces;
        };
        if pieces.is_empty() {
            self.spared.insert(victim);
            return pieces;
        }
        if ledger.outstanding(thief) > 0 {
            return pieces;
        }
        for &id in &pieces {
            assign(ledger, out, thief, id);
        }
        Vec::new()
    }

    /// `client` finished a piece: it may be asked again.
    pub fn finished(&mut self, client: ClientId) {
        self.spared.remove(&client);
    }

    /// `client` is gone, as victim or as thief.
    pub fn lost(&mut self, client: ClientId) {
        self.pending.remove(&client);
        self.pending.retain(|_, t| *t != client);
        self.spared.remove(&client);
    }
}
