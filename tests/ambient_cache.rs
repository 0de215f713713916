//! The ambient cache under concurrent inserts and lookups, and a small
//! measurement of lookups per second against one global `RwLock`.

use glam::DVec3;
use radfarm::ambient::{AmbientCache, AmbientParams, AmbientQuery, AmbientRecord};
use radfarm::random::RandomKey;
use std::sync::RwLock;
use std::time::Instant;

/// Records on a floor 20 units wide, radii between 1 and 3.
fn record(thread: u32, i: u32) -> AmbientRecord {
    let k = RandomKey::pixel(7, thread, i, 0);
    let r0 = 1.0 + 2.0 * k.get(2);
    AmbientRecord {
        pos: DVec3::new(k.get(0) * 20.0 - 10.0, k.get(1) * 20.0 - 10.0, 0.0),
        normal: DVec3::Z,
        up: DVec3::X,
        level: 0,
        weight: 1.0,
        radii: [r0, r0 * 1.3],
        value: DVec3::splat(1.0 + k.get(3)),
        pos_gradient: [0.0; 2],
        dir_gradient: [0.0; 2],
        corral: 0,
    }
}

fn query(thread: u32, i: u32) -> AmbientQuery {
    let k = RandomKey::pixel(9, thread, i, 0);
    AmbientQuery::new(
        DVec3::new(k.get(0) * 20.0 - 10.0, k.get(1) * 20.0 - 10.0, 0.0),
        DVec3::Z,
        0,
        1.0,
    )
}

fn params() -> AmbientParams {
    AmbientParams::for_scene(24.0)
}

fn new_cache() -> AmbientCache {
    AmbientCache::new(DVec3::splat(-12.0), 24.0, params().accuracy)
}

#[test]
fn concurrent_inserts_and_lookups_keep_every_record() {
    const THREADS: u32 = 4;
    const PER: u32 = 1500;
    let cache = new_cache();
    let p = params();
    let found = std::sync::atomic::AtomicU64::new(0);
    std::thread::scope(|s| {
        for t in 0..THREADS {
            let (cache, p, found) = (&cache, &p, &found);
            s.spawn(move || {
                for i in 0..PER {
                    assert!(cache.insert(record(t, i)));
                    if let Some((v, w)) = cache.lookup(&query(t, i), p) {
                        assert!(
                            w > 0.0 && v.x >= 1.0 - 1e-9 && v.x <= 2.0 + 1e-9,
                            "{v:?} {w}"
                        );
                        found.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
                    }
                }
            });
        }
    });
    assert_eq!(cache.len(), (THREADS * PER) as usize);
    let mut got: Vec<[u64; 3]> = cache
        .records()
        .iter()
        .map(|r| r.pos.to_array().map(f64::to_bits))
        .collect();
    let mut want: Vec<[u64; 3]> = (0..THREADS)
        .flat_map(|t| (0..PER).map(move |i| record(t, i).pos.to_array().map(f64::to_bits)))
        .collect();
    got.sort_unstable();
    want.sort_unstable();
    assert_eq!(got, want, "every record inserted is held exactly once");
    assert!(
        found.into_inner() > u64::from(THREADS * PER / 2),
        "lookups find records as they arrive"
    );
}

/// Runs `readers` threads doing `n` lookups each while one thread inserts
/// `n / 10` records; returns lookups per second and the sum of values seen.
fn measure(
    readers: u32,
    n: u32,
    lookup: &(impl Fn(&AmbientQuery) -> Option<f64> + Sync),
    insert: &(impl Fn(AmbientRecord) + Sync),
) -> (f64, f64) {
    let start = Instant::now();
    let sums: Vec<f64> = std::thread::scope(|s| {
        s.spawn(|| (0..n / 10).for_each(|i| insert(record(99, i))));
        let hs: Vec<_> = (0..readers)
            .map(|t| s.spawn(move || (0..n).filter_map(|i| lookup(&query(t, i))).sum::<f64>()))
            .collect();
        hs.into_iter().map(|h| h.join().unwrap()).collect()
    });
    let secs = start.elapsed().as_secs_f64();
    (f64::from(readers * n) / secs, sums.iter().sum())
}

#[test]
fn lookups_per_second_against_one_rwlock() {
    let p = params();
    let ours = new_cache();
    let locked = RwLock::new(new_cache());
    for i in 0..4000 {
        ours.insert(record(0, i));
        locked.write().unwrap().insert(record(0, i));
    }
    let n = 20_000;
    // Warm up, then the best of three alternating runs of each.
    measure(2, n / 4, &|q| ours.lookup(q, &p).map(|v| v.0.x), &|_| {});
    let (mut ours_rate, mut lock_rate, mut s1, mut s2) = (0f64, 0f64, 0.0, 0.0);
    for _ in 0..3 {
        let (r, s) = measure(
            2,
            n,
            &|q| locked.read().unwrap().lookup(q, &p).map(|v| v.0.x),
            &|r| {
                locked.write().unwrap().insert(r);
            },
        );
        (lock_rate, s2) = (lock_rate.max(r), s);
        let (r, s) = measure(2, n, &|q| ours.lookup(q, &p).map(|v| v.0.x), &|r| {
            ours.insert(r);
        });
        (ours_rate, s1) = (ours_rate.max(r), s);
    }
    eprintln!(
        "ambient cache lookups/s with 2 readers and 1 writer: lock-free {ours_rate:.0}, one RwLock {lock_rate:.0} (ratio {:.2})",
        ours_rate / lock_rate
    );
    assert_eq!(ours.len(), 4000 + 3 * n as usize / 10);
    assert_eq!(locked.read().unwrap().len(), ours.len());
    assert!(s1 > 0.0 && s2 > 0.0);
}
