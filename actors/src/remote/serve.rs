//! The server's side of the star: listens, admits workers, and routes what
//! each connection brings to the server and relay actors of this process.
//!
//! No Radiance counterpart (rpiece's processes share files instead). One
//! router task on the transport's own tokio runtime takes every
//! connection's events, so decoding never runs on an actix thread. Rules:
//! - Only workers dial; the server never does. A connection from a node id
//!   already connected replaces the old one, which is closed and its
//!   client lost at once, whatever the incarnations: the same incarnation
//!   is a redial, a new one a restart (a new member).
//! - A connection going down loses its client at once (its pieces go back
//!   to the pool); the transport's heartbeat timeout makes a frozen worker
//!   go down.
//! - Mail for the server must carry the connection's own client id, and
//!   only requests and server or relay mail may come from a worker; any
//!   other frame closes that connection only.

use std::collections::HashMap;
use std::net::SocketAddr;
use std::sync::Arc;

use actix::prelude::*;
use parking_lot::Mutex;
use serde::Serialize;
use tokio::sync::mpsc;

use super::address::{Address, Link};
use super::connection::{ConnId, Event};
use super::frame::{encode, ActorName, Envelope, Mail, NodeId, Wire};
use super::listener::Listener;
pub use super::notice::{Notice, ServeConfig};
use super::TransportError;
use crate::messages::{Blob, ClientId, Refusal, ToRelay, ToServer};
use crate::relay::Relay;
use crate::server::{Admit, GetStatus, LoseClient, Server};

/// A listening server side. Dropping it stops accepting and routing.
pub struct Serving {
    /// The address bound (the real port when asked for port 0).
    pub addr: SocketAddr,
    _listener: Listener,
    router: tokio::task::JoinHandle<()>,
}

impl Drop for Serving {
    fn drop(&mut self) {
        self.router.abort();
    }
}

/// Listens on `cfg.listen` from a task of `rt` (the transport runtime) and
/// routes every admitted connection to `server` and `relay`.
pub async fn serve(
    rt: &tokio::runtime::Handle,
    cfg: ServeConfig,
    server: Addr<Server>,
    relay: Addr<Relay>,
) -> Result<Serving, TransportError> {
    let mut transport = cfg.transport.clone();
    transport.actors = super::Directory::of([ActorName::Server, ActorName::Relay]);
    let (listen, insecure) = (cfg.listen, cfg.insecure);
    let bound = rt
        .spawn(async move { Listener::bind::<Mail>(listen, transport, insecure).await })
        .await
        .map_err(|e| TransportError::Io(std::io::Error::other(e)))?;
    let (listener, events) = bound?;
    let (joins, joins_rx) = mpsc::unbounded_channel();
    let router = Router {
        cfg,
        server,
        relay,
        conns: HashMap::new(),
        by_node: HashMap::new(),
        accepted: 0,
        joins,
    };
    Ok(Serving {
        addr: listener.local_addr(),
        _listener: listener,
        router: rt.spawn(router.run(events, joins_rx)),
    })
}

struct Conn {
    link: Link,
    node: NodeId,
    client: Arc<Mutex<Option<ClientId>>>,
    /// Its client has said `Bye`.
    finished: bool,
    /// A join is under way: server and relay mail waits in `held`.
    joining: bool,
    held: Vec<Envelope<Mail>>,
}

/// Messages a connection may send while its join is under way.
const MAX_HELD: usize = 1024;

/// A join's outcome, from its task back to the router.
struct JoinDone {
    conn: ConnId,
    id: u64,
    result: Result<ClientId, Refusal>,
}

struct Router {
    cfg: ServeConfig,
    server: Addr<Server>,
    relay: Addr<Relay>,
    conns: HashMap<ConnId, Conn>,
    by_node: HashMap<String, ConnId>,
    accepted: u64,
    joins: mpsc::UnboundedSender<JoinDone>,
}

impl Router {
    async fn run(
        mut self,
        mut events: mpsc::Receiver<Event<Mail>>,
        mut joins: mpsc::UnboundedReceiver<JoinDone>,
    ) {
        loop {
            let event = tokio::select! {
                e = events.recv() => match e {
                    Some(e) => e,
                    None => break,
                },
                Some(j) = joins.recv() => {
                    self.joined(j);
                    continue;
                }
            };
            match event {
                Event::Up(peer) => self.up(Link::new(peer)),
                Event::Message { conn, envelope } => self.message(conn, envelope),
                Event::Down { conn, error, .. } => self.down(conn, error.to_string()),
                Event::Refused { addr, error } => (self.cfg.notice)(Notice::Refused {
                    addr,
                    why: error.to_string(),
                }),
            }
        }
    }

    fn up(&mut self, link: Link) {
        let (conn, node) = (link.peer().conn(), link.peer().node().clone());
        self.accepted += 1;
        if let Some(old) = self.by_node.insert(node.id.clone(), conn) {
            let why = if self.conns.get(&old).is_some_and(|c| c.node == node) {
                "replaced by a new connection from the same node"
            } else {
                "restarted (a new incarnation connected)"
            };
            self.drop_conn(old, why.into());
        }
        (self.cfg.notice)(Notice::Connected {
            node: node.clone(),
            conn,
            accepted: self.accepted,
        });
        let client = Arc::new(Mutex::new(None));
        let conn_state = Conn {
            link,
            node,
            client,
            finished: false,
            joining: false,
            held: Vec::new(),
        };
        self.conns.insert(conn, conn_state);
    }

    /// Forgets a connection, loses its client and closes it.
    fn drop_conn(&mut self, conn: ConnId, why: String) {
        let Some(c) = self.conns.remove(&conn) else {
            return;
        };
        if self.by_node.get(&c.node.id) == Some(&conn) {
            self.by_node.remove(&c.node.id);
        }
        c.link.fail_pending();
        let client = *c.client.lock();
        let peer = c.link.peer().clone();
        if !peer.is_down() {
            // Tell the worker why before closing (best effort).
            if let Ok(f) = encode(&Wire::<()>::Refused {
                reason: why.clone(),
            }) {
                let _ = peer.try_send_frame(f);
            }
        }
        tokio::spawn(async move { peer.close().await });
        if let (Some(client), true) = (client, c.finished) {
            let node = c.node;
            return (self.cfg.notice)(Notice::Finished { node, client });
        }
        if let Some(id) = client {
            self.server.do_send(LoseClient(id));
        }
        (self.cfg.notice)(Notice::Left {
            node: c.node,
            client,
            why,
        });
        let joined = self.conns.values().any(|c| c.client.lock().is_some());
        if client.is_some() && !joined && self.cfg.local_clients == 0 {
            (self.cfg.notice)(Notice::NoWorkers);
        }
    }

    fn down(&mut self, conn: ConnId, why: String) {
        self.drop_conn(conn, why);
    }

    fn message(&mut self, conn: ConnId, envelope: Envelope<Mail>) {
        let Some(c) = self.conns.get_mut(&conn) else {
            return;
        };
        let client = *c.client.lock();
        if c.joining && matches!(envelope.body, Mail::Server(_) | Mail::Relay(_)) {
            // Sent after the server's `Welcome`, before the join's answer.
            if c.held.len() < MAX_HELD {
                c.held.push(envelope);
                return;
            }
            return self.drop_conn(conn, "too many messages while joining".into());
        }
        let fault = match envelope.body {
            Mail::Server(m) if client.is_some() && Some(m.client()) == client => {
                c.finished |= matches!(m, ToServer::Bye { .. });
                self.server.do_send(m);
                None
            }
            Mail::Relay(m) if client.is_some() && relay_sender(&m) == client => {
                self.relay.do_send(m);
                None
            }
            Mail::Reply { id, body } => {
                c.link.resolve(id, body);
                None
            }
            Mail::Request { id, body } => self.request(conn, id, *body),
            Mail::Server(_) | Mail::Relay(_) => {
                Some("a message for another client, or before joining")
            }
            _ => Some("a message a worker may not send"),
        };
        if let Some(why) = fault {
            let why = TransportError::Unexpected {
                expected: "server or relay mail for its own client, or a request",
                got: why,
            };
            self.drop_conn(conn, why.to_string());
        }
    }

    /// Runs a request on its own task and replies on the connection.
    fn request(&mut self, conn: ConnId, id: u64, body: Mail) -> Option<&'static str> {
        let joins = self.joins.clone();
        let c = self.conns.get_mut(&conn).expect("a known connection");
        let (link, slot) = (c.link.clone(), c.client.clone());
        let (server, relay) = (self.server.clone(), self.relay.clone());
        let own = *slot.lock();
        let setup = self.cfg.setup.clone();
        let joined = slot.lock().is_some();
        match &body {
            Mail::Join { .. } if joined || c.joining => return Some("a second join"),
            Mail::Join { .. } => c.joining = true,
            Mail::Setup | Mail::Status => {}
            Mail::Server(m) if joined && Some(m.client()) == own => {}
            Mail::Relay(m) if joined && relay_sender(m) == own => {}
            _ => return Some("a request a worker may not make"),
        }
        tokio::spawn(async move {
            let answer = match body {
                Mail::Join { hello, slots } => {
                    let to = Address::Remote {
                        link: link.clone(),
                        actor: ActorName::Node,
                    };
                    let result = match server.send(Admit { hello, slots, to }).await {
                        Ok(r) => r.map_err(|e| Refusal(e.to_string())),
                        Err(e) => Err(Refusal(e.to_string())),
                    };
                    let _ = joins.send(JoinDone { conn, id, result });
                    return;
                }
                Mail::Setup => reply(&setup),
                // An actor that is gone gives no answer: the ask times out.
                Mail::Status => match server.send(GetStatus).await {
                    Ok(status) => reply(&status),
                    Err(_) => return,
                },
                Mail::Server(m) => match server.send(m).await {
                    Ok(()) => reply(&()),
                    Err(_) => return,
                },
                Mail::Relay(m) => match relay.send(m).await {
                    Ok(()) => reply(&()),
                    Err(_) => return,
                },
                _ => unreachable!("checked above"),
            };
            match answer {
                Ok(body) => {
                    let _ = link.send(ActorName::Node, Mail::Reply { id, body });
                }
                Err(e) => tracing::error!("cannot encode an answer: {e}"),
            }
        });
        None
    }

    /// A join's outcome: the connection's client is known from now on,
    /// the worker is answered, and what it sent meanwhile is routed.
    fn joined(&mut self, j: JoinDone) {
        let Some(c) = self.conns.get_mut(&j.conn) else {
            // The connection went down while joining.
            if let Ok(client) = j.result {
                self.server.do_send(LoseClient(client));
            }
            return;
        };
        c.joining = false;
        if let Ok(client) = j.result {
            *c.client.lock() = Some(client);
            let node = c.node.clone();
            (self.cfg.notice)(Notice::Joined { node, client });
        }
        match reply(&j.result) {
            Ok(body) => {
                let _ = c.link.send(ActorName::Node, Mail::Reply { id: j.id, body });
            }
            Err(e) => tracing::error!("cannot encode an answer: {e}"),
        }
        for envelope in std::mem::take(&mut c.held) {
            self.message(j.conn, envelope);
        }
    }
}

fn reply<T: Serialize>(answer: &T) -> Result<Blob, rmp_serde::encode::Error> {
    rmp_serde::to_vec(answer).map(Blob)
}

/// The client a message to the relay comes from (a worker may only publish).
fn relay_sender(m: &ToRelay) -> Option<ClientId> {
    match m {
        ToRelay::Publish { client, .. } => Some(*client),
        ToRelay::Route { .. } => None,
    }
}
