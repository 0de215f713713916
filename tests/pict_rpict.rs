//! Our sampling rule against Radiance's own rpict. The scene is made of
//! `glow` surfaces without a source radius, so every ray rpict traces is a
//! primary ray and its ray count is the number of pixels it traced. rtrace
//! gives the value of every pixel at its centre (`-pj 0`), our
//! [`PixelSource`] looks them up, and then our render must trace as many
//! pixels as rpict and interpolate the same image.
//!
//! Needs Radiance's programs: `../shared/tools/radiance-peer` installs them
//! into `target/radiance`; without `../shared` the test says it is skipped.

mod common;
use common::radiance_bin;

use radfarm::color::Color;
use radfarm::pict::{render_image, scanbars, PictParams, PixelSource};
use std::path::Path;
use std::process::{Command, Stdio};

const SCENE: &str = "
void glow red 0 0 4 0.9 0.1 0.1 0
void glow blue 0 0 4 0.1 0.2 0.8 0
void glow white 0 0 4 5 5 5 0
void glow wall 0 0 4 0.3 0.35 0.3 0
wall polygon back 0 0 12  -40 30 -40  40 30 -40  40 30 40  -40 30 40
red sphere ball 0 0 4  -2 12 1 3
blue polygon slab 0 0 12  0 10 -6  6 10 -2  6 10 3  1 10 0
white sphere dot1 0 0 4  3 10 4 0.02
white sphere dot2 0 0 4  -5 11 -4 0.03
";

const VIEW: [&str; 12] = [
    "-vtv", "-vp", "0", "0", "0", "-vd", "0", "1", "0", "-vh", "60", "-vv",
];

fn run(bin: &Path, prog: &str, args: &[&str], input: Option<&[u8]>) -> (Vec<u8>, String) {
    let lib = bin.parent().unwrap().join("lib");
    let mut child = Command::new(bin.join(prog))
        .args(args)
        .env("RAYPATH", format!(".:{}", lib.display()))
        .env("LD_LIBRARY_PATH", &lib)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap_or_else(|e| panic!("{prog}: {e}"));
    let mut stdin = child.stdin.take().unwrap();
    let data = input.map(<[u8]>::to_vec);
    let writer = std::thread::spawn(move || {
        use std::io::Write;
        if let Some(d) = data {
            stdin.write_all(&d).unwrap();
        }
    });
    let out = child.wait_with_output().unwrap();
    writer.join().unwrap();
    let err = String::from_utf8_lossy(&out.stderr).into_owned();
    assert!(out.status.success(), "{prog} {args:?}: {err}");
    (out.stdout, err)
}

/// Whitespace-separated triples of numbers, in scanline order (top first).
fn triples(text: &[u8]) -> Vec<Color> {
    let v: Vec<f64> = String::from_utf8_lossy(text)
        .split_whitespace()
        .map(|t| t.parse().unwrap())
        .collect();
    v.chunks(3).map(|c| Color::new(c[0], c[1], c[2])).collect()
}

/// Pixel values looked up in rtrace's output.
struct Table {
    width: u32,
    height: u32,
    values: Vec<Color>,
}

impl PixelSource for Table {
    fn trace(&self, x: u32, y: u32) -> Color {
        self.values[((self.height - 1 - y) * self.width + x) as usize]
    }
}

#[test]
fn sampling_matches_rpict() {
    let Some(bin) = radiance_bin() else {
        eprintln!("skipped: ../shared (Radiance's programs) not found");
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let rad = dir.path().join("scene.rad");
    std::fs::write(&rad, SCENE).unwrap();
    let (oct, _) = run(&bin, "oconv", &[rad.to_str().unwrap()], None);
    let octf = dir.path().join("scene.oct");
    std::fs::write(&octf, oct).unwrap();
    let octs = octf.to_str().unwrap();
    // Sizes include widths where rpict reads one entry past its density
    // array (41 at -ps 4, 53 at -ps 8), one-pixel-wide and one-row images,
    // -ps 1 and -ps 16.
    let cases = [
        (37, 29, 4, 0.05),
        (64, 48, 2, 0.1),
        (53, 40, 6, 0.05),
        (100, 75, 8, 0.02),
        (41, 31, 4, 0.05),
        (53, 23, 8, 0.05),
        (17, 9, 1, 0.05),
        (2, 2, 3, 0.05),
        (1, 5, 4, 0.05),
        (7, 1, 4, 0.05),
        (60, 45, 16, 0.05),
        (29, 31, 3, 0.0),
        (31, 12, 5, 1.0),
    ];
    for (w, h, ps, pt) in cases {
        let (ws, hs, pss, pts) = (w.to_string(), h.to_string(), ps.to_string(), pt.to_string());
        let mut view: Vec<&str> = VIEW.to_vec();
        view.extend(["45", "-x", &ws, "-y", &hs, "-pa", "0"]);
        let (rays, _) = run(
            &bin,
            "vwrays",
            &[&["-fa", "-pj", "0"], &view[..]].concat(),
            None,
        );
        let (vals, _) = run(
            &bin,
            "rtrace",
            &["-h", "-faa", "-ov", "-ab", "0", octs],
            Some(&rays),
        );
        let table = Table {
            width: w,
            height: h,
            values: triples(&vals),
        };
        assert_eq!(table.values.len(), (w * h) as usize);
        let mut args = view.clone();
        args.extend([
            "-ps", &pss, "-pt", &pts, "-pj", "0", "-ab", "0", "-t", "1", octs,
        ]);
        let (pic, err) = run(&bin, "rpict", &args, None);
        let count: u64 = err
            .lines()
            .rev()
            .filter(|l| l.contains(" rays,"))
            .find_map(|l| l.split(" rays,").next()?.rsplit(' ').next()?.parse().ok())
            .unwrap_or_else(|| panic!("no ray count in {err}"));
        let (theirs, _) = run(&bin, "pvalue", &["-h", "-H", "-d"], Some(&pic));
        let theirs = triples(&theirs);
        let p = PictParams {
            width: w,
            height: h,
            ps,
            pt,
        };
        let (ours, stats) = render_image(&p, &table);
        eprintln!(
            "{w}x{h} -ps {ps} -pt {pt}: rpict traced {count}, we {}",
            stats.traced
        );
        // When a zig-zag start falls on pixel 0 (at -ps 1, or in a
        // one-pixel-wide image) rpict traces pixel 0 of every second base
        // line twice; the memo traces it once.
        let lines = if h > 1 { scanbars(&p).len() + 1 } else { 1 };
        let again = if ps == 1 || w == 1 {
            (lines / 2) as u64
        } else {
            0
        };
        assert_eq!(
            stats.traced + again,
            count,
            "{w}x{h} -ps {ps}: traced pixels"
        );
        for (i, t) in theirs.iter().enumerate() {
            let o = ours.pixels[i];
            for c in 0..3 {
                let (a, b) = (f64::from(o[c]), t[c]);
                assert!(
                    (a - b).abs() <= 0.01 * b.abs().max(a.abs()) + 1e-6,
                    "{w}x{h} -ps {ps}: pixel {} of row {}: ours {a}, rpict {b}",
                    i % w as usize,
                    i / w as usize
                );
            }
        }
    }
}
