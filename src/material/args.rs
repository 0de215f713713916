//! Reading materials from primitives: argument layouts and checks
//! (the argument handling at the top of Radiance's normal.c, m_mirror.c,
//! glass.c, dielectric.c, m_clip.c and source.c's `m_light`).

use super::Material;
use crate::color::Color;
use crate::scene::{PrimIndex, Primitive, SceneDescription, SceneError, SceneErrorKind};
use glam::DVec3;

/// Surface types: everything else a primitive can be is a modifier.
const SURFACES: &[&str] = &[
    "polygon", "sphere", "bubble", "cone", "cup", "cylinder", "tube", "ring", "source", "instance",
    "mesh",
];

fn bad(p: &Primitive, reason: String) -> SceneError {
    SceneError::new(
        p.span.clone(),
        SceneErrorKind::BadArguments {
            ptype: p.ptype.clone(),
            name: p.name.clone(),
            reason,
        },
    )
}

/// Checks the string, integer and real counts. `strings` and `reals` are
/// the allowed ranges; `layout` names the reals for the message.
fn counts(
    p: &Primitive,
    strings: (usize, usize),
    reals: (usize, usize),
    layout: &str,
) -> Result<(), SceneError> {
    let ns = p.sargs.len();
    if ns < strings.0 || ns > strings.1 {
        let want = match strings {
            (a, b) if a == b => format!("{a}"),
            (a, usize::MAX) => format!("at least {a}"),
            (a, b) => format!("{a} to {b}"),
        };
        return Err(bad(
            p,
            format!("expected {want} string arguments, got {ns}"),
        ));
    }
    if !p.iargs.is_empty() {
        let n = p.iargs.len();
        return Err(bad(p, format!("expected 0 integer arguments, got {n}")));
    }
    let nr = p.rargs.len();
    if nr < reals.0 || nr > reals.1 {
        let want = if reals.0 == reals.1 {
            format!("{}", reals.0)
        } else {
            format!("{} or {}", reals.0, reals.1)
        };
        return Err(bad(
            p,
            format!("expected {want} real arguments ({layout}), got {nr}"),
        ));
    }
    Ok(())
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
        .rposition(|q| q.name == name && !SURFACES.contains(&q.ptype.as_str()))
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
) -> Result<Option<Material>, SceneError> {
    let p = &scene.primitives[index];
    let r = &p.rargs;
    let m = match p.ptype.as_str() {
        "plastic" | "metal" => {
            counts(p, (0, 0), (5, 5), "red green blue specularity roughness")?;
            let (color, spec, rough) = (rgb(r), r[3], r[4]);
            if p.ptype == "plastic" {
                Material::Plastic { color, spec, rough }
            } else {
                Material::Metal { color, spec, rough }
            }
        }
        "trans" => {
            let layout = "red green blue specularity roughness transmissivity transmitted_specular";
            counts(p, (0, 0), (7, 7), layout)?;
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
        "mirror" => {
            counts(p, (0, 1), (3, 3), "red green blue")?;
            let alternate = match p.sargs.first() {
                Some(s) => Some(lastmod(scene, index, s, "alternate material")?),
                None => None,
            };
            Material::Mirror {
                color: rgb(r),
                alternate,
            }
        }
        "glass" => {
            counts(p, (0, 0), (3, 4), "red green blue [refractive_index]")?;
            let rindex = r.get(3).copied().unwrap_or(super::glass::RINDEX);
            Material::Glass {
                color: rgb(r),
                rindex,
            }
        }
        "dielectric" => {
            counts(
                p,
                (0, 0),
                (5, 5),
                "red green blue refractive_index hartmann_constant",
            )?;
            Material::Dielectric {
                color: rgb(r),
                rindex: r[3],
                hartmann: r[4],
            }
        }
        "light" => {
            counts(p, (0, 0), (3, 3), "red green blue")?;
            Material::Light { color: rgb(r) }
        }
        "illum" => {
            counts(p, (0, 1), (3, 3), "red green blue")?;
            let alternate = match p.sargs.first() {
                Some(s) => lastmod(scene, index, s, "alternate material")?,
                None => None,
            };
            Material::Illum {
                color: rgb(r),
                alternate,
            }
        }
        "glow" => {
            counts(p, (0, 0), (4, 4), "red green blue max_radius")?;
            Material::Glow {
                color: rgb(r),
                radius: r[3],
            }
        }
        "spotlight" => {
            counts(p, (0, 0), (7, 7), "red green blue angle x_dir y_dir z_dir")?;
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
        "antimatter" => {
            counts(p, (1, usize::MAX), (0, 0), "none")?;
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
        _ => return Ok(None),
    };
    Ok(Some(m))
}
