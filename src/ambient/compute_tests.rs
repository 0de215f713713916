//! Known answers for hemisphere sampling and record computation, with
//! synthetic tracers (no scene, no materials).

use super::*;
use crate::color::Color;
use crate::random::RandomKey;
use glam::DVec3;

/// Radiance and distance as functions of the sample direction.
pub(crate) struct FnTracer<F: FnMut(DVec3, DVec3) -> (Color, f64)> {
    pub f: F,
    pub rays: u32,
}

impl<F: FnMut(DVec3, DVec3) -> (Color, f64)> AmbientTracer for FnTracer<F> {
    fn trace_sample(&mut self, s: &AmbientSample) -> Option<(Color, f64)> {
        self.rays += 1;
        Some((self.f)(s.ray.org, s.ray.dir))
    }
}

pub(crate) fn tracer<F: FnMut(DVec3, DVec3) -> (Color, f64)>(f: F) -> FnTracer<F> {
    FnTracer { f, rays: 0 }
}

fn params() -> AmbientParams {
    AmbientParams {
        bounces: 1,
        ..AmbientParams::for_scene(10.0)
    }
}

fn query() -> AmbientQuery {
    AmbientQuery::new(DVec3::ZERO, DVec3::Z, 0, 1.0)
}

fn record(c: Computed) -> AmbientRecord {
    match c {
        Computed::Record(r) => r,
        other => panic!("expected a record, got {other:?}"),
    }
}

/// Distance from the origin along `dir` to the plane x = `x` (infinite if
/// the ray does not go there).
fn to_wall(dir: DVec3, x: f64) -> f64 {
    if dir.x > 1e-9 {
        x / dir.x
    } else {
        f64::INFINITY
    }
}

#[test]
fn uniform_radiance_gives_l_and_no_gradients() {
    let l = Color::new(0.3, 0.6, 0.9);
    let mut t = tracer(|_, _| (l, 2.0));
    let (c, counts) = compute_record(&params(), &query(), RandomKey::pixel(0, 1, 2, 3), &mut t);
    let r = record(c);
    assert!(
        (r.value - l).abs().max_element() < 1e-9,
        "value {:?}",
        r.value
    );
    assert_eq!(
        counts.divisions,
        23 * 23,
        "sqrt(512) + 0.5 divisions per axis"
    );
    assert_eq!(counts.super_samples, 0, "divisions agree: no super-samples");
    assert_eq!(t.rays, 23 * 23);
    for g in r.pos_gradient.iter().chain(&r.dir_gradient) {
        assert!(
            g.abs() < 0.25,
            "gradients {:?} {:?}",
            r.pos_gradient,
            r.dir_gradient
        );
    }
    assert!(r.validate().is_ok());
    assert!((r.normal - DVec3::Z).length() < 1e-12 && r.up.dot(DVec3::Z).abs() < 1e-9);
    // Shading multiplies by the reflectance.
    let calc = AmbientCalc::new(params(), DVec3::splat(-5.0));
    let mut t = tracer(|_, _| (l, 2.0));
    let v = calc.multambient(
        &query(),
        Color::splat(0.7),
        None,
        RandomKey::pixel(0, 0, 0, 0),
        &mut t,
    );
    assert!((v - l * 0.7).abs().max_element() < 1e-9, "{v:?}");
}

#[test]
fn cosine_weighted_estimator_of_a_cosine_sky() {
    // L = cos(theta): the mean over a cosine-weighted hemisphere is 2/3.
    let p = AmbientParams {
        divisions: 4096,
        super_samples: 0,
        ..params()
    };
    let mut t = tracer(|_, d: DVec3| (Color::splat(d.z), f64::INFINITY));
    let r = record(compute_record(&p, &query(), RandomKey::pixel(0, 5, 5, 0), &mut t).0);
    assert!((r.value.x - 2.0 / 3.0).abs() < 2e-3, "value {}", r.value.x);
    // An open sky: radii at the largest allowed (a fifth of the scene).
    assert!(
        (r.radii[1] - p.max_radius()).abs() < 1e-9,
        "radii {:?}",
        r.radii
    );
}

#[test]
fn sharp_edge_gets_super_samples_and_smaller_radii() {
    let p = params();
    let q = query();
    let key = RandomKey::pixel(0, 9, 9, 0);
    let mut uniform = tracer(|_, _| (Color::splat(1.0), 1.0));
    let (ru, cu) = compute_record(&p, &q, key, &mut uniform);
    let mut edge = tracer(|_, d: DVec3| (Color::splat(if d.x > 0.3 { 10.0 } else { 0.1 }), 1.0));
    let (re, ce) = compute_record(&p, &q, key, &mut edge);
    let (ru, re) = (record(ru), record(re));
    assert_eq!(cu.super_samples, 0);
    assert!(ce.super_samples > 64, "super-samples {}", ce.super_samples);
    assert!(ce.super_samples <= 128, "at most -as {}", ce.super_samples);
    assert_eq!(edge.rays, 529 + ce.super_samples);
    assert!(
        re.radii[0] < ru.radii[0],
        "edge {:?} uniform {:?}",
        re.radii,
        ru.radii
    );
    // Brighter to +x: the position or direction gradient says so.
    // Turning the normal toward +x (about +y) brightens it.
    let toward_x = re.up.y * re.dir_gradient[0] + re.v_dir().y * re.dir_gradient[1];
    assert!(toward_x > 0.1, "direction gradient {:?}", re.dir_gradient);
}

#[test]
fn hessian_radius_near_a_wall_is_smaller_than_in_the_open() {
    let p = params();
    let q = query();
    let key = RandomKey::pixel(0, 3, 4, 0);
    let radius = |wall: f64| {
        let mut t = tracer(|_, d| {
            // A dim wall half a unit high under a bright sky.
            let dist = to_wall(d, wall);
            if dist.is_finite() && d.z * dist < 0.5 {
                (Color::splat(0.1), dist)
            } else {
                (Color::splat(1.0), f64::INFINITY)
            }
        });
        record(compute_record(&p, &q, key, &mut t).0).radii
    };
    let (near, far) = (radius(0.3), radius(50.0));
    assert!(near[0] < 0.75 * far[0], "near {near:?} far {far:?}");
    // The reach of the record (radius times -aa) stops short of the wall.
    assert!(near[0] * p.accuracy < 0.3, "near {near:?}");
    assert!(near[0] >= p.min_radius() - 1e-12, "never below -ar's limit");
    assert!(far[1] <= p.max_radius() + 1e-12);
}

#[test]
fn randomness_is_a_function_of_the_key() {
    let p = params();
    let q = query();
    let f = |_: DVec3, d: DVec3| (Color::splat(1.0 + d.x), 1.0 + d.y);
    let a = compute_record(&p, &q, RandomKey::pixel(0, 1, 1, 0), &mut tracer(f)).0;
    let b = compute_record(&p, &q, RandomKey::pixel(0, 1, 1, 0), &mut tracer(f)).0;
    let c = compute_record(&p, &q, RandomKey::pixel(0, 1, 1, 1), &mut tracer(f)).0;
    assert_eq!(a, b);
    assert_ne!(a, c);
}

#[test]
fn no_cache_samples_every_time_with_fewer_divisions_for_weak_rays() {
    let p = AmbientParams {
        accuracy: 0.0,
        ..params()
    };
    let calc = AmbientCalc::new(p.clone(), DVec3::splat(-5.0));
    let mut t = tracer(|_, _| (Color::splat(2.0), 1.0));
    let key = RandomKey::pixel(0, 0, 0, 0);
    let v1 = calc.multambient(&query(), Color::splat(0.5), None, key, &mut t);
    let v2 = calc.multambient(&query(), Color::splat(0.5), None, key, &mut t);
    assert!(
        (v1 - Color::splat(1.0)).abs().max_element() < 1e-9,
        "{v1:?}"
    );
    assert_eq!(v1, v2);
    assert_eq!(
        t.rays,
        2 * 23 * 23,
        "sqrt(512 * ray weight) divisions, twice"
    );
    let weak = AmbientQuery {
        weight: 0.25,
        ..query()
    };
    calc.multambient(&weak, Color::splat(0.5), None, key, &mut t);
    assert_eq!(
        t.rays,
        2 * 23 * 23 + 11 * 11,
        "fewer divisions for a weak ray"
    );
    assert!(calc.cache.is_empty(), "-aa 0 caches nothing");
    // Beyond the last bounce: -av.
    let deep = AmbientQuery {
        level: 1,
        ..query()
    };
    let p2 = AmbientParams {
        value: Color::splat(0.25),
        ..p
    };
    let calc = AmbientCalc::new(p2, DVec3::ZERO);
    assert_eq!(
        calc.multambient(&deep, Color::splat(0.5), None, key, &mut t),
        Color::splat(0.125)
    );
}

#[test]
fn super_samples_need_four_per_row_of_divisions() {
    // rpict 6.0a's ray counts: at -ad 256 (16 divisions per axis) -as 63
    // adds no rays, -as 64 does; at the second bounce (weight 0.5, 11
    // divisions) 43 super-samples add none, 44 do.
    let edge = |_: DVec3, d: DVec3| (Color::splat(if d.x > 0.3 { 10.0 } else { 0.1 }), 1.0);
    let key = RandomKey::pixel(0, 9, 9, 0);
    for (level, weight, as_off, as_on, ns) in [(0, 1.0, 63, 64, 16), (1, 0.5, 86, 88, 11)] {
        let q = AmbientQuery::new(DVec3::ZERO, DVec3::Z, level, weight);
        for (s, on) in [(as_off, false), (as_on, true)] {
            let p = AmbientParams {
                divisions: 256,
                super_samples: s,
                ..params()
            };
            let mut t = tracer(edge);
            let (_, c) = compute_record(&p, &q, key, &mut t);
            assert_eq!(c.divisions, ns * ns, "level {level}");
            assert_eq!(
                c.super_samples > 0,
                on,
                "level {level} -as {s}: {} super-samples",
                c.super_samples
            );
            assert_eq!(t.rays, ns * ns + c.super_samples);
        }
    }
}
