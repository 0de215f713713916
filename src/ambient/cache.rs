//! The shared ambient cache: an octree of records that many threads read
//! and insert into at once (ambient.c's `AMBTREE`, `avinsert`, `avstore`).
//!
//! Concurrency without a lock on reads: every octree node and every record
//! list is append-only and built from `OnceLock`s. A node's eight children
//! are created once (`OnceLock<Box<[Node; 8]>>`); a node's records form a
//! singly linked list whose links are `OnceLock<Box<Entry>>`, so an insert
//! walks to the end and sets the first empty link (retrying on the next
//! link when another thread set it first), and a lookup only ever does
//! acquire loads. Nothing is removed while the cache lives, so no reader
//! can see a freed record. A record is placed, as Radiance places it, in
//! the largest node whose half-size is at most `radii[1] * accuracy`.
//! Radiance keeps each list sorted by level and weight so that its lookup
//! can stop early; ours tests every record of a visited node with the same
//! tests, which gives the same sum.

use super::record::AmbientRecord;
use super::FTINY;
use crate::color::bright;
use glam::DVec3;
use std::sync::atomic::{AtomicU32, AtomicU64, AtomicUsize, Ordering};
use std::sync::{Arc, OnceLock, RwLock};

/// Radiance's `OCTSCALE`: how far beyond a node's cube its records reach,
/// in node sizes.
pub(crate) const OCTSCALE: f64 = 1.0;
/// Deepest node level (a guard for `-aa 0`, where nothing should be cached).
const MAX_DEPTH: u32 = 48;

/// Who hears of every record this process computes (to broadcast it).
pub type Subscriber = Arc<dyn Fn(&AmbientRecord) + Send + Sync>;

/// One record in a node's list.
pub(crate) struct Entry {
    pub(crate) rec: AmbientRecord,
    next: OnceLock<Box<Entry>>,
}

/// One octree node: its records and, once needed, its eight children.
pub(crate) struct Node {
    /// The records, one list per bounce level (the last for every level
    /// from `LEVEL_LISTS - 1` up), so a lookup at level `l` walks only the
    /// records it may use (Radiance sorts its lists by level and stops).
    heads: [OnceLock<Box<Entry>>; LEVEL_LISTS],
    kids: OnceLock<Box<[Node; 8]>>,
    /// The lowest level among this node's records (`u32::MAX` if none):
    /// Radiance looks at its sorted list's first record for this.
    min_level: AtomicU32,
    /// The box (low x y z, high x y z, f64 bits) that every record of this
    /// node and of its subtree reaches (position ± `REACH_SLACK` ×
    /// `radii[1]` × accuracy): a lookup outside it can skip the whole
    /// subtree, which no record there could have weighted.
    reach: [AtomicU64; 6],
}

/// Record lists per node (levels 0, 1, 2 and the rest).
pub(crate) const LEVEL_LISTS: usize = 4;

/// How far beyond `radii[1] * accuracy` a record's reach box goes (the
/// lookup's distance test allows 5% in squared distance; this is more).
pub(crate) const REACH_SLACK: f64 = 1.05;

impl Node {
    fn new() -> Self {
        let lo = || AtomicU64::new(f64::INFINITY.to_bits());
        let hi = || AtomicU64::new(f64::NEG_INFINITY.to_bits());
        Node {
            heads: std::array::from_fn(|_| OnceLock::new()),
            kids: OnceLock::new(),
            min_level: AtomicU32::new(u32::MAX),
            reach: [lo(), lo(), lo(), hi(), hi(), hi()],
        }
    }

    /// Whether `p` lies in the reach of some record of this subtree.
    #[inline]
    pub(crate) fn reaches(&self, p: DVec3) -> bool {
        (0..3).all(|i| {
            let lo = f64::from_bits(self.reach[i].load(Ordering::Acquire));
            let hi = f64::from_bits(self.reach[i + 3].load(Ordering::Acquire));
            p[i] >= lo && p[i] <= hi
        })
    }

    /// Grows the reach box to `lo..hi`.
    fn widen(&self, lo: DVec3, hi: DVec3) {
        let update = |a: &AtomicU64, v: f64, keep: fn(f64, f64) -> bool| {
            let _ = a.fetch_update(Ordering::AcqRel, Ordering::Acquire, |bits| {
                (!keep(f64::from_bits(bits), v)).then_some(v.to_bits())
            });
        };
        for i in 0..3 {
            update(&self.reach[i], lo[i], |cur, v| cur <= v);
            update(&self.reach[i + 3], hi[i], |cur, v| cur >= v);
        }
    }

    /// The children, if they exist.
    #[inline]
    pub(crate) fn kids(&self) -> Option<&[Node; 8]> {
        self.kids.get().map(|b| &**b)
    }

    #[inline]
    pub(crate) fn min_level(&self) -> u32 {
        self.min_level.load(Ordering::Acquire)
    }

    /// This node's records of levels `0..=level` (and, for the last
    /// list, of higher ones too), level by level, each in insertion order.
    pub(crate) fn records_upto(&self, level: u32) -> impl Iterator<Item = &AmbientRecord> {
        let lists = (level as usize).min(LEVEL_LISTS - 1) + 1;
        self.heads[..lists].iter().flat_map(|head| {
            let mut link = head;
            std::iter::from_fn(move || {
                let e = link.get()?;
                link = &e.next;
                Some(&e.rec)
            })
        })
    }

    /// Every record of this node.
    pub(crate) fn records(&self) -> impl Iterator<Item = &AmbientRecord> {
        self.records_upto(u32::MAX)
    }

    fn push(&self, rec: AmbientRecord) {
        let level = rec.level;
        let mut entry = Box::new(Entry {
            rec,
            next: OnceLock::new(),
        });
        let mut link = &self.heads[(level as usize).min(LEVEL_LISTS - 1)];
        loop {
            match link.set(entry) {
                Ok(()) => break,
                Err(back) => {
                    entry = back;
                    link = &link.get().expect("a set link has a value").next;
                }
            }
        }
        self.min_level.fetch_min(level, Ordering::AcqRel);
    }

    fn visit<'a>(&'a self, out: &mut Vec<&'a AmbientRecord>) {
        out.extend(self.records());
        if let Some(kids) = self.kids() {
            kids.iter().for_each(|k| k.visit(out));
        }
    }
}

impl Drop for Node {
    /// Frees a long list without deep recursion.
    fn drop(&mut self) {
        for head in &mut self.heads {
            let mut next = head.take();
            while let Some(mut e) = next {
                next = e.next.take();
            }
        }
    }
}

/// The ambient cache of one render (or one client): Radiance's ambient
/// octree plus the running log-average of values that `-aw` uses.
pub struct AmbientCache {
    pub(crate) root: Node,
    /// Lowest corner of the octree cube (`thescene.cuorg`).
    pub(crate) origin: DVec3,
    /// Side of the octree cube (`thescene.cusize`).
    pub(crate) size: f64,
    /// `-aa`, which fixes how deep records are placed.
    accuracy: f64,
    count: AtomicUsize,
    /// Sum of log(bright(value)) (f64 bits) and how many (`avsum`, `navsum`).
    log_sum: AtomicU64,
    log_count: AtomicU32,
    subscriber: RwLock<Option<Subscriber>>,
}

impl AmbientCache {
    /// An empty cache over the cube at `origin` with side `size` (the
    /// scene's cube, as oconv makes it), for ambient accuracy `accuracy`.
    pub fn new(origin: DVec3, size: f64, accuracy: f64) -> Self {
        AmbientCache {
            root: Node::new(),
            origin,
            size,
            accuracy: accuracy.max(0.0),
            count: AtomicUsize::new(0),
            log_sum: AtomicU64::new(0f64.to_bits()),
            log_count: AtomicU32::new(0),
            subscriber: RwLock::new(None),
        }
    }

    /// Sets who is told of every record inserted with [`insert_local`]
    /// (records computed here); replaces any earlier subscriber.
    ///
    /// [`insert_local`]: AmbientCache::insert_local
    pub fn set_subscriber(&self, f: impl Fn(&AmbientRecord) + Send + Sync + 'static) {
        *self.subscriber.write().unwrap_or_else(|e| e.into_inner()) = Some(Arc::new(f));
    }

    /// Inserts a record made elsewhere (another client, a file) after
    /// checking every field; it is not handed to the subscriber. Returns
    /// whether it was valid and inserted.
    pub fn insert(&self, rec: AmbientRecord) -> bool {
        if rec.validate().is_err() {
            return false;
        }
        self.store(rec);
        true
    }

    /// Inserts a record computed here, checks it like [`insert`], and hands
    /// it to the subscriber.
    ///
    /// [`insert`]: AmbientCache::insert
    pub fn insert_local(&self, rec: AmbientRecord) -> bool {
        if !self.insert(rec) {
            return false;
        }
        let sub = self
            .subscriber
            .read()
            .unwrap_or_else(|e| e.into_inner())
            .clone();
        if let Some(f) = sub {
            f(&rec);
        }
        true
    }

    /// Number of records held.
    pub fn len(&self) -> usize {
        self.count.load(Ordering::Acquire)
    }

    /// Whether the cache holds no record.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// A copy of every record held (for `-af` files and seeding).
    pub fn records(&self) -> Vec<AmbientRecord> {
        let mut refs = Vec::with_capacity(self.len());
        self.root.visit(&mut refs);
        refs.into_iter().copied().collect()
    }

    /// The log-average bookkeeping of `avstore`: (sum of logs, count).
    pub(crate) fn log_average(&self) -> (f64, u32) {
        (
            f64::from_bits(self.log_sum.load(Ordering::Acquire)),
            self.log_count.load(Ordering::Acquire),
        )
    }

    /// Places a valid record in the tree (`avstore` + `avinsert`).
    fn store(&self, rec: AmbientRecord) {
        let b = bright(rec.value);
        if b > FTINY {
            let l = b.ln();
            let _ = self
                .log_sum
                .fetch_update(Ordering::AcqRel, Ordering::Acquire, |bits| {
                    Some((f64::from_bits(bits) + l).to_bits())
                });
            self.log_count.fetch_add(1, Ordering::AcqRel);
        }
        let mut node = &self.root;
        let mut corner = self.origin;
        let mut s = self.size;
        let mut depth = 0;
        // Every node on the way down reaches where the record reaches,
        // before the record is in a list (a reader that sees the record
        // sees the boxes that lead to it).
        let r = DVec3::splat(rec.radii[1] * self.accuracy * REACH_SLACK);
        let (lo, hi) = (rec.pos - r, rec.pos + r);
        node.widen(lo, hi);
        while s * (OCTSCALE / 2.0) > rec.radii[1] * self.accuracy && depth < MAX_DEPTH {
            depth += 1;
            let kids = node
                .kids
                .get_or_init(|| Box::new(std::array::from_fn(|_| Node::new())));
            s *= 0.5;
            let mut branch = 0;
            for i in 0..3 {
                if rec.pos[i] > corner[i] + s {
                    corner[i] += s;
                    branch |= 1 << i;
                }
            }
            node = &kids[branch];
            node.widen(lo, hi);
        }
        node.push(rec);
        self.count.fetch_add(1, Ordering::AcqRel);
    }
}
