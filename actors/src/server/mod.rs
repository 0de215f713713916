//! The server actor: takes the job, admits clients, runs the strategy's
//! policy as its supervisor, assembles the frames, forwards ambient batches
//! (encoded once, sent to every other client) and collects statistics. This
//! is the paper's PVM master task (section 4); rpict.c's own main loop is the
//! one-process equivalent.
//!
//! A client that sends nothing for `heartbeat_timeout` is lost: its pieces go
//! back to the pool and whatever it sends later is discarded. When every
//! piece is in, the server drains the ambient stores, shuts the clients down,
//! collects their statistics and resolves the job.

use std::collections::{BTreeMap, BTreeSet};
use std::time::Duration;

use actix::prelude::*;
use tokio::sync::oneshot;
use tokio::time::Instant;

use crate::assembly::{Assembly, FrameImage};
use crate::job::{Job, JobError};
use crate::messages::{AmbientBatch, ClientId, Hello, ToClient, ToRelay, ToServer};
use crate::policy::{Command, Event, Policy};
use crate::relay::Relay;
use crate::remote::{Address, Mail};
use crate::stats::JobStats;

mod inbox;

impl Message for ToServer {
    type Result = ();
}

impl Message for ToClient {
    type Result = ();
}

/// Asks the server to admit a client (not a wire message: it carries the
/// client's address). The client learns its id from `ToClient::Welcome`.
pub struct Admit {
    /// What the client says about itself.
    pub hello: Hello,
    /// Pieces it takes at once (workers plus prefetch).
    pub slots: u32,
    /// Where the server sends its messages (in this process or remote).
    pub to: Address<ToClient>,
}

impl Message for Admit {
    type Result = Result<ClientId, JobError>;
}

/// Loses a client at once (its connection went down): its pieces go back
/// to the pool. Not a wire message.
pub struct LoseClient(pub ClientId);

impl Message for LoseClient {
    type Result = ();
}

/// Starts handing out work with the clients admitted so far, even if fewer
/// than `start_after` (`--wait-timeout`). Not a wire message.
pub struct StartNow;

impl Message for StartNow {
    type Result = ();
}

/// Asks the server how the job stands.
#[derive(Clone, Copy, Debug)]
pub struct GetStatus;

/// How the job stands.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct ServerStatus {
    /// Clients ever admitted.
    pub admitted: u32,
    /// Clients admitted and not lost.
    pub live: u32,
    /// Whether work is being handed out.
    pub started: bool,
    /// Pieces in the job.
    pub pieces: u64,
    /// Whether every piece is in.
    pub complete: bool,
}

impl Message for GetStatus {
    type Result = ServerStatus;
}

impl From<GetStatus> for Mail {
    fn from(_: GetStatus) -> Mail {
        Mail::Status
    }
}

/// Server settings.
#[derive(Clone, Copy, Debug)]
pub struct ServerConfig {
    /// A client silent this long is lost.
    pub heartbeat_timeout: Duration,
    /// How often the server checks.
    pub tick: Duration,
    /// Clients to wait for before handing out work.
    pub start_after: u32,
}

impl Default for ServerConfig {
    fn default() -> Self {
        ServerConfig {
            heartbeat_timeout: Duration::from_secs(10),
            tick: Duration::from_secs(1),
            start_after: 1,
        }
    }
}

/// What a finished job gives back.
#[derive(Clone, Debug)]
pub struct JobOutput {
    /// The frames.
    pub frames: Vec<FrameImage>,
    /// Statistics.
    pub stats: JobStats,
    /// Every assignment in order: (client, piece).
    pub assignments: Vec<(u32, u64)>,
}

/// A running server, its relay, and the job's outcome to come.
pub struct ServerHandle {
    /// The server.
    pub server: Addr<Server>,
    /// The relay clients publish their lines to.
    pub relay: Addr<Relay>,
    /// Resolves when the job is done or fails.
    pub done: oneshot::Receiver<Result<JobOutput, JobError>>,
}

struct Member {
    to: Address<ToClient>,
    hello: Hello,
    slots: u32,
    last_seen: Instant,
    lost: bool,
}

#[derive(PartialEq, Eq)]
enum Phase {
    Running,
    Draining(BTreeSet<ClientId>),
    Closing(BTreeSet<ClientId>),
}

/// The server actor.
pub struct Server {
    policy: Policy,
    cfg: ServerConfig,
    members: BTreeMap<ClientId, Member>,
    relay: Addr<Relay>,
    assembly: Option<Assembly>,
    started: bool,
    phase: Phase,
    ambient_log: Vec<AmbientBatch>,
    stats: JobStats,
    assignments: Vec<(u32, u64)>,
    began: Option<Instant>,
    reply: Option<oneshot::Sender<Result<JobOutput, JobError>>>,
}

impl Server {
    /// Starts a server for `job` with its relay.
    pub fn start(job: &Job, cfg: ServerConfig) -> Result<ServerHandle, JobError> {
        let policy = job.policy()?;
        let (tx, rx) = oneshot::channel();
        let stats = JobStats {
            strategy: strategy_name(job).into(),
            pieces: policy.ledger().pieces().len() as u64,
            ..JobStats::default()
        };
        let relay = Relay::default().start();
        let server = Server {
            policy,
            cfg,
            members: BTreeMap::new(),
            relay: relay.clone(),
            assembly: Some(Assembly::new(job.frames, job.width, job.height)),
            started: false,
            phase: Phase::Running,
            ambient_log: Vec::new(),
            stats,
            assignments: Vec::new(),
            began: None,
            reply: Some(tx),
        };
        Ok(ServerHandle {
            server: server.start(),
            relay,
            done: rx,
        })
    }

    fn live(&self) -> BTreeSet<ClientId> {
        self.members
            .iter()
            .filter(|(_, m)| !m.lost)
            .map(|(&c, _)| c)
            .collect()
    }

    fn feed(&mut self, event: Event, ctx: &mut Context<Self>) {
        for cmd in self.policy.handle(event) {
            match cmd {
                Command::Assign { client, pieces } => {
                    for p in &pieces {
                        self.assignments.push((client.0, p.id.0));
                        if let Some(boundary) = p.boundary_above() {
                            self.relay.do_send(ToRelay::Route {
                                frame: p.frame,
                                boundary,
                                to: client,
                            });
                        }
                    }
                    if let Some(m) = self.members.get(&client) {
                        m.to.tell(ToClient::Assign(pieces));
                    }
                }
                Command::Revoke { client, pieces } => {
                    self.stats.revokes += 1;
                    if let Some(m) = self.members.get(&client) {
                        m.to.tell(ToClient::Revoke(pieces));
                    }
                }
                Command::Abort(why) => return self.fail(JobError::Aborted(why), ctx),
            }
        }
        if self.policy.complete() && self.phase == Phase::Running {
            self.drain();
        }
    }

    fn drain(&mut self) {
        let live = self.live();
        for c in &live {
            self.members[c].to.tell(ToClient::Drain);
        }
        self.phase = Phase::Draining(live);
    }

    fn close(&mut self) {
        let live = self.live();
        for c in &live {
            self.members[c].to.tell(ToClient::Shutdown);
        }
        self.phase = Phase::Closing(live);
    }

    fn advance(&mut self, ctx: &mut Context<Self>) {
        if matches!(&self.phase, Phase::Draining(w) if w.is_empty()) {
            self.close();
        }
        if matches!(&self.phase, Phase::Closing(w) if w.is_empty()) {
            self.finish(ctx);
        }
    }

    fn finish(&mut self, ctx: &mut Context<Self>) {
        let Some(reply) = self.reply.take() else {
            return;
        };
        let frames = self.assembly.take().map(|a| a.finish());
        self.stats.wall_secs = self.began.map_or(0.0, |t| t.elapsed().as_secs_f64());
        self.stats.clients.sort_by_key(|c| c.client);
        let out = match frames {
            Some(Ok(frames)) => Ok(JobOutput {
                frames,
                stats: self.stats.clone(),
                assignments: self.assignments.clone(),
            }),
            Some(Err(e)) => Err(JobError::Assembly(e)),
            None => Err(JobError::Aborted("frames already taken".into())),
        };
        let relay = self.relay.clone();
        let mut stats = self.stats.clone();
        ctx.spawn(
            async move {
                if let Ok(c) = relay.send(crate::relay::GetRelayCounts).await {
                    stats.lines_relayed = c.forwarded;
                    stats.lines_duplicate = c.duplicates;
                }
                let _ = reply.send(out.map(|mut o| {
                    o.stats = stats;
                    o
                }));
            }
            .into_actor(self)
            .map(|_, _, ctx| ctx.stop()),
        );
    }

    fn fail(&mut self, err: JobError, ctx: &mut Context<Self>) {
        for c in self.live() {
            self.members[&c].to.tell(ToClient::Shutdown);
        }
        if let Some(r) = self.reply.take() {
            let _ = r.send(Err(err));
        }
        ctx.stop();
    }

    fn check_liveness(&mut self, ctx: &mut Context<Self>) {
        let now = Instant::now();
        let timeout = self.cfg.heartbeat_timeout;
        let silent: Vec<ClientId> = self
            .members
            .iter()
            .filter(|(_, m)| !m.lost && now.duration_since(m.last_seen) > timeout)
            .map(|(&c, _)| c)
            .collect();
        for c in silent {
            self.lose(c, ctx);
        }
        if self.started && self.phase == Phase::Running {
            self.feed(Event::Tick, ctx);
        }
    }

    fn lose(&mut self, c: ClientId, ctx: &mut Context<Self>) {
        let Some(m) = self.members.get_mut(&c) else {
            return;
        };
        m.lost = true;
        tracing::warn!("client {} ({}) lost", c.0, m.hello.name);
        self.stats.lost_clients += 1;
        self.stats.reassigned += self.policy.ledger().outstanding(c) as u64;
        match &mut self.phase {
            Phase::Draining(w) | Phase::Closing(w) => {
                w.remove(&c);
            }
            Phase::Running => {}
        }
        self.feed(Event::Lost(c), ctx);
        self.advance(ctx);
    }
}

fn strategy_name(job: &Job) -> &'static str {
    match job.strategy {
        crate::job::StrategyConfig::Static { .. } => "static",
        crate::job::StrategyConfig::Scanbar => "scanbar",
        crate::job::StrategyConfig::Window { .. } => "window",
        crate::job::StrategyConfig::Animation { .. } => "animation",
    }
}

impl Actor for Server {
    type Context = Context<Self>;

    fn started(&mut self, ctx: &mut Context<Self>) {
        ctx.run_interval(self.cfg.tick, |s, ctx| s.check_liveness(ctx));
    }
}
