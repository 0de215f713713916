//! One render as a job of the actor system (radfarm-actors; rpiece's and
//! ranimate's part of Radiance): a server and local clients in this
//! process, each client a [`FarmRenderer`] with its own worker threads,
//! and, when listening, remote workers besides. Configured by plain
//! values ([`FarmConfig`]); the command line maps its options to them.

use super::costmap::PixelCosts;
use super::renderer::{actor_bars, FarmRenderer};
use super::transport::{run_listening, ListenConfig};
use super::{FarmError, RenderSettings};
use crate::image::Image;
use crate::raytrace::RayCounts;
use crate::render::Renderer;
use radfarm_actors::{
    renderer::estimate_frames, run_local, ClientConfig, CostMeasure, Job, JobStats, ServerConfig,
    StrategyConfig, WindowOrder,
};
use std::sync::Arc;

/// The partitioning strategy (DESIGN.md section 4).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Strategy {
    /// Contiguous groups of scanbars of equal estimated cost, one per client.
    Static,
    /// A pool of scanbars; neighbours kept on one client when possible.
    Scanbar,
    /// Uniform windows, each rendered as its own small rpict picture.
    Window,
    /// The windows of every frame of a view sequence in one pool.
    Animation,
}

/// How a farm render is run.
pub struct FarmConfig {
    pub strategy: Strategy,
    /// Windows per frame for `window` and `animation`.
    pub windows: u32,
    /// The order windows are served in.
    pub order: WindowOrder,
    /// Local clients, each with its own threads (and ambient replica).
    pub clients: u32,
    /// Worker threads per client (none: every core shared among them).
    pub client_threads: Option<u32>,
    /// Random primary rays per scanbar for the `static` cost estimate.
    pub estimate_rays: u32,
    /// What the `static` estimate counts.
    pub estimate_by: CostMeasure,
    /// `static` load balancing: an idle client takes half the busiest one's bars.
    pub balance: bool,
    /// Take remote workers too (none: local clients only).
    pub listen: Option<ListenConfig>,
}

/// Frames rendered by the actor system, and the job's statistics.
pub struct FarmResult {
    pub frames: Vec<Image>,
    pub stats: JobStats,
    /// Rays of every client for the picture, by kind.
    pub counts: RayCounts,
    /// Rays traced for the `static` cost estimate.
    pub estimate: RayCounts,
}

/// The actors' strategy of `cfg` for `clients` clients, with `static`'s
/// cost estimate made by `estimator`.
fn strategy(
    cfg: &FarmConfig,
    clients: u32,
    estimator: &FarmRenderer,
    job_frames: u32,
) -> StrategyConfig {
    match cfg.strategy {
        Strategy::Static => {
            let bars = actor_bars(estimator.params());
            let by = cfg.estimate_by;
            let costs = estimate_frames(estimator, job_frames, &bars, cfg.estimate_rays, by);
            StrategyConfig::Static {
                estimate_rays: cfg.estimate_rays,
                estimate_by: by,
                costs,
                clients,
                line_first: true,
                balance: cfg.balance,
            }
        }
        Strategy::Scanbar => StrategyConfig::Scanbar,
        Strategy::Window => StrategyConfig::Window {
            windows: cfg.windows,
            order: cfg.order,
        },
        Strategy::Animation => StrategyConfig::Animation {
            windows: cfg.windows,
            order: cfg.order,
        },
    }
}

/// Renders one frame per view of `settings` with the configured strategy;
/// `renderers` holds one renderer per client (each with its own ambient
/// cache), or one that every client shares; `costs` records what every
/// piece cost.
pub fn render_farm(
    cfg: &FarmConfig,
    renderers: Vec<Arc<Renderer>>,
    settings: &RenderSettings,
    costs: Option<Arc<PixelCosts>>,
) -> Result<FarmResult, FarmError> {
    // With --listen, local clients may be none: remote workers only.
    let (local, remote) = match &cfg.listen {
        Some(l) => (cfg.clients, l.wait_workers),
        None => (cfg.clients.max(1), 0),
    };
    let clients = (local + remote).max(1);
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get() as u32);
    let threads = cfg.client_threads.unwrap_or((cores / local.max(1)).max(1));
    let frames = settings.views.len() as u32;
    let mut renderers: Vec<Arc<FarmRenderer>> = (0..local.max(1) as usize)
        .map(|i| {
            let r = renderers[i.min(renderers.len() - 1)].clone();
            let mut f = FarmRenderer::new(r, settings.clone());
            f.costs = costs.clone();
            if clients > 1 && renderers.len() > 1 && settings.share_ambient {
                f.share_ambient();
            }
            Arc::new(f)
        })
        .collect();
    let job = Job {
        frames,
        width: settings.pict.width,
        height: settings.pict.height,
        bars: actor_bars(&settings.pict),
        strategy: strategy(cfg, clients, &renderers[0], frames),
    };
    let server = ServerConfig {
        start_after: clients,
        ..ServerConfig::default()
    };
    let client = ClientConfig {
        threads,
        ambient_batch: match settings.ambient_batch {
            0 => ClientConfig::default().ambient_batch,
            n => n,
        },
        ..ClientConfig::default()
    };
    let keep = renderers.clone();
    renderers.truncate(local as usize);
    let out = match &cfg.listen {
        Some(l) => run_listening(l, &job, server, renderers, &client)?,
        None => actix::System::new().block_on(run_local(&job, server, renderers, &client))?,
    };
    let frames = out
        .frames
        .into_iter()
        .map(|f| {
            let pixels = f.rgb.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
            Image {
                width: f.width as usize,
                height: f.height as usize,
                pixels,
            }
        })
        .collect();
    let (mut counts, mut estimate) = (RayCounts::default(), RayCounts::default());
    for r in &keep {
        counts.merge(&r.totals());
        estimate.merge(&r.estimate_totals());
    }
    Ok(FarmResult {
        frames,
        stats: out.stats,
        counts,
        estimate,
    })
}
