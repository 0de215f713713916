//! Tests of the BVH against brute force, of leaving surfaces at large
//! offsets, and of distant sources.

use super::bvh::{outward, Bvh};
use super::{Geometry, Hit, Surface};
use crate::object::testutil::{object, prim, try_prim};
use crate::object::{DistantSource, Object};
use crate::raytrace::Ray;
use crate::scene::SceneDescription;
use glam::DVec3;
use proptest::prelude::*;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;

/// A random unit vector; one in eight is along an axis.
pub(super) fn direction(rng: &mut Pcg64) -> DVec3 {
    if rng.random_range(0..8) == 0 {
        let mut d = DVec3::ZERO;
        d[rng.random_range(0..3)] = if rng.random() { 1.0 } else { -1.0 };
        return d;
    }
    loop {
        let v = DVec3::new(rng.random(), rng.random(), rng.random()) * 2.0 - 1.0;
        if v.length_squared() > 1e-4 && v.length_squared() <= 1.0 {
            return v.normalize();
        }
    }
}

pub(super) fn point(rng: &mut Pcg64, offset: DVec3, size: f64) -> DVec3 {
    offset + (DVec3::new(rng.random(), rng.random(), rng.random()) * 2.0 - 1.0) * size
}

/// A random object of size about `s` near `c`.
pub(super) fn random_object(rng: &mut Pcg64, c: DVec3, s: f64) -> Object {
    let r = s * rng.random_range(0.05..1.0);
    let v = |rng: &mut Pcg64| point(rng, c, s);
    match rng.random_range(0..5) {
        0 | 1 => object("sphere", &[c.x, c.y, c.z, r]),
        2 => {
            // A triangle or quad; some lie in an axis plane.
            let n = rng.random_range(3..5);
            let flat_axis = rng.random_range(0..4);
            let mut args = Vec::new();
            for _ in 0..n {
                let mut p = v(rng);
                if flat_axis < 3 {
                    p[flat_axis] = c[flat_axis];
                }
                args.extend(p.to_array());
            }
            try_prim("polygon", "p", &args)
                .and_then(|p| Object::from_primitive(&p))
                .ok()
                .flatten()
                .unwrap_or_else(|| object("sphere", &[c.x, c.y, c.z, r]))
        }
        3 => {
            let (a, n) = (v(rng), direction(rng));
            object("ring", &[a.x, a.y, a.z, n.x, n.y, n.z, 0.3 * r, r])
        }
        _ => {
            let (a, b) = (v(rng), v(rng));
            let kind = ["cone", "cup", "cylinder", "tube"][rng.random_range(0..4)];
            let mut args = vec![a.x, a.y, a.z, b.x, b.y, b.z, r];
            if kind == "cone" || kind == "cup" {
                args.push(r * rng.random_range(0.0..2.0));
            }
            object(kind, &args)
        }
    }
}

/// A random scene of `n` objects in a cube of half-size `size` at `offset`.
fn random_scene(rng: &mut Pcg64, n: usize, offset: DVec3, size: f64) -> Geometry {
    let surfaces = (0..n)
        .map(|prim| {
            let c = point(rng, offset, size);
            let s = size * rng.random_range(0.02..0.5);
            Surface {
                object: random_object(rng, c, s),
                prim,
            }
        })
        .collect();
    Geometry::from_surfaces(surfaces, Vec::new())
}

/// The nearest hit by testing every surface.
pub(super) fn brute_force(g: &Geometry, ray: &Ray, leaving: Option<u32>, tmax: f64) -> Option<f64> {
    let mut best = tmax;
    for (i, s) in g.surfaces.iter().enumerate() {
        if let Some(t) = s.object.intersect(ray, best, leaving == Some(i as u32)) {
            best = t;
        }
    }
    (best < tmax).then_some(best)
}

/// Checks the BVH against brute force for rays from random points and for
/// rays leaving the surfaces those hit; returns the number of hits.
fn check_scene(g: &Geometry, rng: &mut Pcg64, offset: DVec3, size: f64, rays: usize) -> usize {
    let mut hits = 0;
    let mut tests = 0;
    for _ in 0..rays {
        let org = point(rng, offset, 1.5 * size);
        // Half the rays aim at a surface, near the middle of its bounds.
        let mut ray = if rng.random() {
            let (lo, hi) = g.surfaces[rng.random_range(0..g.surfaces.len())]
                .object
                .bounds();
            let to = point(rng, 0.5 * (lo + hi), 0.3 * (hi - lo).max_element());
            Ray::new(org, (to - org).try_normalize().unwrap_or(DVec3::X))
        } else {
            Ray::new(org, direction(rng))
        };
        let mut leaving = None;
        for _bounce in 0..3 {
            let tmax = if rng.random_range(0..4) == 0 {
                size
            } else {
                f64::INFINITY
            };
            let got = g.intersect(&ray, leaving, tmax, &mut tests);
            let want = brute_force(g, &ray, leaving, tmax);
            assert_eq!(got.map(|h| h.t), want, "ray {ray:?} leaving {leaving:?}");
            let shadow_max = want.map_or(tmax, |t| t * 1.5);
            let occluded = g.occluded(&ray, leaving, shadow_max, &mut tests);
            assert_eq!(
                occluded,
                brute_force(g, &ray, leaving, shadow_max).is_some()
            );
            let Some(hit) = got else { break };
            hits += 1;
            let s = &g.surfaces[hit.surface as usize].object;
            assert_eq!(
                s.intersect(&ray, f64::INFINITY, leaving == Some(hit.surface)),
                Some(hit.t)
            );
            ray = Ray::new(hit.point, direction(rng));
            leaving = Some(hit.surface);
        }
    }
    hits
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(64))]
    #[test]
    fn bvh_equals_brute_force(
        seed in any::<u64>(),
        n in 1usize..150,
        scale in prop::sample::select(vec![1e-3, 1.0, 1e3]),
        far in any::<bool>(),
    ) {
        let mut rng = Pcg64::seed_from_u64(seed);
        let offset = if far { DVec3::new(1e6, -1e6, 1e6) } else { DVec3::ZERO };
        let g = random_scene(&mut rng, n, offset, scale);
        let hits = check_scene(&g, &mut rng, offset, scale, 100);
        prop_assert!(n < 50 || hits >= 20, "only {} hits", hits);
    }
}

/// The balanced fallback tree gives the same answers as the obvhs tree.
#[test]
fn median_split_tree_equals_brute_force() {
    let mut rng = Pcg64::seed_from_u64(7);
    let mut g = random_scene(&mut rng, 300, DVec3::ZERO, 10.0);
    let boxes: Vec<_> = g
        .surfaces
        .iter()
        .map(|s| {
            let (lo, hi) = s.object.bounds();
            outward(lo, hi)
        })
        .collect();
    let mut tree = Bvh::median_split(&boxes);
    tree.set_extent();
    assert!(tree.depth() <= 8, "depth {}", tree.depth());
    g.bvh = tree;
    assert!(check_scene(&g, &mut rng, DVec3::ZERO, 10.0, 400) > 100);
}

/// Many identical boxes (a degenerate case for builders) give a shallow
/// tree that fits the fixed traversal stack.
#[test]
fn identical_boxes() {
    let surfaces = (0..500)
        .map(|prim| Surface {
            object: object("sphere", &[1.0, 2.0, 3.0, 1.0 + prim as f64 * 1e-9]),
            prim,
        })
        .collect();
    let g = Geometry::from_surfaces(surfaces, Vec::new());
    // PLOC makes a chain about 259 deep here; the median split replaces it.
    assert!(g.bvh.depth() <= 9, "depth {}", g.bvh.depth());
    let mut tests = 0;
    let ray = Ray::new(DVec3::new(1.0, 2.0, 10.0), -DVec3::Z);
    let hit = g.intersect(&ray, None, f64::INFINITY, &mut tests).unwrap();
    assert_eq!(hit.surface, 499);
    assert!((hit.t - (6.0 - 499e-9)).abs() < 1e-12);
    assert!((1..=500).contains(&tests));
}

/// Rays that leave a surface at 1e6 from the origin never hit it again,
/// except a curved surface's far side when they go into it.
#[test]
fn leaving_at_large_offset() {
    let c = DVec3::new(1e6, 1e6, -1e6);
    let z = c.z - 1.0;
    let floor = [
        [c.x - 5.0, c.y - 5.0, z],
        [c.x + 5.0, c.y - 5.0, z],
        [c.x + 5.0, c.y + 5.0, z],
        [c.x - 5.0, c.y + 5.0, z],
    ];
    let cyl = [c.x + 2.0, c.y, c.z - 1.0, c.x + 2.0, c.y, c.z + 1.0, 0.3];
    let surfaces = vec![
        Surface {
            object: object("sphere", &[c.x, c.y, c.z, 0.5]),
            prim: 0,
        },
        Surface {
            object: object("polygon", &floor.concat()),
            prim: 1,
        },
        Surface {
            object: object("cylinder", &cyl),
            prim: 2,
        },
    ];
    let targets = [c, c - DVec3::new(1.0, 2.0, 1.0), c + DVec3::X * 2.0];
    let g = Geometry::from_surfaces(surfaces, Vec::new());
    let mut rng = Pcg64::seed_from_u64(11);
    let mut tests = 0;
    let mut count = [0usize; 3];
    for k in 0..3000 {
        let org = point(&mut rng, c, 4.0);
        let to = point(&mut rng, targets[k % 3], 0.5);
        let ray = Ray::new(org, (to - org).normalize());
        let Some(hit) = g.intersect(&ray, None, f64::INFINITY, &mut tests) else {
            continue;
        };
        count[hit.surface as usize] += 1;
        // Back out of the surface, to the side the ray came from.
        let came_from = if hit.back { -hit.normal } else { hit.normal };
        let mut d = direction(&mut rng);
        if d.dot(came_from) < 0.0 {
            d = -d;
        }
        let out = Ray::new(hit.point, d);
        let again = g.intersect(&out, Some(hit.surface), f64::INFINITY, &mut tests);
        if !hit.back || hit.surface == 1 {
            assert_ne!(again.map(|h| h.surface), Some(hit.surface), "{out:?}");
        }
        // Straight on into the sphere: its far side, a chord away.
        if hit.surface == 0 && !hit.back {
            let through = Ray::new(hit.point, ray.dir);
            let far = hit_object(&g, 0).intersect(&through, f64::INFINITY, true);
            let chord = 2.0 * hit.normal.dot(-ray.dir) * 0.5;
            assert!((far.expect("far side") - chord).abs() < 1e-8, "{through:?}");
        }
    }
    assert!(count.iter().all(|&n| n > 200), "{count:?}");
}

fn hit_object(g: &Geometry, id: u32) -> &Object {
    &g.surfaces[id as usize].object
}

#[test]
fn distant_sources_and_build() {
    let p = |t: &str, a: &[f64]| prim(t, "n", a);
    let scene = SceneDescription {
        primitives: vec![
            p("plastic", &[0.5, 0.5, 0.5, 0.0, 0.0]),
            p("source", &[0.0, 0.0, 1.0, 0.5]),
            p("sphere", &[0.0, 0.0, 0.0, 1.0]),
            p("source", &[0.0, 0.0, 1.0, 180.0]),
            p("polygon", &[0.0, 0.0, 2.0, 1.0, 0.0, 2.0, 0.0, 1.0, 2.0]),
        ],
    };
    let g = Geometry::build(&scene).unwrap();
    assert_eq!(
        g.surfaces.iter().map(|s| s.prim).collect::<Vec<_>>(),
        [2, 4]
    );
    assert_eq!(g.sources.iter().map(|s| s.prim).collect::<Vec<_>>(), [1, 3]);
    assert_eq!(g.distant_source_hit(DVec3::Z), Some(0));
    let tilted = DVec3::new(1.0, 0.0, 1.0).normalize();
    assert_eq!(g.distant_source_hit(tilted), Some(1));
    assert_eq!(g.distant_source_hits(DVec3::Z).collect::<Vec<_>>(), [0, 1]);
    assert_eq!(g.distant_source_hit(-DVec3::Z), None);
    let (lo, hi) = g.bounds();
    assert!(
        lo.distance(DVec3::splat(-1.0)) < 1e-4 && hi.distance(DVec3::new(1.0, 1.0, 2.0)) < 1e-4
    );
    assert!((g.scene_size() - 3.00002).abs() < 1e-4);
    let sphere = Surface {
        object: object("sphere", &[0.0, 0.0, 0.0, 1.0]),
        prim: 0,
    };
    let one = Geometry::from_surfaces(vec![sphere], Vec::new());
    assert_eq!(one.scene_size(), 2.0 + 2e-5);
    let mut tests = 0;
    let up = Ray::new(DVec3::new(0.2, 0.2, -5.0), DVec3::Z);
    let hit = g.intersect(&up, None, f64::INFINITY, &mut tests).unwrap();
    assert_eq!(
        (hit.surface, hit.back, hit.normal.z < 0.0),
        (0, false, true)
    );
    let h = 0.92f64.sqrt();
    assert!((hit.t - (5.0 - h)).abs() < 1e-12);
    let inside = Ray::new(hit.point, DVec3::Z);
    let far = g
        .intersect(&inside, Some(0), f64::INFINITY, &mut tests)
        .unwrap();
    assert_eq!((far.surface, far.back), (0, true));
    assert!((far.t - 2.0 * h).abs() < 1e-12);
    let above = Ray::new(far.point, DVec3::Z);
    let Hit { surface, t, .. } = g
        .intersect(&above, Some(0), f64::INFINITY, &mut tests)
        .unwrap();
    assert_eq!(surface, 1);
    assert!((t - (2.0 - h)).abs() < 1e-12);
    // A bad surface is refused when it is read, before any geometry.
    let bad = try_prim("ring", "n", &[0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0]);
    assert_eq!(
        bad.unwrap_err().to_string(),
        "test.rad:7:1: degenerate ring \"n\": zero normal vector"
    );
    assert!(DistantSource::from_primitive(&scene.primitives[1], 1).is_some());
    assert!(DistantSource::from_primitive(&scene.primitives[2], 2).is_none());
}

#[test]
fn empty_scene_and_counting() {
    let g = Geometry::from_surfaces(Vec::new(), Vec::new());
    let mut tests = 0;
    let ray = Ray::new(DVec3::ZERO, DVec3::X);
    assert_eq!(g.intersect(&ray, None, f64::INFINITY, &mut tests), None);
    assert!(!g.occluded(&ray, None, f64::INFINITY, &mut tests));
    assert_eq!(
        (tests, g.bounds(), g.scene_size()),
        (0, (DVec3::ZERO, DVec3::ZERO), 0.0)
    );
    let g = Geometry::from_surfaces(
        vec![Surface {
            object: object("sphere", &[5.0, 0.0, 0.0, 1.0]),
            prim: 0,
        }],
        Vec::new(),
    );
    assert!(g
        .intersect(
            &Ray::new(DVec3::ZERO, -DVec3::X),
            None,
            f64::INFINITY,
            &mut tests
        )
        .is_none());
    assert_eq!(tests, 0, "the root box is behind the ray");
    assert!(g.occluded(&ray, None, 4.5, &mut tests));
    assert!(!g.occluded(&ray, None, 3.9, &mut tests));
}

/// Rays that no caller should make (zero or NaN direction, NaN origin) miss
/// without panicking, and the geometry can be shared between threads.
#[test]
fn bad_rays_miss_and_geometry_is_shareable() {
    fn shareable<T: Send + Sync>(_: &T) {}
    let mut rng = Pcg64::seed_from_u64(1);
    let g = random_scene(&mut rng, 50, DVec3::ZERO, 1.0);
    shareable(&g);
    let mut tests = 0;
    for ray in [
        Ray::new(DVec3::ZERO, DVec3::ZERO),
        Ray::new(DVec3::ZERO, DVec3::NAN),
        Ray::new(DVec3::NAN, DVec3::X),
    ] {
        assert_eq!(g.intersect(&ray, None, f64::INFINITY, &mut tests), None);
        assert!(!g.occluded(&ray, None, f64::INFINITY, &mut tests));
    }
}
