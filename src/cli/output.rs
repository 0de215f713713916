//! Where `render` writes its pictures: the `-o` file (format by extension),
//! standard output for `-o -` or none, and one file per frame of a view
//! sequence through a printf-style pattern (`frame%03d.hdr`), as ranimate.

use super::error::RenderError;
use crate::image::{self, Image};
use std::path::{Path, PathBuf};

/// The output of each of `frames` frames: `None` is standard output.
pub fn frame_paths(
    output: Option<&Path>,
    frames: usize,
) -> Result<Vec<Option<PathBuf>>, RenderError> {
    let out = output.filter(|p| *p != Path::new("-"));
    if frames == 1 {
        return Ok(vec![out.map(Path::to_path_buf)]);
    }
    let Some(pattern) = out.and_then(Path::to_str) else {
        return Err(RenderError::FramesNeedPattern { frames });
    };
    (0..frames)
        .map(|n| {
            expand(pattern, n + 1)
                .map(|p| Some(PathBuf::from(p)))
                .ok_or_else(|| RenderError::NoFramePattern {
                    pattern: pattern.to_string(),
                    frames,
                })
        })
        .collect()
}

/// `pattern` with its one `%d` or `%0Nd` replaced by `n`; `None` if it has none.
pub fn expand(pattern: &str, n: usize) -> Option<String> {
    let start = pattern.find('%')?;
    let rest = &pattern[start + 1..];
    let digits: String = rest.chars().take_while(char::is_ascii_digit).collect();
    let after = rest[digits.len()..].strip_prefix('d')?;
    let width: usize = if digits.is_empty() {
        0
    } else {
        digits.parse().ok()?
    };
    Some(format!("{}{n:0width$}{after}", &pattern[..start]))
}

/// Writes one frame where it goes.
pub fn write_frame(
    out: Option<&Path>,
    img: &Image,
    header: &[String],
    exposure: Option<f64>,
) -> Result<(), RenderError> {
    match out {
        None => image::write_hdr(&mut std::io::stdout().lock(), img, header)?,
        Some(p) => image::write_by_extension(p, img, header, exposure)?,
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn patterns() {
        assert_eq!(expand("f%03d.hdr", 7).as_deref(), Some("f007.hdr"));
        assert_eq!(expand("f%d.png", 12).as_deref(), Some("f12.png"));
        assert_eq!(expand("plain.hdr", 1), None);
        assert_eq!(expand("f%x.hdr", 1), None);
    }

    #[test]
    fn several_frames_need_a_pattern() {
        let e = frame_paths(Some(Path::new("out.hdr")), 3).unwrap_err();
        assert_eq!(
            e.to_string(),
            "-o \"out.hdr\" has no frame number pattern such as %03d (needed for 3 frames)"
        );
        assert!(frame_paths(None, 2).is_err());
        assert_eq!(frame_paths(Some(Path::new("-")), 1).unwrap(), vec![None]);
    }
}
