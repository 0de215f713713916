//! Comparison with Radiance's own `rtrace`: a random scene of every surface
//! type (non-planar and self-crossing polygons included) and random rays;
//! the first surface hit and its distance must be Radiance's. Needs the
//! peer tools from `../shared`; without them the test says it is skipped.

use super::Geometry;
use crate::object::testutil::prim;
use crate::raytrace::Ray;
use crate::scene::SceneDescription;
use glam::DVec3;
use rand::{Rng, SeedableRng};
use rand_pcg::Pcg64;
use std::fmt::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};

use crate::testkit::peer::radiance_bin;

fn uniform(rng: &mut Pcg64, lo: f64, hi: f64) -> f64 {
    rng.random_range(lo..hi)
}

fn unit(rng: &mut Pcg64) -> DVec3 {
    loop {
        let v = DVec3::new(rng.random(), rng.random(), rng.random()) * 2.0 - 1.0;
        if v.length_squared() > 1e-3 && v.length_squared() <= 1.0 {
            return v.normalize();
        }
    }
}

/// Random primitives: (type, name, real arguments).
fn random_primitives(rng: &mut Pcg64) -> Vec<(&'static str, String, Vec<f64>)> {
    let mut prims = Vec::new();
    for i in 0..60 {
        let c = DVec3::new(
            uniform(rng, -10.0, 10.0),
            uniform(rng, -10.0, 10.0),
            uniform(rng, -10.0, 10.0),
        );
        let (u, w) = unit(rng).any_orthonormal_pair();
        let mut args = Vec::new();
        for _ in 0..rng.random_range(3..10) {
            let bump = if rng.random_range(0..3) == 0 {
                unit(rng) * 0.05
            } else {
                DVec3::ZERO
            };
            let p = c + u * uniform(rng, -2.0, 2.0) + w * uniform(rng, -2.0, 2.0) + bump;
            args.extend(p.to_array());
        }
        prims.push(("polygon", format!("p{i}"), args));
    }
    for i in 0..60 {
        let a = DVec3::new(
            uniform(rng, -10.0, 10.0),
            uniform(rng, -10.0, 10.0),
            uniform(rng, -10.0, 10.0),
        );
        let b = a + unit(rng) * uniform(rng, 0.5, 3.0);
        let kind = [
            "sphere", "bubble", "cone", "cup", "cylinder", "tube", "ring",
        ][i % 7];
        let mut args = a.to_array().to_vec();
        match kind {
            "sphere" | "bubble" => args.push(uniform(rng, 0.3, 2.0)),
            "ring" => args.extend(
                unit(rng)
                    .to_array()
                    .into_iter()
                    .chain([uniform(rng, 0.0, 0.5), uniform(rng, 0.6, 2.0)]),
            ),
            "cone" | "cup" => args.extend(
                b.to_array()
                    .into_iter()
                    .chain([uniform(rng, 0.0, 2.0), uniform(rng, 0.1, 2.0)]),
            ),
            _ => args.extend(b.to_array().into_iter().chain([uniform(rng, 0.2, 2.0)])),
        }
        prims.push((kind, format!("o{i}"), args));
    }
    prims
}

/// Runs `program args` with stdin from the file `input` (if any) and
/// returns its stdout.
fn run(program: PathBuf, args: &[&str], input: Option<&Path>) -> Vec<u8> {
    let stdin = match input {
        Some(path) => Stdio::from(std::fs::File::open(path).unwrap()),
        None => Stdio::null(),
    };
    let lib = program.parent().unwrap().with_file_name("lib");
    let out = Command::new(&program)
        .args(args)
        .env("RAYPATH", format!(".:{}", lib.display()))
        .stdin(stdin)
        .output()
        .unwrap_or_else(|e| panic!("{}: {e}", program.display()));
    let stderr = String::from_utf8_lossy(&out.stderr);
    assert!(
        out.status.success(),
        "{} failed: {stderr}",
        program.display()
    );
    out.stdout
}

#[test]
fn first_hits_match_rtrace() {
    let Some(bin) = radiance_bin() else { return };
    let mut rng = Pcg64::seed_from_u64(2);
    let prims = random_primitives(&mut rng);
    let mut rad = String::from("void plastic m 0 0 5 .5 .5 .5 0 0\n");
    for (t, name, args) in &prims {
        let nums: Vec<String> = args.iter().map(|x| format!("{x:?}")).collect();
        writeln!(rad, "m {t} {name} 0 0 {} {}", args.len(), nums.join(" ")).unwrap();
    }
    let scene = SceneDescription {
        primitives: prims
            .iter()
            .map(|(t, name, args)| prim(t, name, args))
            .collect(),
    };
    let g = Geometry::build(&scene).unwrap();
    let dir = tempfile::tempdir().unwrap();
    let rad_file = dir.path().join("scene.rad");
    std::fs::write(&rad_file, rad).unwrap();
    let octree = run(bin.join("oconv"), &[rad_file.to_str().unwrap()], None);
    let oct_file = dir.path().join("scene.oct");
    std::fs::write(&oct_file, octree).unwrap();
    let rays: Vec<Ray> = (0..10000)
        .map(|_| {
            let org = DVec3::new(
                uniform(&mut rng, -14.0, 14.0),
                uniform(&mut rng, -14.0, 14.0),
                uniform(&mut rng, -14.0, 14.0),
            );
            Ray::new(org, unit(&mut rng))
        })
        .collect();
    let input: String = rays
        .iter()
        .map(|r| {
            format!(
                "{:?} {:?} {:?} {:?} {:?} {:?}\n",
                r.org.x, r.org.y, r.org.z, r.dir.x, r.dir.y, r.dir.z
            )
        })
        .collect();
    let ray_file = dir.path().join("rays.txt");
    std::fs::write(&ray_file, input).unwrap();
    let rtrace = ["-h", "-w", "-oLs", oct_file.to_str().unwrap()];
    let out = String::from_utf8(run(bin.join("rtrace"), &rtrace, Some(&ray_file))).unwrap();
    let (mut tests, mut hits) = (0, 0);
    for (ray, line) in rays.iter().zip(out.lines()) {
        let mut f = line.split_whitespace();
        let t: f64 = f.next().unwrap().parse().unwrap();
        let name = f.next().unwrap();
        match g.intersect(ray, None, f64::INFINITY, &mut tests) {
            None => assert_eq!(name, "*", "{ray:?}"),
            Some(h) => {
                hits += 1;
                assert_eq!(
                    scene.primitives[g.surfaces[h.surface as usize].prim].name, name,
                    "{ray:?}"
                );
                assert!((h.t - t).abs() <= 1e-6 * t, "{ray:?}: {} vs {t}", h.t);
            }
        }
    }
    assert_eq!(out.lines().count(), rays.len());
    assert!(hits > 1500, "{hits} hits");
}
