//! Polygon sources that are not parallelograms, against the exact
//! irradiance (Lambert's contour formula, itself checked against a square's
//! closed form and a fine midpoint rule): a triangle, a trapezoid, a
//! concave L and a square with a hole joined by a seam, jittered (`-dj 1`,
//! the mean over many keys) and at `-dj 0` with `-ds` subdivision.

use super::sample::for_each_sample;
use crate::random::RandomKey;
use crate::raytrace::RenderOptions;
use crate::testkit::{irradiance_opts, lamp_scene, L};
use glam::DVec3;

/// E / L at `org` (normal +Z) from a polygon wholly above its horizon:
/// half the sum over edges of the angle each subtends times the Z
/// component of the normal of the plane through `org` and the edge. A
/// seam's two walks cancel.
fn lambert(verts: &[DVec3], org: DVec3) -> f64 {
    let n = verts.len();
    let sum: f64 = (0..n)
        .map(|i| {
            let (u, w) = (verts[i] - org, verts[(i + 1) % n] - org);
            let c = u.cross(w);
            if c.length() == 0.0 {
                return 0.0;
            }
            c.length().atan2(u.dot(w)) * c.normalize().z
        })
        .sum();
    0.5 * sum.abs()
}

/// Polygon from (x, y) pairs at height `h`, reversed so it faces down.
fn at(h: f64, xy: &[(f64, f64)]) -> Vec<DVec3> {
    xy.iter().rev().map(|&(x, y)| DVec3::new(x, y, h)).collect()
}

/// Mean over `n` keys of the sum of `dom * cos` of the samples that reach
/// the polygon, seen from `org` facing up.
fn estimate(verts: &[DVec3], org: DVec3, ds: f64, dj: f64, n: u32) -> f64 {
    let rargs: Vec<f64> = verts.iter().flat_map(|v| v.to_array()).collect();
    let set = lamp_scene(("light", &[L, L, L]), "polygon", &rargs, None);
    let sources = set.sources();
    let src = &sources.sources[0];
    let opts = RenderOptions {
        ds,
        dj,
        ..irradiance_opts()
    };
    let mut sum = 0.0;
    for k in 0..n {
        let key = RandomKey::pixel(0, k, 5, 0);
        let mut rand = |dim| key.get(dim);
        for_each_sample(src, 0, org, 1.0, &opts, &mut rand, |s| {
            if super::shape::aim(src, org, s.dir).is_some() {
                sum += s.dom * s.dir.z.max(0.0);
            }
        });
    }
    sum / f64::from(n)
}

fn triangle() -> Vec<DVec3> {
    at(1.0, &[(-0.5, -0.5), (0.5, -0.5), (0.0, 0.5)])
}
fn trapezoid() -> Vec<DVec3> {
    at(1.0, &[(-1.0, -0.5), (1.0, -0.5), (0.3, 0.5), (-0.3, 0.5)])
}
fn ell() -> Vec<DVec3> {
    let xy = [(0., 0.), (2., 0.), (2., 1.), (1., 1.), (1., 2.), (0., 2.)];
    at(1.0, &xy.map(|(x, y)| (x - 1.0, y - 1.0)))
}
fn holed() -> Vec<DVec3> {
    let outer = [(-2., -2.), (2., -2.), (2., 2.), (-2., 2.), (-2., -2.)];
    let hole = [(-1., -1.), (-1., 1.), (1., 1.), (1., -1.)];
    at(1.5, &[&outer[..], &hole[..]].concat())
}

/// Each case and the points it is seen from.
fn cases() -> Vec<(&'static str, Vec<DVec3>, Vec<DVec3>)> {
    let p = |x, y| DVec3::new(x, y, 0.0);
    vec![
        ("triangle", triangle(), vec![p(0.0, 0.0), p(0.7, 0.0)]),
        ("trapezoid", trapezoid(), vec![p(0.0, 0.0), p(0.8, 0.6)]),
        ("L", ell(), vec![p(-0.5, -0.5), p(0.5, 0.5)]),
        ("seam hole", holed(), vec![p(0.0, 0.0), p(1.5, 0.3)]),
    ]
}

#[test]
fn lambert_reference_is_right() {
    // A unit square at height 1 over its centre, in closed form.
    let sq = at(1.0, &[(-0.5, -0.5), (0.5, -0.5), (0.5, 0.5), (-0.5, 0.5)]);
    let k = 0.5f64 / 1.25f64.sqrt();
    let want = 4.0 * k * k.atan();
    assert!((lambert(&sq, DVec3::ZERO) / want - 1.0).abs() < 1e-12);
    // The triangle from x = 0.7 by a fine midpoint rule over its area.
    let org = DVec3::new(0.7, 0.0, 0.0);
    let (n, mut num) = (1000, 0.0);
    for i in 0..n {
        for j in 0..n {
            let (x, y) = (
                (i as f64 + 0.5) / n as f64 - 0.5,
                (j as f64 + 0.5) / n as f64 - 0.5,
            );
            if y + 0.5 <= 2.0 * (0.5 - x.abs()) {
                let d = DVec3::new(x, y, 1.0) - org;
                num += d.z * d.z / d.length_squared().powi(2);
            }
        }
    }
    num /= f64::from(n * n);
    let want = lambert(&triangle(), org);
    assert!((num / want - 1.0).abs() < 1e-4, "{num} vs {want}");
}

#[test]
fn jittered_polygon_means_are_exact() {
    for (name, verts, points) in cases() {
        for org in points {
            let want = lambert(&verts, org);
            let got = estimate(&verts, org, 0.25, 1.0, 20_000);
            let rel = got / want - 1.0;
            assert!(
                rel.abs() <= 0.005,
                "{name} from {org}, -dj 1: {got} vs {want} ({:+.2}%)",
                100.0 * rel
            );
        }
    }
}

#[test]
fn subdivided_polygons_at_dj_0() {
    // Each part's sample aims along its irradiance vector and stands for
    // its length: exact for a receiver the polygon is wholly above, at any
    // -ds (Radiance's square of the polygon's area: 0.4366 for the
    // triangle at x = 0 at -ds .25, against 0.4044).
    for (name, verts, points) in cases() {
        for org in points {
            let want = lambert(&verts, org);
            for ds in [0.25, 0.05] {
                let got = estimate(&verts, org, ds, 0.0, 1);
                let rel = got / want - 1.0;
                assert!(
                    rel.abs() <= 1e-6,
                    "{name} from {org}, -dj 0 -ds {ds}: {got} vs {want} ({:+.2}%)",
                    100.0 * rel
                );
            }
        }
    }
}
