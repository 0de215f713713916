//! Decoding a primitive's arguments once into typed values (Radiance's
//! readfargs.c, and the argument reading at the top of face.c's
//! `getface`, cone.c's `getcone` and srcsupp.c's `ssetsrc`).
//!
//! Each supported type has one layout of string, integer and real counts;
//! a count that does not fit is [`K::WrongCount`], with the same text
//! whoever asks (the parser, a surface, a material). A surface's reals
//! then become a [`SurfaceArgs`], checked once by [`super::check`]; the
//! objects and light sources are built from that value.

use super::{PrimType, Primitive, SceneError, SceneErrorKind as K, Span};
use glam::DVec3;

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

impl CountError {
    /// The scene error for primitive `name` of type `ptype` read at `span`.
    pub fn at(self, span: &Span, ptype: PrimType, name: &str) -> SceneError {
        SceneError::new(
            span.clone(),
            K::WrongCount {
                what: self.list.noun(),
                ptype,
                name: name.to_string(),
                found: self.found,
                expected: self.expected,
            },
        )
    }
}

/// Allowed counts of one argument list.
enum Count {
    Exactly(usize),
    OneOf(&'static [usize]),
    AtLeast(usize),
    /// A multiple of 3 (polygon vertices).
    Triples,
}

impl Count {
    fn allows(&self, n: usize) -> bool {
        match self {
            Count::Exactly(k) => n == *k,
            Count::OneOf(ks) => ks.contains(&n),
            Count::AtLeast(k) => n >= *k,
            Count::Triples => n % 3 == 0,
        }
    }

    fn describe(&self) -> String {
        match self {
            Count::Exactly(k) => k.to_string(),
            Count::OneOf(ks) => {
                let words: Vec<String> = ks.iter().map(|k| k.to_string()).collect();
                words.join(" or ")
            }
            Count::AtLeast(k) => format!("at least {k}"),
            Count::Triples => "a multiple of 3".to_string(),
        }
    }
}

/// The (strings, integers, reals) layout of a supported type, from
/// Radiance's reference manual; `None` for types radfarm does not read.
fn layout(ptype: PrimType) -> Option<(Count, Count, Count)> {
    use Count::*;
    use PrimType as T;
    let reals = match ptype {
        T::Polygon => Triples,
        T::Sphere | T::Bubble | T::Source | T::Glow => Exactly(4),
        T::Cone | T::Cup | T::Ring => Exactly(8),
        T::Cylinder | T::Tube | T::Trans | T::Spotlight => Exactly(7),
        T::Plastic | T::Metal | T::Dielectric => Exactly(5),
        T::Plastic2 | T::Metal2 => Exactly(6),
        T::Trans2 | T::Ashik2 => Exactly(8),
        T::Light | T::Mirror | T::Illum => Exactly(3),
        T::Glass => OneOf(&[3, 4]),
        T::Antimatter => Exactly(0),
        T::Brightfunc | T::Colorfunc | T::Texfunc | T::Mixfunc => AtLeast(0),
        T::Brightdata | T::Colordata | T::Colorpict | T::Texdata => AtLeast(0),
        T::Mixdata | T::Mixpict => AtLeast(0),
        // The text patterns check their own (text/).
        T::Brighttext | T::Colortext | T::Mixtext => AtLeast(0),
        T::Plasfunc | T::Metfunc | T::Plasdata | T::Metdata => AtLeast(4),
        T::Transfunc | T::Transdata => AtLeast(6),
        T::BrtdFunc => AtLeast(9),
        _ => return None,
    };
    let strings = match ptype {
        T::Brightfunc | T::Brighttext | T::Colortext => AtLeast(2),
        T::Colorfunc | T::Texfunc | T::Mixfunc | T::Brightdata | T::Mixtext => AtLeast(4),
        T::Mixdata => AtLeast(6),
        T::Colorpict | T::Mixpict => AtLeast(7),
        T::Colordata | T::Texdata => AtLeast(8),
        T::Mirror | T::Illum => OneOf(&[0, 1]),
        T::Antimatter => AtLeast(1),
        T::Plastic2 | T::Metal2 | T::Trans2 | T::Ashik2 => AtLeast(4),
        T::Plasfunc | T::Metfunc | T::Transfunc => AtLeast(2),
        T::Plasdata | T::Metdata | T::Transdata => AtLeast(4),
        T::BrtdFunc => AtLeast(10),
        _ => Exactly(0),
    };
    // Radiance's patterns never look at integer arguments.
    let ints = match ptype {
        T::Brightfunc | T::Colorfunc | T::Texfunc | T::Mixfunc => AtLeast(0),
        T::Brightdata | T::Colordata | T::Colorpict | T::Texdata => AtLeast(0),
        T::Mixdata | T::Mixpict | T::Brighttext | T::Colortext | T::Mixtext => AtLeast(0),
        _ => Exactly(0),
    };
    Some((strings, ints, reals))
}

/// Check the argument counts of a supported type; other types pass.
pub fn check_counts(ptype: PrimType, ns: usize, ni: usize, nr: usize) -> Result<(), CountError> {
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

/// The real arguments of a surface, decoded (Radiance reads them into
/// `FVECT`s and radii in each surface's set-up routine). Values are as
/// written; nothing is normalised or reordered here.
#[derive(Clone, Debug, PartialEq)]
pub enum SurfaceArgs {
    /// `polygon`: `x1 y1 z1 ... xn yn zn`, every vertex as given (a
    /// closing copy of the first one included).
    Polygon { verts: Vec<DVec3> },
    /// `sphere` and `bubble`: `cx cy cz r`.
    Sphere { center: DVec3, radius: f64 },
    /// `cone` and `cup`: `x0 y0 z0 x1 y1 z1 r0 r1`; `cylinder` and `tube`:
    /// `x0 y0 z0 x1 y1 z1 r`, with `r0 == r1 == r`.
    Cone {
        p0: DVec3,
        p1: DVec3,
        r0: f64,
        r1: f64,
    },
    /// `ring`: `cx cy cz nx ny nz r0 r1`, normal and radii as given (the
    /// radii in either order).
    Ring {
        center: DVec3,
        normal: DVec3,
        r0: f64,
        r1: f64,
    },
    /// `source`: `dx dy dz angle`: the direction towards the source as
    /// given, and its angular diameter in degrees.
    Source { dir: DVec3, angle: f64 },
}

/// The vector of reals `i..i+3`.
fn vec_at(a: &[f64], i: usize) -> DVec3 {
    DVec3::new(a[i], a[i + 1], a[i + 2])
}

/// The typed arguments of primitive `p`, counts and finiteness checked;
/// `None` for types that are not surfaces. Geometry is checked apart, by
/// [`super::check::geometry`].
fn decode_surface(p: &Primitive) -> Result<Option<SurfaceArgs>, SceneError> {
    use PrimType as T;
    if let Some(i) = p.rargs.iter().position(|x| !x.is_finite()) {
        let reason = format!("real argument {} is not a finite number", i + 1);
        return Err(SceneError::bad_arguments(p, reason));
    }
    let r = &p.rargs;
    let args = match p.ptype {
        T::Polygon => SurfaceArgs::Polygon {
            verts: (0..r.len() / 3).map(|i| vec_at(r, 3 * i)).collect(),
        },
        T::Sphere | T::Bubble => SurfaceArgs::Sphere {
            center: vec_at(r, 0),
            radius: r[3],
        },
        T::Cone | T::Cup => SurfaceArgs::Cone {
            p0: vec_at(r, 0),
            p1: vec_at(r, 3),
            r0: r[6],
            r1: r[7],
        },
        T::Cylinder | T::Tube => SurfaceArgs::Cone {
            p0: vec_at(r, 0),
            p1: vec_at(r, 3),
            r0: r[6],
            r1: r[6],
        },
        T::Ring => SurfaceArgs::Ring {
            center: vec_at(r, 0),
            normal: vec_at(r, 3),
            r0: r[6],
            r1: r[7],
        },
        T::Source => SurfaceArgs::Source {
            dir: vec_at(r, 0),
            angle: r[3],
        },
        _ => return Ok(None),
    };
    Ok(Some(args))
}

impl Primitive {
    /// A primitive with its arguments decoded and checked: counts, finite
    /// reals and, for a surface, its geometry. This is how the loader makes
    /// every primitive; tests and tools building scenes by hand use it too.
    pub fn new(
        modifier: Option<super::PrimIndex>,
        ptype: PrimType,
        name: impl Into<String>,
        sargs: Vec<String>,
        iargs: Vec<i64>,
        rargs: Vec<f64>,
        span: Span,
    ) -> Result<Primitive, SceneError> {
        let mut p = Primitive {
            modifier,
            ptype,
            name: name.into(),
            sargs,
            iargs,
            rargs,
            span,
            surface: None,
        };
        p.check_counts()?;
        p.surface = decode_surface(&p)?;
        if let Some(s) = &p.surface {
            super::check::geometry(&p, s)?;
        }
        Ok(p)
    }

    /// Check the string, integer and real counts against the type's layout.
    fn check_counts(&self) -> Result<(), SceneError> {
        let (ns, ni, nr) = (self.sargs.len(), self.iargs.len(), self.rargs.len());
        check_counts(self.ptype, ns, ni, nr).map_err(|e| e.at(&self.span, self.ptype, &self.name))
    }

    /// The decoded real arguments of a surface; `None` for other types.
    pub fn surface(&self) -> Option<&SurfaceArgs> {
        self.surface.as_ref()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use PrimType as T;

    #[test]
    fn counts() {
        assert!(check_counts(T::Sphere, 0, 0, 4).is_ok());
        let e = check_counts(T::Sphere, 0, 0, 3).unwrap_err();
        assert_eq!(
            (e.list, e.found, e.expected.as_str()),
            (ArgList::Reals, 3, "4")
        );
        let e = check_counts(T::Polygon, 0, 0, 10).unwrap_err();
        assert_eq!(e.expected, "a multiple of 3");
        let e = check_counts(T::Glass, 0, 0, 5).unwrap_err();
        assert_eq!(e.expected, "3 or 4");
        let e = check_counts(T::Plastic, 1, 0, 5).unwrap_err();
        assert_eq!(e.list, ArgList::Strings);
        assert!(check_counts(T::Texfunc, 7, 2, 1).is_ok());
        assert!(check_counts(T::Mist, 7, 2, 1).is_ok());
        let e = check_counts(T::Texfunc, 3, 0, 0).unwrap_err();
        assert_eq!(
            (e.list, e.expected.as_str()),
            (ArgList::Strings, "at least 4")
        );
        assert!(check_counts(T::Antimatter, 3, 0, 0).is_ok());
        let e = check_counts(T::Antimatter, 0, 0, 0).unwrap_err();
        assert_eq!(e.expected, "at least 1");
    }

    #[test]
    fn decoded_as_written() {
        let at = Span {
            file: "t.rad".into(),
            line: 1,
            col: 1,
        };
        let r = vec![0.0, 0.0, 0.0, 0.0, 0.0, 2.0, 0.5];
        let p = Primitive::new(None, T::Tube, "t", vec![], vec![], r, at.clone()).unwrap();
        let want = SurfaceArgs::Cone {
            p0: DVec3::ZERO,
            p1: DVec3::new(0.0, 0.0, 2.0),
            r0: 0.5,
            r1: 0.5,
        };
        assert_eq!(p.surface(), Some(&want));
        let r = vec![0.0, 0.0, 0.0, 0.0, 0.0, 3.0, 2.0, 1.0];
        let p = Primitive::new(None, T::Ring, "r", vec![], vec![], r, at.clone()).unwrap();
        let want = SurfaceArgs::Ring {
            center: DVec3::ZERO,
            normal: DVec3::new(0.0, 0.0, 3.0),
            r0: 2.0,
            r1: 1.0,
        };
        assert_eq!(p.surface(), Some(&want));
        let r = vec![0.5; 5];
        let p = Primitive::new(None, T::Plastic, "p", vec![], vec![], r, at).unwrap();
        assert_eq!(p.surface(), None);
    }
}
