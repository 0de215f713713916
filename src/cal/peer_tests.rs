//! The function language against Radiance's own: a `light` sphere whose
//! brightness is a `.cal` expression, traced by Radiance's `rtrace` at 64
//! points, must give the values radfarm's evaluator gives at the points
//! rtrace reports (to Radiance's single-precision colours). Covers the
//! noise functions, `rand`, `hermite`, `select`, recursion and rayinit.cal's
//! helpers as Radiance's renderer sees them. Needs the peer programs.

use super::*;
use std::io::Write as _;
use std::process::{Command, Stdio};

/// Expressions of P whose values are positive (a light's brightness).
const CASES: &[&str] = &[
    "20 + Px + Py*0.01",
    "2 + noise3(floor(Px), floor(Py), floor(Pz))",
    "2 + noise3(floor(Px)+0.5, floor(Py), floor(Pz))",
    "2 + noise3(Px, Py, Pz)",
    "2 + noise3x(Px*1.7, Py, Pz) + 0.1*noise3y(Px, Py*2.3, Pz) + 0.1*noise3z(Px, Py, Pz*3.1)",
    "2 + fnoise3(Px*0.7, Py*0.7, Pz*0.7)",
    "1 + rand(Px*1000 + Py*10 + Pz)",
    "3 + hermite(Px, Py, Pz, Px*Py, frac(Pz))",
    "1 + select(floor(mod(Px, 3)) + 1, 0.25, 0.5, 0.75) + abs(sgn(Py))",
    "1 + sq(Atan2(Py, Px)) + if(Pz, Exp(Pz/10), bound(0, Px, 1))",
    "fact(floor(abs(Px)/3) + 1)",
];

const HELPERS: &str = "fact(n) = if(n - .5, n * fact(n - 1), 1);";

#[test]
fn expressions_agree_with_rtrace() {
    let Some(bin) = crate::testkit::peer::radiance_bin() else {
        return;
    };
    let lib = bin.parent().unwrap().join("lib");
    let dir = tempfile::tempdir().unwrap();
    let mut cal = String::from(HELPERS);
    for (k, e) in CASES.iter().enumerate() {
        cal.push_str(&format!("\nv{k} = {e};"));
    }
    std::fs::write(dir.path().join("val.cal"), &cal).unwrap();
    // 64 rays from outside a sphere of radius 10, at 64 directions.
    let mut rays = String::new();
    for k in 0..64 {
        let z = 1.0 - (k as f64 + 0.5) / 32.0;
        let phi = k as f64 * 2.399_963;
        let r = (1.0 - z * z).sqrt();
        let u = [r * phi.cos(), r * phi.sin(), z];
        rays.push_str(&format!(
            "{} {} {} {} {} {}\n",
            20.0 * u[0],
            20.0 * u[1],
            20.0 * u[2],
            -u[0],
            -u[1],
            -u[2]
        ));
    }
    let mut p = Program::new();
    let rayinit = std::fs::read_to_string(lib.join("rayinit.cal")).unwrap();
    p.load(&rayinit, "rayinit.cal").unwrap();
    p.load(&cal, "val.cal").unwrap();
    for (k, case) in CASES.iter().enumerate() {
        let scene = format!(
            "void brightfunc pat\n2 v{k} val.cal\n0\n0\npat light bright\n0\n0\n3 1 1 1\n\
             bright sphere ball\n0\n0\n4 0 0 0 10\n"
        );
        std::fs::write(dir.path().join("s.rad"), scene).unwrap();
        let oct = Command::new(bin.join("oconv"))
            .arg("s.rad")
            .current_dir(dir.path())
            .output()
            .unwrap();
        assert!(
            oct.status.success(),
            "oconv: {}",
            String::from_utf8_lossy(&oct.stderr)
        );
        std::fs::write(dir.path().join("s.oct"), &oct.stdout).unwrap();
        let mut child = Command::new(bin.join("rtrace"))
            .args(["-h", "-fad", "-ovp", "s.oct"])
            .env("RAYPATH", format!(".:{}", lib.display()))
            .current_dir(dir.path())
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        child
            .stdin
            .take()
            .unwrap()
            .write_all(rays.as_bytes())
            .unwrap();
        let out = child.wait_with_output().unwrap();
        assert!(
            out.status.success(),
            "rtrace: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        let vals: Vec<f64> = out
            .stdout
            .chunks_exact(8)
            .map(|b| f64::from_ne_bytes(b.try_into().unwrap()))
            .collect();
        assert_eq!(
            vals.len(),
            64 * 6,
            "{case}: rtrace gave {} numbers",
            vals.len()
        );
        let c = p.compile(&[(&format!("v{k}"), "test")]).unwrap();
        let mut st = State::new(&c);
        for ray in vals.chunks_exact(6) {
            let mut host = RayValues::new(&[]);
            host.set(RayVar::Px, ray[3])
                .set(RayVar::Py, ray[4])
                .set(RayVar::Pz, ray[5]);
            st.next_ray();
            let ours = c.eval(0, &mut st, &host);
            let theirs = ray[0];
            assert!(
                (ours - theirs).abs() <= 1e-6 * theirs.abs().max(1.0),
                "{case} at ({}, {}, {}): ours {ours}, rtrace {theirs}",
                ray[3],
                ray[4],
                ray[5]
            );
            assert!(
                st.error.is_none() && st.warnings == 0,
                "{case}: {:?}",
                st.error
            );
        }
    }
}
