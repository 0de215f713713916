//! The `static` strategy (paper, section 5): the bars are cut into one
//! contiguous group per client of about equal estimated cost, each client
//! renders its group, and an idle client makes the server ask the client with
//! the most estimated work left to hand over half of its remaining bars, when
//! it has more than one.

use std::collections::BTreeSet;

use super::{assign, Command, Ledger, Pool, Thefts};
use crate::messages::{ClientId, PieceId};

/// Cuts `costs` into `p` contiguous groups of about equal sum: first at the
/// prefix sums nearest `k * total / p`, then equalised by moving single bars
/// across a cut while that lowers the larger of the two groups. Returns the
/// `p + 1` cut positions (`0 = cuts[0] <= ... <= cuts[p] = costs.len()`).
pub fn partition(costs: &[f64], p: usize) -> Vec<usize> {
    let n = costs.len();
    let p = p.clamp(1, n.max(1));
    let total: f64 = costs.iter().sum();
    let mut prefix = vec![0.0; n + 1];
    for i in 0..n {
        prefix[i + 1] = prefix[i] + costs[i];
    }
    let mut cuts = vec![0; p + 1];
    cuts[p] = n;
    for k in 1..p {
        let target = total * k as f64 / p as f64;
        let lo = cuts[k - 1] + 1;
        let hi = n - (p - k);
        let mut at = lo;
        while at < hi && (prefix[at + 1] - target).abs() < (prefix[at] - target).abs() {
            at += 1;
        }
        cuts[k] = at;
    }
    let sum = |a: usize, b: usize| prefix[b] - prefix[a];
    for _round in 0..n {
        let mut moved = false;
        for k in 1..p {
            let (a, m, b) = (cuts[k - 1], cuts[k], cuts[k + 1]);
            let now = sum(a, m).max(sum(m, b));
            if m > a + 1 && sum(a, m - 1).max(sum(m - 1, b)) < now {
                cuts[k] -= 1;
                moved = true;
            } else if m + 1 < b && sum(a, m + 1).max(sum(m + 1, b)) < now {
                cuts[k] += 1;
                moved = true;
            }
        }
        if !moved {
            break;
        }
    }
    cuts
}

/// The static pool: reserved groups, the pool of returned bars, and the
/// load-balancing requests in progress.
#[derive(Clone, Debug)]
pub struct StaticPool {
    groups: Vec<Vec<PieceId>>,
    next_group: usize,
    cost: Vec<f64>,
    pooled: BTreeSet<PieceId>,
    balance: bool,
}

impl StaticPool {
    /// `costs[frame][bar]` estimates for pieces with ids `frame * bars + bar`
    /// (made by [`super::scanbar::bar_pieces`]), cut for `p` clients. With
    /// `line_first`, each client's group starts with the bar whose lower base
    /// line it shares with the next group, so that line goes out first.
    pub fn new(costs: &[Vec<f64>], p: usize, line_first: bool, balance: bool) -> StaticPool {
        let bars = costs.first().map_or(0, |c| c.len());
        let mut groups = vec![Vec::new(); p.clamp(1, bars.max(1))];
        for (f, fc) in costs.iter().enumerate() {
            let cuts = partition(fc, groups.len());
            for (k, g) in groups.iter_mut().enumerate() {
                let ids = (cuts[k]..cuts[k + 1]).map(|b| PieceId((f * bars + b) as u64));
                let mut ids: Vec<PieceId> = ids.collect();
                if line_first && cuts[k + 1] < bars && ids.len() > 1 {
                    ids.rotate_right(1);
                }
                g.extend(ids);
            }
        }
        StaticPool {
            groups,
            next_group: 0,
            cost: costs.iter().flatten().copied().collect(),
            pooled: BTreeSet::new(),
            balance,
        }
    }

    /// The cut groups (piece ids in the order they are sent).
    pub fn groups(&self) -> &[Vec<PieceId>] {
        &self.groups
    }

    fn take_group(
        &mut self,
        ledger: &mut Ledger,
        client: ClientId,
        out: &mut Vec<Command>,
    ) -> bool {
        let Some(g) = self.groups.get(self.next_group).cloned() else {
            return false;
        };
        self.next_group += 1;
        for id in g {
            assign(ledger, out, client, id);
        }
        true
    }

    fn left(&self, ledger: &Ledger, c: ClientId) -> f64 {
        ledger
            .held(c)
            .iter()
            .map(|id| self.cost[id.0 as usize])
            .sum()
    }
}

impl Pool for StaticPool {
    fn pick(&mut self, _ledger: &Ledger, _client: ClientId) -> Option<PieceId> {
        self.pooled.pop_first()
    }

    fn requeue(&mut self, _ledger: &Ledger, ids: &[PieceId]) {
        self.pooled.extend(ids.iter().copied());
    }

    fn joined(&mut self, ledger: &mut Ledger, client: ClientId, out: &mut Vec<Command>) {
        self.take_group(ledger, client, out);
    }

    fn idle(
        &mut self,
        ledger: &mut Ledger,
        thefts: &mut Thefts,
        idle: &[ClientId],
        out: &mut Vec<Command>,
    ) {
        let mut thieves = Vec::new();
        for &c in idle {
            if thefts.waiting(c) || self.take_group(ledger, c, out) {
                continue;
            }
            thieves.push(c);
        }
        if !self.balance || thieves.is_empty() {
            return;
        }
        let mut victims: Vec<(f64, usize, ClientId)> = ledger
            .holders()
            .filter(|&(v, held)| held.len() > 1 && thefts.may_rob(v))
            .map(|(v, held)| (self.left(ledger, v), held.len(), v))
            .collect();
        // Most estimated work left first, then most bars, then lowest id.
        victims.sort_by(|a, b| b.0.total_cmp(&a.0).then(b.1.cmp(&a.1)).then(a.2.cmp(&b.2)));
        for (thief, (_, _, victim)) in thieves.into_iter().zip(victims) {
            let mut held: Vec<PieceId> = ledger.held(victim).to_vec();
            held.sort();
            let half = held.len() / 2;
            let tail = held.split_off(held.len() - half);
            thefts.revoke(victim, thief, tail, out);
        }
    }
}
