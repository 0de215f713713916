//! The server's inbox: admission of clients and the handling of every
//! message a client sends (results, failures, releases, ambient batches,
//! heartbeats, the drain and shutdown answers).

use actix::prelude::*;
use tokio::time::Instant;

use super::{Admit, GetStatus, LoseClient, Member, Phase, Server, ServerStatus, StartNow};
use crate::job::JobError;
use crate::messages::{ClientId, ToClient, ToServer, PROTOCOL_VERSION};
use crate::policy::Event;
use crate::relay::RelayJoin;
use crate::stats::ClientStats;

impl Handler<Admit> for Server {
    type Result = Result<ClientId, JobError>;

    fn handle(&mut self, msg: Admit, ctx: &mut Context<Self>) -> Self::Result {
        if msg.hello.version != PROTOCOL_VERSION {
            let (name, got) = (msg.hello.name, msg.hello.version);
            return Err(JobError::Protocol {
                name,
                got,
                want: PROTOCOL_VERSION,
            });
        }
        let id = ClientId(self.members.len() as u32);
        let to = msg.to.for_client(id);
        to.tell(ToClient::Welcome { client: id });
        for b in &self.ambient_log {
            to.tell(ToClient::Ambient(b.clone()));
        }
        self.relay.do_send(RelayJoin {
            client: id,
            to: to.clone(),
        });
        let member = Member {
            to,
            hello: msg.hello,
            slots: msg.slots,
            last_seen: Instant::now(),
            lost: false,
        };
        self.members.insert(id, member);
        self.began.get_or_insert_with(Instant::now);
        if self.started {
            self.feed(Event::Joined(id), ctx);
            self.feed(
                Event::Want {
                    client: id,
                    n: msg.slots,
                },
                ctx,
            );
        } else if self.members.len() as u32 >= self.cfg.start_after {
            self.start_work(ctx);
        }
        Ok(id)
    }
}

impl Server {
    /// Hands out work to every client admitted and not lost.
    fn start_work(&mut self, ctx: &mut Context<Self>) {
        self.started = true;
        let all: Vec<(ClientId, u32)> = self
            .members
            .iter()
            .filter(|(_, m)| !m.lost)
            .map(|(&c, m)| (c, m.slots))
            .collect();
        for &(c, _) in &all {
            self.feed(Event::Joined(c), ctx);
        }
        for (c, n) in all {
            self.feed(Event::Want { client: c, n }, ctx);
        }
    }
}

impl Handler<StartNow> for Server {
    type Result = ();

    fn handle(&mut self, _: StartNow, ctx: &mut Context<Self>) {
        if !self.started {
            self.start_work(ctx);
        }
    }
}

impl Handler<LoseClient> for Server {
    type Result = ();

    fn handle(&mut self, msg: LoseClient, ctx: &mut Context<Self>) {
        if self.members.get(&msg.0).is_some_and(|m| !m.lost) {
            self.lose(msg.0, ctx);
        }
    }
}

impl Handler<GetStatus> for Server {
    type Result = MessageResult<GetStatus>;

    fn handle(&mut self, _: GetStatus, _: &mut Context<Self>) -> Self::Result {
        MessageResult(ServerStatus {
            admitted: self.members.len() as u32,
            live: self.live().len() as u32,
            started: self.started,
            pieces: self.stats.pieces,
            complete: self.policy.complete(),
        })
    }
}

impl Handler<ToServer> for Server {
    type Result = ();

    fn handle(&mut self, msg: ToServer, ctx: &mut Context<Self>) {
        let from = msg.client();
        let Some(m) = self.members.get_mut(&from) else {
            return;
        };
        if m.lost {
            if matches!(msg, ToServer::Done { .. }) {
                self.stats.late_results += 1;
            }
            return;
        }
        m.last_seen = Instant::now();
        self.on_message(from, msg, ctx);
    }
}

impl Server {
    fn on_message(&mut self, from: ClientId, msg: ToServer, ctx: &mut Context<Self>) {
        match msg {
            ToServer::Want { client, n } => self.feed(Event::Want { client, n }, ctx),
            ToServer::Done {
                client,
                piece,
                pixels,
                ..
            } => {
                let ledger = self.policy.ledger();
                if ledger.owner(piece) != Some(client) || ledger.piece(piece).rect != pixels.rect {
                    self.stats.late_results += 1;
                    return;
                }
                let frame = ledger.piece(piece).frame;
                if let Some(Err(e)) = self.assembly.as_mut().map(|a| a.write(frame, &pixels)) {
                    return self.fail(JobError::Assembly(e), ctx);
                }
                self.feed(Event::Finished { client, piece }, ctx);
            }
            ToServer::Failed {
                client,
                piece,
                error,
            } => {
                tracing::warn!("client {}: piece {} failed: {error}", client.0, piece.0);
                if self.policy.ledger().owner(piece) == Some(client) {
                    self.stats.reassigned += 1;
                }
                self.feed(Event::Failed { client, piece }, ctx);
            }
            ToServer::Released { client, pieces } => {
                self.stats.bars_moved += pieces.len() as u64;
                self.feed(Event::Released { client, pieces }, ctx);
            }
            ToServer::Ambient(batch) => {
                self.stats.ambient_batches += 1;
                let others = self
                    .members
                    .iter()
                    .filter(|(c, m)| **c != from && !m.lost)
                    .map(|(_, m)| &m.to);
                let msg = ToClient::Ambient(batch);
                crate::remote::address::broadcast(others, &msg);
                if let ToClient::Ambient(batch) = msg {
                    self.ambient_log.push(batch);
                }
            }
            ToServer::Heartbeat { .. } => {}
            ToServer::Drained { client, .. } => {
                if let Phase::Draining(w) = &mut self.phase {
                    w.remove(&client);
                }
                self.advance(ctx);
            }
            ToServer::Bye { client, stats } => {
                if let Some(m) = self.members.get_mut(&client) {
                    m.lost = true; // it has left: no more heartbeats to expect
                }
                self.stats.clients.push(ClientStats {
                    client: client.0,
                    ..stats
                });
                if let Phase::Closing(w) = &mut self.phase {
                    w.remove(&client);
                }
                self.advance(ctx);
            }
        }
    }
}
