//! RayPath: the search order, names taken as they are, a worker's bundled
//! path that sees nothing of its machine, and the exact text of a file
//! that is nowhere on the path.

use super::*;
use crate::scene::{PrimType, Span};
use std::sync::Arc;

fn skyfunc(file: &str) -> Primitive {
    let sargs = vec!["skybright".to_string(), file.to_string()];
    let span = Span {
        file: Arc::from("scene.rad"),
        line: 12,
        col: 1,
    };
    Primitive::new(
        None,
        PrimType::Brightfunc,
        "skyfunc",
        sargs,
        vec![],
        vec![],
        span,
    )
    .unwrap()
}

#[test]
fn searches_in_order_and_takes_direct_names_as_they_are() {
    let a = tempfile::tempdir().unwrap();
    let b = tempfile::tempdir().unwrap();
    std::fs::write(b.path().join("sky.cal"), "x=1;").unwrap();
    std::fs::write(a.path().join("both.cal"), "").unwrap();
    std::fs::write(b.path().join("both.cal"), "").unwrap();
    let list = format!("{}::{}", a.path().display(), b.path().display());
    let rp = RayPath::parse(&list);
    assert_eq!(rp.dirs().len(), 2);
    assert_eq!(rp.find("sky.cal"), Some(b.path().join("sky.cal")));
    assert_eq!(rp.find("both.cal"), Some(a.path().join("both.cal")));
    assert_eq!(rp.find("none.cal"), None);
    let abs = b.path().join("sky.cal");
    let empty = RayPath::new(Vec::new());
    assert_eq!(empty.find(abs.to_str().unwrap()), Some(abs.clone()));
    assert_eq!(empty.find("sky.cal"), None);
    assert_eq!(
        rp.display(),
        format!("{}:{}", a.path().display(), b.path().display())
    );
}

#[test]
fn relative_directories_and_dot_names_start_from_the_base() {
    let base = tempfile::tempdir().unwrap();
    std::fs::create_dir(base.path().join("lib")).unwrap();
    std::fs::write(base.path().join("lib/lamp.rad"), "").unwrap();
    std::fs::write(base.path().join("here.rad"), "").unwrap();
    let rp = RayPath::parse(".:lib");
    let b = base.path();
    assert_eq!(rp.find_from(b, "lamp.rad"), Some(b.join("lib/lamp.rad")));
    assert_eq!(rp.find_from(b, "here.rad"), Some(b.join("here.rad")));
    assert_eq!(rp.find_from(b, "./here.rad"), Some(b.join("./here.rad")));
    // A `.`-name is not searched: ./lamp.rad is not lib/lamp.rad.
    assert_eq!(rp.find_from(b, "./lamp.rad"), None);
    assert_eq!(RayPath::default().find_from(b, "lamp.rad"), None);
    assert_eq!(RayPath::default().display(), ".");
}

#[test]
fn a_bundled_path_finds_only_what_the_bundle_holds() {
    let machine = tempfile::tempdir().unwrap();
    let mine = machine.path().join("mine.cal");
    std::fs::write(&mine, "x=1;").unwrap();
    let unpacked = machine.path().join("cache-copy");
    let table = BTreeMap::from([("skybright.cal".to_string(), unpacked.clone())]);
    let rp = RayPath::bundled(table);
    assert!(rp.is_bundled());
    assert_eq!(rp.find("skybright.cal"), Some(unpacked));
    // This machine's files are not seen, even by absolute name.
    assert_eq!(rp.find(mine.to_str().unwrap()), None);
    assert_eq!(rp.find("mine.cal"), None);
    let back: RayPath = rmp_serde::from_slice(&rmp_serde::to_vec(&rp).unwrap()).unwrap();
    assert_eq!(back, rp);
}

#[test]
fn a_missing_file_names_the_file_the_primitive_and_the_path() {
    let rp = RayPath::parse(".:/usr/local/lib/ray");
    let p = skyfunc("skybright.cal");
    assert_eq!(
        rp.find_for("skybright.cal", FileKind::Function, &p)
            .unwrap_err()
            .to_string(),
        "scene.rad:12:1: brightfunc \"skyfunc\": cannot find function file \
         \"skybright.cal\" (RAYPATH .:/usr/local/lib/ray)"
    );
    let worker = RayPath::bundled(BTreeMap::new());
    assert_eq!(
        worker
            .find_for("tree.hdr", FileKind::Picture, &p)
            .unwrap_err()
            .to_string(),
        "scene.rad:12:1: brightfunc \"skyfunc\": cannot find picture file \
         \"tree.hdr\" (not in the job's bundle)"
    );
    let dir = tempfile::tempdir().unwrap();
    std::fs::write(dir.path().join("skybright.cal"), "").unwrap();
    let found = RayPath::new(vec![dir.path().to_path_buf()]);
    assert_eq!(
        found
            .find_for("skybright.cal", FileKind::Function, &p)
            .unwrap(),
        dir.path().join("skybright.cal")
    );
}
