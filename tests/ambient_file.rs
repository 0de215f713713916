//! `-af` ambient files: our reader and writer against each other and
//! against Radiance's own `lookamb` and `rtrace -af` (when ../shared with
//! the radiance-peer tool is present; otherwise those tests are skipped).

mod common;
use common::radiance_bin as peer_bin;

use glam::DVec3;
use radfarm::ambient::{
    read_ambient_file, write_ambient_file, AmbientError, AmbientParams, AmbientRecord,
};
use radfarm::random::RandomKey;
use std::path::PathBuf;
use std::process::Command;

/// Varied valid records: every field different, values over many scales.
fn records(n: u32) -> Vec<AmbientRecord> {
    (0..n)
        .map(|i| {
            let k = RandomKey::pixel(0, i, 0, 0);
            let g = |d: u32| k.get(d) * 2.0 - 1.0;
            let normal = DVec3::new(g(0), g(1), g(2)).normalize();
            let up = normal.any_orthonormal_vector();
            let r0 = 0.01 + k.get(3);
            AmbientRecord {
                pos: DVec3::new(g(4) * 100.0, g(5), g(6) * 1e-3),
                normal,
                up,
                level: i % 3,
                weight: 0.5f64.powi((i % 3) as i32),
                radii: [r0, r0 * (1.0 + k.get(7))],
                value: DVec3::new(k.get(8), k.get(9) * 10.0, k.get(10) * 1e-3),
                pos_gradient: [g(11), g(12) * 5.0],
                dir_gradient: [g(13), g(14)],
                corral: (k.get(15) * 4_294_967_296.0) as u32,
            }
        })
        .collect()
}

/// Whether two records agree within the file format's precision: floats
/// to 2^-30 relative, directions to 1e-4, colours to one part in 128 of
/// their largest component.
fn assert_close(a: &AmbientRecord, b: &AmbientRecord) {
    let rel = |x: f64, y: f64| (x - y).abs() <= 1e-8 * x.abs().max(1e-30) + 1e-300;
    assert!(
        a.pos
            .to_array()
            .iter()
            .zip(b.pos.to_array())
            .all(|(x, y)| rel(*x, y)),
        "{a:?}\n{b:?}"
    );
    assert!(
        a.normal.angle_between(b.normal) < 1e-4 && a.up.angle_between(b.up) < 2e-4,
        "{a:?}\n{b:?}"
    );
    assert_eq!((a.level, a.corral), (b.level, b.corral));
    assert!(rel(a.weight, b.weight));
    for (x, y) in a
        .radii
        .iter()
        .chain(&a.pos_gradient)
        .chain(&a.dir_gradient)
        .zip(b.radii.iter().chain(&b.pos_gradient).chain(&b.dir_gradient))
    {
        assert!(rel(*x, *y), "{x} {y}");
    }
    let m = a.value.max_element();
    assert!(
        (a.value - b.value).abs().max_element() <= m / 128.0,
        "{:?} {:?}",
        a.value,
        b.value
    );
}

fn tmp(name: &str) -> (tempfile::TempDir, String) {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join(name).to_str().unwrap().to_string();
    (dir, p)
}

#[test]
fn ours_to_ours_round_trip() {
    let (_d, path) = tmp("a.amb");
    let recs = records(200);
    let p = AmbientParams {
        bounces: 2,
        accuracy: 0.15,
        ..AmbientParams::for_scene(10.0)
    };
    write_ambient_file(&path, &p, "scene.rad", &recs).unwrap();
    let len = std::fs::metadata(&path).unwrap().len() as usize;
    let f = read_ambient_file(&path).unwrap();
    assert_eq!(f.records.len(), 200);
    assert_eq!(f.dropped, 0);
    assert_eq!(
        (len - 200 * 67) as u64,
        (f.header.len() + 1 + 2) as u64,
        "header, blank line, magic"
    );
    assert!(
        f.header.starts_with(
            "#?RADIANCE\nrender -av 0 0 0 -aw 0 -ab 2 -aa 0.15 -ad 512 -as 128 -ar 64 scene.rad\n"
        ),
        "{}",
        f.header
    );
    assert!(f.header.contains("\nFORMAT=Radiance_ambval\n"));
    recs.iter()
        .zip(&f.records)
        .for_each(|(a, b)| assert_close(a, b));
}

#[test]
fn truncated_last_record_is_dropped_and_bad_headers_are_errors() {
    let (_d, path) = tmp("t.amb");
    let recs = records(5);
    write_ambient_file(&path, &AmbientParams::default(), "s", &recs).unwrap();
    let data = std::fs::read(&path).unwrap();
    std::fs::write(&path, &data[..data.len() - 10]).unwrap();
    let f = read_ambient_file(&path).unwrap();
    assert_eq!((f.records.len(), f.dropped), (4, 1));
    // Only the header and magic: no records, no error.
    std::fs::write(&path, &data[..data.len() - 5 * 67]).unwrap();
    assert_eq!(read_ambient_file(&path).unwrap().records.len(), 0);
    let mut wrong_magic = data.clone();
    let at = data.len() - 5 * 67 - 2;
    wrong_magic[at..at + 2].copy_from_slice(&[0, 7]);
    std::fs::write(&path, &wrong_magic).unwrap();
    let e = read_ambient_file(&path).unwrap_err().to_string();
    assert_eq!(
        e,
        format!("bad ambient file \"{path}\": magic number 7, expected 561 or 559")
    );
    std::fs::write(&path, b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n\x02\x31").unwrap();
    let e = read_ambient_file(&path).unwrap_err().to_string();
    assert_eq!(
        e,
        format!("bad ambient file \"{path}\": format \"32-bit_rle_rgbe\" is not Radiance_ambval")
    );
    std::fs::write(&path, b"garbage").unwrap();
    assert!(matches!(
        read_ambient_file(&path),
        Err(AmbientError::BadFile { .. })
    ));
}

/// Parses `lookamb`'s text records.
fn parse_lookamb(text: &str) -> Vec<AmbientRecord> {
    text.split("\n\n")
        .filter(|b| b.contains("Position:"))
        .map(|block| {
            let field = |name: &str| -> Vec<f64> {
                let line = block.lines().find(|l| l.starts_with(name)).unwrap();
                line[name.len()..]
                    .split_whitespace()
                    .map(|w| w.parse().unwrap())
                    .collect()
            };
            let v3 = |v: Vec<f64>| DVec3::new(v[0], v[1], v[2]);
            let lw = field("Lvl,Wt,UVrad:");
            let corral_line = block.lines().find(|l| l.starts_with("Corral:")).unwrap();
            AmbientRecord {
                pos: v3(field("Position:")),
                normal: v3(field("Normal:")),
                up: v3(field("Uvector:")),
                level: lw[0] as u32,
                weight: lw[1],
                radii: [lw[2], lw[3]],
                value: v3(field("Value:")),
                pos_gradient: field("Pos.Grad:").try_into().unwrap(),
                dir_gradient: field("Dir.Grad:").try_into().unwrap(),
                corral: u32::from_str_radix(corral_line["Corral:".len()..].trim(), 16).unwrap(),
            }
        })
        .collect()
}

/// Agreement with lookamb's printout (6 decimals, values to 7 digits).
fn assert_printed(ours: &AmbientRecord, printed: &AmbientRecord) {
    let near = |a: f64, b: f64, tol: f64| (a - b).abs() <= tol * (1.0 + a.abs());
    let (a, b) = (ours, printed);
    for (x, y) in a
        .pos
        .to_array()
        .iter()
        .chain(&a.normal.to_array())
        .chain(&a.up.to_array())
        .zip(
            b.pos
                .to_array()
                .iter()
                .chain(&b.normal.to_array())
                .chain(&b.up.to_array()),
        )
    {
        assert!(near(*x, *y, 2e-4), "{a:?}\n{b:?}");
    }
    assert_eq!((a.level, a.corral), (b.level, b.corral));
    for (x, y) in [a.weight, a.radii[0], a.radii[1]]
        .iter()
        .chain(&a.pos_gradient)
        .chain(&a.dir_gradient)
        .zip(
            [b.weight, b.radii[0], b.radii[1]]
                .iter()
                .chain(&b.pos_gradient)
                .chain(&b.dir_gradient),
        )
    {
        assert!(near(*x, *y, 2e-6), "{a:?}\n{b:?}");
    }
    assert!(
        (a.value - b.value).abs().max_element() <= 1e-6 * (1.0 + a.value.max_element()),
        "{a:?}\n{b:?}"
    );
}

#[test]
fn lookamb_reads_ours() {
    let Some(bin) = peer_bin() else { return };
    let (_d, path) = tmp("ours.amb");
    let recs = records(50);
    write_ambient_file(&path, &AmbientParams::default(), "scene.rad", &recs).unwrap();
    let ours = read_ambient_file(&path).unwrap().records;
    let out = Command::new(bin.join("lookamb"))
        .arg(&path)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "lookamb: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    let printed = parse_lookamb(&String::from_utf8(out.stdout).unwrap());
    assert_eq!(printed.len(), 50);
    let out = Command::new(bin.join("lookamb"))
        .args(["-h", &path])
        .output()
        .unwrap();
    assert!(
        !String::from_utf8(out.stdout).unwrap().contains("RADIANCE"),
        "-h: no header"
    );
    ours.iter()
        .zip(&printed)
        .for_each(|(a, b)| assert_printed(a, b));
    // Without -h, lookamb prints the header first.
    let out = Command::new(bin.join("lookamb"))
        .arg(&path)
        .output()
        .unwrap();
    let text = String::from_utf8(out.stdout).unwrap();
    assert!(text.starts_with("#?RADIANCE\n"), "{text}");
    assert!(
        text.contains("render -av 0 0 0 -aw 0 -ab 0 -aa 0.2 -ad 512 -as 128 -ar 64 scene.rad"),
        "{text}"
    );
}

#[test]
fn rtrace_file_is_read_by_us() {
    let Some(bin) = peer_bin() else { return };
    let root = PathBuf::from(env!("CARGO_MANIFEST_DIR"));
    let scene = root.join("scenes/cornell");
    let (dir, path) = tmp("rtrace.amb");
    let oct = dir.path().join("c.oct");
    let out = Command::new(bin.join("oconv"))
        .args(["-f", "cornell.rad"])
        .current_dir(&scene)
        .output()
        .unwrap();
    assert!(
        out.status.success(),
        "oconv: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    std::fs::write(&oct, out.stdout).unwrap();
    // A few rays into the room, one bounce, a small hemisphere.
    let rays: String = (0..40)
        .map(|i| {
            format!(
                "2.75 -1 2.75 {} 1 {}\n",
                (i % 7) as f64 * 0.1 - 0.3,
                (i / 7) as f64 * 0.1 - 0.3
            )
        })
        .collect();
    let raypath = format!(".:{}", bin.parent().unwrap().join("lib").display());
    let mut child = Command::new(bin.join("rtrace"))
        .env("RAYPATH", raypath)
        .args([
            "-h",
            "-ab",
            "1",
            "-ad",
            "64",
            "-as",
            "16",
            "-af",
            &path,
            oct.to_str().unwrap(),
        ])
        .stdin(std::process::Stdio::piped())
        .stdout(std::process::Stdio::piped())
        .spawn()
        .unwrap();
    use std::io::Write;
    child
        .stdin
        .take()
        .unwrap()
        .write_all(rays.as_bytes())
        .unwrap();
    assert!(child.wait_with_output().unwrap().status.success());
    let f = read_ambient_file(&path).unwrap();
    let out = Command::new(bin.join("lookamb"))
        .arg(&path)
        .output()
        .unwrap();
    let printed = parse_lookamb(&String::from_utf8(out.stdout).unwrap());
    assert!(printed.len() > 10, "rtrace made {} records", printed.len());
    assert_eq!(f.records.len(), printed.len());
    assert_eq!(f.dropped, 0);
    assert!(
        f.header.contains("rtrace -av 0 0 0 -aw 0 -ab 1"),
        "{}",
        f.header
    );
    f.records
        .iter()
        .zip(&printed)
        .for_each(|(a, b)| assert_printed(a, b));
    // Written back by us, read again by lookamb: the same records.
    let (_d2, back) = tmp("back.amb");
    write_ambient_file(&back, &AmbientParams::default(), "c.oct", &f.records).unwrap();
    let out = Command::new(bin.join("lookamb"))
        .arg(&back)
        .output()
        .unwrap();
    let again = parse_lookamb(&String::from_utf8(out.stdout).unwrap());
    assert_eq!(again.len(), printed.len());
    printed
        .iter()
        .zip(&again)
        .for_each(|(a, b)| assert_printed(a, b));
}

#[test]
fn radiance_5_files_are_read_too() {
    // Radiance 5 (magic 559) stored the colour after the u direction.
    let (_d, path) = tmp("v5.amb");
    let recs = records(3);
    write_ambient_file(&path, &AmbientParams::default(), "s", &recs).unwrap();
    let mut data = std::fs::read(&path).unwrap();
    let start = data.len() - 3 * 67;
    data[start - 2..start].copy_from_slice(&559u16.to_be_bytes());
    for r in 0..3 {
        let rec = &mut data[start + r * 67..start + (r + 1) * 67];
        rec[29..].rotate_right(4);
    }
    std::fs::write(&path, &data).unwrap();
    let f = read_ambient_file(&path).unwrap();
    assert_eq!(f.records.len(), 3);
    recs.iter()
        .zip(&f.records)
        .for_each(|(a, b)| assert_close(a, b));
}
