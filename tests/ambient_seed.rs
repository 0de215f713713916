//! Seeding and sharing: records made by one calculation, handed over
//! through the subscriber (as the actors broadcast them) or a snapshot,
//! save the other calculation its hemisphere rays.

use glam::DVec3;
use radfarm::ambient::{AmbientCalc, AmbientParams, AmbientQuery, AmbientSample, AmbientTracer};
use radfarm::color::Color;
use radfarm::random::RandomKey;
use std::sync::{Arc, Mutex};

/// A sky whose brightness varies with direction and, slowly, with place.
struct Sky {
    rays: u64,
}

impl AmbientTracer for Sky {
    fn trace_sample(&mut self, s: &AmbientSample) -> Option<(Color, f64)> {
        self.rays += 1;
        let l = 1.0 + 0.5 * s.ray.dir.x.max(0.0) + 0.02 * s.ray.org.x;
        Some((Color::splat(l), 3.0))
    }
}

fn params() -> AmbientParams {
    AmbientParams {
        bounces: 1,
        divisions: 256,
        ..AmbientParams::for_scene(20.0)
    }
}

fn points(n: u32, seed: u32) -> Vec<DVec3> {
    (0..n)
        .map(|i| {
            let k = RandomKey::pixel(seed, i, 0, 0);
            DVec3::new(k.get(0) * 16.0 - 8.0, k.get(1) * 16.0 - 8.0, 0.0)
        })
        .collect()
}

/// Shades the points, returning their values and the rays traced.
fn shade(calc: &AmbientCalc, pts: &[DVec3], seed: u32) -> (Vec<f64>, u64) {
    let mut sky = Sky { rays: 0 };
    let v = pts
        .iter()
        .enumerate()
        .map(|(i, p)| {
            let q = AmbientQuery::new(*p, DVec3::Z, 0, 1.0);
            calc.multambient(
                &q,
                Color::ONE,
                None,
                RandomKey::pixel(seed, i as u32, 0, 1),
                &mut sky,
            )
            .x
        })
        .collect();
    (v, sky.rays)
}

#[test]
fn a_seeded_calculation_traces_fewer_rays_and_agrees() {
    let origin = DVec3::splat(-10.0);
    let pts = points(400, 1);
    let first = AmbientCalc::new(params(), origin);
    let (v1, rays1) = shade(&first, &pts, 1);
    assert!(rays1 > 0 && !first.cache.is_empty());
    // Seed a second calculation with the first one's records, then shade
    // other points over the same floor.
    let seeded = AmbientCalc::new(params(), origin);
    assert!(first
        .cache
        .records()
        .into_iter()
        .all(|r| seeded.cache.insert(r)));
    let unseeded = AmbientCalc::new(params(), origin);
    let other = points(400, 2);
    let (vs, rays_seeded) = shade(&seeded, &other, 2);
    let (vu, rays_unseeded) = shade(&unseeded, &other, 2);
    eprintln!("rays: unseeded {rays_unseeded}, seeded {rays_seeded}");
    assert!(
        rays_seeded * 3 < rays_unseeded,
        "seeded {rays_seeded} unseeded {rays_unseeded}"
    );
    let diff = vs
        .iter()
        .zip(&vu)
        .map(|(a, b)| (a - b).abs() / b)
        .sum::<f64>()
        / vs.len() as f64;
    assert!(diff < 0.02, "seeded and unseeded differ by {diff}");
    assert!(v1.iter().all(|v| (0.8..1.5).contains(v)));
}

#[test]
fn two_clients_sharing_through_subscribers_compute_fewer_records() {
    let origin = DVec3::splat(-10.0);
    let pts = points(600, 3);
    let (left, right) = pts.split_at(300);
    let alone = |share: bool| {
        let a = Arc::new(AmbientCalc::new(params(), origin));
        let b = Arc::new(AmbientCalc::new(params(), origin));
        if share {
            // What the ambient-store actors do: every new record of one
            // client is inserted into the other's cache (and not sent back).
            let (bb, aa) = (Arc::downgrade(&b), Arc::downgrade(&a));
            a.cache.set_subscriber(move |r| {
                if let Some(b) = bb.upgrade() {
                    assert!(b.cache.insert(*r));
                }
            });
            b.cache.set_subscriber(move |r| {
                if let Some(a) = aa.upgrade() {
                    assert!(a.cache.insert(*r));
                }
            });
        }
        let rays = Mutex::new(0);
        std::thread::scope(|s| {
            // Both clients shade interleaved halves of the same floor.
            for (calc, half, seed) in [(&a, left, 10), (&b, right, 11)] {
                let rays = &rays;
                s.spawn(move || *rays.lock().unwrap() += shade(calc, half, seed).1);
            }
        });
        let made = a.counts().1 + b.counts().1;
        if share {
            assert_eq!(
                a.cache.len() as u64,
                made,
                "each record reaches the other exactly once"
            );
            assert_eq!(b.cache.len(), a.cache.len());
        }
        (made, rays.into_inner().unwrap())
    };
    let (made_alone, rays_alone) = alone(false);
    let (made_shared, rays_shared) = alone(true);
    eprintln!("records: alone {made_alone}, shared {made_shared}; rays: alone {rays_alone}, shared {rays_shared}");
    assert!(made_shared < made_alone, "sharing saves records");
}
