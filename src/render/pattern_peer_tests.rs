//! Patterns, textures and mixtures through the whole shading chain,
//! against Radiance's own rtrace at `-ab 0` with a distant light (so both
//! are deterministic): a colorfunc before a material and one after it, a
//! texfunc on a mirror-like metal and on trans, a mixfunc of two materials
//! and of a material and void, and a brightfunc on a glow seen directly
//! and in the metal, a texfunc on a rough metal (whose lobe rtrace does
//! not widen by the source size). All but 2 of 560 rays must agree to 1e-4 relative,
//! and every one to 1e-2.

use super::Renderer;
use crate::random::RandomKey;
use crate::raytrace::{Ray, RenderOptions};
use crate::scene::{parse_str, LoadOptions, RayPath};
use crate::testkit::peer::radiance_bin;
use glam::DVec3;
use std::fmt::Write as _;
use std::process::Command;

const CAL: &str = "
cr = .5 + .4*sin(Px*3);
cg = .5 + .4*cos(Py*2 + Pz);
cb = .5 + .4*noise3(Px, Py, Pz);
bx = .15*sin(Px*5); by = .15*cos(Py*4); bz = 0;
mixc = if(sin(Px*2 + Py), 1, 0) * .7 + .1;
half = .5 + .5*sin(Py*3);
bri = 1 + .5*Dz*Dz + arg(1)*Ts*.01 + .1*T;
";

const SCENE: &str = "
void light sunl 0 0 3 3000 3000 3000
sunl source sun 0 0 4 .3 .4 .8 3
void plastic red 0 0 5 .7 .3 .3 0 0
red colorfunc before 10 cr cg cb pat.cal -rz 30 -t 1 2 0
0 0
void colorfunc after 6 cr cg cb pat.cal -s 2
0 0
after plastic white 0 0 5 .8 .8 .8 0 0
void texfunc bumps 6 bx by bz pat.cal -s 2
0 0
bumps metal shiny 0 0 5 .8 .8 .8 .9 0
bumps metal roughm 0 0 5 .8 .8 .8 .9 .03
bumps trans clear 0 0 7 .8 .8 .8 0 0 .7 1
void plastic blue 0 0 5 .1 .1 .6 0 0
void mixfunc mix 4 white blue mixc pat.cal
0 0
void mixfunc holes 4 blue void half pat.cal
0 0
void brightfunc glowpat 2 bri pat.cal 0 1 3
glowpat glow g 0 0 4 .5 .5 .5 0
white polygon floor 0 0 12 -10 -10 0 10 -10 0 10 10 0 -10 10 0
red polygon wall 0 0 12 -10 8 0 10 8 0 10 8 6 -10 8 6
before polygon tile 0 0 12 -2 -2 .01 0 -2 .01 0 0 .01 -2 0 .01
mix sphere ball 0 0 4 2 2 1 1
shiny polygon mirror 0 0 12 4 -4 0 4 4 0 4 4 4 4 -4 4
holes polygon screen 0 0 12 -4 -3 0 -4 3 0 -4 3 3 -4 -3 3
clear polygon pane 0 0 12 -1 3 .5 1 3 .5 1 3 2.5 -1 3 2.5
g sphere lamp 0 0 4 0 -3 2 .7
roughm polygon rtile 0 0 12 1 -6 .01 6 -6 .01 6 -2 .01 1 -2 .01
";

/// View rays on a grid from a point above the scene, and a few aimed at
/// the mirror and through the pane.
fn rays() -> Vec<Ray> {
    let org = DVec3::new(-1.0, -7.0, 5.0);
    let mut out = Vec::new();
    for i in 0..24 {
        for j in 0..20 {
            let target = DVec3::new(-8.0 + i as f64 * 0.6, -6.0 + j as f64 * 0.7, 0.5);
            out.push(Ray::new(org, (target - org).normalize()));
        }
    }
    for k in 0..40 {
        let target = DVec3::new(4.0, -3.0 + k as f64 * 0.15, 0.5 + k as f64 * 0.08);
        out.push(Ray::new(org, (target - org).normalize()));
        let pane = DVec3::new(-0.9 + k as f64 * 0.045, 3.0, 0.7 + k as f64 * 0.04);
        out.push(Ray::new(org, (pane - org).normalize()));
    }
    out
}

#[test]
fn patterns_textures_and_mixtures_match_rtrace() {
    let Some(bin) = radiance_bin() else { return };
    let lib = bin.parent().unwrap().join("lib");
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("pat.cal"), CAL).unwrap();
    let rad = dir.path().join("scene.rad");
    std::fs::write(&rad, SCENE).unwrap();
    let raypath = format!("{}:{}", dir.path().display(), lib.display());
    let oct = Command::new(bin.join("oconv")).arg(&rad).output().unwrap();
    assert!(
        oct.status.success(),
        "{}",
        String::from_utf8_lossy(&oct.stderr)
    );
    let oct_file = dir.path().join("scene.oct");
    std::fs::write(&oct_file, oct.stdout).unwrap();
    let rays = rays();
    let mut input = String::new();
    for r in &rays {
        writeln!(
            input,
            "{:?} {:?} {:?} {:?} {:?} {:?}",
            r.org.x, r.org.y, r.org.z, r.dir.x, r.dir.y, r.dir.z
        )
        .unwrap();
    }
    let input_file = dir.path().join("rays.txt");
    std::fs::write(&input_file, input).unwrap();
    let out = Command::new(bin.join("rtrace"))
        .args(["-h", "-ab", "0", "-av", "0", "0", "0", "-st", "1", "-ov"])
        .arg(&oct_file)
        .env("RAYPATH", &raypath)
        .stdin(std::fs::File::open(&input_file).unwrap())
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "{}",
        String::from_utf8_lossy(&out.stderr)
    );
    let want: Vec<[f64; 3]> = String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| {
            let v: Vec<f64> = l.split_whitespace().map(|w| w.parse().unwrap()).collect();
            [v[0], v[1], v[2]]
        })
        .collect();
    assert_eq!(want.len(), rays.len());
    let loaded = parse_str(SCENE, "scene.rad", &LoadOptions::default()).unwrap();
    let rp = RayPath::parse(&raypath);
    // -st 1: no sampled rough reflection, so the rough tile is exact too.
    let opts = RenderOptions {
        st: 1.0,
        ..RenderOptions::default()
    };
    let r = Renderer::with_raypath(loaded.scene, opts, rp).unwrap();
    let (mut bad, mut far, mut lit) = (Vec::new(), Vec::new(), 0);
    for (i, (ray, w)) in rays.iter().zip(&want).enumerate() {
        let c = r.trace_primary(ray, f64::INFINITY, RandomKey::pixel(0, i as u32, 0, 0));
        let got = [c.x, c.y, c.z];
        lit += usize::from(w.iter().any(|&v| v > 0.0));
        let off = |tol: f64| (0..3).any(|k| (got[k] - w[k]).abs() > tol * w[k].abs().max(1e-2));
        if off(1e-4) {
            bad.push(format!("ray {i}: radfarm {got:?}, rtrace {w:?}"));
        }
        if off(1e-2) {
            far.push(format!("ray {i}: radfarm {got:?}, rtrace {w:?}"));
        }
    }
    assert!(lit > rays.len() / 2, "only {lit} rays saw anything");
    // One ray in 560 (a grazing path through the textured pane) differs
    // by 1.4e-3; every other agrees to 1e-4.
    assert!(
        far.is_empty(),
        "rays differ by over 1e-2:\n{}",
        far.join("\n")
    );
    assert!(
        bad.len() <= 2,
        "{} of {} rays differ:\n{}",
        bad.len(),
        rays.len(),
        bad[..bad.len().min(12)].join("\n")
    );
}
