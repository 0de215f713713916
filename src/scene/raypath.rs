//! Radiance's library search path (getpath.c and `getrlibpath()`): the
//! `RAYPATH` environment variable, a `:`-separated list of directories,
//! else Radiance's default `.:/usr/local/lib/ray`. Function, data, picture
//! and font files are looked up along it; a name that is absolute, or that
//! starts with `.` (relative to the working directory) or `~`, is taken as
//! it is, not searched.

use std::path::{Path, PathBuf};

/// Radiance's default library path when `RAYPATH` is unset.
pub const DEFAULT_RAYPATH: &str = ".:/usr/local/lib/ray";

/// A search path for Radiance's library files.
#[derive(Clone, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
pub struct RayPath {
    dirs: Vec<PathBuf>,
}

impl RayPath {
    /// The directories of a `:`-separated list (empty entries are skipped).
    pub fn parse(list: &str) -> RayPath {
        RayPath {
            dirs: list
                .split(':')
                .filter(|d| !d.is_empty())
                .map(PathBuf::from)
                .collect(),
        }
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
        RayPath { dirs }
    }

    pub fn dirs(&self) -> &[PathBuf] {
        &self.dirs
    }

    /// The readable file `name` stands for, as Radiance's `getpath` finds
    /// it: taken as it is when absolute or starting with `.` or `~`,
    /// else the first directory of the path that holds it.
    pub fn find(&self, name: &str) -> Option<PathBuf> {
        if name.is_empty() {
            return None;
        }
        if let Some(direct) = direct_name(name) {
            return direct.is_file().then_some(direct);
        }
        self.dirs.iter().map(|d| d.join(name)).find(|p| p.is_file())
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
mod tests {
    use super::*;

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
}
