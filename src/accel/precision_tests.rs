//! Tests of the precision of the BVH's f32 box tests: each term of the
//! slack in `bvh.rs` is needed by one of these, and the culling survives it.

use super::tests::{brute_force, direction, point, random_object};
use super::{Geometry, Surface};
use crate::object::testutil::{flat, object, ray_to};
use crate::raytrace::Ray;
use glam::DVec3;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

/// Axis-aligned rays onto flat polygons far from the origin: zero direction
/// components and zero-thickness bounds, where f32 box tests go wrong first.
#[test]
fn axis_rays_onto_flat_polygons_far_away() {
    let z = 1e6 + 0.1;
    let tile = |x: f64, y: f64| {
        let s = 1e-3;
        let pts = [x, y, z, x + s, y, z, x + s, y + s, z, x, y + s, z];
        Surface {
            object: object("polygon", &pts),
            prim: 0,
        }
    };
    let base = DVec3::new(1e6, 1e6, z);
    let surfaces = (0..100)
        .map(|i| {
            tile(
                base.x + (i % 10) as f64 * 1e-3,
                base.y + (i / 10) as f64 * 1e-3,
            )
        })
        .collect();
    let g = Geometry::from_surfaces(surfaces, Vec::new());
    let mut tests = 0;
    for i in 1..100 {
        for j in 1..100 {
            let p = DVec3::new(base.x + i as f64 * 1e-4, base.y + j as f64 * 1e-4, z);
            for d in [-DVec3::Z, DVec3::Z] {
                let ray = Ray::new(p - d * 2.0, d);
                let hit = g.intersect(&ray, None, f64::INFINITY, &mut tests);
                assert!(hit.is_some(), "missed the tiles at {p}");
                assert!((hit.unwrap().t - 2.0).abs() < 1e-9);
            }
        }
    }
}

/// The slack keeps the box tests conservative without killing the culling:
/// among 2000 small objects a ray tests only a few, near or far from 0.
#[test]
fn culling_stays_effective() {
    for offset in [DVec3::ZERO, DVec3::splat(1e6)] {
        let mut rng = Pcg64::seed_from_u64(5);
        let surfaces = (0..2000)
            .map(|prim| {
                let c = point(&mut rng, offset, 10.0);
                let object = random_object(&mut rng, c, 0.6);
                Surface { object, prim }
            })
            .collect();
        let g = Geometry::from_surfaces(surfaces, Vec::new());
        let (mut tests, mut hits) = (0, 0);
        for _ in 0..1000 {
            let ray = Ray::new(point(&mut rng, offset, 10.0), direction(&mut rng));
            hits += g.intersect(&ray, None, f64::INFINITY, &mut tests).is_some() as u32;
        }
        eprintln!("{offset}: {} tests per ray, {hits} hits", tests / 1000);
        assert!(hits > 100 && tests < 1000 * 60, "{offset}: {tests} tests");
    }
}

/// Rays from far away aimed at the edges of a square: the hits lie on the
/// faces of its (flat) box, where the f32 rounding of long slab distances,
/// and of origins far from 0, would cull them if the box test did not
/// allow for it.
#[test]
fn long_rays_onto_box_edges() {
    for (size, range) in [(1.0, 1e2..1e5), (1e-3, 1e5..1e7)] {
        let sq = flat(&[
            [0.0, 0.0, 0.0],
            [1.0, 0.0, 0.0],
            [1.0, 1.0, 0.0],
            [0.0, 1.0, 0.0],
        ]);
        let sq: Vec<f64> = sq.iter().map(|x| x * size).collect();
        let surfaces = vec![Surface {
            object: object("polygon", &sq),
            prim: 0,
        }];
        let g = Geometry::from_surfaces(surfaces, Vec::new());
        let mut rng = Pcg64::seed_from_u64(3);
        let mut tests = 0;
        for k in 0..20000 {
            let s: f64 = rng.random();
            let target = match k % 4 {
                0 => DVec3::new(s, 0.0, 0.0),
                1 => DVec3::new(1.0, s, 0.0),
                2 => DVec3::new(s, 1.0, 0.0),
                _ => DVec3::new(0.0, s, 0.0),
            } * size;
            let mut d = direction(&mut rng);
            if d.z.abs() < 1e-3 {
                continue;
            }
            if d.z > 0.0 {
                d = -d;
            }
            let ray = Ray::new(target - d * rng.random_range(range.clone()), d);
            let want = brute_force(&g, &ray, None, f64::INFINITY);
            let got = g
                .intersect(&ray, None, f64::INFINITY, &mut tests)
                .map(|h| h.t);
            assert_eq!(got, want, "{ray:?}");
        }
    }
}

/// A ray starting next to a small polygon at 1e6, where f32 rounds the
/// origin by 0.031 (half the f32 spacing there is 0.03125): the box test
/// must allow for the shift or it culls the hit.
#[test]
fn origin_rounding_near_large_coordinates() {
    let (x, y, z) = (1e6 + 0.001, 1e6, 1e6);
    let sq = flat(&[
        [x, y, z],
        [x + 0.01, y, z],
        [x + 0.01, y + 0.01, z],
        [x, y + 0.01, z],
    ]);
    let surfaces = vec![Surface {
        object: object("polygon", &sq),
        prim: 0,
    }];
    let g = Geometry::from_surfaces(surfaces, Vec::new());
    let mut tests = 0;
    for k in 0..10 {
        let org = DVec3::new(1e6 + 0.031, y + 0.005, z + 0.2 + 0.1 * k as f64);
        assert_eq!(org.x as f32, 1e6, "the origin must round");
        let ray = ray_to(org, DVec3::new(x + 0.0005, y + 0.005, z));
        let hit = g.intersect(&ray, None, f64::INFINITY, &mut tests);
        assert_eq!(hit.map(|h| h.t), brute_force(&g, &ray, None, f64::INFINITY));
        assert!(hit.is_some());
    }
}
