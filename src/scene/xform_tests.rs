//! xform: each option with coordinates computed by hand.

use super::super::{parse_str, LoadOptions, SceneDescription};
use super::*;
use crate::scene::{PrimType, RayPath};

fn words(s: &str) -> Vec<String> {
    s.split_whitespace().map(String::from).collect()
}

fn close(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| (x - y).abs() < 1e-12)
}

fn xf(s: &str) -> Xf {
    let args = words(s);
    let (x, used) = parse_xf(&args);
    assert_eq!(used, args.len(), "all of {s:?} is transform");
    x
}

#[test]
fn transforms_in_the_order_given() {
    assert!(close(
        &xf("-t 1 2 3").point([1.0, 1.0, 1.0]),
        &[2.0, 3.0, 4.0]
    ));
    assert!(close(
        &xf("-rz 90").point([1.0, 0.0, 0.0]),
        &[0.0, 1.0, 0.0]
    ));
    assert!(close(
        &xf("-rx 90").point([0.0, 1.0, 0.0]),
        &[0.0, 0.0, 1.0]
    ));
    assert!(close(
        &xf("-ry 90").point([0.0, 0.0, 1.0]),
        &[1.0, 0.0, 0.0]
    ));
    // Translate then rotate differs from rotate then translate.
    assert!(close(
        &xf("-t 1 0 0 -rz 90").point([0.0; 3]),
        &[0.0, 1.0, 0.0]
    ));
    assert!(close(
        &xf("-rz 90 -t 1 0 0").point([0.0; 3]),
        &[1.0, 0.0, 0.0]
    ));
    let s = xf("-s 2 -mx");
    assert!(close(&s.point([1.0, 1.0, 1.0]), &[-2.0, 2.0, 2.0]));
    assert_eq!(s.sca, -2.0);
    assert!(close(
        &xf("-t 1 0 0 -rz 90").vector([1.0, 0.0, 0.0]),
        &[0.0, 1.0, 0.0]
    ));
    // -i N repeats what follows it.
    assert!(close(
        &xf("-t 0 0 1 -i 3 -t 1 0 0").point([0.0; 3]),
        &[3.0, 0.0, 1.0]
    ));
    assert!(close(
        &xf("-i 3 -rz 30").point([1.0, 0.0, 0.0]),
        &[0.0, 1.0, 0.0]
    ));
    assert!(close(&xf("-i 0 -t 1 0 0").point([0.0; 3]), &[0.0; 3]));
}

#[test]
fn transform_stops_at_the_first_other_word() {
    assert_eq!(parse_xf(&words("-t 1 2 a.rad")).1, 0);
    assert_eq!(parse_xf(&words("-s 0 a.rad")).1, 0);
    assert_eq!(parse_xf(&words("-rz 10 a.rad")).1, 2);
}

fn load(text: &str) -> SceneDescription {
    parse_str(text, "t.rad", &LoadOptions::default())
        .unwrap()
        .scene
}

const SCENE: &str = "void plastic m 0 0 5 1 1 1 0 0\nvoid plastic n 0 0 5 1 1 1 0 0\n";

fn with(cmd: &str, body: &str) -> SceneDescription {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("in.rad"), body).unwrap();
    let main = dir.path().join("main.rad");
    let text = format!("{SCENE}!{cmd} in.rad\n");
    parse_str(&text, main.to_str().unwrap(), &LoadOptions::default())
        .unwrap()
        .scene
}

#[test]
fn surfaces_transform() {
    let body = "m sphere s 0 0 4 1 0 0 0.5\n\
        m cone c 0 0 8 0 0 0 0 0 1 1 0.5\n\
        m cylinder y 0 0 7 0 0 0 1 0 0 0.25\n\
        m ring r 0 0 8 1 0 0 0 0 1 0 2\n\
        m source sun 0 0 4 1 0 0 0.5\n\
        void spotlight spot 0 0 7 1 1 1 30 1 0 0\n\
        void glow g 0 0 4 1 1 1 2\n";
    let s = with("xform -s 2 -rz 90 -t 1 1 1", body);
    let r = |i: usize| s.primitives[i].rargs.as_slice();
    assert!(close(r(2), &[1.0, 3.0, 1.0, 1.0]));
    assert!(close(r(3), &[1.0, 1.0, 1.0, 1.0, 1.0, 3.0, 2.0, 1.0]));
    assert!(close(r(4), &[1.0, 1.0, 1.0, 1.0, 3.0, 1.0, 0.5]));
    assert!(close(r(5), &[1.0, 3.0, 1.0, 0.0, 0.0, 2.0, 0.0, 4.0]));
    assert!(close(r(6), &[0.0, 2.0, 0.0, 0.5]));
    assert!(close(r(7), &[1.0, 1.0, 1.0, 30.0, 0.0, 2.0, 0.0]));
    assert!(close(r(8), &[1.0, 1.0, 1.0, 4.0]));
}

#[test]
fn mirror_reverses_polygons() {
    let body = "m polygon p 0 0 9 0 0 0 1 0 0 0 1 0\n";
    let s = with("xform -mz", body);
    // z flips, vertex order reverses: the normal stays +z.
    assert!(close(
        &s.primitives[2].rargs,
        &[0.0, 1.0, 0.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    ));
    let s = with("xform -mx", body);
    assert!(close(
        &s.primitives[2].rargs,
        &[0.0, 1.0, 0.0, -1.0, 0.0, 0.0, 0.0, 0.0, 0.0]
    ));
    let s = with(
        "xform -I",
        "m sphere b 0 0 4 0 0 0 1\nm ring r 0 0 8 0 0 0 0 0 1 0 1\n",
    );
    assert_eq!(s.primitives[2].ptype, PrimType::Bubble);
    assert!(close(&s.primitives[3].rargs[3..6], &[0.0, 0.0, -1.0]));
}

#[test]
fn names_and_material() {
    let body = "void plastic local 0 0 5 1 1 1 0 0\nlocal sphere s 0 0 4 0 0 0 1\nm sphere t 0 0 4 0 0 0 1\n";
    let s = with("xform -m n -n a -n b", body);
    let names: Vec<&str> = s.primitives.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(names, ["m", "n", "local", "a.b.s", "a.b.t"]);
    assert_eq!(s.primitives[3].modifier, Some(1));
    assert_eq!(s.primitives[4].modifier, Some(1));
}

#[test]
fn arrays_name_each_copy() {
    let body = "m sphere s 0 0 4 0 0 0 1\n";
    let s = with("xform -a 3 -t 1 0 0", body);
    let got: Vec<(&str, f64)> = s.primitives[2..]
        .iter()
        .map(|p| (p.name.as_str(), p.rargs[0]))
        .collect();
    assert_eq!(got, [("a0.s", 0.0), ("a1.s", 1.0), ("a2.s", 2.0)]);
    let s = with("xform -n row -a 2 -t 1 0 0 -a 2 -t 0 1 0", body);
    let got: Vec<(&str, f64, f64)> = s.primitives[2..]
        .iter()
        .map(|p| (p.name.as_str(), p.rargs[0], p.rargs[1]))
        .collect();
    assert_eq!(
        got,
        [
            ("row.0.0.s", 0.0, 0.0),
            ("row.0.1.s", 0.0, 1.0),
            ("row.1.0.s", 1.0, 0.0),
            ("row.1.1.s", 1.0, 1.0)
        ]
    );
    // -i 1 after -a keeps what follows out of the repetition.
    let s = with("xform -a 2 -rz 90 -i 1 -t 5 0 0", body);
    assert!(close(&s.primitives[3].rargs, &[5.0, 0.0, 0.0, 1.0]));
}

#[test]
fn nested_xforms_resolve_relative_names_and_compose() {
    let dir = tempfile::tempdir().unwrap();
    let sub = dir.path().join("sub");
    std::fs::create_dir(&sub).unwrap();
    std::fs::write(sub.join("leaf.rad"), "m sphere s 0 0 4 0 0 0 1\n").unwrap();
    std::fs::write(sub.join("mid.rad"), "!xform -n in -t 1 0 0 leaf.rad\n").unwrap();
    let main = dir.path().join("main.rad");
    let text =
        format!("{SCENE}!xform -n out -rz 90 sub/mid.rad\n!genbox m b 1 1 1 | xform -e -t 0 0 5\n");
    let s = parse_str(&text, main.to_str().unwrap(), &LoadOptions::default())
        .unwrap()
        .scene;
    let p = &s.primitives[2];
    assert_eq!(p.name, "out.in.s");
    assert!(close(&p.rargs, &[0.0, 1.0, 0.0, 1.0]));
    assert!(p.span.file.ends_with("sub/leaf.rad"));
    assert_eq!(s.primitives.len(), 2 + 1 + 6);
    assert!(close(&s.primitives[3].rargs[..3], &[1.0, 0.0, 5.0]));
}

#[test]
fn xform_errors() {
    let e = |cmd: &str| {
        parse_str(
            &format!("{SCENE}!{cmd}\n"),
            "t.rad",
            &LoadOptions::default(),
        )
        .unwrap_err()
        .to_string()
    };
    assert_eq!(
        e("xform -t 1 2 x.rad"),
        "t.rad:3:1: xform: command line error at \"-t\""
    );
    assert_eq!(
        e("xform -a 0 x.rad"),
        "t.rad:3:1: xform: missing count for -a option"
    );
    assert_eq!(e("xform -t 1 2 3"), "t.rad:3:1: xform: no input files");
    assert_eq!(
        e("xform -rz 9 no/such.rad"),
        "t.rad:3:1: xform: cannot find scene file \"no/such.rad\" (RAYPATH .)"
    );
    assert_eq!(
        e("genbox m b 1 1 1 | xform -s 1e200 -s 1e200"),
        "t.rad:3:1: xform: transform makes non-finite numbers for polygon \"b.1540\""
    );
    let s = load(&format!(
        "{SCENE}!genbox m b 1 1 1 | xform -i 1000000000000 -rz 90\n"
    ));
    assert_eq!(s.primitives.len(), 8);
}

#[test]
fn files_are_found_along_the_library_path_as_named() {
    let lib = tempfile::tempdir().unwrap();
    let scene_dir = tempfile::tempdir().unwrap();
    let wellmade = lib.path().join("source/wellmade");
    std::fs::create_dir_all(&wellmade).unwrap();
    std::fs::write(wellmade.join("lamp"), "m sphere bulb 0 0 4 0 0 0 1\n").unwrap();
    std::fs::write(wellmade.join("shade.rad"), "m sphere s 0 0 4 0 0 0 1\n").unwrap();
    std::fs::write(
        scene_dir.path().join("lamp"),
        "m sphere local 0 0 4 0 0 0 1\n",
    )
    .unwrap();
    let main = scene_dir.path().join("main.rad");
    let opts = |path: &str| LoadOptions {
        raypath: RayPath::parse(path),
        ..LoadOptions::default()
    };
    let run = |cmd: &str, path: &str| {
        let text = format!("{SCENE}!{cmd}\n");
        parse_str(&text, main.to_str().unwrap(), &opts(path)).map(|l| l.scene)
    };
    let libpath = format!(".:{}", lib.path().display());
    let s = run("xform -t 0 0 96 source/wellmade/lamp", &libpath).unwrap();
    assert_eq!(s.primitives[2].name, "bulb");
    assert!(close(&s.primitives[2].rargs, &[0.0, 0.0, 96.0, 1.0]));
    assert_eq!(
        *s.primitives[2].span.file,
        *wellmade.join("lamp").to_string_lossy()
    );
    // The path's order decides: "." (the command's directory) first.
    let s = run("xform lamp", &format!("{}:.", wellmade.display())).unwrap();
    assert_eq!(s.primitives[2].name, "bulb");
    let s = run("xform lamp", &format!(".:{}", wellmade.display())).unwrap();
    assert_eq!(s.primitives[2].name, "local");
    // A "./" name is not searched; nor is ".rad" added, as in xform.
    let e = run("xform ./source/wellmade/lamp", &libpath).unwrap_err();
    let at = main.display();
    assert_eq!(
        e.to_string(),
        format!("{at}:3:1: xform: cannot find scene file \"./source/wellmade/lamp\" (RAYPATH {libpath})")
    );
    let e = run("xform source/wellmade/shade", &libpath).unwrap_err();
    assert_eq!(
        e.to_string(),
        format!(
            "{at}:3:1: xform: cannot find scene file \"source/wellmade/shade\" (RAYPATH {libpath})"
        )
    );
    // Without the library directory on the path the luminaire is not found.
    assert!(run("xform source/wellmade/lamp", ".").is_err());
}
