//! Transport bench on loopback (issue 7): round-trip latency and echoed
//! messages per second for small messages and for 200 KB pixel blocks (one
//! MessagePack binary value each), through the real handshake, framing and
//! heartbeats. Run with
//! `cargo run -p radfarm-actors --release --example transport [scale]`
//! (`scale` multiplies the message counts; default 1).

use std::collections::HashMap;
use std::time::{Duration, Instant};

use radfarm_actors::layout::Rect;
use radfarm_actors::messages::{ClientId, PieceCounters, PieceId, PixelBlock, ToServer};
use radfarm_actors::remote::{
    connect, ActorName, Directory, Envelope, Event, Listener, Mail, NodeId, Peer, Secret,
    TransportConfig,
};
use tokio::sync::mpsc::Receiver;

const CLIENT: ActorName = ActorName::Client(ClientId(1));

fn config(name: &str, actor: ActorName) -> TransportConfig {
    let secret = Secret::new("bench", "bench").unwrap();
    TransportConfig::new(NodeId::new(name), Some(secret), Directory::of([actor]))
}

/// Sends every message back to the connection it came on.
async fn echo(mut events: Receiver<Event<Mail>>) {
    let mut peers: HashMap<_, Peer<Mail>> = HashMap::new();
    while let Some(event) = events.recv().await {
        match event {
            Event::Up(peer) => {
                peers.insert(peer.conn(), peer);
            }
            Event::Message { conn, envelope } => {
                let back = Envelope {
                    to: CLIENT,
                    body: envelope.body,
                };
                if let Some(peer) = peers.get(&conn) {
                    let _ = peer.send(&back).await;
                }
            }
            Event::Down { conn, .. } => {
                peers.remove(&conn);
            }
            Event::Refused { .. } => {}
        }
    }
}

async fn reply(events: &mut Receiver<Event<Mail>>) {
    match events.recv().await {
        Some(Event::Message { .. }) => {}
        other => panic!("expected an echo, got {other:?}"),
    }
}

/// `n` sequential round trips: median, 99th percentile and mean.
async fn latency(
    peer: &Peer<Mail>,
    events: &mut Receiver<Event<Mail>>,
    msg: &Envelope<Mail>,
    n: usize,
) -> (Duration, Duration, Duration) {
    let mut rtt = Vec::with_capacity(n);
    for _ in 0..n {
        let t = Instant::now();
        peer.send(msg).await.unwrap();
        reply(events).await;
        rtt.push(t.elapsed());
    }
    rtt.sort();
    let mean = rtt.iter().sum::<Duration>() / n as u32;
    (rtt[n / 2], rtt[n * 99 / 100], mean)
}

/// `n` messages sent without waiting, all echoes received: messages per second.
async fn throughput(
    peer: &Peer<Mail>,
    events: &mut Receiver<Event<Mail>>,
    msg: &Envelope<Mail>,
    n: usize,
) -> f64 {
    let t = Instant::now();
    let sender = {
        let (peer, msg) = (peer.clone(), msg.clone());
        tokio::spawn(async move {
            for _ in 0..n {
                peer.send(&msg).await.unwrap();
            }
        })
    };
    for _ in 0..n {
        reply(events).await;
    }
    sender.await.unwrap();
    n as f64 / t.elapsed().as_secs_f64()
}

fn block() -> Envelope<Mail> {
    let rect = Rect {
        x0: 0,
        y0: 0,
        x1: 128,
        y1: 133,
    };
    let rgb: Vec<[f32; 3]> = (0..128 * 133).map(|i| [i as f32, 0.25, 1.0]).collect();
    Envelope {
        to: ActorName::Server,
        body: Mail::Server(ToServer::Done {
            client: ClientId(1),
            piece: PieceId(1),
            pixels: PixelBlock::from_rgb(rect, &rgb),
            counters: PieceCounters::default(),
        }),
    }
}

#[tokio::main(flavor = "multi_thread", worker_threads = 2)]
async fn main() {
    let scale: usize = std::env::args()
        .nth(1)
        .and_then(|a| a.parse().ok())
        .unwrap_or(1);
    let server = config("bench-server", ActorName::Server);
    let (listener, server_events) = Listener::bind("127.0.0.1:0".parse().unwrap(), server, false)
        .await
        .unwrap();
    tokio::spawn(echo(server_events));
    let client = config("bench-client", CLIENT);
    let (peer, mut events) = connect::<Mail>(listener.local_addr(), &client)
        .await
        .unwrap();

    let small = Envelope {
        to: ActorName::Server,
        body: Mail::Server(ToServer::Want {
            client: ClientId(1),
            n: 4,
        }),
    };
    let big = block();
    let cases = [
        ("small", &small, 5000 * scale, 50_000 * scale),
        ("200 KB block", &big, 500 * scale, 2000 * scale),
    ];
    println!("message         bytes    rtt median    rtt p99   rtt mean   echoed msg/s     MB/s");
    for (name, msg, n_rtt, n_tp) in cases {
        let bytes = radfarm_actors::remote::encode_message(msg).unwrap().len();
        let (median, p99, mean) = latency(&peer, &mut events, msg, n_rtt).await;
        let rate = throughput(&peer, &mut events, msg, n_tp).await;
        println!(
            "{name:<12} {bytes:>8} {:>10.1?} {:>10.1?} {:>10.1?} {rate:>14.0} {:>8.1}",
            median,
            p99,
            mean,
            rate * bytes as f64 / 1e6
        );
    }
}
