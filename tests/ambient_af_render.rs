//! `render -af`: the ambient file a render writes is Radiance's (its own
//! `lookamb` reads every record), a file rpict wrote seeds our render and
//! cuts its ray count, and a truncated file loads with a warning. The
//! Radiance tests run when ../shared (radiance-peer) is present.

mod common;

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn tmp(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("ambient_af_render");
    std::fs::create_dir_all(&dir).unwrap();
    let p = dir.join(name);
    let _ = std::fs::remove_file(&p);
    p
}

/// Options of every render here: the Cornell room, small and quick.
const OPTS: &[&str] = &[
    "-x",
    "32",
    "-y",
    "32",
    "-ab",
    "1",
    "-ad",
    "64",
    "-as",
    "16",
    "--threads",
    "1",
];

/// Runs `render` on the Cornell room with `OPTS`, `-af af`, more options;
/// returns the process output and its `--stats`.
fn render(af: &Path, more: &[&str]) -> (Output, serde_json::Value) {
    let stats = af.with_extension("json");
    let o = Command::new(env!("CARGO_BIN_EXE_render"))
        .args([
            "scenes/cornell/cornell.rad",
            "-vf",
            "scenes/cornell/front.vf",
        ])
        .args(OPTS)
        .args(more)
        .arg("-af")
        .arg(af)
        .arg("-o")
        .arg(af.with_extension("hdr"))
        .arg("--stats")
        .arg(&stats)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run render");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let json = serde_json::from_slice(&std::fs::read(&stats).unwrap()).unwrap();
    (o, json)
}

fn get(json: &serde_json::Value, a: &str, b: &str) -> u64 {
    json[a][b]
        .as_u64()
        .unwrap_or_else(|| panic!("{a}.{b} in {json}"))
}

/// Records in an ambient file as Radiance's `lookamb -d` lists them (one
/// line each, after the header and its blank line).
fn lookamb_count(bin: &Path, af: &Path) -> usize {
    let o = Command::new(bin.join("lookamb"))
        .arg("-d")
        .arg(af)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let text = String::from_utf8_lossy(&o.stdout).into_owned();
    let body = text.split_once("\n\n").map_or("", |(_, b)| b);
    body.lines().filter(|l| !l.trim().is_empty()).count()
}

#[test]
fn a_truncated_file_loads_with_a_warning_and_is_appended_to() {
    let af = tmp("cut.amb");
    let (_, first) = render(&af, &[]);
    let made = get(&first, "ambient", "records_created");
    assert!(made > 10, "{made} records");
    let len = std::fs::metadata(&af).unwrap().len();
    let f = std::fs::OpenOptions::new().write(true).open(&af).unwrap();
    f.set_len(len - 30).unwrap();
    let (o, second) = render(&af, &["--seed", "5"]);
    let err = String::from_utf8_lossy(&o.stderr);
    assert!(
        err.contains("warning: ignoring last 1 values in ambient file"),
        "{err}"
    );
    assert_eq!(get(&second, "ambient", "records_loaded"), made - 1);
    let added = get(&second, "ambient", "records_created");
    let back = radfarm::ambient::read_ambient_file(af.to_str().unwrap()).unwrap();
    assert_eq!(
        (back.records.len() as u64, back.dropped),
        (made - 1 + added, 0)
    );
    assert!(get(&second, "rays", "ambient") < get(&first, "rays", "ambient"));
}

#[test]
fn lookamb_reads_every_record_we_write() {
    let Some(bin) = common::radiance_bin() else {
        return;
    };
    let af = tmp("ours.amb");
    let (_, stats) = render(&af, &[]);
    let made = get(&stats, "ambient", "records_created");
    assert!(made > 10);
    assert_eq!(lookamb_count(&bin, &af) as u64, made);
}

#[test]
fn an_rpict_file_cuts_our_ray_count() {
    let Some(bin) = common::radiance_bin() else {
        return;
    };
    let dir = common::repo("scenes/cornell");
    let oct = tmp("cornell.oct");
    let o = Command::new(bin.join("oconv"))
        .arg("cornell.rad")
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    std::fs::write(&oct, &o.stdout).unwrap();
    let af = tmp("rpict.amb");
    let o = Command::new(bin.join("rpict"))
        .env("RAYPATH", format!(".:{}", bin.join("../lib").display()))
        .args(["-vf", "front.vf"])
        .args(&OPTS[..10])
        .arg("-af")
        .arg(&af)
        .arg(&oct)
        .current_dir(&dir)
        .output()
        .unwrap();
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let theirs = lookamb_count(&bin, &af) as u64;
    assert!(theirs > 10, "rpict wrote {theirs} records");
    let (_, seeded) = render(&af, &[]);
    assert_eq!(get(&seeded, "ambient", "records_loaded"), theirs);
    let (_, alone) = render(&tmp("alone.amb"), &[]);
    let (s, a) = (
        get(&seeded, "rays", "ambient"),
        get(&alone, "rays", "ambient"),
    );
    assert!(2 * s < a, "seeded by rpict {s} ambient rays, alone {a}");
}
