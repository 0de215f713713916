//! A render job as the server receives it: frames, picture size, the bar
//! layout, and the strategy with its settings (`--strategy`, `--windows`,
//! `--order`, `--estimate-rays`, `--estimate-by`). Building the job's policy
//! checks the settings.

use serde::{Deserialize, Serialize};

use crate::layout::{bars_cover, BarSpan};
use crate::policy::scanbar::{bar_pieces, ScanbarPool};
use crate::policy::static_split::StaticPool;
use crate::policy::window::{window_pieces, WindowOrder, WindowPool};
use crate::policy::{Core, Ledger, Policy};
use crate::renderer::CostMeasure;

/// The strategy and its settings.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum StrategyConfig {
    /// `static`: `costs[frame][bar]` from the renderer's estimate, cut for
    /// `clients` clients.
    Static {
        /// Rays per bar the estimate used (5 or 20), kept for the stats.
        estimate_rays: u32,
        /// What the estimate counted.
        estimate_by: CostMeasure,
        /// Estimated cost of each bar of each frame.
        costs: Vec<Vec<f64>>,
        /// Number of groups (the clients expected).
        clients: u32,
        /// Send each group's bar holding the shared line below first.
        line_first: bool,
        /// Move half of the busiest client's bars to an idle one.
        balance: bool,
    },
    /// `scanbar`: a pool of bars.
    Scanbar,
    /// `window`: `windows` uniform windows per frame, frame by frame.
    Window { windows: u32, order: WindowOrder },
    /// `animation`: the windows of every frame in one pool.
    Animation { windows: u32, order: WindowOrder },
}

/// A render job.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Job {
    /// Frames (1 for a single picture).
    pub frames: u32,
    /// Picture width in pixels.
    pub width: u32,
    /// Picture height in pixels.
    pub height: u32,
    /// The scanbars of a frame, top to bottom (used by `static`/`scanbar`).
    pub bars: Vec<BarSpan>,
    /// How to cut and hand out the work.
    pub strategy: StrategyConfig,
}

/// A job that cannot run.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum JobError {
    /// The bar layout does not tile the picture.
    #[error("the {0} scanbars do not cover rows 0..{1} once each")]
    BadBars(usize, u32),
    /// Nothing to render.
    #[error("empty job: {frames} frames of {width}x{height}")]
    Empty {
        frames: u32,
        width: u32,
        height: u32,
    },
    /// Cost estimates do not match the bars.
    #[error("static strategy: {got} cost rows of {len} for {frames} frames of {bars} bars")]
    BadCosts {
        got: usize,
        len: usize,
        frames: u32,
        bars: usize,
    },
    /// Zero windows asked for.
    #[error("--windows must be at least 1")]
    NoWindows,
    /// The policy gave up (a piece failed too often).
    #[error("job aborted: {0}")]
    Aborted(String),
    /// A pixel written twice or never, or a block that does not fit.
    #[error(transparent)]
    Assembly(#[from] crate::assembly::AssemblyError),
    /// The server stopped before the job ended.
    #[error("the server stopped before the job ended")]
    ServerGone,
    /// A client answered with a protocol the server does not speak.
    #[error("client {name:?} speaks protocol {got}, this server {want}")]
    Protocol { name: String, got: u32, want: u32 },
}

impl Job {
    /// Checks the job and builds its policy.
    pub fn policy(&self) -> Result<Policy, JobError> {
        let (frames, w, h) = (self.frames, self.width, self.height);
        if frames == 0 || w == 0 || h == 0 {
            return Err(JobError::Empty {
                frames,
                width: w,
                height: h,
            });
        }
        let needs_bars = matches!(
            self.strategy,
            StrategyConfig::Static { .. } | StrategyConfig::Scanbar
        );
        if needs_bars && !bars_cover(&self.bars, h) {
            return Err(JobError::BadBars(self.bars.len(), h));
        }
        Ok(match &self.strategy {
            StrategyConfig::Static {
                costs,
                clients,
                line_first,
                balance,
                ..
            } => {
                let nb = self.bars.len();
                if costs.len() != frames as usize || costs.iter().any(|c| c.len() != nb) {
                    let len = costs.first().map_or(0, |c| c.len());
                    return Err(JobError::BadCosts {
                        got: costs.len(),
                        len,
                        frames,
                        bars: nb,
                    });
                }
                let ledger = Ledger::new(bar_pieces(frames, w, &self.bars), frames);
                let pool = StaticPool::new(costs, *clients as usize, *line_first, *balance);
                Policy::Static(Core::new(ledger, pool))
            }
            StrategyConfig::Scanbar => {
                let ledger = Ledger::new(bar_pieces(frames, w, &self.bars), frames);
                Policy::Scanbar(Core::new(ledger, ScanbarPool::new(self.bars.len() as u32)))
            }
            StrategyConfig::Window { windows, order }
            | StrategyConfig::Animation { windows, order } => {
                if *windows == 0 {
                    return Err(JobError::NoWindows);
                }
                let barrier = matches!(self.strategy, StrategyConfig::Window { .. });
                let ledger = Ledger::new(window_pieces(frames, w, h, *windows), frames);
                let pool = WindowPool::new(&ledger, *order, barrier);
                Policy::Window(Core::new(ledger, pool))
            }
        })
    }
}
