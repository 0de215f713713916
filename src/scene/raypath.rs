//! Radiance's library search path (getpath.c and `getrlibpath()`): the
//! `RAYPATH` environment variable, a `:`-separated list of directories,
//! else Radiance's default `.:/usr/local/lib/ray`. Function, data, picture
//! and font files are looked up along it, and so are the scene files
//! `xform` reads; a name that is absolute, or that starts with `.`
//! (relative to the working directory) or `~`, is taken as it is, not
//! searched.
//!
//! A worker's path is different: [`RayPath::bundled`] holds exactly the
//! files the server found for the scene, unpacked from the job's bundle,
//! by the names the scene gives them, and finds nothing else, so a render
//! never depends on the files of the machine it runs on.
//!
//! [`RayPath::find_for`] is the one look-up with an error: a file a
//! primitive names that is nowhere on the path (Radiance's "cannot find
//! function file" and its kin, with the primitive and the path searched).

use super::{Primitive, SceneError, SceneErrorKind};
use std::collections::BTreeMap;
use std::fmt;
use std::path::{Path, PathBuf};

/// Radiance's default library path when `RAYPATH` is unset.
pub const DEFAULT_RAYPATH: &str = ".:/usr/local/lib/ray";

/// The function file Radiance loads before any other (func.c's
/// `INITFILE`), whenever a primitive has functions.
pub const RAYINIT: &str = "rayinit.cal";

/// A search path for Radiance's library files.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct RayPath {
    dirs: Vec<PathBuf>,
    /// On a worker: the unpacked copy of each file the scene names, by
    /// that name; nothing else is found (and `dirs` is empty).
    #[serde(default)]
    bundled: Option<BTreeMap<String, PathBuf>>,
}

/// What kind of file a primitive's argument names (Radiance's wording in
/// its "cannot find ... file" messages).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum FileKind {
    /// A `.cal` file (func.c).
    Function,
    /// A data file of the `*data` types (data.c).
    Data,
    /// A picture of `colorpict`/`mixpict` (data.c).
    Picture,
    /// A font of the text patterns (font.c).
    Font,
    /// The text file of a text pattern (text.c).
    Text,
    /// The octree of an `instance` (instance.c).
    Octree,
    /// The file of a `mesh` (mesh.c).
    Mesh,
    /// The BSDF file of `BSDF`/`aBSDF` (loadbsdf.c).
    Bsdf,
}

impl fmt::Display for FileKind {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(match self {
            FileKind::Function => "function file",
            FileKind::Data => "data file",
            FileKind::Picture => "picture file",
            FileKind::Font => "font file",
            FileKind::Text => "text file",
            FileKind::Octree => "octree file",
            FileKind::Mesh => "mesh file",
            FileKind::Bsdf => "BSDF file",
        })
    }
}

impl Default for RayPath {
    /// The working directory alone (Radiance's default without its
    /// installation directory): what a library caller gets unless it
    /// passes the environment's path ([`RayPath::from_env`]).
    fn default() -> Self {
        RayPath::parse(".")
    }
}

impl RayPath {
    /// The directories of a `:`-separated list (empty entries are skipped).
    pub fn parse(list: &str) -> RayPath {
        RayPath::new(
            list.split(':')
                .filter(|d| !d.is_empty())
                .map(PathBuf::from)
                .collect(),
        )
    }

    /// `RAYPATH` from the environment, else [`DEFAULT_RAYPATH`].
    pub fn from_env() -> RayPath {
        match std::env::var("RAYPATH") {
            Ok(v) => RayPath::parse(&v),
            Err(_) => RayPath::parse(DEFAULT_RAYPATH),
        }
    }

    /// Exactly these directories, in order.
    pub fn new(dirs: Vec<PathBuf>) -> RayPath {
        RayPath {
            dirs,
            bundled: None,
        }
    }

    /// A worker's path: `find(name)` is `files[name]` and nothing else,
    /// whatever the name and whatever this machine holds.
    pub fn bundled(files: BTreeMap<String, PathBuf>) -> RayPath {
        RayPath {
            dirs: Vec::new(),
            bundled: Some(files),
        }
    }

    /// Is this a worker's path ([`RayPath::bundled`])?
    pub fn is_bundled(&self) -> bool {
        self.bundled.is_some()
    }

    pub fn dirs(&self) -> &[PathBuf] {
        &self.dirs
    }

    /// The readable file `name` stands for, as Radiance's `getpath` finds
    /// it: taken as it is when absolute or starting with `.` or `~`,
    /// else the first directory of the path that holds it. On a bundled
    /// path, the unpacked copy of `name`, if the scene named it.
    pub fn find(&self, name: &str) -> Option<PathBuf> {
        self.find_from(Path::new(""), name)
    }

    /// [`RayPath::find`] as a program started in `base` finds `name`:
    /// relative directories of the path and `.`-names are taken from
    /// `base` (an in-process `xform` runs in the directory of the file
    /// holding the command, as the other inline commands do).
    pub fn find_from(&self, base: &Path, name: &str) -> Option<PathBuf> {
        if let Some(files) = &self.bundled {
            return files.get(name).cloned();
        }
        if name.is_empty() {
            return None;
        }
        if let Some(direct) = direct_name(name) {
            let p = base.join(direct);
            return p.is_file().then_some(p);
        }
        self.dirs
            .iter()
            .map(|d| match d.as_os_str() == "." {
                // The working directory itself: `sky.cal`, not `./sky.cal`.
                true => base.join(name),
                false => base.join(d).join(name),
            })
            .find(|p| p.is_file())
    }

    /// The file `name` that primitive `prim` reads as a `what`, or the
    /// error that says which file of which primitive is missing and what
    /// was searched: `scene.rad:12:1: brightfunc "skyfunc": cannot find
    /// function file "skybright.cal" (RAYPATH .:/usr/local/lib/ray)`.
    pub fn find_for(
        &self,
        name: &str,
        what: FileKind,
        prim: &Primitive,
    ) -> Result<PathBuf, SceneError> {
        self.find(name).ok_or_else(|| {
            SceneError::new(
                prim.span.clone(),
                SceneErrorKind::FileNotOnPath {
                    ptype: prim.ptype,
                    name: prim.name.clone(),
                    what,
                    file: name.to_string(),
                    searched: self.searched(),
                },
            )
        })
    }

    /// What a failed look-up searched, for messages: `RAYPATH a:b`, or
    /// the job's bundle.
    pub fn searched(&self) -> String {
        match &self.bundled {
            Some(_) => "not in the job's bundle".to_string(),
            None => format!("RAYPATH {}", self.display()),
        }
    }

    /// The path as Radiance would print it (`:`-separated).
    pub fn display(&self) -> String {
        self.dirs
            .iter()
            .map(|d| d.to_string_lossy())
            .collect::<Vec<_>>()
            .join(":")
    }
}

/// A name that is not searched for: absolute, `.`-relative, or `~`.
fn direct_name(name: &str) -> Option<PathBuf> {
    let p = Path::new(name);
    if p.is_absolute() || name.starts_with('.') {
        return Some(p.to_path_buf());
    }
    let rest = name.strip_prefix('~')?;
    let (user, tail) = rest.split_once('/').unwrap_or((rest, ""));
    let home = if user.is_empty() {
        std::env::var_os("HOME").map(PathBuf::from)?
    } else {
        Path::new("/home").join(user)
    };
    Some(home.join(tail))
}

#[cfg(test)]
#[path = "raypath_tests.rs"]
mod tests;
