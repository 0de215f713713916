//! Bad input on loopback (issue 7): random bytes, a truncated frame, an
//! oversized length prefix, a valid frame with a garbage payload, a frame for
//! an unknown actor, and garbage in place of a handshake. Each closes the
//! connection it came on, with a `Down` (or `Refused`) naming the cause,
//! while a healthy connection on the same listener keeps exchanging
//! messages, the listener keeps admitting, and nothing panics.

mod remote_common;

use std::sync::atomic::{AtomicUsize, Ordering};

use bytes::{BufMut, BytesMut};
use futures::{SinkExt, StreamExt};
use radfarm_actors::messages::{ClientId, ToClient};
use radfarm_actors::remote::frame::{decode, encode_message, FrameCodec, Wire};
use radfarm_actors::remote::handshake::client_handshake;
use radfarm_actors::remote::{
    connect, ActorName, ConnId, Envelope, Event, Mail, Peer, TransportError,
};
use rand::{RngCore, SeedableRng};
use remote_common::*;
use tokio::io::{AsyncReadExt, AsyncWriteExt};
use tokio::net::TcpStream;
use tokio::sync::mpsc::Receiver;
use tokio_util::codec::Framed;

static PANICS: AtomicUsize = AtomicUsize::new(0);

type Events = Receiver<Event<Mail>>;

/// A client admitted by a real handshake, left as a raw frame stream.
async fn admitted(
    addr: std::net::SocketAddr,
    events: &mut Events,
) -> (Framed<TcpStream, FrameCodec>, ConnId) {
    let stream = TcpStream::connect(addr).await.unwrap();
    let mut framed = Framed::new(stream, FrameCodec::new(CAP));
    client_handshake::<_, Mail>(&mut framed, &client_cfg(Some("k")))
        .await
        .unwrap();
    (framed, expect_up(events).await.conn())
}

/// Writes `bytes` raw after the handshake, then ends the stream.
async fn send_raw(addr: std::net::SocketAddr, events: &mut Events, bytes: &[u8]) -> TransportError {
    let (framed, conn) = admitted(addr, events).await;
    let mut stream = framed.into_inner();
    stream.write_all(bytes).await.unwrap();
    stream.shutdown().await.unwrap();
    let error = expect_down(events, conn).await;
    // The server has closed its end: reading reaches the end (or a reset,
    // when it closed with our bytes unread).
    let mut rest = Vec::new();
    if let Err(e) = stream.read_to_end(&mut rest).await {
        assert_eq!(e.kind(), std::io::ErrorKind::ConnectionReset, "{e}");
    }
    error
}

fn prefixed(len: u32, body: &[u8]) -> Vec<u8> {
    let mut b = BytesMut::new();
    b.put_u32(len);
    b.put_slice(body);
    b.to_vec()
}

/// The healthy connection still works both ways.
struct Healthy {
    server_side: Peer<Mail>,
    client: Peer<Mail>,
    events: Events,
    n: u32,
}

impl Healthy {
    async fn check(&mut self, server_events: &mut Events) {
        self.n += 1;
        let (s, c, e) = (&self.server_side, &self.client, &mut self.events);
        round_trip(server_events, s, c, e, self.n).await;
    }
}

#[tokio::test]
async fn bad_input_closes_only_its_own_connection() {
    let default_hook = std::panic::take_hook();
    std::panic::set_hook(Box::new(move |info| {
        PANICS.fetch_add(1, Ordering::SeqCst);
        default_hook(info)
    }));
    let (listener, mut events) = server(Some("k")).await;
    let addr = listener.local_addr();
    let (client, client_events) = connect::<Mail>(addr, &client_cfg(Some("k"))).await.unwrap();
    let server_side = expect_up(&mut events).await;
    let mut healthy = Healthy {
        server_side,
        client,
        events: client_events,
        n: 0,
    };
    healthy.check(&mut events).await;

    // Random bytes after the handshake: the first four read as a length.
    let mut noise = vec![0u8; 4096];
    rand_pcg::Pcg64::seed_from_u64(7).fill_bytes(&mut noise);
    let err = send_raw(addr, &mut events, &noise).await;
    assert!(
        matches!(
            err,
            TransportError::FrameTooLarge { .. }
                | TransportError::Decode(_)
                | TransportError::Truncated { .. }
        ),
        "{err}"
    );
    healthy.check(&mut events).await;

    // A frame announcing 100 bytes, of which 10 arrive.
    let err = send_raw(addr, &mut events, &prefixed(100, &[7; 10])).await;
    assert_eq!(
        err.to_string(),
        "connection closed inside a frame (10 bytes of it unread)"
    );
    healthy.check(&mut events).await;

    // Length prefixes just over the cap and at the u32 maximum.
    for len in [CAP as u32 + 1, u32::MAX] {
        let err = send_raw(addr, &mut events, &prefixed(len, b"xyz")).await;
        assert_eq!(
            err.to_string(),
            format!("frame of {len} bytes exceeds the cap of {CAP} bytes")
        );
        healthy.check(&mut events).await;
    }

    // Valid frames whose payloads are not messages: a byte MessagePack never
    // uses, a well-formed value of the wrong shape, a message with junk after.
    let mut trailing = encode_message(&want(1)).unwrap().to_vec();
    trailing.push(0);
    let payloads: [&[u8]; 3] = [
        &[0xc1, 0xc1, 0xc1],
        &[0xa5, b'h', b'e', b'l', b'l', b'o'],
        &trailing,
    ];
    for payload in payloads {
        let err = send_raw(addr, &mut events, &prefixed(payload.len() as u32, payload)).await;
        assert!(matches!(err, TransportError::Decode(_)), "{err}");
        assert!(
            err.to_string().starts_with("undecodable message: "),
            "{err}"
        );
        healthy.check(&mut events).await;
    }

    unknown_actor_is_refused_and_told(addr, &mut events).await;
    healthy.check(&mut events).await;
    garbage_instead_of_a_handshake(addr, &mut events).await;
    healthy.check(&mut events).await;

    // The listener still admits newcomers.
    let (late, mut late_events) = connect::<Mail>(addr, &client_cfg(Some("k"))).await.unwrap();
    let late_server = expect_up(&mut events).await;
    round_trip(&mut events, &late_server, &late, &mut late_events, 99).await;
    healthy.check(&mut events).await;
    assert_eq!(PANICS.load(Ordering::SeqCst), 0, "something panicked");
}

/// A message for an actor the server does not host closes the connection,
/// and the sender is told why before it closes.
async fn unknown_actor_is_refused_and_told(addr: std::net::SocketAddr, events: &mut Events) {
    let (mut framed, conn) = admitted(addr, events).await;
    let stray = Envelope {
        to: ActorName::Client(ClientId(99)),
        body: Mail::Client(ToClient::Drain),
    };
    framed.send(encode_message(&stray).unwrap()).await.unwrap();
    let err = expect_down(events, conn).await;
    let text = "message for unknown actor Client(ClientId(99))";
    assert_eq!(err.to_string(), text);
    let mut told = None;
    while let Some(Ok(frame)) = framed.next().await {
        match decode::<Mail>(&frame).unwrap() {
            Wire::Heartbeat => {}
            Wire::Refused { reason } => told = Some(reason),
            other => panic!("unexpected {}", other.kind()),
        }
    }
    assert_eq!(told.as_deref(), Some(text));
}

/// Garbage where the handshake answer belongs: refused, nothing admitted.
async fn garbage_instead_of_a_handshake(addr: std::net::SocketAddr, events: &mut Events) {
    let mut noise = vec![0u8; 512];
    rand_pcg::Pcg64::seed_from_u64(11).fill_bytes(&mut noise);
    let mut stream = TcpStream::connect(addr).await.unwrap();
    stream.write_all(&noise).await.unwrap();
    let err = expect_refused(events).await;
    assert!(
        matches!(
            err,
            TransportError::FrameTooLarge { .. } | TransportError::Decode(_)
        ),
        "{err}"
    );
    // A message before the handshake is a protocol violation.
    let stream = TcpStream::connect(addr).await.unwrap();
    let mut framed = Framed::new(stream, FrameCodec::new(CAP));
    framed
        .send(encode_message(&want(1)).unwrap())
        .await
        .unwrap();
    let err = expect_refused(events).await;
    assert_eq!(
        err.to_string(),
        "protocol violation: expected Answer, got Message"
    );
}
