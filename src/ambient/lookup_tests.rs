//! Lookup: interpolation between records, and the tests that reject
//! records (normal, behind, level, reach), as ambient.c's `sumambient`.

use super::record::sample_record;
use super::*;
use crate::color::Color;
use glam::DVec3;

fn params() -> AmbientParams {
    AmbientParams {
        bounces: 2,
        ..AmbientParams::for_scene(20.0)
    }
}

fn cache() -> AmbientCache {
    AmbientCache::new(DVec3::splat(-10.0), 20.0, params().accuracy)
}

fn rec(x: f64, value: f64, radius: f64) -> AmbientRecord {
    AmbientRecord {
        pos: DVec3::new(x, 0.0, 0.0),
        radii: [radius, radius],
        value: Color::splat(value),
        pos_gradient: [0.0; 2],
        dir_gradient: [0.0; 2],
        ..sample_record()
    }
}

fn at(x: f64) -> AmbientQuery {
    AmbientQuery::new(DVec3::new(x, 0.0, 0.0), DVec3::Z, 0, 1.0)
}

#[test]
fn interpolates_between_two_records_with_hat_weights() {
    let c = cache();
    assert!(c.insert(rec(0.0, 1.0, 5.0)) && c.insert(rec(1.0, 3.0, 5.0)));
    let p = params();
    // Reach is radius * -aa = 1. At 0.25: weights 1 - 0.05/0.2 and 1 - 0.15/0.2.
    let (v, w) = c.lookup(&at(0.25), &p).unwrap();
    assert!((w - 1.0).abs() < 1e-12, "weight sum {w}");
    assert!((v.x - (0.75 * 1.0 + 0.25 * 3.0)).abs() < 1e-12, "{v:?}");
    let (v, _) = c.lookup(&at(0.5), &p).unwrap();
    assert!((v.x - 2.0).abs() < 1e-12);
    // Symmetric: the same at mirrored points.
    let (a, _) = c.lookup(&at(0.1), &p).unwrap();
    let (b, _) = c.lookup(&at(0.9), &p).unwrap();
    assert!((a.x + b.x - 4.0).abs() < 1e-12, "{a:?} {b:?}");
    // Beyond both reaches: nothing.
    assert!(c.lookup(&at(2.5), &p).is_none());
    assert!(c.lookup(&at(-1.0), &p).is_none());
}

#[test]
fn rejects_a_differing_normal_and_weights_a_slightly_turned_one() {
    let c = cache();
    c.insert(rec(0.0, 1.0, 5.0));
    let p = params();
    let turned = |deg: f64| {
        let a = deg.to_radians();
        AmbientQuery::new(DVec3::ZERO, DVec3::new(a.sin(), 0.0, a.cos()), 0, 1.0)
    };
    // Limit: 10 degrees plus -aa radians (21.5 degrees).
    assert!(c.lookup(&turned(30.0), &p).is_none());
    let (_, w) = c.lookup(&turned(5.0), &p).unwrap();
    let maxangle = 10f64.to_radians() + 0.2;
    let expect = 1.0 - (2.0 - 2.0 * 5f64.to_radians().cos()).sqrt() / maxangle;
    assert!((w - expect).abs() < 1e-9, "{w} vs {expect}");
    assert!(c.lookup(&turned(180.0), &p).is_none(), "facing away");
}

#[test]
fn rejects_records_in_front_of_the_point_and_of_a_higher_level() {
    let c = cache();
    c.insert(rec(0.0, 1.0, 5.0));
    let p = params();
    // Below the record's tangent plane by more than minarad * -aa.
    let below = AmbientQuery::new(DVec3::new(0.1, 0.0, -0.2), DVec3::Z, 0, 1.0);
    assert!(c.lookup(&below, &p).is_none());
    let just_below = AmbientQuery::new(
        DVec3::new(0.1, 0.0, -0.5 * p.min_radius() * p.accuracy),
        DVec3::Z,
        0,
        1.0,
    );
    assert!(c.lookup(&just_below, &p).is_some());
    let above = AmbientQuery::new(DVec3::new(0.1, 0.0, 0.2), DVec3::Z, 0, 1.0);
    assert!(
        c.lookup(&above, &p).is_some(),
        "a point above a record may use it"
    );
    // A level-1 record serves level-1 rays, not level-0 ones.
    let c = cache();
    c.insert(AmbientRecord {
        level: 1,
        weight: 0.5,
        ..rec(0.0, 1.0, 5.0)
    });
    assert!(c.lookup(&at(0.0), &p).is_none());
    assert!(c
        .lookup(
            &AmbientQuery {
                level: 1,
                weight: 0.5,
                ..at(0.0)
            },
            &p
        )
        .is_some());
}

#[test]
fn gradients_extrapolate_the_value() {
    let c = cache();
    c.insert(AmbientRecord {
        pos_gradient: [0.5, 0.0],
        ..rec(0.0, 1.0, 5.0)
    });
    let p = params();
    // up is +x: a move of 0.2 along it adds 10%.
    let (v, _) = c.lookup(&at(0.2), &p).unwrap();
    assert!((v.x - 1.1).abs() < 1e-12, "{v:?}");
    // Rotating the shading normal about x by a small angle uses gdir[1]
    // (normal x shading normal is along -y... here about +x: along v).
    let c = cache();
    c.insert(AmbientRecord {
        dir_gradient: [0.0, 1.0],
        ..rec(0.0, 1.0, 5.0)
    });
    let a: f64 = 0.1;
    let q = AmbientQuery {
        shading_normal: DVec3::new(0.0, -a.sin(), a.cos()),
        ..at(0.0)
    };
    let (v, _) = c.lookup(&q, &p).unwrap();
    // z x (0, -sin a, cos a) = (sin a, 0, 0) = sin a * u; gdir[0] = 0, so
    // only a rotation with a v component changes it.
    assert!((v.x - 1.0).abs() < 1e-12, "{v:?}");
    let q = AmbientQuery {
        shading_normal: DVec3::new(a.sin(), 0.0, a.cos()),
        ..at(0.0)
    };
    let (v, _) = c.lookup(&q, &p).unwrap();
    // z x (sin a, 0, cos a) = (0, sin a, 0) = sin a * v.
    assert!((v.x - (1.0 + a.sin())).abs() < 1e-12, "{v:?}");
}

#[test]
fn invalid_records_are_refused_and_subscriber_hears_only_local_ones() {
    use std::sync::{Arc, Mutex};
    let c = cache();
    let heard = Arc::new(Mutex::new(Vec::new()));
    let h = heard.clone();
    c.set_subscriber(move |r| h.lock().unwrap().push(r.pos.x));
    assert!(!c.insert(AmbientRecord {
        weight: 2.0,
        ..rec(0.0, 1.0, 1.0)
    }));
    assert!(!c.insert_local(AmbientRecord {
        radii: [0.0, 1.0],
        ..rec(0.0, 1.0, 1.0)
    }));
    assert!(c.insert(rec(1.0, 1.0, 1.0)));
    assert!(c.insert_local(rec(2.0, 1.0, 1.0)));
    assert_eq!(c.len(), 2);
    assert_eq!(
        *heard.lock().unwrap(),
        vec![2.0],
        "only the locally made record is published"
    );
    let mut xs: Vec<f64> = c.records().iter().map(|r| r.pos.x).collect();
    xs.sort_by(f64::total_cmp);
    assert_eq!(xs, vec![1.0, 2.0]);
}

#[test]
fn leak_test_is_asked_only_for_flagged_directions() {
    let c = cache();
    // Corral flags every sector: the occlusion test decides.
    c.insert(AmbientRecord {
        corral: u32::MAX,
        ..rec(0.0, 1.0, 5.0)
    });
    let p = params();
    let mut asked = 0;
    let got = c.lookup_with(&at(0.3), &p, |ray, d| {
        asked += 1;
        assert!(d > 0.0 && (ray.dir.length() - 1.0).abs() < 1e-12);
        true
    });
    assert!(got.is_none() && asked == 1);
    assert!(c.lookup_with(&at(0.3), &p, |_, _| false).is_some());
}
