//! The scene bundle a server ships to its workers (no Radiance part: rpict
//! reads its files itself; DESIGN.md section 5, issue 7 item 4, issue 17).
//!
//! The server loads the scene with every inline command run (`!xform`,
//! `!genbox` in-process, others through `sh`), writes the expanded scene as
//! one text ([`write_rad`](crate::scene::write_rad)), and adds every file
//! the scene's primitives name, found along the server's RAYPATH as
//! Radiance finds them ([`scene_files`], with `rayinit.cal`),
//! content-addressed by sha256 under entry paths `raypath/<sha256>`, with
//! the table of the names the scene gives them. A bundle is hashed over its one canonical MessagePack
//! encoding; a worker checks that hash and every content address, unpacks
//! into `cache/<hash>/` ([`Bundle::unpack`], which never writes outside the
//! cache or follows a symbolic link in it), loads the unpacked scene with
//! [`load_unpacked`], which runs no command at all, and finds the scene's
//! files through [`Bundle::raypath`], which sees nothing else.
//!
//! Files: `error` (messages), `paths` (allowed paths, which arguments name
//! files), `files` (finding them along RAYPATH, and the worker's side),
//! `unpack` (the cache).

mod error;
mod files;
mod paths;
mod unpack;

pub use error::{BundleError, PathProblem};
pub use files::{scene_files, SceneFile};
pub use paths::{check_path, named_files, named_files_kinds, MAX_COMPONENT_BYTES, MAX_PATH_BYTES};

use crate::scene::{
    self, parse_str_with, CommandPolicy, LoadOptions, Loaded, RayPath, SceneDescription,
};
use serde::{Deserialize, Serialize};
use serde_bytes::ByteBuf;
use sha2::{Digest, Sha256};
use std::collections::BTreeMap;
use std::path::{Path, PathBuf};

/// The bundle format this build writes and reads (2: files found along
/// RAYPATH, with their names' table).
pub const BUNDLE_VERSION: u32 = 2;

/// The name of the expanded scene inside a bundle's directory; entry
/// paths are relative to the same directory.
pub const MAIN_SCENE: &str = "scene.rad";

/// A file of the bundle: its path below the bundle's directory and the
/// sha256 (lower-case hex) of its bytes.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
struct Entry {
    path: String,
    sha256: String,
}

/// What a bundle holds, in its canonical order: entries sorted by path,
/// contents sorted by address, each content used by some entry.
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
struct Contents {
    version: u32,
    /// The expanded scene (no inline commands), written as [`MAIN_SCENE`].
    scene: String,
    entries: Vec<Entry>,
    /// sha256 (hex) to bytes.
    contents: BTreeMap<String, ByteBuf>,
    /// The name a primitive gives a file (as written in the scene) to the
    /// path of its entry: what [`Bundle::raypath`] finds on a worker.
    #[serde(default)]
    names: BTreeMap<String, String>,
}

/// What goes on the wire: the hash and the encoded contents it covers.
#[derive(Serialize, Deserialize)]
struct Wire {
    hash: String,
    contents: ByteBuf,
}

/// An expanded scene and its data files, checked.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Bundle {
    contents: Contents,
    /// The canonical encoding of `contents`.
    encoded: Vec<u8>,
    hash: String,
}

/// Lower-case hex sha256 of `bytes`.
pub fn sha256_hex(bytes: &[u8]) -> String {
    let digest = Sha256::digest(bytes);
    digest.iter().map(|b| format!("{b:02x}")).collect()
}

impl Bundle {
    /// Load `files` as `render` does (inline commands run) with the
    /// default load options, and bundle the expanded scene with the files
    /// it names, found in the working directory ([`RayPath::default`]).
    pub fn from_scene(files: &[PathBuf]) -> Result<Bundle, BundleError> {
        Bundle::from_scene_with(files, &LoadOptions::default())
    }

    /// [`Bundle::from_scene`] with load options (`-skip-unsupported`, and
    /// the RAYPATH both `!xform` and the named files are found along).
    pub fn from_scene_with(files: &[PathBuf], opts: &LoadOptions) -> Result<Bundle, BundleError> {
        let loaded = scene::load_files(files, opts)?;
        Bundle::from_loaded(&loaded.scene, &opts.raypath)
    }

    /// Bundle a scene already loaded (its inline commands run once, by
    /// that load) with the files it names, found along `raypath`.
    pub fn from_loaded(scene: &SceneDescription, raypath: &RayPath) -> Result<Bundle, BundleError> {
        Bundle::from_files(scene, &scene_files(scene, raypath)?)
    }

    /// A bundle of scene text and files (path to bytes), checked as
    /// [`Bundle::from_bytes`] checks what it decodes. The scene text is
    /// taken as it is: a worker refuses any inline command in it when it
    /// loads it ([`load_unpacked`]).
    pub fn from_parts(
        scene: String,
        files: impl IntoIterator<Item = (String, Vec<u8>)>,
    ) -> Result<Bundle, BundleError> {
        Bundle::assemble(scene, files, BTreeMap::new())
    }

    /// [`Bundle::from_parts`] with the table of names (name to entry
    /// path) a worker's [`Bundle::raypath`] finds.
    fn assemble(
        scene: String,
        files: impl IntoIterator<Item = (String, Vec<u8>)>,
        names: BTreeMap<String, String>,
    ) -> Result<Bundle, BundleError> {
        let mut entries = Vec::new();
        let mut contents = BTreeMap::new();
        for (path, bytes) in files {
            let sha256 = sha256_hex(&bytes);
            entries.push(Entry {
                path,
                sha256: sha256.clone(),
            });
            contents.insert(sha256, ByteBuf::from(bytes));
        }
        entries.sort_by(|a, b| a.path.cmp(&b.path));
        let contents = Contents {
            version: BUNDLE_VERSION,
            scene,
            entries,
            contents,
            names,
        };
        contents.check()?;
        let encoded =
            rmp_serde::to_vec(&contents).map_err(|e| BundleError::Decode(e.to_string()))?;
        let hash = sha256_hex(&encoded);
        Ok(Bundle {
            contents,
            encoded,
            hash,
        })
    }

    /// Lower-case hex sha256 of the canonical encoding of the contents.
    pub fn hash(&self) -> String {
        self.hash.clone()
    }

    /// The expanded scene text.
    pub fn scene_text(&self) -> &str {
        &self.contents.scene
    }

    /// The data files' paths and sizes in bytes, sorted by path.
    pub fn files(&self) -> Vec<(&str, usize)> {
        let c = &self.contents;
        c.entries
            .iter()
            .map(|e| (e.path.as_str(), c.contents[&e.sha256].len()))
            .collect()
    }

    /// The bundle as MessagePack: its hash and its canonical contents.
    pub fn to_bytes(&self) -> Vec<u8> {
        let wire = Wire {
            hash: self.hash.clone(),
            contents: ByteBuf::from(self.encoded.clone()),
        };
        rmp_serde::to_vec(&wire).expect("a bundle always encodes")
    }

    /// Decode and check a bundle: its contents hash to the hash it
    /// carries, are in canonical form, every file matches its content
    /// address, and every path is one [`check_path`] allows.
    pub fn from_bytes(bytes: &[u8]) -> Result<Bundle, BundleError> {
        let wire: Wire = decode_exact(bytes)?;
        let found = sha256_hex(&wire.contents);
        if found != wire.hash {
            return Err(BundleError::HashMismatch {
                expected: wire.hash,
                found,
            });
        }
        let contents: Contents = decode_exact(&wire.contents)?;
        if contents.version != BUNDLE_VERSION {
            return Err(BundleError::Version {
                found: contents.version,
                expected: BUNDLE_VERSION,
            });
        }
        contents.check()?;
        let encoded =
            rmp_serde::to_vec(&contents).map_err(|e| BundleError::Decode(e.to_string()))?;
        if encoded != *wire.contents {
            return Err(BundleError::NotCanonical("it re-encodes differently"));
        }
        Ok(Bundle {
            contents,
            encoded,
            hash: found,
        })
    }

    /// [`Bundle::from_bytes`], and the hash must be `expected` (what the
    /// server announced).
    pub fn from_bytes_expecting(bytes: &[u8], expected: &str) -> Result<Bundle, BundleError> {
        let b = Bundle::from_bytes(bytes)?;
        if b.hash != expected {
            return Err(BundleError::HashMismatch {
                expected: expected.to_string(),
                found: b.hash,
            });
        }
        Ok(b)
    }
}

/// One MessagePack value that is all of `bytes`.
fn decode_exact<T: serde::de::DeserializeOwned>(bytes: &[u8]) -> Result<T, BundleError> {
    let mut cursor = std::io::Cursor::new(bytes);
    let value = T::deserialize(&mut rmp_serde::Deserializer::new(&mut cursor))
        .map_err(|e| BundleError::Decode(e.to_string()))?;
    let rest = bytes.len() as u64 - cursor.position();
    if rest != 0 {
        return Err(BundleError::Decode(format!("{rest} bytes after the end")));
    }
    Ok(value)
}

impl Contents {
    /// Paths allowed, unique, sorted and not inside one another; every
    /// name stands for an entry; every content matches its address and is
    /// used; every entry's content is there.
    fn check(&self) -> Result<(), BundleError> {
        let mut previous: Option<&str> = None;
        for e in &self.entries {
            check_path(&e.path).map_err(|problem| BundleError::BadPath {
                path: e.path.clone(),
                problem,
            })?;
            if e.path == MAIN_SCENE || previous == Some(e.path.as_str()) {
                return Err(BundleError::Duplicate {
                    path: e.path.clone(),
                });
            }
            if previous.is_some_and(|p| p > e.path.as_str()) {
                return Err(BundleError::NotCanonical("entries are not sorted by path"));
            }
            previous = Some(&e.path);
            if !self.contents.contains_key(&e.sha256) {
                return Err(BundleError::Content {
                    sha256: e.sha256.clone(),
                    problem: "is named by an entry but absent",
                });
            }
        }
        // A file that is also a directory of another: with sorted paths,
        // "a" is followed (not always at once) by "a/..." entries, so
        // check every ancestor of every path.
        let names: std::collections::HashSet<&str> =
            self.entries.iter().map(|e| e.path.as_str()).collect();
        for e in &self.entries {
            for (i, _) in e.path.match_indices('/') {
                let dir = &e.path[..i];
                if names.contains(dir) || dir == MAIN_SCENE {
                    return Err(BundleError::Nested {
                        path: e.path.clone(),
                        file: dir.to_string(),
                    });
                }
            }
        }
        for (name, path) in &self.names {
            let problem = if name.is_empty() {
                "is empty"
            } else if name.contains('\0') {
                "contains a NUL byte"
            } else if !names.contains(path.as_str()) {
                "stands for no entry"
            } else {
                continue;
            };
            return Err(BundleError::BadName {
                name: name.clone(),
                problem,
            });
        }
        for (sha, bytes) in &self.contents {
            let found = sha256_hex(bytes);
            if found != *sha {
                let path = self
                    .entries
                    .iter()
                    .find(|e| e.sha256 == *sha)
                    .map_or_else(String::new, |e| e.path.clone());
                return Err(BundleError::FileHashMismatch {
                    path,
                    expected: sha.clone(),
                    found,
                });
            }
            if !self.entries.iter().any(|e| e.sha256 == *sha) {
                return Err(BundleError::Content {
                    sha256: sha.clone(),
                    problem: "is named by no entry",
                });
            }
        }
        Ok(())
    }
}

/// Load a scene that [`Bundle::unpack`] wrote, as a worker must: no
/// inline command runs (one in the text is an error), and no file outside
/// the text is read.
pub fn load_unpacked(path: &Path) -> Result<Loaded, BundleError> {
    load_unpacked_with(path, &LoadOptions::default())
}

/// [`load_unpacked`] with load options (`--skip-unsupported`).
pub fn load_unpacked_with(path: &Path, opts: &LoadOptions) -> Result<Loaded, BundleError> {
    let bytes = std::fs::read(path).map_err(|e| BundleError::io(path, e))?;
    let text = String::from_utf8_lossy(&bytes);
    let name = path.to_string_lossy();
    let loaded = parse_str_with(&text, &name, opts, CommandPolicy::Refuse)?;
    Ok(loaded)
}
