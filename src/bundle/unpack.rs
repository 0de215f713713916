//! Unpacking a bundle into a worker's cache: `cache/<hash>/` holds the
//! expanded scene as [`MAIN_SCENE`] and the data files at their paths.
//!
//! Safety rests on three things: every path was checked by
//! [`check_path`](super::check_path) (relative, no `..`, no empty or `.`
//! component, no NUL), so joined to a directory it names something inside
//! it; the tree is written into a fresh directory that `mkdir` made for
//! this call alone (so nothing in it can be a link someone else placed),
//! with every file opened `O_CREAT | O_EXCL | O_NOFOLLOW`; and it then
//! becomes `cache/<hash>` by one `rename`, so a directory by that name is
//! either complete or absent. One that is there already is reused only if
//! every file in it is a regular file (no link anywhere on its path) with
//! the right sha256; anything else by that name is moved aside and removed
//! without following links.

use super::{sha256_hex, Bundle, BundleError, MAIN_SCENE};
use std::fs::{self, OpenOptions};
use std::io::{ErrorKind, Read, Write};
use std::os::unix::fs::OpenOptionsExt;
use std::path::{Path, PathBuf};

impl Bundle {
    /// Write the bundle into `cache_dir/<hash>/` (or reuse what a former
    /// call wrote there) and return the path of the main scene file.
    /// `cache_dir` is made if it is absent.
    pub fn unpack(&self, cache_dir: &Path) -> Result<PathBuf, BundleError> {
        fs::create_dir_all(cache_dir).map_err(|e| BundleError::io(cache_dir, e))?;
        let dir = cache_dir.join(&self.hash);
        if self.verify(&dir) {
            return Ok(dir.join(MAIN_SCENE));
        }
        let fresh = tempfile::Builder::new()
            .prefix(".unpack-")
            .tempdir_in(cache_dir)
            .map_err(|e| BundleError::io(cache_dir, e))?;
        write_file(fresh.path(), MAIN_SCENE, self.contents.scene.as_bytes())?;
        for e in &self.contents.entries {
            write_file(fresh.path(), &e.path, &self.contents.contents[&e.sha256])?;
        }
        // Another worker on this cache may have finished meanwhile; what it
        // made is as good as ours and may be in use.
        if self.verify(&dir) {
            return Ok(dir.join(MAIN_SCENE));
        }
        discard(cache_dir, &dir)?;
        match fs::rename(fresh.path(), &dir) {
            Ok(()) => {
                // The tree now lives at `dir`; nothing is left to remove.
                let _ = fresh.keep();
            }
            // Another worker on this cache got there first.
            Err(e) if self.verify(&dir) => drop(e),
            Err(e) => return Err(BundleError::io(&dir, e)),
        }
        Ok(dir.join(MAIN_SCENE))
    }

    /// Does `dir` hold this bundle: a real directory whose every file is a
    /// regular file, reached through real directories, with the right
    /// bytes? `false` if it is absent or anything differs.
    fn verify(&self, dir: &Path) -> bool {
        if !is_real_dir(dir) {
            return false;
        }
        let scene = sha256_hex(self.contents.scene.as_bytes());
        let files = std::iter::once((MAIN_SCENE, &scene)).chain(
            self.contents
                .entries
                .iter()
                .map(|e| (e.path.as_str(), &e.sha256)),
        );
        for (path, sha) in files {
            match read_regular(dir, path) {
                Some(bytes) if sha256_hex(&bytes) == *sha => {}
                _ => return false,
            }
        }
        true
    }
}

/// Is `path` a directory and not a link to one?
fn is_real_dir(path: &Path) -> bool {
    fs::symlink_metadata(path).is_ok_and(|m| m.is_dir())
}

/// The bytes of `root/rel` if every directory on the way is a real
/// directory and the file a regular file (opened without following a
/// link, so a link swapped in after the check is not followed either).
fn read_regular(root: &Path, rel: &str) -> Option<Vec<u8>> {
    let mut at = root.to_path_buf();
    let mut parts = rel.split('/').peekable();
    while let Some(part) = parts.next() {
        at.push(part);
        let meta = fs::symlink_metadata(&at).ok()?;
        let last = parts.peek().is_none();
        if (last && !meta.is_file()) || (!last && !meta.is_dir()) {
            return None;
        }
    }
    let mut file = OpenOptions::new()
        .read(true)
        .custom_flags(libc::O_NOFOLLOW)
        .open(&at)
        .ok()?;
    let mut bytes = Vec::new();
    file.read_to_end(&mut bytes).ok()?;
    Some(bytes)
}

/// Write `bytes` as `root/rel`, making its directories; `root` is a fresh
/// directory of ours, and nothing existing is followed or overwritten.
fn write_file(root: &Path, rel: &str, bytes: &[u8]) -> Result<(), BundleError> {
    let mut at = root.to_path_buf();
    let parts: Vec<&str> = rel.split('/').collect();
    let (name, dirs) = parts.split_last().expect("a checked path has a component");
    for d in dirs {
        at.push(d);
        match fs::create_dir(&at) {
            Ok(()) => {}
            Err(e) if e.kind() == ErrorKind::AlreadyExists && is_real_dir(&at) => {}
            Err(e) => return Err(BundleError::io(&at, e)),
        }
    }
    at.push(name);
    let mut file = OpenOptions::new()
        .write(true)
        .create_new(true)
        .custom_flags(libc::O_NOFOLLOW)
        .open(&at)
        .map_err(|e| BundleError::io(&at, e))?;
    file.write_all(bytes).map_err(|e| BundleError::io(&at, e))
}

/// Move whatever is at `dir` (an incomplete or altered tree, a link, a
/// file) aside and remove it, following no link; absent is fine.
fn discard(cache_dir: &Path, dir: &Path) -> Result<(), BundleError> {
    let Ok(meta) = fs::symlink_metadata(dir) else {
        return Ok(());
    };
    let aside = tempfile::Builder::new()
        .prefix(".stale-")
        .tempdir_in(cache_dir)
        .map_err(|e| BundleError::io(cache_dir, e))?;
    let target = aside.path().join("old");
    fs::rename(dir, &target).map_err(|e| BundleError::io(dir, e))?;
    if meta.is_dir() {
        // std's remove_dir_all removes links themselves, not what they name.
        fs::remove_dir_all(&target).map_err(|e| BundleError::io(&target, e))?;
    }
    // Dropping `aside` removes it and anything (a link, a file) left in it.
    drop(aside);
    Ok(())
}
