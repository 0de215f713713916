//! Writing a scene back as Radiance text (what `xform -e` prints for an
//! expanded scene): one primitive per block, modifiers by name, every
//! inline command already expanded, so that the text can be shipped to a
//! worker that never runs anything.
//!
//! Reals are written in Rust's shortest round-trip form, so reading the
//! text back gives the same numbers. Words with white space (or that would
//! read as a comment or command) are quoted.

use super::{Primitive, SceneDescription};
use std::fmt::Write;

/// The scene as Radiance scene text. Reading it back gives the same
/// primitives as long as each modifier is the most recent definition of
/// its name when it is used, which is always so for scenes read from text
/// (skipping unsupported types can break this only if a skipped pattern's
/// own modifier name was redefined before the pattern's last use).
pub fn write_rad(scene: &SceneDescription) -> String {
    let mut out = String::new();
    for p in &scene.primitives {
        write_primitive(&mut out, scene, p);
    }
    out
}

fn write_primitive(out: &mut String, scene: &SceneDescription, p: &Primitive) {
    let modifier = p
        .modifier
        .and_then(|m| scene.primitives.get(m))
        .map_or("void", |m| m.name.as_str());
    let _ = writeln!(
        out,
        "\n{} {} {}",
        word(modifier),
        word(p.ptype.name()),
        word(&p.name)
    );
    let _ = write!(out, "{}", p.sargs.len());
    for s in &p.sargs {
        let _ = write!(out, " {}", word(s));
    }
    let _ = write!(out, "\n{}", p.iargs.len());
    for i in &p.iargs {
        let _ = write!(out, " {i}");
    }
    let _ = write!(out, "\n{}", p.rargs.len());
    for (k, r) in p.rargs.iter().enumerate() {
        let sep = if k % 3 == 0 && p.rargs.len() > 4 {
            "\n\t"
        } else {
            " "
        };
        let _ = write!(out, "{sep}{r:?}");
    }
    out.push('\n');
}

/// A word as the lexer will read it back.
fn word(w: &str) -> String {
    let plain = !w.is_empty()
        && !w.chars().any(char::is_whitespace)
        && !w.starts_with(['"', '\'', '#', '!']);
    if plain {
        w.to_string()
    } else if w.contains('"') {
        format!("'{w}'")
    } else {
        format!("\"{w}\"")
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn words_are_quoted_when_needed() {
        assert_eq!(word("red"), "red");
        assert_eq!(word("a b"), "\"a b\"");
        assert_eq!(word("#x"), "\"#x\"");
        assert_eq!(word(""), "\"\"");
        assert_eq!(word("say \"hi\""), "'say \"hi\"'");
    }
}
