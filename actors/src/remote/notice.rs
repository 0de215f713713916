//! What the server side of the star is given ([`ServeConfig`]) and what it
//! reports ([`Notice`]): who connected, joined, finished or left and why,
//! refused handshakes, and the last worker leaving.
//!
//! No Radiance counterpart (rpiece reports nothing of the kind).

use std::net::SocketAddr;
use std::sync::Arc;

use super::connection::ConnId;
use super::frame::NodeId;
use super::TransportConfig;
use crate::messages::{Blob, ClientId};

/// What the router reports to whoever runs it (the `render` command
/// prints these on standard error).
#[derive(Clone, Debug)]
pub enum Notice {
    /// A worker's connection was admitted; `accepted` counts every
    /// connection admitted so far.
    Connected {
        /// The worker.
        node: NodeId,
        /// Where from.
        conn: ConnId,
        /// Connections admitted so far.
        accepted: u64,
    },
    /// A worker's client joined the job.
    Joined {
        /// The worker.
        node: NodeId,
        /// Its client's id.
        client: ClientId,
    },
    /// A worker's client said `Bye` at the job's end and its connection closed.
    Finished {
        /// The worker.
        node: NodeId,
        /// Its client.
        client: ClientId,
    },
    /// A worker left or was dropped, and why.
    Left {
        /// The worker.
        node: NodeId,
        /// Its client, if it had joined.
        client: Option<ClientId>,
        /// Why.
        why: String,
    },
    /// A connection failed its handshake.
    Refused {
        /// Where it came from.
        addr: SocketAddr,
        /// Why.
        why: String,
    },
    /// No worker is left and there are no local clients: the job waits.
    NoWorkers,
}

/// How the server side listens.
pub struct ServeConfig {
    /// The transport settings (a server directory: server and relay).
    pub transport: TransportConfig,
    /// Where to listen.
    pub listen: SocketAddr,
    /// Allow listening beyond loopback without a secret.
    pub insecure: bool,
    /// The job's setup, sent to each worker that asks (opaque here).
    pub setup: Blob,
    /// Clients of this process (with none, the last worker leaving is reported).
    pub local_clients: u32,
    /// Where notices go.
    pub notice: Arc<dyn Fn(Notice) + Send + Sync>,
}
