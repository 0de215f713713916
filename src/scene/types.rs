//! The Radiance primitive types (Radiance's otypes.h) and the argument
//! layouts of the ones radfarm supports.
//!
//! Every type Radiance knows is listed, so that a misspelt word is an
//! "unknown type" while a real Radiance type radfarm does not render is
//! "unsupported".

/// What kind of primitive a type is (Radiance's `T_*` flags).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Kind {
    /// A surface (`T_S`): polygon, sphere, ...
    Surface,
    /// A volume (`T_V`): instance, mesh.
    Volume,
    /// A material (`T_M`).
    Material,
    /// A pattern (`T_P`).
    Pattern,
    /// A texture (`T_T`).
    Texture,
    /// A mixture (`T_X`).
    Mixture,
    /// The `alias` keyword.
    Alias,
}

/// One Radiance type: name, kind, and whether its arguments name function,
/// data or picture files (Radiance's `hasfunc`, which xform extends with
/// its transform).
struct TypeInfo {
    name: &'static str,
    kind: Kind,
    hasfunc: bool,
}

const fn t(name: &'static str, kind: Kind, hasfunc: bool) -> TypeInfo {
    TypeInfo {
        name,
        kind,
        hasfunc,
    }
}

use Kind::*;

/// All of Radiance's primitive types, in otypes.h order.
const TYPES: &[TypeInfo] = &[
    t("polygon", Surface, false),
    t("cone", Surface, false),
    t("sphere", Surface, false),
    t("texfunc", Texture, true),
    t("ring", Surface, false),
    t("cylinder", Surface, false),
    t("instance", Volume, false),
    t("cup", Surface, false),
    t("bubble", Surface, false),
    t("tube", Surface, false),
    t("mesh", Volume, false),
    t("alias", Alias, false),
    t("plastic", Material, false),
    t("metal", Material, false),
    t("glass", Material, false),
    t("trans", Material, false),
    t("dielectric", Material, false),
    t("plastic2", Material, true),
    t("metal2", Material, true),
    t("trans2", Material, true),
    t("interface", Material, false),
    t("plasfunc", Material, true),
    t("metfunc", Material, true),
    t("brightfunc", Pattern, true),
    t("brightdata", Pattern, true),
    t("brighttext", Pattern, false),
    t("colorpict", Pattern, true),
    t("glow", Material, false),
    t("source", Surface, false),
    t("light", Material, false),
    t("illum", Material, false),
    t("spotlight", Material, false),
    t("mist", Material, false),
    t("mirror", Material, false),
    t("transfunc", Material, true),
    t("BRTDfunc", Material, true),
    t("BSDF", Material, true),
    t("aBSDF", Material, true),
    t("plasdata", Material, true),
    t("metdata", Material, true),
    t("transdata", Material, true),
    t("colorfunc", Pattern, true),
    t("antimatter", Material, false),
    t("colordata", Pattern, true),
    t("colortext", Pattern, false),
    t("texdata", Texture, true),
    t("mixfunc", Mixture, true),
    t("mixdata", Mixture, true),
    t("mixtext", Mixture, false),
    t("mixpict", Mixture, true),
    t("prism1", Material, true),
    t("prism2", Material, true),
    t("ashik2", Material, true),
];

/// Surface types radfarm renders.
const SUPPORTED_SURFACES: &[&str] = &[
    "polygon", "sphere", "bubble", "cone", "cup", "cylinder", "tube", "ring", "source",
];

/// Material types radfarm renders.
const SUPPORTED_MATERIALS: &[&str] = &[
    "plastic",
    "metal",
    "trans",
    "mirror",
    "glass",
    "dielectric",
    "light",
    "illum",
    "glow",
    "spotlight",
    "antimatter",
];

fn info(ptype: &str) -> Option<&'static TypeInfo> {
    TYPES.iter().find(|i| i.name == ptype)
}

/// The kind of a Radiance type, `None` for a word that is no type.
pub fn kind(ptype: &str) -> Option<Kind> {
    info(ptype).map(|i| i.kind)
}

/// Is `ptype` any Radiance primitive type (supported or not)?
pub fn is_known(ptype: &str) -> bool {
    info(ptype).is_some()
}

/// Is `ptype` a Radiance surface type (`T_S`)?
pub fn is_surface(ptype: &str) -> bool {
    kind(ptype) == Some(Surface)
}

/// Is `ptype` a Radiance material type (`T_M`)?
pub fn is_material(ptype: &str) -> bool {
    kind(ptype) == Some(Material)
}

/// Is `ptype` a modifier (anything but a surface or volume), so that its
/// name can be used as the modifier of later primitives?
pub fn is_modifier(ptype: &str) -> bool {
    matches!(kind(ptype), Some(k) if k != Surface && k != Volume)
}

/// Do `ptype`'s arguments name functions or data (xform appends its
/// transform to their strings)?
pub fn has_func(ptype: &str) -> bool {
    info(ptype).is_some_and(|i| i.hasfunc)
}

/// Does radfarm render `ptype`?
pub fn is_supported(ptype: &str) -> bool {
    SUPPORTED_SURFACES.contains(&ptype) || SUPPORTED_MATERIALS.contains(&ptype)
}

/// The surface type with the opposite orientation (xform `-I`).
pub fn inverse_surface(ptype: &str) -> &str {
    match ptype {
        "sphere" => "bubble",
        "bubble" => "sphere",
        "cone" => "cup",
        "cup" => "cone",
        "cylinder" => "tube",
        "tube" => "cylinder",
        other => other,
    }
}

/// Which argument list a count error is about.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum ArgList {
    Strings,
    Integers,
    Reals,
}

impl ArgList {
    /// The plural noun used in messages.
    pub fn noun(self) -> &'static str {
        match self {
            ArgList::Strings => "strings",
            ArgList::Integers => "integers",
            ArgList::Reals => "reals",
        }
    }
}

/// A wrong argument count: which list, how many, and what was expected.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct CountError {
    pub list: ArgList,
    pub found: usize,
    pub expected: String,
}

/// Allowed counts of one argument list.
enum Count {
    Exactly(usize),
    OneOf(&'static [usize]),
    /// A multiple of 3 (polygon vertices).
    Triples,
    Any,
}

impl Count {
    fn allows(&self, n: usize) -> bool {
        match self {
            Count::Exactly(k) => n == *k,
            Count::OneOf(ks) => ks.contains(&n),
            Count::Triples => n % 3 == 0,
            Count::Any => true,
        }
    }

    fn describe(&self) -> String {
        match self {
            Count::Exactly(k) => k.to_string(),
            Count::OneOf(ks) => {
                let words: Vec<String> = ks.iter().map(|k| k.to_string()).collect();
                words.join(" or ")
            }
            Count::Triples => "a multiple of 3".to_string(),
            Count::Any => "any number".to_string(),
        }
    }
}

/// The (strings, integers, reals) layout of a supported type, from
/// Radiance's reference manual; `None` for types radfarm does not check.
fn layout(ptype: &str) -> Option<(Count, Count, Count)> {
    use Count::*;
    let reals = match ptype {
        "polygon" => Triples,
        "sphere" | "bubble" | "source" | "glow" => Exactly(4),
        "cone" | "cup" | "ring" => Exactly(8),
        "cylinder" | "tube" | "trans" | "spotlight" => Exactly(7),
        "plastic" | "metal" | "dielectric" => Exactly(5),
        "light" | "mirror" | "illum" => Exactly(3),
        "glass" => OneOf(&[3, 4]),
        "antimatter" => Exactly(0),
        _ => return None,
    };
    let strings = match ptype {
        "mirror" | "illum" => OneOf(&[0, 1]),
        "antimatter" => Any,
        _ => Exactly(0),
    };
    Some((strings, Exactly(0), reals))
}

/// Check the argument counts of a supported type; other types pass.
pub fn check_counts(ptype: &str, ns: usize, ni: usize, nr: usize) -> Result<(), CountError> {
    let Some((s, i, r)) = layout(ptype) else {
        return Ok(());
    };
    for (count, n, list) in [
        (s, ns, ArgList::Strings),
        (i, ni, ArgList::Integers),
        (r, nr, ArgList::Reals),
    ] {
        if !count.allows(n) {
            return Err(CountError {
                list,
                found: n,
                expected: count.describe(),
            });
        }
    }
    Ok(())
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kinds_follow_radiance() {
        assert!(is_surface("polygon") && is_surface("source"));
        assert!(!is_surface("instance") && !is_modifier("instance"));
        assert!(is_material("glow") && is_material("mirror"));
        assert!(is_modifier("texfunc") && is_modifier("alias"));
        assert!(is_known("BSDF") && !is_supported("BSDF"));
        assert!(!is_known("plastik"));
        assert!(SUPPORTED_SURFACES.iter().all(|t| is_surface(t)));
        assert!(SUPPORTED_MATERIALS.iter().all(|t| is_material(t)));
    }

    #[test]
    fn counts() {
        assert!(check_counts("sphere", 0, 0, 4).is_ok());
        let e = check_counts("sphere", 0, 0, 3).unwrap_err();
        assert_eq!(
            (e.list, e.found, e.expected.as_str()),
            (ArgList::Reals, 3, "4")
        );
        let e = check_counts("polygon", 0, 0, 10).unwrap_err();
        assert_eq!(e.expected, "a multiple of 3");
        let e = check_counts("glass", 0, 0, 5).unwrap_err();
        assert_eq!(e.expected, "3 or 4");
        let e = check_counts("plastic", 1, 0, 5).unwrap_err();
        assert_eq!(e.list, ArgList::Strings);
        assert!(check_counts("texfunc", 7, 2, 1).is_ok());
        assert!(check_counts("antimatter", 3, 0, 0).is_ok());
    }
}
