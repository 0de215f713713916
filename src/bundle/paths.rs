//! Which string arguments of a primitive name files (after Radiance's
//! reference manual: function files, data files, pictures, fonts, octrees),
//! and the one form of path a bundle allows.
//!
//! Radiance reads these files itself at render time (its getpath.c search
//! of RAYPATH). A bundle carries them instead, so every named file must be
//! a relative path below the scene's directory.

use super::error::PathProblem;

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
/// name files. A transform that xform appends comes after them, so the
/// indices hold for transformed primitives too.
fn file_args(ptype: &str, sargs: &[String]) -> Vec<usize> {
    let fixed: &[usize] = match ptype {
        // refl funcfile ...
        "brightfunc" | "plasfunc" | "metfunc" | "transfunc" => &[1],
        // func datafile funcfile ...
        "brightdata" | "plasdata" | "metdata" | "transdata" => &[1, 2],
        // three functions (or ux uy uz) then funcfile ...
        "texfunc" | "colorfunc" | "plastic2" | "metal2" | "trans2" | "ashik2" | "mixfunc" => &[3],
        // three functions, three data files, funcfile ...
        "colordata" | "texdata" => &[3, 4, 5, 6],
        // three functions (or foreground background func), file, funcfile
        "colorpict" | "mixpict" | "mixdata" => &[3, 4],
        // nine reflectances and transmittances, funcfile ...
        "BRTDfunc" => &[9],
        // thick BSDFfile ux uy uz funcfile ...
        "BSDF" => &[1, 5],
        // BSDFfile ux uy uz funcfile ...
        "aBSDF" => &[0, 4],
        "prism1" => &[5],
        "prism2" => &[8],
        // octree or mesh file, transform
        "instance" | "mesh" => &[0],
        // fontfile, then a text file or "." and the text itself
        "brighttext" | "colortext" => return text_args(0, sargs),
        "mixtext" => return text_args(2, sargs),
        _ => &[],
    };
    fixed.to_vec()
}

/// A text pattern's font file at `font`, and its text file after it unless
/// that is `.` (the text then follows as words).
fn text_args(font: usize, sargs: &[String]) -> Vec<usize> {
    match sargs.get(font + 1).map(String::as_str) {
        Some(".") | None => vec![font],
        Some(_) => vec![font, font + 1],
    }
}

/// The file names a `ptype` primitive with string arguments `sargs`
/// reads, in argument order. `.` (no function file) is left out.
pub fn named_files<'a>(ptype: &str, sargs: &'a [String]) -> Vec<&'a str> {
    file_args(ptype, sargs)
        .into_iter()
        .filter_map(|i| sargs.get(i))
        .map(String::as_str)
        .filter(|s| *s != ".")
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
        assert!(named_files("plastic", &[]).is_empty());
        assert!(named_files("mirror", &s(&["alt"])).is_empty());
        // Too few arguments name what is there (the loader reports counts).
        assert_eq!(
            named_files("colordata", &s(&["r", "g", "b", "r.dat"])),
            ["r.dat"]
        );
    }
}
