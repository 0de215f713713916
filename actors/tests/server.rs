//! The server driven by hand-made clients (probes that forward what they
//! receive to the test): a client that falls silent is lost, its piece is
//! handed to another, and its late result is refused without touching the
//! image; a bad protocol version is refused at admission.

mod common;

use std::time::Duration;

use actix::prelude::*;
use common::Probe;
use radfarm_actors::layout::uniform_bars;
use radfarm_actors::messages::{Hello, ToClient, ToServer, PROTOCOL_VERSION};
use radfarm_actors::server::{Admit, Server, ServerConfig};
use radfarm_actors::{
    ClientId, ClientStats, Job, JobError, Piece, PieceCounters, PieceId, PixelBlock,
    StrategyConfig, WindowOrder,
};
use tokio::sync::mpsc::{unbounded_channel, UnboundedReceiver};

fn job() -> Job {
    let strategy = StrategyConfig::Window {
        windows: 4,
        order: WindowOrder::Forward,
    };
    Job {
        frames: 1,
        width: 8,
        height: 8,
        bars: uniform_bars(8, 2),
        strategy,
    }
}

async fn admit(
    server: &Addr<Server>,
    version: u32,
) -> (Result<ClientId, JobError>, UnboundedReceiver<ToClient>) {
    let (tx, rx) = unbounded_channel();
    let to = Probe(tx).start().recipient();
    let hello = Hello {
        version,
        name: "probe".into(),
        threads: 1,
    };
    (
        server
            .send(Admit {
                hello,
                slots: 1,
                to: to.into(),
            })
            .await
            .unwrap(),
        rx,
    )
}

async fn next_assign(rx: &mut UnboundedReceiver<ToClient>) -> Vec<Piece> {
    loop {
        match rx.recv().await.expect("server alive") {
            ToClient::Assign(p) => return p,
            _ => continue,
        }
    }
}

fn done(client: ClientId, piece: &Piece, value: f32) -> ToServer {
    let pixels = PixelBlock::from_rgb(piece.rect, &vec![[value; 3]; piece.rect.area() as usize]);
    ToServer::Done {
        client,
        piece: piece.id,
        pixels,
        counters: PieceCounters::default(),
    }
}

#[actix_rt::test]
async fn a_silent_client_is_lost_and_its_late_result_refused() {
    tokio::time::pause();
    let cfg = ServerConfig {
        heartbeat_timeout: Duration::from_secs(3),
        tick: Duration::from_secs(1),
        start_after: 2,
    };
    let handle = Server::start(&job(), cfg).unwrap();
    let server = handle.server.clone();
    let (a, mut a_rx) = admit(&server, PROTOCOL_VERSION).await;
    let (b, mut b_rx) = admit(&server, PROTOCOL_VERSION).await;
    let (a, b) = (a.unwrap(), b.unwrap());
    let a_piece = next_assign(&mut a_rx).await.remove(0);
    let b_piece = next_assign(&mut b_rx).await.remove(0);
    assert_eq!((a_piece.id, b_piece.id), (PieceId(0), PieceId(1)));
    // b keeps beating, a says nothing for 5 s.
    for _ in 0..5 {
        server.do_send(ToServer::Heartbeat { client: b });
        tokio::time::advance(Duration::from_secs(1)).await;
    }
    server.do_send(done(b, &b_piece, 1.0));
    server.do_send(ToServer::Want { client: b, n: 1 });
    let again = next_assign(&mut b_rx).await;
    assert_eq!(again[0].id, PieceId(0), "a's piece goes to b first");
    server.do_send(done(a, &a_piece, -9.0)); // late: refused
    server.do_send(done(b, &again[0], 2.0));
    for id in 2..4 {
        server.do_send(ToServer::Want { client: b, n: 1 });
        let p = next_assign(&mut b_rx).await.remove(0);
        assert_eq!(p.id, PieceId(id));
        server.do_send(done(b, &p, 3.0));
    }
    loop {
        match b_rx.recv().await.unwrap() {
            ToClient::Drain => server.do_send(ToServer::Drained {
                client: b,
                batches: 0,
            }),
            ToClient::Shutdown => break,
            _ => {}
        }
    }
    server.do_send(ToServer::Bye {
        client: b,
        stats: ClientStats::default(),
    });
    let out = handle.done.await.unwrap().unwrap();
    assert_eq!(out.stats.lost_clients, 1);
    assert_eq!(out.stats.late_results, 1);
    assert_eq!(
        out.frames[0].get(0, 0),
        [2.0; 3],
        "b's redo of window 0, not a's late one"
    );
    assert_eq!(out.frames[0].get(7, 0), [1.0; 3]);
    assert_eq!(out.frames[0].get(7, 7), [3.0; 3]);
    assert_eq!(
        out.assignments,
        vec![(0, 0), (1, 1), (1, 0), (1, 2), (1, 3)]
    );
}

#[actix_rt::test]
async fn a_client_of_another_protocol_is_refused() {
    let handle = Server::start(&job(), ServerConfig::default()).unwrap();
    let (r, _rx) = admit(&handle.server, PROTOCOL_VERSION + 1).await;
    assert_eq!(
        r.unwrap_err().to_string(),
        format!(
            "client \"probe\" speaks protocol {}, this server {}",
            PROTOCOL_VERSION + 1,
            PROTOCOL_VERSION
        )
    );
}

#[actix_rt::test]
async fn a_result_of_the_wrong_size_is_refused() {
    tokio::time::pause();
    let cfg = ServerConfig {
        start_after: 1,
        ..ServerConfig::default()
    };
    let handle = Server::start(&job(), cfg).unwrap();
    let (a, mut rx) = admit(&handle.server, PROTOCOL_VERSION).await;
    let a = a.unwrap();
    let mut p = next_assign(&mut rx).await.remove(0);
    p.rect.x1 += 1;
    handle.server.do_send(done(a, &p, 1.0));
    handle.server.do_send(ToServer::Want { client: a, n: 1 });
    let next = next_assign(&mut rx).await;
    assert_eq!(
        next[0].id,
        PieceId(1),
        "the piece is still a's, nothing was written"
    );
}
