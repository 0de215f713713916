//! `render --strategy ... --listen ADDR`: the job's server takes remote
//! `render worker` processes besides (or instead of) its local clients
//! (issue 7). It prints the bound address, waits for `--wait-workers`
//! (or `--wait-timeout`), reports every worker that joins or leaves on
//! standard error, and says so when the last one leaves mid-render.
//! rpiece's counterpart is starting one rpiece per host by hand.

use radfarm_actors::remote::{
    serve, ActorName, Directory, NodeId, Notice, Secret, ServeConfig, TransportConfig,
};
use radfarm_actors::server::StartNow;
use radfarm_actors::{Blob, ClientConfig, Job, JobOutput, LocalJob, ServerConfig};
use std::net::{SocketAddr, ToSocketAddrs};
use std::path::PathBuf;
use std::sync::Arc;

use crate::farm::FarmRenderer;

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

/// The socket address `text` names (the first one a host name resolves to).
fn socket_addr(text: &str) -> Result<SocketAddr, String> {
    let bad = |why: String| format!("bad --listen address \"{text}\": {why}");
    text.to_socket_addrs()
        .map_err(|e| bad(e.to_string()))?
        .next()
        .ok_or_else(|| bad("it resolves to no address".into()))
}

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

/// Runs `job` with `local` clients of this process and every worker that
/// joins on `--listen`; `setup` is what workers receive.
pub fn run_listening(
    args: &ListenArgs,
    job: &Job,
    server: ServerConfig,
    local: Vec<Arc<FarmRenderer>>,
    client: &ClientConfig,
    setup: Vec<u8>,
) -> Result<JobOutput, String> {
    let listen = socket_addr(args.listen.as_deref().unwrap_or_default())?;
    let secret = Secret::from_env_or_file(args.token_file.as_deref()).map_err(|e| e.to_string())?;
    let node = NodeId::new(format!("server-{}", std::process::id()));
    let actors = Directory::of([ActorName::Server, ActorName::Relay]);
    let mut transport = TransportConfig::new(node, secret, actors);
    transport.queue = 4096;
    transport.heartbeat_timeout =
        super::worker::secs(args.heartbeat_timeout, "--heartbeat-timeout")?;
    transport.heartbeat_interval =
        (transport.heartbeat_timeout / 6).max(std::time::Duration::from_millis(50));
    let wait = args
        .wait_timeout
        .map(|s| super::worker::secs(s, "--wait-timeout"))
        .transpose()?;
    let rt = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(1)
        .thread_name("radfarm-transport")
        .enable_all()
        .build()
        .map_err(|e| format!("cannot start the transport: {e}"))?;
    let cfg = ServeConfig {
        transport,
        listen,
        insecure: args.insecure,
        setup: Blob(setup),
        local_clients: local.len() as u32,
        notice: Arc::new(say),
    };
    let handle = rt.handle().clone();
    let out = actix::System::new().block_on(async move {
        let started = LocalJob::start(job, server, local, client).map_err(|e| e.to_string())?;
        let (srv, relay) = (started.handle.server.clone(), started.handle.relay.clone());
        let serving = serve(&handle, cfg, srv.clone(), relay)
            .await
            .map_err(|e| format!("cannot listen on {listen}: {e}"))?;
        eprintln!("render: listening on {}", serving.addr);
        if let Some(wait) = wait {
            actix::spawn(async move {
                tokio::time::sleep(wait).await;
                srv.do_send(StartNow);
            });
        }
        let out = started.finish().await.map_err(|e| e.to_string());
        drop(serving);
        out
    });
    // Not dropped inside the actix system, which is an async context.
    rt.shutdown_background();
    out
}
