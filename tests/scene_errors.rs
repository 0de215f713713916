//! Exact error text for each kind of bad scene input: every message says
//! `file:line:col`, the primitive's type and name, and what is wrong.

use radfarm::scene::{load_files, parse_str, LoadOptions};

const MATS: &str = "void plastic red 0 0 5 .5 .1 .1 0 0\n";

fn err_in(file: &str, text: &str) -> String {
    match parse_str(text, file, &LoadOptions::default()) {
        Ok(_) => panic!("{text:?} loaded without error"),
        Err(e) => e.to_string(),
    }
}

fn err(text: &str) -> String {
    err_in("t.rad", &format!("{MATS}{text}"))
}

#[test]
fn undefined_modifier() {
    let mut text = "# room\n".repeat(41);
    text.push_str("wallpaint polygon floor 0 0 9 0 0 0 1 0 0 0 1 0\n");
    assert_eq!(
        err_in("room.rad", &text),
        "room.rad:42:1: undefined modifier \"wallpaint\" for polygon \"floor\""
    );
}

#[test]
fn unknown_and_unsupported_types() {
    assert_eq!(
        err("red sphear ball 0 0 4 0 0 0 1\n"),
        "t.rad:2:5: unknown type \"sphear\" for \"ball\""
    );
    assert_eq!(err("red sphear"), "t.rad:2:5: unknown type \"sphear\"");
    assert_eq!(
        err("\n  red prism1 wood 4 dx dy dz w.cal 0 0\n"),
        "t.rad:3:3: unsupported type \"prism1\" for \"wood\" \
         (--skip-unsupported leaves such primitives out)"
    );
    assert_eq!(
        err("void instance chair 1 chair.oct 0 0\n"),
        "t.rad:2:1: unsupported type \"instance\" for \"chair\" \
         (--skip-unsupported leaves such primitives out)"
    );
}

#[test]
fn wrong_argument_counts() {
    assert_eq!(
        err("red sphere ball 0 0 3 0 0 1\n"),
        "t.rad:2:1: wrong number of reals for sphere \"ball\": found 3, expected 4"
    );
    assert_eq!(
        err("red polygon p 0 0 10 0 0 0 1 0 0 0 1 0 7\n"),
        "t.rad:2:1: wrong number of reals for polygon \"p\": found 10, expected a multiple of 3"
    );
    assert_eq!(
        err("void glass g 0 0 5 1 1 1 1.5 0\n"),
        "t.rad:2:1: wrong number of reals for glass \"g\": found 5, expected 3 or 4"
    );
    assert_eq!(
        err("red ring r 1 x 0 8 0 0 0 0 0 1 0 1\n"),
        "t.rad:2:1: wrong number of strings for ring \"r\": found 1, expected 0"
    );
    assert_eq!(
        err("red ring r 0 1 5 8 0 0 0 0 0 1 0 1\n"),
        "t.rad:2:1: wrong number of integers for ring \"r\": found 1, expected 0"
    );
    assert_eq!(
        err("red ring r 0 0 -8 0\n"),
        "t.rad:2:16: bad real count \"-8\" for ring \"r\""
    );
    // Materials' counts are read by the same layout table, at load time.
    assert_eq!(
        err("void antimatter hole 0 0 0\n"),
        "t.rad:2:1: wrong number of strings for antimatter \"hole\": found 0, expected at least 1"
    );
    assert_eq!(
        err("void plastic p 0 0 4 1 1 1 0\n"),
        "t.rad:2:1: wrong number of reals for plastic \"p\": found 4, expected 5"
    );
}

#[test]
fn not_a_number_points_at_the_word() {
    assert_eq!(
        err("red sphere ball 0 0 4 0 zero 0 1\n"),
        "t.rad:2:25: expected a real number but found \"zero\" in sphere \"ball\""
    );
    assert_eq!(
        err("void texfunc t 0 2 1 two 0\n"),
        "t.rad:2:22: expected an integer but found \"two\" in texfunc \"t\""
    );
}

#[test]
fn non_finite_numbers() {
    for word in ["inf", "nan", "1e999", "-Infinity"] {
        assert_eq!(
            err(&format!("red sphere ball 0 0 4 0 0 0 {word}\n")),
            format!("t.rad:2:29: non-finite number \"{word}\" in sphere \"ball\"")
        );
    }
}

#[test]
fn unexpected_end_of_file() {
    assert_eq!(
        err("red sphere ball 0 0 4 0 0"),
        "t.rad:2:26: unexpected end of file: expected a real number in sphere \"ball\""
    );
    assert_eq!(
        err("red sphere"),
        "t.rad:2:11: unexpected end of file: expected an identifier for sphere"
    );
    assert_eq!(
        err("red sphere ball 0 0"),
        "t.rad:2:20: unexpected end of file: expected a real count in sphere \"ball\""
    );
    // A huge declared count is no giant allocation, just the end of the file.
    assert_eq!(
        err("void texfunc t 1000000000 a b c\n"),
        "t.rad:3:1: unexpected end of file: expected a string in texfunc \"t\""
    );
}

#[test]
fn degenerate_geometry() {
    let cases = [
        (
            "red polygon p 0 0 6 0 0 0 1 0 0",
            "degenerate polygon \"p\": 2 vertices, at least 3 needed",
        ),
        (
            "red polygon p 0 0 9 0 0 0 1 1 1 2 2 2",
            "degenerate polygon \"p\": zero area",
        ),
        (
            "red sphere s 0 0 4 0 0 0 0",
            "degenerate sphere \"s\": zero radius",
        ),
        (
            "red bubble s 0 0 4 0 0 0 -1",
            "degenerate bubble \"s\": negative radius -1",
        ),
        (
            "red cone c 0 0 8 0 0 0 0 0 1 0 0",
            "degenerate cone \"c\": both radii are zero",
        ),
        (
            "red cylinder c 0 0 7 1 1 1 1 1 1 1",
            "degenerate cylinder \"c\": both ends of the axis are the same point",
        ),
        (
            "red ring r 0 0 8 0 0 0 0 0 1 1 1",
            "degenerate ring \"r\": inner and outer radius are equal",
        ),
        (
            "red ring r 0 0 8 0 0 0 0 0 0 0 1",
            "degenerate ring \"r\": zero normal vector",
        ),
        (
            "red source sun 0 0 4 0 0 0 0.5",
            "degenerate source \"sun\": zero direction vector",
        ),
        // One text per mistake, whichever surface makes it.
        (
            "red cone c 0 0 8 0 0 0 0 0 1 -2 1",
            "degenerate cone \"c\": negative radius -2",
        ),
        (
            "red ring r 0 0 8 0 0 0 0 0 1 1 -0.5",
            "degenerate ring \"r\": negative radius -0.5",
        ),
        (
            "red tube t 0 0 7 0 0 0 0 0 1 0",
            "degenerate tube \"t\": zero radius",
        ),
        (
            "red cup c 0 0 8 1e6 0 0 1e6 0 1e-8 1 1",
            "degenerate cup \"c\": both ends of the axis are the same point",
        ),
        (
            "red ring r 0 0 8 0 0 0 1e-200 0 0 0 1",
            "degenerate ring \"r\": zero normal vector",
        ),
        (
            "red source sun 0 0 4 0 0 1 -0.5",
            "degenerate source \"sun\": negative angle -0.5",
        ),
        (
            "red source sun 0 0 4 0 0 1 0",
            "degenerate source \"sun\": zero angle",
        ),
    ];
    for (text, message) in cases {
        assert_eq!(err(&format!("\n{text}\n")), format!("t.rad:3:1: {message}"));
    }
    // A thin sliver and a polygon far from the origin are fine.
    let ok = format!(
        "{MATS}red polygon sliver 0 0 9 0 0 0 1 0 0 0 1e-6 0\n\
         red polygon far 0 0 9 1e6 1e6 0 1000001 1e6 0 1e6 1000001 0\n"
    );
    assert!(parse_str(&ok, "t.rad", &LoadOptions::default()).is_ok());
}

#[test]
fn missing_files() {
    let e = load_files(&["no/such/scene.rad"], &LoadOptions::default()).unwrap_err();
    assert_eq!(
        e.to_string(),
        "no/such/scene.rad:1:1: cannot open scene file \"no/such/scene.rad\": no such file"
    );
    let dir = tempfile::tempdir().unwrap();
    let main = dir.path().join("main.rad");
    std::fs::write(&main, format!("{MATS}\n  !xform -t 1 0 0 chair.rad\n")).unwrap();
    let e = load_files(&[&main], &LoadOptions::default()).unwrap_err();
    assert_eq!(
        e.to_string(),
        format!(
            "{}:3:3: xform: cannot find scene file \"chair.rad\" (RAYPATH .)",
            main.display(),
        )
    );
}

#[test]
fn missing_and_failing_programs() {
    assert_eq!(
        err("!radfarm-no-such-program 3 21 12\n"),
        "t.rad:2:1: program \"radfarm-no-such-program\" not found for inline command \
         \"!radfarm-no-such-program 3 21 12\""
    );
    assert_eq!(
        err("!echo first >&2; echo second >&2; exit 3\n"),
        "t.rad:2:1: inline command \"!echo first >&2; echo second >&2; exit 3\" \
         failed with exit status 3: first"
    );
}

#[test]
fn errors_inside_command_output_name_the_command() {
    assert_eq!(
        err("!echo red sphere ball 0 0 4 0 0 0 x\n"),
        "!echo red sphere ball 0 0 4 0 0 0 x:1:29: expected a real number but found \"x\" in sphere \"ball\""
    );
}

#[test]
fn a_file_that_xforms_itself() {
    let dir = tempfile::tempdir().unwrap();
    let main = dir.path().join("self.rad");
    std::fs::write(&main, format!("{MATS}!xform -t 1 0 0 self.rad\n")).unwrap();
    let e = load_files(&[&main], &LoadOptions::default()).unwrap_err();
    assert_eq!(
        e.to_string(),
        format!(
            "{}:2:1: inline commands nested more than 32 deep (does a file include itself?)",
            dir.path().join("self.rad").display()
        )
    );
}
