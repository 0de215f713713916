//! rpict's option words (Radiance's `getrenderopt`, `getviewopt`): the
//! first pass over `render`'s arguments.
//!
//! rpict's options are single-dash words (`-ab 2`, `-vp 0 0 1`, `-ps 4`),
//! which clap does not parse as such. [`split_args`] takes the view options
//! out, in order, for [`crate::view::View`] to apply as rpict does (later
//! ones override earlier ones, `-vf` files included), and the ambient
//! options, in order, for [`AmbientParams::apply`] (the one parser of
//! `-ab -aa -ar -ad -as -av -aw -ae -ai -aE -aI`), and turns the other
//! rpict words into clap's `--word` form. clap does the rest.

use crate::ambient::AmbientParams;

/// rpict options of more than one letter that take this many values.
/// They are rewritten from `-word` to `--word` for clap.
const RPICT_WORDS: &[(&str, usize)] = &[
    ("pa", 1),
    ("ps", 1),
    ("pt", 1),
    ("pj", 1),
    ("dj", 1),
    ("ds", 1),
    ("dt", 1),
    ("dc", 1),
    ("dr", 1),
    ("dp", 1),
    ("st", 1),
    ("ss", 1),
    ("lr", 1),
    ("lw", 1),
    ("af", 1),
];

/// rpict's boolean switches, their clap names and defaults: `-dv` alone
/// toggles, `-dv+` sets, `-dv-` clears, as Radiance's option parser does.
const RPICT_SWITCHES: &[(&str, &str, bool)] = &[
    ("dv", "dv", true),
    ("i", "irradiance", false),
    ("bv", "bv", true),
];

/// View options (`-v...`) and how many values each takes.
fn view_arity(word: &str) -> Option<usize> {
    match word {
        "-vf" | "-vh" | "-vv" | "-vo" | "-va" | "-vs" | "-vl" => Some(1),
        "-vp" | "-vd" | "-vu" => Some(3),
        w if w.starts_with("-vt") && w.len() == 4 => Some(0),
        _ => None,
    }
}

/// The arguments split into view options (in order), ambient options
/// (in order) and the rest (for clap).
#[derive(Debug, Default, PartialEq)]
pub struct SplitArgs {
    pub view: Vec<String>,
    pub rest: Vec<String>,
    /// The ambient options with their values, as given (`-ab 2`, `-ae
    /// NAME`, `-av R G B`; not `-af`, which is clap's).
    pub ambient: Vec<String>,
}

/// Separates view options from the rest and rewrites rpict's multi-letter
/// options into clap's long form. An option missing its values is left for
/// the view parser or clap to report.
pub fn split_args(args: &[String]) -> SplitArgs {
    let mut out = SplitArgs::default();
    let mut switches: Vec<bool> = RPICT_SWITCHES.iter().map(|s| s.2).collect();
    let mut switched = vec![false; RPICT_SWITCHES.len()];
    let mut i = 0;
    while i < args.len() {
        let a = &args[i];
        if a == "--" {
            out.rest.extend(args[i..].iter().cloned());
            break;
        }
        if let Some(n) = view_arity(a) {
            let end = (i + 1 + n).min(args.len());
            out.view.extend(args[i..end].iter().cloned());
            i = end;
            continue;
        }
        if let Some(n) = AmbientParams::arity(a) {
            let end = (i + 1 + n).min(args.len());
            out.ambient.extend(args[i..end].iter().cloned());
            i = end;
            continue;
        }
        let word = a.strip_prefix('-').filter(|w| !w.starts_with('-'));
        if let Some(k) = word.and_then(switch_index) {
            let w = word.unwrap_or_default();
            switches[k] = match w.as_bytes().last() {
                Some(b'+') => true,
                Some(b'-') => false,
                _ => !switches[k],
            };
            switched[k] = true;
            i += 1;
            continue;
        }
        match word.and_then(|w| RPICT_WORDS.iter().find(|(name, _)| *name == w)) {
            Some((name, _)) => out.rest.push(format!("--{name}")),
            None => out.rest.push(a.clone()),
        }
        i += 1;
    }
    for (k, (_, name, _)) in RPICT_SWITCHES.iter().enumerate() {
        if switched[k] {
            let v = if switches[k] { "on" } else { "off" };
            out.rest.push(format!("--{name}={v}"));
        }
    }
    out
}

/// Which switch `word` (without its dash) is, with or without `+`/`-`.
fn switch_index(word: &str) -> Option<usize> {
    let base = word.strip_suffix(['+', '-']).unwrap_or(word);
    RPICT_SWITCHES.iter().position(|s| s.0 == base)
}

/// `on`/`off` values of rpict's switches.
#[derive(Clone, Copy, Debug, PartialEq, Eq, clap::ValueEnum)]
pub enum Switch {
    On,
    Off,
}

impl Switch {
    pub fn on(self) -> bool {
        self == Switch::On
    }
}

/// The ambient options of `words` (as [`SplitArgs::ambient`] holds them)
/// applied in order to `params`, as rpict applies them.
pub fn apply_ambient(
    params: &mut AmbientParams,
    words: &[String],
) -> Result<(), crate::ambient::AmbientError> {
    let mut i = 0;
    while i < words.len() {
        let n = AmbientParams::arity(&words[i]).unwrap_or(0);
        let end = (i + 1 + n).min(words.len());
        let values: Vec<&str> = words[i + 1..end].iter().map(String::as_str).collect();
        params.apply(&words[i], &values)?;
        i = end;
    }
    Ok(())
}
