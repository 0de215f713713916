//! The actors across hosts (issue 7): framed, size-capped MessagePack over
//! TCP, a handshake with version check and shared-secret admission,
//! heartbeats both ways, one address type for actors here or there, and
//! the two ends of the star (the listening server, the dialing workers).
//!
//! No Radiance counterpart: rpiece shares a picture file and a sync file
//! over NFS; this replaces that with messages. Layout: [`frame`] the wire
//! records and the length-delimited codec; [`auth`] the secret, the HMAC
//! proofs and the listening rule; [`handshake`] the opening exchange;
//! [`connection`] one admitted connection and its [`Peer`] handle;
//! [`listener`] listening and dialing; [`watched`] when bytes last came;
//! [`error`] why a connection ends; [`address`] the [`Address`] with
//! `tell` and `ask` (request ids, replies, timeouts) whether the actor is
//! local or remote, and the encode-once [`broadcast`]; [`serve`] the
//! server's router (admission into the job, the job's setup, routing to
//! the server and relay, loss of a client whose connection goes down);
//! [`dial`] a worker ([`run_worker`]: dial, setup, one `Client`, reconnect).
//!
//! Rules. Only workers dial; the server never does, so two sides never
//! dial each other at once. A node is its id plus an incarnation drawn at
//! start: a connection from a node id already connected replaces the old
//! connection, whose client is lost at once (a restart is a new member).
//! A connection down (closed, reset, or silent past the heartbeat timeout,
//! as a SIGSTOPped process is) loses its client at once and its pieces go
//! back to the pool. A worker whose connection drops before the job's end
//! dials again with a bounded, jittered exponential backoff and joins as a
//! new client. Any malformed frame, a message for an actor this node does
//! not host, or a message speaking for another client closes that one
//! connection. Every connection's reader and writer, and the routers, run
//! on a tokio runtime of their own, never on an actix arbiter thread.

pub mod address;
pub mod auth;
pub mod connection;
pub mod dial;
pub mod error;
pub mod frame;
pub mod handshake;
pub mod listener;
pub mod notice;
pub mod serve;
pub mod watched;

use std::collections::HashSet;
use std::sync::Arc;
use std::time::Duration;

use parking_lot::RwLock;

pub use address::{broadcast, Address, AskError, Link};
pub use auth::{check_listen, AdmissionError, Secret, TOKEN_ENV};
pub use connection::{ConnId, Event, Peer};
pub use dial::{run_worker, WorkerConfig, WorkerError, WorkerReport};
pub use error::TransportError;
pub use frame::{encode_message, ActorName, Envelope, Mail, NodeId, DEFAULT_MAX_FRAME};
pub use listener::{accept_stream, connect, connect_stream, Listener};
pub use serve::{serve, Notice, ServeConfig, Serving};

use crate::messages::PROTOCOL_VERSION;

/// The actors this node hosts; a message for any other closes its
/// connection. [`ActorName::Node`] (the node's router) is always hosted.
#[derive(Clone, Debug, Default)]
pub struct Directory(Arc<RwLock<HashSet<ActorName>>>, bool);

impl Directory {
    /// A directory of `names`.
    pub fn of(names: impl IntoIterator<Item = ActorName>) -> Directory {
        Directory(Arc::new(RwLock::new(names.into_iter().collect())), false)
    }

    /// A worker's directory: its one client, under whatever id the server
    /// gives it (the server's `Welcome` arrives before the answer to the
    /// join), and that client's ambient store.
    pub fn worker() -> Directory {
        Directory(Arc::default(), true)
    }

    /// Adds an actor (seen at once by every connection sharing this directory).
    pub fn insert(&self, name: ActorName) {
        self.0.write().insert(name);
    }

    /// Removes an actor.
    pub fn remove(&self, name: &ActorName) {
        self.0.write().remove(name);
    }

    /// Whether this node hosts `name`.
    pub fn contains(&self, name: &ActorName) -> bool {
        let client = matches!(name, ActorName::Client(_) | ActorName::AmbientStore(_));
        *name == ActorName::Node || (self.1 && client) || self.0.read().contains(name)
    }
}

/// Settings shared by every connection of a node.
#[derive(Clone, Debug)]
pub struct TransportConfig {
    /// This node's identity.
    pub node: NodeId,
    /// The farm's shared secret (none: only nodes without one are admitted).
    pub secret: Option<Secret>,
    /// The actors hosted here.
    pub actors: Directory,
    /// Cap on one frame's payload, both ways.
    pub max_frame: usize,
    /// How often each side sends a heartbeat.
    pub heartbeat_interval: Duration,
    /// Silence after which the peer is down.
    pub heartbeat_timeout: Duration,
    /// Time allowed for the handshake.
    pub handshake_timeout: Duration,
    /// Frames queued per connection (and events per receiver) before
    /// senders wait.
    pub queue: usize,
    /// The protocol version spoken; [`PROTOCOL_VERSION`] except in tests.
    pub protocol_version: u32,
}

impl TransportConfig {
    /// Defaults: 64 MiB frames, a heartbeat every 500 ms, down after 3 s of
    /// silence, 10 s for the handshake.
    pub fn new(node: NodeId, secret: Option<Secret>, actors: Directory) -> TransportConfig {
        TransportConfig {
            node,
            secret,
            actors,
            max_frame: DEFAULT_MAX_FRAME,
            heartbeat_interval: Duration::from_millis(500),
            heartbeat_timeout: Duration::from_secs(3),
            handshake_timeout: Duration::from_secs(10),
            queue: 256,
            protocol_version: PROTOCOL_VERSION,
        }
    }
}
