//! The files a scene reads besides its own text, found as Radiance finds
//! them (func.c's `loadfunc`, data.c's `getdata`/`getpict`, font.c: each
//! through `getpath` along RAYPATH), plus `rayinit.cal`, which Radiance
//! loads before any function file whenever a primitive has functions.
//!
//! The server calls [`scene_files`] once, after loading the scene and
//! before any client renders (sequential or farm), so a missing file is
//! one error naming the file, the primitive and the path searched; the
//! bundle then carries exactly these files, each as `raypath/<sha256>`
//! with the table of the names the scene gives it, and a worker's
//! [`Bundle::raypath`] finds each by those names in its unpacked bundle,
//! and nothing else.

use super::{named_files_kinds, sha256_hex, Bundle, BundleError};
use crate::scene::raypath::RAYINIT;
use crate::scene::{write_rad, FileKind, PrimIndex, RayPath, SceneDescription, SceneError};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The directory of a bundle that holds the files found along RAYPATH.
pub const RAYPATH_DIR: &str = "raypath";

/// One file a scene reads: the name a primitive gives it, its kind, the
/// first primitive that names it, and where the server found it.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct SceneFile {
    /// The name as the scene writes it (what `RayPath::find` is asked).
    pub name: String,
    pub kind: FileKind,
    /// The first primitive naming it (for `rayinit.cal`: the first with
    /// functions).
    pub prim: PrimIndex,
    /// Where `raypath` found it.
    pub path: PathBuf,
}

/// Every file the primitives of `scene` name, each found along `raypath`
/// once (by its first primitive, in scene order), with `rayinit.cal`
/// before the files of the first primitive that has functions. A file that is not found is the error
/// [`RayPath::find_for`] makes, at the first primitive naming it.
pub fn scene_files(
    scene: &SceneDescription,
    raypath: &RayPath,
) -> Result<Vec<SceneFile>, SceneError> {
    let mut found: Vec<SceneFile> = Vec::new();
    let mut add = |name: &str, kind: FileKind, prim: PrimIndex| -> Result<(), SceneError> {
        if found.iter().any(|f| f.name == name) {
            return Ok(());
        }
        let path = raypath.find_for(name, kind, &scene.primitives[prim])?;
        found.push(SceneFile {
            name: name.to_string(),
            kind,
            prim,
            path,
        });
        Ok(())
    };
    for (i, p) in scene.primitives.iter().enumerate() {
        if p.ptype.has_func() {
            add(RAYINIT, FileKind::Function, i)?;
        }
        for (name, kind) in named_files_kinds(p.ptype.name(), &p.sargs) {
            add(name, kind, i)?;
        }
    }
    Ok(found)
}

impl Bundle {
    /// Bundle the expanded `scene` with `files` (what [`scene_files`]
    /// found for it), each read now and carried by content address.
    pub fn from_files(
        scene: &SceneDescription,
        files: &[SceneFile],
    ) -> Result<Bundle, BundleError> {
        let mut entries: BTreeMap<String, Vec<u8>> = BTreeMap::new();
        let mut names = BTreeMap::new();
        for f in files {
            let bytes = std::fs::read(&f.path).map_err(|source| {
                let p = &scene.primitives[f.prim];
                BundleError::FileUnreadable {
                    span: p.span.clone(),
                    ptype: p.ptype,
                    name: p.name.clone(),
                    what: f.kind,
                    file: f.name.clone(),
                    path: f.path.display().to_string(),
                    source,
                }
            })?;
            let entry = format!("{RAYPATH_DIR}/{}", sha256_hex(&bytes));
            names.insert(f.name.clone(), entry.clone());
            entries.insert(entry, bytes);
        }
        Bundle::assemble(write_rad(scene), entries, names)
    }

    /// The names the scene gives its files, each with its entry path,
    /// sorted by name.
    pub fn names(&self) -> Vec<(&str, &str)> {
        let names = &self.contents.names;
        names
            .iter()
            .map(|(n, p)| (n.as_str(), p.as_str()))
            .collect()
    }

    /// A worker's library path: `main` is what [`Bundle::unpack`]
    /// returned, and [`RayPath::find`] gives, for each name the scene
    /// used, its copy next to `main`, and for any other name nothing.
    pub fn raypath(&self, main: &Path) -> RayPath {
        let dir = main.parent().unwrap_or(Path::new(""));
        let names = &self.contents.names;
        RayPath::bundled(
            names
                .iter()
                .map(|(n, p)| (n.clone(), dir.join(p)))
                .collect(),
        )
    }
}
