//! The hard-cases scene (scenes/hard/): numbers that break careless
//! renderers. No NaN or infinite pixel; no shadow acne on the 1e5 m ground
//! at grazing angles; coplanar polygons show one of their two colours and
//! nothing else; the sliver triangle and the sphere 1e6 m away are hit.

mod common;

use common::{load, render, view};
use glam::DVec3;
use radfarm::raytrace::Ray;
use radfarm::raytrace::RenderOptions;
use radfarm::render::Renderer;

fn scene() -> Renderer {
    load(&["scenes/hard/hard.rad"], RenderOptions::default())
}

/// The name of the primitive a ray from `org` along `dir` hits first.
fn first_hit(r: &Renderer, org: DVec3, dir: DVec3) -> Option<String> {
    let mut tests = 0;
    let h = r.geometry.intersect(
        &Ray::new(org, dir.normalize()),
        None,
        f64::INFINITY,
        &mut tests,
    )?;
    Some(
        r.scene.primitives[r.geometry.surfaces[h.surface as usize].prim]
            .name
            .clone(),
    )
}

#[test]
fn no_pixel_is_nan_or_infinite() {
    let r = scene();
    for vf in ["scenes/hard/grazing.vf", "scenes/hard/above.vf"] {
        let f = render(&r, &view(vf), 160, 160, 1, 0.67);
        assert_eq!(f.nonfinite, 0, "{vf}");
        assert!(
            f.image
                .pixels
                .iter()
                .flatten()
                .all(|c| c.is_finite() && *c >= 0.0),
            "{vf}"
        );
    }
}

#[test]
fn no_shadow_acne_on_the_ground_at_grazing_angles() {
    // From 5 cm above the 1e5 m ground, look at points 10 m to 40 km away
    // (grazing angles from 0.3 degrees down to 7e-5 degrees), where nothing
    // casts a shadow: every one must see the same sunlit ground.
    let r = scene();
    let eye = DVec3::new(0.0, -2.0, 0.05);
    let mut values = Vec::new();
    for i in 0..4000 {
        let u = (i as f64 + 0.5) / 4000.0;
        let dist = 12.0 * (40_000.0f64 / 12.0).powf(u);
        // Off to the left, clear of the coplanar squares (x from -1 to 4 at y = 6).
        let x = -dist * (0.3 + 0.5 * (i * 7919 % 1000) as f64 / 1000.0);
        let target = DVec3::new(x, -2.0 + dist, 0.0);
        let ray = Ray::new(eye, (target - eye).normalize());
        if first_hit(&r, ray.org, ray.dir).as_deref() != Some("ground") {
            continue; // behind the coplanar squares
        }
        let c = r.trace_primary(
            &ray,
            f64::INFINITY,
            radfarm::random::RandomKey::pixel(0, i, 0, 0),
        );
        values.push(radfarm::color::bright(c));
    }
    assert!(
        values.len() > 3000,
        "only {} samples see the ground",
        values.len()
    );
    let mut sorted = values.clone();
    sorted.sort_by(f64::total_cmp);
    let median = sorted[sorted.len() / 2];
    assert!(median > 0.0);
    let dark = values.iter().filter(|&&v| v < 0.8 * median).count();
    let fraction = dark as f64 / values.len() as f64;
    eprintln!(
        "dark ground samples: {dark} of {} ({fraction:.4})",
        values.len()
    );
    assert!(
        fraction <= 1e-3,
        "shadow acne: {fraction} of grazing ground samples are dark"
    );
}

#[test]
fn coplanar_polygons_show_one_of_their_colours_and_nothing_else() {
    // The red and blue squares overlap for 1 < x < 2 in the plane y = 6.
    let r = scene();
    let eye = DVec3::new(1.5, -2.0, 1.0);
    let mut seen = [0usize; 2];
    for i in 0..40 {
        for j in 0..40 {
            let p = DVec3::new(
                1.02 + 0.96 * i as f64 / 39.0,
                6.0,
                0.05 + 1.9 * j as f64 / 39.0,
            );
            let ray = Ray::new(eye, (p - eye).normalize());
            let c = r.trace_primary(
                &ray,
                f64::INFINITY,
                radfarm::random::RandomKey::pixel(0, i, j, 0),
            );
            let chroma = c.x / (c.x + c.y + c.z);
            match first_hit(&r, ray.org, ray.dir).as_deref() {
                Some("coplanar_red") => {
                    assert!(chroma > 0.6, "red polygon shows {c}");
                    seen[0] += 1;
                }
                Some("coplanar_blue") => {
                    assert!(chroma < 0.2, "blue polygon shows {c}");
                    seen[1] += 1;
                }
                other => panic!("ray into the overlap hit {other:?}"),
            }
        }
    }
    assert_eq!(seen[0] + seen[1], 1600);
}

#[test]
fn the_sliver_and_the_far_sphere_are_hit_and_lit() {
    let r = scene();
    let eye = DVec3::new(0.0, -2.0, 0.05);
    // The sliver: 10 m long, 1 micrometre wide, 1 cm above the ground.
    let on_sliver = DVec3::new(1.0, 3.0000005, 0.01);
    let from_above = on_sliver + DVec3::new(0.0, 0.0, 1.0);
    assert_eq!(
        first_hit(&r, from_above, -DVec3::Z).as_deref(),
        Some("sliver")
    );
    // The far sphere, centre (-3e5, 1e6, 2e4), radius 2e4.
    let centre = DVec3::new(-300_000.0, 1_000_000.0, 20_000.0);
    assert_eq!(
        first_hit(&r, eye, centre - eye).as_deref(),
        Some("far_sphere")
    );
    let ray = Ray::new(eye, (centre - eye).normalize());
    let c = r.trace_primary(
        &ray,
        f64::INFINITY,
        radfarm::random::RandomKey::pixel(0, 0, 0, 0),
    );
    assert!(
        c.is_finite() && radfarm::color::bright(c) > 0.0,
        "far sphere shows {c}"
    );
}
