//! Primary rays of every view type against Radiance's own `vwrays`, at the
//! corners, edge midpoints and centre of the view (runs when ../shared is
//! present, as in CI; otherwise says it is skipped).

mod common;
use common::radiance_bin as peer_bin;

use std::io::Write;
use std::path::Path;
use std::process::{Command, Stdio};

use radfarm::view::View;

/// Image points checked: corners, edge midpoints, centre, and two others.
const POINTS: [(f64, f64); 11] = [
    (0.0, 0.0),
    (1.0, 0.0),
    (0.0, 1.0),
    (1.0, 1.0),
    (0.5, 0.5),
    (0.5, 0.0),
    (0.5, 1.0),
    (0.0, 0.5),
    (1.0, 0.5),
    (0.25, 0.8),
    (0.9, 0.3),
];

/// `vwrays -i` on a 1x1 image maps input pixel (px, py) to image point
/// (px + 0.5, py + 0.5); returns its origin and direction per point (zero
/// when outside the view; the direction scaled by the aft distance).
fn vwrays(bin: &Path, opts: &[&str]) -> Vec<[f64; 6]> {
    let mut child = Command::new(bin.join("vwrays"))
        .args(["-i", "-fd", "-x", "1", "-y", "1", "-pa", "0"])
        .args(opts)
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .expect("run vwrays");
    let input: String = POINTS
        .iter()
        .map(|(x, y)| format!("{} {}\n", x - 0.5, y - 0.5))
        .collect();
    child
        .stdin
        .take()
        .unwrap()
        .write_all(input.as_bytes())
        .unwrap();
    let out = child.wait_with_output().unwrap();
    assert!(out.status.success(), "vwrays {opts:?}: {out:?}");
    let values: Vec<f64> = out
        .stdout
        .chunks_exact(8)
        .map(|b| f64::from_ne_bytes(b.try_into().unwrap()))
        .collect();
    assert_eq!(values.len(), 6 * POINTS.len(), "vwrays {opts:?} output");
    values
        .chunks_exact(6)
        .map(|c| c.try_into().unwrap())
        .collect()
}

fn our_view(opts: &[&str]) -> View {
    let args: Vec<String> = opts.iter().map(|s| s.to_string()).collect();
    let mut view = View::default();
    let mut i = 0;
    while i < args.len() {
        let n = view.parse_view_arg(&args[i..]).expect("view option");
        assert!(n > 0, "not a view option: {}", args[i]);
        i += n;
    }
    view.setup().expect("valid view");
    view
}

const VIEWS: [&str; 14] = [
    "-vtv -vp 1 2 3 -vd 1 1 0 -vu 0 0 1 -vh 60 -vv 45",
    "-vtv -vd 0 0 -1 -vu 0 1 0 -vh 90 -vv 30 -vs 0.25 -vl -0.1",
    "-vtv -vp 0 0 1 -vd 0 3 0.5 -vh 40 -vv 40 -vo 2 -va 10",
    "-vtl -vp 5 5 5 -vd -1 -1 -1 -vh 10 -vv 6",
    "-vtl -vd 0 1 0 -vh 4 -vv 4 -vo 1 -va 3 -vs 0.5",
    "-vth -vp 0 0 1 -vd 0 0 1 -vu 0 1 0 -vh 180 -vv 180",
    "-vth -vd 1 0 0 -vh 120 -vv 90 -vl 0.2",
    "-vta -vd 0 1 0 -vh 180 -vv 180",
    "-vta -vd 0 0 -1 -vu 1 0 0 -vh 360 -vv 360",
    "-vta -vd 1 2 0 -vh 200 -vv 100 -vo 0.5 -va 5",
    "-vtc -vd 0 1 0 -vh 360 -vv 90",
    "-vtc -vp 1 1 1 -vd 1 0 0 -vh 180 -vv 60 -vs 0.1 -va 4",
    "-vts -vd 0 1 0 -vh 180 -vv 180",
    "-vts -vd 0 0 1 -vu 0 1 0 -vh 300 -vv 200",
];

#[test]
fn every_view_type_matches_vwrays() {
    let Some(bin) = peer_bin() else { return };
    for spec in VIEWS {
        let opts: Vec<&str> = spec.split_whitespace().collect();
        let view = our_view(&opts);
        let theirs = vwrays(&bin, &opts);
        for (&(x, y), t) in POINTS.iter().zip(&theirs) {
            let ours = view.ray_clip(x, y);
            let expect_none = t.iter().all(|&v| v == 0.0);
            let Some((ray, tmax)) = ours else {
                assert!(
                    expect_none,
                    "{spec} at ({x},{y}): we have no ray, vwrays {t:?}"
                );
                continue;
            };
            assert!(
                !expect_none,
                "{spec} at ({x},{y}): vwrays has no ray, we {ray:?}"
            );
            let scale = if tmax.is_finite() { tmax } else { 1.0 };
            let mine = [ray.org.x, ray.org.y, ray.org.z]
                .into_iter()
                .chain([ray.dir.x, ray.dir.y, ray.dir.z].map(|d| d * scale));
            for (k, (a, b)) in mine.zip(t).enumerate() {
                assert!(
                    (a - b).abs() < 1e-7,
                    "{spec} at ({x},{y}) component {k}: {a} vs {b}"
                );
            }
        }
    }
}

#[test]
fn fit_resolution_matches_vwrays_d() {
    let Some(bin) = peer_bin() else { return };
    let cases = [
        ("-vh 60 -vv 45", 512, 512, "1"),
        ("-vtv -vh 45 -vv 60", 512, 512, "1"),
        ("-vta -vh 180 -vv 90", 512, 512, "1"),
        ("-vtc -vh 360 -vv 90", 1000, 1000, "1"),
        ("-vtl -vh 10 -vv 3", 640, 480, "1"),
        ("-vth -vh 180 -vv 180", 300, 200, "1"),
        ("-vh 60 -vv 45", 512, 512, "0"),
        ("-vh 60 -vv 45", 512, 512, "1.5"),
        ("-vts -vh 200 -vv 120", 333, 777, "0.7"),
    ];
    for (spec, x, y, pa) in cases {
        let opts: Vec<&str> = spec.split_whitespace().collect();
        let view = our_view(&opts);
        let out = Command::new(bin.join("vwrays"))
            .args(["-d", "-x", &x.to_string(), "-y", &y.to_string(), "-pa", pa])
            .args(&opts)
            .output()
            .expect("vwrays -d");
        let text = String::from_utf8(out.stdout).unwrap();
        let (fx, fy) = view.fit_resolution(x, y, pa.parse().unwrap());
        // Newer vwrays append "-ld-" or "-ld+"; the resolution comes first.
        let words: Vec<&str> = text.split_whitespace().take(4).collect();
        assert_eq!(
            words.join(" "),
            format!("-x {fx} -y {fy}"),
            "{spec} -pa {pa}"
        );
    }
}

#[test]
fn rpict_headers_and_resolutions_match_ours() {
    let Some(bin) = peer_bin() else { return };
    let dir = tempfile::tempdir().unwrap();
    let oct = dir.path().join("one.oct");
    let scene = "void light l 0 0 3 1 1 1\nl sphere s 0 0 4 0 0 -100 1\n";
    let mut oconv = Command::new(bin.join("oconv"))
        .arg("-")
        .stdin(Stdio::piped())
        .stdout(Stdio::piped())
        .spawn()
        .expect("run oconv");
    oconv
        .stdin
        .take()
        .unwrap()
        .write_all(scene.as_bytes())
        .unwrap();
    let out = oconv.wait_with_output().unwrap();
    assert!(out.status.success(), "oconv: {out:?}");
    std::fs::write(&oct, out.stdout).unwrap();
    let cases = [
        (
            "-vta -vp 1 2 3 -vd 0.3 1 0 -vh 200 -vv 120 -vs 0.1 -vo 0.5 -va 7.25",
            20,
            20,
            "1",
        ),
        ("-vtv -vh 60 -vv 45", 24, 24, "1"),
        ("-vtl -vd 0 0 -2 -vu 0 1 0 -vh 3 -vv 9", 30, 30, "1"),
        ("-vtc -vh 270 -vv 100 -vl -0.2", 40, 40, "0"),
        ("-vth -vd 0 0 1 -vu 0 1 0 -vh 170 -vv 100", 16, 16, "2"),
        ("-vts -vh 230.5 -vv 140", 12, 30, "0.5"),
    ];
    for (spec, x, y, pa) in cases {
        let opts: Vec<&str> = spec.split_whitespace().collect();
        let pic = dir.path().join("out.hdr");
        let (xs, ys) = (x.to_string(), y.to_string());
        let out = Command::new(bin.join("rpict"))
            .env("RAYPATH", format!(".:{}", bin.join("../lib").display()))
            .args(["-x", &xs, "-y", &ys, "-pa", pa, "-ab", "0"])
            .args(&opts)
            .arg(&oct)
            .output()
            .expect("run rpict");
        assert!(out.status.success(), "rpict {spec}: {out:?}");
        std::fs::write(&pic, &out.stdout).unwrap();
        let ours = our_view(&opts);
        let (header_image, header) =
            radfarm::image::read_hdr(&out.stdout[..]).expect("read rpict's picture");
        assert!(
            header.lines.contains(&ours.header_line()),
            "{spec}: {:?} lacks {}",
            header.lines,
            ours.header_line()
        );
        let fit = ours.fit_resolution(x, y, pa.parse().unwrap());
        assert_eq!(
            (header_image.width as u32, header_image.height as u32),
            fit,
            "{spec} -pa {pa}"
        );
        // The picture is a view file: its rpict and VIEW= lines give our view back.
        assert_eq!(View::from_file(&pic).unwrap(), ours, "{spec}");
    }
}
