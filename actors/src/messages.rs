//! Every message the actors exchange, as plain serde data.
//!
//! These are the PVM messages of the paper's client/server design (the
//! `pvm_pk*`/`pvm_send` traffic between the server, the render clients and the
//! ambient broadcast) made into typed values. None of them holds an actor
//! address, so each can cross hosts as MessagePack unchanged (issue 7). Pixel
//! blocks, shared base lines and ambient batches travel as one binary blob each
//! ([`Blob`]), never as lists of numbers.

use serde::{Deserialize, Serialize};

use crate::layout::{BarSpan, Rect};

/// The wire protocol version, checked in the handshake of the remote layer.
pub const PROTOCOL_VERSION: u32 = 1;

/// A client's identity for one job, given by the server at admission.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct ClientId(pub u32);

/// A piece's identity, unique within one job.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct PieceId(pub u64);

/// Opaque bytes that serialise as one binary value (MessagePack `bin`), not
/// as an array of integers.
#[derive(Clone, Debug, Default, PartialEq, Eq)]
pub struct Blob(pub Vec<u8>);

impl Serialize for Blob {
    fn serialize<S: serde::Serializer>(&self, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_bytes(&self.0)
    }
}

impl<'de> Deserialize<'de> for Blob {
    fn deserialize<D: serde::Deserializer<'de>>(d: D) -> Result<Self, D::Error> {
        struct BlobVisitor;
        impl<'de> serde::de::Visitor<'de> for BlobVisitor {
            type Value = Blob;
            fn expecting(&self, f: &mut std::fmt::Formatter) -> std::fmt::Result {
                f.write_str("a byte string")
            }
            fn visit_bytes<E: serde::de::Error>(self, v: &[u8]) -> Result<Blob, E> {
                Ok(Blob(v.to_vec()))
            }
            fn visit_byte_buf<E: serde::de::Error>(self, v: Vec<u8>) -> Result<Blob, E> {
                Ok(Blob(v))
            }
            fn visit_seq<A: serde::de::SeqAccess<'de>>(self, mut seq: A) -> Result<Blob, A::Error> {
                let mut out = Vec::with_capacity(seq.size_hint().unwrap_or(0).min(1 << 20));
                while let Some(b) = seq.next_element::<u8>()? {
                    out.push(b);
                }
                Ok(Blob(out))
            }
        }
        d.deserialize_byte_buf(BlobVisitor)
    }
}

/// Where a bar piece gets the base line above its first bar.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum LineAbove {
    /// The piece starts the frame (boundary 0): it computes that line itself.
    Compute,
    /// The line comes from the piece holding the bar above, through the
    /// scanline-relay (or locally, if this client computed it). If it has not
    /// arrived when the piece needs it, the piece speculates and reconciles.
    Relay,
}

/// What a piece covers.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum PieceKind {
    /// A run of consecutive scanbars `first .. first + spans.len()`.
    /// Boundary `b` is the base line between bar `b - 1` and bar `b`.
    Bars {
        /// Index of the first bar of the run in the frame's bar list.
        first: u32,
        /// The rows of each bar of the run, top to bottom.
        spans: Vec<BarSpan>,
        /// Where the line at boundary `first` comes from.
        line_above: LineAbove,
        /// Whether the line at boundary `first + spans.len()` must be
        /// published for the piece below (false for the frame's last bar).
        publish_below: bool,
    },
    /// A window (sub-rectangle) rendered as its own small picture.
    Window,
}

/// One unit of work: part of one frame, with the pixels it writes.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Piece {
    /// Unique within the job.
    pub id: PieceId,
    /// The frame (0 for a single picture).
    pub frame: u32,
    /// The pixels this piece writes, row 0 = top of the frame.
    pub rect: Rect,
    /// Bars or window.
    pub kind: PieceKind,
}

impl Piece {
    /// The boundary whose line this piece expects from the relay, if any.
    pub fn boundary_above(&self) -> Option<u32> {
        match &self.kind {
            PieceKind::Bars {
                first,
                line_above: LineAbove::Relay,
                ..
            } => Some(*first),
            _ => None,
        }
    }

    /// The boundary whose line this piece must publish, if any.
    pub fn boundary_below(&self) -> Option<u32> {
        match &self.kind {
            PieceKind::Bars {
                first,
                spans,
                publish_below: true,
                ..
            } => Some(first + spans.len() as u32),
            _ => None,
        }
    }
}

/// A shared base line between two scanbars. The renderer fills and reads
/// `data` (colours, sample-density vector, parity); the actors never look in.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct SharedLine {
    /// Frame of the line.
    pub frame: u32,
    /// Boundary index (see [`PieceKind::Bars`]).
    pub boundary: u32,
    /// The renderer's encoding of the line.
    pub data: Blob,
}

/// A piece's pixels: `rect.width() * rect.height()` RGB triples of f32,
/// little-endian, row by row from the top.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct PixelBlock {
    /// The rectangle the pixels fill.
    pub rect: Rect,
    /// `12 * width * height` bytes.
    pub data: Blob,
}

impl PixelBlock {
    /// Packs RGB triples (row-major over `rect`) into a block.
    pub fn from_rgb(rect: Rect, rgb: &[[f32; 3]]) -> PixelBlock {
        let mut data = Vec::with_capacity(rgb.len() * 12);
        for p in rgb {
            for c in p {
                data.extend_from_slice(&c.to_le_bytes());
            }
        }
        PixelBlock {
            rect,
            data: Blob(data),
        }
    }

    /// The RGB triple at index `i` (row-major over `rect`).
    pub fn rgb(&self, i: usize) -> [f32; 3] {
        let b = &self.data.0[i * 12..i * 12 + 12];
        let f = |k: usize| f32::from_le_bytes([b[k], b[k + 1], b[k + 2], b[k + 3]]);
        [f(0), f(4), f(8)]
    }
}

/// Counters a piece reports with its pixels.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub struct PieceCounters {
    /// Rays traced (all kinds).
    pub rays: u64,
    /// Primary rays traced.
    pub primary_rays: u64,
    /// Pixels recomputed when a speculated base line was reconciled.
    pub reconciled_pixels: u64,
}

/// A batch of ambient records from one client, encoded once (MessagePack of
/// `Vec<Ambient>`) and forwarded unchanged to every other client.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct AmbientBatch {
    /// The client whose renderer made the records.
    pub origin: ClientId,
    /// 0, 1, 2, ... per origin; a store drops a batch it has seen.
    pub seq: u64,
    /// Number of records in `payload`.
    pub count: u32,
    /// MessagePack of the records.
    pub payload: Blob,
}

/// Why a server did not admit a client, in words: the answer a remote
/// worker gets to its join (encoded as the bare text).
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize, thiserror::Error)]
#[serde(transparent)]
#[error("{0}")]
pub struct Refusal(pub String);

/// What a client says when it asks to join.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Hello {
    /// [`PROTOCOL_VERSION`] of the client.
    pub version: u32,
    /// A name for logs and stats (host name).
    pub name: String,
    /// Worker threads.
    pub threads: u32,
}

/// Messages to the server.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum ToServer {
    /// Ready for `n` more pieces.
    Want { client: ClientId, n: u32 },
    /// A piece's pixels.
    Done {
        client: ClientId,
        piece: PieceId,
        pixels: PixelBlock,
        counters: PieceCounters,
    },
    /// A piece could not be rendered; it goes back to the pool.
    Failed {
        client: ClientId,
        piece: PieceId,
        error: String,
    },
    /// Answer to [`ToClient::Revoke`]: the pieces given up (not started).
    Released {
        client: ClientId,
        pieces: Vec<PieceId>,
    },
    /// New ambient records from this client's store.
    Ambient(AmbientBatch),
    /// Still alive.
    Heartbeat { client: ClientId },
    /// Answer to [`ToClient::Drain`]: all local records sent, in `batches` batches.
    Drained { client: ClientId, batches: u64 },
    /// Final statistics, answer to [`ToClient::Shutdown`].
    Bye {
        client: ClientId,
        stats: crate::stats::ClientStats,
    },
}

impl ToServer {
    /// The client the message comes from (the origin of an ambient batch).
    pub fn client(&self) -> ClientId {
        match self {
            ToServer::Want { client, .. }
            | ToServer::Done { client, .. }
            | ToServer::Failed { client, .. }
            | ToServer::Released { client, .. }
            | ToServer::Heartbeat { client }
            | ToServer::Drained { client, .. }
            | ToServer::Bye { client, .. } => *client,
            ToServer::Ambient(b) => b.origin,
        }
    }
}

/// Messages to the scanline-relay.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum ToRelay {
    /// A base line computed by `client`.
    Publish { client: ClientId, line: SharedLine },
    /// The piece needing the line at (`frame`, `boundary`) is now on `to`.
    Route {
        frame: u32,
        boundary: u32,
        to: ClientId,
    },
}

/// Messages to a client.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum ToClient {
    /// Admission: your id.
    Welcome { client: ClientId },
    /// Render these pieces, in this order.
    Assign(Vec<Piece>),
    /// Give these pieces back if not started; answer with `Released`.
    Revoke(Vec<PieceId>),
    /// A base line some piece of yours needs.
    Line(SharedLine),
    /// Ambient records from another client.
    Ambient(AmbientBatch),
    /// The job is done: send every pending ambient record, answer `Drained`.
    Drain,
    /// Stop; answer `Bye` with statistics.
    Shutdown,
}
