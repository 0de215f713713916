//! Frames on the wire: a 4-byte big-endian length prefix (tokio-util's
//! `LengthDelimitedCodec`) around one MessagePack value, a [`Wire`] record.
//!
//! No Radiance counterpart (rpiece coordinates through shared files). The
//! size cap is checked on the length prefix before anything is allocated, and
//! a payload must decode to exactly one value with no trailing bytes.

use bytes::{Bytes, BytesMut};
use serde::{de::DeserializeOwned, Deserialize, Serialize};
use tokio_util::codec::{Decoder, Encoder, LengthDelimitedCodec};

use super::error::TransportError;
use crate::messages::{Blob, ClientId, Hello, ToClient, ToRelay, ToServer};

/// Default cap on one frame's payload: 64 MiB.
pub const DEFAULT_MAX_FRAME: usize = 64 << 20;

/// Bytes of the length prefix.
const PREFIX: usize = 4;

/// The actor a message is for, on the receiving node.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub enum ActorName {
    /// The job's server.
    Server,
    /// The scanline-relay.
    Relay,
    /// A render client.
    Client(ClientId),
    /// A client's ambient store.
    AmbientStore(ClientId),
    /// The receiving node's router itself (replies, setup and joins).
    Node,
}

/// The body type radfarm sends: one of the existing actor messages.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub enum Mail {
    /// For the server.
    Server(ToServer),
    /// For a client.
    Client(ToClient),
    /// For the scanline-relay.
    Relay(ToRelay),
    /// Worker to server, as a request: admit my client. The answer is
    /// `Result<ClientId, Refusal>`; the server's `Welcome` comes first.
    Join {
        /// What the client says about itself.
        hello: Hello,
        /// Pieces it takes at once.
        slots: u32,
    },
    /// Worker to server, as a request: the job's setup (answer: a [`Blob`]
    /// the renderer's crate filled, opaque here).
    Setup,
    /// As a request: the server's [`crate::server::ServerStatus`].
    Status,
    /// A message whose answer the sender waits for, under `id`.
    Request {
        /// Unique among the sender's pending requests on this connection.
        id: u64,
        /// The message.
        body: Box<Mail>,
    },
    /// The answer to request `id`: MessagePack of the handler's result.
    Reply {
        /// The request's id.
        id: u64,
        /// The answer.
        body: Blob,
    },
}

impl From<ToServer> for Mail {
    fn from(m: ToServer) -> Mail {
        Mail::Server(m)
    }
}

impl From<ToClient> for Mail {
    fn from(m: ToClient) -> Mail {
        Mail::Client(m)
    }
}

impl From<ToRelay> for Mail {
    fn from(m: ToRelay) -> Mail {
        Mail::Relay(m)
    }
}

/// One message and the actor it is for.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct Envelope<T> {
    /// The receiving actor.
    pub to: ActorName,
    /// The message.
    pub body: T,
}

/// A node's identity: a stable id (host name, say) plus an incarnation that
/// is new at every start, so a restarted node is a new member.
#[derive(Clone, Debug, PartialEq, Eq, Hash, Serialize, Deserialize)]
pub struct NodeId {
    /// Stable across restarts.
    pub id: String,
    /// New at every start.
    pub incarnation: u64,
}

impl NodeId {
    /// `id` with a fresh random incarnation.
    pub fn new(id: impl Into<String>) -> NodeId {
        NodeId {
            id: id.into(),
            incarnation: rand::random(),
        }
    }
}

/// Every record a connection carries. `E` is `Envelope<T>` when decoding and
/// `&Envelope<T>` when encoding (serde encodes both alike).
#[derive(Debug, Serialize, Deserialize)]
pub enum Wire<E> {
    /// Server to client, first: its version, identity and a fresh nonce.
    Challenge {
        version: u32,
        server: NodeId,
        nonce: Blob,
    },
    /// Client to server: its version, identity, HMAC over the server's nonce
    /// and its own nonce for the server to answer.
    Answer {
        version: u32,
        client: NodeId,
        mac: Blob,
        nonce: Blob,
    },
    /// Server to client: admitted, with the server's HMAC over the client's nonce.
    Admitted { mac: Blob },
    /// Either way: refused, and why; the sender then closes.
    Refused { reason: String },
    /// Either way, every heartbeat interval.
    Heartbeat,
    /// A message for an actor.
    Message(E),
}

impl<E> Wire<E> {
    /// The record's kind, for protocol-violation errors.
    pub fn kind(&self) -> &'static str {
        match self {
            Wire::Challenge { .. } => "Challenge",
            Wire::Answer { .. } => "Answer",
            Wire::Admitted { .. } => "Admitted",
            Wire::Refused { .. } => "Refused",
            Wire::Heartbeat => "Heartbeat",
            Wire::Message(_) => "Message",
        }
    }
}

/// Encodes one record as a frame payload (without the length prefix).
pub fn encode<E: Serialize>(wire: &Wire<E>) -> Result<Bytes, TransportError> {
    rmp_serde::to_vec(wire)
        .map(Bytes::from)
        .map_err(|e| TransportError::Encode(e.to_string()))
}

/// Encodes a message once, to be sent to any number of peers
/// ([`super::Peer::send_frame`]).
pub fn encode_message<T: Serialize>(env: &Envelope<T>) -> Result<Bytes, TransportError> {
    encode(&Wire::Message(env))
}

/// Decodes a frame payload: exactly one record, no trailing bytes.
pub fn decode<T: DeserializeOwned>(payload: &[u8]) -> Result<Wire<Envelope<T>>, TransportError> {
    let mut de = rmp_serde::Deserializer::new(std::io::Cursor::new(payload));
    let wire = Wire::deserialize(&mut de).map_err(|e| TransportError::Decode(e.to_string()))?;
    let used = de.position() as usize;
    if used != payload.len() {
        return Err(TransportError::Decode(format!(
            "{} trailing bytes after the message",
            payload.len() - used
        )));
    }
    Ok(wire)
}

/// The length-delimited codec with a size cap that names the offending
/// length. Decoding never reserves more than the cap.
#[derive(Debug)]
pub struct FrameCodec {
    inner: LengthDelimitedCodec,
    cap: usize,
    /// Whether `inner` waits for a length prefix (rather than a payload).
    at_head: bool,
}

impl FrameCodec {
    /// A codec refusing payloads above `cap` bytes.
    pub fn new(cap: usize) -> FrameCodec {
        let inner = LengthDelimitedCodec::builder()
            .length_field_type::<u32>()
            .max_frame_length(cap)
            .new_codec();
        FrameCodec {
            inner,
            cap,
            at_head: true,
        }
    }
}

impl Decoder for FrameCodec {
    type Item = BytesMut;
    type Error = TransportError;

    fn decode(&mut self, src: &mut BytesMut) -> Result<Option<BytesMut>, TransportError> {
        let had_head = self.at_head && src.len() >= PREFIX;
        if had_head {
            let len = u32::from_be_bytes([src[0], src[1], src[2], src[3]]) as u64;
            if len > self.cap as u64 {
                return Err(TransportError::FrameTooLarge { len, cap: self.cap });
            }
        }
        let frame = self.inner.decode(src)?;
        self.at_head = frame.is_some() || (self.at_head && !had_head);
        Ok(frame)
    }

    fn decode_eof(&mut self, src: &mut BytesMut) -> Result<Option<BytesMut>, TransportError> {
        match self.decode(src)? {
            Some(frame) => Ok(Some(frame)),
            None if self.at_head && src.is_empty() => Ok(None),
            None => Err(TransportError::Truncated {
                remaining: src.len(),
            }),
        }
    }
}

impl Encoder<Bytes> for FrameCodec {
    type Error = TransportError;

    fn encode(&mut self, item: Bytes, dst: &mut BytesMut) -> Result<(), TransportError> {
        if item.len() > self.cap {
            return Err(TransportError::MessageTooLarge {
                len: item.len(),
                cap: self.cap,
            });
        }
        self.inner.encode(item, dst).map_err(TransportError::Io)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn frame(payload: &[u8]) -> BytesMut {
        let mut b = BytesMut::new();
        FrameCodec::new(1024)
            .encode(Bytes::copy_from_slice(payload), &mut b)
            .unwrap();
        b
    }

    #[test]
    fn oversized_prefix_is_refused_without_allocating() {
        let mut codec = FrameCodec::new(1024);
        let mut src = BytesMut::with_capacity(8);
        src.extend_from_slice(&[0xff, 0xff, 0xff, 0xff]);
        let err = codec.decode(&mut src).unwrap_err();
        assert_eq!(
            err.to_string(),
            "frame of 4294967295 bytes exceeds the cap of 1024 bytes"
        );
        assert!(src.capacity() < 1024, "capacity {}", src.capacity());
    }

    #[test]
    fn frames_split_anywhere_reassemble() {
        let mut wire = frame(b"hello");
        wire.extend_from_slice(&frame(b"world!"));
        for cut in 0..wire.len() {
            let mut codec = FrameCodec::new(1024);
            let mut src = BytesMut::from(&wire[..cut]);
            let mut got = Vec::new();
            while let Some(f) = codec.decode(&mut src).unwrap() {
                got.push(f);
            }
            src.extend_from_slice(&wire[cut..]);
            while let Some(f) = codec.decode_eof(&mut src).unwrap() {
                got.push(f);
            }
            assert_eq!(got, [&b"hello"[..], &b"world!"[..]], "cut at {cut}");
        }
    }

    #[test]
    fn eof_inside_a_frame_is_truncated() {
        let whole = frame(b"hello");
        for cut in 1..whole.len() {
            let mut codec = FrameCodec::new(1024);
            let mut src = BytesMut::from(&whole[..cut]);
            assert_eq!(codec.decode(&mut src).unwrap(), None);
            let err = codec.decode_eof(&mut src).unwrap_err();
            assert!(
                matches!(err, TransportError::Truncated { .. }),
                "cut {cut}: {err}"
            );
        }
    }

    #[test]
    fn outgoing_message_over_the_cap_is_not_sent() {
        let mut dst = BytesMut::new();
        let err = FrameCodec::new(4)
            .encode(Bytes::from_static(b"12345"), &mut dst)
            .unwrap_err();
        assert_eq!(
            err.to_string(),
            "message of 5 bytes exceeds the cap of 4 bytes, not sent"
        );
        assert!(dst.is_empty());
    }

    #[test]
    fn message_round_trips_and_trailing_bytes_are_refused() {
        let env = Envelope {
            to: ActorName::Client(ClientId(4)),
            body: Mail::Client(ToClient::Drain),
        };
        let bytes = encode_message(&env).unwrap();
        match decode::<Mail>(&bytes).unwrap() {
            Wire::Message(back) => assert_eq!(back, env),
            other => panic!("got {}", other.kind()),
        }
        let mut longer = bytes.to_vec();
        longer.push(0xc0);
        let err = decode::<Mail>(&longer).unwrap_err();
        assert_eq!(
            err.to_string(),
            "undecodable message: 1 trailing bytes after the message"
        );
    }

    #[test]
    fn a_huge_declared_blob_fails_without_allocating_it() {
        let wire: Wire<()> = Wire::Challenge {
            version: 1,
            server: NodeId::new("s"),
            nonce: Blob(vec![0; 70_000]),
        };
        let bytes = encode(&wire).unwrap().to_vec();
        let header = [0xc6, 0x00, 0x01, 0x11, 0x70];
        let at = bytes.windows(5).position(|w| w == header).unwrap();
        let mut forged = bytes[..at].to_vec();
        forged.extend_from_slice(&[0xc6, 0xff, 0xff, 0xff, 0xff, 1, 2, 3]);
        let err = decode::<Mail>(&forged).unwrap_err();
        assert!(matches!(err, TransportError::Decode(_)), "{err}");
    }

    proptest::proptest! {
        #[test]
        fn any_bytes_decode_to_frames_or_an_error_without_panicking(
            bytes in proptest::collection::vec(proptest::num::u8::ANY, 0..2048),
            cut in 0usize..2048,
        ) {
            let mut codec = FrameCodec::new(1024);
            let cut = cut.min(bytes.len());
            let mut src = BytesMut::from(&bytes[..cut]);
            let mut rest = &bytes[cut..];
            loop {
                match codec.decode(&mut src) {
                    Ok(Some(frame)) => {
                        let _ = decode::<Mail>(&frame);
                    }
                    Ok(None) if rest.is_empty() => {
                        let _ = codec.decode_eof(&mut src);
                        break;
                    }
                    Ok(None) => {
                        src.extend_from_slice(rest);
                        rest = &[];
                    }
                    Err(_) => break,
                }
                proptest::prop_assert!(src.capacity() <= 4096 + 1024);
            }
        }
    }
}
