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
#[derive(Clone, Copy, Debug)]
enum Def {
    /// A primitive in the scene.
    Kept(PrimIndex),
    /// A skipped primitive, standing for its own (resolved) modifier.
    Skipped(Option<PrimIndex>),
}

/// Builds a [`SceneDescription`] from raw primitives in reading order.
pub struct Resolver {
    skip_unsupported: bool,
    scene: SceneDescription,
    defs: HashMap<String, Def>,
    /// Skipped types in first-seen order, with counts.
    skipped: Vec<(PrimType, usize)>,
}

impl Resolver {
    pub fn new(skip_unsupported: bool) -> Self {
        Resolver {
            skip_unsupported,
            scene: SceneDescription::default(),
            defs: HashMap::new(),
            skipped: Vec::new(),
        }
    }

    fn lookup(&self, name: &str, p: &RawPrim) -> Result<Def, SceneError> {
        self.defs.get(name).copied().ok_or_else(|| {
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
                Def::Skipped(m) => m,
            }),
        }
    }

    /// Add the next primitive.
    pub fn add(&mut self, p: RawPrim) -> Result<(), SceneError> {
        if p.ptype == PrimType::Alias {
            return self.add_alias(p);
        }
        let modifier = self.modifier_of(&p)?;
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
                self.defs.insert(p.name, Def::Skipped(modifier));
            }
            return Ok(());
        }
        let prim = Primitive::new(modifier, p.ptype, p.name, p.sargs, p.iargs, p.rargs, p.span)?;
        self.push(prim);
        Ok(())
    }

    fn push(&mut self, prim: Primitive) {
        let index = self.scene.primitives.len();
        if prim.ptype.is_modifier() {
            self.defs.insert(prim.name.clone(), Def::Kept(index));
        }
        self.scene.primitives.push(prim);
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
                let prim = Primitive {
                    modifier: if inherit { orig.modifier } else { given },
                    name: p.name,
                    span: p.span,
                    ..orig.clone()
                };
                self.push(prim);
            }
            Def::Skipped(m) => {
                let m = if inherit { m } else { given };
                self.defs.insert(p.name, Def::Skipped(m));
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
