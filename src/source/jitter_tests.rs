//! Jittered source samples (`-dj`) are unbiased: the mean over many keyed
//! samples of `dom * cos` (the irradiance estimate over L) matches the
//! closed form tightly, for spheres close to and far from the point, and
//! for discs and squares.

use super::sample::for_each_sample;
use crate::random::RandomKey;
use crate::raytrace::RenderOptions;
use crate::testkit::Shape;
use crate::testkit::{irradiance_opts, lamp_scene, LampScene, L};
use glam::DVec3;
use std::f64::consts::PI;

/// Mean of `sum(dom * max(0, cos))` over `n` keys for source 0 of `set`
/// seen from `org` with upward normal: the irradiance over L.
fn mean_estimate(set: &LampScene, org: DVec3, dj: f64, n: u32) -> f64 {
    let sources = set.sources();
    let opts = RenderOptions {
        dj,
        ..irradiance_opts()
    };
    let mut sum = 0.0;
    for k in 0..n {
        let key = RandomKey::pixel(0, k, 3, 0);
        let mut rand = |dim| key.get(dim);
        let src = &sources.sources[0];
        for_each_sample(src, 0, org, 1.0, &opts, &mut rand, |s| {
            if super::shape::aim(src, org, s.dir).is_some() {
                sum += s.dom * s.dir.z.max(0.0);
            }
        });
    }
    sum / f64::from(n)
}

fn sphere(h: f64, r: f64) -> LampScene {
    let c = DVec3::new(0.0, 0.0, h);
    lamp_scene(
        ("light", &[L, L, L]),
        "sphere",
        &[0.0, 0.0, h, r],
        Some(Shape::Sphere { c, r }),
    )
}

#[test]
fn jittered_sphere_mean_is_closed_form() {
    // A sphere wholly above the point's horizon lights it as a point at
    // its centre: E / L = pi r^2 cos(theta) / D^2. Close spheres (D of
    // 1.5 to 3 radii) are where a biased sample layout shows: Radiance's
    // radial map of the jittered cube onto the ball is 3.3% low on the
    // axis at D = 1.5 r and 0.2% at 3 r.
    let r = 1.0;
    for (x, h) in [(0.0, 8.0), (0.0, 3.0), (0.0, 1.5), (1.0, 1.5), (2.0, 1.2)] {
        let set = sphere(h, r);
        let d2: f64 = x * x + h * h;
        let want = PI * r * r / d2 * h / d2.sqrt();
        for dj in [1.0, 0.5] {
            let got = mean_estimate(&set, DVec3::new(x, 0.0, 0.0), dj, 100_000);
            let rel = got / want - 1.0;
            assert!(
                rel.abs() <= 0.003,
                "sphere r {r} at ({x}, {h}), -dj {dj}: {got} vs {want} ({:+.3}%)",
                100.0 * rel
            );
        }
        let got = mean_estimate(&set, DVec3::new(x, 0.0, 0.0), 0.0, 1);
        assert!((got / want - 1.0).abs() <= 1e-9, "-dj 0 at ({x}, {h})");
    }
}

#[test]
fn jittered_sphere_crossing_the_horizon() {
    // A sphere of radius 1 centred at height 0.5 above a point 2 away:
    // part of it is below the horizon. The exact E / L is the integral of
    // cos+ over its cone, by a fine midpoint rule in the cone's own polar
    // coordinates. (Points in the ball, weighted by pi r^2 / d^2, are
    // 5.6% low here.)
    let (h, x, r) = (0.5, 2.0, 1.0);
    let set = sphere(h, r);
    let c = DVec3::new(-x, 0.0, h);
    let dd = c.length();
    let a = c / dd;
    let (cos_a, n) = ((1.0 - (r / dd).powi(2)).sqrt(), 2000);
    let u = a.cross(DVec3::Y).normalize();
    let v = a.cross(u);
    let mut want = 0.0;
    for i in 0..n {
        let ct = 1.0 - (f64::from(i) + 0.5) / f64::from(n) * (1.0 - cos_a);
        let st = (1.0 - ct * ct).sqrt();
        for j in 0..n {
            let phi = 2.0 * PI * (f64::from(j) + 0.5) / f64::from(n);
            let d = a * ct + (u * phi.cos() + v * phi.sin()) * st;
            want += d.z.max(0.0);
        }
    }
    want *= 2.0 * PI * (1.0 - cos_a) / f64::from(n * n);
    let got = mean_estimate(&set, DVec3::new(x, 0.0, 0.0), 1.0, 400_000);
    let rel = got / want - 1.0;
    assert!(rel.abs() <= 0.005, "{got} vs {want} ({:+.3}%)", 100.0 * rel);
}

#[test]
fn jittered_disc_and_square_means_are_closed_form() {
    // A disc of radius 1 at height 1, seen from its axis and from 0.5 off:
    // E / L = pi / 2 (1 - (h^2 + x^2 - R^2) / sqrt((h^2 + x^2 + R^2)^2 - 4 R^2 x^2)).
    let c = DVec3::new(0.0, 0.0, 1.0);
    let disc = lamp_scene(
        ("light", &[L, L, L]),
        "ring",
        &[0.0, 0.0, 1.0, 0.0, 0.0, -1.0, 0.0, 1.0],
        Some(Shape::Disc {
            c,
            n: -DVec3::Z,
            r: 1.0,
        }),
    );
    for x in [0.0f64, 0.5, 2.0] {
        let (h2, x2) = (1.0, x * x);
        let want = PI / 2.0 * (1.0 - (h2 + x2 - 1.0) / ((h2 + x2 + 1.0).powi(2) - 4.0 * x2).sqrt());
        let got = mean_estimate(&disc, DVec3::new(x, 0.0, 0.0), 1.0, 20_000);
        let rel = got / want - 1.0;
        assert!(rel.abs() <= 0.003, "disc x {x}: {got} vs {want}");
    }
    // A square of side 1 at height 1 over its centre (four corner
    // rectangles, each F = A/sqrt(1+A^2) atan(A/sqrt(1+A^2)) / (2 pi)).
    let v: Vec<f64> = [
        [-0.5, -0.5, 1.0],
        [-0.5, 0.5, 1.0],
        [0.5, 0.5, 1.0],
        [0.5, -0.5, 1.0],
    ]
    .concat();
    let sq = lamp_scene(("light", &[L, L, L]), "polygon", &v, None);
    let k = 0.5f64 / 1.25f64.sqrt();
    let want = 4.0 * k * k.atan();
    let got = mean_estimate(&sq, DVec3::ZERO, 1.0, 20_000);
    let rel = got / want - 1.0;
    assert!(rel.abs() <= 0.003, "square: {got} vs {want}");
}
