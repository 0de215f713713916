//! Data files and pictures against Radiance's own `rtrace`: a `glow`
//! polygon at z = 0 modified by a `brightdata` (or `colorpict`) pattern
//! whose coordinates are expressions of Px and Py, traced straight down at
//! chosen points inside and outside the grid. rtrace's value is Radiance's
//! `datavalue` at the hit point rtrace reports, rounded to a float colour,
//! so [`DataArray::value`] and [`Picture::value`] there must agree to
//! 1e-6 relative. Needs the peer programs.

use super::*;
use std::path::Path;
use std::process::{Command, Stdio};

/// rtrace's value (first channel or all three) and hit point for a ray
/// straight down at each (x, y), for a scene whose pattern is `pattern`
/// (with its arguments) named `d`.
fn trace(bin: &Path, dir: &Path, pattern: &str, xy: &[(f64, f64)]) -> Vec<([f64; 3], [f64; 3])> {
    let scene = format!(
        "{pattern}\nd glow g\n0\n0\n4 1 1 1 0\n\
         g polygon p\n0\n0\n12 -1e10 -1e10 0  1e10 -1e10 0  1e10 1e10 0  -1e10 1e10 0\n"
    );
    std::fs::write(dir.join("s.rad"), scene).unwrap();
    let oct = Command::new(bin.join("oconv"))
        .arg("s.rad")
        .current_dir(dir)
        .output()
        .unwrap();
    assert!(
        oct.status.success(),
        "oconv: {}",
        String::from_utf8_lossy(&oct.stderr)
    );
    std::fs::write(dir.join("s.oct"), &oct.stdout).unwrap();
    let rays: String = xy
        .iter()
        .map(|(x, y)| format!("{x:e} {y:e} 1 0 0 -1\n"))
        .collect();
    let lib = bin.parent().unwrap().join("lib");
    let mut child = Command::new(bin.join("rtrace"))
        .args(["-h", "-ab", "0", "-fad", "-ovp", "s.oct"])
        .env("RAYPATH", format!(".:{}", lib.display()))
        .current_dir(dir)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .stderr(Stdio::piped())
        .spawn()
        .unwrap();
    use std::io::Write as _;
    child
        .stdin
        .take()
        .unwrap()
        .write_all(rays.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(
        out.status.success(),
        "rtrace: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let d: Vec<f64> = out
        .stdout
        .chunks_exact(8)
        .map(|b| f64::from_ne_bytes(b.try_into().unwrap()))
        .collect();
    assert_eq!(d.len(), 6 * xy.len(), "rtrace gave {} numbers", d.len());
    d.chunks(6)
        .map(|c| ([c[0], c[1], c[2]], [c[3], c[4], c[5]]))
        .collect()
}

/// 64 points: a spread over [-4, 6]^2 (inside and around the grids), and
/// some far away.
fn points() -> Vec<(f64, f64)> {
    let mut v: Vec<(f64, f64)> = (0..56)
        .map(|k| {
            let k = f64::from(k);
            (
                -4.0 + (k * 0.618_034).fract() * 10.0,
                -4.0 + (k * 0.414_214).fract() * 10.0,
            )
        })
        .collect();
    v.extend([
        (0.0, 0.0),
        (2.0, 1.0),
        (-30.0, 2.5),
        (1.5, 40.0),
        (1e3, -1e3),
        (-2e4, 0.5),
        (3e9, 1.0),
        (1.0, -5e9),
    ]);
    v
}

/// Asserts `got` is `want` rounded to a float, to 1e-6 relative; returns
/// the relative difference.
fn agree(got: f64, want: f64, what: &str) -> f64 {
    let want = f64::from(want as f32);
    let rel = (got - want).abs() / want.abs().max(1e-30);
    assert!(rel <= 1e-6, "{what}: rtrace {got}, radfarm {want}");
    rel
}

/// Data files: their text, and the coordinate expressions of P.
const DATA: &[(&str, &str, &str)] = &[
    ("d1.dat", "1\n0 2 5\n1 -2 5 0.25 3\n", "Px"),
    (
        "d2.dat",
        "2\n3 -1 5\n0 0 4 -1 0.5 1 2.5\n\
         1 2 3 4  -1 0 2 7  5 5 1 0.5  9 3 2 1  0.1 0.2 0.3 0.4\n",
        "Px Py",
    ),
    (
        "d3.dat",
        "3 # three\n0 4 3\n0 0 3 5 1 -2\n-1 1 2\n\
         1 2 3 4 5 6  7 8 9 10 11 12  13 14 15 16 17 18\n",
        "Px Py Px+Py",
    ),
    (
        "d5.dat",
        "5\n0 1 2\n0 1 2\n0 0 2 0 3\n1 0 2\n0 2 3\n",
        "Px Py Px*Py 0.25*Px+Py 1.5",
    ),
];

#[test]
fn data_values_agree_with_rtrace() {
    let Some(bin) = crate::testkit::peer::radiance_bin() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let tests = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/radiance-tests");
    let mut files: Vec<(String, String, &str)> = DATA
        .iter()
        .map(|&(name, text, coords)| {
            let mut text = text.to_string();
            if name == "d5.dat" {
                // 48 values of a smooth, signed function.
                text.extend((0..48).map(|k| format!("{} ", (f64::from(k) * 0.7).sin())));
            }
            std::fs::write(dir.path().join(name), &text).unwrap();
            (dir.path().join(name).display().to_string(), text, coords)
        })
        .collect();
    // Radiance's own: a decreasing grid with negative values, and a fixture.
    for name in ["glass_illR.dat", "rect_fixture.dat"] {
        let p = tests.join(name);
        let text = std::fs::read_to_string(&p).unwrap();
        let coords = if name == "rect_fixture.dat" {
            "Px*20+45 Py*20+45"
        } else {
            "Px*0.3+0.5 Py"
        };
        files.push((p.display().to_string(), text, coords));
    }
    let xy = points();
    let mut worst = 0f64;
    for (file, text, coords) in &files {
        let a = DataArray::parse(text, file).unwrap();
        let nd = a.nd();
        let pattern = format!("void brightdata d\n{} noop {file} . {coords}\n0\n0", 3 + nd);
        for ((v, p), _) in trace(&bin, dir.path(), &pattern, &xy).iter().zip(&xy) {
            let (x, y) = (p[0], p[1]);
            let pt: Vec<f64> = coords
                .split(' ')
                .map(|e| match e {
                    "Px" => x,
                    "Py" => y,
                    "Px+Py" => x + y,
                    "Px*Py" => x * y,
                    "0.25*Px+Py" => 0.25 * x + y,
                    "1.5" => 1.5,
                    "Px*20+45" => x * 20.0 + 45.0,
                    "Py*20+45" => y * 20.0 + 45.0,
                    "Px*0.3+0.5" => x * 0.3 + 0.5,
                    other => panic!("no expression {other}"),
                })
                .collect();
            worst = worst.max(agree(v[0], a.value(&pt), &format!("{file} at {pt:?}")));
        }
    }
    eprintln!(
        "data: {} files at {} points, worst {worst:e}",
        files.len(),
        xy.len()
    );
}

/// A small picture written as Radiance lays one out: `res` its resolution
/// line, then flat scanlines in that order, each pixel's RGBE a fixed
/// function of its (x, y) (x from the left, y from the bottom).
pub(super) fn write_pict(path: &Path, header: &str, res: &str, w: usize, h: usize) {
    let mut bytes = format!("#?RADIANCE\n{header}\n{res}\n").into_bytes();
    let words: Vec<&str> = res.split_whitespace().collect();
    let (major, minor) = (words[0], words[2]);
    let run = |axis: &str, n: usize| -> Vec<usize> {
        if axis.starts_with('-') {
            (0..n).rev().collect()
        } else {
            (0..n).collect()
        }
    };
    let len = |axis: &str| if axis.ends_with('X') { w } else { h };
    for i in run(major, len(major)) {
        for j in run(minor, len(minor)) {
            let (x, y) = if major.ends_with('Y') { (j, i) } else { (i, j) };
            bytes.extend([
                (40 + 13 * x + 7 * y) as u8,
                (200 - 9 * y) as u8,
                (30 + x * y) as u8,
                129,
            ]);
        }
    }
    std::fs::write(path, bytes).unwrap();
}

#[test]
fn picture_values_agree_with_rtrace() {
    let Some(bin) = crate::testkit::peer::radiance_bin() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let tests = Path::new(env!("CARGO_MANIFEST_DIR")).join("../shared/radiance-tests");
    let mut picts = vec![
        (tests.join("flower.hdr"), 0.12),
        (tests.join("vase.hdr"), 0.12),
    ];
    // Made here: scanline orders, pixel aspects, wide and tall.
    let made = [
        ("a.hdr", "FORMAT=32-bit_rle_rgbe\n", "-Y 3 +X 5"),
        (
            "b.pic",
            "PIXASPECT=2\nFORMAT=32-bit_rle_rgbe\n",
            "+Y 3 -X 5",
        ),
        ("c.hdr", "PIXASPECT=0.5\nPIXASPECT=0.8\n", "+X 4 +Y 6"),
        ("d.hdr", "", "-X 6 -Y 2"),
    ];
    for (name, header, res) in made {
        let p = dir.path().join(name);
        let dims: Vec<usize> = res
            .split_whitespace()
            .filter_map(|s| s.parse().ok())
            .collect();
        let (w, h) = if res.split_whitespace().next().unwrap().ends_with('Y') {
            (dims[1], dims[0])
        } else {
            (dims[0], dims[1])
        };
        write_pict(&p, header, res, w, h);
        picts.push((p, 0.5));
    }
    let xy = points();
    let mut worst = 0f64;
    for (path, scale) in &picts {
        let pic = read_pict(path).unwrap();
        let pattern = format!(
            "void colorpict d\n7 noop noop noop {} . Px*{scale} Py*{scale}\n0\n0",
            path.display()
        );
        for (v, p) in trace(&bin, dir.path(), &pattern, &xy) {
            let (x, y) = (p[0] * scale, p[1] * scale);
            for (c, &got) in v.iter().enumerate() {
                let what = format!("{} channel {c} at ({x}, {y})", path.display());
                worst = worst.max(agree(got, pic.value(c, x, y), &what));
            }
        }
    }
    eprintln!(
        "pictures: {} at {} points, worst {worst:e}",
        picts.len(),
        xy.len()
    );
}

/// Every `.dat` file of Radiance's library and test suite: radfarm reads
/// it as a data array exactly when rtrace's `brightdata` does (the library
/// also holds tables and ray samples that are no data arrays).
#[test]
fn data_files_are_read_as_rtrace_reads_them() {
    let Some(bin) = crate::testkit::peer::radiance_bin() else {
        return;
    };
    let dir = tempfile::tempdir().unwrap();
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut files = Vec::new();
    for d in [bin.join("../lib"), root.join("../shared/radiance-tests")] {
        for e in std::fs::read_dir(&d).unwrap() {
            let p = e.unwrap().path();
            if p.extension().is_some_and(|x| x == "dat") {
                files.push(p);
            }
        }
    }
    files.sort();
    let mut report = Vec::new();
    for p in &files {
        let ours = DataArray::read(p);
        let scene = format!(
            "void brightdata d\n8 noop {} . Px Py Px Py Px\n0\n0\nd glow g\n0\n0\n4 1 1 1 0\n\
             g polygon q\n0\n0\n12 -9 -9 0  9 -9 0  9 9 0  -9 9 0\n",
            p.display()
        );
        std::fs::write(dir.path().join("s.rad"), scene).unwrap();
        let oct = Command::new(bin.join("oconv"))
            .arg("s.rad")
            .current_dir(dir.path())
            .output()
            .unwrap();
        std::fs::write(dir.path().join("s.oct"), &oct.stdout).unwrap();
        let mut child = Command::new(bin.join("rtrace"))
            .args(["-h", "-ab", "0", "s.oct"])
            .env("RAYPATH", format!(".:{}", bin.join("../lib").display()))
            .current_dir(dir.path())
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::piped())
            .spawn()
            .unwrap();
        use std::io::Write as _;
        child
            .stdin
            .take()
            .unwrap()
            .write_all(b"0.5 0.5 1 0 0 -1\n")
            .unwrap();
        let out = child.wait_with_output().unwrap();
        let theirs = out.status.success();
        assert_eq!(
            ours.is_ok(),
            theirs,
            "{}: radfarm {:?}, rtrace {}",
            p.display(),
            ours.as_ref().err().map(|e| e.to_string()),
            String::from_utf8_lossy(&out.stderr)
        );
        report.push(format!(
            "{} {}",
            p.file_name().unwrap().to_string_lossy(),
            theirs
        ));
    }
    assert!(files.len() >= 10, "only {} data files", files.len());
    eprintln!("data files read alike: {}", report.join(", "));
}
