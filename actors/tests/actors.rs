//! Actor-level tests: a server, its relay and 1 to 16 local clients render
//! synthetic pieces with random costs under every strategy. Time is tokio's
//! paused clock, so heartbeats and timeouts never depend on the machine.

mod common;

use std::sync::Arc;
use std::time::Duration;

use common::{pixel, random_costs, renderers, Synth, Tally};
use radfarm_actors::layout::uniform_bars;
use radfarm_actors::renderer::estimate_frames;
use radfarm_actors::{
    run_local, ClientConfig, CostMeasure, Job, JobOutput, ServerConfig, StrategyConfig, WindowOrder,
};

const W: u32 = 48;
const H: u32 = 40;
const YSTEP: u32 = 4;

pub fn job(strategy: &str, frames: u32, clients: u32, synth: &Synth) -> Job {
    let bars = uniform_bars(H, YSTEP);
    let strategy = match strategy {
        "window-forward" => StrategyConfig::Window {
            windows: 24,
            order: WindowOrder::Forward,
        },
        "window-backward" => StrategyConfig::Window {
            windows: 24,
            order: WindowOrder::Backward,
        },
        "window-random" => StrategyConfig::Window {
            windows: 24,
            order: WindowOrder::Random(11),
        },
        "animation" => StrategyConfig::Animation {
            windows: 12,
            order: WindowOrder::Forward,
        },
        "scanbar" => StrategyConfig::Scanbar,
        "static" => StrategyConfig::Static {
            estimate_rays: 5,
            estimate_by: CostMeasure::Rays,
            costs: estimate_frames(synth, frames, &bars, 5, CostMeasure::Rays),
            clients,
            line_first: true,
            balance: true,
        },
        other => panic!("no strategy {other}"),
    };
    Job {
        frames,
        width: W,
        height: H,
        bars,
        strategy,
    }
}

pub fn server_cfg(start_after: u32) -> ServerConfig {
    ServerConfig {
        heartbeat_timeout: Duration::from_secs(5),
        tick: Duration::from_secs(1),
        start_after,
    }
}

pub fn client_cfg(threads: u32) -> ClientConfig {
    ClientConfig {
        threads,
        prefetch: 1,
        ambient_batch: 3,
        ..ClientConfig::default()
    }
}

fn check_frames(out: &JobOutput, frames: u32) {
    assert_eq!(out.frames.len(), frames as usize);
    for (f, img) in out.frames.iter().enumerate() {
        for y in 0..H {
            for x in 0..W {
                assert_eq!(
                    img.get(x, y),
                    pixel(f as u32, x, y),
                    "frame {f} pixel ({x}, {y})"
                );
            }
        }
    }
}

fn check_lines(tally: &Tally, frames: u32) {
    let nbars = H.div_ceil(YSTEP);
    let published = tally.published.lock();
    for f in 0..frames {
        for b in 1..nbars {
            assert_eq!(
                published.get(&(f, b)),
                Some(&1),
                "line {f}:{b} computed once"
            );
        }
    }
    assert_eq!(published.len() as u32, frames * (nbars - 1));
}

fn check_ambient(tally: &Tally, clients: u32) {
    let made = tally.made.lock();
    let added = tally.added.lock();
    for r in made.iter() {
        for c in 0..clients {
            let n = added.get(&(c, r.clone())).copied().unwrap_or(0);
            let want = u32::from(c != r.origin);
            assert_eq!(n, want, "record {r:?} at client {c}");
        }
    }
    assert_eq!(added.len(), made.len() * (clients as usize - 1));
}

async fn run(
    strategy: &str,
    frames: u32,
    clients: u32,
    threads: u32,
    seed: u64,
) -> (JobOutput, Arc<Tally>) {
    let tally = Arc::new(Tally::default());
    let cost = random_costs(W, H, seed, 40);
    let synths = renderers(clients, W, &cost, &tally);
    let job = job(strategy, frames, clients, &synths[0]);
    let rs = synths.into_iter().map(Arc::new).collect();
    let start_after = if strategy == "static" {
        clients
    } else {
        clients.div_ceil(2)
    };
    let out = run_local(&job, server_cfg(start_after), rs, &client_cfg(threads))
        .await
        .expect("job ends");
    (out, tally)
}

#[actix_rt::test]
async fn every_strategy_writes_every_pixel_once_for_1_to_16_clients() {
    tokio::time::pause();
    let strategies = [
        "window-forward",
        "window-backward",
        "window-random",
        "scanbar",
        "static",
        "animation",
    ];
    for (i, strategy) in strategies.iter().enumerate() {
        for (j, clients) in [1u32, 2, 3, 5, 8, 16].into_iter().enumerate() {
            let frames = if *strategy == "animation" {
                3
            } else {
                1 + (j as u32 % 2)
            };
            let threads = 1 + (j as u32 % 2);
            let (out, tally) = run(strategy, frames, clients, threads, (i * 10 + j) as u64).await;
            check_frames(&out, frames);
            if matches!(*strategy, "scanbar" | "static") {
                check_lines(&tally, frames);
                assert_eq!(out.stats.lines_duplicate, 0);
            }
            check_ambient(&tally, clients);
            assert_eq!(out.stats.late_results, 0, "{strategy}");
            assert_eq!(out.stats.lost_clients, 0, "{strategy}");
            assert_eq!(out.stats.clients.len(), clients as usize);
            let pieces = out.stats.total(|c| c.pieces);
            assert_eq!(
                pieces, out.stats.pieces,
                "{strategy} with {clients} clients"
            );
            let speculated = out.stats.total(|c| c.speculated);
            assert_eq!(
                speculated,
                *tally.speculated.lock(),
                "every speculation reconciled"
            );
            let reconciled = out.stats.total(|c| c.reconciled_pixels);
            assert_eq!(reconciled, speculated * W as u64);
        }
    }
}
