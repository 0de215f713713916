//! rpict's view options and view files (Radiance's `getviewopt`,
//! `sscanview`, `isview` and `viewfile` in src/common/image.c).
//!
//! Options change a [`View`] in place and do not check it; call
//! [`View::setup`] once every option has been read, as rpict calls
//! `setview`.

use std::io::BufRead;
use std::path::Path;

use glam::DVec3;

use super::{View, ViewError, ViewType};

/// First words that mark a line of a view file or picture header as a view:
/// Radiance's list plus our own programs.
const VIEW_LINE_NAMES: [&str; 8] = [
    "VIEW=", "rpict", "rview", "rvu", "rpiece", "pinterp", "render", "radfarm",
];

/// Does this view-file or header line hold a view (Radiance's `isview`)?
/// True when its first word, without any directory, starts with `VIEW=` or
/// the name of a program that takes view options (rpict, rvu, render, ...).
pub fn is_view_line(line: &str) -> bool {
    let first = line.split_whitespace().next().unwrap_or("");
    let base = first.rsplit('/').next().unwrap_or(first);
    VIEW_LINE_NAMES.iter().any(|name| base.starts_with(name))
}

/// A finite number, as Radiance's `isflt` accepts it.
fn number(word: Option<&&str>) -> Option<f64> {
    word.and_then(|w| w.parse::<f64>().ok())
        .filter(|v| v.is_finite())
}

impl View {
    /// Applies one view option from `words` (its name then its values).
    /// `Ok(None)`: `words[0]` is not a view option; `Ok(Some(n))`: it was,
    /// with `n` values after it.
    fn view_option(&mut self, words: &[&str]) -> Result<Option<usize>, ViewError> {
        let Some(&name) = words.first() else {
            return Ok(None);
        };
        let bad = |expected: &str| ViewError::BadOption {
            option: name.to_string(),
            expected: expected.to_string(),
        };
        if let Some(letter) = name.strip_prefix("-vt") {
            let mut chars = letter.chars();
            return match (chars.next(), chars.next()) {
                (Some(c), None) => match ViewType::from_letter(c) {
                    Some(t) => {
                        self.vt = t;
                        Ok(Some(0))
                    }
                    None => Err(ViewError::UnknownType(letter.to_string())),
                },
                _ => Err(bad("one view type letter: v, l, h, a, c or s")),
            };
        }
        let vector = |words: &[&str]| -> Option<DVec3> {
            let mut it = words[1..].iter();
            Some(DVec3::new(
                number(it.next())?,
                number(it.next())?,
                number(it.next())?,
            ))
        };
        match name {
            "-vp" | "-vd" | "-vu" => {
                let v = vector(words).ok_or_else(|| bad("3 numbers"))?;
                match name {
                    "-vp" => self.vp = v,
                    "-vd" => {
                        self.vd = v;
                        self.vdist = 1.0;
                    }
                    _ => self.vu = v,
                }
                Ok(Some(3))
            }
            "-vh" | "-vv" | "-vo" | "-va" | "-vs" | "-vl" => {
                let v = number(words.get(1)).ok_or_else(|| bad("a number"))?;
                *match name {
                    "-vh" => &mut self.vh,
                    "-vv" => &mut self.vv,
                    "-vo" => &mut self.vo,
                    "-va" => &mut self.va,
                    "-vs" => &mut self.vs,
                    _ => &mut self.vl,
                } = v;
                Ok(Some(1))
            }
            _ => Ok(None),
        }
    }

    /// Consumes one rpict view option at the start of `args` (`-vtv`,
    /// `-vp x y z`, `-vh 60`, ..., or `-vf file`) and returns how many
    /// arguments it used: 0 when `args[0]` is not a view option. Does not
    /// call [`View::setup`].
    pub fn parse_view_arg(&mut self, args: &[String]) -> Result<usize, ViewError> {
        if args.first().map(String::as_str) == Some("-vf") {
            let path = args.get(1).ok_or_else(|| ViewError::BadOption {
                option: "-vf".into(),
                expected: "a view file".into(),
            })?;
            self.apply_file(Path::new(path))?;
            return Ok(2);
        }
        let words: Vec<&str> = args.iter().take(4).map(String::as_str).collect();
        Ok(self.view_option(&words)?.map_or(0, |n| n + 1))
    }

    /// Applies every view option in one line of words (Radiance's
    /// `sscanview`): words that are not view options, and their values, are
    /// skipped. Returns how many view options were applied.
    pub fn apply_words(&mut self, line: &str) -> Result<usize, ViewError> {
        let words: Vec<&str> = line.split_whitespace().collect();
        let (mut i, mut count) = (0, 0);
        while i < words.len() {
            match self.view_option(&words[i..])? {
                Some(n) => {
                    i += n + 1;
                    count += 1;
                }
                None => i += 1,
            }
        }
        Ok(count)
    }

    /// Applies a view file (`-vf`; Radiance's `viewfile`): every line up to
    /// the first blank one (so a picture's header works too) that starts
    /// with `VIEW=` or a program name such as `rpict` or `rvu` has its view
    /// options applied in order, later ones overriding earlier ones. Returns
    /// how many lines held a view; a file with none is an error.
    pub fn apply_file(&mut self, path: &Path) -> Result<usize, ViewError> {
        let shown = path.display().to_string();
        let file = std::fs::File::open(path).map_err(|e| ViewError::CannotOpen {
            path: shown.clone(),
            reason: e.to_string(),
        })?;
        let mut reader = std::io::BufReader::new(file);
        let (mut line, mut number, mut views) = (Vec::new(), 0, 0);
        loop {
            line.clear();
            let n = reader
                .read_until(b'\n', &mut line)
                .map_err(|e| ViewError::CannotOpen {
                    path: shown.clone(),
                    reason: e.to_string(),
                })?;
            number += 1;
            let text = String::from_utf8_lossy(&line);
            let text = text.trim_end_matches(['\n', '\r']);
            if n == 0 || text.is_empty() || (number == 1 && !text.starts_with(is_print)) {
                break;
            }
            if is_view_line(text) {
                let found = self.apply_words(text).map_err(|e| ViewError::InFile {
                    path: shown.clone(),
                    line: number,
                    error: Box::new(e),
                })?;
                views += usize::from(found > 0);
            }
        }
        if views == 0 {
            return Err(ViewError::NoView(shown));
        }
        Ok(views)
    }

    /// The default view with a view file applied, then set up.
    pub fn from_file(path: &Path) -> Result<View, ViewError> {
        let mut view = View::default();
        view.apply_file(path)?;
        view.setup()?;
        Ok(view)
    }
}

/// A printable character, as C's `isprint` in the C locale.
fn is_print(c: char) -> bool {
    (' '..='~').contains(&c)
}
