//! The `window` and `animation` strategies (paper, sections 6.2 and 6.3): a
//! pool of uniform windows served backward, forward or in a seeded random
//! order. `window` renders a sequence frame by frame (a frame's windows are
//! handed out only when the previous frame is complete); `animation` keeps
//! the windows of every frame in one pool, so an idle client gets a window of
//! the current frame, else one of the next. When nothing is left to hand out,
//! an idle client takes over a window another client has queued but not
//! started ([`super::steal`]).

use std::collections::VecDeque;

use rand::seq::SliceRandom;
use rand::SeedableRng;
use serde::{Deserialize, Serialize};

use super::{Ledger, Pool};
use crate::layout::{uniform_windows, Rect};
use crate::messages::{ClientId, Piece, PieceId, PieceKind};

/// The order windows leave the pool (`--order`).
///
/// `Forward` and `Backward` go row of windows by row of windows, but not
/// along a row: a row's windows leave in a spread order (0, 16, 8, 24, 4,
/// ... of 32), so the windows that several clients render at the same time
/// lie apart. Served side by side, neighbouring windows would each compute
/// the ambient records their common surroundings need before the others'
/// records arrive, which undoes most of what sharing saves.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum WindowOrder {
    /// Top row first.
    Forward,
    /// Bottom row first (the reverse of `Forward`).
    Backward,
    /// A shuffle seeded by the given value.
    Random(u64),
}

/// The window pool.
#[derive(Clone, Debug)]
pub struct WindowPool {
    queue: VecDeque<PieceId>,
    frame_of: Vec<u32>,
    barrier: bool,
}

/// The window pieces of `frames` frames, ids in frame-major order.
pub fn window_pieces(frames: u32, width: u32, height: u32, windows: u32) -> Vec<Piece> {
    let rects: Vec<Rect> = uniform_windows(width, height, windows);
    let mut out = Vec::with_capacity(rects.len() * frames as usize);
    for frame in 0..frames {
        for r in &rects {
            let id = PieceId(out.len() as u64);
            out.push(Piece {
                id,
                frame,
                rect: *r,
                kind: PieceKind::Window,
            });
        }
    }
    out
}

impl WindowPool {
    /// A pool over the ledger's window pieces. `barrier` makes it serve one
    /// frame at a time (`window`); without it, all frames mix (`animation`).
    pub fn new(ledger: &Ledger, order: WindowOrder, barrier: bool) -> WindowPool {
        let frame_of: Vec<u32> = ledger.pieces().iter().map(|p| p.frame).collect();
        let frames = frame_of.iter().copied().max().map_or(0, |f| f + 1);
        let mut queue = VecDeque::with_capacity(frame_of.len());
        for f in 0..frames {
            let mut ids: Vec<PieceId> = ledger
                .pieces()
                .iter()
                .filter(|p| p.frame == f)
                .map(|p| p.id)
                .collect();
            match order {
                WindowOrder::Forward => spread_rows(&mut ids, ledger),
                WindowOrder::Backward => {
                    spread_rows(&mut ids, ledger);
                    ids.reverse();
                }
                WindowOrder::Random(seed) => {
                    let mut rng = rand_pcg::Pcg64::seed_from_u64(seed ^ ((f as u64) << 32));
                    ids.shuffle(&mut rng);
                }
            }
            queue.extend(ids);
        }
        WindowPool {
            queue,
            frame_of,
            barrier,
        }
    }
}

/// `0..n` in the order of the bit-reversed indices (van der Corput): each
/// next index lies as far as it can from those before it.
fn spread(n: usize) -> Vec<usize> {
    let bits = n.next_power_of_two().trailing_zeros();
    let mut order: Vec<usize> = (0..n).collect();
    order.sort_by_key(|&i| {
        i.reverse_bits()
            .checked_shr(usize::BITS - bits)
            .unwrap_or(0)
    });
    order
}

/// Reorders one frame's window ids (row-major) row by row, each row's
/// windows in [`spread`] order.
fn spread_rows(ids: &mut [PieceId], ledger: &Ledger) {
    let y0 = |id: &PieceId| ledger.pieces()[id.0 as usize].rect.y0;
    for row in ids.chunk_by_mut(|a, b| y0(a) == y0(b)) {
        let orig = row.to_vec();
        for (slot, k) in row.iter_mut().zip(spread(orig.len())) {
            *slot = orig[k];
        }
    }
}

impl Pool for WindowPool {
    fn pick(&mut self, ledger: &Ledger, _client: ClientId) -> Option<PieceId> {
        let &id = self.queue.front()?;
        if self.barrier && Some(self.frame_of[id.0 as usize]) != ledger.current_frame() {
            return None;
        }
        self.queue.pop_front()
    }

    fn requeue(&mut self, _ledger: &Ledger, ids: &[PieceId]) {
        // Work coming back goes before the rest of its frame, after any
        // earlier frame: it is the oldest work of the current frame.
        for &id in ids.iter().rev() {
            let f = self.frame_of[id.0 as usize];
            let at = self
                .queue
                .iter()
                .position(|q| self.frame_of[q.0 as usize] >= f)
                .unwrap_or(self.queue.len());
            self.queue.insert(at, id);
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::policy::{Command, Core, Event};

    fn core(frames: u32, order: WindowOrder, barrier: bool) -> Core<WindowPool> {
        let ledger = Ledger::new(window_pieces(frames, 40, 40, 16), frames);
        let pool = WindowPool::new(&ledger, order, barrier);
        Core::new(ledger, pool)
    }

    fn assigned(out: &[Command]) -> Vec<u64> {
        out.iter()
            .flat_map(|c| match c {
                Command::Assign { pieces, .. } => pieces.iter().map(|p| p.id.0).collect(),
                _ => vec![],
            })
            .collect()
    }

    #[test]
    fn orders_are_forward_backward_and_seeded() {
        let c = ClientId(0);
        let mut out = Vec::new();
        let mut fwd = core(1, WindowOrder::Forward, true);
        fwd.handle(Event::Joined(c), &mut out);
        fwd.handle(Event::Want { client: c, n: 5 }, &mut out);
        // 4 x 4 windows: the top row spread (0, 2, 1, 3), then the next.
        assert_eq!(assigned(&out), vec![0, 2, 1, 3, 4]);
        out.clear();
        let mut back = core(1, WindowOrder::Backward, true);
        back.handle(Event::Joined(c), &mut out);
        back.handle(Event::Want { client: c, n: 5 }, &mut out);
        assert_eq!(assigned(&out), vec![15, 13, 14, 12, 11]);
        let draw = |seed| {
            let mut out = Vec::new();
            let mut r = core(1, WindowOrder::Random(seed), true);
            r.handle(Event::Joined(c), &mut out);
            r.handle(Event::Want { client: c, n: 16 }, &mut out);
            assigned(&out)
        };
        assert_eq!(draw(7), draw(7));
        assert_ne!(draw(7), draw(8));
        let mut all = draw(7);
        all.sort();
        assert_eq!(all, (0..16).collect::<Vec<_>>());
    }

    #[test]
    fn spread_visits_every_index_far_from_the_last() {
        assert_eq!(spread(8), vec![0, 4, 2, 6, 1, 5, 3, 7]);
        assert_eq!(spread(5), vec![0, 4, 2, 1, 3]);
        assert_eq!(spread(1), vec![0]);
        assert!(spread(0).is_empty());
    }

    #[test]
    fn window_waits_for_the_frame_animation_does_not() {
        let (a, b) = (ClientId(0), ClientId(1));
        for (barrier, expect_b) in [(true, 0), (false, 1)] {
            let mut p = core(2, WindowOrder::Forward, barrier);
            let mut out = Vec::new();
            p.handle(Event::Joined(a), &mut out);
            p.handle(Event::Joined(b), &mut out);
            p.handle(Event::Want { client: a, n: 16 }, &mut out);
            out.clear();
            p.handle(Event::Want { client: b, n: 1 }, &mut out);
            assert_eq!(assigned(&out).len(), expect_b, "barrier {barrier}");
            if expect_b == 1 {
                assert_eq!(assigned(&out), vec![16], "a window of the next frame");
            }
        }
    }

    fn revoked(out: &[Command]) -> Vec<(ClientId, Vec<u64>)> {
        out.iter()
            .filter_map(|c| match c {
                Command::Revoke { client, pieces } => {
                    Some((*client, pieces.iter().map(|p| p.0).collect()))
                }
                _ => None,
            })
            .collect()
    }

    /// One frame of 16 windows, forward; client a asks for `n`, then b for 1.
    fn a_then_b(n: u32) -> (Core<WindowPool>, ClientId, ClientId, Vec<Command>) {
        let (a, b) = (ClientId(0), ClientId(1));
        let mut p = core(1, WindowOrder::Forward, true);
        let mut out = Vec::new();
        p.handle(Event::Joined(a), &mut out);
        p.handle(Event::Joined(b), &mut out);
        p.handle(Event::Want { client: a, n }, &mut out);
        p.handle(Event::Want { client: b, n: 1 }, &mut out);
        (p, a, b, out)
    }

    #[test]
    fn an_idle_client_takes_over_a_queued_window_at_the_end() {
        let (mut p, a, b, mut out) = a_then_b(15);
        assert!(
            revoked(&out).is_empty(),
            "no revoke while windows are pooled"
        );
        let b_first = *p.ledger.held(b).first().unwrap();
        let a_last = *p.ledger.held(a).last().unwrap();
        out.clear();
        p.handle(
            Event::Finished {
                client: b,
                piece: b_first,
            },
            &mut out,
        );
        p.handle(Event::Want { client: b, n: 1 }, &mut out);
        assert_eq!(revoked(&out), vec![(a, vec![a_last.0])], "a's last window");
        out.clear();
        // Asked again before a answers: nothing more is revoked.
        p.handle(Event::Want { client: b, n: 1 }, &mut out);
        assert!(revoked(&out).is_empty());
        p.handle(
            Event::Released {
                client: a,
                pieces: vec![a_last],
            },
            &mut out,
        );
        assert_eq!(assigned(&out), vec![a_last.0], "the window goes to b");
        assert_eq!(p.ledger.owner(a_last), Some(b));
        assert_eq!(p.ledger.outstanding(a), 14);
    }

    #[test]
    fn a_window_kept_is_not_asked_for_again() {
        let (mut p, a, b, mut out) = a_then_b(16);
        let last = *p.ledger.held(a).last().unwrap();
        assert_eq!(revoked(&out), vec![(a, vec![last.0])]);
        out.clear();
        // a had started it: nothing comes back, and a is left alone.
        p.handle(
            Event::Released {
                client: a,
                pieces: vec![],
            },
            &mut out,
        );
        p.handle(Event::Want { client: b, n: 1 }, &mut out);
        assert!(revoked(&out).is_empty() && assigned(&out).is_empty());
        // Nor is that window asked for once a has finished another.
        let first = *p.ledger.held(a).first().unwrap();
        p.handle(
            Event::Finished {
                client: a,
                piece: first,
            },
            &mut out,
        );
        p.handle(Event::Want { client: b, n: 1 }, &mut out);
        assert!(revoked(&out).is_empty());
    }

    #[test]
    fn a_window_released_after_its_thief_left_goes_back_to_the_pool() {
        let (mut p, a, b, mut out) = a_then_b(16);
        let last = *p.ledger.held(a).last().unwrap();
        assert_eq!(revoked(&out), vec![(a, vec![last.0])]);
        out.clear();
        p.handle(Event::Lost(b), &mut out);
        p.handle(
            Event::Released {
                client: a,
                pieces: vec![last],
            },
            &mut out,
        );
        assert!(assigned(&out).is_empty());
        p.handle(Event::Want { client: a, n: 1 }, &mut out);
        assert_eq!(assigned(&out), vec![last.0], "back in the pool");
    }

    #[test]
    fn lost_windows_come_back_first_and_late_results_are_refused() {
        let (a, b) = (ClientId(0), ClientId(1));
        let mut p = core(1, WindowOrder::Forward, true);
        let mut out = Vec::new();
        p.handle(Event::Joined(a), &mut out);
        p.handle(Event::Joined(b), &mut out);
        p.handle(Event::Want { client: a, n: 2 }, &mut out);
        p.handle(Event::Lost(a), &mut out);
        out.clear();
        p.handle(Event::Want { client: b, n: 3 }, &mut out);
        // a's two (0 and 2, the top row spread) first, then the next (1).
        assert_eq!(assigned(&out), vec![0, 2, 1]);
        assert!(
            !p.ledger.finish(PieceId(0), a),
            "a's late result is refused"
        );
    }
}
