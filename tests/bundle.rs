//! The scene bundle (issue 7 item 4): the conference room shipped as a
//! bundle renders bit-identically to the original; hostile paths, tampered
//! bytes and inline commands are refused with their exact messages; and
//! unpacking never writes outside the cache or follows a link in it. The
//! files found along RAYPATH: tests/bundle_raypath.rs.

mod common;

use radfarm::bundle::{load_unpacked, sha256_hex, Bundle, BundleError, BUNDLE_VERSION, MAIN_SCENE};
use radfarm::raytrace::RenderOptions;
use radfarm::render::Renderer;
use radfarm::scene::Primitive;
use serde::Serialize;
use serde_bytes::ByteBuf;
use std::collections::BTreeMap;
use std::fs;
use std::path::{Path, PathBuf};

/// The bundle layout written by hand, for bundles `Bundle` would not make.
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

/// Wire bytes of a bundle with these entries (path, bytes), with a hash
/// that matches, so that only the checks after the hash can refuse it.
fn raw_bundle(scene: &str, files: &[(&str, &[u8])]) -> Vec<u8> {
    let contents = RawContents {
        version: BUNDLE_VERSION,
        names: BTreeMap::new(),
        scene: scene.to_string(),
        entries: files
            .iter()
            .map(|(p, b)| RawEntry {
                path: p.to_string(),
                sha256: sha256_hex(b),
            })
            .collect(),
        contents: files
            .iter()
            .map(|(_, b)| (sha256_hex(b), ByteBuf::from(b.to_vec())))
            .collect(),
    };
    let encoded = rmp_serde::to_vec(&contents).unwrap();
    rmp_serde::to_vec(&(sha256_hex(&encoded), ByteBuf::from(encoded))).unwrap()
}

/// Every path below `root`, sorted, relative.
fn tree(root: &Path) -> Vec<String> {
    fn walk(root: &Path, dir: &Path, out: &mut Vec<String>) {
        for e in fs::read_dir(dir).unwrap() {
            let e = e.unwrap();
            let p = e.path();
            out.push(p.strip_prefix(root).unwrap().display().to_string());
            if fs::symlink_metadata(&p).unwrap().is_dir() {
                walk(root, &p, out);
            }
        }
    }
    let mut out = Vec::new();
    walk(root, root, &mut out);
    out.sort();
    out
}

fn pixels_bits(r: &Renderer) -> (usize, usize, Vec<[u32; 3]>) {
    let view = common::view("scenes/conference/overview.vf");
    let f = common::render(r, &view, 24, 24, 2, 0.0);
    let bits = f.image.pixels.iter().map(|p| p.map(f32::to_bits)).collect();
    (f.image.width, f.image.height, bits)
}

#[test]
fn conference_room_round_trip_renders_the_same() {
    let scene = vec![common::repo("scenes/conference/conference.rad")];
    let bundle = Bundle::from_scene(&scene).unwrap();
    assert!(
        !bundle.scene_text().contains('!'),
        "no inline command is left"
    );
    assert_eq!(bundle.hash().len(), 64);
    assert_eq!(
        Bundle::from_scene(&scene).unwrap().hash(),
        bundle.hash(),
        "the hash is a function of the scene"
    );
    let received = Bundle::from_bytes(&bundle.to_bytes()).unwrap();
    assert_eq!(received, bundle);
    let cache = tempfile::tempdir().unwrap();
    let main = received.unpack(cache.path()).unwrap();
    assert_eq!(main, cache.path().join(bundle.hash()).join(MAIN_SCENE));
    assert_eq!(
        tree(cache.path()),
        [bundle.hash(), format!("{}/{MAIN_SCENE}", bundle.hash())]
    );

    let original = common::load(
        &["scenes/conference/conference.rad"],
        RenderOptions::default(),
    );
    let loaded = load_unpacked(&main).unwrap();
    let same = |p: &Primitive| {
        let (m, t, n) = (p.modifier, p.ptype, p.name.clone());
        (m, t, n, p.sargs.clone(), p.iargs.clone(), p.rargs.clone())
    };
    let shipped_prims: Vec<_> = loaded.scene.primitives.iter().map(same).collect();
    let original_prims: Vec<_> = original.scene.primitives.iter().map(same).collect();
    assert_eq!(shipped_prims, original_prims);
    let shipped = Renderer::new(loaded.scene, RenderOptions::default()).unwrap();
    let (a, b) = (pixels_bits(&original), pixels_bits(&shipped));
    assert!(a.2.iter().any(|p| p[0] != 0), "the image is not black");
    assert_eq!(a, b, "bit-identical at -ab 0");

    // A second unpack reuses the tree; an altered one is rewritten.
    assert_eq!(received.unpack(cache.path()).unwrap(), main);
    fs::write(&main, "void plastic x 0 0 5 1 1 1 0 0\n").unwrap();
    assert_eq!(received.unpack(cache.path()).unwrap(), main);
    assert_eq!(fs::read_to_string(&main).unwrap(), bundle.scene_text());
    assert_eq!(tree(cache.path()).len(), 2, "nothing stale is left");
}

/// A root with `cache/` and `outside/victim`, for checking that nothing
/// outside the cache changes.
fn sandbox() -> (tempfile::TempDir, PathBuf, PathBuf) {
    let root = tempfile::tempdir().unwrap();
    let cache = root.path().join("cache");
    let outside = root.path().join("outside");
    fs::create_dir_all(&cache).unwrap();
    fs::create_dir_all(&outside).unwrap();
    fs::write(outside.join("victim"), "untouched").unwrap();
    (root, cache, outside)
}

fn outside_untouched(root: &Path) {
    assert_eq!(tree(&root.join("outside")), ["victim"]);
    assert_eq!(
        fs::read_to_string(root.join("outside/victim")).unwrap(),
        "untouched"
    );
}

#[test]
fn hostile_paths_are_refused() {
    let (root, cache, _) = sandbox();
    let cases = [
        ("../x", r#"bundle entry path "../x" contains "..""#),
        (
            "/etc/passwd",
            r#"bundle entry path "/etc/passwd" is absolute"#,
        ),
        (
            "a/../../b",
            r#"bundle entry path "a/../../b" contains "..""#,
        ),
        ("", r#"bundle entry path "" is empty"#),
        ("a\0b", r#"bundle entry path "a\0b" contains a NUL byte"#),
        (
            "a//b",
            r#"bundle entry path "a//b" has an empty or "." component"#,
        ),
        (
            "./a",
            r#"bundle entry path "./a" has an empty or "." component"#,
        ),
        (MAIN_SCENE, r#"bundle entry path "scene.rad" appears twice"#),
    ];
    for (path, message) in cases {
        let bytes = raw_bundle("", &[(path, b"pwned")]);
        let e = Bundle::from_bytes(&bytes).unwrap_err();
        assert_eq!(e.to_string(), message);
        let e = Bundle::from_parts(String::new(), [(path.to_string(), b"x".to_vec())]);
        assert_eq!(e.unwrap_err().to_string(), message);
    }
    let bytes = raw_bundle("", &[("a", b"1"), ("a/b", b"2")]);
    assert_eq!(
        Bundle::from_bytes(&bytes).unwrap_err().to_string(),
        r#"bundle entry path "a/b" is inside the file "a""#
    );
    let bytes = raw_bundle("", &[("b", b"1"), ("a", b"2")]);
    assert_eq!(
        Bundle::from_bytes(&bytes).unwrap_err().to_string(),
        "bundle is not in canonical form: entries are not sorted by path"
    );
    assert!(tree(&cache).is_empty());
    outside_untouched(root.path());
}

#[test]
fn links_in_the_cache_are_never_followed() {
    let (root, cache, outside) = sandbox();
    let bundle = Bundle::from_parts(
        "void plastic m 0 0 5 1 1 1 0 0\n".to_string(),
        [("tex/a.dat".to_string(), b"1 2 3".to_vec())],
    )
    .unwrap();
    let dir = cache.join(bundle.hash());
    // The bundle's own directory is a link to somewhere else.
    std::os::unix::fs::symlink(&outside, &dir).unwrap();
    let main = bundle.unpack(&cache).unwrap();
    assert!(fs::symlink_metadata(&dir).unwrap().is_dir());
    outside_untouched(root.path());
    // A file of an unpacked tree replaced by a link to a file outside.
    fs::remove_file(&main).unwrap();
    std::os::unix::fs::symlink(outside.join("victim"), &main).unwrap();
    assert_eq!(bundle.unpack(&cache).unwrap(), main);
    assert!(fs::symlink_metadata(&main).unwrap().is_file());
    // A directory of it replaced by a link to a directory outside.
    fs::remove_dir_all(dir.join("tex")).unwrap();
    std::os::unix::fs::symlink(&outside, dir.join("tex")).unwrap();
    fs::write(outside.join("a.dat"), "1 2 3").unwrap();
    bundle.unpack(&cache).unwrap();
    assert!(fs::symlink_metadata(dir.join("tex")).unwrap().is_dir());
    fs::remove_file(outside.join("a.dat")).unwrap();
    outside_untouched(root.path());
    assert_eq!(fs::read(dir.join("tex/a.dat")).unwrap(), b"1 2 3");
    assert_eq!(
        tree(&cache),
        [
            bundle.hash(),
            format!("{}/scene.rad", bundle.hash()),
            format!("{}/tex", bundle.hash()),
            format!("{}/tex/a.dat", bundle.hash())
        ]
    );
}

#[test]
fn tampered_bytes_are_refused() {
    let bundle = Bundle::from_parts(
        "void plastic red 0 0 5 .5 .1 .1 0 0\n".to_string(),
        [("a.cal".to_string(), b"f(x) = x;".to_vec())],
    )
    .unwrap();
    let bytes = bundle.to_bytes();
    let at = bytes.windows(3).position(|w| w == b"red").unwrap();
    let mut tampered = bytes.clone();
    tampered[at] = b'R';
    let (_, contents): (String, ByteBuf) = rmp_serde::from_slice(&tampered).unwrap();
    assert_eq!(
        Bundle::from_bytes(&tampered).unwrap_err().to_string(),
        format!(
            "bundle hash mismatch: expected {}, found {}",
            bundle.hash(),
            sha256_hex(&contents)
        )
    );
    let e = Bundle::from_bytes_expecting(&bytes, &"0".repeat(64)).unwrap_err();
    assert_eq!(
        e.to_string(),
        format!(
            "bundle hash mismatch: expected {}, found {}",
            "0".repeat(64),
            bundle.hash()
        )
    );
    assert!(Bundle::from_bytes_expecting(&bytes, &bundle.hash()).is_ok());
    // Whoever alters a file and hashes again is caught by its address.
    let mut raw = raw_bundle("", &[("a.cal", b"f(x) = x;")]);
    let at = raw.windows(3).position(|w| w == b"f(x").unwrap();
    raw[at] = b'g';
    let (_, contents): (String, ByteBuf) = rmp_serde::from_slice(&raw).unwrap();
    let rehashed = rmp_serde::to_vec(&(sha256_hex(&contents), contents)).unwrap();
    assert_eq!(
        Bundle::from_bytes(&rehashed).unwrap_err().to_string(),
        format!(
            "bundle file \"a.cal\" does not match its sha256 {} (found {})",
            sha256_hex(b"f(x) = x;"),
            sha256_hex(b"g(x) = x;")
        )
    );
    let mut long = bytes.clone();
    long.push(0xc0);
    assert_eq!(
        Bundle::from_bytes(&long).unwrap_err().to_string(),
        "bundle does not decode: 1 bytes after the end"
    );
    assert!(matches!(
        Bundle::from_bytes(&bytes[..bytes.len() - 1]),
        Err(BundleError::Decode(_))
    ));
}

#[test]
fn a_worker_runs_no_inline_command() {
    let cache = tempfile::tempdir().unwrap();
    let ran = cache.path().join("ran");
    let scene = format!(
        "void plastic m 0 0 5 1 1 1 0 0\n!echo m sphere s 0 0 4 0 0 0 1; touch {}\n",
        ran.display()
    );
    let bundle = Bundle::from_parts(scene, []).unwrap();
    let main = Bundle::from_bytes(&bundle.to_bytes())
        .unwrap()
        .unpack(cache.path())
        .unwrap();
    let e = load_unpacked(&main).unwrap_err();
    assert_eq!(
        e.to_string(),
        format!(
            "{}:2:1: inline command \"!echo m sphere s 0 0 4 0 0 0 1; touch {}\" is not allowed here",
            main.display(),
            ran.display()
        )
    );
    assert!(!ran.exists(), "the command did not run");
}
