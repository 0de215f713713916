//! Resolving modifiers (Radiance's modobject.c and the alias handling of
//! readobj.c and m_alias.c): each modifier name means its most recent
//! earlier definition; `void` is none. An alias
//! `mod alias new old` becomes a copy of `old` named `new` with modifier
//! `mod` (or `old`'s own modifier when `mod` is `inherit`). Unsupported
//! types are an error, or with `skip_unsupported` are left out, and what
//! used them as modifier uses their modifier instead.

use super::parser::RawPrim;
use super::{PrimIndex, PrimType, Primitive, SceneDescription};
use super::{SceneError, SceneErrorKind as K};
use std::collections::HashMap;

/// What a modifier name currently stands for.
#[derive(Clone, Debug)]
enum Def {
    /// A primitive in the scene.
    Kept(PrimIndex),
    /// A skipped primitive, standing for its own (resolved) modifier, and
    /// the first skipped modifier of its chain (itself, or one before).
    Skipped(Option<PrimIndex>, Dropped),
}

/// A modifier left out by `--skip-unsupported`: its type and name.
type Dropped = (PrimType, String);

/// Builds a [`SceneDescription`] from raw primitives in reading order.
pub struct Resolver {
    skip_unsupported: bool,
    scene: SceneDescription,
    defs: HashMap<String, Def>,
    /// Skipped types in first-seen order, with counts.
    skipped: Vec<(PrimType, usize)>,
    /// Per kept primitive: the first skipped modifier its chain lost.
    lost: Vec<Option<Dropped>>,
}

impl Resolver {
    pub fn new(skip_unsupported: bool) -> Self {
        Resolver {
            skip_unsupported,
            scene: SceneDescription::default(),
            defs: HashMap::new(),
            skipped: Vec::new(),
            lost: Vec::new(),
        }
    }

    fn lookup(&self, name: &str, p: &RawPrim) -> Result<Def, SceneError> {
        self.defs.get(name).cloned().ok_or_else(|| {
            SceneError::new(
                p.span.clone(),
                K::UndefinedModifier {
                    modifier: name.to_string(),
                    ptype: p.ptype,
                    name: p.name.clone(),
                },
            )
        })
    }

    fn modifier_of(&self, p: &RawPrim) -> Result<Option<PrimIndex>, SceneError> {
        match p.modifier.as_str() {
            "void" => Ok(None),
            "inherit" => Err(SceneError::new(
                p.span.clone(),
                K::MisplacedInherit {
                    ptype: p.ptype,
                    name: p.name.clone(),
                },
            )),
            m => Ok(match self.lookup(m, p)? {
                Def::Kept(i) => Some(i),
                Def::Skipped(m, _) => m,
            }),
        }
    }

    /// Add the next primitive.
    pub fn add(&mut self, p: RawPrim) -> Result<(), SceneError> {
        if p.ptype == PrimType::Alias {
            return self.add_alias(p);
        }
        let modifier = self.modifier_of(&p)?;
        let lost = self.lost_by(&p.modifier);
        let lights = is_light(p.ptype) || (p.ptype.is_surface() && self.lit_by(modifier));
        if let (Some((ptype, name)), true) = (&lost, lights) {
            return Err(SceneError::new(
                p.span,
                K::DroppedLightModifier {
                    ptype: *ptype,
                    name: name.clone(),
                    light_type: p.ptype,
                    light: p.name,
                },
            ));
        }
        if !p.ptype.is_supported() {
            if !self.skip_unsupported {
                return Err(SceneError::new(
                    p.span,
                    K::Unsupported {
                        ptype: p.ptype,
                        name: p.name,
                    },
                ));
            }
            self.count_skipped(p.ptype);
            if p.ptype.is_modifier() {
                let first = lost.unwrap_or_else(|| (p.ptype, p.name.clone()));
                self.defs.insert(p.name, Def::Skipped(modifier, first));
            }
            return Ok(());
        }
        let prim = Primitive::new(modifier, p.ptype, p.name, p.sargs, p.iargs, p.rargs, p.span)?;
        self.push(prim, lost);
        Ok(())
    }

    /// Whether the first material along the chain from `m` is a light.
    fn lit_by(&self, mut m: Option<PrimIndex>) -> bool {
        while let Some(i) = m {
            let q = &self.scene.primitives[i];
            if q.ptype.is_material() {
                return is_light(q.ptype);
            }
            m = q.modifier;
        }
        false
    }

    /// The first skipped modifier along the chain that modifier name
    /// `name` starts.
    fn lost_by(&self, name: &str) -> Option<Dropped> {
        match self.defs.get(name)? {
            Def::Skipped(_, first) => Some(first.clone()),
            Def::Kept(i) => self.lost.get(*i).cloned().flatten(),
        }
    }

    fn push(&mut self, prim: Primitive, lost: Option<Dropped>) {
        let index = self.scene.primitives.len();
        if prim.ptype.is_modifier() {
            self.defs.insert(prim.name.clone(), Def::Kept(index));
        }
        self.scene.primitives.push(prim);
        self.lost.push(lost);
    }

    fn count_skipped(&mut self, ptype: PrimType) {
        match self.skipped.iter_mut().find(|(t, _)| *t == ptype) {
            Some((_, n)) => *n += 1,
            None => self.skipped.push((ptype, 1)),
        }
    }

    fn add_alias(&mut self, p: RawPrim) -> Result<(), SceneError> {
        let inherit = p.modifier == "inherit";
        let given = if inherit { None } else { self.modifier_of(&p)? };
        let old = p.sargs.first().map_or("", String::as_str);
        match self.lookup(old, &p)? {
            Def::Kept(i) => {
                let orig = &self.scene.primitives[i];
                let lost = if inherit {
                    self.lost[i].clone()
                } else {
                    self.lost_by(&p.modifier)
                };
                let prim = Primitive {
                    modifier: if inherit { orig.modifier } else { given },
                    name: p.name,
                    span: p.span,
                    ..orig.clone()
                };
                self.push(prim, lost);
            }
            Def::Skipped(m, first) => {
                let m = if inherit { m } else { given };
                self.defs.insert(p.name, Def::Skipped(m, first));
            }
        }
        Ok(())
    }

    /// The scene and one warning per skipped type.
    pub fn finish(self) -> (SceneDescription, Vec<String>) {
        let warnings = self
            .skipped
            .iter()
            .map(|(t, n)| {
                let noun = if *n == 1 { "primitive" } else { "primitives" };
                format!("skipped {n} {noun} of unsupported type \"{t}\"")
            })
            .collect();
        (self.scene, warnings)
    }
}

/// The light types, whose light a dropped modifier would change.
fn is_light(t: PrimType) -> bool {
    matches!(
        t,
        PrimType::Light | PrimType::Glow | PrimType::Illum | PrimType::Spotlight
    )
}
