//! Text patterns against Radiance's own: each case is a text primitive
//! modifying a glow (or, for mixtext, choosing between two glows of
//! different brightness) on a big polygon at z = 0, traced by `rtrace`
//! with rays straight down at a jittered grid of points over the text, so
//! the hit point is the grid point exactly. radfarm's
//! [`TextPattern::inside`] must give rtrace's answer at every point but
//! those within 1e-6 of a glyph edge (counted and reported), and
//! [`TextPattern::value`] rtrace's colour (to 1e-6) wherever they agree.
//! Needs the
//! peer programs and `../shared/radiance-tests/helvet.fnt`.

use super::*;
use glam::DVec3;
use std::io::Write as _;
use std::path::{Path, PathBuf};
use std::process::{Command, Stdio};
use std::sync::Arc;

/// The text file the file cases read: indents (which end proportional
/// runs), a tab (not in the font: no room), characters with no vertex
/// (`{`, `}`, `~`: spaces), an empty line.
const TEXT_FILE: &str = "Radiance text\n   indented, {braces} ~\n\
                         Tab\there  two  spaces    four\n\n0123456789 !@#$%^&*() WMi\n";

/// One case: the pattern primitive (named `pat`, modifier of the glow
/// `g`, or mixtext choosing `g2` or `g1`) and how
/// rtrace's red channel says "inside".
struct Case {
    name: &'static str,
    pattern: &'static str,
    inside_above: f64,
}

const CASES: &[Case] = &[
    Case {
        name: "brighttext, one line, fixed spacing",
        pattern: "void brighttext pat\n5 helvet.fnt . Hello, World! {x}\n0\n\
                  11 0 1 0  0.1 0 0  0 -0.1 0  1 0.2\n",
        inside_above: 0.6,
    },
    Case {
        name: "brighttext, text file, proportional, sheared and rotated frame",
        pattern: "void brighttext pat\n2 helvet.fnt lines.txt\n0\n\
                  12 0.3 0.2 0  0.08 0.03 0  0.02 -0.1 0  1 0.2  0.2\n",
        inside_above: 0.6,
    },
    Case {
        name: "brighttext, text file, squeezed, frame out of the plane",
        pattern: "void brighttext pat\n2 helvet.fnt lines.txt\n0\n\
                  12 0 0 0.5  0.1 0 0.05  0 -0.1 0.03  1 0.2  -0.15\n",
        inside_above: 0.6,
    },
    Case {
        name: "brighttext, text file, spacing 0 (mean-width cells, fixed steps)",
        pattern: "void brighttext pat\n2 helvet.fnt lines.txt\n0\n\
                  12 0 0 0  0.1 0 0  0 -0.1 0  1 0.2  0\n",
        inside_above: 0.6,
    },
    Case {
        name: "colortext, text file, proportional 0.5",
        pattern: "void colortext pat\n2 helvet.fnt lines.txt\n0\n\
                  16 0 0 0  0.07 0 0  0 -0.12 0  1 0 0  0 0 1  0.5\n",
        inside_above: 0.5,
    },
    Case {
        name: "colortext, one line, fixed, rotated 30 degrees",
        pattern: "void colortext pat\n5 helvet.fnt . Rotated text 42\n0\n\
                  15 0 0 0  0.0866 0.05 0  0.05 -0.0866 0  1 0 0  0 0 1\n",
        inside_above: 0.5,
    },
    Case {
        name: "mixtext, one line, fixed, glows of 2 and 1",
        pattern: "void mixtext pat\n6 g2 g1 helvet.fnt . Mix Text\n0\n\
                  9 0 0 0  0.1 0 0  0 -0.1 0\n",
        inside_above: 1.5,
    },
    Case {
        name: "mixtext, text file, squeezed -0.3",
        pattern: "void mixtext pat\n4 g2 g1 helvet.fnt lines.txt\n0\n\
                  10 0 0 0  0.1 0 0  0 -0.1 0  -0.3\n",
        inside_above: 1.5,
    },
];

/// The scene around a case's pattern.
fn scene(c: &Case) -> String {
    let surface_mod = if c.pattern.contains("mixtext") {
        "void glow g2\n0\n0\n4 2 2 2 0\nvoid glow g1\n0\n0\n4 1 1 1 0\n"
    } else {
        ""
    };
    let glow = if c.pattern.contains("mixtext") {
        ""
    } else {
        "pat glow g\n0\n0\n4 1 1 1 0\n"
    };
    let surf = if glow.is_empty() { "pat" } else { "g" };
    format!(
        "{surface_mod}{}{glow}{surf} polygon floor\n0\n0\n12 -50 -50 0 50 -50 0 50 50 0 -50 50 0\n",
        c.pattern
    )
}

/// The text's frame: its origin and the `R` and `D` vectors.
type Frame = [DVec3; 3];

/// The point `u` cells along `R` and `v` lines along `D` from the origin,
/// dropped onto z = 0.
fn at(f: &Frame, u: f64, v: f64) -> DVec3 {
    let p = f[0] + u * f[1] + v * f[2];
    DVec3::new(p.x, p.y, 0.0)
}

/// A jittered grid of `nu` by `nv` points over `[u0, u1] x [v0, v1]` of
/// the frame.
fn grid(f: &Frame, [u0, v0, u1, v1]: [f64; 4], nu: usize, nv: usize) -> Vec<DVec3> {
    let mut pts = Vec::with_capacity(nu * nv);
    for j in 0..nv {
        for i in 0..nu {
            // Golden-ratio jitter, so no point sits on a grid line of the font.
            let k = (j * nu + i) as f64;
            let ju = (k * 0.618_033_988_749_895).fract();
            let jv = (k * 0.754_877_666_246_693).fract();
            let u = u0 + (u1 - u0) * (i as f64 + ju) / nu as f64;
            let v = v0 + (v1 - v0) * (j as f64 + jv) / nv as f64;
            pts.push(at(f, u, v));
        }
    }
    pts
}

/// About 2400 points over where the text is: the box, in the frame, of
/// the points of a coarse search that `pat` has inside, padded a little.
fn text_grid(pat: &TextPattern, f: &Frame) -> Vec<DVec3> {
    let mut b = [f64::MAX, f64::MAX, f64::MIN, f64::MIN];
    for j in 0..160 {
        for i in 0..800 {
            let (u, v) = (-1.0 + i as f64 / 20.0, -1.0 + j as f64 / 20.0);
            if pat.inside(at(f, u, v)) {
                b = [b[0].min(u), b[1].min(v), b[2].max(u), b[3].max(v)];
            }
        }
    }
    let lines = (b[3] - b[1]).ceil().max(1.0);
    let (nv, nu) = (10 * lines as usize, 2400 / (10 * lines as usize));
    grid(
        f,
        [b[0] - 0.2, b[1] - 0.05, b[2] + 0.2, b[3] + 0.05],
        nu,
        nv,
    )
}
/// rtrace's colours for rays straight down onto `pts`.
fn rtrace(bin: &Path, dir: &Path, raypath: &str, pts: &[DVec3]) -> Vec<DVec3> {
    let run = |prog: &str, args: &[&str], input: Option<String>| {
        let mut child = Command::new(bin.join(prog))
            .args(args)
            .current_dir(dir)
            .env("RAYPATH", raypath)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        let mut stdin = child.stdin.take().unwrap();
        if let Some(text) = input {
            stdin.write_all(text.as_bytes()).unwrap();
        }
        drop(stdin);
        let out = child.wait_with_output().unwrap();
        assert!(
            out.status.success(),
            "{prog}: {}",
            String::from_utf8_lossy(&out.stderr)
        );
        out.stdout
    };
    let oct = run("oconv", &["s.rad"], None);
    std::fs::write(dir.join("s.oct"), oct).unwrap();
    let rays: String = pts
        .iter()
        .map(|p| format!("{:.17e} {:.17e} 1 0 0 -1\n", p.x, p.y))
        .collect();
    let out = run("rtrace", &["-h", "-ov", "-ab", "0", "s.oct"], Some(rays));
    String::from_utf8(out)
        .unwrap()
        .lines()
        .map(|l| {
            let v: Vec<f64> = l.split_whitespace().map(|w| w.parse().unwrap()).collect();
            DVec3::new(v[0], v[1], v[2])
        })
        .collect()
}

/// radfarm's pattern for the case, from the primitive's words (the scene
/// loader refuses the text types until the pattern framework takes them).
fn radfarm_pattern(c: &Case, fonts: &Path) -> Result<(TextPattern, Frame), TextError> {
    let mut w = c.pattern.split_whitespace();
    let mut next = || w.next().unwrap();
    let (_, ptype, name) = (next(), next(), next());
    let site = Site {
        at: Span {
            file: Arc::from("s.rad"),
            line: 1,
            col: 1,
        },
        ptype: PrimType::from_name(ptype).unwrap(),
        name: name.into(),
    };
    let ns: usize = next().parse().unwrap();
    let sargs: Vec<String> = (0..ns).map(|_| next().to_string()).collect();
    assert_eq!(next(), "0");
    let nr: usize = next().parse().unwrap();
    let rargs: Vec<f64> = (0..nr).map(|_| next().parse().unwrap()).collect();
    let args = TextArgs::parse(&site, &sargs)?;
    let text = std::fs::read_to_string(fonts.join(&args.font_file)).unwrap();
    let font = Arc::new(Font::parse(&text, &args.font_file).unwrap());
    let lines = match &args.text {
        TextSource::Line(l) => vec![l.as_bytes().to_vec()],
        TextSource::File(_) => text_file_lines(TEXT_FILE.as_bytes()),
    };
    let v = |k: usize| DVec3::new(rargs[k], rargs[k + 1], rargs[k + 2]);
    let pat = TextPattern::new(&site, &args, font, lines, &rargs)?;
    Ok((pat, [v(0), v(3), v(6)]))
}

/// The glow's colour the pattern gives: brighttext's and colortext's
/// factors on white, or the glow (`g2` of 2, `g1` of 1) mixtext picks.
fn colour(v: TextValue) -> DVec3 {
    match v {
        TextValue::Bright(b) => DVec3::splat(b),
        TextValue::Color(c) => c,
        TextValue::Modifier(Some("g2")) => DVec3::splat(2.0),
        TextValue::Modifier(Some("g1")) => DVec3::splat(1.0),
        TextValue::Modifier(m) => panic!("modifier {m:?}"),
    }
}

/// Whether `inside` changes within 1e-6 of `p` (16 directions in the plane).
fn near_edge(pat: &TextPattern, p: DVec3) -> bool {
    let here = pat.inside(p);
    (0..16).any(|k| {
        let a = k as f64 * std::f64::consts::PI / 8.0;
        pat.inside(p + 1e-6 * DVec3::new(a.cos(), a.sin(), 0.0)) != here
    })
}

#[test]
fn inside_agrees_with_rtrace() {
    let Some(bin) = crate::testkit::peer::radiance_bin() else {
        return;
    };
    let lib = bin.parent().unwrap().join("lib");
    let fonts: PathBuf = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/radiance-tests");
    let raypath = format!(".:{}:{}", lib.display(), fonts.display());
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("lines.txt"), TEXT_FILE).unwrap();
    let mut report = Vec::new();
    for c in CASES {
        std::fs::write(dir.path().join("s.rad"), scene(c)).unwrap();
        let (pat, frame) = radfarm_pattern(c, &fonts).unwrap();
        let pts = text_grid(&pat, &frame);
        let peer = rtrace(&bin, dir.path(), &raypath, &pts);
        assert_eq!(peer.len(), pts.len(), "{}: rtrace's output", c.name);
        let (mut fore, mut edge) = (0, 0);
        for (p, v) in pts.iter().zip(&peer) {
            let theirs = v.x > c.inside_above;
            fore += usize::from(theirs);
            if pat.inside(*p) == theirs {
                let want = colour(pat.value(*p));
                assert!(
                    (*v - want).abs().max_element() < 1e-6,
                    "{}: at {p}, rtrace {v}, radfarm {want}",
                    c.name
                );
            } else {
                assert!(
                    near_edge(&pat, *p),
                    "{}: at {p}, rtrace says inside = {theirs}",
                    c.name
                );
                edge += 1;
            }
        }
        // A case whose text rtrace never (or always) draws tests nothing.
        assert!(
            fore * 20 > pts.len() && fore * 20 < pts.len() * 19,
            "{}: {fore} of {} inside",
            c.name,
            pts.len()
        );
        report.push(format!(
            "{}: {} points, {fore} inside, {edge} edge mismatches",
            c.name,
            pts.len()
        ));
    }
    eprintln!("{}", report.join("\n"));
}

/// Text primitives rtrace refuses, what it says, and the error radfarm
/// gives for them (the rest of its text is in pattern_tests).
const REFUSED: &[(&str, &str, &str)] = &[
    (
        "void brighttext pat 2 helvet.fnt . 0 10 0 0 0 1 0 0 0 -1 0 1",
        "bad # arguments",
        "wrong number of real arguments",
    ),
    (
        "void brighttext pat 1 helvet.fnt 0 11 0 0 0 1 0 0 0 -1 0 1 0",
        "bad # arguments",
        "wrong number of string arguments",
    ),
    (
        "void colortext pat 3 helvet.fnt . A 0 14 0 0 0 1 0 0 0 -1 0 1 1 1 0 0",
        "bad # arguments",
        "wrong number of real arguments",
    ),
    (
        "void mixtext pat 3 g g helvet.fnt 0 9 0 0 0 1 0 0 0 -1 0",
        "bad # arguments",
        "wrong number of string arguments",
    ),
    (
        "void mixtext pat 4 g g helvet.fnt . 0 8 0 0 0 1 0 0 0 -1",
        "bad # arguments",
        "wrong number of real arguments",
    ),
    (
        "void brighttext pat 3 helvet.fnt . A 0 11 0 0 0 1 0 0 -2 0 0 1 0",
        "illegal motion vector",
        "illegal motion vector",
    ),
];

#[test]
fn argument_errors_are_rtraces() {
    let Some(bin) = crate::testkit::peer::radiance_bin() else {
        return;
    };
    let lib = bin.parent().unwrap().join("lib");
    let fonts: PathBuf = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/radiance-tests");
    let raypath = format!(".:{}:{}", lib.display(), fonts.display());
    let dir = tempfile::tempdir().unwrap();
    for &(pattern, theirs, ours) in REFUSED {
        let glow = if pattern.contains("mixtext") {
            ""
        } else {
            "pat glow gp 0 0 4 1 1 1 0\n"
        };
        let surf = if glow.is_empty() { "pat" } else { "gp" };
        let scene = format!(
            "void glow g 0 0 4 1 1 1 0\n{pattern}\n{glow}{surf} polygon p 0 0 12 -9 -9 0 9 -9 0 9 9 0 -9 9 0\n"
        );
        std::fs::write(dir.path().join("e.rad"), scene).unwrap();
        let oct = Command::new(bin.join("oconv"))
            .arg("e.rad")
            .current_dir(dir.path())
            .output()
            .unwrap();
        assert!(oct.status.success(), "{pattern}: oconv refuses it");
        std::fs::write(dir.path().join("e.oct"), oct.stdout).unwrap();
        let mut child = Command::new(bin.join("rtrace"))
            .args(["-h", "-ov", "e.oct"])
            .current_dir(dir.path())
            .env("RAYPATH", &raypath)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        child
            .stdin
            .take()
            .unwrap()
            .write_all(b"0.05 -0.05 1 0 0 -1\n")
            .unwrap();
        let out = child.wait_with_output().unwrap();
        let stderr = String::from_utf8_lossy(&out.stderr);
        assert!(
            !out.status.success() && stderr.contains(theirs),
            "{pattern}: rtrace says {stderr}"
        );
        let case = Case {
            name: "refused",
            pattern,
            inside_above: 0.0,
        };
        let Err(e) = radfarm_pattern(&case, &fonts) else {
            panic!("{pattern}: radfarm accepts it");
        };
        let msg = e.to_string();
        assert!(msg.contains(ours), "{pattern}: radfarm says {msg}");
    }
}
