//! Shading tests: Fresnel, glass, the specular threshold and sampling,
//! antimatter and illum.

use super::*;
use crate::scene::SceneDescription;
use crate::testkit::{prim, LitScene, Shape};

/// Fresnel reflectance of an interface for both polarisations.
fn fresnel(cos1: f64, n1: f64, n2: f64) -> (f64, f64) {
    let sin2 = n1 / n2 * (1.0 - cos1 * cos1).sqrt();
    let cos2 = (1.0 - sin2 * sin2).sqrt();
    let rs = ((n1 * cos1 - n2 * cos2) / (n1 * cos1 + n2 * cos2)).powi(2);
    let rp = ((n1 * cos2 - n2 * cos1) / (n1 * cos2 + n2 * cos1)).powi(2);
    (rs, rp)
}

#[test]
fn dielectric_slab_transmits_as_fresnel() {
    // A slab of index 1.5 between z = 0 and z = -1; light only from below.
    // A low -lw keeps the weak internal reflections (the default 1e-3
    // stops the second one at normal incidence, as in Radiance).
    let lit = LitScene::unlit(vec![Some(Material::Dielectric {
        color: Color::ONE,
        rindex: 1.5,
        hartmann: 0.0,
    })])
    .with(RenderOptions {
        lw: 1e-7,
        ..Default::default()
    });
    let shapes = vec![
        (Shape::ground(f64::INFINITY), 0),
        (
            Shape::Disc {
                c: -DVec3::Z,
                n: -DVec3::Z,
                r: f64::INFINITY,
            },
            0,
        ),
    ];
    let mut tr = lit.tracer(shapes);
    tr.background = |d| if d.z < 0.0 { Color::ONE } else { Color::ZERO };
    for deg in [0.0f64, 30.0, 45.0, 60.0, 75.0] {
        let (s, c) = deg.to_radians().sin_cos();
        let dir = DVec3::new(s, 0.0, -c);
        let got = tr.trace(&Ray::new(-dir, dir), None, &RayState::primary()).x;
        // Incoherent multiple reflections in a slab, with Radiance's
        // unpolarised reflectance R at each interface: T = (1 - R) / (1 + R).
        let (rs, rp) = fresnel(c, 1.0, 1.5);
        let r = 0.5 * (rs + rp);
        let model = (1.0 - r) / (1.0 + r);
        // (-lr 7 cuts the series after a few internal reflections.)
        assert!(
            (got - model).abs() < 1e-4 * model,
            "{deg} deg: {got} vs {model}"
        );
        // Per polarisation (exact for unpolarised light), which Radiance's
        // model follows within 1% up to 45 degrees.
        let exact = 0.5 * ((1.0 - rs) / (1.0 + rs) + (1.0 - rp) / (1.0 + rp));
        if deg <= 45.0 {
            assert!(
                (got - exact).abs() / exact < 0.01,
                "{deg} deg: {got} vs {exact}"
            );
        }
    }
    // One interface: the refracted fraction is Fresnel's 1 - R, and the
    // radiance inside is divided by n^2 (the solid angle narrows).
    tr.shapes.truncate(1);
    for deg in [0.0f64, 30.0, 60.0, 80.0] {
        let (s, c) = deg.to_radians().sin_cos();
        let dir = DVec3::new(s, 0.0, -c);
        let got = tr.trace(&Ray::new(-dir, dir), None, &RayState::primary()).x * 2.25;
        let (rs, rp) = fresnel(c, 1.0, 1.5);
        let want = 1.0 - 0.5 * (rs + rp);
        assert!((got - want).abs() < 1e-9, "{deg} deg: {got} vs {want}");
    }
}

#[test]
fn glass_pane_matches_radiance_formula() {
    let tn = 0.96;
    let lit = LitScene::unlit(vec![Some(Material::Glass {
        color: Color::splat(tn),
        rindex: 1.52,
    })]);
    let mut tr = lit.tracer(vec![(Shape::ground(f64::INFINITY), 0)]);
    tr.background = |d| if d.z < 0.0 { Color::ONE } else { Color::ZERO };
    let got = tr
        .trace(&Ray::new(DVec3::Z, -DVec3::Z), None, &RayState::primary())
        .x;
    // Normal incidence: r = ((n-1)/(n+1))^2, T = (1-r)^2 tn / (1 - r^2 tn^2).
    let r = ((1.52f64 - 1.0) / 2.52).powi(2);
    let want = (1.0 - r).powi(2) * tn / (1.0 - r * r * tn * tn);
    assert!((got - want).abs() < 1e-9, "{got} vs {want}");
    // Radiance's documented inverse gives back the transmissivity, and 0.96
    // is its "88% transmittance" glass.
    let back = ((0.840_252_843_5 + 0.007_252_223_9 * got * got).sqrt() - 0.916_653_066_1)
        / 0.003_626_111_9
        / got;
    assert!((back - tn).abs() < 1e-3, "{back}");
    assert!((got - 0.88).abs() < 0.005);
}

#[test]
fn rough_specular_sampled_only_above_threshold() {
    let plane = vec![(Shape::ground(f64::INFINITY), 0)];
    let dir = DVec3::new(0.6, 0.0, -0.8);
    let ray = Ray::new(-dir, dir);
    for (spec, st, sampled) in [(0.1, 0.15, false), (0.1, 0.05, true), (0.2, 0.15, true)] {
        let lit = LitScene::unlit(vec![Some(Material::Plastic {
            color: Color::ONE,
            spec,
            rough: 0.1,
        })])
        .with(RenderOptions {
            st,
            av: Color::splat(0.5),
            ..Default::default()
        });
        let mut tr = lit.tracer(plane.clone());
        tr.background = |_| Color::ONE;
        let c = tr.trace(&ray, None, &RayState::primary());
        // One primary ray, plus one specular sample if above threshold.
        assert_eq!(
            tr.children,
            if sampled { 2 } else { 1 },
            "spec {spec} st {st}"
        );
        // Below the threshold the specular part joins the ambient term.
        let want = if sampled {
            0.5 * (1.0 - spec) + spec
        } else {
            0.5
        };
        assert!((c.x - want).abs() < 1e-12, "{c} vs {want}");
    }
}

#[test]
fn specular_sampling_count_and_zero_jitter() {
    let plane = vec![(Shape::ground(f64::INFINITY), 0)];
    let dir = DVec3::new(0.6, 0.0, -0.8);
    let mut lit = LitScene::unlit(vec![Some(Material::Metal {
        color: Color::ONE,
        spec: 0.9,
        rough: 0.2,
    })]);
    // -ss 4: four samples for a view ray.
    lit.opts.ss = 4.0;
    let mut tr = lit.tracer(plane.clone());
    tr.trace(&Ray::new(-dir, dir), None, &RayState::primary());
    assert_eq!(tr.children, 5);
    // -ss 0: the one sample goes exactly to the mirror direction.
    lit.opts.ss = 0.0;
    let mut tr = lit.tracer(plane);
    tr.background = |d| {
        if (d - DVec3::new(0.6, 0.0, 0.8)).length() < 1e-12 {
            Color::ONE
        } else {
            Color::ZERO
        }
    };
    let c = tr.trace(&Ray::new(-dir, dir), None, &RayState::primary());
    assert!((c.x - 0.9).abs() < 1e-12, "{c}");
}

#[test]
fn antimatter_cuts_a_hole() {
    // Ground plane "grey" and an antimatter sphere clipping it at the origin.
    let mut s = SceneDescription::default();
    let g = prim(
        &mut s,
        None,
        "plastic",
        "grey",
        &[],
        &[0.5, 0.5, 0.5, 0.0, 0.0],
    );
    let a = prim(&mut s, None, "antimatter", "hole", &["grey"], &[]);
    let lit = LitScene::build(&s, &[]).with(RenderOptions {
        av: Color::ONE,
        ..Default::default()
    });
    let shapes = vec![
        (Shape::ground(f64::INFINITY), g),
        (
            Shape::Sphere {
                c: DVec3::ZERO,
                r: 1.0,
            },
            a,
        ),
    ];
    let mut tr = lit.tracer(shapes);
    tr.background = |_| Color::splat(7.0);
    let down = |x: f64| Ray::new(DVec3::new(x, 0.0, 5.0), -DVec3::Z);
    // Through the sphere the ground is gone; outside it is there.
    assert_eq!(
        tr.trace(&down(0.5), None, &RayState::primary()),
        Color::splat(7.0)
    );
    assert_eq!(
        tr.trace(&down(2.0), None, &RayState::primary()),
        Color::splat(0.5)
    );
}

#[test]
fn illum_looks_like_its_alternate() {
    let mut s = SceneDescription::default();
    let _pane = prim(&mut s, None, "glass", "pane", &[], &[0.96, 0.96, 0.96]);
    let i = prim(&mut s, None, "illum", "win", &["pane"], &[50.0, 50.0, 50.0]);
    let v = prim(&mut s, None, "illum", "open", &[], &[50.0, 50.0, 50.0]);
    let lit = LitScene::build(&s, &[]);
    let ray = Ray::new(DVec3::Z, -DVec3::Z);
    let bg = |d: DVec3| if d.z < 0.0 { Color::ONE } else { Color::ZERO };
    for (m, want) in [
        (i, glass::glass_coefs(Color::splat(0.96), 1.52, 1.0).0.x),
        (v, 1.0),
    ] {
        let mut tr = lit.tracer(vec![(Shape::ground(f64::INFINITY), m)]);
        tr.background = bg;
        let c = tr.trace(&ray, None, &RayState::primary());
        assert!((c.x - want).abs() < 1e-12, "{c} vs {want}");
    }
}

#[test]
fn rough_specular_sampling_mean_matches_rtrace() {
    // `void glow skyglow 0 0 4 1 1 1 0`, `skyglow source sky 0 0 4 -1 0 0.6 40`,
    // `void metal mat 0 0 5 .8 .8 .8 .9 .2` on the ground; 20000 rays
    // `1 0 1 -1 0 -1` through rtrace 6.0a averaged 0.39762 +- 0.00253 at
    // -ss 1 and 0.343554 +- 0.00113 at -ss 4 (which weights samples).
    let mut s = SceneDescription::default();
    let sg = prim(&mut s, None, "glow", "skyglow", &[], &[1.0, 1.0, 1.0, 0.0]);
    let sky = prim(
        &mut s,
        Some(sg),
        "source",
        "sky",
        &[],
        &[-1.0, 0.0, 0.6, 40.0],
    );
    let m = prim(
        &mut s,
        None,
        "metal",
        "mat",
        &[],
        &[0.8, 0.8, 0.8, 0.9, 0.2],
    );
    let mut lit = LitScene::build(&s, &[(u32::MAX, sky)]);
    for (ss, want, sigma) in [(1.0, 0.39762, 0.00253), (4.0, 0.343554, 0.00113)] {
        lit.opts.ss = ss;
        let mut tr = lit.tracer(vec![(Shape::ground(1000.0), m)]);
        let ray = Ray::new(
            DVec3::new(1.0, 0.0, 1.0),
            DVec3::new(-1.0, 0.0, -1.0).normalize(),
        );
        let n = 20000;
        let mut sum = 0.0;
        for k in 0..n {
            tr.start(crate::random::RandomKey::pixel(0, k, 0, 0));
            sum += tr.trace(&ray, None, &RayState::primary()).x;
        }
        let mean = sum / f64::from(n);
        // Both are estimates with about the same spread: 3 sigma of the difference.
        assert!(
            (mean - want).abs() < 3.0 * sigma * 2f64.sqrt(),
            "-ss {ss}: {mean} vs {want}"
        );
    }
}
