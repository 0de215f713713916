//! The seven function materials of m_brdf.c against Radiance's own rtrace
//! at `-ab 0` with a distant light and a constant ambient (so both are
//! deterministic): a textured and patterned plasfunc floor, metfunc on a
//! sphere and a back face, transfunc, two BRTDfunc panes (one textured,
//! seen and lit from both sides, passing shadows) and a constant one, and
//! the three *data types over a 2-D data file, one of them transformed
//! and one a back face. Every ray's colour must agree to 1e-4 relative.

use crate::random::RandomKey;
use crate::raytrace::{Ray, RenderOptions};
use crate::render::Renderer;
use crate::scene::{parse_str, LoadOptions, RayPath};
use crate::testkit::peer::radiance_bin;
use glam::DVec3;
use std::fmt::Write as _;
use std::path::Path;
use std::process::Command;

const CAL: &str = "
bx = .1*sin(Px*3); by = .1*cos(Py*2); bz = 0;
wx = .08*sin(Pz*4); wy = 0; wz = .08*cos(Px*5);
cr = .7 + .3*sin(Px); cg = .7 + .3*cos(Py); cb = .8;
mirr(lx, ly, lz) = lx*(Dx+2*RdotP*NxP) + ly*(Dy+2*RdotP*NyP) + lz*(Dz+2*RdotP*NzP);
pf(lx, ly, lz, om) = .2 + .5*sq(bound(0, mirr(lx, ly, lz), 1)) + .1*CrP + .01*arg(5) + om;
mf(lx, ly, lz) = .5 + .4*lz*Nz + .1*Rdot;
tf(lx, ly, lz, om) = .3 + .5*abs(lx*Dx + ly*Dy + lz*Dz);
bt(lx, ly, lz, om) = .2*abs(lz) + .1*CgP + .05*NzP + .03*Py;
th(x, y, z, o) = Acos(z)*180/PI;
ph(x, y, z, o) = Atan2(y, x)*180/PI + 180;
dv(v, x, y, z, o) = v*(1 + .2*x);
dm(v, x) = v*.8 + .1*x;
";

const DATA: &str = "2
0 180 5
0 360 5
.1 .2 .3 .4 .5
.6 .5 .4 .3 .2
.3 .9 .1 .7 .5
.2 .2 .8 .8 .2
.5 .4 .3 .2 .1
";

const SCENE: &str = "
void light sunl 0 0 3 1000 1000 1000
sunl source sun 0 0 4 .2 .6 .7 3
void texfunc bumps 6 bx by bz brdf.cal -s 2
0 0
bumps colorfunc tint 6 cr cg cb brdf.cal -rz 20
0 0
tint plasfunc floorm 2 pf brdf.cal 0 5 .6 .55 .5 .08 .5
void metfunc metm 4 mf brdf.cal -rz 30
0 4 .8 .6 .4 .3
void transfunc transm 2 tf brdf.cal 0 6 .5 .7 .6 .05 .6 .4
void texfunc wav 4 wx wy wz brdf.cal
0 0
wav colorfunc wtint 4 cr cg cb brdf.cal
0 0
wtint BRTDfunc brtdm 10 .1 .1*CrP .05 .3*abs(Dz) .25 .2 bt bt 0 brdf.cal
0 9 .1 .2 .1 .3 .1 .1 .1 .15 .1
void BRTDfunc brtd0 10 .2 .2 .2 .4 .4 .4 0 0 0 .
0 9 0 0 0 0 0 0 .1 .1 .1
void plasdata pdat 5 dv ang.dat brdf.cal th ph 0 4 .5 .6 .7 .1
void metdata mdat 7 dm ang.dat brdf.cal th ph -rx 40 0 4 .7 .7 .5 .2
void transdata tdat 5 dv ang.dat brdf.cal th ph 0 6 .6 .6 .6 .04 .5 .5
floorm polygon floor 0 0 12 -10 -10 0 10 -10 0 10 10 0 -10 10 0
transm polygon pane_t 0 0 12 -6 3 .5 -3 3 .5 -3 3 3 -6 3 3
brtdm polygon pane_b 0 0 12 -2.5 3 .5 .5 3 .5 .5 3 3 -2.5 3 3
brtdm polygon pane_bb 0 0 12 1 3 .5 1 3 3 3.5 3 3 3.5 3 .5
tdat polygon pane_d 0 0 12 4 3 .5 4 3 3 7 3 3 7 3 .5
brtd0 polygon pane_0 0 0 12 -1 1 .2 1 1 .2 1 1 1.5 -1 1 1.5
metm sphere ball_m 0 0 4 -5 -2 1 1
metm polygon wall_m 0 0 12 -8 -6 0 -8 -6 3 -8 0 3 -8 0 0
pdat sphere ball_d 0 0 4 2 -2 1 1
mdat polygon tile_m 0 0 12 -4 -5 .01 -4 -1 .01 -1 -1 .01 -1 -5 .01
";

/// Rays over the floor, balls and panes from the viewer's side (y < 0)
/// and at the panes and floor from the other side.
fn rays() -> Vec<Ray> {
    let mut out = Vec::new();
    let org = DVec3::new(-1.0, -7.0, 5.0);
    for i in 0..24 {
        for j in 0..20 {
            let target = DVec3::new(-8.0 + i as f64 * 0.6, -6.0 + j as f64 * 0.7, 0.5);
            out.push(Ray::new(org, (target - org).normalize()));
        }
    }
    let back = DVec3::new(1.0, 9.0, 4.0);
    for i in 0..30 {
        for k in 0..8 {
            let target = DVec3::new(-6.8 + i as f64 * 0.47, 3.0, 0.4 + k as f64 * 0.36);
            out.push(Ray::new(back, (target - back).normalize()));
        }
    }
    out
}

/// rtrace's colour for each of `rays` and the name of the surface it
/// hits first, in the scene of directory `dir` (first on `raypath`).
fn rtrace(
    bin: &Path,
    dir: &Path,
    raypath: &str,
    opts: &[&str],
    rays: &[Ray],
) -> Vec<([f64; 3], String)> {
    let rad = dir.join("scene.rad");
    let oct = Command::new(bin.join("oconv")).arg(&rad).output().unwrap();
    let err = String::from_utf8_lossy(&oct.stderr);
    assert!(oct.status.success(), "{err}");
    let oct_file = dir.join("scene.oct");
    std::fs::write(&oct_file, oct.stdout).unwrap();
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
    let input_file = dir.join("rays.txt");
    std::fs::write(&input_file, input).unwrap();
    let out = Command::new(bin.join("rtrace"))
        .args(["-h", "-ovs"])
        .args(opts)
        .arg(&oct_file)
        .env("RAYPATH", raypath)
        .stdin(std::fs::File::open(&input_file).unwrap())
        .output()
        .unwrap();
    let err = String::from_utf8_lossy(&out.stderr);
    assert!(out.status.success() && err.is_empty(), "{err}");
    String::from_utf8(out.stdout)
        .unwrap()
        .lines()
        .map(|l| {
            let w: Vec<&str> = l.split_whitespace().collect();
            let v = |k: usize| w[k].parse::<f64>().unwrap();
            ([v(0), v(1), v(2)], w[3].to_string())
        })
        .collect()
}

#[test]
fn function_materials_match_rtrace() {
    let Some(bin) = radiance_bin() else { return };
    let lib = bin.parent().unwrap().join("lib");
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("brdf.cal"), CAL).unwrap();
    std::fs::write(dir.path().join("ang.dat"), DATA).unwrap();
    std::fs::write(dir.path().join("scene.rad"), SCENE).unwrap();
    let raypath = format!("{}:{}", dir.path().display(), lib.display());
    let rays = rays();
    // With back faces visible, and not (m_brdf2's are then transparent,
    // BRTDfunc's still shaded); and irradiance (-i: all are Lambertian).
    for (bv, irradiance) in [(true, false), (false, false), (true, true)] {
        let mut opts = vec![
            "-ab", "0", "-av", ".05", ".04", ".03", "-lr", "7", "-lw", "1e-3",
        ];
        opts.push(if bv { "-bv+" } else { "-bv-" });
        opts.push(if irradiance { "-i+" } else { "-i-" });
        let want = rtrace(&bin, dir.path(), &raypath, &opts, &rays);
        assert_eq!(want.len(), rays.len());
        let loaded = parse_str(SCENE, "scene.rad", &LoadOptions::default()).unwrap();
        let ropts = RenderOptions {
            av: DVec3::new(0.05, 0.04, 0.03),
            bv,
            irradiance,
            ..RenderOptions::default()
        };
        let r = Renderer::with_raypath(loaded.scene, ropts, RayPath::parse(&raypath)).unwrap();
        compare(&r, &rays, &want, &opts);
    }
}

/// Asserts radfarm's colours agree with rtrace's `want` to 1e-4, that
/// every surface is seen by 15 rays or more and most see the sun's light.
fn compare(r: &Renderer, rays: &[Ray], want: &[([f64; 3], String)], opts: &[&str]) {
    let (mut bad, mut lit) = (Vec::new(), 0);
    let mut hits = std::collections::BTreeMap::<&str, usize>::new();
    for (i, (ray, (w, name))) in rays.iter().zip(want).enumerate() {
        *hits.entry(name.as_str()).or_default() += 1;
        let c = r.trace_primary(ray, f64::INFINITY, RandomKey::pixel(0, i as u32, 0, 0));
        let got = [c.x, c.y, c.z];
        lit += usize::from(w.iter().any(|&v| v > 0.2));
        let off = (0..3).any(|k| (got[k] - w[k]).abs() > 1e-4 * w[k].abs().max(1e-2));
        if off {
            bad.push(format!("ray {i}: radfarm {got:?}, rtrace {w:?}"));
        }
    }
    assert!(
        bad.is_empty(),
        "{}: {} of {} rays differ:\n{}",
        opts.join(" "),
        bad.len(),
        rays.len(),
        bad[..bad.len().min(12)].join("\n")
    );
    // (rtrace names the surface hit first, whether shaded or not.)
    let names = "floor pane_t pane_b pane_bb pane_d pane_0 ball_m wall_m ball_d tile_m";
    for name in names.split(' ') {
        let n = hits.get(name).copied().unwrap_or(0);
        assert!(n >= 15, "{name} is hit by {n} rays");
    }
    assert!(lit > rays.len() / 2, "only {lit} rays saw much light");
}
