//! `render worker --connect HOST:PORT`: one render client on this host for
//! a server started with `--listen` (issue 7). It dials, proves the shared
//! secret, receives the job's setup (scene bundle and options), unpacks the
//! bundle into its cache, builds its own BVH and renders pieces until the
//! server shuts it down. rpiece's counterpart is one `rpiece` process per
//! host; here the server hands out the pieces.

use super::error::RenderError;
use super::farm_args::{secs, socket_addr};
use crate::farm::{transport_config, FarmError, JobSetup};
use clap::Parser;
use radfarm_actors::remote::{run_worker, Directory, NodeId, Secret, WorkerConfig};
use radfarm_actors::ClientConfig;
use std::path::{Path, PathBuf};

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
    #[command(flatten)]
    pub hooks: TestHooks,
}

/// Switches for tests only (`--features test-hooks`, which `cargo test`
/// turns on): not in a release build.
#[cfg(feature = "test-hooks")]
#[derive(Debug, clap::Args)]
pub struct TestHooks {
    /// Milliseconds added to every piece, so tests can act mid-render.
    #[arg(long, default_value_t = 0, value_name = "MS", hide = true)]
    pub slow_pieces: u64,
}

/// Switches for tests only: none in this build.
#[cfg(not(feature = "test-hooks"))]
#[derive(Debug, clap::Args)]
pub struct TestHooks {}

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

fn work(args: &WorkerArgs) -> Result<(), RenderError> {
    socket_addr("--connect", &args.connect)?;
    let secret = Secret::from_env_or_file(args.token_file.as_deref())?;
    let name = args
        .name
        .clone()
        .unwrap_or_else(|| format!("{}-{}", host_name(), std::process::id()));
    let heartbeat = secs(args.heartbeat_timeout, "--heartbeat-timeout")?;
    let transport = transport_config(
        NodeId::new(name.clone()),
        secret,
        Directory::worker(),
        heartbeat,
    );
    let cores = std::thread::available_parallelism().map_or(1, |n| n.get() as u32);
    let client = ClientConfig {
        name,
        threads: args.threads.unwrap_or(cores).max(1),
        ..ClientConfig::default()
    };
    let cache = match &args.cache {
        Some(c) => c.clone(),
        None => std::env::temp_dir().join("radfarm-cache"),
    };
    std::fs::create_dir_all(&cache).map_err(|source| RenderError::CacheDir {
        path: cache.clone(),
        source,
    })?;
    let cfg = WorkerConfig::new(transport, client);
    let notice = |s: &str| eprintln!("render worker: {s}");
    run_worker(&args.connect, cfg, renderer_maker(args, &cache), notice)?;
    Ok(())
}

/// What turns a server's setup into this worker's renderer.
#[cfg(not(feature = "test-hooks"))]
fn renderer_maker<'a>(
    _args: &WorkerArgs,
    cache: &'a Path,
) -> impl FnMut(&[u8]) -> Result<std::sync::Arc<crate::farm::FarmRenderer>, FarmError> + 'a {
    move |bytes: &[u8]| setup_renderer(bytes, cache)
}

/// What turns a server's setup into this worker's renderer, its pieces
/// held `--slow-pieces` longer.
#[cfg(feature = "test-hooks")]
fn renderer_maker<'a>(
    args: &WorkerArgs,
    cache: &'a Path,
) -> impl FnMut(&[u8]) -> Result<std::sync::Arc<crate::farm::Slowed>, FarmError> + 'a {
    let delay = std::time::Duration::from_millis(args.hooks.slow_pieces);
    move |bytes: &[u8]| {
        let inner = setup_renderer(bytes, cache)?;
        Ok(std::sync::Arc::new(crate::farm::Slowed { inner, delay }))
    }
}

/// The renderer of the setup a server sent, its bundle unpacked in `cache`.
fn setup_renderer(
    bytes: &[u8],
    cache: &Path,
) -> Result<std::sync::Arc<crate::farm::FarmRenderer>, FarmError> {
    JobSetup::from_bytes(bytes)?.renderer(cache)
}
