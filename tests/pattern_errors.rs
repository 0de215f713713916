//! Exact error text for bad pattern input (issue 17): a `.cal` syntax
//! error, an undefined function or variable, a wrong argument count,
//! recursion without end, a file missing on RAYPATH, a data file of the
//! wrong dimension or with too few values, a picture that is not one, and
//! a font that is not one. Each names the primitive (`file:line:col`,
//! type and name) and, for an error inside a file, the file with its line
//! and column.

use radfarm::material::MaterialTable;
use radfarm::scene::{parse_str, LoadOptions, RayPath};

/// The error building the materials and patterns of `scene`, with the
/// files of `lib` in one RAYPATH directory (its path shown as LIB).
fn err(scene: &str, lib: &[(&str, &[u8])]) -> String {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("rayinit.cal"), "sq(x) : x*x;\n").unwrap();
    for (name, bytes) in lib {
        std::fs::write(dir.path().join(name), bytes).unwrap();
    }
    let loaded = parse_str(scene, "room.rad", &LoadOptions::default()).unwrap();
    let rp = RayPath::new(vec![dir.path().to_path_buf()]);
    match MaterialTable::build_with(&loaded.scene, &rp) {
        Ok(_) => panic!("{scene:?} built without error"),
        Err(e) => e
            .to_string()
            .replace(&dir.path().display().to_string(), "LIB"),
    }
}

const SKY: &str = "# a sky\nvoid brightfunc skyfunc 2 skybr sky.cal\n0\n1 3\n";

#[test]
fn function_file_errors_name_the_file_line_and_column() {
    let cases: [(&str, &str); 5] = [
        ("skybr = 1 +\n  * 2;\n", "sky.cal:2:3: syntax error"),
        (
            "skybr = glow(Dz);\n",
            "sky.cal:1:9: undefined function \"glow\"",
        ),
        ("skybr = brt;\n", "sky.cal:1:9: undefined variable \"brt\""),
        (
            "skybr = sq(Dz, 2);\n",
            "sky.cal:1:9: \"sq\" takes 1 argument, called with 2",
        ),
        (
            "f(n) : if(n, f(n + 1), 0);\nskybr = f(1);\n",
            "sky.cal:1:1: recursion deeper than 400 calls (in \"f\")",
        ),
    ];
    for (cal, what) in cases {
        let e = err(SKY, &[("sky.cal", cal.as_bytes())]);
        let want = format!("room.rad:2:1: brightfunc \"skyfunc\": {what}");
        if what.ends_with("syntax error") {
            // The parser's own wording after the position (tested in cal/).
            let at = "room.rad:2:1: brightfunc \"skyfunc\": sky.cal:2:3: ";
            assert!(e.starts_with(at), "{e}");
        } else {
            assert_eq!(e, want);
        }
    }
    assert_eq!(
        err(SKY, &[("sky.cal", b"skybr = arg(2);\n")]),
        "room.rad:2:1: brightfunc \"skyfunc\": sky.cal: arg(2): the primitive has 1 real arguments"
    );
}

#[test]
fn missing_files_name_the_kind_and_the_path() {
    assert_eq!(
        err(SKY, &[]),
        "room.rad:2:1: brightfunc \"skyfunc\": cannot find function file \"sky.cal\" (RAYPATH LIB)"
    );
    let data = "void brightdata d 5 noop lum.dat . Dx Dy\n0\n0\n";
    assert_eq!(
        err(data, &[]),
        "room.rad:1:1: brightdata \"d\": cannot find data file \"lum.dat\" (RAYPATH LIB)"
    );
    let pict = "void colorpict p 7 noop noop noop wood.hdr . Px Py\n0\n0\n";
    assert_eq!(
        err(pict, &[]),
        "room.rad:1:1: colorpict \"p\": cannot find picture file \"wood.hdr\" (RAYPATH LIB)"
    );
}

#[test]
fn data_pictures_and_fonts_that_are_wrong() {
    let colordata = "void colordata c 8 noop noop noop r.dat g.dat b.dat . Px\n0\n0\n";
    let one = b"1\n0 1 3\n.1 .2 .3\n" as &[u8];
    let two = b"2\n0 1 2\n0 1 2\n1 2 3 4\n" as &[u8];
    assert_eq!(
        err(colordata, &[("r.dat", one), ("g.dat", two), ("b.dat", one)]),
        "room.rad:1:1: colordata \"c\": data file \"g.dat\" has 2 dimensions, expected 1"
    );
    let data = "void brightdata d 4 noop lum.dat . Px\n0\n0\n";
    assert_eq!(
        err(data, &[("lum.dat", b"1\n0 1 4\n1 2 3\n")]),
        "room.rad:1:1: brightdata \"d\": lum.dat:4:1: expected 4 values, found 3"
    );
    let pict = "void colorpict p 7 noop noop noop wood.hdr . Px Py\n0\n0\n";
    assert_eq!(
        err(pict, &[("wood.hdr", b"this is no picture\n")]),
        "room.rad:1:1: colorpict \"p\": \"wood.hdr\" is not a picture Radiance can read as \
         data: not a Radiance picture: no #? line at the start"
    );
    let text = "void brighttext t 2 bad.fnt .\n0\n11 0 0 0 1 0 0 0 1 0 1 0\n";
    assert_eq!(
        err(text, &[("bad.fnt", b"65 x\n")]),
        "room.rad:1:1: brighttext \"t\": bad.fnt:1:4: bad # vertices for character (65) \
         in font file: found \"x\", expected 0 to 32000"
    );
}
