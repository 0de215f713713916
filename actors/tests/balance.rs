//! `static` load balancing between real actors: the client holding the
//! biggest group is held up on its first bar; the others finish their groups,
//! go idle, and are handed half of its remaining bars, then half of what is
//! left, until only the bar it is rendering is its own.

mod common;

use std::collections::BTreeSet;
use std::sync::Arc;
use std::time::Duration;

use common::{hang_channel, pixel, random_costs, renderers, Hang, Tally};
use radfarm_actors::layout::uniform_bars;
use radfarm_actors::{ClientConfig, CostMeasure, Job, LocalJob, ServerConfig, StrategyConfig};

const W: u32 = 16;
const H: u32 = 32;

#[actix_rt::test]
async fn idle_clients_take_half_of_the_busiest_clients_bars() {
    tokio::time::pause();
    // 16 bars of 2 rows: estimates 4.5 for bars 0-1 and 14-15, 0.75 for the 12
    // in between, so the groups are [0, 2), [2, 14), [14, 16).
    let mut est = vec![0.75; 16];
    for b in [0, 1, 14, 15] {
        est[b] = 4.5;
    }
    let strategy = StrategyConfig::Static {
        estimate_rays: 5,
        estimate_by: CostMeasure::Rays,
        costs: vec![est],
        clients: 3,
        line_first: false,
        balance: true,
    };
    let job = Job {
        frames: 1,
        width: W,
        height: H,
        bars: uniform_bars(H, 2),
        strategy,
    };
    let tally = Arc::new(Tally::default());
    let mut rs = renderers(3, W, &random_costs(W, H, 2, 5), &tally);
    let (release_tx, release_rx) = hang_channel();
    let (started_tx, mut started_rx) = tokio::sync::mpsc::unbounded_channel();
    let (render_tx, mut render_rx) = tokio::sync::mpsc::unbounded_channel();
    for r in &mut rs {
        let (started, release) = (started_tx.clone(), release_rx.clone());
        r.hang = Some(Hang {
            nth: u64::MAX,
            piece: Some(2),
            started,
            release,
        });
        r.on_render = Some(render_tx.clone());
    }
    let server = ServerConfig {
        heartbeat_timeout: Duration::from_secs(5),
        tick: Duration::from_secs(1),
        start_after: 3,
    };
    let client = ClientConfig {
        threads: 1,
        prefetch: 1,
        ambient_batch: 4,
        ..ClientConfig::default()
    };
    let local = LocalJob::start(
        &job,
        server,
        rs.into_iter().map(Arc::new).collect(),
        &client,
    )
    .unwrap();
    assert_eq!(
        started_rx.recv().await,
        Some(2),
        "the middle group's first bar is held up"
    );
    let mut others = BTreeSet::new();
    while others.len() < 15 {
        let id = render_rx.recv().await.unwrap();
        assert_ne!(id, 2);
        others.insert(id);
    }
    drop(release_tx);
    let out = local.finish().await.unwrap();
    for y in 0..H {
        for x in 0..W {
            assert_eq!(out.frames[0].get(x, y), pixel(0, x, y));
        }
    }
    // The first move: half of the 12 bars of the held-up client, the last 6.
    let first_move: Vec<u64> = out.assignments[16..22].iter().map(|a| a.1).collect();
    assert_eq!(first_move, vec![8, 9, 10, 11, 12, 13]);
    assert!(
        out.assignments[16..22]
            .iter()
            .all(|a| a.0 == out.assignments[16].0),
        "to one client"
    );
    let holder = out.assignments.iter().find(|a| a.1 == 2).unwrap().0;
    assert!(
        out.assignments[16..].iter().all(|a| a.0 != holder),
        "nothing moves back to it"
    );
    assert_eq!(
        out.stats.bars_moved, 11,
        "every bar but the one it renders moved"
    );
    assert_eq!(out.stats.late_results, 0);
    let holder_stats = out.stats.client(radfarm_actors::ClientId(holder)).unwrap();
    assert_eq!(holder_stats.pieces, 1);
    assert_eq!(holder_stats.released, 11);
}
