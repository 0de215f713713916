//! The stored patterns through the whole shading chain, against rtrace
//! (as pattern_peer_tests.rs does for the function types): brightdata and
//! colordata on data files of our own, colorpict and mixpict on a picture
//! of Radiance's test suite, texdata, mixdata, and the three text types
//! with Radiance's Helvetica font; and an illum whose light distribution
//! (a colordata) must not tint its glass alternate.

use super::Renderer;
use crate::random::RandomKey;
use crate::raytrace::{Ray, RenderOptions};
use crate::scene::{parse_str, LoadOptions, RayPath};
use crate::testkit::peer::radiance_bin;
use glam::DVec3;
use std::fmt::Write as _;
use std::path::Path;
use std::process::Command;

const CAL: &str = "
u = Px/8 + .5; v = Py/8 + .5;
su = Px*.3; sv = Py*.2;
ang = atan2(Py, Px);
half(x) = .5*x; dbl(x) = 2*x;
mixv(r, g, b) = .3*r + .6*g + .1*b;
red(r, g, b) = r; green(r, g, b) = g; blue(r, g, b) = b;
tx(a, b, c) = .1*a; ty(a, b, c) = .1*b; tz(a, b, c) = 0;
";

const D2: &str = "2\n-4 4 3\n-4 4 4\n1 2 3 4\n2 3 4 5\n3 4 5 6\n";
const D1: &str = "1\n-3.14159 3.14159 5\n0 .5 1 .5 0\n";

const SCENE: &str = "
void light sunl 0 0 3 3000 3000 3000
sunl source sun 0 0 4 .3 .4 .8 3
void brightdata bd 7 half d2.dat pat.cal su sv -rz 15
0 0
bd plastic bdm 0 0 5 .6 .6 .6 0 0
void colordata cd 8 dbl half dbl d1.dat d1.dat d1.dat pat.cal ang
0 0
cd plastic cdm 0 0 5 .4 .4 .4 0 0
void colorpict cp 7 red green blue flower.hdr pat.cal u v
0 0
cp plastic cpm 0 0 5 .7 .7 .7 0 0
void texdata td 10 tx ty tz d1.dat d1.dat d1.dat pat.cal ang -s 1.5
0 0
td metal tdm 0 0 5 .8 .8 .8 .9 0
void plastic blue 0 0 5 .1 .1 .6 0 0
void mixdata md 7 cpm blue half d2.dat pat.cal su sv
0 0
void mixpict mp 7 bdm void mixv flower.hdr pat.cal u v
0 0
void brighttext bt 4 helvet.fnt . Radiance farm
0 11 -6 -6 .02 .9 0 0 0 1.2 0 3 .5
bt plastic btm 0 0 5 .5 .5 .5 0 0
void colortext ct 3 helvet.fnt . Hello
0 15 2 -6 .02 .8 .2 0 -.2 .8 0 1 .2 .2 .2 1 .2
ct plastic ctm 0 0 5 .5 .5 .5 0 0
void mixtext mt 5 cdm tdm helvet.fnt . OK
0 10 -6 2 .02 1.5 0 0 0 1.5 0 -.1
bdm polygon f1 0 0 12 -8 -8 0 0 -8 0 0 0 0 -8 0 0
cdm polygon f2 0 0 12 0 -8 0 8 -8 0 8 0 0 0 0 0
md polygon f3 0 0 12 -8 0 0 0 0 0 0 8 0 -8 8 0
mp polygon f4 0 0 12 0 0 0 8 0 0 8 8 0 0 8 0
btm polygon t1 0 0 12 -7 -7 .02 -1 -7 .02 -1 -4 .02 -7 -4 .02
ctm polygon t2 0 0 12 1 -7 .02 7 -7 .02 7 -4 .02 1 -4 .02
mt polygon t3 0 0 12 -7 1 .02 -1 1 .02 -1 5 .02 -7 5 .02
tdm sphere ball 0 0 4 3 4 1 1
void glass pane 0 0 3 .9 .9 .9
void colordata idist 8 half half half d1.dat d1.dat d1.dat pat.cal ang
0 0
idist illum win 1 pane 0 3 5 5 5
win polygon wpane 0 0 12 -3 -3 4 3 -3 4 3 3 4 -3 3 4
";

#[test]
fn data_picture_and_text_patterns_match_rtrace() {
    let Some(bin) = radiance_bin() else { return };
    let suite = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/radiance-tests");
    let lib = bin.parent().unwrap().join("lib");
    let dir = tempfile::tempdir().unwrap();
    for (name, text) in [
        ("pat.cal", CAL),
        ("d2.dat", D2),
        ("d1.dat", D1),
        ("scene.rad", SCENE),
    ] {
        std::fs::write(dir.path().join(name), text).unwrap();
    }
    let raypath = format!(
        "{}:{}:{}",
        dir.path().display(),
        suite.display(),
        lib.display()
    );
    let oct = Command::new(bin.join("oconv"))
        .arg(dir.path().join("scene.rad"))
        .env("RAYPATH", &raypath)
        .output()
        .unwrap();
    assert!(
        oct.status.success(),
        "{}",
        String::from_utf8_lossy(&oct.stderr)
    );
    let oct_file = dir.path().join("scene.oct");
    std::fs::write(&oct_file, oct.stdout).unwrap();
    let org = DVec3::new(0.5, -0.3, 14.0);
    let rays: Vec<Ray> = (0..30)
        .flat_map(|i| (0..30).map(move |j| (i, j)))
        .map(|(i, j)| {
            let t = DVec3::new(-7.8 + i as f64 * 0.53, -7.8 + j as f64 * 0.53, 0.0);
            Ray::new(org, (t - org).normalize())
        })
        .collect();
    let mut input = String::new();
    for r in &rays {
        let (o, d) = (r.org, r.dir);
        writeln!(
            input,
            "{:?} {:?} {:?} {:?} {:?} {:?}",
            o.x, o.y, o.z, d.x, d.y, d.z
        )
        .unwrap();
    }
    let input_file = dir.path().join("rays.txt");
    std::fs::write(&input_file, input).unwrap();
    let out = Command::new(bin.join("rtrace"))
        .args(["-h", "-ab", "0", "-av", "0", "0", "0", "-ov"])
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
    let r = Renderer::with_raypath(loaded.scene, RenderOptions::default(), rp).unwrap();
    let mut bad = Vec::new();
    let distinct: std::collections::BTreeSet<u64> =
        want.iter().map(|w| (w[0] * 1e6) as u64).collect();
    assert!(
        distinct.len() > 300,
        "only {} distinct values",
        distinct.len()
    );
    for (i, (ray, w)) in rays.iter().zip(&want).enumerate() {
        let c = r.trace_primary(ray, f64::INFINITY, RandomKey::pixel(0, i as u32, 0, 0));
        let got = [c.x, c.y, c.z];
        if (0..3).any(|k| (got[k] - w[k]).abs() > 1e-4 * w[k].abs().max(1e-2)) {
            bad.push(format!("ray {i}: radfarm {got:?}, rtrace {w:?}"));
        }
    }
    let shown = bad.len().min(12);
    assert!(
        bad.is_empty(),
        "{} of {} rays differ:\n{}",
        bad.len(),
        rays.len(),
        bad[..shown].join("\n")
    );
}
