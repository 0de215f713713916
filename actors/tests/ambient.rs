//! The ambient-store alone: it batches its client's records, never inserts a
//! batch twice or its own batch at all, drops undecodable batches, and
//! finishes only when every accepted record is in the renderer.

mod common;

use std::sync::Arc;

use actix::prelude::*;
use common::{random_costs, renderers, Amb, Tally};
use radfarm_actors::ambient::{AmbientStore, Drain, Finish, Flush, Incoming};
use radfarm_actors::messages::ToServer;
use radfarm_actors::worker::LocalRecords;
use radfarm_actors::{AmbientBatch, Blob, ClientId};
use tokio::sync::mpsc::{unbounded_channel, UnboundedSender};

struct Probe(UnboundedSender<ToServer>);

impl Actor for Probe {
    type Context = Context<Self>;
}

impl Handler<ToServer> for Probe {
    type Result = ();
    fn handle(&mut self, msg: ToServer, _: &mut Context<Self>) {
        let _ = self.0.send(msg);
    }
}

fn amb(origin: u32, n: u64) -> Amb {
    Amb { origin, n }
}

fn batch(origin: u32, seq: u64, records: &[Amb]) -> AmbientBatch {
    let payload = Blob(rmp_serde::to_vec(records).unwrap());
    AmbientBatch {
        origin: ClientId(origin),
        seq,
        count: records.len() as u32,
        payload,
    }
}

#[actix_rt::test]
async fn batches_out_and_inserts_each_foreign_batch_once() {
    let tally = Arc::new(Tally::default());
    let r = Arc::new(renderers(1, 4, &random_costs(4, 4, 1, 2), &tally).remove(0));
    let (tx, mut rx) = unbounded_channel();
    let server = Probe(tx).start().recipient();
    let store = AmbientStore::new(ClientId(0), r, server.into(), 2).start();

    store.do_send(LocalRecords(vec![amb(0, 1)]));
    store.do_send(LocalRecords(vec![amb(0, 2), amb(0, 3)]));
    store.do_send(LocalRecords(vec![amb(0, 4)]));
    store.do_send(Flush);
    store.do_send(Flush);
    store.do_send(Drain);
    let mut out = Vec::new();
    loop {
        match rx.recv().await.unwrap() {
            ToServer::Ambient(b) => out.push(b),
            ToServer::Drained { client, batches } => {
                assert_eq!((client, batches), (ClientId(0), 2));
                break;
            }
            other => panic!("unexpected {other:?}"),
        }
    }
    assert_eq!(
        out,
        vec![
            batch(0, 0, &[amb(0, 1), amb(0, 2), amb(0, 3)]),
            batch(0, 1, &[amb(0, 4)])
        ]
    );

    let b1 = batch(1, 0, &[amb(1, 1), amb(1, 2)]);
    store.do_send(Incoming(b1.clone()));
    store.do_send(Incoming(b1));
    store.do_send(Incoming(batch(2, 0, &[amb(2, 1)])));
    store.do_send(Incoming(batch(1, 1, &[amb(1, 3)])));
    store.do_send(Incoming(batch(0, 7, &[amb(0, 9)])));
    let mut bad = batch(3, 0, &[amb(3, 1)]);
    bad.payload.0.truncate(3);
    store.do_send(Incoming(bad));
    store.do_send(Incoming(AmbientBatch {
        count: 5,
        ..batch(4, 0, &[amb(4, 1)])
    }));
    let counts = store.send(Finish).await.unwrap();
    assert_eq!(counts.sent, 4);
    assert_eq!(counts.received, 4);
    assert_eq!(counts.duplicates, 1);
    assert_eq!(counts.invalid, 2);
    let added = tally.added.lock();
    let mut got: Vec<(u32, u64)> = added
        .iter()
        .map(|((_, a), &n)| {
            assert_eq!(n, 1);
            (a.origin, a.n)
        })
        .collect();
    got.sort();
    assert_eq!(got, vec![(1, 1), (1, 2), (1, 3), (2, 1)]);
}
