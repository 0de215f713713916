//! Character spacing worked by hand from font.c's rules, with a font of a
//! square `B` from 64 to 192 (so its mean width is 128) and a space.

use super::*;

fn font() -> Font {
    Font::parse("32 0\n66 4 64 64 192 64 192 192 64 192\n", "b.fnt").unwrap()
}

fn steps(s: &spacing::Spacing) -> (Vec<i16>, i32) {
    (s.steps.clone(), s.width)
}

#[test]
fn uniform_gives_a_cell_to_each_known_character() {
    let f = font();
    assert_eq!(f.mwidth, 128);
    // `?` is not in the font: no room.
    let s = spacing::uniform(b"B?B ", &f);
    assert_eq!(steps(&s), (vec![0, 255, 0, 255, 255], 765));
    assert_eq!(steps(&spacing::uniform(b"", &f)), (vec![0], 0));
}

#[test]
fn squeeze_packs_glyphs_cis_apart() {
    let f = font();
    // Cell 0 starts 100 - 64 in, so B's left edge is at 100; the second B
    // is 100 past the first one's right edge (228); 100 after its right.
    let s = spacing::squeeze(b"BB", &f, 100);
    assert_eq!(steps(&s), (vec![36, 228, 292], 556));
    // A space is the mean width; a lacking leading character no room.
    let s = spacing::squeeze(b"?B B", &f, 100);
    assert_eq!(steps(&s), (vec![0, 36, 242, 114, 292], 684));
    // An odd spacing loses its half unit at each end, as in C.
    let s = spacing::squeeze(b"B", &f, 101);
    assert_eq!(steps(&s), (vec![36, 292], 328));
}

#[test]
fn proportional_stretches_runs_to_the_mean_advance() {
    let f = font();
    // Two B's: 2 * (128 + 100) after the lead of 36, shared out evenly.
    let s = spacing::proportional(b"BB", &f, 100, 3);
    assert_eq!(steps(&s), (vec![36, 196, 260], 492));
    // Four spaces after a B end a run: the indent is its own.
    let s = spacing::proportional(b"B    B", &f, 100, 3);
    assert_eq!(steps(&s), (vec![36, 322, 208, 208, 208, 194, 228], 1404));
    // Without the indent rule it is one run: 6 characters' worth.
    let s = spacing::proportional(b"B    B", &f, 100, 0);
    assert_eq!(s.width, 36 + 6 * 228);
}

#[test]
fn steps_add_up_to_the_width() {
    let f = font();
    for line in [&b"B B  B   B    B"[..], b"  B?", b"??", b"B"] {
        for s in [
            spacing::uniform(line, &f),
            spacing::squeeze(line, &f, 30),
            spacing::proportional(line, &f, 77, 3),
        ] {
            let sum: i32 = s.steps.iter().map(|&v| i32::from(v)).sum();
            assert_eq!((s.steps.len(), sum), (line.len() + 1, s.width));
        }
    }
}

#[test]
fn lacking_characters_share_the_runs_adjustment() {
    let f = font();
    // Squeezed, `?` takes no room: B B cis apart. Stretched, the run's
    // -64 is shared over three steps in C's integer division, which
    // leaves `?`'s step negative.
    let s = spacing::squeeze(b"B?B", &f, 100);
    assert_eq!(steps(&s), (vec![36, 242, -14, 292], 556));
    let s = spacing::proportional(b"B?B", &f, 100, 3);
    assert_eq!(steps(&s), (vec![36, 221, -35, 270], 492));
}

#[test]
fn empty_lines_keep_their_margins() {
    let f = font();
    assert_eq!(steps(&spacing::squeeze(b"", &f, 100)), (vec![100], 100));
    assert_eq!(
        steps(&spacing::proportional(b"", &f, 100, 3)),
        (vec![100], 100)
    );
    // Only characters the font lacks: no glyph, the closing margin only.
    assert_eq!(
        steps(&spacing::squeeze(b"??", &f, 100)),
        (vec![0, 0, 100], 100)
    );
}

#[test]
fn huge_spacings_wrap_like_c_shorts() {
    // cis / 2 = 35000 does not fit a short: Radiance stores -30536 and
    // goes on from there; so does radfarm, without overflowing.
    let s = spacing::squeeze(b"B", &font(), 70000);
    assert_eq!(steps(&s), (vec![4400, 4656], 9056));
}
