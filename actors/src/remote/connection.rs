//! One admitted connection: a reader task and a writer task on tokio, the
//! heartbeats both ways, and the [`Peer`] handle that sends on it.
//!
//! No Radiance counterpart. The reader decodes every frame (off the actix
//! threads), checks it is for an actor this node hosts and hands it on as an
//! [`Event`]; any fault ends this connection only, with one
//! [`Event::Down`]. The writer sends queued frames, batching what is queued
//! into one flush, and a heartbeat every interval.

use std::marker::PhantomData;
use std::sync::atomic::{AtomicBool, AtomicU64, Ordering};
use std::sync::Arc;
use std::time::Duration;

use bytes::Bytes;
use futures::stream::{SplitSink, SplitStream};
use futures::{SinkExt, StreamExt};
use serde::{de::DeserializeOwned, Serialize};
use tokio::io::{AsyncRead, AsyncWrite};
use tokio::sync::{mpsc, oneshot};
use tokio_util::codec::{Framed, FramedParts};

use super::error::TransportError;
use super::frame::{decode, encode, encode_message, Envelope, NodeId, Wire};
use super::handshake::FramedStream;
use super::watched::{LastHeard, Watched};
use super::TransportConfig;

/// A connection's number, unique in this process.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord)]
pub struct ConnId(pub u64);

impl ConnId {
    fn next() -> ConnId {
        static NEXT: AtomicU64 = AtomicU64::new(1);
        ConnId(NEXT.fetch_add(1, Ordering::Relaxed))
    }
}

/// What a connection reports.
#[derive(Debug)]
pub enum Event<T> {
    /// A client was admitted (listening side only; it comes before any of
    /// that connection's messages).
    Up(Peer<T>),
    /// A message for one of this node's actors.
    Message {
        /// The connection it came on.
        conn: ConnId,
        /// The message.
        envelope: Envelope<T>,
    },
    /// The connection is closed; nothing more comes from it.
    Down {
        /// The connection.
        conn: ConnId,
        /// The peer it was with.
        node: NodeId,
        /// Why.
        error: TransportError,
    },
    /// A connection failed its handshake (listening side only).
    Refused {
        /// Where it came from.
        addr: std::net::SocketAddr,
        /// Why.
        error: TransportError,
    },
}

#[derive(Debug)]
enum Outbound {
    Frame(Bytes),
    Close,
}

/// The sending end of one connection. Cheap to clone. Dropping handles does
/// not close the connection: [`Peer::close`] does, and so does dropping the
/// receiver of its events.
#[derive(Debug)]
pub struct Peer<T> {
    conn: ConnId,
    node: NodeId,
    cap: usize,
    tx: mpsc::Sender<Outbound>,
    /// Set before [`Event::Down`] is sent.
    down: Arc<AtomicBool>,
    _body: PhantomData<fn(T)>,
}

impl<T> Clone for Peer<T> {
    fn clone(&self) -> Self {
        Peer {
            conn: self.conn,
            node: self.node.clone(),
            cap: self.cap,
            tx: self.tx.clone(),
            down: self.down.clone(),
            _body: PhantomData,
        }
    }
}

impl<T> Peer<T> {
    /// The connection's number.
    pub fn conn(&self) -> ConnId {
        self.conn
    }

    /// The peer's identity, as it proved in the handshake.
    pub fn node(&self) -> &NodeId {
        &self.node
    }
}

impl<T: Serialize> Peer<T> {
    /// Encodes and queues a message; waits while the queue is full.
    pub async fn send(&self, envelope: &Envelope<T>) -> Result<(), TransportError> {
        self.send_frame(encode_message(envelope)?).await
    }

    /// Whether `frame` may be queued: the connection is up and the frame
    /// is within the cap (a frame over it fails this send only).
    fn check_frame(&self, frame: &Bytes) -> Result<(), TransportError> {
        if self.down.load(Ordering::Acquire) {
            return Err(TransportError::NotConnected);
        }
        if frame.len() > self.cap {
            return Err(TransportError::MessageTooLarge {
                len: frame.len(),
                cap: self.cap,
            });
        }
        Ok(())
    }

    /// Queues a message encoded once by [`super::encode_message`], so one
    /// encoding can go to many peers. A frame over the cap fails this send
    /// only.
    pub async fn send_frame(&self, frame: Bytes) -> Result<(), TransportError> {
        self.check_frame(&frame)?;
        self.tx
            .send(Outbound::Frame(frame))
            .await
            .map_err(|_| TransportError::NotConnected)
    }

    /// Queues a frame without waiting, for callers on an actor's thread.
    /// A full queue means the peer cannot keep up: the frame is refused
    /// ([`TransportError::Overloaded`]) and the connection is closed.
    pub fn try_send_frame(&self, frame: Bytes) -> Result<(), TransportError> {
        self.check_frame(&frame)?;
        match self.tx.try_send(Outbound::Frame(frame)) {
            Ok(()) => Ok(()),
            Err(mpsc::error::TrySendError::Closed(_)) => Err(TransportError::NotConnected),
            Err(mpsc::error::TrySendError::Full(_)) => {
                self.down.store(true, Ordering::Release);
                let tx = self.tx.clone();
                if let Ok(rt) = tokio::runtime::Handle::try_current() {
                    rt.spawn(async move { tx.send(Outbound::Close).await });
                }
                Err(TransportError::Overloaded)
            }
        }
    }

    /// Whether the connection is known to be down.
    pub fn is_down(&self) -> bool {
        self.down.load(Ordering::Acquire)
    }

    /// Closes the connection after what is already queued.
    pub async fn close(&self) {
        let _ = self.tx.send(Outbound::Close).await;
    }
}

/// Runs an admitted connection with `node`. With `announce`, the first
/// event is [`Event::Up`].
pub fn start<S, T>(
    framed: FramedStream<S>,
    node: NodeId,
    cfg: &TransportConfig,
    events: mpsc::Sender<Event<T>>,
    announce: bool,
) -> Peer<T>
where
    S: AsyncRead + AsyncWrite + Unpin + Send + 'static,
    T: Serialize + DeserializeOwned + Send + 'static,
{
    let last = LastHeard::now();
    let framed = watch(framed, last.clone());
    let (tx, rx) = mpsc::channel(cfg.queue);
    let peer = Peer {
        conn: ConnId::next(),
        node,
        cap: cfg.max_frame,
        tx,
        down: Arc::new(AtomicBool::new(false)),
        _body: PhantomData,
    };
    let (sink, stream) = framed.split();
    let (done_tx, done_rx) = oneshot::channel();
    let (kill_tx, kill_rx) = oneshot::channel();
    let queue = (peer.tx.clone(), rx);
    let writer = tokio::spawn(write_loop(
        sink,
        queue,
        cfg.heartbeat_interval,
        done_tx,
        kill_rx,
    ));
    let reader = Reader {
        conn: peer.conn,
        node: peer.node.clone(),
        cfg: cfg.clone(),
        events,
    };
    let up = announce.then(|| peer.clone());
    let down = peer.down.clone();
    tokio::spawn(async move {
        let error = reader.run(stream, last, up, done_rx).await;
        down.store(true, Ordering::Release);
        // Tell the peer why (the writer sends it as `Refused`), report the
        // connection down at once, then give the writer a moment to finish
        // before making sure it is gone.
        let _ = kill_tx.send(error.to_string());
        let event = Event::Down {
            conn: reader.conn,
            node: reader.node,
            error,
        };
        let _ = reader.events.send(event).await;
        let abort = writer.abort_handle();
        if tokio::time::timeout(Duration::from_secs(1), writer)
            .await
            .is_err()
        {
            abort.abort();
        }
    });
    peer
}

/// The same framed stream, its reads noted in `last`.
fn watch<S: AsyncRead + AsyncWrite>(
    framed: FramedStream<S>,
    last: LastHeard,
) -> FramedStream<Watched<S>> {
    let old = framed.into_parts();
    let mut parts = FramedParts::new::<Bytes>(Watched::new(old.io, last), old.codec);
    parts.read_buf = old.read_buf;
    parts.write_buf = old.write_buf;
    Framed::from_parts(parts)
}

struct Reader<T> {
    conn: ConnId,
    node: NodeId,
    cfg: TransportConfig,
    events: mpsc::Sender<Event<T>>,
}

impl<T: DeserializeOwned> Reader<T> {
    /// Reads until the connection fails; returns why.
    async fn run<S>(
        &self,
        mut stream: SplitStream<FramedStream<S>>,
        last: LastHeard,
        up: Option<Peer<T>>,
        mut writer_done: oneshot::Receiver<TransportError>,
    ) -> TransportError
    where
        S: AsyncRead + AsyncWrite,
    {
        if let Some(peer) = up {
            if self.events.send(Event::Up(peer)).await.is_err() {
                return TransportError::ClosedLocally;
            }
        }
        let timeout = self.cfg.heartbeat_timeout;
        let silence = tokio::time::sleep_until(last.get() + timeout);
        tokio::pin!(silence);
        loop {
            let frame = tokio::select! {
                frame = stream.next() => frame,
                w = &mut writer_done => return w.unwrap_or(TransportError::ClosedLocally),
                () = &mut silence => {
                    // Any byte heard since counts, even inside a frame.
                    let due = last.get() + timeout;
                    if due <= tokio::time::Instant::now() {
                        return TransportError::HeartbeatTimeout(timeout);
                    }
                    silence.as_mut().reset(due);
                    continue;
                }
            };
            let wire = match frame {
                None => return TransportError::Closed,
                Some(Err(e)) => return e,
                Some(Ok(bytes)) => match decode::<T>(&bytes) {
                    Ok(wire) => wire,
                    Err(e) => return e,
                },
            };
            match wire {
                Wire::Heartbeat => {}
                Wire::Message(envelope) => {
                    if !self.cfg.actors.contains(&envelope.to) {
                        return TransportError::UnknownActor(envelope.to);
                    }
                    let event = Event::Message {
                        conn: self.conn,
                        envelope,
                    };
                    if self.events.send(event).await.is_err() {
                        return TransportError::ClosedLocally;
                    }
                }
                Wire::Refused { reason } => return TransportError::Refused(reason),
                other => {
                    return TransportError::Unexpected {
                        expected: "Message or Heartbeat",
                        got: other.kind(),
                    }
                }
            }
        }
    }
}

/// Sends queued frames (all that are queued, then one flush) and a heartbeat
/// every `interval`; reports why it stopped on `done`. On `kill` it sends the
/// reason as `Refused` and stops. It holds a sender of its own queue, so the
/// queue stays open when every [`Peer`] is dropped.
async fn write_loop<S>(
    mut sink: SplitSink<FramedStream<S>, Bytes>,
    (_keep, mut rx): (mpsc::Sender<Outbound>, mpsc::Receiver<Outbound>),
    interval: Duration,
    done: oneshot::Sender<TransportError>,
    mut kill: oneshot::Receiver<String>,
) where
    S: AsyncRead + AsyncWrite,
{
    let heartbeat = encode(&Wire::<()>::Heartbeat).expect("a heartbeat encodes");
    let mut tick = tokio::time::interval(interval);
    tick.set_missed_tick_behavior(tokio::time::MissedTickBehavior::Delay);
    let error = loop {
        let out = tokio::select! {
            out = rx.recv() => out,
            _ = tick.tick() => Some(Outbound::Frame(heartbeat.clone())),
            reason = &mut kill => {
                if let Ok(reason) = reason {
                    if let Ok(refused) = encode(&Wire::<()>::Refused { reason }) {
                        let _ = sink.send(refused).await;
                    }
                }
                return;
            }
        };
        match out {
            Some(Outbound::Frame(frame)) => {
                if let Err(e) = feed_queued(&mut sink, &mut rx, frame).await {
                    break e;
                }
            }
            Some(Outbound::Close) | None => {
                let _ = sink.close().await;
                break TransportError::ClosedLocally;
            }
        }
    };
    let _ = done.send(error);
}

/// Feeds `first` and every frame already queued behind it, then flushes.
/// A queued `Close` closes the sink after the frames before it.
async fn feed_queued<S>(
    sink: &mut SplitSink<FramedStream<S>, Bytes>,
    rx: &mut mpsc::Receiver<Outbound>,
    first: Bytes,
) -> Result<(), TransportError>
where
    S: AsyncRead + AsyncWrite,
{
    sink.feed(first).await?;
    for _ in 0..64 {
        match rx.try_recv() {
            Ok(Outbound::Frame(frame)) => sink.feed(frame).await?,
            Ok(Outbound::Close) => {
                sink.close().await?;
                return Err(TransportError::ClosedLocally);
            }
            Err(_) => break,
        }
    }
    sink.flush().await
}
