//! The pattern table on hand-made scenes: which arguments are expressions,
//! the transform and the ray variables it gives, each type's effect on a
//! hit, and the exact errors for bad set-ups.

use super::{Applied, Pattern, PatternTable};
use crate::color::Color;
use crate::raytrace::{RayState, ShadeContext};
use crate::scene::{parse_str, LoadOptions, RayPath};
use glam::DVec3;
use std::path::Path;

/// A RAYPATH of one temporary directory holding these files.
fn lib(files: &[(&str, &str)]) -> (tempfile::TempDir, RayPath) {
    let dir = tempfile::tempdir().unwrap();
    for (name, text) in files {
        std::fs::write(dir.path().join(name), text).unwrap();
    }
    let rp = RayPath::new(vec![dir.path().to_path_buf()]);
    (dir, rp)
}

fn table(scene: &str, rp: &RayPath) -> Result<PatternTable, String> {
    let loaded =
        parse_str(scene, "test.rad", &LoadOptions::default()).map_err(|e| e.to_string())?;
    PatternTable::build(&loaded.scene, rp).map_err(|e| e.to_string())
}

/// A hit at `point` with normal +z, seen by a ray going down.
fn hit(point: DVec3) -> ShadeContext {
    ShadeContext {
        point,
        normal: DVec3::Z,
        dir: -DVec3::Z,
        back: false,
        surface: 0,
        flat: true,
        dist: 2.0,
        state: RayState::primary(),
        pcol: Color::ONE,
        pert: DVec3::ZERO,
    }
}

const RAYINIT: (&str, &str) = ("rayinit.cal", "sq(x) : x*x;");

#[test]
fn brightfunc_sees_the_point_through_its_inverse_transform() {
    let cal = ("p.cal", "v = Px + 10*Py + 100*Pz + 1000*S + sq(arg(1));");
    let (_d, rp) = lib(&[RAYINIT, cal]);
    let t = table("void brightfunc b 8 v p.cal -s 2 -t 1 0 0\n0\n1 3\n", &rp).unwrap();
    let p = t.get(0).unwrap();
    let mut ctx = hit(DVec3::new(3.0, 4.0, 6.0));
    assert_eq!(t.apply(p, &mut ctx, None), Applied::Next);
    // World to pattern: undo -t 1 0 0, then -s 2: (1, 2, 3); S = 1/2.
    let want = 1.0 + 20.0 + 300.0 + 500.0 + 9.0;
    assert!((ctx.pcol.x - want).abs() < 1e-9, "{:?}", ctx.pcol);
}

#[test]
fn colorfunc_and_texfunc_and_mixfunc() {
    let cal = (
        "c.cal",
        "r = 1; g = Dz; b = Nz*2; dx = .5; dy = 0; dz = 0; m = if(Px, .25, .75);",
    );
    let (_d, rp) = lib(&[RAYINIT, cal]);
    let scene = "void colorfunc c 4 r g b c.cal\n0\n0\n\
                 void texfunc t 6 dx dy dz c.cal -s 4\n0\n0\n\
                 void plastic p1 0 0 5 1 1 1 0 0\n\
                 void mixfunc m 4 p1 void m c.cal\n0\n0\n";
    let t = table(scene, &rp).unwrap();
    let mut ctx = hit(DVec3::new(1.0, 0.0, 0.0));
    t.apply(t.get(0).unwrap(), &mut ctx, None);
    assert_eq!(ctx.pcol, Color::new(1.0, -1.0, 2.0));
    t.apply(t.get(1).unwrap(), &mut ctx, None);
    // The displacement goes through the forward transform and back out of
    // its scale: (.5 * 4) / 4.
    assert!((ctx.pert - DVec3::new(0.5, 0.0, 0.0)).length() < 1e-12);
    let mix = t.apply(t.get(3).unwrap(), &mut ctx, None);
    assert_eq!(
        mix,
        Applied::Mix {
            fore: Some(2),
            back: None,
            coef: 0.25
        }
    );
    assert!(matches!(t.get(3), Some(Pattern::MixFunc { .. })));
}

#[test]
fn a_failed_evaluation_leaves_the_hit_alone_and_is_counted() {
    let cal = ("z.cal", "v = 1/Px; w = sqrt(-1 - Px*Px);");
    let (_d, rp) = lib(&[RAYINIT, cal]);
    let t = table(
        "void brightfunc a 2 v z.cal\n0\n0\nvoid brightfunc b 2 w z.cal\n0\n0\n",
        &rp,
    )
    .unwrap();
    let before = crate::raytrace::peek_counts().func_errors;
    for i in 0..2 {
        let mut ctx = hit(DVec3::ZERO);
        t.apply(t.get(i).unwrap(), &mut ctx, None);
        assert_eq!(ctx.pcol, Color::ONE);
    }
    assert_eq!(crate::raytrace::peek_counts().func_errors - before, 2);
    let mut ctx = hit(DVec3::new(4.0, 0.0, 0.0));
    t.apply(t.get(0).unwrap(), &mut ctx, None);
    assert_eq!(ctx.pcol, Color::splat(0.25));
}

#[test]
fn shared_code_is_compiled_once() {
    let (_d, rp) = lib(&[RAYINIT, ("s.cal", "v = Px;")]);
    let mut scene = String::new();
    for i in 0..50 {
        scene += &format!("void brightfunc b{i} 6 v s.cal -t {i} 0 0\n0\n0\n");
    }
    let t = table(&scene, &rp).unwrap();
    let codes: Vec<_> = (0..50)
        .map(|i| match t.get(i) {
            Some(Pattern::BrightFunc(f)) => f.code.clone(),
            _ => panic!("not a brightfunc"),
        })
        .collect();
    assert!(codes.iter().all(|c| std::sync::Arc::ptr_eq(c, &codes[0])));
    let mut ctx = hit(DVec3::new(7.0, 0.0, 0.0));
    t.apply(t.get(5).unwrap(), &mut ctx, None);
    assert_eq!(ctx.pcol, Color::splat(2.0));
}

fn err(scene: &str, files: &[(&str, &str)]) -> String {
    let (d, rp) = lib(files);
    let e = table(scene, &rp).unwrap_err();
    e.replace(&d.path().display().to_string(), "LIB")
}

#[test]
fn bad_setups_are_errors_naming_the_primitive_and_the_file() {
    let b = "void brightfunc sky 2 v sky.cal\n0\n0\n";
    assert_eq!(
        err(b, &[RAYINIT]),
        "test.rad:1:1: brightfunc \"sky\": \
         cannot find function file \"sky.cal\" (RAYPATH LIB)"
    );
    assert_eq!(
        err(b, &[]),
        "test.rad:1:1: brightfunc \"sky\": \
         cannot find function file \"rayinit.cal\" (RAYPATH LIB)"
    );
    assert_eq!(
        err(b, &[RAYINIT, ("sky.cal", "v = 1 +;\n")]),
        "test.rad:1:1: brightfunc \"sky\": sky.cal:1:8: syntax error"
            .replace("syntax error", &syntax_message("v = 1 +;")),
    );
    assert_eq!(
        err(b, &[RAYINIT, ("sky.cal", "v = w + 1;\n")]),
        "test.rad:1:1: brightfunc \"sky\": \
         sky.cal:1:5: undefined variable \"w\""
    );
    assert_eq!(
        err(b, &[RAYINIT, ("sky.cal", "v = sq(1, 2);\n")]),
        "test.rad:1:1: brightfunc \"sky\": \
         sky.cal:1:5: \"sq\" takes 1 argument, called with 2"
    );
    assert_eq!(
        err("void brightfunc sky 4 1 . -t 1\n0\n0\n", &[RAYINIT]),
        "test.rad:1:1: brightfunc \"sky\": bad transform \"-t 1\""
    );
    assert_eq!(
        err("void mixfunc m 4 a void c .\n0\n0\n", &[RAYINIT]),
        "test.rad:1:1: mixfunc \"m\": undefined modifier \"a\""
    );
    assert_eq!(
        err("void brightfunc sky 2 nope .\n0\n0\n", &[RAYINIT]),
        "test.rad:1:1: brightfunc \"sky\": \
         string argument 1:1:1: undefined variable \"nope\""
    );
}

/// The parser's own message for a syntax error in `text` (its wording is
/// tested in cal/).
fn syntax_message(text: &str) -> String {
    let e = crate::cal::parse_defs(text, "x").unwrap_err();
    e.kind.to_string()
}

#[test]
fn rayinit_from_the_peer_loads_for_every_pattern() {
    let Some(bin) = crate::testkit::peer::radiance_bin() else {
        return;
    };
    let lib = bin.parent().unwrap().join("lib");
    let rp = RayPath::new(vec![lib.clone()]);
    let t = table(
        "void brightfunc sky 4 skybr skybright.cal -rz 10\n0\n7 1 10.9 23 .65 .03 -.64 .76\n",
        &rp,
    )
    .unwrap();
    let mut ctx = hit(DVec3::ZERO);
    ctx.dir = DVec3::new(0.3, 0.2, 0.9).normalize();
    t.apply(t.get(0).unwrap(), &mut ctx, None);
    assert!(ctx.pcol.x > 0.0 && ctx.pcol.x.is_finite());
    assert!(Path::new(&lib.join("skybright.cal")).exists());
}

#[test]
fn a_data_function_defined_with_fewer_parameters_sees_the_first_values() {
    // texdata passes three values to each function (t_data.c); Radiance's
    // suite defines `tdxf(d) = d` with one (mixtex.mat).
    let cal = (
        "t.cal",
        "tdx(d) = 2*d; tdy(a, b) = a + b; tdz(a, b, c) = c; u = Px;",
    );
    let (_d, rp) = lib(&[
        RAYINIT,
        cal,
        ("a.dat", "1\n0 1 2\n1 2\n"),
        ("b.dat", "1\n0 1 2\n10 20\n"),
        ("c.dat", "1\n0 1 2\n100 200\n"),
    ]);
    let t = table(
        "void texdata tex 8 tdx tdy tdz a.dat b.dat c.dat t.cal u\n0\n0\n",
        &rp,
    )
    .unwrap();
    let mut ctx = hit(DVec3::new(1.0, 0.0, 0.0));
    t.apply(t.get(0).unwrap(), &mut ctx, None);
    // At u = 1: the values are 2, 20, 200.
    assert_eq!(ctx.pert, DVec3::new(4.0, 22.0, 200.0));
}
