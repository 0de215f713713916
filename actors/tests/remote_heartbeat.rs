//! Heartbeats both ways (issue 7): a connection whose peer keeps talking
//! stays up indefinitely, and a peer silent past the timeout is reported
//! down, on either side, at the timeout; silence means no byte at all, so a
//! large frame arriving slowly is not silence. Runs on tokio's paused clock over an
//! in-memory pipe, so the times are exact and nothing sleeps for real.

use std::time::Duration;

use futures::SinkExt;
use radfarm_actors::layout::Rect;
use radfarm_actors::messages::{ClientId, PieceCounters, PieceId, PixelBlock, ToServer};
use radfarm_actors::remote::frame::{encode, encode_message, FrameCodec, Wire};
use radfarm_actors::remote::handshake::{client_handshake, server_handshake};
use radfarm_actors::remote::{
    accept_stream, connect_stream, ActorName, Directory, Envelope, Event, Mail, NodeId, Secret,
    TransportConfig, TransportError,
};
use tokio::io::{AsyncWriteExt, DuplexStream};
use tokio::sync::mpsc::Receiver;
use tokio::time::Instant;
use tokio_util::codec::Framed;

const TIMEOUT: Duration = Duration::from_secs(3);

fn cfg(name: &str, actor: ActorName) -> TransportConfig {
    let secret = Secret::new("heartbeat-test", "test").unwrap();
    let mut cfg = TransportConfig::new(NodeId::new(name), Some(secret), Directory::of([actor]));
    cfg.heartbeat_interval = Duration::from_millis(500);
    cfg.heartbeat_timeout = TIMEOUT;
    cfg
}

fn server_cfg() -> TransportConfig {
    cfg("server", ActorName::Server)
}

fn client_cfg() -> TransportConfig {
    cfg("worker", ActorName::Client(ClientId(1)))
}

/// The first event must be `Up`; returns when it came.
async fn expect_up(events: &mut Receiver<Event<Mail>>) -> Instant {
    match events.recv().await {
        Some(Event::Up(_)) => Instant::now(),
        other => panic!("expected Up, got {other:?}"),
    }
}

/// The next event must be a heartbeat-timeout `Down`; returns its time.
async fn expect_timeout(events: &mut Receiver<Event<Mail>>) -> Instant {
    match events.recv().await {
        Some(Event::Down {
            error: TransportError::HeartbeatTimeout(t),
            ..
        }) => {
            assert_eq!(t, TIMEOUT);
            Instant::now()
        }
        other => panic!("expected a heartbeat timeout, got {other:?}"),
    }
}

fn assert_at_timeout(from: Instant, at: Instant) {
    let silent = at - from;
    assert!(
        silent >= TIMEOUT && silent <= TIMEOUT + Duration::from_millis(5),
        "down after {silent:?}, timeout {TIMEOUT:?}"
    );
}

#[tokio::test(start_paused = true)]
async fn talking_peers_stay_up_for_a_minute() {
    let (a, b) = tokio::io::duplex(1 << 16);
    let (tx, mut server_events) = tokio::sync::mpsc::channel(16);
    let scfg = server_cfg();
    let ccfg = client_cfg();
    let (accepted, dialed) = tokio::join!(
        accept_stream(a, &scfg, tx),
        connect_stream::<_, Mail>(b, &ccfg)
    );
    accepted.unwrap();
    let (_peer, mut client_events) = dialed.unwrap();
    let start = expect_up(&mut server_events).await;
    let minute = Duration::from_secs(60);
    let quiet = tokio::time::timeout(minute, async {
        tokio::select! {
            e = server_events.recv() => format!("server: {e:?}"),
            e = client_events.recv() => format!("client: {e:?}"),
        }
    })
    .await;
    assert!(quiet.is_err(), "an event on a healthy pair: {quiet:?}");
    assert!(Instant::now() - start >= minute);
}

#[tokio::test(start_paused = true)]
async fn a_silent_client_is_down_at_the_timeout() {
    // A 16-byte pipe: the server's heartbeats soon fill it and its writer
    // blocks, which must not delay the report.
    let (a, b) = tokio::io::duplex(16);
    let (tx, mut events) = tokio::sync::mpsc::channel(16);
    let scfg = server_cfg();
    let ccfg = client_cfg();
    // The client completes its handshake and then says nothing (as a
    // process stopped with SIGSTOP would).
    let mut silent = Framed::new(b, FrameCodec::new(ccfg.max_frame));
    let (accepted, dialed) = tokio::join!(
        accept_stream(a, &scfg, tx),
        client_handshake::<DuplexStream, Mail>(&mut silent, &ccfg)
    );
    accepted.unwrap();
    assert_eq!(dialed.unwrap(), scfg.node);
    let up = expect_up(&mut events).await;
    let down = expect_timeout(&mut events).await;
    assert_at_timeout(up, down);
}

#[tokio::test(start_paused = true)]
async fn a_silent_server_is_down_at_the_timeout() {
    let (a, b) = tokio::io::duplex(1 << 16);
    let scfg = server_cfg();
    let ccfg = client_cfg();
    let mut silent = Framed::new(a, FrameCodec::new(scfg.max_frame));
    let (accepted, dialed) = tokio::join!(
        server_handshake::<DuplexStream, Mail>(&mut silent, &scfg),
        connect_stream::<_, Mail>(b, &ccfg)
    );
    assert_eq!(accepted.unwrap(), ccfg.node);
    let (_peer, mut events) = dialed.unwrap();
    let up = Instant::now();
    let down = expect_timeout(&mut events).await;
    assert_at_timeout(up, down);
}

#[tokio::test(start_paused = true)]
async fn each_heartbeat_restarts_the_timeout() {
    let (a, b) = tokio::io::duplex(1 << 16);
    let (tx, mut events) = tokio::sync::mpsc::channel(16);
    let scfg = server_cfg();
    let ccfg = client_cfg();
    let mut manual = Framed::new(b, FrameCodec::new(ccfg.max_frame));
    let (accepted, dialed) = tokio::join!(
        accept_stream(a, &scfg, tx),
        client_handshake::<DuplexStream, Mail>(&mut manual, &ccfg)
    );
    accepted.unwrap();
    dialed.unwrap();
    expect_up(&mut events).await;
    // Ten heartbeats 2.5 s apart (under the 3 s timeout), then silence.
    let beat = encode(&Wire::<()>::Heartbeat).unwrap();
    let mut last = Instant::now();
    for _ in 0..10 {
        tokio::time::sleep(Duration::from_millis(2500)).await;
        assert!(events.try_recv().is_err(), "down while heartbeating");
        manual.send(beat.clone()).await.unwrap();
        last = Instant::now();
    }
    let down = expect_timeout(&mut events).await;
    assert_at_timeout(last, down);
}

#[tokio::test(start_paused = true)]
async fn a_large_frame_arriving_slowly_is_not_silence() {
    let (a, b) = tokio::io::duplex(1 << 16);
    let (tx, mut events) = tokio::sync::mpsc::channel(16);
    let scfg = server_cfg();
    let ccfg = client_cfg();
    let mut manual = Framed::new(b, FrameCodec::new(ccfg.max_frame));
    let (accepted, dialed) = tokio::join!(
        accept_stream(a, &scfg, tx),
        client_handshake::<DuplexStream, Mail>(&mut manual, &ccfg)
    );
    accepted.unwrap();
    dialed.unwrap();
    expect_up(&mut events).await;
    let mut raw = manual.into_inner();
    // A 120 KB pixel block, sent in ten pieces 2.5 s apart: 22.5 s for one
    // frame, far past the 3 s timeout, yet never 3 s without a byte.
    let rect = Rect {
        x0: 0,
        y0: 0,
        x1: 100,
        y1: 100,
    };
    let envelope = Envelope {
        to: ActorName::Server,
        body: Mail::Server(ToServer::Done {
            client: ClientId(1),
            piece: PieceId(3),
            pixels: PixelBlock::from_rgb(rect, &vec![[1.0, 2.0, 3.0]; 100 * 100]),
            counters: PieceCounters::default(),
        }),
    };
    let payload = encode_message(&envelope).unwrap();
    let mut frame = (payload.len() as u32).to_be_bytes().to_vec();
    frame.extend_from_slice(&payload);
    let mut last = Instant::now();
    for chunk in frame.chunks(frame.len().div_ceil(10)) {
        tokio::time::sleep(Duration::from_millis(2500)).await;
        assert!(events.try_recv().is_err(), "an event mid-frame");
        raw.write_all(chunk).await.unwrap();
        last = Instant::now();
    }
    match events.recv().await {
        Some(Event::Message { envelope: got, .. }) => assert_eq!(got, envelope),
        other => panic!("expected the block, got {other:?}"),
    }
    // Half of another frame, then nothing: down 3 s after the last byte.
    raw.write_all(&frame[..frame.len() / 2]).await.unwrap();
    let down = expect_timeout(&mut events).await;
    assert_at_timeout(last, down);
}

#[tokio::test(start_paused = true)]
async fn a_dialer_that_never_answers_is_refused_at_the_handshake_deadline() {
    let (a, _mute) = tokio::io::duplex(1 << 16);
    let (tx, _events) = tokio::sync::mpsc::channel::<Event<Mail>>(16);
    let scfg = server_cfg();
    let start = Instant::now();
    let err = accept_stream(a, &scfg, tx).await.unwrap_err();
    assert_eq!(err.to_string(), "handshake not completed within 10s");
    assert_eq!(Instant::now() - start, scfg.handshake_timeout);
}
