//! The `scanbar` strategy (paper, section 6.1): a pool of scanbars. The first
//! bars handed out are spread apart; later a client gets the bar right below
//! the one it had last, when that is free, so their shared base line stays on
//! the client; otherwise it gets the middle of the longest free run (or the
//! start of a run nobody works above), and the relay routes the line from
//! the owner of the bar above to it. When no bar is left, an idle client
//! takes over a bar another client has queued but not started.

use std::collections::BTreeMap;

use super::{Ledger, PieceState, Pool};
use crate::layout::{bars_rect, BarSpan};
use crate::messages::{ClientId, LineAbove, Piece, PieceId, PieceKind};

/// One piece per bar, ids `frame * bars + bar`.
pub fn bar_pieces(frames: u32, width: u32, bars: &[BarSpan]) -> Vec<Piece> {
    let n = bars.len() as u32;
    let mut out = Vec::with_capacity((frames * n) as usize);
    for frame in 0..frames {
        for (b, span) in bars.iter().enumerate() {
            let b = b as u32;
            out.push(Piece {
                id: PieceId(out.len() as u64),
                frame,
                rect: bars_rect(width, std::slice::from_ref(span)),
                kind: PieceKind::Bars {
                    first: b,
                    spans: vec![*span],
                    line_above: if b == 0 {
                        LineAbove::Compute
                    } else {
                        LineAbove::Relay
                    },
                    publish_below: b + 1 < n,
                },
            });
        }
    }
    out
}

/// The scanbar pool.
#[derive(Clone, Debug)]
pub struct ScanbarPool {
    bars: u32,
    last: BTreeMap<ClientId, PieceId>,
}

impl ScanbarPool {
    /// A pool over `bars` bars per frame (pieces made by [`bar_pieces`]).
    pub fn new(bars: u32) -> ScanbarPool {
        ScanbarPool {
            bars,
            last: BTreeMap::new(),
        }
    }

    fn id(&self, frame: u32, bar: u32) -> PieceId {
        PieceId(frame as u64 * self.bars as u64 + bar as u64)
    }

    /// The spread rule within `frame`: the free run that leaves the newcomer
    /// the most bars. A run below a bar somebody holds will be continued by
    /// that client, so the newcomer takes its lower half; a run below a done
    /// bar (or at the top) it takes from the start.
    fn spread(&self, ledger: &Ledger, frame: u32) -> Option<PieceId> {
        let free = |b: u32| ledger.state(self.id(frame, b)) == PieceState::Pooled;
        let mut best: Option<(u32, u32)> = None; // (share, bar)
        let mut b = 0;
        while b < self.bars {
            if !free(b) {
                b += 1;
                continue;
            }
            let s = b;
            while b < self.bars && free(b) {
                b += 1;
            }
            let len = b - s;
            let held_above =
                s > 0 && matches!(ledger.state(self.id(frame, s - 1)), PieceState::Assigned(_));
            let (share, at) = if held_above {
                (len - len / 2, s + len / 2)
            } else {
                (len, s)
            };
            if best.is_none_or(|(bs, _)| share > bs) {
                best = Some((share, at));
            }
        }
        best.map(|(_, at)| self.id(frame, at))
    }
}

impl Pool for ScanbarPool {
    fn pick(&mut self, ledger: &Ledger, client: ClientId) -> Option<PieceId> {
        let frame = ledger.current_frame()?;
        let next = self.last.get(&client).and_then(|&last| {
            let (f, b) = (
                (last.0 / self.bars as u64) as u32,
                (last.0 % self.bars as u64) as u32,
            );
            let id = self.id(f, b + 1);
            (b + 1 < self.bars && ledger.state(id) == PieceState::Pooled).then_some(id)
        });
        let frames = ledger.pieces().len() as u32 / self.bars.max(1);
        let id = next.or_else(|| (frame..frames).find_map(|f| self.spread(ledger, f)))?;
        self.last.insert(client, id);
        Some(id)
    }

    fn requeue(&mut self, _ledger: &Ledger, _ids: &[PieceId]) {
        // The ledger's states are the pool: nothing else to do.
    }

    fn lost(&mut self, _ledger: &Ledger, client: ClientId) {
        self.last.remove(&client);
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::layout::uniform_bars;
    use crate::policy::{Command, Core, Event};

    fn core(nbars: u32) -> Core<ScanbarPool> {
        let bars = uniform_bars(nbars * 4, 4);
        let ledger = Ledger::new(bar_pieces(1, 10, &bars), 1);
        Core::new(ledger, ScanbarPool::new(nbars))
    }

    fn bars_of(out: &[Command]) -> Vec<u64> {
        out.iter()
            .flat_map(|c| match c {
                Command::Assign { pieces, .. } => pieces.iter().map(|p| p.id.0).collect(),
                _ => vec![],
            })
            .collect()
    }

    #[test]
    fn first_bars_are_spread_then_neighbours_follow() {
        let mut p = core(16);
        let mut out = Vec::new();
        let cs: Vec<ClientId> = (0..4).map(ClientId).collect();
        for &c in &cs {
            p.handle(Event::Joined(c), &mut out);
            p.handle(Event::Want { client: c, n: 1 }, &mut out);
        }
        assert_eq!(bars_of(&out), vec![0, 8, 4, 12]);
        out.clear();
        p.handle(
            Event::Finished {
                client: cs[2],
                piece: PieceId(4),
            },
            &mut out,
        );
        p.handle(
            Event::Want {
                client: cs[2],
                n: 1,
            },
            &mut out,
        );
        assert_eq!(
            bars_of(&out),
            vec![5],
            "the bar below the one just finished"
        );
    }

    #[test]
    fn a_run_below_a_done_bar_is_taken_from_its_start() {
        let mut p = core(8);
        let mut out = Vec::new();
        let (a, b) = (ClientId(0), ClientId(1));
        p.handle(Event::Joined(a), &mut out);
        p.handle(Event::Want { client: a, n: 1 }, &mut out);
        p.handle(
            Event::Finished {
                client: a,
                piece: PieceId(0),
            },
            &mut out,
        );
        p.handle(Event::Lost(a), &mut out);
        p.handle(Event::Joined(b), &mut out);
        out.clear();
        p.handle(Event::Want { client: b, n: 2 }, &mut out);
        assert_eq!(bars_of(&out), vec![1, 2]);
    }

    #[test]
    fn an_idle_client_takes_over_a_queued_bar_at_the_end() {
        let mut p = core(8);
        let mut out = Vec::new();
        let (a, b) = (ClientId(0), ClientId(1));
        p.handle(Event::Joined(a), &mut out);
        p.handle(Event::Joined(b), &mut out);
        p.handle(Event::Want { client: a, n: 7 }, &mut out);
        p.handle(Event::Want { client: b, n: 1 }, &mut out);
        let mine = *p.ledger.held(b).first().unwrap();
        p.handle(
            Event::Finished {
                client: b,
                piece: mine,
            },
            &mut out,
        );
        out.clear();
        p.handle(Event::Want { client: b, n: 1 }, &mut out);
        let last = *p.ledger.held(a).last().unwrap();
        assert_eq!(
            out,
            vec![Command::Revoke {
                client: a,
                pieces: vec![last]
            }]
        );
        out.clear();
        p.handle(
            Event::Released {
                client: a,
                pieces: vec![last],
            },
            &mut out,
        );
        assert_eq!(bars_of(&out), vec![last.0]);
        assert_eq!(p.ledger.owner(last), Some(b));
    }

    #[test]
    fn pieces_know_their_lines() {
        let bars = uniform_bars(12, 4);
        let ps = bar_pieces(2, 5, &bars);
        assert_eq!(ps.len(), 6);
        assert_eq!(ps[0].boundary_above(), None);
        assert_eq!(ps[0].boundary_below(), Some(1));
        assert_eq!(ps[2].boundary_above(), Some(2));
        assert_eq!(ps[2].boundary_below(), None);
        assert_eq!(ps[3].frame, 1);
    }
}
