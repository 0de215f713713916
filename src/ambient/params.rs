//! The ambient options `-ab -aa -ar -ad -as -av -aw -ae -ai -aE -aI` with
//! rpict's defaults, and the record radius limits they imply (ambient.c's
//! `setambres`; option parsing as renderopts.c's `getrenderopt`).

use super::{AmbientError, FTINY};
use crate::color::Color;
use serde::{Deserialize, Serialize};

/// The modifiers the ambient calculation is limited to or kept off
/// (Radiance's `amblist` with `ambincl`): `-ai`/`-aI` include, `-ae`/`-aE`
/// exclude. Switching from one kind to the other starts a new list, as
/// Radiance does.
#[derive(Clone, Debug, Default, PartialEq, Eq, Serialize, Deserialize)]
pub enum AmbientList {
    /// No list: every modifier gets the ambient calculation.
    #[default]
    All,
    /// Only these modifiers get it (`-ai`, `-aI`).
    Include(Vec<String>),
    /// These modifiers do not get it (`-ae`, `-aE`).
    Exclude(Vec<String>),
}

impl AmbientList {
    /// Applies one of `-ai NAME`, `-ae NAME`, `-aI FILE`, `-aE FILE`
    /// (`option` without the dash). A file holds white-space separated
    /// modifier names (Radiance's `wordfile`).
    pub fn apply(&mut self, option: &str, arg: &str) -> Result<(), AmbientError> {
        let include = match option {
            "ai" | "aI" => true,
            "ae" | "aE" => false,
            _ => {
                return Err(AmbientError::BadOption {
                    option: format!("-{option}"),
                    reason: "not an ambient list option".into(),
                })
            }
        };
        let names: Vec<String> = if option.ends_with(char::is_uppercase) {
            let kind = if include { "include" } else { "exclude" };
            let text = std::fs::read_to_string(arg).map_err(|source| AmbientError::ListFile {
                kind,
                path: arg.to_string(),
                source,
            })?;
            text.split_whitespace().map(str::to_string).collect()
        } else {
            vec![arg.to_string()]
        };
        match (self, include) {
            (AmbientList::Include(v), true) | (AmbientList::Exclude(v), false) => v.extend(names),
            (me, true) => *me = AmbientList::Include(names),
            (me, false) => *me = AmbientList::Exclude(names),
        }
        Ok(())
    }

    /// Whether a surface whose modifier is `modifier` gets the ambient
    /// calculation (Radiance: `ambincl == inset(ambset, r->ro->omod)`).
    pub fn applies_to(&self, modifier: &str) -> bool {
        match self {
            AmbientList::All => true,
            AmbientList::Include(v) => v.iter().any(|m| m == modifier),
            AmbientList::Exclude(v) => !v.iter().any(|m| m == modifier),
        }
    }
}

/// The ambient parameters, with rpict's defaults (`rpict -defaults`).
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct AmbientParams {
    /// `-ab`: ambient bounces (0: no ambient calculation, only `-av`).
    pub bounces: u32,
    /// `-aa`: ambient accuracy; 0 means no cache, every hit samples.
    pub accuracy: f64,
    /// `-ar`: ambient resolution; the smallest record radius is the scene
    /// size over this (0: no lower limit beyond a tiny one).
    pub resolution: i32,
    /// `-ad`: ambient divisions (hemisphere samples of a first bounce).
    pub divisions: u32,
    /// `-as`: ambient super-samples, spent where divisions disagree.
    pub super_samples: u32,
    /// `-av`: the constant ambient value used beyond the last bounce.
    pub value: Color,
    /// `-aw`: weight of `-av` against the average of computed values.
    pub value_weight: u32,
    /// `-ae -ai -aE -aI`: which modifiers get the calculation.
    pub list: AmbientList,
    /// `-lw`: the ray weight limit (used, as Radiance does, to avoid too
    /// few divisions when `-aa 0`).
    pub min_weight: f64,
    /// The scene size (Radiance's octree cube size `thescene.cusize`).
    pub scene_size: f64,
}

impl Default for AmbientParams {
    fn default() -> Self {
        AmbientParams {
            bounces: 0,
            accuracy: 0.2,
            resolution: 64,
            divisions: 512,
            super_samples: 128,
            value: Color::ZERO,
            value_weight: 0,
            list: AmbientList::All,
            min_weight: 1e-4,
            scene_size: 1.0,
        }
    }
}

impl AmbientParams {
    /// rpict's defaults for a scene of the given size.
    pub fn for_scene(scene_size: f64) -> Self {
        AmbientParams {
            scene_size,
            ..Default::default()
        }
    }

    /// Whether values are cached (`-aa` above zero).
    pub fn caching(&self) -> bool {
        self.accuracy > FTINY
    }

    /// The effective accuracy (negative `-aa` counts as 0, as `setambacc`).
    pub fn acc(&self) -> f64 {
        self.accuracy.max(0.0)
    }

    /// The smallest record radius (`minarad` of `setambres`).
    pub fn min_radius(&self) -> f64 {
        let m = if self.resolution <= 0 {
            0.0
        } else {
            self.scene_size / f64::from(self.resolution)
        };
        if m <= FTINY {
            10.0 * FTINY
        } else {
            m
        }
    }

    /// The largest record radius (`maxarad` of `setambres`): 64 times the
    /// smallest, at most a fifth of the scene.
    pub fn max_radius(&self) -> f64 {
        let min = self.min_radius();
        let mut max = if self.resolution <= 0 {
            self.scene_size * 0.2
        } else {
            (64.0 * min).min(self.scene_size * 0.2)
        };
        if max <= min {
            max = 64.0 * min;
        }
        max
    }

    /// How many values the ambient option `word` (with its dash: `-ab`)
    /// takes, or `None` if it is not one: for the command line to take
    /// ambient options out as it does view options. (`-af` is the caller's.)
    pub fn arity(word: &str) -> Option<usize> {
        match word {
            "-ab" | "-aa" | "-ar" | "-ad" | "-as" | "-aw" | "-ae" | "-ai" | "-aE" | "-aI" => {
                Some(1)
            }
            "-av" => Some(3),
            _ => None,
        }
    }

    /// Applies one ambient option, `word` with its dash and its values, as
    /// rpict reads it; a value that does not parse is an error naming it.
    pub fn apply(&mut self, word: &str, values: &[&str]) -> Result<(), AmbientError> {
        let bad = |reason: String| AmbientError::BadOption {
            option: word.to_string(),
            reason,
        };
        if Some(values.len()) != Self::arity(word) {
            return Err(bad(format!(
                "takes {} value(s)",
                Self::arity(word).unwrap_or(0)
            )));
        }
        let num = |v: &str| {
            v.parse::<f64>()
                .map_err(|_| bad(format!("\"{v}\" is not a number")))
        };
        let int = |v: &str| {
            v.parse::<i64>()
                .map_err(|_| bad(format!("\"{v}\" is not an integer")))
        };
        let count = |v: &str| int(v).map(|n| n.clamp(0, i64::from(u32::MAX)) as u32);
        match word {
            "-ab" => self.bounces = count(values[0])?,
            "-aa" => self.accuracy = num(values[0])?,
            "-ar" => {
                self.resolution =
                    int(values[0])?.clamp(i64::from(i32::MIN), i64::from(i32::MAX)) as i32
            }
            "-ad" => self.divisions = count(values[0])?,
            "-as" => self.super_samples = count(values[0])?,
            "-aw" => self.value_weight = count(values[0])?,
            "-av" => self.value = Color::new(num(values[0])?, num(values[1])?, num(values[2])?),
            _ => self.list.apply(&word[1..], values[0])?,
        }
        Ok(())
    }

    /// The header line Radiance writes into an ambient file for these
    /// options (initambfile's first line, without program and octree).
    pub fn header_options(&self) -> String {
        format!(
            "-av {} {} {} -aw {} -ab {} -aa {} -ad {} -as {} -ar {}",
            fmt_g(self.value.x),
            fmt_g(self.value.y),
            fmt_g(self.value.z),
            self.value_weight,
            self.bounces,
            fmt_g(self.accuracy),
            self.divisions,
            self.super_samples,
            self.resolution
        )
    }
}

/// A number as C's `%g` prints the common cases (6 significant digits,
/// trailing zeros dropped).
pub(crate) fn fmt_g(v: f64) -> String {
    if v == 0.0 {
        return "0".into();
    }
    let exp = v.abs().log10().floor() as i32;
    if !(-5..6).contains(&exp) {
        let s = format!("{:.5e}", v);
        let (m, e) = s.split_once('e').unwrap_or((&s, "0"));
        let m = m.trim_end_matches('0').trim_end_matches('.');
        let e: i32 = e.parse().unwrap_or(0);
        return format!("{m}e{}{:02}", if e < 0 { '-' } else { '+' }, e.abs());
    }
    let decimals = (5 - exp).max(0) as usize;
    let s = format!("{:.*}", decimals, v);
    if s.contains('.') {
        s.trim_end_matches('0').trim_end_matches('.').to_string()
    } else {
        s
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn rpict_defaults_and_radii() {
        let p = AmbientParams::for_scene(10.0);
        assert_eq!(
            (p.accuracy, p.resolution, p.divisions, p.super_samples),
            (0.2, 64, 512, 128)
        );
        assert!((p.min_radius() - 10.0 / 64.0).abs() < 1e-12);
        assert!((p.max_radius() - 2.0).abs() < 1e-12, "a fifth of the scene");
        let q = AmbientParams { resolution: 0, ..p };
        assert_eq!(q.min_radius(), 10.0 * FTINY);
        assert!((q.max_radius() - 2.0).abs() < 1e-12);
    }

    #[test]
    fn lists_switch_kind_as_radiance() {
        let mut l = AmbientList::All;
        assert!(l.applies_to("glass"));
        l.apply("ae", "glass").unwrap();
        l.apply("ae", "water").unwrap();
        assert!(!l.applies_to("glass") && !l.applies_to("water") && l.applies_to("wall"));
        l.apply("ai", "wall").unwrap();
        assert_eq!(l, AmbientList::Include(vec!["wall".into()]));
        let dir = tempfile::tempdir().unwrap();
        let f = dir.path().join("mods");
        std::fs::write(&f, "a b\n  c\n").unwrap();
        l.apply("aI", f.to_str().unwrap()).unwrap();
        assert_eq!(
            l,
            AmbientList::Include(vec!["wall".into(), "a".into(), "b".into(), "c".into()])
        );
        let e = l.apply("aE", "/nonexistent/x").unwrap_err().to_string();
        assert!(
            e.starts_with("cannot open ambient exclude file \"/nonexistent/x\""),
            "{e}"
        );
    }

    #[test]
    fn options_as_rpict_reads_them() {
        let mut p = AmbientParams::default();
        p.apply("-ab", &["2"]).unwrap();
        p.apply("-aa", &["0.1"]).unwrap();
        p.apply("-av", &["0.1", "0.2", "0.3"]).unwrap();
        p.apply("-ae", &["glass"]).unwrap();
        assert_eq!(
            (p.bounces, p.accuracy, p.value),
            (2, 0.1, Color::new(0.1, 0.2, 0.3))
        );
        assert!(!p.list.applies_to("glass"));
        assert_eq!(AmbientParams::arity("-av"), Some(3));
        assert_eq!(AmbientParams::arity("-af"), None);
        let e = p.apply("-ad", &["many"]).unwrap_err().to_string();
        assert_eq!(e, "bad ambient option -ad: \"many\" is not an integer");
        let e = p.apply("-av", &["1"]).unwrap_err().to_string();
        assert_eq!(e, "bad ambient option -av: takes 3 value(s)");
    }

    #[test]
    fn header_options_as_c_printf() {
        let p = AmbientParams {
            bounces: 1,
            accuracy: 0.1,
            ..Default::default()
        };
        assert_eq!(
            p.header_options(),
            "-av 0 0 0 -aw 0 -ab 1 -aa 0.1 -ad 512 -as 128 -ar 64"
        );
        assert_eq!(fmt_g(0.000123), "0.000123");
        assert_eq!(fmt_g(1.5e-7), "1.5e-07");
        assert_eq!(fmt_g(2.0), "2");
    }
}
