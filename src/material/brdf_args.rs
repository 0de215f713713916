//! Reading the function materials' arguments (the set-up in Radiance's
//! m_brdf.c: `m_brdf2`'s `getdata` and `getfunc(m, 1 or 2, 0, 0)`,
//! `m_brdf`'s `getfunc(m, 9, 0x3f, 0)`): which string argument is the
//! function file, which are expressions and which name functions, the
//! data file and its dimensions. The counts were checked by the type's
//! layout (scene/args.rs).

use super::brdf::{BrdfFunc, BrdfFuncs, BrdfKind};
use super::brtdf::BrtdFunc;
use super::Material;
use crate::cal::{Arity, CalErrorKind};
use crate::color::Color;
use crate::pattern::{FuncLoader, FuncMod, PatternError};
use crate::scene::{PrimType, Primitive, SceneError};

/// [`FuncLoader::func_calls`] with each named function called with at
/// most its `n` arguments: one defined with fewer takes the first ones
/// (Radiance's `funvalue` passes them all, and a function reads only its
/// own); one defined with more is the loader's arity error.
fn with_calls(
    loader: &mut FuncLoader,
    p: &Primitive,
    (ff, ef): (usize, u32),
    calls: &[(&str, usize)],
) -> Result<FuncMod, PatternError> {
    let mut calls: Vec<(&str, Option<usize>)> = calls.iter().map(|&(f, n)| (f, Some(n))).collect();
    loop {
        let e = match loader.func_calls(p, ff, ef, &calls) {
            Err(PatternError::Cal(e)) => e,
            r => return r,
        };
        let fewer = match &e.kind {
            CalErrorKind::Arity {
                name,
                want: Arity::Exactly(k),
                got,
            } if k < got && *e.file == format!("string argument \"{name}\"") => calls
                .iter_mut()
                .find(|c| c.0 == name && c.1 == Some(*got))
                .map(|c| c.1 = Some(*k)),
            _ => None,
        };
        if fewer.is_none() {
            return Err(PatternError::Cal(e));
        }
    }
}

fn rgb(r: &[f64]) -> Color {
    Color::new(r[0], r[1], r[2])
}

/// plasfunc, metfunc, transfunc, plasdata, metdata or transdata.
pub(super) fn brdf_func(p: &Primitive, loader: &mut FuncLoader) -> Result<Material, SceneError> {
    use PrimType as T;
    let (r, s) = (&p.rargs, &p.sargs);
    let kind = match p.ptype {
        T::Plasfunc | T::Plasdata => BrdfKind::Plastic,
        T::Metfunc | T::Metdata => BrdfKind::Metal,
        _ => BrdfKind::Trans,
    };
    let funcs = if matches!(p.ptype, T::Plasdata | T::Metdata | T::Transdata) {
        (|| {
            let data = loader.data(&s[1])?;
            // The coordinate functions run up to the transform.
            let coords: Vec<&str> = s[3..]
                .iter()
                .take_while(|a| !a.starts_with('-'))
                .map(String::as_str)
                .collect();
            if coords.len() != data.nd() {
                return Err(PatternError::Dimensions {
                    what: "data file",
                    file: s[1].clone(),
                    found: data.nd(),
                    want: coords.len(),
                });
            }
            let mut calls = vec![(s[0].as_str(), 5)];
            calls.extend(coords.iter().map(|&c| (c, 4)));
            let f = with_calls(loader, p, (2, 0), &calls)?;
            Ok(BrdfFuncs {
                f,
                data: Some(data),
            })
        })()
    } else {
        with_calls(loader, p, (1, 0), &[(&s[0], 4)]).map(|f| BrdfFuncs { f, data: None })
    };
    let funcs = funcs.map_err(|e| e.at(p))?;
    let (trans, tspec) = match kind {
        BrdfKind::Trans => (r[4], r[5]),
        _ => (0.0, 0.0),
    };
    Ok(Material::BrdfFunc(Box::new(BrdfFunc {
        kind,
        color: rgb(r),
        spec: r[3],
        trans,
        tspec,
        funcs,
    })))
}

/// BRTDfunc: the six expressions in two sets (a failure in one leaves the
/// other's ray, as Radiance checks each triple), the named functions.
pub(super) fn brtd_func(p: &Primitive, loader: &mut FuncLoader) -> Result<Material, SceneError> {
    let (r, s) = (&p.rargs, &p.sargs);
    let mut names: Vec<(&str, usize)> = Vec::new();
    let brtd = [6, 7, 8].map(|i| match s[i].as_str() {
        "0" => None,
        name => Some(match names.iter().position(|n| n.0 == name) {
            Some(k) => k,
            None => {
                names.push((name, 4));
                names.len() - 1
            }
        }),
    });
    let refl = with_calls(loader, p, (9, 0x07), &names).map_err(|e| e.at(p))?;
    let trns = loader.func(p, 9, 0x38).map_err(|e| e.at(p))?;
    Ok(Material::BrtdFunc(Box::new(BrtdFunc {
        front: rgb(r),
        back: rgb(&r[3..]),
        tdiff: rgb(&r[6..]),
        refl: BrdfFuncs {
            f: refl,
            data: None,
        },
        trns: BrdfFuncs {
            f: trns,
            data: None,
        },
        brtd,
        directional: !s[6].starts_with('0'),
    })))
}
