//! Every message survives a MessagePack round trip unchanged (so each can
//! cross hosts, issue 7), and binary payloads stay binary.

use radfarm_actors::layout::{BarSpan, Rect};
use radfarm_actors::messages::{Hello, ToClient, ToRelay, ToServer, PROTOCOL_VERSION};
use radfarm_actors::{
    AmbientBatch, Blob, ClientId, ClientStats, LineAbove, Piece, PieceCounters, PieceId, PieceKind,
    PixelBlock, SharedLine,
};
use serde::{de::DeserializeOwned, Serialize};

fn round_trip<T: Serialize + DeserializeOwned + PartialEq + std::fmt::Debug>(v: &T) -> usize {
    let bytes = rmp_serde::to_vec(v).unwrap();
    let back: T = rmp_serde::from_slice(&bytes).unwrap();
    assert_eq!(&back, v);
    bytes.len()
}

fn piece() -> Piece {
    Piece {
        id: PieceId(7),
        frame: 2,
        rect: Rect {
            x0: 0,
            y0: 8,
            x1: 64,
            y1: 12,
        },
        kind: PieceKind::Bars {
            first: 2,
            spans: vec![BarSpan { y0: 8, y1: 12 }],
            line_above: LineAbove::Relay,
            publish_below: true,
        },
    }
}

#[test]
fn every_message_round_trips() {
    let c = ClientId(3);
    let line = SharedLine {
        frame: 2,
        boundary: 3,
        data: Blob(vec![1, 2, 3]),
    };
    let batch = AmbientBatch {
        origin: c,
        seq: 9,
        count: 2,
        payload: Blob(vec![0x92, 1, 2]),
    };
    let pixels = PixelBlock::from_rgb(
        Rect {
            x0: 0,
            y0: 0,
            x1: 2,
            y1: 1,
        },
        &[[1.0, 2.0, 3.0]; 2],
    );
    let to_server = vec![
        ToServer::Want { client: c, n: 4 },
        ToServer::Done {
            client: c,
            piece: PieceId(1),
            pixels,
            counters: PieceCounters {
                rays: 5,
                primary_rays: 2,
                reconciled_pixels: 1,
            },
        },
        ToServer::Failed {
            client: c,
            piece: PieceId(1),
            error: "x".into(),
        },
        ToServer::Released {
            client: c,
            pieces: vec![PieceId(1), PieceId(2)],
        },
        ToServer::Ambient(batch.clone()),
        ToServer::Heartbeat { client: c },
        ToServer::Drained {
            client: c,
            batches: 3,
        },
        ToServer::Bye {
            client: c,
            stats: ClientStats {
                rays: 11,
                busy_secs: 0.5,
                ..ClientStats::default()
            },
        },
    ];
    for m in &to_server {
        round_trip(m);
    }
    let to_client = vec![
        ToClient::Welcome { client: c },
        ToClient::Assign(vec![
            piece(),
            Piece {
                kind: PieceKind::Window,
                ..piece()
            },
        ]),
        ToClient::Revoke(vec![PieceId(4)]),
        ToClient::Line(line.clone()),
        ToClient::Ambient(batch),
        ToClient::Drain,
        ToClient::Shutdown,
    ];
    for m in &to_client {
        round_trip(m);
    }
    round_trip(&ToRelay::Publish { client: c, line });
    round_trip(&ToRelay::Route {
        frame: 1,
        boundary: 2,
        to: c,
    });
    round_trip(&Hello {
        version: PROTOCOL_VERSION,
        name: "host".into(),
        threads: 8,
    });
}

#[test]
fn blobs_are_binary_and_accept_arrays() {
    let blob = Blob(vec![7; 1000]);
    let n = round_trip(&blob);
    assert!(n <= 1003, "bin 16 header + 1000 bytes, got {n}");
    // A peer that wrote the bytes as an array of integers is still read.
    let as_array = rmp_serde::to_vec(&vec![1u8, 2, 200]).unwrap();
    let back: Blob = rmp_serde::from_slice(&as_array).unwrap();
    assert_eq!(back, Blob(vec![1, 2, 200]));
}
