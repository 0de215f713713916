//! Tests of polygons: orientation, concave outlines, seam holes, scales.

use super::super::testutil::{error_text, flat, object, placed, ray_to, tol};
use super::super::Object;
use crate::raytrace::Ray;
use glam::{DMat3, DVec3};
use proptest::prelude::*;

const SQUARE: [[f64; 3]; 4] = [
    [0.0, 0.0, 0.0],
    [1.0, 0.0, 0.0],
    [1.0, 1.0, 0.0],
    [0.0, 1.0, 0.0],
];

/// A 4 x 4 square with a 2 x 2 hole, joined to the outline by a seam from
/// (0,0) to (1,1), the way Radiance's tools (and people) cut holes.
const HOLED: [[f64; 3]; 10] = [
    [0.0, 0.0, 0.0],
    [4.0, 0.0, 0.0],
    [4.0, 4.0, 0.0],
    [0.0, 4.0, 0.0],
    [0.0, 0.0, 0.0],
    [1.0, 1.0, 0.0],
    [1.0, 3.0, 0.0],
    [3.0, 3.0, 0.0],
    [3.0, 1.0, 0.0],
    [1.0, 1.0, 0.0],
];

/// A U shape (concave): the notch is x in (1, 2), y > 1.
const U_SHAPE: [[f64; 3]; 8] = [
    [0.0, 0.0, 0.0],
    [3.0, 0.0, 0.0],
    [3.0, 3.0, 0.0],
    [2.0, 3.0, 0.0],
    [2.0, 1.0, 0.0],
    [1.0, 1.0, 0.0],
    [1.0, 3.0, 0.0],
    [0.0, 3.0, 0.0],
];

fn down_at(x: f64, y: f64) -> Ray {
    Ray::new(DVec3::new(x, y, 2.0), -DVec3::Z)
}

fn face(o: &Object) -> &super::Face {
    match o {
        Object::Face(f) => f,
        _ => unreachable!(),
    }
}

#[test]
fn hit_miss_and_orientation() {
    let sq = object("polygon", &flat(&SQUARE));
    assert_eq!(
        sq.normal_at(DVec3::ZERO),
        DVec3::Z,
        "counter-clockwise from +z"
    );
    assert_eq!(
        sq.intersect(&down_at(0.5, 0.5), f64::INFINITY, false),
        Some(2.0)
    );
    assert_eq!(
        sq.intersect(&down_at(0.5, 0.5), 2.0, false),
        None,
        "t < tmax"
    );
    assert_eq!(sq.intersect(&down_at(1.5, 0.5), f64::INFINITY, false), None);
    let up = Ray::new(DVec3::new(0.5, 0.5, 2.0), DVec3::Z);
    assert_eq!(sq.intersect(&up, f64::INFINITY, false), None);
    let mut rev = SQUARE;
    rev.reverse();
    assert_eq!(
        object("polygon", &flat(&rev)).normal_at(DVec3::ZERO),
        -DVec3::Z
    );
    assert!((face(&sq).area - 1.0).abs() < 1e-15);
}

#[test]
fn grazing_from_behind_and_leaving() {
    let sq = object("polygon", &flat(&SQUARE));
    let ray = ray_to(DVec3::new(-1e4, 0.5, 1e-4), DVec3::new(0.5, 0.5, 0.0));
    let t = sq
        .intersect(&ray, f64::INFINITY, false)
        .expect("grazing hit");
    assert!(ray.at(t).distance(DVec3::new(0.5, 0.5, 0.0)) < 1e-9);
    let from_back = Ray::new(DVec3::new(0.25, 0.75, -1.0), DVec3::Z);
    assert_eq!(sq.intersect(&from_back, f64::INFINITY, false), Some(1.0));
    let leave = Ray::new(DVec3::new(0.25, 0.75, 0.0), -DVec3::Z);
    assert_eq!(sq.intersect(&leave, f64::INFINITY, true), None);
    // Starting in the plane (as from a coplanar polygon): no hit at t = 0.
    let coplanar = Ray::new(DVec3::new(0.25, 0.75, 0.0), DVec3::new(0.6, 0.0, -0.8));
    assert_eq!(sq.intersect(&coplanar, f64::INFINITY, false), None);
}

#[test]
fn seam_hole() {
    let holed = object("polygon", &flat(&HOLED));
    assert!((face(&holed).area - 12.0).abs() < 1e-12);
    assert_eq!(holed.normal_at(DVec3::ZERO), DVec3::Z);
    for (x, y, hit) in [
        (2.0, 2.0, false),
        (1.5, 1.2, false),
        (2.9, 1.1, false),
        (0.5, 2.0, true),
        (2.0, 3.5, true),
        (3.5, 0.5, true),
        (1.2, 0.5, true),
        (4.5, 2.0, false),
    ] {
        let got = holed.intersect(&down_at(x, y), f64::INFINITY, false);
        assert_eq!(got.is_some(), hit, "({x}, {y})");
    }
}

#[test]
fn concave_outline() {
    let u = object("polygon", &flat(&U_SHAPE));
    assert!((face(&u).area - 7.0).abs() < 1e-12);
    for (x, y, hit) in [
        (1.5, 2.0, false),
        (1.5, 0.5, true),
        (0.5, 2.5, true),
        (2.5, 2.5, true),
        (1.5, 3.5, false),
    ] {
        let got = u.intersect(&down_at(x, y), f64::INFINITY, false);
        assert_eq!(got.is_some(), hit, "({x}, {y})");
    }
}

/// The holed square turned so that each axis in turn dominates the normal,
/// scaled and moved: hits inside the outline, misses in the hole.
#[test]
fn scales_and_projections() {
    let turns = [
        DMat3::IDENTITY,
        DMat3::from_rotation_x(1.2),
        DMat3::from_rotation_y(-1.3) * DMat3::from_rotation_x(0.3),
    ];
    for offset in [DVec3::new(1e-3, -1e-3, 2e-3), DVec3::new(1e6, -1e6, 1e6)] {
        for s in [1e-3, 1.0] {
            for m in turns {
                let pts: Vec<[f64; 3]> = HOLED
                    .iter()
                    .map(|p| (m * DVec3::from_array(*p)).to_array())
                    .collect();
                let poly = object("polygon", &placed(&pts, s, offset));
                let n = m * DVec3::Z;
                assert!(poly.normal_at(offset).distance(n) < tol(s, offset) / s);
                let at = |x: f64, y: f64| offset + m * DVec3::new(x, y, 0.0) * s;
                for (x, y, hit) in [(2.0, 2.0, false), (0.5, 2.0, true), (3.5, 3.5, true)] {
                    let target = at(x, y);
                    let ray = ray_to(target + (n * 3.0 + m * DVec3::X) * s, target);
                    let t = poly.intersect(&ray, f64::INFINITY, false);
                    assert_eq!(t.is_some(), hit, "{offset} {s} ({x}, {y})");
                    if let Some(t) = t {
                        assert!((t - 10f64.sqrt() * s).abs() < tol(s, offset));
                    }
                }
            }
        }
    }
}

/// An independent even-odd test of the holed square, away from its edges.
fn in_holed(x: f64, y: f64) -> bool {
    let inside = |lo: f64, hi: f64| x > lo && x < hi && y > lo && y < hi;
    inside(0.0, 4.0) && !inside(1.0, 3.0)
}

proptest! {
    #[test]
    fn holed_square_matches_even_odd(x in -1.0f64..5.0, y in -1.0f64..5.0) {
        let near = |v: f64| [0.0, 1.0, 3.0, 4.0].iter().any(|e| (v - e).abs() < 1e-5);
        let on_seam = (x - y).abs() < 1e-5 && (0.0..=1.0).contains(&x);
        prop_assume!(!near(x) && !near(y) && !on_seam);
        let holed = object("polygon", &flat(&HOLED));
        let got = holed.intersect(&down_at(x, y), f64::INFINITY, false).is_some();
        prop_assert_eq!(got, in_holed(x, y));
    }
}

/// Hits on a non-planar quad lie on the mean plane, which leaves the
/// vertices' bounds; the polygon's bounds must still contain them.
#[test]
fn non_planar_hits_within_bounds() {
    let quad = [
        [0.0, 0.0, 0.0],
        [1.0, 0.0, 0.0],
        [1.0, 1.0, 0.6],
        [0.0, 1.0, 0.0],
    ];
    let q = object("polygon", &flat(&quad));
    let (lo, hi) = q.bounds();
    let mut hits = 0;
    for i in 0..=20 {
        for j in 0..=20 {
            let (x, y) = (i as f64 / 20.0, j as f64 / 20.0);
            let d = DVec3::new(0.1, -0.05, -1.0).normalize();
            let ray = Ray::new(DVec3::new(x, y, 0.3) - d * 5.0, d);
            if let Some(t) = q.intersect(&ray, f64::INFINITY, false) {
                let p = ray.at(t);
                assert!(
                    p.cmpge(lo).all() && p.cmple(hi).all(),
                    "{p} outside {lo} {hi}"
                );
                hits += 1;
            }
        }
    }
    assert!(hits > 300, "{hits}");
    assert!(lo.z < 0.0, "the mean plane dips below the vertices");
}

#[test]
fn closing_vertex_dropped() {
    let mut pts = SQUARE.to_vec();
    pts.push(SQUARE[0]);
    let sq = object("polygon", &flat(&pts));
    assert!((face(&sq).area - 1.0).abs() < 1e-15);
    assert_eq!(
        sq.intersect(&down_at(0.5, 0.5), f64::INFINITY, false),
        Some(2.0)
    );
}

#[test]
fn bad_input() {
    assert_eq!(
        error_text("polygon", &flat(&SQUARE[..2])),
        "test.rad:7:1: degenerate polygon \"x\": 2 vertices, at least 3 needed"
    );
    assert_eq!(
        error_text("polygon", &[0.0; 10]),
        "test.rad:7:1: wrong number of reals for polygon \"x\": found 10, expected a multiple of 3"
    );
    let line = [
        [1e6, 0.0, 0.0],
        [1e6 + 1.0, 1.0, 1.0],
        [1e6 + 2.0, 2.0, 2.0],
    ];
    assert_eq!(
        error_text("polygon", &flat(&line)),
        "test.rad:7:1: degenerate polygon \"x\": zero area"
    );
    assert_eq!(
        error_text("polygon", &[0.0; 9]),
        "test.rad:7:1: degenerate polygon \"x\": zero area"
    );
    assert_eq!(
        error_text(
            "polygon",
            &[0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, f64::INFINITY, 0.0]
        ),
        "test.rad:7:1: bad arguments for polygon \"x\": real argument 8 is not a finite number"
    );
    // A sliver is thin, not degenerate.
    let sliver = [[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [0.5, 1e-6, 0.0]];
    assert!(Object::from_primitive(&super::super::testutil::prim(
        "polygon",
        "s",
        &flat(&sliver)
    ))
    .is_ok());
}
