//! The options of `render --strategy ...` (clap) and their mapping to the
//! plain [`FarmConfig`] and [`ListenConfig`] the farm runs on (rpiece's and
//! ranimate's options, which Radiance spreads over several programs).

use super::error::RenderError;
use super::words::Switch;
use crate::farm::{self, FarmConfig, JobSetup, ListenConfig, WINDOW_ORDER_SEED};
use radfarm_actors::remote::{Notice, Secret};
use radfarm_actors::{CostMeasure, WindowOrder};
use std::net::{SocketAddr, ToSocketAddrs};
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Duration;

/// The partitioning strategy (`--strategy`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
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

/// The order windows are served in (`--order`).
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Order {
    Backward,
    Forward,
    Random,
}

impl Order {
    /// The actors' window order (`random` always with the same seed).
    pub fn window_order(self) -> WindowOrder {
        match self {
            Order::Backward => WindowOrder::Backward,
            Order::Forward => WindowOrder::Forward,
            Order::Random => WindowOrder::Random(WINDOW_ORDER_SEED),
        }
    }
}

/// What `--estimate-by` counts.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum EstimateBy {
    Rays,
    Intersections,
}

/// Options of the distributed render.
#[derive(Debug, clap::Args)]
pub struct FarmArgs {
    /// Render through the actor system with this partitioning strategy
    /// (without it: one sequential render on this thread).
    #[arg(long, value_enum)]
    pub strategy: Option<Strategy>,
    /// Windows per frame for `window` and `animation`.
    #[arg(long, default_value_t = 256, value_name = "N")]
    pub windows: u32,
    /// Order windows are served in.
    #[arg(long, value_enum, default_value = "backward")]
    pub order: Order,
    /// Local clients, each with its own threads (and ambient replica).
    #[arg(long, default_value_t = 1, value_name = "K")]
    pub clients: u32,
    /// Worker threads per client (default: every core shared among the clients).
    #[arg(long = "client-threads", value_name = "N")]
    pub client_threads: Option<u32>,
    /// Random primary rays per scanbar for the `static` cost estimate (5 or 20).
    #[arg(long, default_value_t = 5, value_name = "N")]
    pub estimate_rays: u32,
    /// What the `static` estimate counts.
    #[arg(long, value_enum, default_value = "rays")]
    pub estimate_by: EstimateBy,
    /// `static` load balancing: an idle client takes half the busiest one's bars.
    #[arg(long, value_enum, default_value = "on", value_name = "on|off")]
    pub balance: Switch,
    /// Share ambient values between clients (each client has its own cache).
    #[arg(long, value_enum, default_value = "on", value_name = "on|off")]
    pub ambient_share: Switch,
    /// Ambient records per batch a client sends out, during pieces as well
    /// as at their end (0: only at the end of each piece, in batches of 64).
    #[arg(long, default_value_t = 16, value_name = "N")]
    pub ambient_batch: usize,
    #[command(flatten)]
    pub listen: ListenArgs,
}

/// Options of the listening server.
#[derive(Debug, Default, clap::Args)]
pub struct ListenArgs {
    /// Take remote `render worker --connect` processes on this address
    /// (HOST:PORT; port 0 picks a free one). The bound address is printed
    /// on standard error as `render: listening on ADDR`.
    #[arg(long, value_name = "ADDR")]
    pub listen: Option<String>,
    /// With --listen: start when this many workers (beyond the local
    /// --clients) have joined.
    #[arg(long, default_value_t = 0, value_name = "K")]
    pub wait_workers: u32,
    /// With --listen: start after this many seconds with whoever has joined.
    #[arg(long, value_name = "SECS")]
    pub wait_timeout: Option<f64>,
    /// File holding the farm's shared secret (else `RADFARM_TOKEN`).
    #[arg(long, value_name = "FILE")]
    pub token_file: Option<PathBuf>,
    /// Allow --listen beyond loopback without a shared secret.
    #[arg(long)]
    pub insecure: bool,
    /// Seconds of silence after which a worker is lost (tests use less).
    #[arg(long, default_value_t = 3.0, value_name = "SECS", hide = true)]
    pub heartbeat_timeout: f64,
}

impl FarmArgs {
    /// The farm's configuration; `setup` (what workers receive) is needed
    /// with `--listen` and ignored without.
    pub fn config(&self, setup: Option<JobSetup>) -> Result<FarmConfig, RenderError> {
        let strategy = match self.strategy.unwrap_or(Strategy::Scanbar) {
            Strategy::Static => farm::Strategy::Static,
            Strategy::Scanbar => farm::Strategy::Scanbar,
            Strategy::Window => farm::Strategy::Window,
            Strategy::Animation => farm::Strategy::Animation,
        };
        let listen = match (&self.listen.listen, setup) {
            (Some(addr), Some(setup)) => Some(self.listen.config(addr, setup)?),
            _ => None,
        };
        Ok(FarmConfig {
            strategy,
            windows: self.windows,
            order: self.order.window_order(),
            clients: self.clients,
            client_threads: self.client_threads,
            estimate_rays: self.estimate_rays,
            estimate_by: match self.estimate_by {
                EstimateBy::Rays => CostMeasure::Rays,
                EstimateBy::Intersections => CostMeasure::Intersections,
            },
            balance: self.balance.on(),
            listen,
        })
    }
}

impl ListenArgs {
    /// The listening server's configuration for `--listen addr`; reads the
    /// shared secret (`--token-file` or `RADFARM_TOKEN`).
    fn config(&self, addr: &str, setup: JobSetup) -> Result<ListenConfig, RenderError> {
        let addr = socket_addr("--listen", addr)?;
        let secret = Secret::from_env_or_file(self.token_file.as_deref())?;
        let heartbeat_timeout = secs(self.heartbeat_timeout, "--heartbeat-timeout")?;
        let wait_timeout = self
            .wait_timeout
            .map(|s| secs(s, "--wait-timeout"))
            .transpose()?;
        Ok(ListenConfig {
            addr,
            wait_workers: self.wait_workers,
            wait_timeout,
            secret,
            insecure: self.insecure,
            heartbeat_timeout,
            setup,
            notice: Arc::new(say),
            listening: Arc::new(|addr| eprintln!("render: listening on {addr}")),
        })
    }
}

/// The socket address `text` names (the first one a host name resolves
/// to), given to `option`.
pub fn socket_addr(option: &'static str, text: &str) -> Result<SocketAddr, RenderError> {
    text.to_socket_addrs()
        .map_err(|source| RenderError::BadAddress {
            option,
            text: text.to_string(),
            source,
        })?
        .next()
        .ok_or_else(|| RenderError::NoAddress {
            option,
            text: text.to_string(),
        })
}

/// A duration of `v` seconds, refused if not positive and finite.
pub fn secs(v: f64, option: &'static str) -> Result<Duration, RenderError> {
    if v.is_finite() && v > 0.0 {
        Ok(Duration::from_secs_f64(v))
    } else {
        Err(RenderError::NotSeconds { option, value: v })
    }
}

/// Reports a notice of the listening server on standard error.
fn say(n: Notice) {
    let line = match n {
        Notice::Connected {
            node,
            conn,
            accepted,
        } => format!(
            "worker {} connected (connection {}, {accepted} accepted so far)",
            node.id, conn.0
        ),
        Notice::Joined { node, client } => {
            format!("worker {} joined as client {}", node.id, client.0)
        }
        Notice::Finished { node, client } => {
            format!("worker {} (client {}) finished", node.id, client.0)
        }
        Notice::Left { node, client, why } => match client {
            Some(c) => format!(
                "worker {} (client {}) left: {why}; its pieces go back to the pool",
                node.id, c.0
            ),
            None => format!("worker {} left before joining: {why}", node.id),
        },
        Notice::Refused { addr, why } => format!("refused a connection from {addr}: {why}"),
        Notice::NoWorkers => "every worker has left; waiting for another to join".into(),
    };
    eprintln!("render: {line}");
}
