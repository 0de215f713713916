//! Tests of cones, cups, cylinders and tubes against answers worked by hand.

use super::super::testutil::{error_text, object, ray_to, tol};
use super::super::Object;
use crate::raytrace::Ray;
use glam::DVec3;

fn cylinder(p0: DVec3, p1: DVec3, r: f64) -> Object {
    object("cylinder", &[p0.x, p0.y, p0.z, p1.x, p1.y, p1.z, r])
}

/// A cone along +z from z=0 (radius 1) to z=2 (radius 0, the apex).
fn unit_cone(ptype: &str) -> Object {
    object(ptype, &[0.0, 0.0, 0.0, 0.0, 0.0, 2.0, 1.0, 0.0])
}

#[test]
fn cylinder_hit_miss_and_open_ends() {
    let c = cylinder(DVec3::ZERO, DVec3::new(0.0, 0.0, 4.0), 1.0);
    let r = Ray::new(DVec3::new(5.0, 0.0, 2.0), -DVec3::X);
    assert_eq!(c.intersect(&r, f64::INFINITY, false), Some(4.0));
    // Above the top: misses (no caps, outside the length).
    let r = Ray::new(DVec3::new(5.0, 0.0, 4.5), -DVec3::X);
    assert_eq!(c.intersect(&r, f64::INFINITY, false), None);
    // Down the axis from above: parallel to the side, no hit.
    let r = Ray::new(DVec3::new(0.0, 0.0, 9.0), -DVec3::Z);
    assert_eq!(c.intersect(&r, f64::INFINITY, false), None);
    // In through the open top end, onto the inside wall at x = -1, z = 2.
    let r = ray_to(DVec3::new(0.5, 0.0, 6.0), DVec3::new(-1.0, 0.0, 2.0));
    let t = c.intersect(&r, f64::INFINITY, false).expect("inside wall");
    assert!((t - 18.25f64.sqrt()).abs() < 1e-12);
}

#[test]
fn grazing_and_from_inside() {
    let c = cylinder(DVec3::ZERO, DVec3::new(0.0, 0.0, 4.0), 1.0);
    let r = Ray::new(DVec3::new(1.0 - 1e-7, 5.0, 1.0), -DVec3::Y);
    let t = c.intersect(&r, f64::INFINITY, false).expect("grazing hit");
    let expect = 5.0 - (1.0f64 - (1.0 - 1e-7f64).powi(2)).sqrt();
    assert!((t - expect).abs() < 1e-9, "{t} {expect}");
    let r = Ray::new(DVec3::new(0.0, 0.0, 1.0), DVec3::Y);
    assert_eq!(c.intersect(&r, f64::INFINITY, false), Some(1.0));
    // Leaving the inside wall across the cylinder: the far wall at 2.
    let r = Ray::new(DVec3::new(0.0, -1.0, 1.0), DVec3::Y);
    let t = c.intersect(&r, f64::INFINITY, true).unwrap();
    assert!((t - 2.0).abs() < 1e-12);
    let out = Ray::new(DVec3::new(0.0, -1.0, 1.0), -DVec3::Y);
    assert_eq!(c.intersect(&out, f64::INFINITY, true), None);
}

#[test]
fn cone_hit_from_side_and_inside() {
    let c = unit_cone("cone");
    // At z = 1 the radius is 0.5.
    let r = Ray::new(DVec3::new(3.0, 0.0, 1.0), -DVec3::X);
    assert_eq!(c.intersect(&r, f64::INFINITY, false), Some(2.5));
    let r = Ray::new(DVec3::new(0.0, 0.0, 1.0), DVec3::X);
    assert_eq!(c.intersect(&r, f64::INFINITY, false), Some(0.5));
    // Above the apex: the other nappe is not part of the cone.
    let r = Ray::new(DVec3::new(3.0, 0.0, 3.0), -DVec3::X);
    assert_eq!(c.intersect(&r, f64::INFINITY, false), None);
    // Leaving from the side at z = 1 across: the far side at x = -0.5.
    let r = Ray::new(DVec3::new(0.5, 0.0, 1.0), -DVec3::X);
    let t = c.intersect(&r, f64::INFINITY, true).unwrap();
    assert!((t - 1.0).abs() < 1e-12);
}

#[test]
fn radii_in_either_order() {
    let a = object("cone", &[0.0, 0.0, 0.0, 0.0, 0.0, 2.0, 1.0, 0.5]);
    let b = object("cone", &[0.0, 0.0, 2.0, 0.0, 0.0, 0.0, 0.5, 1.0]);
    for z in [0.1, 1.0, 1.9] {
        let r = Ray::new(DVec3::new(3.0, 0.2, z), -DVec3::X);
        let (ta, tb) = (
            a.intersect(&r, f64::INFINITY, false).unwrap(),
            b.intersect(&r, f64::INFINITY, false).unwrap(),
        );
        assert!((ta - tb).abs() < 1e-12);
        let p = r.at(ta);
        assert!(a.normal_at(p).distance(b.normal_at(p)) < 1e-12);
    }
}

#[test]
fn normals_per_type() {
    // Side of the unit cone at z = 1, x = 0.5: outward is (2, 0, 1)/sqrt 5.
    let p = DVec3::new(0.5, 0.0, 1.0);
    let out = DVec3::new(2.0, 0.0, 1.0) / 5f64.sqrt();
    assert!(unit_cone("cone").normal_at(p).distance(out) < 1e-12);
    assert!(unit_cone("cup").normal_at(p).distance(-out) < 1e-12);
    let args = [1.0, 1.0, 0.0, 1.0, 1.0, 3.0, 0.5];
    let p = DVec3::new(1.0, 1.5, 2.0);
    assert!(object("cylinder", &args).normal_at(p).distance(DVec3::Y) < 1e-12);
    assert!(object("tube", &args).normal_at(p).distance(-DVec3::Y) < 1e-12);
}

#[test]
fn scales_small_and_far() {
    for (offset, s) in [
        (DVec3::new(1e-3, 2e-3, -1e-3), 1e-3),
        (DVec3::new(1e6, -1e6, 1e6), 1.0),
        (DVec3::new(-1e6, 0.0, 0.0), 1e-3),
    ] {
        let p1 = offset + DVec3::new(0.0, 0.0, 4.0) * s;
        let c = cylinder(offset, p1, s);
        let r = Ray::new(offset + DVec3::new(5.0, 0.3, 2.0) * s, -DVec3::X);
        let t = c.intersect(&r, f64::INFINITY, false).expect("hit");
        let expect = (5.0 - (1.0f64 - 0.09).sqrt()) * s;
        assert!(
            (t - expect).abs() <= tol(s, offset),
            "{offset}: {t} vs {expect}"
        );
        // Leave it outwards: no re-hit; inwards: the far wall.
        let p = r.at(t);
        let n = c.normal_at(p);
        for k in 0..40 {
            let a = k as f64 * 0.61;
            let d = (n + DVec3::new(a.cos(), a.sin(), (3.0 * a).sin()) * 0.99).normalize();
            let leave = Ray::new(p, d);
            if d.dot(n) > 0.0 {
                assert_eq!(c.intersect(&leave, f64::INFINITY, true), None, "{d}");
            }
        }
        let across = c.intersect(&Ray::new(p, -DVec3::X), f64::INFINITY, true);
        let chord = 2.0 * (1.0f64 - 0.09).sqrt() * s;
        assert!((across.expect("far wall") - chord).abs() <= tol(s, offset));
    }
}

#[test]
fn bounds_contain_rims() {
    let c = object("cone", &[1.0, 2.0, 3.0, 2.0, 4.0, 5.0, 0.5, 1.5]);
    let (lo, hi) = c.bounds();
    let Object::Cone(cone) = &c else {
        unreachable!()
    };
    let (u, v) = cone.axis.any_orthonormal_pair();
    for k in 0..64 {
        let a = k as f64 * std::f64::consts::TAU / 64.0;
        let dir = u * a.cos() + v * a.sin();
        for (p, r) in [(cone.p0, 0.5), (cone.p0 + cone.axis * cone.length, 1.5)] {
            let q = p + dir * r;
            assert!(q.cmpge(lo - 1e-12).all() && q.cmple(hi + 1e-12).all());
        }
    }
}

#[test]
fn bad_input() {
    assert_eq!(
        error_text("cylinder", &[0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0]),
        "test.rad:7:1: degenerate cylinder \"x\": zero radius"
    );
    assert_eq!(
        error_text("tube", &[0.0, 0.0, 0.0, 0.0, 0.0, 1.0, -2.0]),
        "test.rad:7:1: degenerate tube \"x\": negative radius -2"
    );
    assert_eq!(
        error_text("cone", &[0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0]),
        "test.rad:7:1: degenerate cone \"x\": both radii are zero"
    );
    assert_eq!(
        error_text("cup", &[1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 2.0]),
        "test.rad:7:1: degenerate cup \"x\": both ends of the axis are the same point"
    );
    assert_eq!(
        error_text("cone", &[0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0]),
        "test.rad:7:1: wrong number of reals for cone \"x\": found 7, expected 8"
    );
}
