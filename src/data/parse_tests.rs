//! Parsing data files: the layout Radiance's `getdata` reads (comments,
//! white space, regular, decreasing and explicit dimensions), each mistake
//! with its exact text and place, Radiance's own data files, and a
//! proptest that mutated data text never panics the parser.

use super::*;
use proptest::prelude::*;

fn err(text: &str) -> String {
    DataArray::parse(text, "t.dat").unwrap_err().to_string()
}

#[test]
fn regular_dimensions_and_values_in_order() {
    let a = DataArray::parse("2\n0 1 2\n5 3 3\n1 2 3 4 5 6\n", "t.dat").unwrap();
    assert_eq!(
        a.dims(),
        &[
            Dim::Regular {
                org: 0.0,
                siz: 1.0,
                ne: 2
            },
            Dim::Regular {
                org: 5.0,
                siz: -2.0,
                ne: 3
            }
        ]
    );
    assert_eq!(a.values(), &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0]);
}

#[test]
fn comments_end_words_and_run_to_the_end_of_line() {
    let text = "# header\n1#dims\n 0\t1 2 # range\r\n\x0b\x0c3#first\n4.5e+0 # last";
    let a = DataArray::parse(text, "t.dat").unwrap();
    assert_eq!(a.values(), &[3.0, 4.5]);
}

#[test]
fn numbers_as_radiance_reads_them() {
    let a = DataArray::parse("+1 -.5 5. 2 1e1 +2.5E-1", "t.dat").unwrap();
    assert_eq!(
        a.dims()[0],
        Dim::Regular {
            org: -0.5,
            siz: 5.5,
            ne: 2
        }
    );
    assert_eq!(a.values(), &[10.0, 0.25]);
    // atof then a float: 0.1 is the float nearest the double 0.1.
    let a = DataArray::parse("1 0 1 2 0.1 0.3", "t.dat").unwrap();
    assert_eq!(a.values(), &[0.1f64 as f32, 0.3f64 as f32]);
}

#[test]
fn equal_ends_mean_explicit_coordinates() {
    let a = DataArray::parse("1 3 3 3 1 2 4 7 8 9", "t.dat").unwrap();
    assert_eq!(
        a.dims()[0],
        Dim::Explicit {
            points: vec![1.0, 2.0, 4.0]
        }
    );
    assert_eq!(a.values(), &[7.0, 8.0, 9.0]);
    let a = DataArray::parse("1 0 0 3 4 2 1 7 8 9", "t.dat").unwrap();
    assert_eq!(a.dims()[0].len(), 3);
}

#[test]
fn bad_numbers_say_what_was_expected() {
    assert_eq!(
        err("2.0 0 1 2"),
        "t.dat:1:1: expected an integer for the number of dimensions, found \"2.0\""
    );
    assert_eq!(
        err("1\n0 x 2"),
        "t.dat:2:3: expected a number for the end of dimension 1, found \"x\""
    );
    assert_eq!(
        err("1 0 1 2 1 ."),
        "t.dat:1:11: expected a number for value 2, found \".\""
    );
    assert_eq!(
        err("1 0 1 2 1 1e"),
        "t.dat:1:11: expected a number for value 2, found \"1e\""
    );
    assert_eq!(
        err("1 0 1 2 1 nan"),
        "t.dat:1:11: expected a number for value 2, found \"nan\""
    );
    assert_eq!(
        err("1 0 0 2 1 q2"),
        "t.dat:1:11: expected a number for coordinate 2 of dimension 1, found \"q2\""
    );
    assert_eq!(
        err("1 0 1 2.5"),
        "t.dat:1:7: expected an integer for the number of points of dimension 1, found \"2.5\""
    );
}

#[test]
fn out_of_range_and_overlong_words() {
    assert_eq!(
        err("1 0 1e39 2"),
        "t.dat:1:5: the end of dimension 1 \"1e39\" is out of range"
    );
    assert_eq!(
        err("1 0 1 3000000000"),
        "t.dat:1:7: the number of points of dimension 1 \"3000000000\" is out of range"
    );
    let long = format!("1 0 1 2 1 {}", "1".repeat(64));
    assert_eq!(
        err(&long),
        "t.dat:1:11: value 2 is a word of 64 characters; Radiance reads at most 63"
    );
    let ok = format!("1 0 1 2 1 {}", "0".repeat(63));
    assert!(DataArray::parse(&ok, "t.dat").is_ok());
}

#[test]
fn dimension_counts() {
    assert_eq!(err("6"), "t.dat:1:1: 6 dimensions; a data file has 1 to 5");
    assert_eq!(err(" 0"), "t.dat:1:2: 0 dimensions; a data file has 1 to 5");
    assert_eq!(
        err("-1"),
        "t.dat:1:1: -1 dimensions; a data file has 1 to 5"
    );
    let five = format!("5 {} {}", "0 1 2 ".repeat(5), "1 ".repeat(32));
    assert_eq!(DataArray::parse(&five, "t.dat").unwrap().nd(), 5);
}

#[test]
fn a_dimension_needs_two_points() {
    // Radiance refuses n < 2 ("bad format").
    assert_eq!(
        err("2 0 1 2\n0 1 1"),
        "t.dat:2:5: dimension 2 has 1 points; it needs at least 2"
    );
    assert_eq!(
        err("1 0 0 0"),
        "t.dat:1:7: dimension 1 has 0 points; it needs at least 2"
    );
}

#[test]
fn explicit_coordinates_must_be_monotonic() {
    assert_eq!(
        err("1 0 0 3 0 2 1 5 6 7"),
        "t.dat:1:13: the coordinates of dimension 1 neither increase nor decrease"
    );
    assert_eq!(
        err("1 0 0 4 3 2 2.5 1 5 6 7 8"),
        "t.dat:1:13: the coordinates of dimension 1 neither increase nor decrease"
    );
    // Radiance lets 3 2 2 1 through and divides by zero between the twos.
    assert_eq!(
        err("1 0 0 4 3 2 2 1 5 6 7 8"),
        "t.dat:1:13: coordinate 3 of dimension 1 repeats the one before it"
    );
    assert_eq!(
        err("1 0 0 2 1 1 5 6"),
        "t.dat:1:11: coordinate 2 of dimension 1 repeats the one before it"
    );
}

#[test]
fn the_file_ending_early() {
    assert_eq!(
        err(""),
        "t.dat:1:1: the file ends before the number of dimensions"
    );
    assert_eq!(
        err("2\n0 1 2\n0 1 # no count\n"),
        "t.dat:4:1: the file ends before the number of points of dimension 2"
    );
    assert_eq!(
        err("1 0 0 3 1 2"),
        "t.dat:1:12: the file ends before coordinate 3 of dimension 1"
    );
    assert_eq!(
        err("2 0 1 2 0 1 3\n1 2 3\n4 5 # six expected\n"),
        "t.dat:4:1: expected 6 values, found 5"
    );
}

#[test]
fn nothing_may_follow_the_values() {
    assert_eq!(
        err("1 0 1 2\n1 2\n3\n"),
        "t.dat:3:1: \"3\" after the last of the 2 values"
    );
    assert!(DataArray::parse("1 0 1 2 1 2 # a comment\n\n", "t.dat").is_ok());
}

#[test]
fn too_large_an_array() {
    let n = i32::MAX;
    let text = format!("5 0 1 {n} 0 1 {n} 0 1 {n} 0 1 {n} 0 1 {n}");
    let e = err(&text);
    assert!(
        e.starts_with("t.dat:1:") && e.ends_with("points is too large"),
        "{e}"
    );
    // A false count fails on the values, without a large allocation.
    assert_eq!(
        err("2 0 1 100000 0 1 100000 1 2"),
        "t.dat:1:28: expected 10000000000 values, found 2"
    );
}

#[test]
fn read_names_the_file() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("x.dat");
    std::fs::write(&p, b"1 0 1 2 # caf\xe9\n1 x").unwrap();
    let e = DataArray::read(&p).unwrap_err().to_string();
    assert_eq!(
        e,
        format!(
            "{}:2:3: expected a number for value 2, found \"x\"",
            p.display()
        )
    );
    let none = dir.path().join("none.dat");
    assert_eq!(
        DataArray::read(&none).unwrap_err().to_string(),
        format!(
            "cannot read \"{}\": No such file or directory (os error 2)",
            none.display()
        )
    );
}

/// The test suite's data files (all of them data arrays) parse.
#[test]
fn radiance_test_data_files_parse() {
    let Some(_) = crate::testkit::peer::radiance_bin() else {
        return;
    };
    let dir = std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/radiance-tests");
    let mut n = 0;
    for e in std::fs::read_dir(&dir).unwrap() {
        let p = e.unwrap().path();
        if p.extension().is_some_and(|x| x == "dat") {
            let a = DataArray::read(&p).unwrap_or_else(|e| panic!("{e}"));
            assert!(a.values().iter().all(|v| v.is_finite()));
            n += 1;
        }
    }
    assert!(n >= 7, "only {n} data files in {}", dir.display());
}

/// Mutations of one valid data file: deletions, insertions and
/// replacements of characters from an alphabet of the format's own.
fn mutated() -> impl Strategy<Value = String> {
    let base = "2\n# c\n0 1 3\n0 0 2 -1 1e1\n1 2 3\n4.5 -6 .7\n";
    let alphabet: Vec<char> = "0123456789+-.eE# \n\t0x".chars().collect();
    proptest::collection::vec(
        (
            0..base.len() + 1,
            0..3u8,
            proptest::sample::select(alphabet),
        ),
        1..8,
    )
    .prop_map(move |edits| {
        let mut s: Vec<char> = base.chars().collect();
        for (at, op, c) in edits {
            let at = at.min(s.len());
            match op {
                0 if at < s.len() => {
                    s.remove(at);
                }
                1 => s.insert(at, c),
                _ if at < s.len() => s[at] = c,
                _ => s.push(c),
            }
        }
        s.into_iter().collect()
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(400))]
    #[test]
    fn parse_never_panics(text in mutated()) {
        if let Ok(a) = DataArray::parse(&text, "m.dat") {
            // What parses answers anywhere without panicking.
            let pt = [0.3, -2.0, 7.0, 0.5, 1e12];
            let _ = a.value(&pt[..a.nd()]);
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(200))]
    #[test]
    fn parse_never_panics_on_any_text(text in "\\PC{0,120}") {
        let _ = DataArray::parse(&text, "any.dat");
    }
}
