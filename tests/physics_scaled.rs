//! Irradiance (rpict -i) on a plane under a sphere light, a ring light and
//! a sun `source`, read through the scene language and `!xform -s`: the
//! closed-form answer within 1% at scales 1e-3, 1 and 1e5.

use glam::DVec3;
use radfarm::random::RandomKey;
use radfarm::raytrace::Ray;
use radfarm::raytrace::RenderOptions;
use radfarm::render::Renderer;
use radfarm::scene::{load_files, LoadOptions};
use std::f64::consts::PI;

const L: f64 = 100.0;

const GROUND: &str = "void plastic grey 0 0 5 .5 .5 .5 0 0\n\
    grey polygon ground 0 0 12 -10 -10 0 10 -10 0 10 10 0 -10 10 0\n";

/// Loads `base` scaled by `s` with `!xform -s`, from a file of its own,
/// with source jitter `-dj dj`.
fn scaled(name: &str, base: &str, s: f64, dj: f64) -> Renderer {
    let dir = std::path::Path::new(env!("CARGO_TARGET_TMPDIR")).join("physics_scaled");
    std::fs::create_dir_all(&dir).unwrap();
    let base_path = dir.join(format!("{name}.rad"));
    std::fs::write(&base_path, format!("{GROUND}{base}")).unwrap();
    let top = dir.join(format!("{name}-{s}.rad"));
    std::fs::write(&top, format!("!xform -s {s} {name}.rad\n")).unwrap();
    let loaded = load_files(&[top], &LoadOptions::default()).unwrap();
    let opts = RenderOptions {
        irradiance: true,
        dj,
        ..Default::default()
    };
    Renderer::new(loaded.scene, opts).unwrap()
}

/// Mean irradiance at ground point (x, y) over `n` keyed samples, from a
/// view ray coming straight down.
fn irradiance(r: &Renderer, x: f64, y: f64, s: f64, n: u32) -> f64 {
    let ray = Ray::new(DVec3::new(x, y, 0.1 * s), -DVec3::Z);
    let sum: f64 = (0..n)
        .map(|i| {
            r.trace_primary(&ray, f64::INFINITY, RandomKey::pixel(0, i, 7, 0))
                .y
        })
        .sum();
    sum / f64::from(n)
}

fn close(got: f64, want: f64, what: &str) {
    let rel = (got - want).abs() / want;
    eprintln!(
        "{what}: {got:.6} vs closed form {want:.6} ({:.3}%)",
        100.0 * rel
    );
    assert!(rel <= 0.01, "{what}: {got} vs {want}");
}

#[test]
fn sphere_light() {
    let base = format!("void light lamp 0 0 3 {L} {L} {L}\nlamp sphere bulb 0 0 4 0 0 2 0.25\n");
    for s in [1e-3, 1.0, 1e5] {
        // Aimed at the centre (-dj 0): one sample is exact. Jittered
        // (-dj 1): the mean of 1024 samples, each within 0.4% of the
        // closed form below the centre and 7.5% at x = 1.5.
        for (dj, n) in [(0.0, 1), (1.0, 1024)] {
            let r = scaled("sphere", &base, s, dj);
            for x in [0.0, 1.5] {
                // A sphere wholly above the horizon: E = pi L (r/d)^2 cos(theta).
                let d2: f64 = x * x + 4.0;
                let want = PI * L * 0.0625 / d2 * 2.0 / d2.sqrt();
                close(
                    irradiance(&r, x * s, 0.0, s, n),
                    want,
                    &format!("sphere s={s} -dj {dj} x={x}"),
                );
            }
        }
    }
}

#[test]
fn ring_light() {
    let base =
        format!("void light lamp 0 0 3 {L} {L} {L}\nlamp ring disc 0 0 8 0 0 1.5 0 0 -1 0 0.5\n");
    for s in [1e-3, 1.0, 1e5] {
        // Jittered over its partitions (-dj 1) and averaged: at -dj 0 the
        // partition centres of so large a disc are 1.2% off.
        let r = scaled("ring", &base, s, 1.0);
        // Straight under a disc of radius R at height h: E = pi L R^2 / (R^2 + h^2).
        let want = PI * L * 0.25 / (0.25 + 2.25);
        close(
            irradiance(&r, 0.0, 0.0, s, 256),
            want,
            &format!("ring s={s}"),
        );
    }
}

#[test]
fn sun_source() {
    let base = format!(
        "void light sunlight 0 0 3 {L} {L} {L}\nsunlight source sun 0 0 4 0 -0.6 0.8 0.533\n"
    );
    for s in [1e-3, 1.0, 1e5] {
        let r = scaled("sun", &base, s, 0.0);
        // E = L * solid angle * cos(theta), solid angle 2 pi (1 - cos(a/2)).
        let omega = 2.0 * PI * (1.0 - (0.533f64 / 2.0).to_radians().cos());
        close(
            irradiance(&r, 0.0, 0.0, s, 4),
            L * omega * 0.8,
            &format!("sun s={s}"),
        );
    }
}
