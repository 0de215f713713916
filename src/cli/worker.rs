//! `render worker --connect HOST:PORT`: one render client on this host for
//! a server started with `--listen` (issue 7). It dials, proves the shared
//! secret, receives the job's setup (scene bundle and options), unpacks the
//! bundle into its cache, builds its own BVH and renders pieces until the
//! server shuts it down. rpiece's counterpart is one `rpiece` process per
//! host; here the server hands out the pieces.

use super::setup::JobSetup;
use crate::farm::FarmRenderer;
use clap::Parser;
use radfarm_actors::remote::{
    run_worker, Directory, NodeId, Secret, TransportConfig, WorkerConfig,
};
use radfarm_actors::{
    BarSpan, ClientConfig, CostMeasure, Piece, PieceError, PieceIo, PieceOutput, PieceRenderer,
    SharedLine,
};
use std::path::PathBuf;
use std::sync::Arc;
use std::time::Duration;

/// `render worker`: renders pieces for a server started with `--listen`.
#[derive(Debug, Parser)]
#[command(name = "render worker", version)]
pub struct WorkerArgs {
    /// The server's address (`--listen` there).
    #[arg(long, value_name = "HOST:PORT")]
    pub connect: String,
    /// Worker threads (default: every core).
    #[arg(long, value_name = "N")]
    pub threads: Option<u32>,
    /// Where scene bundles are unpacked, one directory per bundle hash.
    #[arg(long, value_name = "DIR")]
    pub cache: Option<PathBuf>,
    /// File holding the farm's shared secret (else `RADFARM_TOKEN`).
    #[arg(long, value_name = "FILE")]
    pub token_file: Option<PathBuf>,
    /// This worker's name (node id); a worker dialing again under the same
    /// name replaces its old connection. Default: host name and process id.
    #[arg(long, value_name = "NAME")]
    pub name: Option<String>,
    /// Seconds of silence after which the server is taken as gone.
    #[arg(long, default_value_t = 3.0, value_name = "SECS", hide = true)]
    pub heartbeat_timeout: f64,
    /// Milliseconds added to every piece, so tests can act mid-render.
    #[arg(long, default_value_t = 0, value_name = "MS", hide = true)]
    pub slow_pieces: u64,
}

/// A renderer whose pieces take `delay` longer (`--slow-pieces`).
struct Slowed {
    inner: Arc<FarmRenderer>,
    delay: Duration,
}

impl PieceRenderer for Slowed {
    type Ambient = <FarmRenderer as PieceRenderer>::Ambient;

    fn render(
        &self,
        piece: &Piece,
        io: &mut dyn PieceIo<Self::Ambient>,
    ) -> Result<PieceOutput, PieceError> {
        std::thread::sleep(self.delay);
        self.inner.render(piece, io)
    }

    fn reconcile(
        &self,
        piece: &Piece,
        line: &SharedLine,
        output: PieceOutput,
        io: &mut dyn PieceIo<Self::Ambient>,
    ) -> Result<PieceOutput, PieceError> {
        self.inner.reconcile(piece, line, output, io)
    }

    fn estimate_cost(&self, frame: u32, bars: &[BarSpan], k: u32, by: CostMeasure) -> Vec<f64> {
        self.inner.estimate_cost(frame, bars, k, by)
    }

    fn add_ambient(&self, records: &[Self::Ambient]) {
        self.inner.add_ambient(records)
    }
}

fn host_name() -> String {
    std::fs::read_to_string("/proc/sys/kernel/hostname")
        .map(|s| s.trim().to_string())
        .ok()
        .filter(|s| !s.is_empty())
        .unwrap_or_else(|| "worker".into())
}

/// Runs `render worker` with `argv` (`argv[0]` is `worker`); the exit status.
pub fn run(argv: &[String]) -> i32 {
    let args = match WorkerArgs::try_parse_from(argv) {
        Ok(a) => a,
        Err(e) => {
            let _ = e.print();
            return if e.use_stderr() { 2 } else { 0 };
        }
    };
    match work(&args) {
        Ok(()) => 0,
        Err(e) => {
            eprintln!("render worker: {e}");
            1
        }
    }
}

fn work(args: &WorkerArgs) -> Result<(), String> {
    use std::net::ToSocketAddrs;
    let bad = |why: String| format!("bad --connect address \"{}\": {why}", args.connect);
    let resolved = args
        .connect
        .to_socket_addrs()
        .map_err(|e| bad(e.to_string()))?;
    if resolved.count() == 0 {
        return Err(bad("it resolves to no address".into()));
    }
    let secret = Secret::from_env_or_file(args.token_file.as_deref()).map_err(|e| e.to_string())?;
    let name = args
        .name
        .clone()
        .unwrap_or_else(|| format!("{}-{}", host_name(), std::process::id()));
    let mut transport =
        TransportConfig::new(NodeId::new(name.clone()), secret, Directory::worker());
    transport.queue = 4096;
    transport.heartbeat_timeout = secs(args.heartbeat_timeout, "--heartbeat-timeout")?;
    transport.heartbeat_interval = (transport.heartbeat_timeout / 6).max(Duration::from_millis(50));
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get() as u32);
    let client = ClientConfig {
        name: name.clone(),
        threads: args.threads.unwrap_or(cores).max(1),
        ..ClientConfig::default()
    };
    let cache = match &args.cache {
        Some(c) => c.clone(),
        None => std::env::temp_dir().join("radfarm-cache"),
    };
    std::fs::create_dir_all(&cache)
        .map_err(|e| format!("cannot create the cache \"{}\": {e}", cache.display()))?;
    let cfg = WorkerConfig::new(transport, client);
    let delay = Duration::from_millis(args.slow_pieces);
    let make = |bytes: &[u8]| {
        let inner = JobSetup::from_bytes(bytes)?.renderer(&cache)?;
        Ok(Arc::new(Slowed { inner, delay }))
    };
    let notice = |s: &str| eprintln!("render worker: {s}");
    run_worker(&args.connect, cfg, make, notice)
        .map(|_| ())
        .map_err(|e| e.to_string())
}

/// A duration of `v` seconds, refused if not positive and finite.
pub fn secs(v: f64, what: &str) -> Result<Duration, String> {
    if v.is_finite() && v > 0.0 {
        Ok(Duration::from_secs_f64(v))
    } else {
        Err(format!("{what} {v} must be a positive number of seconds"))
    }
}
