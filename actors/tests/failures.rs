//! Clients that die mid-piece and pieces that fail: the work is redone by
//! another client and every pixel is still written exactly once. Loss is
//! detected by heartbeat timeout on tokio's paused clock.

mod common;

use std::sync::Arc;
use std::time::Duration;

use common::{hang_channel, pixel, random_costs, renderers, Hang, Tally};
use radfarm_actors::client::Kill;
use radfarm_actors::layout::uniform_bars;
use radfarm_actors::{
    ClientConfig, Job, JobError, JobOutput, LocalJob, ServerConfig, StrategyConfig, WindowOrder,
};

const W: u32 = 32;
const H: u32 = 24;

fn cfgs() -> (ServerConfig, ClientConfig) {
    let s = ServerConfig {
        heartbeat_timeout: Duration::from_secs(3),
        tick: Duration::from_millis(500),
        start_after: 3,
    };
    let c = ClientConfig {
        threads: 1,
        prefetch: 1,
        ambient_batch: 4,
        ..ClientConfig::default()
    };
    (s, c)
}

fn job(strategy: StrategyConfig) -> Job {
    Job {
        frames: 1,
        width: W,
        height: H,
        bars: uniform_bars(H, 3),
        strategy,
    }
}

fn windows() -> StrategyConfig {
    StrategyConfig::Window {
        windows: 12,
        order: WindowOrder::Forward,
    }
}

fn assert_complete(out: &JobOutput) {
    for y in 0..H {
        for x in 0..W {
            assert_eq!(out.frames[0].get(x, y), pixel(0, x, y), "pixel ({x}, {y})");
        }
    }
}

/// Client 1 hangs in its first piece and is then killed.
async fn dies_mid_piece(strategy: StrategyConfig) -> JobOutput {
    let tally = Arc::new(Tally::default());
    let cost = random_costs(W, H, 3, 10);
    let mut rs = renderers(3, W, &cost, &tally);
    let (release_tx, release_rx) = hang_channel();
    let (started_tx, mut started_rx) = tokio::sync::mpsc::unbounded_channel();
    rs[1].hang = Some(Hang {
        nth: 0,
        piece: None,
        started: started_tx,
        release: release_rx,
    });
    let (s, c) = cfgs();
    let local = LocalJob::start(
        &job(strategy),
        s,
        rs.into_iter().map(Arc::new).collect(),
        &c,
    )
    .unwrap();
    let doomed = local.clients[1].clone();
    let hung = started_rx
        .recv()
        .await
        .expect("client 1 starts its first piece");
    doomed.do_send(Kill);
    // The hung render may end now: its result reaches a dead actor. (While it
    // runs, tokio's paused clock stands still, so it must end for the
    // server's timeout to come.)
    drop(release_tx);
    let out = local
        .finish()
        .await
        .expect("the job completes without the dead client");
    assert_complete(&out);
    assert_eq!(
        out.stats.lost_clients, 1,
        "{:?} {:?}",
        out.stats, out.assignments
    );
    assert!(
        out.stats.reassigned >= 1,
        "piece {hung} was redone: {:?}",
        out.stats
    );
    assert_eq!(out.stats.clients.len(), 2, "the dead client never said bye");
    let redone = out.assignments.iter().filter(|a| a.1 == hung).count();
    assert!(redone >= 2, "piece {hung} assigned {redone} times");
    out
}

#[actix_rt::test]
async fn a_client_dying_mid_window_has_its_work_redone() {
    tokio::time::pause();
    dies_mid_piece(windows()).await;
}

#[actix_rt::test]
async fn a_client_dying_mid_scanbar_has_its_work_redone() {
    tokio::time::pause();
    dies_mid_piece(StrategyConfig::Scanbar).await;
}

#[actix_rt::test]
async fn a_client_dying_mid_static_group_has_its_work_redone() {
    tokio::time::pause();
    let costs = vec![vec![1.0; H.div_ceil(3) as usize]];
    let strategy = StrategyConfig::Static {
        estimate_rays: 5,
        estimate_by: radfarm_actors::CostMeasure::Rays,
        costs,
        clients: 3,
        line_first: false,
        balance: true,
    };
    dies_mid_piece(strategy).await;
}

#[actix_rt::test]
async fn a_failed_piece_is_rendered_again() {
    tokio::time::pause();
    let tally = Arc::new(Tally::default());
    let cost = random_costs(W, H, 5, 10);
    let rs = renderers(3, W, &cost, &tally);
    for r in &rs {
        r.fail_once.lock().extend([2, 7]);
    }
    let (s, c) = cfgs();
    let out = LocalJob::start(
        &job(StrategyConfig::Scanbar),
        s,
        rs.into_iter().map(Arc::new).collect(),
        &c,
    )
    .unwrap()
    .finish()
    .await
    .unwrap();
    assert_complete(&out);
    assert!(out.stats.total(|c| c.failed) >= 2);
    assert_eq!(out.stats.lost_clients, 0);
}

#[actix_rt::test]
async fn a_piece_that_always_fails_aborts_the_job() {
    tokio::time::pause();
    let tally = Arc::new(Tally::default());
    let cost = random_costs(W, H, 5, 10);
    let mut rs = renderers(3, W, &cost, &tally);
    for r in &mut rs {
        r.fail_always.insert(4);
    }
    let (s, c) = cfgs();
    let err = LocalJob::start(
        &job(windows()),
        s,
        rs.into_iter().map(Arc::new).collect(),
        &c,
    )
    .unwrap()
    .finish()
    .await
    .unwrap_err();
    assert_eq!(err, JobError::Aborted("piece 4 failed 4 times".into()));
}
