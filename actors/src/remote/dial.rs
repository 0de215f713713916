//! A worker: dials the server, fetches the job's setup, builds its renderer
//! from it, and runs one [`Client`] (the same actor as in one process)
//! through the connection until the server shuts it down.
//!
//! No Radiance counterpart (rpiece processes are started by hand on each
//! host). Only workers dial (the star). A connection that fails or drops
//! before the job's end is dialed again with a bounded, jittered
//! exponential backoff; each new connection joins as a new client (the
//! server has lost the old one and put its pieces back). Refusals that
//! another try cannot fix (wrong secret, version mismatch, refused
//! admission) end the worker at once with the server's reason.

use std::sync::Arc;
use std::time::Duration;

use actix::prelude::*;
use parking_lot::Mutex;
use tokio::sync::{mpsc, oneshot};

use super::address::Link;
use super::connection::Event;
use super::frame::{ActorName, Mail};
use super::{connect, TransportConfig, TransportError};
use crate::client::{Client, ClientConfig, Kill};
use crate::link::{ClientExit, ServerLink};
use crate::messages::{Blob, ToClient};
use crate::renderer::PieceRenderer;

/// A worker's settings.
#[derive(Clone, Debug)]
pub struct WorkerConfig {
    /// The transport (its directory is replaced by a worker's).
    pub transport: TransportConfig,
    /// The client's threads and the like.
    pub client: ClientConfig,
    /// Failed dials in a row before giving up.
    pub retries: u32,
    /// First backoff; it doubles on each failure up to `max_backoff`, and
    /// each wait is drawn between half of it and all of it.
    pub backoff: Duration,
    /// Longest backoff.
    pub max_backoff: Duration,
    /// How long fetching the setup may take.
    pub setup_timeout: Duration,
}

impl WorkerConfig {
    /// Defaults: 8 retries, backoff from 100 ms up to 2 s (at most about
    /// 10 s of retrying), 60 s for the setup.
    pub fn new(transport: TransportConfig, client: ClientConfig) -> WorkerConfig {
        WorkerConfig {
            transport,
            client,
            retries: 8,
            backoff: Duration::from_millis(100),
            max_backoff: Duration::from_secs(2),
            setup_timeout: Duration::from_secs(60),
        }
    }
}

/// Why a worker stopped without finishing its job.
#[derive(Debug, thiserror::Error)]
pub enum WorkerError {
    /// The server refused this worker; trying again would not help.
    #[error("{0}")]
    Refused(String),
    /// The server could not be reached, after every retry.
    #[error("cannot reach the server at {addr} after {tries} tries: {last}")]
    Unreachable {
        /// The address dialed.
        addr: String,
        /// Tries made.
        tries: u32,
        /// The last failure.
        last: String,
    },
    /// The setup could not be turned into a renderer.
    #[error("cannot set up the job: {0}")]
    Setup(String),
}

/// What a worker did.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct WorkerReport {
    /// Connections made.
    pub connections: u32,
}

/// Whether another dial could fix `e`.
fn permanent(e: &TransportError) -> bool {
    matches!(
        e,
        TransportError::WrongSecret
            | TransportError::VersionMismatch { .. }
            | TransportError::Refused(_)
            | TransportError::Admission(_)
    )
}

/// The `n`-th backoff (n from 0), jittered.
fn backoff(cfg: &WorkerConfig, n: u32) -> Duration {
    let full = cfg
        .backoff
        .saturating_mul(1 << n.min(16))
        .min(cfg.max_backoff);
    full.mul_f64(0.5 + 0.5 * rand::random::<f64>())
}

/// Runs a worker for the server at `addr` until the job ends. Must not be
/// called inside an async runtime: it makes its own (one for the transport,
/// one actix system for the client). `make_renderer` turns the setup's
/// bytes into a renderer; it runs once per distinct setup.
pub fn run_worker<R, F, E>(
    addr: &str,
    cfg: WorkerConfig,
    mut make_renderer: F,
    notice: impl Fn(&str),
) -> Result<WorkerReport, WorkerError>
where
    R: PieceRenderer,
    F: FnMut(&[u8]) -> Result<Arc<R>, E>,
    E: std::fmt::Display,
{
    let rt = tokio::runtime::Builder::new_multi_thread()
        .worker_threads(1)
        .thread_name("radfarm-transport")
        .enable_all()
        .build()
        .map_err(|e| WorkerError::Setup(format!("cannot start the transport: {e}")))?;
    let mut transport = cfg.transport.clone();
    transport.actors = super::Directory::worker();
    let mut report = WorkerReport::default();
    let mut built: Option<(Blob, Arc<R>)> = None;
    let mut failures = 0u32;
    let system = actix::System::new();
    loop {
        let t = transport.clone();
        let a = addr.to_string();
        let dialed = rt.block_on(async move { connect::<Mail>(a.as_str(), &t).await });
        let (peer, events) = match dialed {
            Ok(d) => d,
            Err(e) if permanent(&e) => return Err(WorkerError::Refused(e.to_string())),
            Err(e) => {
                failures += 1;
                if failures > cfg.retries {
                    return Err(WorkerError::Unreachable {
                        addr: addr.into(),
                        tries: failures,
                        last: e.to_string(),
                    });
                }
                let wait = backoff(&cfg, failures - 1);
                notice(&format!("cannot reach {addr} ({e}); again in {wait:.1?}"));
                std::thread::sleep(wait);
                continue;
            }
        };
        report.connections += 1;
        failures = 0;
        notice(&format!("connected to {addr}"));
        let link = Link::new(peer);
        let client: Slot = Arc::new(Mutex::new(None));
        let (down_tx, down_rx) = oneshot::channel();
        rt.spawn(route(link.clone(), events, client.clone(), down_tx));
        let session = Session {
            link,
            client,
            down: down_rx,
            cfg: &cfg,
        };
        match system.block_on(session.run(&mut built, &mut make_renderer))? {
            End::Done => {
                notice("the job is done");
                return Ok(report);
            }
            End::Lost(why) => notice(&format!("connection lost ({why}); dialing again")),
        }
    }
}

type Slot = Arc<Mutex<Option<Recipient<ToClient>>>>;

enum End {
    Done,
    Lost(String),
}

struct Session<'a> {
    link: Link,
    client: Slot,
    down: oneshot::Receiver<String>,
    cfg: &'a WorkerConfig,
}

impl Session<'_> {
    async fn run<R, F, E>(
        mut self,
        built: &mut Option<(Blob, Arc<R>)>,
        make_renderer: &mut F,
    ) -> Result<End, WorkerError>
    where
        R: PieceRenderer,
        F: FnMut(&[u8]) -> Result<Arc<R>, E>,
        E: std::fmt::Display,
    {
        let timeout = self.cfg.setup_timeout;
        let setup = tokio::select! {
            s = self.link.ask::<Blob>(ActorName::Node, Mail::Setup, timeout) => s,
            why = &mut self.down => return Ok(End::Lost(why.unwrap_or_default())),
        };
        let setup =
            setup.map_err(|e| WorkerError::Setup(format!("no setup from the server: {e}")))?;
        let renderer = match built {
            Some((b, r)) if *b == setup => r.clone(),
            _ => {
                let r = make_renderer(&setup.0).map_err(|e| WorkerError::Setup(e.to_string()))?;
                *built = Some((setup, r.clone()));
                r
            }
        };
        let (exit_tx, mut exit_rx) = oneshot::channel();
        let link = ServerLink::remote(self.link.clone());
        let addr = Client::with_link(renderer, self.cfg.client.clone(), link)
            .on_exit(exit_tx)
            .start();
        *self.client.lock() = Some(addr.clone().recipient());
        tokio::select! {
            how = &mut exit_rx => match how.unwrap_or(ClientExit::Stopped) {
                ClientExit::Shutdown => {
                    // Let `Bye` out before closing.
                    self.link.peer().close().await;
                    let _ = self.down.await;
                    Ok(End::Done)
                }
                ClientExit::NotAdmitted(why) => Err(WorkerError::Refused(format!(
                    "the server did not admit this worker: {why}"
                ))),
                ClientExit::Stopped => Ok(End::Lost("the client stopped".into())),
            },
            why = &mut self.down => {
                addr.do_send(Kill);
                // A server that has finished closes as soon as it has our
                // `Bye`, so the close can be seen here first, while the
                // client already holds the server's `Shutdown` (it comes
                // before `Kill` in its mailbox): then the job is done, not
                // lost.
                match exit_rx.await {
                    Ok(ClientExit::Shutdown) => Ok(End::Done),
                    _ => Ok(End::Lost(why.unwrap_or_default())),
                }
            }
        }
    }
}

/// A worker's router: replies to its asks, and the server's mail to its
/// client. Anything else closes the connection.
async fn route(
    link: Link,
    mut events: mpsc::Receiver<Event<Mail>>,
    client: Slot,
    down: oneshot::Sender<String>,
) {
    let why = loop {
        match events.recv().await {
            Some(Event::Message { envelope, .. }) => match envelope.body {
                Mail::Reply { id, body } => {
                    link.resolve(id, body);
                }
                Mail::Client(m) => match client.lock().as_ref() {
                    Some(c) => c.do_send(m),
                    None => tracing::warn!("mail for the client before it started: dropped"),
                },
                _ => {
                    tracing::error!("the server sent a message a worker does not take");
                    link.peer().close().await;
                }
            },
            Some(Event::Down { error, .. }) => break error.to_string(),
            Some(_) => {}
            None => break "the connection's events ended".to_string(),
        }
    };
    link.fail_pending();
    let _ = down.send(why);
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::remote::{Directory, NodeId};

    #[test]
    fn backoff_doubles_to_its_cap_and_is_jittered_below_it() {
        let t = TransportConfig::new(NodeId::new("w"), None, Directory::worker());
        let cfg = WorkerConfig::new(t, ClientConfig::default());
        for n in 0..40 {
            let full = (cfg.backoff * 2u32.pow(n.min(16))).min(cfg.max_backoff);
            let b = backoff(&cfg, n);
            assert!(
                b >= full / 2 && b <= full,
                "try {n}: {b:?} not in [{:?}, {full:?}]",
                full / 2
            );
        }
        let draws: std::collections::HashSet<_> = (0..20).map(|_| backoff(&cfg, 5)).collect();
        assert!(draws.len() > 1, "no jitter");
    }
}
