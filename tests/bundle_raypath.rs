//! The bundle's RAYPATH side (issue 17): the files a scene names are found
//! along the server's RAYPATH (outside the scene's directory, by absolute
//! name, with `rayinit.cal`), travel by content address under the names
//! the scene gives them, and a worker's path finds exactly those; a file
//! not on the path is one error naming it, the primitive and the path; a
//! name table that points nowhere, and a bundle of the former format, are
//! refused with their exact messages.

use radfarm::bundle::{load_unpacked, sha256_hex, Bundle, BUNDLE_VERSION};
use radfarm::scene::{PrimType, Primitive, RayPath, SceneDescription, Span};
use serde::Serialize;
use serde_bytes::ByteBuf;
use std::collections::BTreeMap;
use std::fs;
use std::path::PathBuf;
use std::sync::Arc;

fn prim(ptype: &str, name: &str, sargs: &[&str], rargs: &[f64]) -> Primitive {
    let ptype = PrimType::from_name(ptype).unwrap();
    let sargs = sargs.iter().map(|s| s.to_string()).collect();
    let span = Span {
        file: Arc::from("room.rad"),
        line: 3,
        col: 1,
    };
    Primitive::new(None, ptype, name, sargs, vec![], rargs.to_vec(), span).unwrap()
}

/// The bundle layout written by hand (see tests/bundle.rs).
#[derive(Serialize)]
struct RawEntry {
    path: String,
    sha256: String,
}

#[derive(Serialize)]
struct RawContents {
    version: u32,
    scene: String,
    entries: Vec<RawEntry>,
    contents: BTreeMap<String, ByteBuf>,
    names: BTreeMap<String, String>,
}

/// Wire bytes, hashed right, of a bundle holding `bytes` at `entry` and
/// the name table `names` (name, entry path).
fn raw_bundle_named(entry: &str, bytes: &[u8], names: &[(&str, &str)]) -> Vec<u8> {
    let contents = RawContents {
        version: BUNDLE_VERSION,
        scene: String::new(),
        entries: vec![RawEntry {
            path: entry.to_string(),
            sha256: sha256_hex(bytes),
        }],
        contents: BTreeMap::from([(sha256_hex(bytes), ByteBuf::from(bytes.to_vec()))]),
        names: names
            .iter()
            .map(|(n, p)| (n.to_string(), p.to_string()))
            .collect(),
    };
    wire(&contents)
}

/// The wire form: the hash of the encoded contents, and them.
fn wire(contents: &impl Serialize) -> Vec<u8> {
    let encoded = rmp_serde::to_vec(contents).unwrap();
    rmp_serde::to_vec(&(sha256_hex(&encoded), ByteBuf::from(encoded))).unwrap()
}

#[test]
fn raypath_files_travel_by_content_address_under_their_names() {
    // The library is outside the scene's directory; one file is named by
    // its absolute path and has the bytes of another (one entry, two names).
    let lib = tempfile::tempdir().unwrap();
    let elsewhere = tempfile::tempdir().unwrap();
    fs::create_dir(lib.path().join("tex")).unwrap();
    fs::write(lib.path().join("tex/wood.hdr"), b"#?RADIANCE\n").unwrap();
    fs::write(lib.path().join("picture.cal"), b"u = Px;").unwrap();
    fs::write(lib.path().join("rayinit.cal"), b"init;").unwrap();
    let local = elsewhere.path().join("local.cal");
    fs::write(&local, b"u = Px;").unwrap();
    let local = local.to_str().unwrap();
    let pict = ["red", "grn", "blu", "tex/wood.hdr", "picture.cal", "u", "v"];
    let scene = SceneDescription {
        primitives: vec![
            prim("plastic", "m", &[], &[1.0, 1.0, 1.0, 0.0, 0.0]),
            prim("colorpict", "wood", &pict, &[]),
            prim("brightfunc", "dim", &["refl", local], &[]),
        ],
    };
    let raypath = RayPath::new(vec![lib.path().to_path_buf()]);
    let bundle = Bundle::from_loaded(&scene, &raypath).unwrap();
    let entry = |bytes: &[u8]| format!("raypath/{}", sha256_hex(bytes));
    let (cal, init, hdr) = (entry(b"u = Px;"), entry(b"init;"), entry(b"#?RADIANCE\n"));
    let mut names = vec![
        (local, cal.as_str()),
        ("picture.cal", cal.as_str()),
        ("rayinit.cal", init.as_str()),
        ("tex/wood.hdr", hdr.as_str()),
    ];
    names.sort();
    assert_eq!(bundle.names(), names);
    let mut files = vec![(cal.as_str(), 7), (init.as_str(), 5), (hdr.as_str(), 11)];
    files.sort();
    assert_eq!(bundle.files(), files);

    // The worker's side: every name finds its copy, nothing else is found.
    let cache = tempfile::tempdir().unwrap();
    let received = Bundle::from_bytes(&bundle.to_bytes()).unwrap();
    let main = received.unpack(cache.path()).unwrap();
    let worker = received.raypath(&main);
    for (name, bytes) in [
        ("tex/wood.hdr", &b"#?RADIANCE\n"[..]),
        ("picture.cal", b"u = Px;"),
        (local, b"u = Px;"),
        ("rayinit.cal", b"init;"),
    ] {
        let copy = worker.find(name).unwrap();
        assert!(copy.starts_with(cache.path()), "{name}: {copy:?}");
        assert_eq!(fs::read(copy).unwrap(), bytes, "{name}");
    }
    let beside = lib.path().join("picture.cal");
    assert_eq!(worker.find(beside.to_str().unwrap()), None);
    assert_eq!(worker.find("wood.hdr"), None);
    // The worker reads the scene that names them.
    let loaded = load_unpacked(&main).unwrap();
    assert!(
        loaded.scene.primitives.iter().any(|p| p.name == "wood"),
        "{:?}",
        loaded.scene
    );
}

#[test]
fn a_file_not_on_the_raypath_is_one_error_naming_it() {
    let lib = tempfile::tempdir().unwrap();
    fs::write(lib.path().join("rayinit.cal"), b"init;").unwrap();
    fs::write(lib.path().join("sky.cal"), b"s = 1;").unwrap();
    let raypath = RayPath::new(vec![PathBuf::from("."), lib.path().to_path_buf()]);
    let searched = format!(".:{}", lib.path().display());
    let scene = |prims: Vec<Primitive>| SceneDescription { primitives: prims };
    let e =
        |s: &SceneDescription, rp: &RayPath| Bundle::from_loaded(s, rp).unwrap_err().to_string();
    let gone = scene(vec![prim("brightfunc", "dim", &["refl", "gone.cal"], &[])]);
    assert_eq!(
        e(&gone, &raypath),
        format!(
            r#"room.rad:3:1: brightfunc "dim": cannot find function file "gone.cal" (RAYPATH {searched})"#
        )
    );
    let font = scene(vec![prim(
        "brighttext",
        "sign",
        &["helvet.fnt", ".", "Hi"],
        &[],
    )]);
    assert_eq!(
        e(&font, &raypath),
        format!(
            r#"room.rad:3:1: brighttext "sign": cannot find font file "helvet.fnt" (RAYPATH {searched})"#
        )
    );
    // rayinit.cal comes first, at the first primitive with functions.
    let no_init = RayPath::new(vec![lib.path().to_path_buf()]);
    let sky = scene(vec![
        prim("plastic", "m", &[], &[1.0, 1.0, 1.0, 0.0, 0.0]),
        prim("brightfunc", "sky", &["refl", "sky.cal"], &[]),
    ]);
    fs::remove_file(lib.path().join("rayinit.cal")).unwrap();
    assert_eq!(
        e(&sky, &no_init),
        format!(
            r#"room.rad:3:1: brightfunc "sky": cannot find function file "rayinit.cal" (RAYPATH {})"#,
            lib.path().display()
        )
    );
}

#[test]
fn a_name_table_that_points_nowhere_is_refused() {
    let cal: &[u8] = b"x = 1;";
    let entry = format!("raypath/{}", sha256_hex(cal));
    let ok = raw_bundle_named(&entry, cal, &[("x.cal", &entry)]);
    assert_eq!(
        Bundle::from_bytes(&ok).unwrap().names(),
        [("x.cal", entry.as_str())]
    );
    for (name, path, problem) in [
        ("x.cal", "raypath/other", "stands for no entry"),
        ("", entry.as_str(), "is empty"),
        ("x\0.cal", entry.as_str(), "contains a NUL byte"),
    ] {
        let bytes = raw_bundle_named(&entry, cal, &[(name, path)]);
        assert_eq!(
            Bundle::from_bytes(&bytes).unwrap_err().to_string(),
            format!("bundle file name {name:?} {problem}")
        );
    }
    // A bundle of the former format (version 1, no name table) is
    // refused by its version.
    let old = (
        1u32,
        String::new(),
        Vec::<RawEntry>::new(),
        BTreeMap::<String, ByteBuf>::new(),
    );
    assert_eq!(
        Bundle::from_bytes(&wire(&old)).unwrap_err().to_string(),
        "bundle version 1 is not supported (this build reads version 2)"
    );
}
