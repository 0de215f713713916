//! The pure policies driven directly: static partitioning and load
//! balancing, and a random storm of joins, finishes, failures, releases and
//! losses under every strategy, after which every piece is done exactly once.

use std::collections::{BTreeMap, BTreeSet};

use radfarm_actors::layout::uniform_bars;
use radfarm_actors::policy::static_split::partition;
use radfarm_actors::policy::{Command, Event, Policy};
use radfarm_actors::{ClientId, CostMeasure, Job, PieceId, StrategyConfig, WindowOrder};
use rand::{Rng, SeedableRng};

fn static_job(costs: Vec<f64>, clients: u32, line_first: bool) -> Job {
    let n = costs.len() as u32;
    let strategy = StrategyConfig::Static {
        estimate_rays: 20,
        estimate_by: CostMeasure::Intersections,
        costs: vec![costs],
        clients,
        line_first,
        balance: true,
    };
    Job {
        frames: 1,
        width: 8,
        height: n * 2,
        bars: uniform_bars(n * 2, 2),
        strategy,
    }
}

fn assigned(out: &[Command], to: ClientId) -> Vec<u64> {
    out.iter()
        .flat_map(|c| match c {
            Command::Assign { client, pieces } if *client == to => {
                pieces.iter().map(|p| p.id.0).collect()
            }
            _ => vec![],
        })
        .collect()
}

#[test]
fn partition_equalises_estimated_cost() {
    let costs = [1.0, 1.0, 1.0, 1.0, 8.0, 1.0, 1.0, 1.0, 1.0, 4.0];
    let cuts = partition(&costs, 3);
    assert_eq!(cuts.len(), 4);
    let sums: Vec<f64> = cuts
        .windows(2)
        .map(|w| costs[w[0]..w[1]].iter().sum())
        .collect();
    assert_eq!(sums.iter().sum::<f64>(), 20.0);
    assert!(sums.iter().all(|&s| s <= 9.0), "{cuts:?} {sums:?}");
    assert_eq!(partition(&[1.0; 12], 4), vec![0, 3, 6, 9, 12]);
    assert_eq!(
        partition(&[1.0; 2], 5),
        vec![0, 1, 2],
        "never more groups than bars"
    );
}

#[test]
fn static_hands_each_client_its_group_shared_line_first() {
    let mut p = static_job(vec![1.0; 9], 3, true).policy().unwrap();
    let mut out = Vec::new();
    for c in 0..3 {
        out.extend(p.handle(Event::Joined(ClientId(c))));
    }
    assert_eq!(
        assigned(&out, ClientId(0)),
        vec![2, 0, 1],
        "bar 2 holds the line shared with bar 3"
    );
    assert_eq!(assigned(&out, ClientId(1)), vec![5, 3, 4]);
    assert_eq!(
        assigned(&out, ClientId(2)),
        vec![6, 7, 8],
        "the last group shares no line below"
    );
}

#[test]
fn static_load_balancing_moves_half_of_the_remaining_bars() {
    let (a, b) = (ClientId(0), ClientId(1));
    let mut p = static_job(vec![1.0; 12], 2, false).policy().unwrap();
    p.handle(Event::Joined(a));
    p.handle(Event::Joined(b));
    p.handle(Event::Want { client: a, n: 2 });
    p.handle(Event::Want { client: b, n: 2 });
    // b finishes one bar; a finishes all six of its own.
    p.handle(Event::Finished {
        client: b,
        piece: PieceId(6),
    });
    let mut out = Vec::new();
    for id in 0..6 {
        out = p.handle(Event::Finished {
            client: a,
            piece: PieceId(id),
        });
    }
    let revoke = |pieces: &[u64]| {
        vec![Command::Revoke {
            client: b,
            pieces: pieces.iter().map(|&i| PieceId(i)).collect(),
        }]
    };
    assert_eq!(
        out,
        revoke(&[10, 11]),
        "b has 5 bars left (7 to 11): the last 2 move"
    );
    out = p.handle(Event::Released {
        client: b,
        pieces: vec![PieceId(10), PieceId(11)],
    });
    assert_eq!(assigned(&out, a), vec![10, 11]);
    assert_eq!(p.ledger().held(b), &[PieceId(7), PieceId(8), PieceId(9)]);
    for id in [10, 11] {
        out = p.handle(Event::Finished {
            client: a,
            piece: PieceId(id),
        });
    }
    assert_eq!(out, revoke(&[9]), "3 left: 1 moves");
    out = p.handle(Event::Released {
        client: b,
        pieces: vec![PieceId(9)],
    });
    assert_eq!(assigned(&out, a), vec![9]);
    out = p.handle(Event::Finished {
        client: a,
        piece: PieceId(9),
    });
    assert_eq!(out, revoke(&[8]), "2 left: 1 moves");
    out = p.handle(Event::Released {
        client: b,
        pieces: vec![],
    });
    assert!(
        out.is_empty(),
        "b had started it: a stays idle, b is spared"
    );
    out = p.handle(Event::Finished {
        client: b,
        piece: PieceId(7),
    });
    assert!(out.is_empty(), "one bar left: no move {out:?}");
    p.handle(Event::Finished {
        client: b,
        piece: PieceId(8),
    });
    assert!(p.complete());
}

fn policy_for(strategy: usize, frames: u32, clients: u32) -> Policy {
    let bars = uniform_bars(40, 4);
    let strategy = match strategy {
        0 => StrategyConfig::Window {
            windows: 16,
            order: WindowOrder::Random(3),
        },
        1 => StrategyConfig::Animation {
            windows: 16,
            order: WindowOrder::Backward,
        },
        2 => StrategyConfig::Scanbar,
        _ => StrategyConfig::Static {
            estimate_rays: 5,
            estimate_by: CostMeasure::Rays,
            costs: (0..frames)
                .map(|f| (0..10).map(|b| 1.0 + ((b * 7 + f) % 5) as f64).collect())
                .collect(),
            clients,
            line_first: true,
            balance: true,
        },
    };
    Job {
        frames,
        width: 40,
        height: 40,
        bars,
        strategy,
    }
    .policy()
    .unwrap()
}

/// Random clients joining, finishing, failing, releasing and dying, in
/// random order; the policy must finish every piece exactly once.
#[test]
fn a_storm_of_events_finishes_every_piece_once() {
    for seed in 0..200u64 {
        let mut rng = rand_pcg::Pcg64::seed_from_u64(seed);
        let strategy = (seed % 4) as usize;
        let clients = rng.random_range(1..=16u32);
        let frames = rng.random_range(1..=3u32);
        let mut p = policy_for(strategy, frames, clients);
        let mut held: BTreeMap<ClientId, Vec<PieceId>> = BTreeMap::new();
        let mut revoked: BTreeMap<ClientId, Vec<PieceId>> = BTreeMap::new();
        let mut finished = BTreeSet::new();
        let mut next = 0;
        let mut inbox: Vec<Command> = Vec::new();
        for _step in 0..100_000 {
            if p.complete() {
                break;
            }
            for cmd in inbox.drain(..) {
                match cmd {
                    Command::Assign { client, pieces } => held
                        .entry(client)
                        .or_default()
                        .extend(pieces.iter().map(|p| p.id)),
                    Command::Revoke { client, pieces } => {
                        revoked.entry(client).or_default().extend(pieces)
                    }
                    Command::Abort(why) => panic!("seed {seed}: {why}"),
                }
            }
            let live: Vec<ClientId> = held.keys().copied().collect();
            let roll = rng.random_range(0..100);
            let event = if live.is_empty() || (roll < 3 && next < 24) {
                let c = ClientId(next);
                next += 1;
                held.insert(c, Vec::new());
                inbox.extend(p.handle(Event::Joined(c)));
                Event::Want {
                    client: c,
                    n: rng.random_range(1..4),
                }
            } else {
                let c = live[rng.random_range(0..live.len())];
                let h = held.get_mut(&c).unwrap();
                if let Some(ids) = revoked.remove(&c) {
                    let give: Vec<PieceId> = ids
                        .into_iter()
                        .filter(|id| h.contains(id) && rng.random_bool(0.7))
                        .collect();
                    h.retain(|id| !give.contains(id));
                    Event::Released {
                        client: c,
                        pieces: give,
                    }
                } else if roll < 5 && live.len() > 1 {
                    held.remove(&c);
                    Event::Lost(c)
                } else if h.is_empty() {
                    Event::Want { client: c, n: 1 }
                } else {
                    let id = h.remove(rng.random_range(0..h.len()));
                    if roll < 10 {
                        inbox.extend(p.handle(Event::Failed {
                            client: c,
                            piece: id,
                        }));
                        Event::Want { client: c, n: 1 }
                    } else {
                        assert_eq!(p.ledger().owner(id), Some(c), "seed {seed}");
                        assert!(
                            finished.insert(id),
                            "seed {seed}: piece {id:?} finished twice"
                        );
                        inbox.extend(p.handle(Event::Finished {
                            client: c,
                            piece: id,
                        }));
                        Event::Want { client: c, n: 1 }
                    }
                }
            };
            inbox.extend(p.handle(event));
        }
        assert!(
            p.complete(),
            "seed {seed} strategy {strategy}: {} of {} done",
            p.ledger().done(),
            p.ledger().pieces().len()
        );
        assert_eq!(finished.len(), p.ledger().pieces().len());
    }
}

#[test]
fn only_failures_count_towards_giving_up() {
    let mut p = policy_for(0, 1, 1);
    let mut c = 0;
    let next_holder = |p: &mut Policy, c: &mut u32| {
        let id = ClientId(*c);
        *c += 1;
        p.handle(Event::Joined(id));
        let out = p.handle(Event::Want { client: id, n: 1 });
        assert_eq!(assigned(&out, id).len(), 1, "{out:?}");
        (id, PieceId(assigned(&out, id)[0]))
    };
    let (first, piece) = next_holder(&mut p, &mut c);
    p.handle(Event::Lost(first));
    for _ in 0..5 {
        let (holder, again) = next_holder(&mut p, &mut c);
        assert_eq!(again, piece, "lost work comes back first");
        p.handle(Event::Lost(holder));
    }
    for n in 1..=4 {
        let (holder, again) = next_holder(&mut p, &mut c);
        assert_eq!(again, piece);
        let out = p.handle(Event::Failed {
            client: holder,
            piece,
        });
        let aborted = out.iter().any(|c| matches!(c, Command::Abort(_)));
        assert_eq!(aborted, n == 4, "failure {n}");
        p.handle(Event::Lost(holder));
    }
}
