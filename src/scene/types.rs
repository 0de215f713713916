//! The Radiance primitive types (Radiance's otypes.h and the `ofun` table
//! of initotypes.c): one table of name, kind, `hasfunc` and whether radfarm
//! renders the type, from which [`PrimType`] is generated.
//!
//! Every type Radiance knows is listed, so that a misspelt word is an
//! "unknown type" while a real Radiance type radfarm does not render is
//! "unsupported".

use std::fmt;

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

/// Generates [`PrimType`] and its lookups from one table of
/// `Variant = "name", Kind, hasfunc, supported;` rows.
macro_rules! prim_types {
    ($($variant:ident = $name:literal, $kind:ident, $hasfunc:literal, $supported:literal;)*) => {
        /// A Radiance primitive type (Radiance's `OBJ_*` numbers), in
        /// otypes.h order.
        #[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
        pub enum PrimType {
            $(#[doc = concat!("`", $name, "`")] $variant,)*
        }

        impl PrimType {
            /// Every type, in otypes.h order.
            pub const ALL: &'static [PrimType] = &[$(PrimType::$variant,)*];

            /// The keyword in scene files.
            pub fn name(self) -> &'static str {
                match self {
                    $(PrimType::$variant => $name,)*
                }
            }

            /// The kind of primitive this type makes.
            pub fn kind(self) -> Kind {
                match self {
                    $(PrimType::$variant => Kind::$kind,)*
                }
            }

            /// Whether its string arguments name function, data or picture
            /// files (Radiance's `hasfunc`; xform appends its transform).
            pub fn has_func(self) -> bool {
                match self {
                    $(PrimType::$variant => $hasfunc,)*
                }
            }

            /// Whether radfarm renders this type.
            pub fn is_supported(self) -> bool {
                match self {
                    $(PrimType::$variant => $supported,)*
                }
            }

            /// The type a scene-file keyword names; `None` for a word that
            /// is no Radiance type (case matters, as in Radiance).
            pub fn from_name(name: &str) -> Option<PrimType> {
                match name {
                    $($name => Some(PrimType::$variant),)*
                    _ => None,
                }
            }
        }
    };
}

prim_types! {
    Polygon = "polygon", Surface, false, true;
    Cone = "cone", Surface, false, true;
    Sphere = "sphere", Surface, false, true;
    Texfunc = "texfunc", Texture, true, true;
    Ring = "ring", Surface, false, true;
    Cylinder = "cylinder", Surface, false, true;
    Instance = "instance", Volume, false, false;
    Cup = "cup", Surface, false, true;
    Bubble = "bubble", Surface, false, true;
    Tube = "tube", Surface, false, true;
    Mesh = "mesh", Volume, false, false;
    Alias = "alias", Alias, false, false;
    Plastic = "plastic", Material, false, true;
    Metal = "metal", Material, false, true;
    Glass = "glass", Material, false, true;
    Trans = "trans", Material, false, true;
    Dielectric = "dielectric", Material, false, true;
    Plastic2 = "plastic2", Material, true, true;
    Metal2 = "metal2", Material, true, true;
    Trans2 = "trans2", Material, true, true;
    Interface = "interface", Material, false, false;
    Plasfunc = "plasfunc", Material, true, true;
    Metfunc = "metfunc", Material, true, true;
    Brightfunc = "brightfunc", Pattern, true, true;
    Brightdata = "brightdata", Pattern, true, true;
    Brighttext = "brighttext", Pattern, false, true;
    Colorpict = "colorpict", Pattern, true, true;
    Glow = "glow", Material, false, true;
    Source = "source", Surface, false, true;
    Light = "light", Material, false, true;
    Illum = "illum", Material, false, true;
    Spotlight = "spotlight", Material, false, true;
    Mist = "mist", Material, false, false;
    Mirror = "mirror", Material, false, true;
    Transfunc = "transfunc", Material, true, true;
    BrtdFunc = "BRTDfunc", Material, true, true;
    Bsdf = "BSDF", Material, true, false;
    ABsdf = "aBSDF", Material, true, false;
    Plasdata = "plasdata", Material, true, true;
    Metdata = "metdata", Material, true, true;
    Transdata = "transdata", Material, true, true;
    Colorfunc = "colorfunc", Pattern, true, true;
    Antimatter = "antimatter", Material, false, true;
    Colordata = "colordata", Pattern, true, true;
    Colortext = "colortext", Pattern, false, true;
    Texdata = "texdata", Texture, true, true;
    Mixfunc = "mixfunc", Mixture, true, true;
    Mixdata = "mixdata", Mixture, true, true;
    Mixtext = "mixtext", Mixture, false, true;
    Mixpict = "mixpict", Mixture, true, true;
    Prism1 = "prism1", Material, true, false;
    Prism2 = "prism2", Material, true, false;
    Ashik2 = "ashik2", Material, true, true;
}

impl PrimType {
    /// Is this a Radiance surface type (`T_S`)?
    pub fn is_surface(self) -> bool {
        self.kind() == Kind::Surface
    }

    /// Is this a Radiance material type (`T_M`)?
    pub fn is_material(self) -> bool {
        self.kind() == Kind::Material
    }

    /// Is this a modifier (anything but a surface or volume), so that a
    /// primitive's name can be used as the modifier of later primitives?
    pub fn is_modifier(self) -> bool {
        !matches!(self.kind(), Kind::Surface | Kind::Volume)
    }

    /// The surface type with the opposite orientation (xform `-I`); other
    /// types are their own inverse.
    pub fn inverse(self) -> PrimType {
        use PrimType::*;
        match self {
            Sphere => Bubble,
            Bubble => Sphere,
            Cone => Cup,
            Cup => Cone,
            Cylinder => Tube,
            Tube => Cylinder,
            other => other,
        }
    }
}

impl fmt::Display for PrimType {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn kinds_follow_radiance() {
        use PrimType::*;
        assert!(Polygon.is_surface() && Source.is_surface());
        assert!(!Instance.is_surface() && !Instance.is_modifier());
        assert!(Glow.is_material() && Mirror.is_material());
        assert!(Texfunc.is_modifier() && Alias.is_modifier());
        assert!(Bsdf.has_func() && !Bsdf.is_supported());
        assert_eq!(PrimType::from_name("plastik"), None);
        assert_eq!(PrimType::from_name("BRTDfunc"), Some(BrtdFunc));
        assert_eq!(PrimType::ALL.len(), 53);
        for &t in PrimType::ALL {
            assert_eq!(PrimType::from_name(t.name()), Some(t));
            assert_eq!(t.inverse().inverse(), t);
            if t.is_supported() {
                assert!(t.is_surface() || t.is_modifier(), "{t}");
            }
        }
    }
}
