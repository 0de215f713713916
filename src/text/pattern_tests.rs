//! Text patterns with a hand-made font: which point falls in which cell
//! and glyph, the values of the three types, the string and real argument
//! layouts with their exact error texts, and text files read as fgets does.

use super::font_tests::SHAPES;
use super::*;
use crate::scene::{PrimType, Span};
use glam::DVec3;
use std::sync::Arc;

fn site(ptype: PrimType) -> Site {
    Site {
        at: Span {
            file: Arc::from("s.rad"),
            line: 3,
            col: 1,
        },
        ptype,
        name: "t".into(),
    }
}

fn sargs(words: &str) -> Vec<String> {
    words.split_whitespace().map(String::from).collect()
}

/// `ptype` with string arguments `words` and real arguments `rargs`.
fn pattern(ptype: PrimType, words: &str, rargs: &[f64]) -> Result<TextPattern, TextError> {
    let s = site(ptype);
    let args = TextArgs::parse(&s, &sargs(words))?;
    let font = Arc::new(Font::parse(SHAPES, "shapes.fnt").unwrap());
    let lines = match &args.text {
        TextSource::Line(l) => vec![l.as_bytes().to_vec()],
        TextSource::File(_) => text_file_lines(b"AB\nA\0B\n"),
    };
    TextPattern::new(&s, &args, font, lines, rargs)
}

/// Unit cells along x, lines down along -y, from the origin.
const FRAME: [f64; 9] = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, 0.0, -1.0, 0.0];

fn p(x: f64, y: f64) -> DVec3 {
    DVec3::new(x, y, 0.0)
}

#[test]
fn points_find_their_line_cell_and_glyph() {
    let rargs = [&FRAME[..], &[1.0, 0.0]].concat();
    let t = pattern(PrimType::Brighttext, "shapes.fnt . A B", &rargs).unwrap();
    // "A B": A fills cell 0, the space cell 1, B the middle of cell 2.
    assert!(t.inside(p(0.5, -0.5)) && t.inside(p(0.01, -0.99)));
    assert!(!t.inside(p(1.5, -0.5)));
    assert!(t.inside(p(2.5, -0.5)) && !t.inside(p(2.1, -0.5)) && !t.inside(p(2.5, -0.1)));
    // Above the origin, left of it, past the line's end, below the last line.
    assert!(!t.inside(p(0.5, 0.5)) && !t.inside(p(-0.5, -0.5)));
    assert!(!t.inside(p(3.5, -0.5)) && !t.inside(p(0.5, -1.5)));
    // The text plane is z's: a point off it is projected.
    assert!(t.inside(DVec3::new(0.5, -0.5, 7.0)));
    assert_eq!(t.value(p(0.5, -0.5)), TextValue::Bright(1.0));
    assert_eq!(t.value(p(1.5, -0.5)), TextValue::Bright(0.0));
}

#[test]
fn a_text_file_gives_lines_down_the_frame() {
    let rargs = [&FRAME[..], &[1.0, 0.0, 0.0, 0.0, 0.0, 1.0]].concat();
    let t = pattern(PrimType::Colortext, "shapes.fnt lines.txt", &rargs).unwrap();
    // "AB" then "A" (the line ends at its NUL byte).
    assert!(t.inside(p(0.5, -0.5)) && t.inside(p(1.5, -0.5)) && t.inside(p(0.5, -1.5)));
    assert!(!t.inside(p(1.5, -1.5)) && !t.inside(p(0.5, -2.5)));
    assert_eq!(
        t.value(p(0.5, -1.5)),
        TextValue::Color(DVec3::new(1.0, 0.0, 0.0))
    );
    assert_eq!(
        t.value(p(1.5, -1.5)),
        TextValue::Color(DVec3::new(0.0, 0.0, 1.0))
    );
}

#[test]
fn frames_are_dual_to_r_and_d() {
    // R at 45 degrees and half a unit long, D sheared: a point at O + 0.5 R
    // + 0.5 D is in cell 0, line 0; at O + 1.5 R + 0.5 D in cell 1.
    let (o, r, d) = (
        DVec3::new(1.0, 2.0, 3.0),
        DVec3::new(0.3, 0.3, 0.0),
        DVec3::new(0.1, -0.5, 0.0),
    );
    let rargs = [o.to_array(), r.to_array(), d.to_array()].concat();
    let t = pattern(PrimType::Mixtext, "fg void shapes.fnt . AT", &rargs).unwrap();
    assert!(t.inside(o + 0.5 * r + 0.5 * d));
    // T is a triangle in the cell's lower left (the glyph's y is up).
    assert!(t.inside(o + 1.1 * r + 0.9 * d) && !t.inside(o + 1.9 * r + 0.1 * d));
    assert_eq!(
        t.value(o + 0.5 * r + 0.5 * d),
        TextValue::Modifier(Some("fg"))
    );
    assert_eq!(t.value(o - 0.5 * r), TextValue::Modifier(None));
}

#[test]
fn spacing_sets_the_advance_and_the_steps() {
    // Spacing 0 given: cells stay 255 apart but R advances mwidth (195).
    let rargs = [&FRAME[..], &[1.0, 0.0, 0.0]].concat();
    let t = pattern(PrimType::Brighttext, "shapes.fnt . AA", &rargs).unwrap();
    assert!(t.inside(p(1.2, -0.5)) && !t.inside(p(2.7, -0.5)));
    // Negative: squeezed, cis = 51 (its even part, 50, at each end) and
    // R advancing 195 + 51: A from 50 to 305, the next from 355.
    let rargs = [&FRAME[..], &[1.0, 0.0, -0.2]].concat();
    let t = pattern(PrimType::Brighttext, "shapes.fnt . AA", &rargs).unwrap();
    let u = |x: f64| p(x / 246.0, -0.5);
    assert!(!t.inside(u(49.5)) && t.inside(u(50.5)) && t.inside(u(304.5)));
    assert!(!t.inside(u(330.0)) && !t.inside(u(354.5)) && t.inside(u(355.5)));
}

fn err(ptype: PrimType, words: &str, rargs: &[f64]) -> String {
    pattern(ptype, words, rargs).unwrap_err().to_string()
}

#[test]
fn argument_errors_say_where_and_what() {
    let ten = [&FRAME[..], &[1.0]].concat();
    assert_eq!(
        err(PrimType::Brighttext, "shapes.fnt . A", &ten),
        "s.rad:3:1: wrong number of real arguments for brighttext \"t\": found 10, expected 11 or 12"
    );
    assert_eq!(
        err(PrimType::Brighttext, "shapes.fnt . A", &[0.0; 13]),
        "s.rad:3:1: wrong number of real arguments for brighttext \"t\": found 13, expected 11 or 12"
    );
    assert_eq!(
        err(PrimType::Colortext, "shapes.fnt . A", &[0.0; 14]),
        "s.rad:3:1: wrong number of real arguments for colortext \"t\": found 14, expected 15 or 16"
    );
    assert_eq!(
        err(PrimType::Mixtext, "a b shapes.fnt . A", &[0.0; 11]),
        "s.rad:3:1: wrong number of real arguments for mixtext \"t\": found 11, expected 9 or 10"
    );
    assert_eq!(
        err(PrimType::Brighttext, "shapes.fnt", &[0.0; 11]),
        "s.rad:3:1: wrong number of string arguments for brighttext \"t\": found 1, expected at least 2"
    );
    assert_eq!(
        err(PrimType::Mixtext, "a b shapes.fnt", &[0.0; 9]),
        "s.rad:3:1: wrong number of string arguments for mixtext \"t\": found 3, expected at least 4"
    );
    let parallel = [0.0, 0.0, 0.0, 1.0, 0.0, 0.0, -2.0, 0.0, 0.0, 1.0, 0.0];
    assert_eq!(
        err(PrimType::Brighttext, "shapes.fnt . A", &parallel),
        "s.rad:3:1: illegal motion vector for brighttext \"t\": \
         the down vector is zero or parallel to the right vector"
    );
    assert_eq!(
        err(PrimType::Plastic, "shapes.fnt . A", &[0.0; 11]),
        "s.rad:3:1: plastic \"t\" is not a text pattern"
    );
}

#[test]
fn string_arguments_as_text_c_reads_them() {
    let s = site(PrimType::Mixtext);
    let a = TextArgs::parse(&s, &sargs("fore back helvet.fnt ignored Two  words")).unwrap();
    assert_eq!(a.modifiers, Some(("fore".into(), "back".into())));
    assert_eq!(a.font_file, "helvet.fnt");
    assert_eq!(a.text, TextSource::Line("Two words".into()));
    let a = TextArgs::parse(&site(PrimType::Brighttext), &sargs("f.fnt text.txt")).unwrap();
    assert_eq!(
        (a.modifiers, a.text),
        (None, TextSource::File("text.txt".into()))
    );
}

#[test]
fn text_files_split_as_fgets_reads_them() {
    assert_eq!(
        text_file_lines(b"a\n\nb"),
        vec![b"a".to_vec(), vec![], b"b".to_vec()]
    );
    assert_eq!(text_file_lines(b"a\r\n"), vec![b"a\r".to_vec()]);
    assert!(text_file_lines(b"").is_empty());
    // 511 bytes fill fgets' buffer; the rest is the next line.
    let long = [vec![b'x'; 600], b"\n".to_vec()].concat();
    let lines = text_file_lines(&long);
    assert_eq!(
        lines.iter().map(Vec::len).collect::<Vec<_>>(),
        vec![511, 89]
    );
}
