//! Statistics of a distributed render, per client and for the job, as the
//! paper's server collects them (section 4) and as `--stats FILE.json` writes
//! them.

use serde::{Deserialize, Serialize};

use crate::messages::ClientId;

/// One client's account of a job.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct ClientStats {
    /// The client's id.
    pub client: u32,
    /// Its name (host).
    pub name: String,
    /// Worker threads.
    pub threads: u32,
    /// Pieces rendered and sent (including ones later refused as late).
    pub pieces: u64,
    /// Pieces given back on a revoke.
    pub released: u64,
    /// Pieces that failed.
    pub failed: u64,
    /// Rays traced, all kinds.
    pub rays: u64,
    /// Primary rays traced.
    pub primary_rays: u64,
    /// Thread-seconds spent rendering.
    pub busy_secs: f64,
    /// Thread-seconds not rendering, from admission to shutdown.
    pub idle_secs: f64,
    /// Messages this client sent.
    pub messages_sent: u64,
    /// Messages this client received.
    pub messages_received: u64,
    /// Bytes it sent (MessagePack size).
    pub bytes_sent: u64,
    /// Bytes it received (MessagePack size).
    pub bytes_received: u64,
    /// Ambient records it made and sent out.
    pub ambient_sent: u64,
    /// Ambient records from other clients it inserted.
    pub ambient_received: u64,
    /// Duplicate ambient batches it dropped.
    pub ambient_duplicates: u64,
    /// Pieces that went on without their base line above.
    pub speculated: u64,
    /// Pixels recomputed when those lines arrived.
    pub reconciled_pixels: u64,
    /// Base lines it published.
    pub lines_published: u64,
}

/// The job's account, written by the server when the job ends.
#[derive(Clone, Debug, Default, PartialEq, Serialize, Deserialize)]
pub struct JobStats {
    /// Strategy name.
    pub strategy: String,
    /// Wall-clock seconds from the first admission to the last piece.
    pub wall_secs: f64,
    /// Pieces in the job.
    pub pieces: u64,
    /// Results refused because the sender no longer held the piece.
    pub late_results: u64,
    /// Pieces handed out again after a loss or failure.
    pub reassigned: u64,
    /// Clients declared lost.
    pub lost_clients: u64,
    /// Revokes sent: static load balancing, and windows taken over by an
    /// idle client at the end of a frame.
    pub revokes: u64,
    /// Bars moved by load balancing.
    pub bars_moved: u64,
    /// Base lines the relay forwarded to another client.
    pub lines_relayed: u64,
    /// Base lines published twice (ignored by the relay).
    pub lines_duplicate: u64,
    /// Ambient batches forwarded.
    pub ambient_batches: u64,
    /// One entry per client.
    pub clients: Vec<ClientStats>,
}

impl JobStats {
    /// The entry of `client`, if it reported.
    pub fn client(&self, client: ClientId) -> Option<&ClientStats> {
        self.clients.iter().find(|c| c.client == client.0)
    }

    /// The sum of one counter over all clients.
    pub fn total(&self, f: impl Fn(&ClientStats) -> u64) -> u64 {
        self.clients.iter().map(f).sum()
    }
}

/// The size a message takes on the wire (its MessagePack encoding).
pub fn wire_size<T: Serialize>(msg: &T) -> u64 {
    rmp_serde::to_vec(msg).map_or(0, |v| v.len() as u64)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::layout::Rect;
    use crate::messages::{PieceCounters, PieceId, PixelBlock, ToServer};

    #[test]
    fn pixel_blocks_travel_as_one_binary_value() {
        let rect = Rect {
            x0: 0,
            y0: 0,
            x1: 100,
            y1: 100,
        };
        let rgb = vec![[0.5f32, 1.0, 2.0]; 100 * 100];
        let block = PixelBlock::from_rgb(rect, &rgb);
        assert_eq!(block.data.0.len(), 120_000);
        let msg = ToServer::Done {
            client: ClientId(1),
            piece: PieceId(2),
            pixels: block,
            counters: PieceCounters::default(),
        };
        let size = wire_size(&msg);
        assert!((120_000..120_100).contains(&size), "{size} bytes");
        let back: ToServer = rmp_serde::from_slice(&rmp_serde::to_vec(&msg).unwrap()).unwrap();
        assert_eq!(back, msg);
        if let ToServer::Done { pixels, .. } = back {
            assert_eq!(pixels.rgb(9_999), [0.5, 1.0, 2.0]);
        }
    }

    #[test]
    fn stats_serialise_to_json() {
        let s = JobStats {
            strategy: "window".into(),
            clients: vec![ClientStats {
                client: 3,
                rays: 7,
                ..Default::default()
            }],
            ..Default::default()
        };
        let j = serde_json::to_string(&s).unwrap();
        assert!(j.contains("\"rays\":7"), "{j}");
        assert_eq!(s.client(ClientId(3)).map(|c| c.rays), Some(7));
        assert_eq!(s.total(|c| c.rays), 7);
    }
}
