//! Unit tests of loading: arguments, modifiers, alias, several files,
//! skipping unsupported types, inline shell commands, writing back.

use super::*;

fn opts() -> LoadOptions {
    LoadOptions::default()
}

fn parse(text: &str) -> SceneDescription {
    parse_str(text, "t.rad", &opts()).unwrap().scene
}

fn err(text: &str) -> String {
    parse_str(text, "t.rad", &opts()).unwrap_err().to_string()
}

fn names(scene: &SceneDescription) -> Vec<&str> {
    scene.primitives.iter().map(|p| p.name.as_str()).collect()
}

fn modifier_name(scene: &SceneDescription, i: usize) -> Option<&str> {
    scene.primitives[i]
        .modifier
        .map(|m| scene.primitives[m].name.as_str())
}

const BALL: &str = "void plastic red 0 0 5 .5 .1 .1 0 0\nred sphere ball 0 0 4 1 2 3 0.5\n";

#[test]
fn arguments_and_spans() {
    let s = parse(
        "# a ball\n\nvoid plastic red 0 0 5 .5 .1 .1 0 0\n  red sphere ball\n0\n0\n4 1 2 3 0.5\n",
    );
    assert_eq!(names(&s), ["red", "ball"]);
    let ball = &s.primitives[1];
    assert_eq!(ball.modifier, Some(0));
    assert_eq!(ball.rargs, [1.0, 2.0, 3.0, 0.5]);
    assert_eq!(ball.span.to_string(), "t.rad:4:3");
    assert_eq!(s.primitives[0].modifier, None);
    let tex = parse_str(
        "void prism1 t 4 dx dy dz f.cal 2 1 -2 1 0.5\n",
        "t.rad",
        &LoadOptions {
            skip_unsupported: true,
            ..LoadOptions::default()
        },
    )
    .unwrap();
    assert!(tex.scene.primitives.is_empty());
}

#[test]
fn modifiers_resolve_to_the_most_recent_definition() {
    let s = parse(
        "void plastic m 0 0 5 1 0 0 0 0\nm sphere a 0 0 4 0 0 0 1\n\
         void metal m 0 0 5 0 1 0 0 0\nm sphere b 0 0 4 0 0 0 1\n",
    );
    assert_eq!(s.primitives[1].modifier, Some(0));
    assert_eq!(s.primitives[3].modifier, Some(2));
    // A surface's name is no modifier, and later definitions do not count.
    assert!(err(
        "void plastic m 0 0 5 1 0 0 0 0\nm sphere s 0 0 4 0 0 0 1\ns sphere t 0 0 4 0 0 0 1\n"
    )
    .contains("undefined modifier \"s\" for sphere \"t\""));
    assert!(
        err("m sphere s 0 0 4 0 0 0 1\nvoid plastic m 0 0 5 1 0 0 0 0\n")
            .contains("undefined modifier \"m\"")
    );
}

#[test]
fn alias_copies_the_original() {
    let s = parse(
        "void plastic red 0 0 5 .5 .1 .1 0 0\nvoid light glow1 0 0 3 9 9 9\n\
         glow1 plastic red2 0 0 5 .2 .2 .2 0 0\n\
         red2 alias red3 red\ninherit alias red4 red2\nred4 sphere ball 0 0 4 0 0 0 1\n",
    );
    assert_eq!(names(&s), ["red", "glow1", "red2", "red3", "red4", "ball"]);
    let red3 = &s.primitives[3];
    assert_eq!((red3.ptype.name(), red3.rargs[0]), ("plastic", 0.5));
    assert_eq!(modifier_name(&s, 3), Some("red2"));
    // `inherit` keeps the original's own modifier.
    assert_eq!(s.primitives[4].rargs[0], 0.2);
    assert_eq!(modifier_name(&s, 4), Some("glow1"));
    assert_eq!(modifier_name(&s, 5), Some("red4"));
    assert!(
        err("void alias a nothing\n").ends_with("undefined modifier \"nothing\" for alias \"a\"")
    );
    assert!(err("inherit plastic p 0 0 5 1 1 1 0 0\n").contains("only allowed for alias"));
}

#[test]
fn several_files_in_order() {
    let dir = tempfile::tempdir().unwrap();
    let mat = dir.path().join("mat.rad");
    let geo = dir.path().join("geo.rad");
    std::fs::write(&mat, "void plastic red 0 0 5 .5 .1 .1 0 0\n").unwrap();
    std::fs::write(&geo, "red sphere ball 0 0 4 0 0 0 1\n").unwrap();
    let l = load_files(&[&mat, &geo], &opts()).unwrap();
    assert_eq!(names(&l.scene), ["red", "ball"]);
    assert_eq!(
        l.scene.primitives[1].span.file.as_ref(),
        geo.to_str().unwrap()
    );
    let e = load_files(&[&geo, &mat], &opts()).unwrap_err();
    assert_eq!(
        e.to_string(),
        format!(
            "{}:1:1: undefined modifier \"red\" for sphere \"ball\"",
            geo.display()
        )
    );
}

#[test]
fn skipping_unsupported_types() {
    let text = "void plastic base 0 0 5 .5 .5 .5 0 0\n\
        base prism1 wavy 4 dx dy dz f.cal 0 1 .1\n\
        wavy mist dim 2 d f.cal 0 0\n\
        dim polygon floor 0 0 9 0 0 0 1 0 0 0 1 0\n\
        base prism1 wavy2 4 dx dy dz f.cal 0 0\n\
        wavy2 alias base2 base\n\
        base2 sphere s 0 0 4 0 0 0 1\n";
    let e = err(text);
    assert!(
        e.starts_with("t.rad:2:1: unsupported type \"prism1\" for \"wavy\""),
        "{e}"
    );
    let l = parse_str(
        text,
        "t.rad",
        &LoadOptions {
            skip_unsupported: true,
            ..LoadOptions::default()
        },
    )
    .unwrap();
    assert_eq!(names(&l.scene), ["base", "floor", "base2", "s"]);
    assert_eq!(modifier_name(&l.scene, 1), Some("base"));
    assert_eq!(modifier_name(&l.scene, 2), Some("base"));
    assert_eq!(
        l.warnings,
        [
            "skipped 2 primitives of unsupported type \"prism1\"",
            "skipped 1 primitive of unsupported type \"mist\""
        ]
    );
}

#[test]
fn shell_commands_are_read_in_the_files_directory() {
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("ball.txt"), BALL).unwrap();
    let main = dir.path().join("main.rad");
    std::fs::write(&main, "!cat ball.txt\n").unwrap();
    let l = load_files(&[&main], &opts()).unwrap();
    assert_eq!(names(&l.scene), ["red", "ball"]);
    assert_eq!(l.scene.primitives[1].span.to_string(), "!cat ball.txt:2:1");
    assert!(l.warnings.is_empty());
    std::fs::write(&main, "!cat ball.txt; echo careful >&2\n").unwrap();
    let l = load_files(&[&main], &opts()).unwrap();
    assert_eq!(
        l.warnings,
        [format!(
            "{}:1:1: !cat ball.txt; echo careful >&2: careful",
            main.display()
        )]
    );
    let e = parse_str_with("!cat x\n", "t.rad", &opts(), CommandPolicy::InProcessOnly);
    assert_eq!(
        e.unwrap_err().to_string(),
        "t.rad:1:1: inline command \"!cat x\" is not allowed here"
    );
    let text = "void plastic m 0 0 5 1 1 1 0 0\n!genbox m b 1 1 1\n";
    let e = parse_str_with(text, "t.rad", &opts(), CommandPolicy::Refuse);
    assert_eq!(
        e.unwrap_err().to_string(),
        "t.rad:2:1: inline command \"!genbox m b 1 1 1\" is not allowed here"
    );
    assert_eq!(
        parse_str_with(text, "t.rad", &opts(), CommandPolicy::InProcessOnly)
            .unwrap()
            .scene
            .primitives
            .len(),
        7
    );
}

#[test]
fn shell_command_feeding_xform() {
    let s = parse(
        "!echo 'void plastic m 0 0 5 1 1 1 0 0 m sphere s 0 0 4 1 0 0 1' | xform -n x -t 1 2 3\n",
    );
    assert_eq!(names(&s), ["m", "x.s"]);
    assert_eq!(s.primitives[1].rargs, [2.0, 2.0, 3.0, 1.0]);
}

#[test]
fn written_text_reads_back_the_same() {
    let text = "void plastic 'my red' 0 0 5 .5 .1 .1 0 0\n\
        \"my red\" polygon p 0 0 12 0 0 0 1 0 0 1 1 0 0 1 0.1\n\
        void mirror mir 1 \"my red\" 0 3 .9 .9 .9\n\
        mir ring r 0 0 8 1e-300 2e300 3 0 0 1 0 0.3333333333333333\n\
        !genbox mir box 1 2 3 -r .1\n";
    let first = parse(text);
    let written = write_rad(&first);
    let second = parse_str(&written, "w.rad", &opts()).unwrap().scene;
    assert_eq!(first.primitives.len(), second.primitives.len());
    for (a, b) in first.primitives.iter().zip(&second.primitives) {
        assert_eq!(
            (&a.ptype, &a.name, a.modifier),
            (&b.ptype, &b.name, b.modifier)
        );
        assert_eq!(
            (&a.sargs, &a.iargs, &a.rargs),
            (&b.sargs, &b.iargs, &b.rargs)
        );
    }
}

#[test]
fn skipping_never_changes_a_light_source() {
    let skip = LoadOptions {
        skip_unsupported: true,
        ..LoadOptions::default()
    };
    let light = "void mist haze 0 0 0\nhaze light lamp 0 0 3 1 1 1\n";
    let e = parse_str(light, "t.rad", &skip).unwrap_err().to_string();
    assert_eq!(
        e,
        "t.rad:2:1: light \"lamp\" depends on mist \"haze\", which radfarm does not render: \
         --skip-unsupported never changes a light source"
    );
    let surface = "void light lamp 0 0 3 1 1 1\nlamp prism1 bend 4 a b c d\n0\n0\n\
                   void plastic grey 0 0 5 .5 .5 .5 0 0\n\
                   bend sphere bulb 0 0 4 0 0 0 1\ngrey sphere ball 0 0 4 3 0 0 1\n";
    let e = parse_str(surface, "t.rad", &skip).unwrap_err().to_string();
    assert_eq!(
        e,
        "t.rad:6:1: sphere \"bulb\" depends on prism1 \"bend\", which radfarm does not \
         render: --skip-unsupported never changes a light source"
    );
    let unlit = "void plastic grey 0 0 5 .5 .5 .5 0 0\ngrey prism1 bend 4 a b c d\n0\n0\n\
                 bend sphere ball 0 0 4 3 0 0 1\n";
    let l = parse_str(unlit, "t.rad", &skip).unwrap();
    assert_eq!(names(&l.scene), ["grey", "ball"]);
    assert_eq!(
        l.warnings,
        ["skipped 1 primitive of unsupported type \"prism1\""]
    );
}
