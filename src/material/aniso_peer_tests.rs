//! plastic2, metal2, trans2 and ashik2 against Radiance's own rtrace at
//! `-ab 0` with a distant light. With `-st 1` nothing is sampled, so the
//! direct light through the anisotropic lobes and the diffuse parts are
//! deterministic in both programs and every ray must agree to 1e-4
//! relative: front and back faces, an orientation vector from a .cal with
//! a transform, one using the (turned) normal, one parallel to the normal
//! (the isotropic fallback), a colour pattern and a normal perturbation
//! (on trans2: a texture on a rough metal differs from rtrace by up to 7%
//! for isotropic metal too, a difference of the shared texture path).
//! With `-st 0` the sampled reflection and transmission are compared as
//! means of many samples of the same ray in each program, within four
//! standard errors. rtrace also refuses what radfarm refuses.

use crate::random::RandomKey;
use crate::raytrace::{Ray, RenderOptions};
use crate::render::Renderer;
use crate::scene::{parse_str, LoadOptions, RayPath};
use crate::testkit::peer::radiance_bin;
use glam::DVec3;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::Command;

const CAL: &str = "
ux = 1; uy = 0; uz = 0;
nx = 1; ny = Nz + .5*Ny; nz = 0;
cx = -Py; cy = Px; cz = 0;
tx = cos(Px); ty = sin(Px); tz = .3;
cr = .6 + .3*sin(Px*3); cg = .6; cb = .6 + .3*cos(Py*2);
bx = .1*sin(Px*4); by = .1*cos(Py*5); bz = .1*sin(Pz*3);
";

const SCENE: &str = "
void light sunl 0 0 3 3 3 3
sunl source sun 0 0 4 .3 .4 .8 3
void glow skyglow 0 0 4 .2 .3 .5 0
skyglow source sky 0 0 4 0 0 1 180
void plastic white 0 0 5 .8 .8 .8 0 0
void plastic2 brushed 6 ux uy uz aniso.cal -rz 30 0 6 .6 .5 .4 .08 .05 .3
void plastic2 under 4 nx ny nz aniso.cal 0 6 .4 .6 .5 .1 .3 .06
void plastic2 punt 4 0 0 1 . 0 6 .5 .5 .5 .1 .1 .12
void texfunc bumps 6 bx by bz aniso.cal -s 2
0 0
void metal2 bumpy 4 ux uy uz aniso.cal 0 6 .8 .7 .5 .4 .05 .2
void metal2 spun 8 cx cy cz aniso.cal -t 2 2 0 0 6 .8 .7 .5 .5 .04 .15
void colorfunc stripes 4 cr cg cb aniso.cal
0 0
stripes ashik2 ashball 4 0 0 1 . 0 8 .4 .3 .3 .3 .3 .3 20 400
void ashik2 ashtile 8 tx ty tz aniso.cal -rz 45 -s 3 0 8 .2 .3 .4 .5 .4 .3 300 30
bumps trans2 frost 4 1 0 0 . 0 8 .6 .7 .8 .04 .1 .2 .6 .7
void trans2 clear2 4 0 0 1 . 0 8 .7 .8 .6 .03 .15 .05 .5 .8
white polygon floor 0 0 12 -10 -10 0 10 -10 0 10 10 0 -10 10 0
brushed polygon t1 0 0 12 -8 -6 .01 -4 -6 .01 -4 -2 .01 -8 -2 .01
under polygon t2 0 0 12 -8 -1 .01 -8 3 .01 -4 3 .01 -4 -1 .01
punt polygon t3 0 0 12 -3 -6 .01 0 -6 .01 0 -3 .01 -3 -3 .01
bumpy polygon t4 0 0 12 1 -6 .01 4 -6 .01 4 -2 .01 1 -2 .01
ashtile polygon t5 0 0 12 5 -6 .01 8 -6 .01 8 -2 .01 5 -2 .01
spun sphere s1 0 0 4 2 2 1 1
ashball sphere s2 0 0 4 -2 1 1 .8
frost polygon p1 0 0 12 5 2 .5 8 2 .5 8 2 3 5 2 3
clear2 polygon p2 0 0 12 -8 5 .5 -5 5 .5 -5 5 3 -8 5 3
";

/// View rays on a grid from above the scene's front, rays at the two
/// panes from both sides, and rays at the spheres.
fn rays() -> Vec<Ray> {
    let org = DVec3::new(-1.0, -7.0, 5.0);
    let at = |o: DVec3, t: DVec3| Ray::new(o, (t - o).normalize());
    let mut out = Vec::new();
    for i in 0..24 {
        for j in 0..20 {
            out.push(at(
                org,
                DVec3::new(-8.0 + i as f64 * 0.7, -6.0 + j as f64 * 0.6, 0.5),
            ));
        }
    }
    let behind = DVec3::new(0.0, 10.0, 3.0);
    for k in 0..20 {
        let f = k as f64 / 20.0;
        out.push(at(org, DVec3::new(5.2 + 2.6 * f, 2.0, 0.7 + 2.1 * f)));
        out.push(at(org, DVec3::new(-7.8 + 2.6 * f, 5.0, 2.8 - 2.1 * f)));
        out.push(at(behind, DVec3::new(5.2 + 2.6 * f, 2.0, 0.7 + 2.1 * f)));
        out.push(at(behind, DVec3::new(-7.8 + 2.6 * f, 5.0, 2.8 - 2.1 * f)));
        out.push(at(org, DVec3::new(1.2 + 1.6 * f, 1.5, 0.4 + 1.4 * f)));
        out.push(at(org, DVec3::new(-2.6 + 1.2 * f, 0.5, 0.5 + 1.1 * f)));
    }
    out
}

/// The scene and its .cal in a temporary directory, compiled by oconv.
struct Peer {
    bin: PathBuf,
    dir: tempfile::TempDir,
    raypath: String,
}

impl Peer {
    fn new(bin: PathBuf, scene: &str) -> Peer {
        let lib = bin.parent().unwrap().join("lib");
        let dir = tempfile::tempdir().unwrap();
        std::fs::write(dir.path().join("aniso.cal"), CAL).unwrap();
        let rad = dir.path().join("scene.rad");
        std::fs::write(&rad, scene).unwrap();
        let raypath = format!("{}:{}", dir.path().display(), lib.display());
        let oct = Command::new(bin.join("oconv")).arg(&rad).output().unwrap();
        let msg = String::from_utf8_lossy(&oct.stderr).to_string();
        assert!(oct.status.success(), "{msg}");
        std::fs::write(dir.path().join("scene.oct"), oct.stdout).unwrap();
        Peer { bin, dir, raypath }
    }

    /// rtrace's colours for `rays` under options `opts`, or its error.
    fn rtrace(&self, opts: &[&str], rays: &[Ray]) -> Result<Vec<[f64; 3]>, String> {
        let mut input = String::new();
        for r in rays {
            let (o, d) = (r.org, r.dir);
            writeln!(
                input,
                "{:?} {:?} {:?} {:?} {:?} {:?}",
                o.x, o.y, o.z, d.x, d.y, d.z
            )
            .unwrap();
        }
        let file = self.dir.path().join("rays.txt");
        std::fs::write(&file, input).unwrap();
        let out = Command::new(self.bin.join("rtrace"))
            .args(["-h", "-ab", "0", "-av", "0", "0", "0", "-ov"])
            .args(opts)
            .arg(self.dir.path().join("scene.oct"))
            .env("RAYPATH", &self.raypath)
            .stdin(std::fs::File::open(&file).unwrap())
            .output()
            .unwrap();
        if !out.status.success() {
            return Err(String::from_utf8_lossy(&out.stderr).to_string());
        }
        let text = String::from_utf8(out.stdout).unwrap();
        Ok(text
            .lines()
            .map(|l| {
                let v: Vec<f64> = l.split_whitespace().map(|w| w.parse().unwrap()).collect();
                [v[0], v[1], v[2]]
            })
            .collect())
    }

    fn renderer(&self, scene: &str, opts: RenderOptions) -> Renderer {
        let loaded = parse_str(scene, "scene.rad", &LoadOptions::default()).unwrap();
        let rp = RayPath::parse(&self.raypath);
        Renderer::with_raypath(loaded.scene, opts, rp).unwrap()
    }

    fn path(&self) -> &Path {
        self.dir.path()
    }
}

#[test]
fn anisotropic_direct_and_diffuse_match_rtrace() {
    let Some(bin) = radiance_bin() else { return };
    let peer = Peer::new(bin, SCENE);
    let rays = rays();
    let want = peer.rtrace(&["-st", "1", "-lr", "7", "-lw", "1e-3"], &rays);
    let want = want.unwrap();
    assert_eq!(want.len(), rays.len());
    let opts = RenderOptions {
        st: 1.0,
        ..RenderOptions::default()
    };
    let r = peer.renderer(SCENE, opts);
    let (mut bad, mut lit) = (Vec::new(), 0);
    for (i, (ray, w)) in rays.iter().zip(&want).enumerate() {
        let c = r.trace_primary(ray, f64::INFINITY, RandomKey::pixel(0, i as u32, 0, 0));
        let got = [c.x, c.y, c.z];
        lit += usize::from(w.iter().any(|&v| v > 0.0));
        let off = (0..3).any(|k| (got[k] - w[k]).abs() > 1e-4 * w[k].abs().max(1e-2));
        if off {
            bad.push(format!("ray {i}: radfarm {got:?}, rtrace {w:?}"));
        }
    }
    assert!(lit > rays.len() * 3 / 4, "only {lit} rays saw anything");
    assert!(
        bad.is_empty(),
        "{} of {} rays differ:\n{}",
        bad.len(),
        rays.len(),
        bad[..bad.len().min(40)].join("\n")
    );
}

/// Mean and variance of the mean of `v`.
fn stats(v: &[f64]) -> (f64, f64) {
    let n = v.len() as f64;
    let m = v.iter().sum::<f64>() / n;
    let var = v.iter().map(|x| (x - m).powi(2)).sum::<f64>() / (n - 1.0);
    (m, var / n)
}

#[test]
fn anisotropic_sampled_specular_matches_rtrace_in_the_mean() {
    let Some(bin) = radiance_bin() else { return };
    let peer = Peer::new(bin, SCENE);
    let org = DVec3::new(-1.0, -7.0, 5.0);
    let behind = DVec3::new(0.0, 10.0, 3.0);
    // One point on each surface with a sampled lobe, the panes from both
    // sides; each ray traced K times (rtrace moves its sample index on
    // every ray, radfarm takes sample s of the ray's pixel).
    let targets = [
        (org, DVec3::new(-6.0, -4.0, 0.01)),
        (org, DVec3::new(-6.0, 1.0, 0.01)),
        (org, DVec3::new(2.5, -4.0, 0.01)),
        (org, DVec3::new(6.5, -4.0, 0.01)),
        (org, DVec3::new(1.6, 1.4, 1.6)),
        (org, DVec3::new(-2.2, 0.6, 1.5)),
        (org, DVec3::new(6.5, 2.0, 1.5)),
        (org, DVec3::new(-6.5, 5.0, 1.5)),
        (behind, DVec3::new(6.5, 2.0, 1.5)),
        (behind, DVec3::new(-6.5, 5.0, 1.5)),
    ];
    const K: usize = 300;
    let rays: Vec<Ray> = targets
        .iter()
        .flat_map(|&(o, t)| std::iter::repeat_n(Ray::new(o, (t - o).normalize()), K))
        .collect();
    let args = ["-st", "0", "-ss", "8", "-lr", "7", "-lw", "1e-4"];
    let want = peer.rtrace(&args, &rays).unwrap();
    let fixed = peer.rtrace(&["-st", "1", "-lw", "1e-4"], &rays).unwrap();
    let opts = RenderOptions {
        st: 0.0,
        ss: 8.0,
        lw: 1e-4,
        ..RenderOptions::default()
    };
    let r = peer.renderer(SCENE, opts);
    let (mut bad, mut sampled) = (Vec::new(), 0);
    for (t, chunk) in rays.chunks(K).enumerate() {
        let sum = |c: &[f64; 3]| c[0] + c[1] + c[2];
        let theirs: Vec<f64> = want[t * K..(t + 1) * K].iter().map(sum).collect();
        let ours: Vec<f64> = (0..K)
            .map(|s| {
                let key = RandomKey::pixel(0, t as u32, 0, s as u32);
                let c = r.trace_primary(&chunk[s], f64::INFINITY, key);
                c.x + c.y + c.z
            })
            .collect();
        let ((mt, vt), (mo, vo)) = (stats(&theirs), stats(&ours));
        let se = (vt + vo).sqrt();
        let unsampled = sum(&fixed[t * K]);
        let line = format!(
            "target {t}: radfarm {mo:.5}, rtrace {mt:.5} (se {se:.5}, unsampled {unsampled:.5})"
        );
        eprintln!("{line}");
        if (mo - mt).abs() > 4.0 * se + 1e-3 * mt.abs() {
            bad.push(line);
        }
        // The sampled part is there: well above the unsampled value.
        sampled += usize::from(mt - unsampled > 8.0 * se);
    }
    assert!(bad.is_empty(), "{}", bad.join("\n"));
    assert!(
        sampled >= targets.len() / 2,
        "only {sampled} targets sample"
    );
}

#[test]
fn rtrace_refuses_what_radfarm_refuses() {
    let Some(bin) = radiance_bin() else { return };
    for (mat, theirs, ours) in [
        (
            "void plastic2 m 4 ux uy uz aniso.cal 0 6 .5 .5 .5 .1 0 .1",
            "roughness too small",
            "scene.rad:2:1: bad arguments for plastic2 \"m\": u roughness 0 is too small",
        ),
        (
            "void trans2 m 4 ux uy uz aniso.cal 0 6 .5 .5 .5 .1 .1 .1",
            "bad number of real arguments",
            "scene.rad:2:1: wrong number of reals for trans2 \"m\": found 6, expected 8",
        ),
    ] {
        let scene = format!(
            "void plastic white 0 0 5 .8 .8 .8 0 0\n{mat}\n\
             m polygon t 0 0 12 -1 -1 0 1 -1 0 1 1 0 -1 1 0\n"
        );
        let peer = Peer::new(bin.clone(), &scene);
        let ray = Ray::new(DVec3::new(0.0, 0.0, 1.0), -DVec3::Z);
        let e = peer.rtrace(&[], &[ray]).unwrap_err();
        assert!(e.contains(theirs), "rtrace said {e}");
        let loaded = parse_str(&scene, "scene.rad", &LoadOptions::default());
        let e = match loaded {
            Err(e) => e.to_string(),
            Ok(l) => {
                let rp = RayPath::parse(&peer.raypath);
                let r = Renderer::with_raypath(l.scene, RenderOptions::default(), rp);
                r.err().expect("radfarm refuses").to_string()
            }
        };
        assert_eq!(e, ours);
        let _ = peer.path();
    }
}
