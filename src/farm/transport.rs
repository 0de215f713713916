//! Across hosts (DESIGN.md section 5, issue 7): the transport settings a
//! server and its workers share, and the listening server, which takes
//! remote `render worker` processes besides (or instead of) its local
//! clients. It says where it listens, waits for `wait_workers` (or
//! `wait_timeout`), reports every worker that joins or leaves, and says so
//! when the last one leaves mid-render. rpiece's counterpart is starting
//! one rpiece per host by hand.

use super::{FarmError, FarmRenderer, JobSetup};
use radfarm_actors::remote::{
    serve, ActorName, Directory, NodeId, Notice, Secret, ServeConfig, TransportConfig,
};
use radfarm_actors::server::StartNow;
use radfarm_actors::{Blob, ClientConfig, Job, JobOutput, LocalJob, ServerConfig};
use std::net::SocketAddr;
use std::sync::Arc;
use std::time::Duration;

/// Frames queued per connection before senders wait, on both sides.
pub const TRANSPORT_QUEUE: usize = 4096;

/// The transport of node `node` hosting `actors`: the farm's queue depth,
/// and heartbeats six times per `heartbeat_timeout` (at least every 50 ms).
pub fn transport_config(
    node: NodeId,
    secret: Option<Secret>,
    actors: Directory,
    heartbeat_timeout: Duration,
) -> TransportConfig {
    let mut t = TransportConfig::new(node, secret, actors);
    t.queue = TRANSPORT_QUEUE;
    t.heartbeat_timeout = heartbeat_timeout;
    t.heartbeat_interval = (heartbeat_timeout / 6).max(Duration::from_millis(50));
    t
}

/// How a server listens for workers (`--listen` and its options).
pub struct ListenConfig {
    /// The address to listen on (port 0: any free port).
    pub addr: SocketAddr,
    /// Start when this many workers (beyond the local clients) have joined.
    pub wait_workers: u32,
    /// Start after this long with whoever has joined.
    pub wait_timeout: Option<Duration>,
    /// The farm's shared secret.
    pub secret: Option<Secret>,
    /// Listen beyond loopback without a secret.
    pub insecure: bool,
    /// Silence after which a worker is lost.
    pub heartbeat_timeout: Duration,
    /// What every worker receives.
    pub setup: JobSetup,
    /// Called with every notice of the transport (joins, losses).
    pub notice: Arc<dyn Fn(Notice) + Send + Sync>,
    /// Called with the address bound, once listening.
    pub listening: Arc<dyn Fn(SocketAddr) + Send + Sync>,
}

/// Runs `job` with `local` clients of this process and every worker that
/// joins on `cfg.addr`.
pub fn run_listening(
    cfg: &ListenConfig,
    job: &Job,
    server: ServerConfig,
    local: Vec<Arc<FarmRenderer>>,
    client: &ClientConfig,
) -> Result<JobOutput, FarmError> {
    let node = NodeId::new(format!("server-{}", std::process::id()));
    let actors = Directory::of([ActorName::Server, ActorName::Relay]);
    let transport = transport_config(node, cfg.secret.clone(), actors, cfg.heartbeat_timeout);
    let rt = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(1)
        .thread_name("radfarm-transport")
        .enable_all()
        .build()
        .map_err(FarmError::Runtime)?;
    let listen = cfg.addr;
    let serve_cfg = ServeConfig {
        transport,
        listen,
        insecure: cfg.insecure,
        setup: Blob(cfg.setup.to_bytes()),
        local_clients: local.len() as u32,
        notice: cfg.notice.clone(),
    };
    let (wait, listening) = (cfg.wait_timeout, cfg.listening.clone());
    let handle = rt.handle().clone();
    let out = actix::System::new().block_on(async move {
        let started = LocalJob::start(job, server, local, client)?;
        let (srv, relay) = (started.handle.server.clone(), started.handle.relay.clone());
        let serving = serve(&handle, serve_cfg, srv.clone(), relay)
            .await
            .map_err(|source| FarmError::Listen {
                addr: listen,
                source,
            })?;
        listening(serving.addr);
        if let Some(wait) = wait {
            actix::spawn(async move {
                tokio::time::sleep(wait).await;
                srv.do_send(StartNow);
            });
        }
        let out = started.finish().await.map_err(FarmError::from);
        drop(serving);
        out
    });
    // Not dropped inside the actix system, which is an async context.
    rt.shutdown_background();
    out
}
