//! The in-process `xform` and `genbox` against Radiance's own programs:
//! the same command gives the same primitives (names, types, modifiers,
//! coordinates to the 12 digits Radiance prints), and xform finds a file
//! named relative to a RAYPATH directory as Radiance's does. Needs
//! ../shared (the radiance-peer installer); without it the test says so
//! and returns.

mod common;
use common::radiance_bin;

use radfarm::scene::{parse_str, LoadOptions, RayPath, SceneDescription};
use std::path::Path;

const MATS: &str = "void plastic m 0 0 5 .5 .5 .5 0 0\nvoid plastic n 0 0 5 .2 .2 .2 0 0\n";

const SHAPES: &str = "m polygon quad 0 0 12 0 0 0 1 0 0 1 2 0 0 1 0.5\n\
    m sphere ball 0 0 4 1 2 3 0.5\n\
    m bubble inside 0 0 4 -1 0 0 2\n\
    m cone cn 0 0 8 0 0 0 0 1 1 0.5 0.25\n\
    m cup cp 0 0 8 1 1 1 2 2 2 0 0.5\n\
    m cylinder cy 0 0 7 0 0 0 3 0 1 0.3\n\
    m tube tb 0 0 7 0 0 1 0 0 2 0.3\n\
    m ring disk 0 0 8 1 0 0 0 0.6 0.8 0.1 0.4\n\
    m source sun 0 0 4 0.3 0.4 0.5 0.53\n\
    void spotlight spot 0 0 7 10 10 10 40 0 0 -1\n\
    void glow halo 0 0 4 1 1 1 3\n\
    void dielectric water 0 0 5 .9 .8 .7 1.33 0\n\
    m alias m2 n\n";

fn load(dir: &Path, command: &str) -> SceneDescription {
    let text = format!("{MATS}!{command}\n");
    let main = dir.join("main.rad");
    // The path Radiance's xform sees: this process's RAYPATH.
    let opts = LoadOptions {
        raypath: RayPath::from_env(),
        ..LoadOptions::default()
    };
    match parse_str(&text, main.to_str().unwrap(), &opts) {
        Ok(l) => l.scene,
        Err(e) => panic!("{command}: {e}"),
    }
}

/// Radiance prints coordinates with 12 digits, dielectric colours with 6.
fn close(a: f64, b: f64, ptype: &str) -> bool {
    let tol = if ptype == "dielectric" { 1e-5 } else { 1e-9 };
    (a - b).abs() <= tol * a.abs().max(b.abs()).max(1.0)
}

fn compare(ours: &SceneDescription, theirs: &SceneDescription, command: &str) {
    assert_eq!(ours.primitives.len(), theirs.primitives.len(), "{command}");
    let modname = |s: &SceneDescription, i: usize| {
        s.primitives[i]
            .modifier
            .map(|m| s.primitives[m].name.clone())
    };
    for (i, (a, b)) in ours.primitives.iter().zip(&theirs.primitives).enumerate() {
        assert_eq!(
            (&a.ptype, &a.name),
            (&b.ptype, &b.name),
            "{command}: primitive {i}"
        );
        assert_eq!(
            modname(ours, i),
            modname(theirs, i),
            "{command}: {}",
            a.name
        );
        assert_eq!(&a.sargs, &b.sargs, "{command}: {}", a.name);
        let same = a.rargs.len() == b.rargs.len()
            && a.rargs
                .iter()
                .zip(&b.rargs)
                .all(|(x, y)| close(*x, *y, a.ptype.name()));
        assert!(
            same,
            "{command}: {}: ours {:?} Radiance {:?}",
            a.name, a.rargs, b.rargs
        );
    }
}

#[test]
fn xform_and_genbox_match_radiance() {
    let Some(bin) = radiance_bin() else { return };
    // Radiance's xform runs nested commands through the shell, so the
    // peer's programs must be on PATH (this test is alone in its binary).
    let path = std::env::var("PATH").unwrap_or_default();
    std::env::set_var("PATH", format!("{}:{path}", bin.display()));
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("shapes.rad"), SHAPES).unwrap();
    let sub = dir.path().join("sub");
    std::fs::create_dir(&sub).unwrap();
    std::fs::write(
        sub.join("inner.rad"),
        "!xform -n in -rz 30 -t 1 0 0 ../shapes.rad\n",
    )
    .unwrap();
    // A luminaire in a library directory outside the scene's, found only
    // through RAYPATH (no ".rad" is added to a name, by either xform).
    let lib = tempfile::tempdir().unwrap();
    let lamps = lib.path().join("source/wellmade");
    std::fs::create_dir_all(&lamps).unwrap();
    std::fs::write(lamps.join("lamp"), SHAPES).unwrap();
    std::env::set_var("RAYPATH", format!(".:{}", lib.path().display()));
    let commands = [
        "xform -t 0 0 96 source/wellmade/lamp",
        "xform -n fixture -rz 90 source/wellmade/lamp",
        "genbox m b 1 2 3",
        "genbox m b 1 2 3 -i",
        "genbox m b 2 2 2 -b .25",
        "genbox m b 2 2 2 -b .25 -i",
        "genbox m b 2 2 2 -r .25",
        "xform -t 1 2 3 -rx 30 -ry 45 -rz 60 -s 2 shapes.rad",
        "xform -m n -n a -mx shapes.rad",
        "xform -n p -n q -I -my -s 0.5 shapes.rad",
        "xform -a 3 -t 1 0 0 -a 2 -rz 45 -i 1 -t 0 0 1 shapes.rad",
        "xform -n foo -a 2 -s 1.5 -mz shapes.rad",
        "xform -n out -s 2 sub/inner.rad",
        "genbox n box 1 1 1 -b .1 | xform -rz 30 -t 2 0 0 -a 2 -ry 10",
    ];
    for command in commands {
        let ours = load(dir.path(), command);
        // The full path keeps radfarm from running these in-process.
        let real = command
            .replace("xform ", &format!("{}/xform ", bin.display()))
            .replace("genbox ", &format!("{}/genbox ", bin.display()));
        let theirs = load(dir.path(), &real);
        compare(&ours, &theirs, command);
    }
}
