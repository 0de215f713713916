//! The function materials' set-up errors, exactly: counts, missing
//! files, a data file of the wrong dimension, functions that do not fit
//! their calls; and which string arguments are what.

use super::brdf_tests::{lib, table};
use super::*;

const CAL: &str = "k(lx, ly, lz, om) = .25; k3(lx, ly, lz) = lz; k5(a, b, c, d, e) = a; v = 1;";
const ANG: (&str, &str) = ("ang.dat", "2\n0 180 3\n0 360 3\n1 2 3 4 5 6 7 8 9\n");

/// The error of reading `text`, the library directory written `LIB`.
fn err(text: &str) -> String {
    let (d, rp) = lib(&[("f.cal", CAL), ANG]);
    let e = table(text, &rp).map(|_| ()).unwrap_err();
    e.replace(&d.path().display().to_string(), "LIB")
}

#[test]
fn setup_errors_exact_text() {
    for (text, want) in [
        (
            "void plasfunc m 2 k f.cal 0 3 1 1 1",
            "wrong number of reals for plasfunc \"m\": found 3, expected at least 4",
        ),
        (
            "void transdata m 4 k ang.dat f.cal x 0 4 1 1 1 0",
            "wrong number of reals for transdata \"m\": found 4, expected at least 6",
        ),
        (
            "void metdata m 3 k ang.dat f.cal 0 4 1 1 1 0",
            "wrong number of strings for metdata \"m\": found 3, expected at least 4",
        ),
        (
            "void BRTDfunc m 9 0 0 0 0 0 0 0 0 0 0 9 0 0 0 0 0 0 0 0 0",
            "wrong number of strings for BRTDfunc \"m\": found 9, expected at least 10",
        ),
        (
            "void metfunc m 2 k f.cal 1 7 4 1 1 1 0",
            "wrong number of integers for metfunc \"m\": found 1, expected 0",
        ),
        (
            "void plasfunc m 2 k none.cal 0 4 1 1 1 0",
            "plasfunc \"m\": cannot find function file \"none.cal\" (RAYPATH LIB)",
        ),
        (
            "void plasdata m 4 k none.dat f.cal x 0 4 1 1 1 0",
            "plasdata \"m\": cannot find data file \"none.dat\" (RAYPATH LIB)",
        ),
        (
            "void plasdata m 4 k ang.dat f.cal k 0 4 1 1 1 0",
            "plasdata \"m\": data file \"ang.dat\" has 2 dimensions, expected 1",
        ),
        (
            "void metdata m 8 k ang.dat f.cal k k k -s 2 0 4 1 1 1 0",
            "metdata \"m\": data file \"ang.dat\" has 2 dimensions, expected 3",
        ),
        (
            "void plasfunc m 2 k5 f.cal 0 4 1 1 1 0",
            "plasfunc \"m\": string argument \"k5\":1:30: \"k5\" takes 5 arguments, called with 4",
        ),
        (
            "void plasfunc m 2 v f.cal 0 4 1 1 1 0",
            "plasfunc \"m\": string argument \"v\":1:30: \"v\" is a variable, called as a function",
        ),
        (
            "void plasfunc m 2 nosuch f.cal 0 4 1 1 1 0",
            "plasfunc \"m\": string argument \"nosuch\":1:30: undefined function \"nosuch\"",
        ),
        (
            "void BRTDfunc m 10 0 0 0 0 0 0 k nosuch 0 f.cal 0 9 0 0 0 0 0 0 0 0 0",
            "BRTDfunc \"m\": string argument \"nosuch\":1:30: undefined function \"nosuch\"",
        ),
        (
            "void BRTDfunc m 10 0 0 0 0 0 Q 0 0 0 f.cal 0 9 0 0 0 0 0 0 0 0 0",
            "BRTDfunc \"m\": string argument 6:1:1: undefined variable \"Q\"",
        ),
        (
            "void plasfunc m 4 k f.cal -s x 0 4 1 1 1 0",
            "plasfunc \"m\": bad transform \"-s x\"",
        ),
    ] {
        assert_eq!(err(text), format!("test.rad:1:1: {want}"), "{text}");
    }
}

#[test]
fn string_arguments_are_read_as_radiance_reads_them() {
    let text = "void metfunc a 2 k3 f.cal\n0\n4 .5 .6 .7 .1\n\
                void BRTDfunc b 12 0 0 0 0 0 0 k k 0 f.cal -s 2\n0\n9 1 2 3 4 5 6 7 8 9\n\
                void BRTDfunc c 10 0 0 0 0 0 0 0 k3 k f.cal\n0\n9 0 0 0 0 0 0 0 0 0\n\
                void transdata d 7 k ang.dat f.cal k3 k -rz 30\n0\n6 1 1 1 .1 .5 .4\n";
    let (_d, rp) = lib(&[("f.cal", CAL), ANG]);
    let (_, t) = table(text, &rp).unwrap();
    let arities = |f: &crate::pattern::FuncMod| f.calls.iter().map(|c| c.1).collect::<Vec<_>>();
    // A function of fewer parameters takes the first of the arguments:
    // the loader's wrapper takes all four and hands `k3` the first three.
    let Some(Material::BrdfFunc(a)) = t.get(0) else {
        panic!()
    };
    assert_eq!((a.kind, a.spec, a.trans), (BrdfKind::Metal, 0.1, 0.0));
    assert_eq!(arities(&a.funcs.f), [4]);
    // BRTDfunc calls each named function once, "0" not at all, and
    // lights sources by them unless the first begins with 0.
    let Some(Material::BrtdFunc(b)) = t.get(1) else {
        panic!()
    };
    assert_eq!(b.brtd, [Some(0), Some(0), None]);
    assert!(b.directional);
    assert_eq!(arities(&b.refl.f), [4]);
    assert_eq!((b.refl.f.bxp.sca, b.trns.f.bxp.sca), (0.5, 0.5));
    let cols = (b.front, b.back, b.tdiff);
    let want = (
        Color::new(1.0, 2.0, 3.0),
        Color::new(4.0, 5.0, 6.0),
        Color::new(7.0, 8.0, 9.0),
    );
    assert_eq!(cols, want);
    let Some(Material::BrtdFunc(c)) = t.get(2) else {
        panic!()
    };
    assert_eq!(c.brtd, [None, Some(0), Some(1)]);
    assert!(!c.directional);
    assert_eq!(arities(&c.refl.f), [4, 4]);
    // The data function of 4 parameters gets the value and the source's
    // x, y, z; one coordinate function per dimension, up to the transform.
    let Some(Material::BrdfFunc(d)) = t.get(3) else {
        panic!()
    };
    assert_eq!((d.kind, d.trans, d.tspec), (BrdfKind::Trans, 0.5, 0.4));
    assert_eq!(d.funcs.data.as_ref().map(|x| x.nd()), Some(2));
    assert_eq!(arities(&d.funcs.f), [5, 4, 4]);
    assert!(
        (d.funcs.f.bxp.m[0][1] + 0.5).abs() < 1e-12,
        "{:?}",
        d.funcs.f.bxp
    );
}
