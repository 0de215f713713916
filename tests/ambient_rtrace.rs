//! Irradiance under a glowing panel, half hidden by a blocker, computed by
//! the ambient calculation over the project's real geometry (BVH and
//! polygons), against the closed-form answer and against Radiance's
//! `rtrace -I -ab 1` (when ../shared is present).

mod common;

use glam::DVec3;
use radfarm::accel::Geometry;
use radfarm::ambient::{
    compute_record, compute_value, AmbientParams, AmbientQuery, AmbientSample, AmbientTracer,
    Computed,
};
use radfarm::color::Color;
use radfarm::random::RandomKey;
use radfarm::scene::{parse_str, LoadOptions, PrimType, SceneDescription};
use std::f64::consts::PI;
use std::process::Command;

/// A 2 x 2 glow panel (radiance 3, not a light source) 2 above a black
/// floor; a black blocker at height 1 over x >= 0.
const SCENE: &str = "
void glow sky 0 0 4 3 3 3 0
void plastic black 0 0 5 0 0 0 0 0
black polygon floor 0 0 12  -5 -5 0  5 -5 0  5 5 0  -5 5 0
sky polygon panel 0 0 12  -1 -1 2  -1 1 2  1 1 2  1 -1 2
black polygon blocker 0 0 12  0 -3 1  0 3 1  3 3 1  3 -3 1
";

/// Ambient rays see the glow's radiance and nothing else.
struct GlowTracer<'a> {
    scene: &'a SceneDescription,
    geometry: &'a Geometry,
    floor: u32,
}

impl AmbientTracer for GlowTracer<'_> {
    fn trace_sample(&mut self, s: &AmbientSample) -> Option<(Color, f64)> {
        let mut tests = 0;
        let Some(hit) =
            self.geometry
                .intersect(&s.ray, Some(self.floor), f64::INFINITY, &mut tests)
        else {
            return Some((Color::ZERO, f64::INFINITY));
        };
        let prim = &self.scene.primitives[self.geometry.surfaces[hit.surface as usize].prim];
        let m = &self.scene.primitives[prim.modifier.expect("has a material")];
        let l = if m.ptype == PrimType::Glow {
            Color::new(m.rargs[0], m.rargs[1], m.rargs[2])
        } else {
            Color::ZERO
        };
        Some((l, hit.t))
    }
}

/// Form factor from a point to a parallel a x b rectangle whose corner is
/// straight above it at height 1.
fn corner_form_factor(a: f64, b: f64) -> f64 {
    let (sa, sb) = ((1.0 + a * a).sqrt(), (1.0 + b * b).sqrt());
    (a / sa * (b / sa).atan() + b / sb * (a / sb).atan()) / (2.0 * PI)
}

fn setup() -> (SceneDescription, Geometry, u32) {
    let scene = parse_str(SCENE, "panel.rad", &LoadOptions::default())
        .unwrap()
        .scene;
    let geometry = Geometry::build(&scene).unwrap();
    let floor = geometry
        .surfaces
        .iter()
        .position(|s| scene.primitives[s.prim].name == "floor")
        .unwrap() as u32;
    (scene, geometry, floor)
}

/// Irradiance without a cache, many divisions and no super-samples (those
/// need four per row of divisions: 4 x 181 here).
fn irradiance(at: DVec3, key: u32) -> f64 {
    let (scene, geometry, floor) = setup();
    let mut t = GlowTracer {
        scene: &scene,
        geometry: &geometry,
        floor,
    };
    let p = AmbientParams {
        bounces: 1,
        accuracy: 0.0,
        divisions: 32768,
        super_samples: 0,
        min_weight: 1e-6,
        ..AmbientParams::for_scene(geometry.scene_size())
    };
    let q = AmbientQuery::new(at, DVec3::Z, 0, 1.0);
    PI * compute_value(&p, &q, Color::ONE, RandomKey::pixel(0, key, 0, 0), &mut t)
        .unwrap()
        .x
}

#[test]
fn half_hidden_panel_matches_the_closed_form() {
    // Under the panel's centre: four 1 x 1 corner rectangles at height 2,
    // the blocker hides exactly the x > 0 half.
    let e = PI * 3.0 * 4.0 * corner_form_factor(0.5, 0.5) / 2.0;
    let got = irradiance(DVec3::ZERO, 1);
    assert!((got / e - 1.0).abs() < 0.01, "ours {got} closed form {e}");
    // At x = 0.5 only the strip x < -0.5 of the panel shows; at x = -2 the
    // whole panel, off to the side: differences of corner rectangles.
    let strip = |x0: f64, x1: f64| {
        PI * 3.0 * 2.0 * (corner_form_factor(x1 / 2.0, 0.5) - corner_form_factor(x0 / 2.0, 0.5))
    };
    for (at, e) in [
        (DVec3::new(0.5, 0.0, 0.0), strip(1.0, 1.5)),
        (DVec3::new(-2.0, 0.0, 0.0), strip(1.0, 3.0)),
    ] {
        let got = irradiance(at, 3);
        assert!(
            (got / e - 1.0).abs() < 0.015,
            "at {at}: ours {got} closed form {e}"
        );
    }
    // With the cache's settings (-aa 0.2 -ad 512 -as 128) the record's
    // value, super-samples included, is still close.
    let (scene, geometry, floor) = setup();
    let mut t = GlowTracer {
        scene: &scene,
        geometry: &geometry,
        floor,
    };
    let p = AmbientParams {
        bounces: 1,
        ..AmbientParams::for_scene(geometry.scene_size())
    };
    let q = AmbientQuery::new(DVec3::ZERO, DVec3::Z, 0, 1.0);
    let Computed::Record(r) = compute_record(&p, &q, RandomKey::pixel(0, 2, 0, 0), &mut t).0 else {
        panic!("no record")
    };
    assert!(
        (PI * r.value.x / e - 1.0).abs() < 0.04,
        "record {} closed form {e}",
        PI * r.value.x
    );
    // An edge right overhead: the record is smaller than the largest radius.
    assert!(r.radii[0] < p.max_radius(), "radii {:?}", r.radii);
}

#[test]
fn agrees_with_rtrace() {
    let Some(bin) = common::radiance_bin() else {
        return;
    };
    let dir = bin.parent().unwrap().to_path_buf();
    let tmp = tempfile::tempdir().unwrap();
    std::fs::write(tmp.path().join("panel.rad"), SCENE).unwrap();
    let oct = Command::new(dir.join("bin/oconv"))
        .arg("panel.rad")
        .current_dir(tmp.path())
        .output()
        .unwrap();
    assert!(oct.status.success());
    std::fs::write(tmp.path().join("panel.oct"), oct.stdout).unwrap();
    let points = [
        DVec3::ZERO,
        DVec3::new(0.5, 0.0, 0.0),
        DVec3::new(-2.0, 0.0, 0.0),
        DVec3::new(-0.3, 0.7, 0.0),
    ];
    let input: String = points
        .iter()
        .map(|p| format!("{} {} {} 0 0 1\n", p.x, p.y, p.z))
        .collect();
    let mut child = Command::new(dir.join("bin/rtrace"))
        .env("RAYPATH", format!(".:{}", dir.join("lib").display()))
        .args([
            "-h",
            "-I",
            "-ab",
            "1",
            "-aa",
            "0",
            "-ad",
            "8192",
            "-lw",
            "1e-6",
            "panel.oct",
        ])
        .current_dir(tmp.path())
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    use std::io::Write;
    child
        .stdin
        .take()
        .unwrap()
        .write_all(input.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success());
    let theirs: Vec<f64> = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| l.split_whitespace().next().unwrap().parse().unwrap())
        .collect();
    assert_eq!(theirs.len(), points.len());
    for (i, (p, e)) in points.iter().zip(&theirs).enumerate() {
        let ours = irradiance(*p, 10 + i as u32);
        eprintln!("irradiance at {p}: radfarm {ours:.5}, rtrace {e:.5}");
        // rtrace's own noise at -ad 8192 is about 1.5% in the penumbra.
        assert!(
            (ours / e - 1.0).abs() < 0.03,
            "at {p}: ours {ours} rtrace {e}"
        );
    }
}

/// Runs rtrace on the panel scene with `args`, one line of input per point;
/// returns the first colour component of each output line.
fn rtrace(args: &[&str], points: &[DVec3]) -> Option<Vec<f64>> {
    let bin = common::radiance_bin()?;
    let dir = bin.parent().unwrap().to_path_buf();
    let tmp = tempfile::tempdir().unwrap();
    std::fs::write(tmp.path().join("panel.rad"), SCENE).unwrap();
    let oct = Command::new(dir.join("bin/oconv"))
        .arg("panel.rad")
        .current_dir(tmp.path())
        .output()
        .unwrap();
    std::fs::write(tmp.path().join("panel.oct"), oct.stdout).unwrap();
    let input: String = points
        .iter()
        .map(|p| format!("{} {} {} 0 0 1\n", p.x, p.y, p.z))
        .collect();
    let mut child = Command::new(dir.join("bin/rtrace"))
        .env("RAYPATH", format!(".:{}", dir.join("lib").display()))
        .args(["-h", "-I", "-ab", "1"])
        .args(args)
        .arg("panel.oct")
        .current_dir(tmp.path())
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    use std::io::Write;
    child
        .stdin
        .take()
        .unwrap()
        .write_all(input.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success());
    let text = String::from_utf8(out.stdout).unwrap();
    Some(
        text.lines()
            .map(|l| l.split_whitespace().next().unwrap().parse().unwrap())
            .collect(),
    )
}

#[test]
fn cached_line_of_points_against_rtrace_with_its_cache() {
    // 200 points across the floor into the blocker's penumbra (from x = 1
    // on the panel is hidden).
    let points: Vec<DVec3> = (0..200)
        .map(|i| DVec3::new(-3.0 + 3.6 * f64::from(i) / 199.0, 0.3, 0.0))
        .collect();
    let (scene, geometry, floor) = setup();
    let p = AmbientParams {
        bounces: 1,
        accuracy: 0.1,
        resolution: 256,
        divisions: 1024,
        super_samples: 256,
        ..AmbientParams::for_scene(geometry.scene_size())
    };
    let calc = radfarm::ambient::AmbientCalc::new(p.clone(), DVec3::splat(-5.0 - 1e-5));
    let mut t = GlowTracer {
        scene: &scene,
        geometry: &geometry,
        floor,
    };
    let ours: Vec<f64> = points
        .iter()
        .enumerate()
        .map(|(i, at)| {
            let q = AmbientQuery::new(*at, DVec3::Z, 0, 1.0);
            PI * calc
                .multambient(
                    &q,
                    Color::ONE,
                    None,
                    RandomKey::pixel(0, i as u32, 0, 0),
                    &mut t,
                )
                .x
        })
        .collect();
    let truth: Vec<f64> = points
        .iter()
        .enumerate()
        .map(|(i, at)| irradiance(*at, 1000 + i as u32))
        .collect();
    let mean_rel = |v: &[f64]| {
        v.iter()
            .zip(&truth)
            .map(|(a, b)| (a - b).abs() / b)
            .sum::<f64>()
            / truth.len() as f64
    };
    let ours_err = mean_rel(&ours);
    let (hits, computed) = calc.counts();
    eprintln!("radfarm -aa 0.1: {computed} records for 200 points ({hits} cache hits), mean relative error {ours_err:.4}");
    assert!(ours_err < 0.06, "mean relative error {ours_err}");
    assert!(
        computed < 100,
        "the cache is used: {computed} records for 200 points"
    );
    let af = tempfile::tempdir().unwrap();
    let af = af.path().join("panel.amb");
    let af_s = af.to_str().unwrap();
    let args = [
        "-aa", "0.1", "-ar", "256", "-ad", "1024", "-as", "256", "-af", af_s,
    ];
    let Some(theirs) = rtrace(&args, &points) else {
        return;
    };
    let their_records = radfarm::ambient::read_ambient_file(af_s)
        .unwrap()
        .records
        .len();
    eprintln!("rtrace  -aa 0.1: {their_records} records for 200 points");
    assert!(
        computed as f64 > 0.5 * their_records as f64
            && (computed as f64) < 2.0 * their_records as f64,
        "record counts: ours {computed}, rtrace {their_records}"
    );
    let theirs_err = mean_rel(&theirs);
    eprintln!("rtrace  -aa 0.1: mean relative error {theirs_err:.4} against our -aa 0 reference");
    assert!(
        ours_err < 2.0 * theirs_err + 0.005,
        "ours {ours_err} rtrace {theirs_err}"
    );
}
