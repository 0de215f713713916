//! The transport on loopback TCP (issue 7): messages both ways, identities,
//! admission by shared secret and the version check.
//! Every wait is for an event; nothing sleeps. Robustness is in
//! remote_robust.rs.

mod remote_common;

use bytes::Bytes;
use radfarm_actors::messages::ToClient;
use radfarm_actors::remote::{connect, encode_message, ActorName, Envelope, Mail, TransportError};
use remote_common::*;

#[tokio::test]
async fn messages_flow_both_ways_and_one_encoding_goes_to_many() {
    let (listener, mut events) = server(Some("k")).await;
    let addr = listener.local_addr();
    let c1 = client_cfg(Some("k"));
    let (p1, mut e1) = connect::<Mail>(addr, &c1).await.unwrap();
    let s1 = expect_up(&mut events).await;
    assert_eq!(s1.node(), &c1.node);
    assert_eq!(p1.node().id, "server");
    // The same host restarted: same id, new incarnation, a new member.
    let c2 = client_cfg(Some("k"));
    assert_ne!(c1.node.incarnation, c2.node.incarnation);
    let (p2, mut e2) = connect::<Mail>(addr, &c2).await.unwrap();
    let s2 = expect_up(&mut events).await;
    assert_eq!(s2.node(), &c2.node);
    assert_ne!(s1.conn(), s2.conn());

    round_trip(&mut events, &s1, &p1, &mut e1, 1).await;
    round_trip(&mut events, &s2, &p2, &mut e2, 2).await;
    // A 200 KB pixel block arrives intact.
    p1.send(&done_block()).await.unwrap();
    assert_eq!(expect_message(&mut events).await.1, done_block());
    // Encode once, send to both.
    let line = Envelope {
        to: ME,
        body: Mail::Client(ToClient::Drain),
    };
    let frame = encode_message(&line).unwrap();
    s1.send_frame(frame.clone()).await.unwrap();
    s2.send_frame(frame).await.unwrap();
    assert_eq!(expect_message(&mut e1).await.1, line);
    assert_eq!(expect_message(&mut e2).await.1, line);
    // A message over the cap fails that send only.
    let huge = Bytes::from(vec![0u8; CAP + 1]);
    let err = p1.send_frame(huge).await.unwrap_err();
    assert_eq!(
        err.to_string(),
        "message of 1048577 bytes exceeds the cap of 1048576 bytes, not sent"
    );
    round_trip(&mut events, &s1, &p1, &mut e1, 3).await;
    // Closing one end is seen as Down on the other.
    p2.close().await;
    assert!(matches!(
        expect_down(&mut events, s2.conn()).await,
        TransportError::Closed
    ));
    assert!(matches!(
        expect_down(&mut e2, p2.conn()).await,
        TransportError::ClosedLocally
    ));
    // A closed connection says so on send, at both ends.
    for peer in [&p2, &s2] {
        let err = peer.send(&want(4)).await.unwrap_err();
        assert_eq!(err.to_string(), "the connection is down");
    }
    // The other connection is unaffected.
    round_trip(&mut events, &s1, &p1, &mut e1, 5).await;
}

/// Dials with `client` and returns the client's error and the server's.
async fn refused_pair(
    server_cfg: radfarm_actors::remote::TransportConfig,
    client: radfarm_actors::remote::TransportConfig,
) -> (String, String) {
    let (listener, mut events) = server_with(server_cfg).await;
    let err = connect::<Mail>(listener.local_addr(), &client)
        .await
        .expect_err("admitted");
    (
        err.to_string(),
        expect_refused(&mut events).await.to_string(),
    )
}

const WRONG: &str = "admission refused: the peer did not prove knowledge of the shared secret";

#[tokio::test]
async fn a_wrong_or_missing_secret_is_refused_on_both_sides() {
    let servers = [Some("right"), Some("right"), None];
    let clients = [Some("wrong"), None, Some("right")];
    for (s, c) in servers.into_iter().zip(clients) {
        let server_cfg = cfg("server", s, &[ActorName::Server]);
        let (client_err, server_err) = refused_pair(server_cfg, client_cfg(c)).await;
        assert_eq!(
            client_err,
            format!("the peer refused the connection: {WRONG}"),
            "server {s:?}, client {c:?}"
        );
        assert_eq!(server_err, WRONG, "server {s:?}, client {c:?}");
    }
}

#[tokio::test]
async fn a_version_mismatch_is_refused_with_both_versions() {
    for (server_version, client_version) in [(1, 2), (2, 1)] {
        let mut server_cfg = cfg("server", Some("k"), &[ActorName::Server]);
        server_cfg.protocol_version = server_version;
        let mut client = client_cfg(Some("k"));
        client.protocol_version = client_version;
        let (client_err, server_err) = refused_pair(server_cfg, client).await;
        let text = format!(
            "protocol version mismatch: the server speaks version {server_version}, \
             the client version {client_version}"
        );
        assert_eq!(client_err, text);
        assert_eq!(
            server_err,
            format!("the peer refused the connection: {text}")
        );
    }
}

#[tokio::test]
async fn listening_beyond_loopback_without_a_secret_is_refused() {
    let cfg = cfg("server", None, &[ActorName::Server]);
    let addr = "0.0.0.0:0".parse().unwrap();
    let err = radfarm_actors::remote::Listener::bind::<Mail>(addr, cfg.clone(), false)
        .await
        .unwrap_err();
    assert_eq!(
        err.to_string(),
        "refusing to listen on 0.0.0.0:0 without a shared secret: \
         set RADFARM_TOKEN or --token-file, or pass --insecure"
    );
    assert!(
        radfarm_actors::remote::Listener::bind::<Mail>(addr, cfg, true)
            .await
            .is_ok()
    );
}
