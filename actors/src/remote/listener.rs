//! Opening connections: listening (the server) and dialing (a worker), over
//! TCP or any byte stream.
//!
//! No Radiance counterpart. Each accepted socket runs its handshake in its
//! own task under a deadline, so a slow or hostile dialer holds up no one;
//! a failed handshake is reported as [`Event::Refused`] and closes that
//! socket only.

use std::net::SocketAddr;

use serde::{de::DeserializeOwned, Serialize};
use tokio::io::{AsyncRead, AsyncWrite};
use tokio::net::{TcpListener, TcpStream, ToSocketAddrs};
use tokio::sync::mpsc;
use tokio::task::JoinHandle;
use tokio_util::codec::Framed;

use super::auth::check_listen;
use super::connection::{start, Event, Peer};
use super::error::TransportError;
use super::frame::FrameCodec;
use super::handshake::{client_handshake, server_handshake};
use super::TransportConfig;

/// A listening socket. Dropping it stops accepting; admitted connections
/// go on until closed.
#[derive(Debug)]
pub struct Listener {
    addr: SocketAddr,
    accept: JoinHandle<()>,
}

impl Drop for Listener {
    fn drop(&mut self) {
        self.accept.abort();
    }
}

impl Listener {
    /// Listens on `addr`. Beyond loopback, `cfg` must hold a secret unless
    /// `insecure`. Every connection's events arrive on the returned receiver.
    pub async fn bind<T>(
        addr: SocketAddr,
        cfg: TransportConfig,
        insecure: bool,
    ) -> Result<(Listener, mpsc::Receiver<Event<T>>), TransportError>
    where
        T: Serialize + DeserializeOwned + Send + 'static,
    {
        check_listen(addr, cfg.secret.as_ref(), insecure)?;
        let socket = TcpListener::bind(addr).await?;
        let addr = socket.local_addr()?;
        let (events, rx) = mpsc::channel(cfg.queue);
        let accept = tokio::spawn(accept_loop(socket, cfg, events));
        Ok((Listener { addr, accept }, rx))
    }

    /// The address bound (with the real port when bound to port 0).
    pub fn local_addr(&self) -> SocketAddr {
        self.addr
    }
}

async fn accept_loop<T>(socket: TcpListener, cfg: TransportConfig, events: mpsc::Sender<Event<T>>)
where
    T: Serialize + DeserializeOwned + Send + 'static,
{
    loop {
        let (stream, addr) = match socket.accept().await {
            Ok(s) => s,
            Err(e) => {
                // Out of descriptors and the like: back off instead of spinning.
                tracing::warn!("accept failed: {e}");
                tokio::time::sleep(std::time::Duration::from_millis(100)).await;
                continue;
            }
        };
        let _ = stream.set_nodelay(true);
        let (cfg, events) = (cfg.clone(), events.clone());
        tokio::spawn(async move {
            if let Err(error) = accept_stream(stream, &cfg, events.clone()).await {
                let _ = events.send(Event::Refused { addr, error }).await;
            }
        });
    }
}

/// Runs the server handshake on `stream`; once admitted, the connection
/// reports [`Event::Up`] and its messages on `events`.
pub async fn accept_stream<S, T>(
    stream: S,
    cfg: &TransportConfig,
    events: mpsc::Sender<Event<T>>,
) -> Result<(), TransportError>
where
    S: AsyncRead + AsyncWrite + Unpin + Send + 'static,
    T: Serialize + DeserializeOwned + Send + 'static,
{
    let mut framed = Framed::new(stream, FrameCodec::new(cfg.max_frame));
    let deadline = cfg.handshake_timeout;
    let node = tokio::time::timeout(deadline, server_handshake::<S, T>(&mut framed, cfg))
        .await
        .map_err(|_| TransportError::HandshakeTimeout(deadline))??;
    start(framed, node, cfg, events, true);
    Ok(())
}

/// Dials a server over TCP and runs the client handshake.
pub async fn connect<T>(
    addr: impl ToSocketAddrs,
    cfg: &TransportConfig,
) -> Result<(Peer<T>, mpsc::Receiver<Event<T>>), TransportError>
where
    T: Serialize + DeserializeOwned + Send + 'static,
{
    let deadline = cfg.handshake_timeout;
    let stream = tokio::time::timeout(deadline, TcpStream::connect(addr))
        .await
        .map_err(|_| TransportError::HandshakeTimeout(deadline))??;
    let _ = stream.set_nodelay(true);
    connect_stream(stream, cfg).await
}

/// Runs the client handshake on `stream` (TCP, or an in-memory pipe in tests).
pub async fn connect_stream<S, T>(
    stream: S,
    cfg: &TransportConfig,
) -> Result<(Peer<T>, mpsc::Receiver<Event<T>>), TransportError>
where
    S: AsyncRead + AsyncWrite + Unpin + Send + 'static,
    T: Serialize + DeserializeOwned + Send + 'static,
{
    let mut framed = Framed::new(stream, FrameCodec::new(cfg.max_frame));
    let deadline = cfg.handshake_timeout;
    let node = tokio::time::timeout(deadline, client_handshake::<S, T>(&mut framed, cfg))
        .await
        .map_err(|_| TransportError::HandshakeTimeout(deadline))??;
    let (events, rx) = mpsc::channel(cfg.queue);
    Ok((start(framed, node, cfg, events, false), rx))
}
