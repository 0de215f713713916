//! One address for an actor wherever it lives: [`Address::Local`] is an
//! actix `Recipient` in this process, [`Address::Remote`] names an actor on
//! the far side of a connection. `tell` and `ask` are the same call either
//! way; the server, client, relay and ambient-store hold only these.
//!
//! No Radiance counterpart (PVM task ids played this part in the paper). An
//! `ask` over the wire is a [`Mail::Request`] with an id unique on its
//! connection; the far side's router runs it on the actor and sends back a
//! [`Mail::Reply`] with the same id and the MessagePack of the answer, which
//! the [`Link`]'s table of pending asks hands to the waiting caller. A reply
//! that never comes ends the ask at its timeout; a connection that goes down
//! ends every pending ask on it at once.

use std::collections::HashMap;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;
use std::time::Duration;

use actix::prelude::*;
use parking_lot::Mutex;
use serde::de::DeserializeOwned;
use tokio::sync::oneshot;

use super::connection::Peer;
use super::error::TransportError;
use super::frame::{encode_message, ActorName, Envelope, Mail};
use crate::messages::{Blob, ClientId};

/// Why an `ask` got no answer.
#[derive(Debug, thiserror::Error)]
pub enum AskError {
    /// No answer within the timeout.
    #[error("no answer within {0:?}")]
    Timeout(Duration),
    /// The actor is gone (local) or its connection is down (remote).
    #[error("the actor is unreachable: {0}")]
    Unreachable(String),
    /// The answer did not decode as the expected type.
    #[error("undecodable answer: {0}")]
    Decode(String),
}

/// One connection seen as a way to reach the actors behind it: its
/// [`Peer`] and the asks waiting for replies on it. Cheap to clone.
#[derive(Clone, Debug)]
pub struct Link(Arc<LinkInner>);

#[derive(Debug)]
struct LinkInner {
    peer: Peer<Mail>,
    pending: Mutex<Option<HashMap<u64, oneshot::Sender<Blob>>>>,
    next: AtomicU64,
}

impl Link {
    /// A link over `peer`.
    pub fn new(peer: Peer<Mail>) -> Link {
        Link(Arc::new(LinkInner {
            peer,
            pending: Mutex::new(Some(HashMap::new())),
            next: AtomicU64::new(1),
        }))
    }

    /// The connection.
    pub fn peer(&self) -> &Peer<Mail> {
        &self.0.peer
    }

    /// Queues `body` for `to` on the far side, in order with every other
    /// message sent on this link. Fails at once if the queue is full or the
    /// connection is down (the message is dropped, as `do_send` drops it
    /// for a stopped actor).
    pub fn send(&self, to: ActorName, body: Mail) -> Result<(), TransportError> {
        self.0
            .peer
            .try_send_frame(encode_message(&Envelope { to, body })?)
    }

    /// Hands a reply to the ask waiting for it; false if none waits.
    pub fn resolve(&self, id: u64, answer: Blob) -> bool {
        let waiter = self.0.pending.lock().as_mut().and_then(|p| p.remove(&id));
        waiter.is_some_and(|w| w.send(answer).is_ok())
    }

    /// Ends every pending ask (the connection is down); later asks fail at once.
    pub fn fail_pending(&self) {
        self.0.pending.lock().take();
    }

    /// Sends `body` to `to` as a request and waits for its answer.
    pub async fn ask<T: DeserializeOwned>(
        &self,
        to: ActorName,
        body: Mail,
        timeout: Duration,
    ) -> Result<T, AskError> {
        let id = self.0.next.fetch_add(1, Ordering::Relaxed);
        let (tx, rx) = oneshot::channel();
        match self.0.pending.lock().as_mut() {
            Some(p) => p.insert(id, tx),
            None => return Err(AskError::Unreachable("the connection is down".into())),
        };
        let request = Mail::Request {
            id,
            body: Box::new(body),
        };
        if let Err(e) = self.send(to, request) {
            self.forget(id);
            return Err(AskError::Unreachable(e.to_string()));
        }
        let answer = match tokio::time::timeout(timeout, rx).await {
            Ok(Ok(answer)) => answer,
            Ok(Err(_)) => return Err(AskError::Unreachable("the connection is down".into())),
            Err(_) => {
                self.forget(id);
                return Err(AskError::Timeout(timeout));
            }
        };
        rmp_serde::from_slice(&answer.0).map_err(|e| AskError::Decode(e.to_string()))
    }

    fn forget(&self, id: u64) {
        if let Some(p) = self.0.pending.lock().as_mut() {
            p.remove(&id);
        }
    }
}

/// An actor in this process or behind a connection.
pub enum Address<M: Message + Send>
where
    M::Result: Send,
{
    /// In this process.
    Local(Recipient<M>),
    /// On the far side of `link`, named `actor` there.
    Remote {
        /// The connection.
        link: Link,
        /// The actor's name on the far side.
        actor: ActorName,
    },
}

impl<M: Message + Send> Clone for Address<M>
where
    M::Result: Send,
{
    fn clone(&self) -> Self {
        match self {
            Address::Local(r) => Address::Local(r.clone()),
            Address::Remote { link, actor } => Address::Remote {
                link: link.clone(),
                actor: *actor,
            },
        }
    }
}

impl<M: Message + Send> std::fmt::Debug for Address<M>
where
    M::Result: Send,
{
    fn fmt(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
        match self {
            Address::Local(_) => f.write_str("Address::Local"),
            Address::Remote { link, actor } => {
                write!(
                    f,
                    "Address::Remote({:?} on {:?})",
                    actor,
                    link.peer().conn()
                )
            }
        }
    }
}

impl<M: Message + Send> From<Recipient<M>> for Address<M>
where
    M::Result: Send,
{
    fn from(r: Recipient<M>) -> Self {
        Address::Local(r)
    }
}

impl<A, M> From<Addr<A>> for Address<M>
where
    A: Actor + Handler<M>,
    A::Context: actix::dev::ToEnvelope<A, M>,
    M: Message + Send + 'static,
    M::Result: Send,
{
    fn from(a: Addr<A>) -> Self {
        Address::Local(a.recipient())
    }
}

impl<M> Address<M>
where
    M: Message + Send + Into<Mail> + 'static,
    M::Result: Send,
{
    /// Sends without waiting; a message to a stopped actor or a down
    /// connection is dropped.
    pub fn tell(&self, msg: M) {
        match self {
            Address::Local(r) => r.do_send(msg),
            Address::Remote { link, actor } => {
                if let Err(e) = link.send(*actor, msg.into()) {
                    tracing::debug!("message to {actor:?} dropped: {e}");
                }
            }
        }
    }

    /// The same actor under another name on the far side (a remote client's
    /// name is known only once the server has given it an id).
    pub fn for_client(self, id: ClientId) -> Self {
        match self {
            Address::Remote { link, .. } => Address::Remote {
                link,
                actor: ActorName::Client(id),
            },
            local => local,
        }
    }

    /// Whether the actor is behind a connection.
    pub fn link(&self) -> Option<&Link> {
        match self {
            Address::Local(_) => None,
            Address::Remote { link, .. } => Some(link),
        }
    }
}

impl<M> Address<M>
where
    M: Message + Send + Into<Mail> + 'static,
    M::Result: Send + DeserializeOwned,
{
    /// Sends and waits up to `timeout` for the actor's answer.
    pub async fn ask(&self, msg: M, timeout: Duration) -> Result<M::Result, AskError> {
        match self {
            Address::Local(r) => match tokio::time::timeout(timeout, r.send(msg)).await {
                Ok(Ok(answer)) => Ok(answer),
                Ok(Err(e)) => Err(AskError::Unreachable(e.to_string())),
                Err(_) => Err(AskError::Timeout(timeout)),
            },
            Address::Remote { link, actor } => link.ask(*actor, msg.into(), timeout).await,
        }
    }
}

/// Sends `msg` to every address: once to each local actor, and encoded
/// once for all the remote ones (the frame goes to each far node's router,
/// [`ActorName::Node`], which hands it to the actor it hosts of that kind).
pub fn broadcast<'a, M>(targets: impl IntoIterator<Item = &'a Address<M>>, msg: &M)
where
    M: Message + Send + Clone + Into<Mail> + 'static,
    M::Result: Send,
{
    let mut frame = None;
    for t in targets {
        match t {
            Address::Local(r) => r.do_send(msg.clone()),
            Address::Remote { link, .. } => {
                let f = frame.get_or_insert_with(|| {
                    encode_message(&Envelope {
                        to: ActorName::Node,
                        body: msg.clone().into(),
                    })
                });
                match f {
                    Ok(f) => {
                        let _ = link.peer().try_send_frame(f.clone());
                    }
                    Err(e) => tracing::error!("cannot encode a broadcast: {e}"),
                }
            }
        }
    }
}
