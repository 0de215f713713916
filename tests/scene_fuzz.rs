//! The scene parser never panics: random bytes, random token soup and
//! mutated real scenes (Radiance's own test scenes from ../shared when
//! present, plus a built-in one) all give a scene or an error.
//!
//! Inputs that could start shell commands are read with
//! `CommandPolicy::InProcessOnly`, so the fuzzer runs no programs (xform and
//! genbox still run in-process); bytes without `!` go through `parse_str`.

use proptest::prelude::*;
use radfarm::scene::{
    parse_str, parse_str_with, write_rad, CommandPolicy, LoadOptions, SceneDescription,
};
use std::path::PathBuf;

const BUILT_IN: &str = "# a small scene\n\
void plastic red 0 0 5 .5 .1 .1 0 0\n\
void light lamp 0 0 3 10 10 10\n\
red alias red2 red\n\
inherit alias red3 red2\n\
red polygon floor 0 0 12 0 0 0 4 0 0 4 4 0 0 4 0\n\
red2 sphere ball 0 0 4 1 1 1 .5\n\
red3 cone c 0 0 8 0 0 0 0 0 1 .5 .1\n\
lamp ring disk 0 0 8 2 2 3 0 0 -1 0 .2\n\
void prism1 wavy 4 dx dy dz f.cal 0 1 .1\n\
wavy metal shiny 0 0 5 .8 .8 .8 .9 0\n\
!genbox red box 1 2 3 -b .1\n\
!genbox shiny box2 1 1 1 -r .1 | xform -rz 30 -t 2 0 0\n\
void source sun 0 0 4 1 1 1 .5\n";

/// A scene to mutate: its text and the file name (its directory is where
/// xform looks for files).
fn scenes() -> Vec<(String, String)> {
    let mut out = vec![(BUILT_IN.to_string(), "built-in.rad".to_string())];
    let shared = PathBuf::from(env!("CARGO_MANIFEST_DIR")).join("../shared/radiance-tests");
    if let Ok(dir) = std::fs::read_dir(&shared) {
        let mut paths: Vec<PathBuf> = dir
            .filter_map(|e| e.ok().map(|e| e.path()))
            .filter(|p| p.extension().is_some_and(|x| x == "rad" || x == "mat"))
            .collect();
        paths.sort();
        for p in paths {
            if let Ok(text) = std::fs::read_to_string(&p) {
                out.push((text, p.to_string_lossy().into_owned()));
            }
        }
    } else {
        eprintln!("../shared absent: mutating only the built-in scene");
    }
    out
}

fn sandboxed(text: &str, file: &str, skip: bool) {
    let opts = LoadOptions {
        skip_unsupported: skip,
        ..LoadOptions::default()
    };
    if let Ok(loaded) = parse_str_with(text, file, &opts, CommandPolicy::InProcessOnly) {
        // Whatever loads must also write and read back the same.
        let again = write_rad(&loaded.scene);
        let back = match parse_str_with(&again, "w.rad", &opts, CommandPolicy::Refuse) {
            Ok(back) => back.scene,
            Err(e) => panic!("written scene does not read back: {e}\n{again}"),
        };
        assert_eq!(summary(&loaded.scene), summary(&back));
    }
}

/// Each primitive without its span, with its modifier's name.
fn summary(s: &SceneDescription) -> Vec<String> {
    let name = |m: Option<usize>| m.map_or("void", |m| s.primitives[m].name.as_str());
    s.primitives
        .iter()
        .map(|p| {
            let m = name(p.modifier);
            format!(
                "{m} {} {} {:?} {:?} {:?}",
                p.ptype, p.name, p.sargs, p.iargs, p.rargs
            )
        })
        .collect()
}

const WORDS: &[&str] = &[
    "void",
    "inherit",
    "alias",
    "polygon",
    "sphere",
    "bubble",
    "cone",
    "cup",
    "cylinder",
    "tube",
    "ring",
    "source",
    "plastic",
    "metal",
    "glass",
    "light",
    "spotlight",
    "texfunc",
    "instance",
    "m",
    "red",
    "x",
    "0",
    "1",
    "3",
    "4",
    "7",
    "8",
    "9",
    "12",
    "-1",
    ".5",
    "1e999",
    "inf",
    "nan",
    "1000000000",
    "99999999999999999999",
    "\"",
    "'",
    "#",
    "\n",
    "\n!genbox red b 1 1 1\n",
    "\n!xform -t 1 0 0\n",
    "\n!genbox red b 1 1 1 | xform -a 3 -rz 10 -i 2 -s 2 -mx\n",
    "\n!xform -n a -a 2 -t 1 0 0 built-in.rad\n",
    "\n!genbox red b 1 1 1 -r .1 -i\n",
    "-t",
];

fn token_soup() -> impl Strategy<Value = String> {
    prop::collection::vec(prop::sample::select(WORDS), 0..60).prop_map(|w| w.join(" "))
}

/// One way of damaging a scene text.
#[derive(Clone, Debug)]
enum Mutation {
    Delete(usize, usize),
    Insert(usize, String),
    Truncate(usize),
    Duplicate(usize, usize),
    ReplaceWord(usize, String),
}

fn mutation() -> impl Strategy<Value = Mutation> {
    let word = prop::sample::select(WORDS).prop_map(String::from);
    prop_oneof![
        (any::<usize>(), 0..40usize).prop_map(|(a, n)| Mutation::Delete(a, n)),
        (any::<usize>(), word.clone()).prop_map(|(a, w)| Mutation::Insert(a, w)),
        any::<usize>().prop_map(Mutation::Truncate),
        (any::<usize>(), 0..200usize).prop_map(|(a, n)| Mutation::Duplicate(a, n)),
        (any::<usize>(), word).prop_map(|(a, w)| Mutation::ReplaceWord(a, w)),
    ]
}

fn boundary(text: &str, at: usize) -> usize {
    let mut at = at % (text.len() + 1);
    while !text.is_char_boundary(at) {
        at -= 1;
    }
    at
}

fn mutate(text: &str, m: &Mutation) -> String {
    let mut t = text.to_string();
    match m {
        Mutation::Delete(a, n) => {
            let a = boundary(&t, *a);
            let b = boundary(&t, a + n);
            if b >= a {
                t.replace_range(a..b, "");
            }
        }
        Mutation::Insert(a, w) => t.insert_str(boundary(&t, *a), &format!(" {w} ")),
        Mutation::Truncate(a) => t.truncate(boundary(&t, *a)),
        Mutation::Duplicate(a, n) => {
            let a = boundary(&t, *a);
            let b = boundary(&t, a + n).max(a);
            let piece = t[a..b].to_string();
            t.insert_str(b, &piece);
        }
        Mutation::ReplaceWord(k, w) => {
            let mut words: Vec<String> = t.split(' ').map(String::from).collect();
            let len = words.len();
            words[k % len] = w.clone();
            t = words.join(" ");
        }
    }
    t
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 300, ..ProptestConfig::default() })]

    #[test]
    fn random_bytes(bytes in prop::collection::vec(any::<u8>(), 0..400), skip: bool) {
        let text = String::from_utf8_lossy(&bytes).into_owned();
        sandboxed(&text, "random.rad", skip);
        // Without `!` no command can start, so the unrestricted entry point is safe.
        let quiet = text.replace('!', " ");
        let _ = parse_str(&quiet, "random.rad", &LoadOptions {
            skip_unsupported: skip,
            ..LoadOptions::default()
        });
    }

    #[test]
    fn random_token_soup(text in token_soup(), skip: bool) {
        sandboxed(&text, "soup.rad", skip);
    }

    #[test]
    fn mutated_real_scenes(
        pick: usize,
        muts in prop::collection::vec(mutation(), 1..4),
        skip: bool,
    ) {
        let all = scenes();
        let (text, file) = &all[pick % all.len()];
        let mut t = text.clone();
        for m in &muts {
            t = mutate(&t, m);
        }
        sandboxed(&t, file, skip);
    }
}

#[test]
fn the_built_in_scene_loads_and_round_trips() {
    let opts = LoadOptions {
        skip_unsupported: true,
        ..LoadOptions::default()
    };
    let l = parse_str(BUILT_IN, "built-in.rad", &opts).unwrap();
    assert_eq!(l.scene.primitives.len(), 10 + 26 + 26);
    assert_eq!(
        l.warnings,
        ["skipped 1 primitive of unsupported type \"prism1\""]
    );
    let back = parse_str(&write_rad(&l.scene), "w.rad", &opts).unwrap();
    assert_eq!(back.scene.primitives.len(), l.scene.primitives.len());
    for (a, b) in l.scene.primitives.iter().zip(&back.scene.primitives) {
        assert_eq!(
            (&a.name, a.modifier, &a.rargs),
            (&b.name, b.modifier, &b.rargs)
        );
    }
}
