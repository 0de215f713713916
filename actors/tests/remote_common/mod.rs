//! Helpers shared by the loopback transport tests: configurations, a
//! listening server, and waits for events (never sleeps).
#![allow(dead_code)]

use std::time::Duration;

use radfarm_actors::layout::Rect;
use radfarm_actors::messages::{ClientId, PieceCounters, PieceId, PixelBlock, ToClient, ToServer};
use radfarm_actors::remote::{
    ActorName, ConnId, Directory, Envelope, Event, Listener, Mail, NodeId, Peer, Secret,
    TransportConfig, TransportError,
};
use tokio::sync::mpsc::Receiver;

/// The frame cap in these tests.
pub const CAP: usize = 1 << 20;

/// The actor a test client hosts.
pub const ME: ActorName = ActorName::Client(ClientId(1));

/// A node named `name` hosting `actors`, with a 1 MiB cap.
pub fn cfg(name: &str, secret: Option<&str>, actors: &[ActorName]) -> TransportConfig {
    let secret = secret.map(|s| Secret::new(s, "test").unwrap());
    let mut cfg = TransportConfig::new(NodeId::new(name), secret, Directory::of(actors.to_vec()));
    cfg.max_frame = CAP;
    // Long enough never to fire on a loaded machine: these tests are not
    // about heartbeats.
    cfg.heartbeat_timeout = Duration::from_secs(120);
    cfg
}

/// A client hosting [`ME`].
pub fn client_cfg(secret: Option<&str>) -> TransportConfig {
    cfg("worker", secret, &[ME])
}

/// A server hosting the server and relay actors, on a free loopback port.
pub async fn server(secret: Option<&str>) -> (Listener, Receiver<Event<Mail>>) {
    server_with(cfg(
        "server",
        secret,
        &[ActorName::Server, ActorName::Relay],
    ))
    .await
}

/// A server with `cfg`, on a free loopback port.
pub async fn server_with(cfg: TransportConfig) -> (Listener, Receiver<Event<Mail>>) {
    Listener::bind("127.0.0.1:0".parse().unwrap(), cfg, false)
        .await
        .unwrap()
}

/// The next event, failing (not hanging) if none comes in a minute.
pub async fn next(events: &mut Receiver<Event<Mail>>) -> Event<Mail> {
    tokio::time::timeout(Duration::from_secs(60), events.recv())
        .await
        .expect("no event within a minute")
        .expect("event channel closed")
}

/// The next event must be `Up`.
pub async fn expect_up(events: &mut Receiver<Event<Mail>>) -> Peer<Mail> {
    match next(events).await {
        Event::Up(peer) => peer,
        other => panic!("expected Up, got {other:?}"),
    }
}

/// The next event must be a message.
pub async fn expect_message(events: &mut Receiver<Event<Mail>>) -> (ConnId, Envelope<Mail>) {
    match next(events).await {
        Event::Message { conn, envelope } => (conn, envelope),
        other => panic!("expected a message, got {other:?}"),
    }
}

/// The next event must be `Down` of `want`; returns why.
pub async fn expect_down(events: &mut Receiver<Event<Mail>>, want: ConnId) -> TransportError {
    match next(events).await {
        Event::Down { conn, error, .. } if conn == want => error,
        other => panic!("expected Down of {want:?}, got {other:?}"),
    }
}

/// The next event must be a refused handshake; returns why.
pub async fn expect_refused(events: &mut Receiver<Event<Mail>>) -> TransportError {
    match next(events).await {
        Event::Refused { error, .. } => error,
        other => panic!("expected Refused, got {other:?}"),
    }
}

/// A small message for the server.
pub fn want(n: u32) -> Envelope<Mail> {
    Envelope {
        to: ActorName::Server,
        body: Mail::Server(ToServer::Want {
            client: ClientId(1),
            n,
        }),
    }
}

/// A finished piece with a 128 × 133 pixel block (204 288 bytes of pixels).
pub fn done_block() -> Envelope<Mail> {
    let rect = Rect {
        x0: 0,
        y0: 0,
        x1: 128,
        y1: 133,
    };
    let rgb: Vec<[f32; 3]> = (0..128 * 133).map(|i| [i as f32, 0.5, -1.0]).collect();
    Envelope {
        to: ActorName::Server,
        body: Mail::Server(ToServer::Done {
            client: ClientId(1),
            piece: PieceId(9),
            pixels: PixelBlock::from_rgb(rect, &rgb),
            counters: PieceCounters::default(),
        }),
    }
}

/// A healthy client's round trip: a message up, a message down.
pub async fn round_trip(
    server_events: &mut Receiver<Event<Mail>>,
    server_side: &Peer<Mail>,
    client: &Peer<Mail>,
    client_events: &mut Receiver<Event<Mail>>,
    n: u32,
) {
    client.send(&want(n)).await.unwrap();
    let (conn, got) = expect_message(server_events).await;
    assert_eq!((conn, got), (server_side.conn(), want(n)));
    let down = Envelope {
        to: ME,
        body: Mail::Client(ToClient::Revoke(vec![PieceId(n as u64)])),
    };
    server_side.send(&down).await.unwrap();
    assert_eq!(expect_message(client_events).await.1, down);
}
