//! Direct lighting against closed-form irradiance (`-i` mode), at several
//! scene scales, plus source visibility, spotlights and a mirror image.

use super::rtrace_refs_tests::check;
use crate::raytrace::RenderOptions;
use crate::testkit::{close, irradiance_opts, lamp_scene, prim, Shape, L};
use glam::DVec3;
use std::f64::consts::PI;

#[test]
fn sphere_light_irradiance() {
    for s in [1.0, 1e-3, 1e5] {
        let (h, r) = (2.0 * s, 0.5 * s);
        let sh = Shape::Sphere {
            c: DVec3::new(0.0, 0.0, h),
            r,
        };
        let set = lamp_scene(("light", &[L, L, L]), "sphere", &[0.0, 0.0, h, r], Some(sh));
        for x in [0.0, 1.0 * s, 3.0 * s] {
            // A sphere wholly above the horizon lights like a point:
            // E = pi L (r/d)^2 cos(theta), d^2 = x^2 + h^2, cos = h/d.
            let d2: f64 = x * x + h * h;
            let want = PI * L * r * r / d2 * h / d2.sqrt();
            let got = set.value(DVec3::new(x, 0.0, 0.0), s, &irradiance_opts()).y;
            close(got, want, 0.01, &format!("sphere scale {s} x {x}"));
        }
    }
}

#[test]
fn ring_light_irradiance() {
    for s in [1.0, 1e-3, 1e5] {
        let (h, rr) = (1.0 * s, 1.0 * s);
        let c = DVec3::new(0.0, 0.0, h);
        let sh = Shape::Disc {
            c,
            n: -DVec3::Z,
            r: rr,
        };
        let set = lamp_scene(
            ("light", &[L, L, L]),
            "ring",
            &[0.0, 0.0, h, 0.0, 0.0, -1.0, 0.0, rr],
            Some(sh),
        );
        for x in [0.0, 0.5 * s, 2.0 * s] {
            // A disc of radius R at height h parallel to the plane, seen
            // from a point x off its axis:
            // E = pi L / 2 * (1 - (h^2 + x^2 - R^2) / sqrt((h^2 + x^2 + R^2)^2 - 4 R^2 x^2)).
            let (h2, x2, r2) = (h * h, x * x, rr * rr);
            let want = PI * L / 2.0
                * (1.0 - (h2 + x2 - r2) / ((h2 + x2 + r2).powi(2) - 4.0 * r2 * x2).sqrt());
            // Jittered samples (-dj 1) are unbiased: their mean is within 1%.
            let jit = RenderOptions {
                dj: 1.0,
                ..irradiance_opts()
            };
            let got = set.mean(DVec3::new(x, 0.0, 0.0), s, &jit, 400).y;
            close(got, want, 0.01, &format!("ring scale {s} x {x}"));
            // Part centres (-dj 0, -ds .25) are within 3% this close.
            let got = set.value(DVec3::new(x, 0.0, 0.0), s, &irradiance_opts()).y;
            close(got, want, 0.03, &format!("ring centres scale {s} x {x}"));
        }
    }
}

#[test]
fn square_polygon_light_irradiance() {
    let (h, a) = (1.0, 0.5);
    let v = [[-a, -a, h], [-a, a, h], [a, a, h], [a, -a, h]];
    let rargs: Vec<f64> = v.iter().flatten().copied().collect();
    let set = lamp_scene(("light", &[L, L, L]), "polygon", &rargs, None);
    // Below the centre of a square of side 2a: four corner rectangles a x a,
    // each of form factor F = 1/(2 pi) * 2 * A/sqrt(1+A^2) atan(A/sqrt(1+A^2)),
    // A = a/h; E = pi L * 4F.
    let k = a / h;
    let f = 1.0 / PI * k / (1.0 + k * k).sqrt() * (k / (1.0 + k * k).sqrt()).atan();
    let jit = RenderOptions {
        dj: 1.0,
        ..irradiance_opts()
    };
    close(
        set.mean(DVec3::ZERO, 1.0, &jit, 64).y,
        PI * L * 4.0 * f,
        0.01,
        "square",
    );
    // Part centres: the midpoint rule over 4 x 4 parts, 1.2% high.
    close(
        set.value(DVec3::ZERO, 1.0, &irradiance_opts()).y,
        PI * L * 4.0 * f,
        0.015,
        "square centres",
    );
}

#[test]
fn sun_source_irradiance() {
    for s in [1.0, 1e-3, 1e5] {
        let dir = DVec3::new(0.3, 0.2, 1.0).normalize();
        let set = lamp_scene(
            ("light", &[L, L, L]),
            "source",
            &[0.3, 0.2, 1.0, 0.533],
            None,
        );
        // A distant disc of angular diameter 0.533 degrees:
        // E = L * 2 pi (1 - cos(0.533/2 degrees)) * cos(theta).
        let omega = 2.0 * PI * (1.0 - (0.533f64 / 2.0).to_radians().cos());
        let got = set
            .value(DVec3::new(5.0 * s, -3.0 * s, 0.0), s, &irradiance_opts())
            .y;
        close(got, L * omega * dir.z, 0.01, &format!("sun scale {s}"));
    }
}

/// Recorded from rtrace 6.0a (see rtrace_refs_tests.rs for the command):
/// `-i` under `lamp polygon src 0 0 12 -.5 -.5 1 -.5 .5 1 .5 .5 1 .5 -.5 1`;
/// `solar source sun 0 0 4 0.3 0.2 1 0.533` (light 1000) behind
/// `pane ring win 0 0 8 0 0 1 0 0 1 0 0.5` (glass .96); and
/// `void spotlight sp 0 0 7 100 100 100 60 0 0 -1`, `sp ring src 0 0 8 0 0 1 0 0 -1 0 0.05`.
#[test]
fn irradiance_matches_rtrace() {
    let opts = RenderOptions {
        irradiance: true,
        ..Default::default()
    };
    let v: Vec<f64> = [
        [-0.5, -0.5, 1.0],
        [-0.5, 0.5, 1.0],
        [0.5, 0.5, 1.0],
        [0.5, -0.5, 1.0],
    ]
    .concat();
    let sq = lamp_scene(("light", &[100.0; 3]), "polygon", &v, None);
    check(sq.value(DVec3::ZERO, 1.0, &opts), [76.13641; 3], "square");
    check(
        sq.value(DVec3::new(0.7, 0.2, 0.0), 1.0, &opts),
        [42.07510; 3],
        "square off",
    );
    let mut sun = lamp_scene(
        ("light", &[1000.0; 3]),
        "source",
        &[0.3, 0.2, 1.0, 0.533],
        None,
    );
    let pane = prim(&mut sun.scene, None, "glass", "pane", &[], &[0.96; 3]);
    sun.shapes.push((
        Shape::Disc {
            c: DVec3::Z,
            n: DVec3::Z,
            r: 0.5,
        },
        pane,
    ));
    check(
        sun.value(DVec3::ZERO, 1.0, &opts),
        [0.05627436; 3],
        "sun through glass",
    );
    check(
        sun.value(DVec3::new(3.0, 0.0, 0.0), 1.0, &opts),
        [0.06393800; 3],
        "sun",
    );
    let sh = Shape::Disc {
        c: DVec3::Z,
        n: -DVec3::Z,
        r: 0.05,
    };
    let mat: &[f64] = &[100.0, 100.0, 100.0, 60.0, 0.0, 0.0, -1.0];
    let spot = lamp_scene(
        ("spotlight", mat),
        "ring",
        &[0.0, 0.0, 1.0, 0.0, 0.0, -1.0, 0.0, 0.05],
        Some(sh),
    );
    check(
        spot.value(DVec3::new(0.3, 0.0, 0.0), 1.0, &opts),
        [0.1724601; 3],
        "spot",
    );
    check(
        spot.value(DVec3::new(1.0, 0.0, 0.0), 1.0, &opts),
        [0.0; 3],
        "spot out",
    );
}

#[test]
fn cylinder_light_irradiance() {
    // A thin tube of radius r, length 2a, along x at height D: a line
    // source of width 2r, E = 2 r L / D * (a D / (a^2 + D^2) + atan(a / D)).
    let (a, d, r) = (1.0f64, 1.0f64, 0.01);
    let (p0, p1) = (DVec3::new(-a, 0.0, d), DVec3::new(a, 0.0, d));
    let rargs = [p0.x, p0.y, p0.z, p1.x, p1.y, p1.z, r];
    let set = lamp_scene(("light", &[L, L, L]), "cylinder", &rargs, None);
    let want = 2.0 * r * L / d * (a * d / (a * a + d * d) + (a / d).atan());
    let jit = RenderOptions {
        dj: 1.0,
        ..irradiance_opts()
    };
    close(
        set.mean(DVec3::ZERO, 1.0, &jit, 400).y,
        want,
        0.01,
        "tube jittered",
    );
    close(
        set.value(DVec3::ZERO, 1.0, &irradiance_opts()).y,
        want,
        0.02,
        "tube",
    );
    // rtrace 6.0a -i on `lamp cylinder src 0 0 7 -1 0 1 1 0 1 0.01`.
    check(
        set.value(DVec3::ZERO, 1.0, &irradiance_opts()),
        [2.575975; 3],
        "tube rtrace",
    );
    let off = set.value(DVec3::new(0.7, 0.3, 0.0), 1.0, &irradiance_opts());
    check(off, [1.849811; 3], "tube rtrace off axis");
}

/// A ray exactly on the edge of a 180-degree distant glow sees it: Radiance
/// stores the solid angle as a float, rounded up past 2 pi (the test suite's
/// `glass` views look straight up at such a west sky).
#[test]
fn the_edge_of_a_hemisphere_source_is_inside_it() {
    let text = "void glow g 0 0 4 1 .5 .25 0\ng source west 0 0 4 -1 0 0 180\n";
    let loaded = crate::scene::parse_str(text, "t.rad", &Default::default()).unwrap();
    let opts = crate::raytrace::RenderOptions::default();
    let r = crate::render::Renderer::new(loaded.scene, opts).unwrap();
    let key = crate::random::RandomKey::pixel(0, 0, 0, 0);
    let up = crate::raytrace::Ray::new(glam::DVec3::ZERO, glam::DVec3::Z);
    assert_eq!(
        r.trace_primary(&up, f64::INFINITY, key),
        crate::color::Color::new(1.0, 0.5, 0.25)
    );
    let east = crate::raytrace::Ray::new(
        glam::DVec3::ZERO,
        glam::DVec3::new(1e-6, 0.0, 1.0).normalize(),
    );
    assert_eq!(
        r.trace_primary(&east, f64::INFINITY, key),
        crate::color::Color::ZERO
    );
}
