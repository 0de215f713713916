//! The actors across a loopback connection (issue 7): the same messages
//! through a local and a remote [`Address`] give the same answers; a
//! connection that speaks for another client is closed and its client lost
//! at once; whole jobs run with one client in process and two remote
//! workers (`run_worker`, the same `Client` actor) and every pixel comes
//! out right, scanbar lines relayed and ambient batches forwarded through
//! the server.

mod common;

use std::net::SocketAddr;
use std::sync::Arc;
use std::time::Duration;

use actix::prelude::*;
use common::{pixel, random_costs, renderers, Probe, Tally};
use radfarm_actors::layout::uniform_bars;
use radfarm_actors::messages::{Hello, ToClient, ToServer, PROTOCOL_VERSION};
use radfarm_actors::remote::{
    connect, serve, ActorName, Address, Directory, Event, Link, Mail, NodeId, ServeConfig, Serving,
    TransportConfig, WorkerConfig,
};
use radfarm_actors::server::{Admit, GetStatus, Server, ServerConfig, ServerHandle};
use radfarm_actors::{Blob, ClientConfig, ClientId, Job, LocalJob, StrategyConfig, WindowOrder};
use tokio::sync::mpsc::unbounded_channel;

const T: Duration = Duration::from_secs(60);

fn transport(name: &str, actors: Directory) -> TransportConfig {
    let mut cfg = TransportConfig::new(NodeId::new(name), None, actors);
    cfg.heartbeat_timeout = Duration::from_secs(120);
    cfg.queue = 4096;
    cfg
}

fn runtime() -> tokio::runtime::Runtime {
    tokio::runtime::Builder::new_multi_thread()
        .worker_threads(1)
        .enable_all()
        .build()
        .unwrap()
}

async fn listen(rt: &tokio::runtime::Runtime, h: &ServerHandle, local: u32) -> Serving {
    let cfg = ServeConfig {
        transport: transport("server", Directory::default()),
        listen: "127.0.0.1:0".parse::<SocketAddr>().unwrap(),
        insecure: false,
        setup: Blob(b"the setup".to_vec()),
        local_clients: local,
        notice: Arc::new(|_| {}),
    };
    serve(rt.handle(), cfg, h.server.clone(), h.relay.clone())
        .await
        .unwrap()
}

fn window_job(width: u32, windows: u32) -> Job {
    Job {
        frames: 1,
        width,
        height: width,
        bars: uniform_bars(width, 4),
        strategy: StrategyConfig::Window {
            windows,
            order: WindowOrder::Forward,
        },
    }
}

#[actix_rt::test]
async fn local_and_remote_addresses_give_the_same_answers() {
    let rt = runtime();
    let cfg = ServerConfig {
        start_after: 2,
        ..ServerConfig::default()
    };
    let h = Server::start(&window_job(8, 4), cfg).unwrap();
    let serving = listen(&rt, &h, 1).await;
    let addr = serving.addr;
    let t = transport("test-worker", Directory::worker());
    let (peer, mut events) = rt
        .spawn(async move { connect::<Mail>(addr, &t).await })
        .await
        .unwrap()
        .unwrap();
    let link = Link::new(peer);
    let (mail_tx, mut mail) = unbounded_channel();
    let router = link.clone();
    let (down_tx, down) = tokio::sync::oneshot::channel();
    rt.spawn(async move {
        while let Some(e) = events.recv().await {
            match e {
                Event::Message { envelope, .. } => match envelope.body {
                    Mail::Reply { id, body } => assert!(router.resolve(id, body)),
                    Mail::Client(m) => mail_tx.send(m).unwrap(),
                    other => panic!("unexpected {other:?}"),
                },
                Event::Down { error, .. } => {
                    let _ = down_tx.send(error.to_string());
                    break;
                }
                _ => {}
            }
        }
    });
    let status_here: Address<GetStatus> = h.server.clone().into();
    let status_there: Address<GetStatus> = Address::Remote {
        link: link.clone(),
        actor: ActorName::Server,
    };
    let before = status_here.ask(GetStatus, T).await.unwrap();
    assert_eq!(before, status_there.ask(GetStatus, T).await.unwrap());
    assert_eq!((before.admitted, before.started), (0, false));
    let setup: Blob = link.ask(ActorName::Node, Mail::Setup, T).await.unwrap();
    assert_eq!(setup.0, b"the setup");

    // One client joins here, one there; each is welcomed, then served.
    let (tx, mut here) = unbounded_channel();
    let hello = Hello {
        version: PROTOCOL_VERSION,
        name: "probe".into(),
        threads: 1,
    };
    let to = Address::Local(Probe(tx).start().recipient());
    let admit = Admit {
        hello: hello.clone(),
        slots: 1,
        to,
    };
    assert_eq!(h.server.send(admit).await.unwrap().unwrap(), ClientId(0));
    let join = Mail::Join { hello, slots: 1 };
    let joined: Result<ClientId, String> = link.ask(ActorName::Server, join, T).await.unwrap();
    assert_eq!(joined, Ok(ClientId(1)));
    for (rx, id) in [(&mut here, 0), (&mut mail, 1)] {
        assert_eq!(
            rx.recv().await,
            Some(ToClient::Welcome {
                client: ClientId(id)
            })
        );
        match rx.recv().await {
            Some(ToClient::Assign(p)) => assert_eq!(p.len(), 1),
            other => panic!("client {id}: expected Assign, got {other:?}"),
        }
    }
    let during = status_here.ask(GetStatus, T).await.unwrap();
    assert_eq!(during, status_there.ask(GetStatus, T).await.unwrap());
    assert_eq!((during.admitted, during.live, during.started), (2, 2, true));

    // The same message both ways: handled, answered with ().
    let server_here: Address<ToServer> = h.server.clone().into();
    let server_there: Address<ToServer> = Address::Remote {
        link: link.clone(),
        actor: ActorName::Server,
    };
    let beat = |c| ToServer::Heartbeat {
        client: ClientId(c),
    };
    assert_eq!(server_here.ask(beat(0), T).await.unwrap(), ());
    assert_eq!(server_there.ask(beat(1), T).await.unwrap(), ());

    // Speaking for another client closes the connection and loses its own
    // client at once; the local one stays.
    server_there.tell(beat(0));
    let why = tokio::time::timeout(T, down).await.unwrap().unwrap();
    assert!(why.contains("protocol violation"), "{why}");
    let after = loop {
        let s = status_here.ask(GetStatus, T).await.unwrap();
        if s.live < 2 {
            break s;
        }
    };
    assert_eq!((after.admitted, after.live), (2, 1));
    assert!(server_there.ask(beat(1), T).await.is_err());
    drop(serving);
    rt.shutdown_background();
}

/// Runs a job with one local client and two remote workers; checks every
/// pixel and that each client rendered and reported.
async fn one_local_two_remote(job: Job, width: u32, ambient: bool) {
    let rt = runtime();
    let cost = random_costs(width, width, 7, 3);
    let tally = Arc::new(Tally::default());
    let mut synths = renderers(3, width, &cost, &tally);
    let local = vec![Arc::new(synths.remove(0))];
    let cfg = ServerConfig {
        start_after: 3,
        ..ServerConfig::default()
    };
    let client = ClientConfig::default();
    let started = LocalJob::start(&job, cfg, local, &client).unwrap();
    let serving = listen(&rt, &started.handle, 1).await;
    let addr = serving.addr.to_string();
    let workers: Vec<_> = synths
        .into_iter()
        .enumerate()
        .map(|(i, synth)| {
            let addr = addr.clone();
            std::thread::spawn(move || {
                let t = transport(&format!("w{i}"), Directory::worker());
                let cfg = WorkerConfig::new(t, ClientConfig::default());
                let mut synth = Some(synth);
                let make = move |setup: &[u8]| {
                    assert_eq!(setup, b"the setup");
                    Ok::<_, String>(Arc::new(synth.take().expect("one setup")))
                };
                radfarm_actors::remote::run_worker(&addr, cfg, make, |_| {})
            })
        })
        .collect();
    let out = started.finish().await.unwrap();
    for w in workers {
        assert_eq!(w.join().unwrap().unwrap().connections, 1);
    }
    let f = &out.frames[0];
    for y in 0..width {
        for x in 0..width {
            assert_eq!(f.get(x, y), pixel(0, x, y), "pixel ({x}, {y})");
        }
    }
    assert_eq!(out.stats.clients.len(), 3);
    assert!(
        out.stats.clients.iter().all(|c| c.pieces > 0),
        "{:?}",
        out.stats
    );
    if ambient {
        let received: u64 = out.stats.clients.iter().map(|c| c.ambient_received).sum();
        assert!(received > 0, "no ambient record crossed: {:?}", out.stats);
    }
    drop(serving);
    rt.shutdown_background();
}

#[actix_rt::test]
async fn remote_workers_render_windows() {
    one_local_two_remote(window_job(32, 16), 32, true).await;
}

#[actix_rt::test]
async fn remote_workers_relay_scanbar_lines() {
    let job = Job {
        strategy: StrategyConfig::Scanbar,
        ..window_job(32, 1)
    };
    one_local_two_remote(job, 32, false).await;
}

#[test]
fn a_worker_gives_up_after_its_bounded_retries() {
    // A port nobody listens on: bound, then closed.
    let addr = std::net::TcpListener::bind("127.0.0.1:0")
        .unwrap()
        .local_addr()
        .unwrap()
        .to_string();
    let mut cfg = WorkerConfig::new(
        transport("lonely", Directory::worker()),
        ClientConfig::default(),
    );
    cfg.retries = 3;
    cfg.backoff = Duration::from_millis(5);
    let tries = std::sync::Mutex::new(0);
    let make = |_: &[u8]| -> Result<Arc<common::Synth>, String> { panic!("no setup") };
    let err = radfarm_actors::remote::run_worker(&addr, cfg, make, |_| {
        *tries.lock().unwrap() += 1;
    })
    .unwrap_err();
    let text = err.to_string();
    assert!(
        text.starts_with(&format!(
            "cannot reach the server at {addr} after 4 tries: "
        )),
        "{text}"
    );
    // One notice per failed dial that is tried again: no more dials than that.
    assert_eq!(*tries.lock().unwrap(), 3);
}
