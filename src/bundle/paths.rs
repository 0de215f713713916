//! Which string arguments of a primitive name files, and of what kind
//! (after Radiance's reference manual: function files, data files,
//! pictures, fonts, text, octrees, meshes, BSDFs), and the one form of
//! path a bundle's entries take.
//!
//! Radiance reads these files itself at render time, finding them along
//! RAYPATH (getpath.c). A bundle carries the copies the server found
//! (`files.rs`), under entry paths of its own making.

use super::error::PathProblem;
use crate::scene::FileKind;

/// Longest entry path a bundle takes, in bytes.
pub const MAX_PATH_BYTES: usize = 1024;

/// Longest path component a bundle takes, in bytes (Linux's NAME_MAX).
pub const MAX_COMPONENT_BYTES: usize = 255;

/// Is `path` a path a bundle may hold: relative, `/`-separated, every
/// component a plain name (no empty, `.` or `..` component), no NUL?
/// Such a path can only name something inside the directory it is joined
/// to, whatever that directory holds (symbolic links aside, which
/// unpacking never creates or follows).
pub fn check_path(path: &str) -> Result<(), PathProblem> {
    if path.is_empty() {
        return Err(PathProblem::Empty);
    }
    if path.contains('\0') {
        return Err(PathProblem::Nul);
    }
    if path.starts_with('/') {
        return Err(PathProblem::Absolute);
    }
    if path.split('/').any(|c| c == "..") {
        return Err(PathProblem::ParentDir);
    }
    if path.split('/').any(|c| c.is_empty() || c == ".") {
        return Err(PathProblem::NotNormal);
    }
    if path.len() > MAX_PATH_BYTES || path.split('/').any(|c| c.len() > MAX_COMPONENT_BYTES) {
        return Err(PathProblem::TooLong);
    }
    Ok(())
}

/// The indices in `sargs` of the arguments of a `ptype` primitive that
/// name files, with the kind of each. A transform that xform appends
/// comes after them, so the indices hold for transformed primitives too.
fn file_args(ptype: &str, sargs: &[String]) -> Vec<(usize, FileKind)> {
    use FileKind::{Bsdf, Data, Function as F, Mesh, Octree, Picture};
    let fixed: &[(usize, FileKind)] = match ptype {
        // refl funcfile ...
        "brightfunc" | "plasfunc" | "metfunc" | "transfunc" => &[(1, F)],
        // func datafile funcfile ...
        "brightdata" | "plasdata" | "metdata" | "transdata" => &[(1, Data), (2, F)],
        // three functions (or ux uy uz) then funcfile ...
        "texfunc" | "colorfunc" | "plastic2" | "metal2" | "trans2" | "ashik2" | "mixfunc" => {
            &[(3, F)]
        }
        // three functions, three data files, funcfile ...
        "colordata" | "texdata" => &[(3, Data), (4, Data), (5, Data), (6, F)],
        // three functions (or foreground background func), file, funcfile
        "colorpict" | "mixpict" => &[(3, Picture), (4, F)],
        "mixdata" => &[(3, Data), (4, F)],
        // nine reflectances and transmittances, funcfile ...
        "BRTDfunc" => &[(9, F)],
        // thick BSDFfile ux uy uz funcfile ...
        "BSDF" => &[(1, Bsdf), (5, F)],
        // BSDFfile ux uy uz funcfile ...
        "aBSDF" => &[(0, Bsdf), (4, F)],
        "prism1" => &[(5, F)],
        "prism2" => &[(8, F)],
        // octree or mesh file, transform
        "instance" => &[(0, Octree)],
        "mesh" => &[(0, Mesh)],
        // fontfile, then a text file or "." and the text itself
        "brighttext" | "colortext" => return text_args(0, sargs),
        "mixtext" => return text_args(2, sargs),
        _ => &[],
    };
    fixed.to_vec()
}

/// A text pattern's font file at `font`, and its text file after it unless
/// that is `.` (the text then follows as words).
fn text_args(font: usize, sargs: &[String]) -> Vec<(usize, FileKind)> {
    match sargs.get(font + 1).map(String::as_str) {
        Some(".") | None => vec![(font, FileKind::Font)],
        Some(_) => vec![(font, FileKind::Font), (font + 1, FileKind::Text)],
    }
}

/// The file names a `ptype` primitive with string arguments `sargs`
/// reads, in argument order. `.` (no function file) is left out.
pub fn named_files<'a>(ptype: &str, sargs: &'a [String]) -> Vec<&'a str> {
    named_files_kinds(ptype, sargs)
        .into_iter()
        .map(|(name, _)| name)
        .collect()
}

/// [`named_files`] with the kind of file each argument names (the word
/// Radiance's "cannot find" messages use).
pub fn named_files_kinds<'a>(ptype: &str, sargs: &'a [String]) -> Vec<(&'a str, FileKind)> {
    file_args(ptype, sargs)
        .into_iter()
        .filter_map(|(i, kind)| Some((sargs.get(i)?.as_str(), kind)))
        .filter(|(s, _)| *s != ".")
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn s(words: &[&str]) -> Vec<String> {
        words.iter().map(|w| w.to_string()).collect()
    }

    #[test]
    fn paths() {
        for ok in ["a", "tex/wood.hdr", "a.b/c..d", "...", "x y"] {
            assert_eq!(check_path(ok), Ok(()), "{ok}");
        }
        let bad = [
            ("", PathProblem::Empty),
            ("a\0b", PathProblem::Nul),
            ("/etc/passwd", PathProblem::Absolute),
            ("../x", PathProblem::ParentDir),
            ("a/../../b", PathProblem::ParentDir),
            ("a/..", PathProblem::ParentDir),
            ("a//b", PathProblem::NotNormal),
            ("./a", PathProblem::NotNormal),
            ("a/", PathProblem::NotNormal),
        ];
        for (path, problem) in bad {
            assert_eq!(check_path(path), Err(problem), "{path:?}");
        }
        assert_eq!(check_path(&"a".repeat(256)), Err(PathProblem::TooLong));
        assert_eq!(
            check_path(&"a/".repeat(600)[..1199]),
            Err(PathProblem::TooLong)
        );
    }

    #[test]
    fn files_named_by_primitives() {
        let pict = s(&["red", "grn", "blu", "wood.hdr", "picture.cal", "u", "v"]);
        assert_eq!(named_files("colorpict", &pict), ["wood.hdr", "picture.cal"]);
        let func = s(&["refl", ".", "-s", "2"]);
        assert!(named_files("brightfunc", &func).is_empty());
        let text = s(&["helvet.fnt", ".", "Hello", "world"]);
        assert_eq!(named_files("brighttext", &text), ["helvet.fnt"]);
        let text = s(&["fg", "bg", "helvet.fnt", "words.txt"]);
        assert_eq!(named_files("mixtext", &text), ["helvet.fnt", "words.txt"]);
        assert_eq!(
            named_files_kinds("mixtext", &text),
            [
                ("helvet.fnt", FileKind::Font),
                ("words.txt", FileKind::Text)
            ]
        );
        assert_eq!(
            named_files_kinds("colorpict", &pict),
            [
                ("wood.hdr", FileKind::Picture),
                ("picture.cal", FileKind::Function)
            ]
        );
        let data = s(&["f", "sky.dat", "sky.cal"]);
        assert_eq!(
            named_files_kinds("brightdata", &data),
            [("sky.dat", FileKind::Data), ("sky.cal", FileKind::Function)]
        );
        assert!(named_files("plastic", &[]).is_empty());
        assert!(named_files("mirror", &s(&["alt"])).is_empty());
        // Too few arguments name what is there (the loader reports counts).
        assert_eq!(
            named_files("colordata", &s(&["r", "g", "b", "r.dat"])),
            ["r.dat"]
        );
    }
}
