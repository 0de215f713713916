//! The scanline-relay: moves shared base lines from the client whose piece
//! computed them to the client whose piece needs them (paper, sections 5 and
//! 6.1, where the clients send the common scanline to each other). It lives
//! beside the server (the star of issue 7): the server tells it where each
//! bar piece went (`Route`), the clients give it the lines they publish
//! (`Publish`), and it forwards each line once per placement of the piece
//! that needs it, never back to the client that made it. A line published a
//! second time (the publisher's piece was redone) is ignored.

use std::collections::HashMap;

use actix::prelude::*;

use crate::messages::{ClientId, SharedLine, ToClient, ToRelay};
use crate::remote::Address;

impl Message for ToRelay {
    type Result = ();
}

/// Registers a client's address with the relay (not a wire message).
pub struct RelayJoin {
    /// The client.
    pub client: ClientId,
    /// Where its lines go.
    pub to: Address<ToClient>,
}

impl Message for RelayJoin {
    type Result = ();
}

/// What the relay counted.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct RelayCounts {
    /// Distinct lines published.
    pub published: u64,
    /// Lines published again, ignored.
    pub duplicates: u64,
    /// Lines forwarded to another client.
    pub forwarded: u64,
}

/// Asks for the counts.
pub struct GetRelayCounts;

impl Message for GetRelayCounts {
    type Result = RelayCounts;
}

/// The relay actor.
#[derive(Default)]
pub struct Relay {
    lines: HashMap<(u32, u32), (ClientId, SharedLine)>,
    routes: HashMap<(u32, u32), ClientId>,
    clients: HashMap<ClientId, Address<ToClient>>,
    counts: RelayCounts,
}

impl Relay {
    fn forward(&mut self, key: (u32, u32)) {
        let (Some((from, line)), Some(to)) = (self.lines.get(&key), self.routes.get(&key)) else {
            return;
        };
        if from == to {
            return; // the client that made it keeps its own copy
        }
        if let Some(r) = self.clients.get(to) {
            r.tell(ToClient::Line(line.clone()));
            self.counts.forwarded += 1;
        }
    }
}

impl Actor for Relay {
    type Context = Context<Self>;
}

impl Handler<RelayJoin> for Relay {
    type Result = ();
    fn handle(&mut self, msg: RelayJoin, _: &mut Context<Self>) {
        self.clients.insert(msg.client, msg.to);
    }
}

impl Handler<ToRelay> for Relay {
    type Result = ();
    fn handle(&mut self, msg: ToRelay, _: &mut Context<Self>) {
        match msg {
            ToRelay::Publish { client, line } => {
                let key = (line.frame, line.boundary);
                if self.lines.contains_key(&key) {
                    self.counts.duplicates += 1;
                    return;
                }
                self.counts.published += 1;
                self.lines.insert(key, (client, line));
                self.forward(key);
            }
            ToRelay::Route {
                frame,
                boundary,
                to,
            } => {
                let key = (frame, boundary);
                if self.routes.insert(key, to) != Some(to) {
                    self.forward(key);
                }
            }
        }
    }
}

impl Handler<GetRelayCounts> for Relay {
    type Result = MessageResult<GetRelayCounts>;
    fn handle(&mut self, _: GetRelayCounts, _: &mut Context<Self>) -> Self::Result {
        MessageResult(self.counts)
    }
}
