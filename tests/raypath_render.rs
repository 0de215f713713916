//! RAYPATH end to end (issue 17): a scene whose `!xform` names a
//! luminaire found only in a RAYPATH directory outside the scene's renders
//! through `render --listen` and a `render worker` whose own RAYPATH names
//! a decoy with the same name, and gives the image of one process (the
//! server's file, bit for bit); the decoy, rendered as the server's file,
//! gives another image; and without the library on the server's path the
//! render stops with the one message naming the file and the path.

mod remote;

use remote::{worker, Proc};
use std::fs;
use std::path::Path;

const ROOM: &str = "void plastic grey 0 0 5 .5 .5 .5 0 0\n\
    void light bright 0 0 3 100 100 100\n\
    !xform -t 0 0 2 lamps/bulb\n\
    grey polygon floor 0 0 12 -5 -5 0 5 -5 0 5 5 0 -5 5 0\n";

/// `render` of `scene` into `out` with `extra`, RAYPATH set to `raypath`.
fn render(scene: &Path, out: &Path, extra: &[&str], raypath: &str) -> Proc {
    let args: Vec<String> = [scene.to_str().unwrap()]
        .into_iter()
        .chain("-vp 0 -8 4 -vd 0 1 -0.4 -vh 45 -vv 45 -x 32 -y 32 -ab 0".split(' '))
        .chain("--strategy window --windows 4 --no-progress -o".split(' '))
        .chain([out.to_str().unwrap()])
        .chain(extra.iter().copied())
        .map(String::from)
        .collect();
    Proc::start(&args, &[("RAYPATH", raypath)])
}

#[test]
fn an_xform_of_a_raypath_file_renders_through_a_worker_that_has_another() {
    let dir = tempfile::tempdir().unwrap();
    let [scene_dir, lib, decoy] = ["scene", "lib", "decoy"].map(|d| dir.path().join(d));
    for (d, x) in [(&lib, "0"), (&decoy, "2")] {
        fs::create_dir_all(d.join("lamps")).unwrap();
        let bulb = format!("bright sphere bulb 0 0 4 {x} 0 0 0.5\n");
        fs::write(d.join("lamps/bulb"), bulb).unwrap();
    }
    fs::create_dir_all(&scene_dir).unwrap();
    let scene = scene_dir.join("room.rad");
    fs::write(&scene, ROOM).unwrap();
    let server_path = format!(".:{}", lib.display());
    let decoy_path = format!(".:{}", decoy.display());

    let single = dir.path().join("single.hdr");
    let (code, lines) = render(&scene, &single, &["--clients", "1"], &server_path).finish();
    assert_eq!(code, Some(0), "{lines:#?}");

    let out = dir.path().join("remote.hdr");
    let listen = [
        "--listen",
        "127.0.0.1:0",
        "--clients",
        "0",
        "--wait-workers",
        "1",
    ];
    let mut srv = render(&scene, &out, &listen, &server_path);
    let line = srv.wait_for("listening on ");
    let addr = line.rsplit(' ').next().unwrap().to_string();
    let env = [("RAYPATH", decoy_path.as_str())];
    let w = worker(&addr, "w1", dir.path(), &[], &env);
    let (code, lines) = srv.finish();
    assert_eq!(code, Some(0), "{lines:#?}");
    let (code, lines) = w.finish();
    assert_eq!(code, Some(0), "{lines:#?}");
    let image = fs::read(&out).unwrap();
    assert!(
        image == fs::read(&single).unwrap(),
        "the worker's image differs"
    );

    // The decoy is another picture: the luminaire the server found counts.
    let moved = dir.path().join("decoy.hdr");
    let (code, lines) = render(&scene, &moved, &["--clients", "1"], &decoy_path).finish();
    assert_eq!(code, Some(0), "{lines:#?}");
    assert!(fs::read(&moved).unwrap() != image, "the bulb did not move");

    // Not on the path: one message, before any client renders.
    let (code, lines) = render(&scene, &moved, &[], ".").finish();
    assert_ne!(code, Some(0));
    let expected = format!(
        "render: {}:3:1: xform: cannot find scene file \"lamps/bulb\" (RAYPATH .)",
        scene.display()
    );
    assert!(lines.contains(&expected), "{lines:#?}");
}

const PATTERNED: &str = "void brightfunc pat 2 v sky.cal\n0\n0\n\
    pat light bright 0 0 3 100 100 100\n\
    void colorfunc tint 4 r g b sky.cal\n0\n0\n\
    tint plastic grey 0 0 5 .5 .5 .5 0 0\n\
    bright sphere bulb 0 0 4 0 0 2 0.5\n\
    grey polygon floor 0 0 12 -5 -5 0 5 -5 0 5 5 0 -5 5 0\n";

/// A light and a floor patterned by functions of `sky.cal`, found only on
/// the server's RAYPATH: a worker whose RAYPATH holds another `sky.cal`
/// (and `rayinit.cal`) renders the server's picture bit for bit.
#[test]
fn patterns_use_the_servers_function_files_on_every_worker() {
    let dir = tempfile::tempdir().unwrap();
    let [scene_dir, lib, decoy] = ["scene", "lib", "decoy"].map(|d| dir.path().join(d));
    for (d, k) in [(&lib, "0.5"), (&decoy, "2")] {
        fs::create_dir_all(d).unwrap();
        fs::write(d.join("rayinit.cal"), "sq(x) : x*x;\n").unwrap();
        let cal = format!("v = {k} + sq(Dz); r = 1; g = .5 + .5*sin(Px); b = {k};\n");
        fs::write(d.join("sky.cal"), cal).unwrap();
    }
    fs::create_dir_all(&scene_dir).unwrap();
    let scene = scene_dir.join("room.rad");
    fs::write(&scene, PATTERNED).unwrap();
    let server_path = format!(".:{}", lib.display());
    let decoy_path = format!(".:{}", decoy.display());

    let single = dir.path().join("single.hdr");
    let (code, lines) = render(&scene, &single, &["--clients", "1"], &server_path).finish();
    assert_eq!(code, Some(0), "{lines:#?}");
    let out = dir.path().join("remote.hdr");
    let listen = [
        "--listen",
        "127.0.0.1:0",
        "--clients",
        "0",
        "--wait-workers",
        "1",
    ];
    let mut srv = render(&scene, &out, &listen, &server_path);
    let line = srv.wait_for("listening on ");
    let addr = line.rsplit(' ').next().unwrap().to_string();
    let w = worker(
        &addr,
        "w1",
        dir.path(),
        &[],
        &[("RAYPATH", decoy_path.as_str())],
    );
    let (code, lines) = srv.finish();
    assert_eq!(code, Some(0), "{lines:#?}");
    let (code, lines) = w.finish();
    assert_eq!(code, Some(0), "{lines:#?}");
    let image = fs::read(&out).unwrap();
    assert!(
        image == fs::read(&single).unwrap(),
        "the worker's image differs"
    );

    let other = dir.path().join("decoy.hdr");
    let (code, lines) = render(&scene, &other, &["--clients", "1"], &decoy_path).finish();
    assert_eq!(code, Some(0), "{lines:#?}");
    assert!(
        fs::read(&other).unwrap() != image,
        "the function file made no difference"
    );

    let (code, lines) = render(&scene, &other, &[], ".").finish();
    assert_ne!(code, Some(0));
    let expected = format!(
        "render: {}:1:1: brightfunc \"pat\": cannot find function file \"rayinit.cal\" (RAYPATH .)",
        scene.display()
    );
    assert!(lines.contains(&expected), "{lines:#?}");
}
