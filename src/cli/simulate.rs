//! `render simulate COSTMAP`: the partitioning strategies run by the
//! discrete-event simulator of radfarm-actors on a real render's per-pixel
//! cost map, for many clients on one machine (the paper's Tables 3 to 6).
//!
//! The map (from a sequential render) gives the sequential time every
//! speedup is measured against, and the cost of scanbar and static pieces.
//! Window rows `window-N` charge each window the map's pixels, which leaves
//! out the extra primary rays a real window traces (pict restarts its
//! pattern in every window): those speedups are upper bounds. Rows
//! `window-N*` charge each window what it cost in a real window render
//! (`--window-costs`, maps made by `render --strategy window --windows N
//! --clients 1 --client-threads 1 --cost-map FILE`): the restart's rays are
//! in, so those speedups are estimates. By default (`--window-charge rays`)
//! a window costs its measured rays at the sequential map's seconds per
//! ray, times `--window-ray-cost` (a window render's CPU per ray over the
//! sequential render's, measured on interleaved runs: windows do work that
//! is not rays, such as the ambient lookups of their extra primary rays).
//! Ray counts are exact and repeat, while the CPU seconds of one window vary
//! by 20% from run to run on a shared machine. `--window-charge seconds`
//! charges each window's own measured CPU seconds instead. Static is simulated with uniform bars, with each
//! estimate the render stored in the map (5 and 20 random primary rays per
//! bar, counted as rays `r` or intersections `i`), and as "optimum" with
//! each bar's exact cost; each partition without and with (`+lb`) load
//! balancing.

use super::farm_args::Order;
use crate::farm::{actor_bars, CostMapError, CostMapFile};
use crate::pict::PictParams;
use clap::Parser;
use radfarm_actors::layout::uniform_windows;
use radfarm_actors::sim::{simulate, simulate_with, CostMap, SimConfig};
use radfarm_actors::{CostMeasure, Job, Rect, StrategyConfig, WindowOrder};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// `render simulate`: simulated speedups of every strategy on a cost map.
#[derive(Debug, Parser)]
#[command(name = "render simulate")]
pub struct SimulateArgs {
    /// A cost map written by `render --cost-map FILE.json`.
    pub cost_map: PathBuf,
    /// Client counts to simulate.
    #[arg(long, value_delimiter = ',', default_value = "2,4,8,16,64")]
    pub clients: Vec<u32>,
    /// rpict -ps of the render (for the scanbar layout).
    #[arg(long = "ps", default_value_t = 4)]
    pub ps: u32,
    /// Windows for the window strategy (several allowed).
    #[arg(long, value_delimiter = ',', default_value = "64,256,1024")]
    pub windows: Vec<u32>,
    /// Orders the window strategy serves its windows in (several allowed).
    #[arg(long, value_delimiter = ',', default_value = "backward,forward")]
    pub order: Vec<Order>,
    /// Pieces a client asks for beyond one per worker (as the real
    /// client's prefetch).
    #[arg(long, default_value_t = 1)]
    pub prefetch: u32,
    /// Scale the map's costs so the sequential render takes this many
    /// seconds (its pattern kept): the same picture on a slower machine or
    /// at heavier settings, where the network weighs less. Default: the
    /// map's own measured seconds.
    #[arg(long, value_name = "SECONDS")]
    pub sequential_seconds: Option<f64>,
    /// Cost maps of window renders of the same picture: each adds window
    /// rows charged with the windows' measured costs.
    #[arg(long, value_delimiter = ',', value_name = "FILE.json")]
    pub window_costs: Vec<PathBuf>,
    /// What a measured window costs: its rays at the sequential map's
    /// seconds per ray, or the CPU seconds it took.
    #[arg(long, value_enum, default_value = "rays")]
    pub window_charge: Charge,
    /// With `--window-charge rays`: what one ray of a window costs, in rays
    /// of the sequential render.
    #[arg(long, default_value_t = 1.0, value_name = "F")]
    pub window_ray_cost: f64,
    /// Server seconds per message it handles (its CPU per message).
    #[arg(long, default_value_t = 0.0, value_name = "SECONDS")]
    pub server_secs: f64,
    /// One-way link latency, seconds.
    #[arg(long, default_value_t = 1e-4)]
    pub latency: f64,
    /// Link bandwidth, bytes per second.
    #[arg(long, default_value_t = 1.25e8)]
    pub bandwidth: f64,
}

/// Runs `render simulate` with the arguments after `simulate`.
pub fn run(argv: &[String]) -> i32 {
    let args = match SimulateArgs::try_parse_from(argv) {
        Ok(a) => a,
        Err(e) => {
            let _ = e.print();
            return if e.use_stderr() { 2 } else { 0 };
        }
    };
    let file = match CostMapFile::read(&args.cost_map) {
        Ok(f) => f,
        Err(e) => {
            eprintln!("render simulate: {e}");
            return 2;
        }
    };
    let (w, h) = (file.width, file.height);
    let mut seconds = file.seconds();
    let measured: f64 = seconds.iter().sum();
    let mut k = 1.0;
    if let Some(t) = args.sequential_seconds {
        if !(t.is_finite() && t > 0.0 && measured > 0.0) {
            eprintln!("render simulate: --sequential-seconds must be a positive number of seconds");
            return 2;
        }
        k = t / measured;
        seconds.iter_mut().for_each(|c| *c *= k);
        println!("costs scaled by {k:.4} so the sequential render takes {t} s (measured {measured:.3} s)");
    }
    let map = CostMap::new(w, h, &seconds);
    if !(args.window_ray_cost.is_finite() && args.window_ray_cost > 0.0) {
        eprintln!("render simulate: --window-ray-cost must be a positive number");
        return 2;
    }
    let mut measured_windows = Vec::new();
    for path in &args.window_costs {
        let per_ray = match args.window_charge {
            Charge::Rays => Some(file.seconds_per_ray * args.window_ray_cost),
            Charge::Seconds => None,
        };
        match window_costs(path, w, h, k, per_ray) {
            Ok(m) => measured_windows.push(m),
            Err(e) => {
                eprintln!("render simulate: {e}");
                return 2;
            }
        }
    }
    let bars = actor_bars(&PictParams {
        width: w,
        height: h,
        ps: args.ps,
        pt: 0.05,
    });
    let exact: Vec<f64> = bars
        .iter()
        .map(|b| {
            map.cost(&Rect {
                x0: 0,
                y0: b.y0,
                x1: w,
                y1: b.y1,
            })
        })
        .collect();
    if file
        .estimates
        .first()
        .is_some_and(|e| e.costs.len() != bars.len())
    {
        eprintln!(
            "render simulate: the cost map's estimates are for another -ps (give the render's -ps)"
        );
        return 2;
    }
    println!("strategy            clients  speedup  efficiency   idle_s  messages       MB");
    for &p in &args.clients {
        let stat = |name: &str, costs: &Vec<f64>, balance| {
            (
                name.to_string(),
                StrategyConfig::Static {
                    estimate_rays: 0,
                    estimate_by: CostMeasure::Rays,
                    costs: vec![costs.clone()],
                    clients: p,
                    line_first: true,
                    balance,
                },
            )
        };
        let mut partitions = vec![("static-uniform".to_string(), vec![1.0; bars.len()])];
        for e in &file.estimates {
            let name = format!("static-{}", e.short_name());
            partitions.push((name, e.costs.clone()));
        }
        partitions.push(("static-optimum".to_string(), exact.clone()));
        let mut strategies = Vec::new();
        for (name, costs) in &partitions {
            strategies.push(stat(name, costs, false));
            strategies.push(stat(&format!("{name}+lb"), costs, true));
        }
        strategies.push(("scanbar".to_string(), StrategyConfig::Scanbar));
        for &n in &args.windows {
            for o in &args.order {
                let (order, name) = window_order(*o);
                strategies.push((
                    format!("window-{n}{name}"),
                    StrategyConfig::Window { windows: n, order },
                ));
            }
        }
        let mut charged: Vec<(String, StrategyConfig, Option<&MeasuredWindows>)> = strategies
            .into_iter()
            .map(|(name, s)| (name, s, None))
            .collect();
        for m in &measured_windows {
            for o in &args.order {
                let (order, name) = window_order(*o);
                let strategy = StrategyConfig::Window {
                    windows: m.windows,
                    order,
                };
                charged.push((format!("window-{}{name}*", m.windows), strategy, Some(m)));
            }
        }
        for (name, strategy, measured) in charged {
            let job = Job {
                frames: 1,
                width: w,
                height: h,
                bars: bars.clone(),
                strategy,
            };
            let cfg = SimConfig {
                clients: p,
                threads: 1,
                prefetch: args.prefetch,
                latency: args.latency,
                bandwidth: args.bandwidth,
                line_bytes: 16 * u64::from(w),
                server_secs: args.server_secs,
            };
            let run = match measured {
                None => simulate(&job, std::slice::from_ref(&map), &cfg),
                Some(m) => simulate_with(&job, &|p| m.cost[&p.rect], &cfg)
                    .map(|r| r.against(map.total(), cfg.clients * cfg.threads)),
            };
            match run {
                Ok(r) => println!(
                    "{name:<19} {p:>8} {:>8.2} {:>11.3} {:>8.3} {:>9} {:>8.2}",
                    r.speedup,
                    r.efficiency,
                    r.idle_secs,
                    r.messages,
                    r.bytes as f64 / 1e6
                ),
                Err(e) => {
                    eprintln!("render simulate: {name} with {p} clients: {e}");
                    return 1;
                }
            }
        }
    }
    0
}

/// The windows of a window render's cost map and what each cost (seconds,
/// scaled as the sequential map).
struct MeasuredWindows {
    windows: u32,
    cost: HashMap<Rect, f64>,
}

/// What a measured window is charged (`--window-charge`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Charge {
    Rays,
    Seconds,
}

/// Reads a window render's cost map of a `width x height` picture; a piece
/// costs its rays times `per_ray` if given, else its seconds, times `scale`.
fn window_costs(
    path: &Path,
    width: u32,
    height: u32,
    scale: f64,
    per_ray: Option<f64>,
) -> Result<MeasuredWindows, CostMapError> {
    let file = CostMapFile::read(path)?;
    let path = path.to_path_buf();
    let Some(windows) = file.windows else {
        return Err(CostMapError::NotWindows { path });
    };
    if (file.width, file.height) != (width, height) {
        return Err(CostMapError::OtherPicture {
            path,
            found_width: file.width,
            found_height: file.height,
            width,
            height,
        });
    }
    let cost: HashMap<Rect, f64> = file
        .pieces
        .iter()
        .map(|p| {
            let r = Rect {
                x0: p.x0,
                y0: p.y0,
                x1: p.x1,
                y1: p.y1,
            };
            let cost = per_ray.map_or(p.seconds, |s| p.rays as f64 * s);
            (r, cost * scale)
        })
        .collect();
    let layout = uniform_windows(width, height, windows);
    if cost.len() != file.pieces.len()
        || layout.len() != cost.len()
        || layout.iter().any(|r| !cost.contains_key(r))
    {
        return Err(CostMapError::NotTheWindows {
            path,
            windows,
            width,
            height,
        });
    }
    Ok(MeasuredWindows { windows, cost })
}

/// The actors' window order and its letter in a row's name.
fn window_order(o: Order) -> (WindowOrder, &'static str) {
    let letter = match o {
        Order::Backward => "b",
        Order::Forward => "f",
        Order::Random => "r",
    };
    (o.window_order(), letter)
}
