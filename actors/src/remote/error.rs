//! Why a remote connection failed or closed.
//!
//! No Radiance counterpart: Radiance's distributed rendering (rpiece) shares
//! files over NFS and has no wire protocol. Every variant says what happened
//! in words a person running a farm can act on.

use std::time::Duration;

use super::frame::ActorName;

/// Why a connection was refused, failed or closed. Each ends only the one
/// connection it happened on.
#[derive(Debug, thiserror::Error)]
pub enum TransportError {
    /// The socket failed.
    #[error("i/o error: {0}")]
    Io(#[from] std::io::Error),
    /// A length prefix above the size cap; the frame is never allocated.
    #[error("frame of {len} bytes exceeds the cap of {cap} bytes")]
    FrameTooLarge {
        /// The length the prefix announced.
        len: u64,
        /// The configured cap.
        cap: usize,
    },
    /// An outgoing message above the size cap; it is not sent.
    #[error("message of {len} bytes exceeds the cap of {cap} bytes, not sent")]
    MessageTooLarge {
        /// The encoded length.
        len: usize,
        /// The configured cap.
        cap: usize,
    },
    /// The stream ended inside a frame.
    #[error("connection closed inside a frame ({remaining} bytes of it unread)")]
    Truncated {
        /// Bytes of the partial frame that had arrived (length prefix included
        /// if it had not been consumed yet).
        remaining: usize,
    },
    /// A frame whose payload is not a valid message.
    #[error("undecodable message: {0}")]
    Decode(String),
    /// A message could not be encoded.
    #[error("unencodable message: {0}")]
    Encode(String),
    /// A message addressed to an actor this node does not host.
    #[error("message for unknown actor {0:?}")]
    UnknownActor(ActorName),
    /// A message that is valid but not allowed at this point of the protocol.
    #[error("protocol violation: expected {expected}, got {got}")]
    Unexpected {
        /// What the protocol required.
        expected: &'static str,
        /// What arrived.
        got: &'static str,
    },
    /// The two sides speak different protocol versions.
    #[error("protocol version mismatch: the server speaks version {server}, the client version {client}")]
    VersionMismatch {
        /// The listening side's version.
        server: u32,
        /// The dialing side's version.
        client: u32,
    },
    /// The peer's HMAC answer does not match: it lacks the shared secret.
    #[error("admission refused: the peer did not prove knowledge of the shared secret")]
    WrongSecret,
    /// The peer refused us, with its reason.
    #[error("the peer refused the connection: {0}")]
    Refused(String),
    /// The handshake did not finish in time.
    #[error("handshake not completed within {0:?}")]
    HandshakeTimeout(Duration),
    /// Nothing arrived from the peer for longer than the heartbeat timeout.
    #[error("peer silent for {0:?}, past the heartbeat timeout")]
    HeartbeatTimeout(Duration),
    /// The peer closed the connection at a frame boundary.
    #[error("connection closed by the peer")]
    Closed,
    /// Listening or the secret was refused before any connection.
    #[error(transparent)]
    Admission(#[from] super::auth::AdmissionError),
    /// A send on a connection that is already down.
    #[error("the connection is down")]
    NotConnected,
    /// The peer's send queue was full: it cannot keep up, and is dropped.
    #[error("the peer cannot keep up: its send queue is full")]
    Overloaded,
    /// This node closed the connection.
    #[error("connection closed by this node")]
    ClosedLocally,
}
