//! The handshake that opens every connection: version check, identities and
//! mutual proof of the shared secret.
//!
//! No Radiance counterpart. The order is
//! 1. server → client `Challenge { version, server, nonce }`;
//! 2. client → server `Answer { version, client, mac, nonce }`, where `mac`
//!    proves the secret over the server's nonce and the client's identity;
//! 3. server → client `Admitted { mac }`, proving the secret over the client's
//!    nonce and the server's identity, or `Refused { reason }`.
//!
//! Whichever side finds a fault sends `Refused` with the reason before it
//! closes, so both ends report the same cause.

use futures::{SinkExt, StreamExt};
use serde::de::DeserializeOwned;
use tokio::io::{AsyncRead, AsyncWrite};
use tokio_util::codec::Framed;

use super::auth::{nonce, prove, verify, Prover, NONCE_LEN};
use super::error::TransportError;
use super::frame::{decode, encode, Envelope, FrameCodec, NodeId, Wire};
use super::TransportConfig;
use crate::messages::Blob;

/// A framed byte stream.
pub type FramedStream<S> = Framed<S, FrameCodec>;

/// Reads the next record; end of stream is [`TransportError::Closed`].
async fn next<S, T>(framed: &mut FramedStream<S>) -> Result<Wire<Envelope<T>>, TransportError>
where
    S: AsyncRead + AsyncWrite + Unpin,
    T: DeserializeOwned,
{
    match framed.next().await {
        None => Err(TransportError::Closed),
        Some(Err(e)) => Err(e),
        Some(Ok(frame)) => decode(&frame),
    }
}

async fn send<S>(framed: &mut FramedStream<S>, wire: &Wire<()>) -> Result<(), TransportError>
where
    S: AsyncRead + AsyncWrite + Unpin,
{
    framed.send(encode(wire)?).await
}

/// Tells the peer why it is refused (best effort) and returns the error.
async fn refuse<S>(framed: &mut FramedStream<S>, err: TransportError) -> TransportError
where
    S: AsyncRead + AsyncWrite + Unpin,
{
    let reason = err.to_string();
    let _ = send(framed, &Wire::Refused { reason }).await;
    err
}

fn unexpected<E>(expected: &'static str, got: &Wire<E>) -> TransportError {
    match got {
        Wire::Refused { reason } => TransportError::Refused(reason.clone()),
        other => TransportError::Unexpected {
            expected,
            got: other.kind(),
        },
    }
}

/// The listening side: challenges the client and returns its identity.
pub async fn server_handshake<S, T>(
    framed: &mut FramedStream<S>,
    cfg: &TransportConfig,
) -> Result<NodeId, TransportError>
where
    S: AsyncRead + AsyncWrite + Unpin,
    T: DeserializeOwned,
{
    let ours = nonce();
    let challenge = Wire::Challenge {
        version: cfg.protocol_version,
        server: cfg.node.clone(),
        nonce: Blob(ours.clone()),
    };
    send(framed, &challenge).await?;
    let (version, client, mac, theirs) = match next::<S, T>(framed).await? {
        Wire::Answer {
            version,
            client,
            mac,
            nonce,
        } => (version, client, mac, nonce),
        other => return Err(refuse(framed, unexpected("Answer", &other)).await),
    };
    if version != cfg.protocol_version {
        let err = TransportError::VersionMismatch {
            server: cfg.protocol_version,
            client: version,
        };
        return Err(refuse(framed, err).await);
    }
    let secret = cfg.secret.as_ref();
    if !verify(secret, Prover::Client, &ours, &client, &mac.0) {
        return Err(refuse(framed, TransportError::WrongSecret).await);
    }
    if theirs.0.len() != NONCE_LEN {
        let err = TransportError::Decode(format!("client nonce of {} bytes", theirs.0.len()));
        return Err(refuse(framed, err).await);
    }
    let mac = Blob(prove(secret, Prover::Server, &theirs.0, &cfg.node));
    send(framed, &Wire::Admitted { mac }).await?;
    Ok(client)
}

/// The dialing side: answers the challenge and returns the server's identity.
pub async fn client_handshake<S, T>(
    framed: &mut FramedStream<S>,
    cfg: &TransportConfig,
) -> Result<NodeId, TransportError>
where
    S: AsyncRead + AsyncWrite + Unpin,
    T: DeserializeOwned,
{
    let (version, server, challenge) = match next::<S, T>(framed).await? {
        Wire::Challenge {
            version,
            server,
            nonce,
        } => (version, server, nonce),
        other => return Err(refuse(framed, unexpected("Challenge", &other)).await),
    };
    if version != cfg.protocol_version {
        let err = TransportError::VersionMismatch {
            server: version,
            client: cfg.protocol_version,
        };
        return Err(refuse(framed, err).await);
    }
    let secret = cfg.secret.as_ref();
    let ours = nonce();
    let answer = Wire::Answer {
        version: cfg.protocol_version,
        client: cfg.node.clone(),
        mac: Blob(prove(secret, Prover::Client, &challenge.0, &cfg.node)),
        nonce: Blob(ours.clone()),
    };
    send(framed, &answer).await?;
    match next::<S, T>(framed).await? {
        Wire::Admitted { mac } if verify(secret, Prover::Server, &ours, &server, &mac.0) => {
            Ok(server)
        }
        Wire::Admitted { .. } => Err(refuse(framed, TransportError::WrongSecret).await),
        other => Err(refuse(framed, unexpected("Admitted", &other)).await),
    }
}
