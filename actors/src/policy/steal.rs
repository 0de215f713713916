//! Taking back work that waits: an idle client makes the server ask a busy
//! client to give up pieces it has not started (`Revoke`, answered by
//! `Released`), and the pieces go to the idle client. The driver ([`super::Core`])
//! keeps this book for every strategy: which revokes are unanswered, and
//! which clients gave nothing back last time. The pools only choose whom to
//! ask: the `static` strategy's load balancing (paper, section 5), and the
//! window and scanbar pools' end of frame ([`Thefts::ask_for_queued`]).

use std::collections::{BTreeMap, BTreeSet};

use super::{assign, Command, Ledger};
use crate::messages::{ClientId, PieceId};

/// Revokes under way and clients to leave alone.
#[derive(Clone, Debug, Default)]
pub struct Thefts {
    /// victim -> (thief, pieces asked for), for revokes not yet answered.
    pending: BTreeMap<ClientId, (ClientId, Vec<PieceId>)>,
    /// Clients whose last revoke gave nothing back; spared until they finish
    /// a piece.
    spared: BTreeSet<ClientId>,
    /// Pieces asked for and kept (already started): not asked for again.
    refused: BTreeSet<PieceId>,
}

impl Thefts {
    /// Whether a revoke for `thief` is under way.
    pub fn waiting(&self, thief: ClientId) -> bool {
        self.pending.values().any(|(t, _)| *t == thief)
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
        self.pending.insert(victim, (thief, pieces.clone()));
        out.push(Command::Revoke {
            client: victim,
            pieces,
        });
    }

    /// The end of a frame: nothing is left to hand out, yet some clients
    /// hold a piece queued behind the one they render. Each idle client
    /// (not already waiting) asks the client holding the most for its last
    /// one, unless that one was asked for before and kept. Without this, a client's prefetched piece waits out a slow one
    /// while others stand idle.
    pub fn ask_for_queued(&mut self, ledger: &Ledger, idle: &[ClientId], out: &mut Vec<Command>) {
        let mut victims: Vec<(usize, ClientId)> = ledger
            .holders()
            .filter(|&(v, held)| {
                held.len() > 1
                    && self.may_rob(v)
                    && !held.last().is_some_and(|p| self.refused.contains(p))
            })
            .map(|(v, held)| (held.len(), v))
            .collect();
        // Most held first, then lowest id.
        victims.sort_by(|a, b| b.0.cmp(&a.0).then(a.1.cmp(&b.1)));
        let thieves: Vec<ClientId> = idle.iter().copied().filter(|&c| !self.waiting(c)).collect();
        for (thief, (_, victim)) in thieves.into_iter().zip(victims) {
            let last = *ledger.held(victim).last().expect("a holder holds");
            self.revoke(victim, thief, vec![last], out);
        }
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
        let Some((thief, asked)) = self.pending.remove(&victim) else {
            return pieces;
        };
        self.refused
            .extend(asked.into_iter().filter(|p| !pieces.contains(p)));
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
        self.pending.retain(|_, (t, _)| *t != client);
        self.spared.remove(&client);
    }
}
