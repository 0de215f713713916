//! The materials and modifier chains of a scene, by primitive index
//! (Radiance keeps them in its object table; `findmaterial` and the
//! `omod` links are read from here while shading).

use super::Material;
use crate::pattern::{FuncLoader, PatternTable};
use crate::scene::{PrimIndex, RayPath, SceneDescription, SceneError};

/// Every material of a scene, indexed by [`PrimIndex`].
#[derive(Clone, Debug, Default)]
pub struct MaterialTable {
    mats: Vec<Option<Material>>,
    /// Each primitive's modifier (Radiance's `omod`), for walking chains.
    mods: Vec<Option<PrimIndex>>,
    /// The patterns, textures and mixtures.
    pub patterns: PatternTable,
}

impl MaterialTable {
    /// Reads every material of the scene, and its patterns with files
    /// found in the working directory; the first bad one is an
    /// error.
    pub fn build(scene: &SceneDescription) -> Result<Self, SceneError> {
        MaterialTable::build_with(scene, &RayPath::default())
    }

    /// [`MaterialTable::build`] with files found on `raypath`.
    pub fn build_with(scene: &SceneDescription, raypath: &RayPath) -> Result<Self, SceneError> {
        let mut loader = FuncLoader::new(raypath);
        let mats = (0..scene.primitives.len())
            .map(|i| Material::from_primitive_with(scene, i, &mut loader))
            .collect::<Result<_, _>>()?;
        let mods = scene.primitives.iter().map(|p| p.modifier).collect();
        let patterns = PatternTable::build_with(scene, &mut loader)?;
        Ok(MaterialTable {
            mats,
            mods,
            patterns,
        })
    }

    /// Whether the chain from modifier `first` holds a pattern, texture
    /// or mixture before its material or among the material's own.
    pub fn chain_has_patterns(&self, first: Option<PrimIndex>) -> bool {
        self.chain_any(first, |_| true)
    }

    /// Whether the chain from modifier `first` holds a mixture.
    pub fn chain_has_mixture(&self, first: Option<PrimIndex>) -> bool {
        self.chain_any(first, |p| {
            matches!(p, crate::pattern::Pattern::MixFunc { .. })
        })
    }

    /// Whether a pattern of the chain from `first` satisfies `pred`
    /// (modifiers are defined before their users, so chains end).
    fn chain_any(
        &self,
        first: Option<PrimIndex>,
        pred: impl Fn(&crate::pattern::Pattern) -> bool,
    ) -> bool {
        let mut m = first;
        while let Some(i) = m {
            if self.patterns.get(i).is_some_and(&pred) {
                return true;
            }
            m = self.modifier(i);
        }
        false
    }

    /// The modifier of primitive `index` (`None` for void).
    #[inline]
    pub fn modifier(&self, index: PrimIndex) -> Option<PrimIndex> {
        self.mods.get(index).copied().flatten()
    }

    /// The material defined by primitive `index`, if it is one.
    #[inline]
    pub fn get(&self, index: PrimIndex) -> Option<&Material> {
        self.mats.get(index).and_then(Option::as_ref)
    }

    /// The material of surface primitive `prim` (Radiance's
    /// `findmaterial`): the first material along its modifier chain.
    pub fn material_of(&self, scene: &SceneDescription, prim: PrimIndex) -> Option<PrimIndex> {
        let mut m = scene.primitives.get(prim)?.modifier;
        while let Some(i) = m {
            if self.get(i).is_some() {
                return Some(i);
            }
            m = scene.primitives.get(i)?.modifier;
        }
        None
    }

    /// A table from explicit entries (tests and tools).
    pub fn from_vec(mats: Vec<Option<Material>>) -> Self {
        let mods = vec![None; mats.len()];
        MaterialTable {
            mats,
            mods,
            patterns: PatternTable::default(),
        }
    }
}
