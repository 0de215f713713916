//! The shading entry point: cache reuse, `-av` and `-aw`, modifier lists.

use super::compute_tests::tracer;
use super::*;
use crate::color::Color;
use crate::random::RandomKey;
use glam::DVec3;

fn calc(p: AmbientParams) -> AmbientCalc {
    AmbientCalc::new(p, DVec3::splat(-5.0))
}

#[test]
fn second_nearby_hit_uses_the_cache() {
    let c = calc(AmbientParams {
        bounces: 1,
        ..AmbientParams::for_scene(10.0)
    });
    let mut t = tracer(|_, _| (Color::splat(1.0), 1.0));
    let q = AmbientQuery::new(DVec3::ZERO, DVec3::Z, 0, 1.0);
    let v0 = c.multambient(
        &q,
        Color::splat(0.5),
        None,
        RandomKey::pixel(0, 0, 0, 0),
        &mut t,
    );
    let rays = t.rays;
    let q2 = AmbientQuery {
        pos: DVec3::new(0.01, 0.0, 0.0),
        ..q
    };
    let v1 = c.multambient(
        &q2,
        Color::splat(0.5),
        None,
        RandomKey::pixel(0, 1, 0, 0),
        &mut t,
    );
    assert_eq!(t.rays, rays, "no new rays for a nearby point");
    assert!((v0 - v1).abs().max_element() < 1e-3, "{v0:?} {v1:?}");
    assert_eq!(c.cache.len(), 1);
    assert_eq!(c.counts(), (1, 1));
}

#[test]
fn excluded_modifiers_and_ambient_weight_average() {
    let mut p = AmbientParams {
        bounces: 1,
        value: Color::splat(0.2),
        value_weight: 1,
        ..AmbientParams::for_scene(10.0)
    };
    p.list.apply("ae", "glass").unwrap();
    let c = calc(p);
    let mut t = tracer(|_, _| (Color::splat(0.8), 1.0));
    let q = AmbientQuery::new(DVec3::ZERO, DVec3::Z, 0, 1.0);
    let key = RandomKey::pixel(0, 0, 0, 0);
    // Nothing computed yet: -av alone.
    assert_eq!(
        c.multambient(&q, Color::ONE, Some("glass"), key, &mut t),
        Color::splat(0.2)
    );
    assert_eq!(t.rays, 0);
    c.multambient(&q, Color::ONE, Some("wall"), key, &mut t);
    assert_eq!(c.cache.len(), 1);
    // -aw 1 with one value of brightness 0.8: exp((ln 0.2 + ln 0.8 + ln 0.5) / 2).
    let expect = ((0.2f64.ln() + 0.8f64.ln() + 0.5f64.ln()) / 2.0).exp();
    let got = c.multambient(&q, Color::ONE, Some("glass"), key, &mut t);
    assert!((got.x - expect).abs() < 1e-9, "{got:?} vs {expect}");
}

#[test]
fn calculation_is_shared_between_threads() {
    fn send_sync<T: Send + Sync>() {}
    send_sync::<AmbientCalc>();
    send_sync::<AmbientCache>();
    send_sync::<AmbientRecord>();
}
