//! Reading materials from primitives: their real arguments as colours and
//! parameters, their string arguments as modifiers, and the checks on
//! values (the argument handling at the top of Radiance's normal.c,
//! m_mirror.c, glass.c, dielectric.c, m_clip.c, source.c's `m_light`,
//! aniso.c and ashikhmin.c).
//! The counts were checked against the type's layout when the primitive
//! was made (`scene::Primitive::new`, Radiance's readfargs.c).

use super::Material;
use crate::color::Color;
use crate::pattern::FuncLoader;
use crate::scene::{PrimIndex, PrimType, Primitive, SceneDescription, SceneError};
use glam::DVec3;

fn bad(p: &Primitive, reason: String) -> SceneError {
    SceneError::bad_arguments(p, reason)
}

/// Radiance's `lastmod()`: the latest modifier named `name` defined before
/// primitive `index`; `None` for `void`.
fn lastmod(
    scene: &SceneDescription,
    index: PrimIndex,
    name: &str,
    what: &str,
) -> Result<Option<PrimIndex>, SceneError> {
    if name == "void" {
        return Ok(None);
    }
    let p = &scene.primitives[index];
    scene.primitives[..index]
        .iter()
        .rposition(|q| q.name == name && q.ptype.is_modifier())
        .map(Some)
        .ok_or_else(|| bad(p, format!("undefined {what} \"{name}\"")))
}

fn rgb(r: &[f64]) -> Color {
    Color::new(r[0], r[1], r[2])
}

/// Reads primitive `index` as a material; `Ok(None)` if it is not one.
pub(super) fn parse(
    scene: &SceneDescription,
    index: PrimIndex,
    loader: &mut FuncLoader,
) -> Result<Option<Material>, SceneError> {
    use PrimType as T;
    let p = &scene.primitives[index];
    let r = &p.rargs;
    let m = match p.ptype {
        T::Plastic | T::Metal => {
            let (color, spec, rough) = (rgb(r), r[3], r[4]);
            if p.ptype == T::Plastic {
                Material::Plastic { color, spec, rough }
            } else {
                Material::Metal { color, spec, rough }
            }
        }
        T::Trans => {
            for (i, what) in [(5, "transmissivity"), (6, "transmitted specular fraction")] {
                if !(0.0..=1.0).contains(&r[i]) {
                    return Err(bad(p, format!("{what} {} is outside [0, 1]", r[i])));
                }
            }
            Material::Trans {
                color: rgb(r),
                spec: r[3],
                rough: r[4],
                trans: r[5],
                tspec: r[6],
            }
        }
        T::Mirror => {
            let alternate = match p.sargs.first() {
                Some(s) => Some(lastmod(scene, index, s, "alternate material")?),
                None => None,
            };
            Material::Mirror {
                color: rgb(r),
                alternate,
            }
        }
        T::Glass => {
            let rindex = r.get(3).copied().unwrap_or(super::glass::RINDEX);
            Material::Glass {
                color: rgb(r),
                rindex,
            }
        }
        T::Dielectric => Material::Dielectric {
            color: rgb(r),
            rindex: r[3],
            hartmann: r[4],
        },
        T::Light => Material::Light { color: rgb(r) },
        T::Illum => {
            let alternate = match p.sargs.first() {
                Some(s) => lastmod(scene, index, s, "alternate material")?,
                None => None,
            };
            Material::Illum {
                color: rgb(r),
                alternate,
            }
        }
        T::Glow => Material::Glow {
            color: rgb(r),
            radius: r[3],
        },
        T::Spotlight => {
            if r[3] <= 1e-6 {
                return Err(bad(p, format!("cone angle {} is not positive", r[3])));
            }
            let aim = DVec3::new(r[4], r[5], r[6]);
            if aim.length() == 0.0 {
                return Err(bad(p, "zero focus vector".into()));
            }
            Material::Spotlight {
                color: rgb(r),
                angle: r[3],
                aim,
            }
        }
        T::Antimatter => {
            let shade_with = lastmod(scene, index, &p.sargs[0], "modifier")?;
            let mut modifiers = Vec::with_capacity(p.sargs.len());
            for s in &p.sargs {
                if let Some(m) = lastmod(scene, index, s, "modifier")? {
                    if !modifiers.contains(&m) {
                        modifiers.push(m);
                    }
                }
            }
            if modifiers.len() > super::MAXCLIP {
                let n = modifiers.len();
                let reason = format!("{n} modifiers, at most {} supported", super::MAXCLIP);
                return Err(bad(p, reason));
            }
            Material::Antimatter {
                modifiers,
                shade_with,
            }
        }
        T::Plastic2 | T::Metal2 | T::Trans2 => {
            for (i, what) in [(4, "u"), (5, "v")] {
                if r[i] <= super::FTINY {
                    return Err(bad(p, format!("{what} roughness {} is too small", r[i])));
                }
            }
            let a = Box::new(super::Aniso {
                color: rgb(r),
                spec: r[3],
                u_rough: r[4],
                v_rough: r[5],
                trans: r.get(6).copied().unwrap_or(0.0),
                tspec: r.get(7).copied().unwrap_or(0.0),
                orient: orient(p, loader)?,
            });
            match p.ptype {
                T::Plastic2 => Material::Plastic2(a),
                T::Metal2 => Material::Metal2(a),
                _ => Material::Trans2(a),
            }
        }
        T::Ashik2 => Material::Ashik2(Box::new(super::Ashik {
            color: rgb(r),
            spec: rgb(&r[3..]),
            u_power: r[6],
            v_power: r[7],
            orient: orient(p, loader)?,
        })),
        T::Plasfunc | T::Metfunc | T::Transfunc | T::Plasdata | T::Metdata | T::Transdata => {
            super::brdf_args::brdf_func(p, loader)?
        }
        T::BrtdFunc => super::brdf_args::brtd_func(p, loader)?,
        _ => return Ok(None),
    };
    Ok(Some(m))
}

/// The orientation vector of an anisotropic type: string arguments
/// `ux uy uz funcfile [transform]` (Radiance's `getfunc(m, 3, 0x7, 1)`).
fn orient(p: &Primitive, loader: &mut FuncLoader) -> Result<super::Orient, SceneError> {
    loader
        .func(p, 3, 0x7)
        .map(super::Orient)
        .map_err(|e| e.at(p))
}
