//! End-to-end tests of the `render` binary: what a user types and sees.

use std::path::{Path, PathBuf};
use std::process::{Command, Output};

fn render(args: &[&str]) -> Output {
    Command::new(env!("CARGO_BIN_EXE_render"))
        .args(args)
        .current_dir(env!("CARGO_MANIFEST_DIR"))
        .output()
        .expect("run render")
}

fn stderr(o: &Output) -> String {
    String::from_utf8_lossy(&o.stderr).into_owned()
}

fn tmp(name: &str) -> PathBuf {
    let dir = Path::new(env!("CARGO_TARGET_TMPDIR")).join("cli");
    std::fs::create_dir_all(&dir).unwrap();
    dir.join(name)
}

const CORNELL: &[&str] = &[
    "scenes/cornell/cornell.rad",
    "-vf",
    "scenes/cornell/front.vf",
];

#[test]
fn help_names_every_option_with_its_radiance_meaning() {
    let o = render(&["--help"]);
    assert!(o.status.success());
    let help = String::from_utf8_lossy(&o.stdout);
    for word in [
        "rpict -x",
        "rpict -y",
        "rpict -pa",
        "rpict -ps",
        "rpict -pt",
        "rpict -pj",
        "rpict -t",
        "-vf",
        "-vp",
        "-vd",
        "-vu",
        "-vh",
        "-vv",
        "-vo",
        "-va",
        "-vs",
        "-vl",
        "-vtv",
        "--stats",
        "--skip-unsupported",
        "rpict -ab",
        "rpict -aa",
        "rpict -ar",
        "rpict -ad",
        "rpict -as",
        "rpict -av",
        "rpict -aw",
        "rpict -af",
        "-ae MOD",
        "-ai MOD",
        "-aE FILE",
        "-aI FILE",
        "--threads",
        "--seed",
    ] {
        assert!(
            help.contains(word),
            "--help does not mention {word}:\n{help}"
        );
    }
}

#[test]
fn renders_hdr_to_stdout_like_rpict() {
    let mut args = CORNELL.to_vec();
    args.extend(["-x", "32", "-y", "32"]);
    let o = render(&args);
    assert!(o.status.success(), "{}", stderr(&o));
    let text = String::from_utf8_lossy(&o.stdout[..200.min(o.stdout.len())]).into_owned();
    assert!(text.starts_with("#?RADIANCE\n"), "{text}");
    assert!(text.contains("FORMAT=32-bit_rle_rgbe"));
    assert!(text.contains("-Y 32 +X 32"));
}

#[test]
fn output_format_follows_extension_and_stats_have_their_keys() {
    for ext in ["hdr", "exr", "png"] {
        let out = tmp(&format!("cornell.{ext}"));
        let stats = tmp(&format!("cornell-{ext}.json"));
        let mut args = CORNELL.to_vec();
        let (o, s) = (out.to_str().unwrap(), stats.to_str().unwrap());
        args.extend(["-x", "48", "-y", "48", "-o", o, "--stats", s]);
        let r = render(&args);
        assert!(r.status.success(), "{}", stderr(&r));
        assert!(std::fs::metadata(&out).unwrap().len() > 100);
        let json: serde_json::Value =
            serde_json::from_slice(&std::fs::read(&stats).unwrap()).unwrap();
        let primary = json["rays"]["primary"].as_u64().unwrap();
        assert!(primary > 0 && primary <= 48 * 48, "primary {primary}");
        assert!(json["rays"]["total"].as_u64().unwrap() >= primary);
        assert!(json["intersections"].as_u64().unwrap() > 0);
        assert!(json["wall_s"].as_f64().unwrap() > 0.0);
        assert!(json["cpu_s"].as_f64().unwrap() >= 0.0);
    }
}

#[test]
fn ps_1_traces_every_pixel_once() {
    let stats = tmp("ps1.json");
    let out = tmp("ps1.hdr");
    let mut args = CORNELL.to_vec();
    args.extend([
        "-x",
        "40",
        "-y",
        "40",
        "-ps",
        "1",
        "-o",
        out.to_str().unwrap(),
    ]);
    args.extend(["--stats", stats.to_str().unwrap()]);
    let r = render(&args);
    assert!(r.status.success(), "{}", stderr(&r));
    let json: serde_json::Value = serde_json::from_slice(&std::fs::read(&stats).unwrap()).unwrap();
    assert_eq!(json["rays"]["primary"].as_u64().unwrap(), 40 * 40);
}

#[test]
fn a_missing_scene_file_is_a_clear_error() {
    let r = render(&["no/such/scene.rad", "-x", "8", "-y", "8", "-o", "-"]);
    assert_eq!(r.status.code(), Some(1));
    let e = stderr(&r);
    assert!(e.starts_with("render: "), "{e}");
    assert!(e.contains("no/such/scene.rad"), "{e}");
}

#[test]
fn a_bad_view_option_is_a_clear_error() {
    let r = render(&["scenes/cornell/cornell.rad", "-vp", "1", "2"]);
    assert_ne!(r.status.code(), Some(0));
    assert!(stderr(&r).starts_with("render: "), "{}", stderr(&r));
}

#[test]
fn an_undefined_modifier_names_file_line_type_and_identifier() {
    let scene = tmp("room.rad");
    std::fs::write(
        &scene,
        "# a room\n\nwallpaint polygon floor\n0\n0\n9 0 0 0 1 0 0 0 1 0\n",
    )
    .unwrap();
    let r = render(&[scene.to_str().unwrap(), "-x", "8", "-y", "8", "-o", "-"]);
    assert_eq!(r.status.code(), Some(1));
    let want = format!(
        "render: {}:3:1: undefined modifier \"wallpaint\" for polygon \"floor\"\n",
        scene.display()
    );
    assert_eq!(stderr(&r), want);
}

#[test]
fn compare_reports_figures_and_its_exit_status_follows_the_tolerances() {
    let (a, b) = (tmp("cmp-a.hdr"), tmp("cmp-b.hdr"));
    for (out, ps) in [(&a, "1"), (&b, "4")] {
        let mut args = CORNELL.to_vec();
        args.extend([
            "-x",
            "64",
            "-y",
            "64",
            "-ps",
            ps,
            "-o",
            out.to_str().unwrap(),
        ]);
        assert!(render(&args).status.success());
    }
    let (a, b) = (a.to_str().unwrap(), b.to_str().unwrap());
    let same = render(&[
        "compare", a, a, "--reduce", "32", "--rel", "0", "--rms", "0", "--max", "0",
    ]);
    assert_eq!(same.status.code(), Some(0), "{}", stderr(&same));
    let text = String::from_utf8_lossy(&same.stdout).into_owned();
    assert!(text.contains("pixels 1024\n"), "{text}");
    assert!(text.contains("rel_rmse 0.000000\n"), "{text}");
    let diff = tmp("cmp-diff.png");
    let strict = render(&[
        "compare",
        b,
        a,
        "--rms",
        "1e-9",
        "--diff",
        diff.to_str().unwrap(),
    ]);
    assert_eq!(strict.status.code(), Some(1));
    assert!(
        stderr(&strict).starts_with("render compare: relative RMSE "),
        "{}",
        stderr(&strict)
    );
    assert!(std::fs::metadata(&diff).unwrap().len() > 0);
    let missing = render(&["compare", "no-such.hdr", a]);
    assert_eq!(missing.status.code(), Some(2));
    assert!(
        stderr(&missing).starts_with("render compare: no-such.hdr: "),
        "{}",
        stderr(&missing)
    );
}

#[test]
fn a_cost_map_feeds_the_simulator() {
    let map = tmp("cost.json");
    let out = tmp("cost.hdr");
    let mut args = CORNELL.to_vec();
    args.extend(["-x", "64", "-y", "64", "-o", out.to_str().unwrap()]);
    args.extend(["--cost-map", map.to_str().unwrap()]);
    let r = render(&args);
    assert!(r.status.success(), "{}", stderr(&r));
    let json: serde_json::Value = serde_json::from_slice(&std::fs::read(&map).unwrap()).unwrap();
    let rays: u64 = json["rays"]
        .as_array()
        .unwrap()
        .iter()
        .map(|v| v.as_u64().unwrap())
        .sum();
    assert!(rays > 64 * 64 / 16, "{rays} rays in the cost map");
    assert_eq!(json["estimates"].as_array().unwrap().len(), 4);
    let s = render(&[
        "simulate",
        map.to_str().unwrap(),
        "--clients",
        "2,4",
        "--windows",
        "16",
        "--order",
        "backward,forward",
    ]);
    assert!(s.status.success(), "{}", stderr(&s));
    let table = String::from_utf8_lossy(&s.stdout).into_owned();
    let rows: Vec<&str> = table.lines().skip(1).collect();
    // 12 static rows (6 partitions, each without and with +lb), scanbar,
    // and the window strategy in each of the two orders.
    assert_eq!(rows.len(), 2 * 15, "{table}");
    for row in rows {
        let f: Vec<&str> = row.split_whitespace().collect();
        let (clients, speedup): (f64, f64) = (f[1].parse().unwrap(), f[2].parse().unwrap());
        assert!(speedup > 0.0 && speedup <= clients + 1e-9, "{row}");
    }
}

#[test]
fn a_window_render_measures_its_windows_for_the_simulator() {
    let (seq, win) = (tmp("seq-cost.json"), tmp("win-cost.json"));
    let (stats, out) = (tmp("win-stats.json"), tmp("win.hdr"));
    let mut args = CORNELL.to_vec();
    args.extend(["-x", "64", "-y", "64", "-o", out.to_str().unwrap()]);
    let mut s = args.clone();
    s.extend(["--cost-map", seq.to_str().unwrap()]);
    assert!(render(&s).status.success());
    args.extend(["--strategy", "window", "--windows", "16", "--clients", "1"]);
    args.extend(["--client-threads", "1", "--stats", stats.to_str().unwrap()]);
    args.extend(["--cost-map", win.to_str().unwrap()]);
    let r = render(&args);
    assert!(r.status.success(), "{}", stderr(&r));
    let json = |p: &Path| -> serde_json::Value {
        serde_json::from_slice(&std::fs::read(p).unwrap()).unwrap()
    };
    let (map, st) = (json(&win), json(&stats));
    let sum = |v: &serde_json::Value, k: &str| -> u64 {
        v.as_array()
            .unwrap()
            .iter()
            .map(|x| {
                if k.is_empty() {
                    x.as_u64()
                } else {
                    x[k].as_u64()
                }
                .unwrap()
            })
            .sum()
    };
    let total = st["rays"]["total"].as_u64().unwrap();
    assert_eq!(map["windows"], 16);
    assert_eq!(map["pieces"].as_array().unwrap().len(), 16);
    assert_eq!(sum(&map["pieces"], "rays"), total);
    // Rays for drawing small sources (-dv) belong to no one pixel.
    assert!(sum(&map["rays"], "") <= total);
    assert_eq!(
        sum(&map["pieces"], "primary_rays"),
        st["rays"]["primary"].as_u64().unwrap()
    );
    let area: u64 = map["pieces"]
        .as_array()
        .unwrap()
        .iter()
        .map(|p| {
            let g = |k: &str| p[k].as_u64().unwrap();
            (g("x1") - g("x0")) * (g("y1") - g("y0"))
        })
        .sum();
    assert_eq!(area, 64 * 64);
    let s = render(&[
        "simulate",
        seq.to_str().unwrap(),
        "--clients",
        "4",
        "--windows",
        "16",
        "--order",
        "forward",
        "--window-costs",
        win.to_str().unwrap(),
    ]);
    assert!(s.status.success(), "{}", stderr(&s));
    let table = String::from_utf8_lossy(&s.stdout).into_owned();
    assert!(
        table.lines().any(|l| l.starts_with("window-16f* ")),
        "{table}"
    );
    let bad = render(&[
        "simulate",
        seq.to_str().unwrap(),
        "--window-costs",
        seq.to_str().unwrap(),
    ]);
    assert_eq!(
        stderr(&bad),
        format!(
            "render simulate: {}: not the cost map of a window render\n",
            seq.display()
        )
    );
}

#[test]
fn a_cost_map_of_a_farm_render_needs_one_window_client_on_one_thread() {
    let mut args = CORNELL.to_vec();
    let map = tmp("refused.json");
    args.extend([
        "-x",
        "16",
        "-y",
        "16",
        "-o",
        "/dev/null",
        "--strategy",
        "scanbar",
    ]);
    args.extend(["--cost-map", map.to_str().unwrap()]);
    let r = render(&args);
    assert_eq!(r.status.code(), Some(1), "{}", stderr(&r));
    assert_eq!(
        stderr(&r),
        "render: --cost-map with --strategy needs --strategy window, one frame, --clients 1 and --client-threads 1\n"
    );
}

#[test]
fn radfarm_shadow_cache_0_turns_the_cache_off_and_changes_no_picture() {
    let mut seen = Vec::new();
    for (env, name) in [(None, "on"), (Some("0"), "off")] {
        let (out, stats) = (
            tmp(&format!("sc-{name}.hdr")),
            tmp(&format!("sc-{name}.json")),
        );
        let mut args = CORNELL.to_vec();
        let (o, s) = (out.to_str().unwrap(), stats.to_str().unwrap());
        args.extend([
            "-x",
            "32",
            "-y",
            "32",
            "--threads",
            "1",
            "-o",
            o,
            "--stats",
            s,
        ]);
        let mut cmd = Command::new(env!("CARGO_BIN_EXE_render"));
        cmd.args(&args).current_dir(env!("CARGO_MANIFEST_DIR"));
        match env {
            Some(v) => cmd.env("RADFARM_SHADOW_CACHE", v),
            None => cmd.env_remove("RADFARM_SHADOW_CACHE"),
        };
        let r = cmd.output().unwrap();
        assert!(r.status.success(), "{}", stderr(&r));
        let json: serde_json::Value =
            serde_json::from_slice(&std::fs::read(&stats).unwrap()).unwrap();
        seen.push((
            json["shadow_cache"]["checks"].as_u64().unwrap(),
            std::fs::read(&out).unwrap(),
        ));
    }
    assert!(seen[0].0 > 0, "the cache is on by default");
    assert_eq!(seen[1].0, 0, "RADFARM_SHADOW_CACHE=0 turns it off");
    assert!(seen[0].1 == seen[1].1, "the pictures are the same");
}
