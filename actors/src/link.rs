//! Where a client finds its server and relay: the [`ServerLink`] of
//! addresses that makes one [`crate::Client`] work the same in this process
//! or on another host, and how a client ended ([`ClientExit`]).
//!
//! No Radiance counterpart (the paper's PVM render task found its master
//! through PVM's task ids).

use std::time::Duration;

use actix::prelude::*;

use crate::messages::{ClientId, Hello, Refusal, ToClient, ToRelay, ToServer};
use crate::relay::Relay;
use crate::remote::{ActorName, Address, Link, Mail};
use crate::server::{Admit, Server};

/// How long a join may take.
const JOIN_TIMEOUT: Duration = Duration::from_secs(30);

/// Asks to join `via`, with `to` as where the server's messages go (for a
/// remote server, they go to the far end of the link instead).
pub async fn join(
    via: JoinVia,
    hello: Hello,
    slots: u32,
    to: Address<ToClient>,
) -> Result<(), Refusal> {
    let refusal = |e: &dyn std::fmt::Display| Refusal(e.to_string());
    match via {
        JoinVia::Local(server) => match server.send(Admit { hello, slots, to }).await {
            Ok(r) => r.map(|_| ()).map_err(|e| refusal(&e)),
            Err(e) => Err(refusal(&e)),
        },
        JoinVia::Remote(link) => link
            .ask::<Result<ClientId, Refusal>>(
                ActorName::Server,
                Mail::Join { hello, slots },
                JOIN_TIMEOUT,
            )
            .await
            .unwrap_or_else(|e| Err(refusal(&e)))
            .map(|_| ()),
    }
}

/// How a client asks to join.
#[derive(Clone, Debug)]
pub enum JoinVia {
    /// A server in this process.
    Local(Addr<Server>),
    /// A server behind a connection: an `ask` of [`Mail::Join`].
    Remote(Link),
}

/// Where a client's server and relay are, in this process or remote.
#[derive(Clone, Debug)]
pub struct ServerLink {
    /// The server.
    pub server: Address<ToServer>,
    /// The scanline-relay.
    pub relay: Address<ToRelay>,
    /// How to join.
    pub join: JoinVia,
}

impl ServerLink {
    /// A server and relay in this process.
    pub fn local(server: Addr<Server>, relay: Addr<Relay>) -> ServerLink {
        ServerLink {
            server: server.clone().into(),
            relay: relay.into(),
            join: JoinVia::Local(server),
        }
    }

    /// The server and relay behind `link`.
    pub fn remote(link: Link) -> ServerLink {
        ServerLink {
            server: Address::Remote {
                link: link.clone(),
                actor: ActorName::Server,
            },
            relay: Address::Remote {
                link: link.clone(),
                actor: ActorName::Relay,
            },
            join: JoinVia::Remote(link),
        }
    }
}

/// How a client ended.
#[derive(Clone, Debug, PartialEq, Eq)]
pub enum ClientExit {
    /// The server shut it down after the job (`Bye` sent).
    Shutdown,
    /// Admission was refused, or the server was unreachable.
    NotAdmitted(String),
    /// Stopped otherwise (killed, or its server went away).
    Stopped,
}
