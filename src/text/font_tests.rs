//! Font files: hand-made fonts whose glyphs have known insides (a square,
//! a square with a square hole joined by a seam, a triangle whose slanted
//! edge is tested at the point, not the cell), Radiance's helvet.fnt, the
//! exact error texts, and a proptest that no mutated font text panics.

use super::*;
use proptest::prelude::*;

/// A full cell `A`, an inner square `B` (64 to 192), a square with a hole
/// `H`, a triangle `T`, and a space.
pub(super) const SHAPES: &str = "# shapes for tests\n\
    32 0\n\
    65 4  0 0 255 0 255 255 0 255\n\
    66 4  64 64 192 64 192 192 64 192  # inner square\n\
    72 10  0 0 200 0 200 200 0 200 0 0  50 50 50 150 150 150 150 50 50 50\n\
    84 3  0 0 200 0 0 200\n";

fn shapes() -> Font {
    Font::parse(SHAPES, "shapes.fnt").unwrap()
}

#[test]
fn glyphs_keep_font_c_extents_and_mean_size() {
    let f = shapes();
    let b = f.glyph(b'B').unwrap();
    assert_eq!((b.left, b.right, b.bottom, b.top), (64, 192, 64, 192));
    assert_eq!(b.verts[1], [192, 64]);
    // The extent always holds 128: a space sits there, and so would a
    // glyph drawn wholly to one side.
    let sp = f.glyph(b' ').unwrap();
    assert_eq!((sp.left, sp.right, sp.bottom, sp.top), (128, 128, 128, 128));
    let g = Font::parse("33 3  0 0 50 0 0 50", "low.fnt").unwrap();
    let low = g.glyph(b'!').unwrap();
    assert_eq!((low.left, low.right, low.bottom, low.top), (0, 128, 0, 128));
    // Mean over A (255), B (128), H (200), T (200), in integers: 783 / 4.
    assert_eq!((f.mwidth, f.mheight), (195, 195));
    assert!(f.glyph(b'C').is_none() && f.glyph(0).is_none());
}

#[test]
fn square_glyph_inside_is_its_cells() {
    let b = shapes().glyph(b'B').unwrap().clone();
    // A cell counts by its centre: cells 64 to 191 in each direction.
    assert!(b.contains(64.0, 100.0) && b.contains(191.99, 191.99));
    assert!(!b.contains(63.99, 100.0) && !b.contains(192.0, 100.0));
    assert!(!b.contains(100.0, 63.5) && !b.contains(100.0, 192.5));
    let a = shapes().glyph(b'A').unwrap().clone();
    assert!(a.contains(0.0, 0.0) && a.contains(254.9, 254.9));
}

#[test]
fn hole_joined_by_a_seam_is_outside() {
    let h = shapes().glyph(b'H').unwrap().clone();
    for (x, y) in [(25.3, 100.2), (175.0, 100.0), (100.0, 25.0), (100.0, 175.5)] {
        assert!(h.contains(x, y), "({x}, {y}) is in the ring");
    }
    for (x, y) in [(100.4, 100.6), (50.2, 60.0), (149.9, 149.9), (210.0, 100.0)] {
        assert!(!h.contains(x, y), "({x}, {y}) is in the hole or outside");
    }
}

#[test]
fn slanted_edge_is_tested_at_the_point() {
    // T's hypotenuse is x + y = 200; both points are in cell (99, 100).
    let t = shapes().glyph(b'T').unwrap().clone();
    assert!(t.contains(99.95, 100.04));
    assert!(!t.contains(99.97, 100.04));
    assert!(t.contains(10.0, 10.0) && !t.contains(150.0, 150.0));
}

#[test]
fn comments_and_signs_as_fgetval_reads_them() {
    let f = Font::parse("# c\n65 1 # c\n +3#c\n4\n", "c.fnt").unwrap();
    assert_eq!(&*f.glyph(b'A').unwrap().verts, &[[3, 4]]);
    // \v and \f are white space to C.
    let f = Font::parse("66\x0b1\x0c7 8", "v.fnt").unwrap();
    assert_eq!(&*f.glyph(b'B').unwrap().verts, &[[7, 8]]);
}

fn err(text: &str) -> String {
    Font::parse(text, "t.fnt").unwrap_err().to_string()
}

#[test]
fn font_errors_say_where_and_what() {
    assert_eq!(err("A 3"), "t.fnt:1:1: non-integer \"A\" in font file");
    assert_eq!(
        err("65 0\n 6-5 0"),
        "t.fnt:2:2: non-integer \"6-5\" in font file"
    );
    // A word of 64 characters is no number to fgetval; 63 are.
    let long = format!("{}65", "0".repeat(62));
    assert_eq!(
        err(&format!("{long} 0")),
        format!("t.fnt:1:1: non-integer \"{long}\" in font file")
    );
    assert!(Font::parse(&format!("{}65 0", "0".repeat(61)), "t.fnt").is_ok());
    // Past a NUL byte a word is not read, as by C's string functions.
    assert_eq!(
        &*Font::parse("65\u{0}x 1 1 2", "t.fnt")
            .unwrap()
            .glyph(b'A')
            .unwrap()
            .verts,
        &[[1, 2]]
    );
    assert_eq!(
        err("0 0"),
        "t.fnt:1:1: illegal character (0) in font file: glyph numbers are 1 to 255"
    );
    assert_eq!(
        err("256 0"),
        "t.fnt:1:1: illegal character (256) in font file: glyph numbers are 1 to 255"
    );
    assert_eq!(
        err("65 0\n65 0"),
        "t.fnt:2:1: duplicate character (65) in font file"
    );
    assert_eq!(
        err("65 x"),
        "t.fnt:1:4: bad # vertices for character (65) in font file: found \"x\", expected 0 to 32000"
    );
    assert_eq!(
        err("65 32001"),
        "t.fnt:1:4: bad # vertices for character (65) in font file: found 32001, expected 0 to 32000"
    );
    assert_eq!(
        err("65"),
        "t.fnt:1:3: bad # vertices for character (65) in font file: found end of file, expected 0 to 32000"
    );
    assert_eq!(
        err("65 2 0 0\n 10 256"),
        "t.fnt:2:5: bad vertex for character (65) in font file: found 256, expected 0 to 255"
    );
    assert_eq!(
        err("65 2 0 0 1 # no y\n"),
        "t.fnt:2:1: bad vertex for character (65) in font file: found end of file, expected 0 to 255"
    );
}

#[test]
fn helvet_parses() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../shared/radiance-tests/helvet.fnt");
    if !path.exists() {
        assert!(
            std::env::var_os("CI").is_none(),
            "{} is absent in CI",
            path.display()
        );
        eprintln!("radiance tests absent: skipped helvet_parses");
        return;
    }
    let f = Font::parse(&std::fs::read_to_string(&path).unwrap(), "helvet.fnt").unwrap();
    let count = (1..=255u8).filter(|&c| f.glyph(c).is_some()).count();
    assert_eq!(count, 95, "printable ASCII, 32 to 126");
    assert!(f.glyph(b' ').unwrap().verts.is_empty() && f.glyph(b'{').unwrap().verts.is_empty());
    assert_eq!(f.glyph(b'#').unwrap().verts.len(), 35);
    assert_eq!(f.glyph(b'!').unwrap().verts[0], [157, 222]);
    // `I` is a bar; its middle is inside, the cell's left quarter is not.
    let i = f.glyph(b'I').unwrap();
    let mid = (f64::from(i.left) + f64::from(i.right)) / 2.0;
    assert!(i.contains(mid, 128.0) && !i.contains(20.0, 128.0));
}

/// Font text with words replaced, dropped or repeated, and characters
/// spliced in, from a small valid font.
fn mutated() -> impl Strategy<Value = String> {
    let words: Vec<String> = SHAPES
        .split_inclusive(char::is_whitespace)
        .map(String::from)
        .collect();
    let n = words.len();
    let edit = (0..n, 0..8u8, "[0-9#\\-+ \n\u{0}\u{b}a]{0,4}");
    prop::collection::vec(edit, 0..12).prop_map(move |edits| {
        let mut w = words.clone();
        for (k, how, s) in edits {
            let k = k % w.len().max(1);
            match how {
                0 if !w.is_empty() => {
                    w.remove(k);
                }
                1 => w.insert(k.min(w.len()), s),
                2 if !w.is_empty() => w[k] = s,
                3 if !w.is_empty() => w[k] = format!("{} ", 300 + k),
                4 if !w.is_empty() => w[k] = "-1 ".into(),
                5 if !w.is_empty() => w[k] = "99999999999999999999 ".into(),
                _ if !w.is_empty() => {
                    let c = w[k].clone();
                    w.insert(k, c);
                }
                _ => {}
            }
        }
        w.concat()
    })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 400, ..ProptestConfig::default() })]

    #[test]
    fn mutated_fonts_never_panic(text in mutated(), x in 0.0..256.0f64, y in 0.0..256.0f64) {
        if let Ok(f) = Font::parse(&text, "m.fnt") {
            for c in 1..=255u8 {
                if let Some(g) = f.glyph(c) {
                    let _ = g.contains(x, y);
                }
            }
            let line = b"A B{HT} AA  x";
            for s in [
                spacing::uniform(line, &f),
                spacing::squeeze(line, &f, 40),
                spacing::proportional(line, &f, 40, 3),
            ] {
                let sum: i32 = s.steps.iter().map(|&v| i32::from(v)).sum();
                prop_assert_eq!(sum, s.width);
            }
        }
    }
}
