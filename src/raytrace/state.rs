//! Per-ray bookkeeping that shading needs: ray types, weight, depth, the
//! aimed-at source, the medium and the antimatter clip set (the fields of
//! Radiance's `RAY` in ray.h), and the spawning of child rays with `-lr`,
//! `-lw` and Russian roulette (`rayorigin()` in raytrace.c).

use super::RenderOptions;
use crate::color::Color;
use crate::scene::PrimIndex;

/// Radiance's ray type bits (ray.h `PRIMARY`, `SHADOW`, ...); a ray's
/// cumulative type is the union of its own and all its ancestors' types.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct RayType(pub u8);

impl RayType {
    pub const PRIMARY: RayType = RayType(0o1);
    pub const SHADOW: RayType = RayType(0o2);
    pub const REFLECTED: RayType = RayType(0o4);
    pub const REFRACTED: RayType = RayType(0o10);
    pub const TRANS: RayType = RayType(0o20);
    pub const AMBIENT: RayType = RayType(0o40);
    pub const SPECULAR: RayType = RayType(0o100);
    /// Types that start a new reflection level (Radiance's `RAYREFL`).
    pub const RAYREFL: RayType = RayType(0o2 | 0o4 | 0o40 | 0o100);

    /// True if any of the bits of `other` are set.
    #[inline]
    pub fn has(self, other: RayType) -> bool {
        self.0 & other.0 != 0
    }

    /// The union of two sets of bits.
    #[inline]
    pub fn with(self, other: RayType) -> RayType {
        RayType(self.0 | other.0)
    }
}

/// Most modifiers one antimatter clip set holds (Radiance's `MAXSET` is
/// larger; scenes rarely nest more than a few).
pub const MAXCLIP: usize = 8;

/// The modifiers a ray currently ignores because it is inside antimatter
/// (Radiance's `clipset`). Fixed capacity: no allocation per ray.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default)]
pub struct ClipSet {
    ids: [u32; MAXCLIP],
    len: u8,
}

impl ClipSet {
    /// Whether surfaces with modifier `m` are invisible to this ray.
    #[inline]
    pub fn contains(&self, m: PrimIndex) -> bool {
        self.ids[..self.len as usize]
            .iter()
            .any(|&x| x as usize == m)
    }

    /// Adds `m` (entering antimatter); false if the set is full.
    pub fn insert(&mut self, m: PrimIndex) -> bool {
        if self.contains(m) {
            return true;
        }
        if self.len as usize >= MAXCLIP {
            return false;
        }
        self.ids[self.len as usize] = m as u32;
        self.len += 1;
        true
    }

    /// Removes `m` (leaving antimatter).
    pub fn remove(&mut self, m: PrimIndex) {
        let n = self.len as usize;
        if let Some(i) = self.ids[..n].iter().position(|&x| x as usize == m) {
            self.ids[i] = self.ids[n - 1];
            self.len -= 1;
        }
    }

    /// True if no modifier is clipped.
    pub fn is_empty(&self) -> bool {
        self.len == 0
    }
}

/// What shading needs to know about a ray besides its geometry.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RayState {
    /// This ray's own type (Radiance's `rtype`).
    pub rtype: RayType,
    /// Its type and its ancestors' (Radiance's `crtype`).
    pub ctype: RayType,
    /// Reflection level (Radiance's `rlvl`): 0 for view rays.
    pub depth: u32,
    /// Contribution weight to the pixel (Radiance's `rweight`).
    pub weight: f64,
    /// The light source a shadow ray is aimed at (Radiance's `rsrc`).
    pub source: Option<usize>,
    /// Extinction coefficient of the medium the ray travels in, per unit
    /// length (Radiance's `cext`; set inside dielectrics).
    pub extinction: Color,
    /// Modifiers the ray ignores (antimatter; Radiance's `clipset`).
    pub clip: ClipSet,
    /// Distance travelled by the ray's ancestors from the view point
    /// (Radiance's `raydist(parent, PRIMARY)`), for the function
    /// language's `T`.
    pub dist0: f64,
}

impl RayState {
    /// A view ray (Radiance's `rayorigin(r, PRIMARY, NULL, NULL)`).
    pub fn primary() -> Self {
        RayState {
            rtype: RayType::PRIMARY,
            ctype: RayType::PRIMARY,
            depth: 0,
            weight: 1.0,
            source: None,
            extinction: Color::ZERO,
            clip: ClipSet::default(),
            dist0: 0.0,
        }
    }

    /// A shadow ray from a surface hit by this ray toward source `source`.
    /// Shadow rays ignore the depth and weight limits.
    pub fn shadow(&self, source: usize) -> Self {
        RayState {
            rtype: RayType::SHADOW,
            ctype: self.ctype.with(RayType::SHADOW),
            depth: self.depth + 1,
            source: Some(source),
            ..*self
        }
    }

    /// Radiance's `rayorigin()`: a child of type `rt` with coefficient
    /// `coef`, leaving a surface this ray reached after distance `dist`.
    /// Returns the child and its (possibly promoted) coefficient, or `None`
    /// if `-lr`, `-lw` or Russian roulette stops it. `rand` is a uniform
    /// number in [0, 1) used only for the roulette (`-lr` <= 0).
    pub fn spawn(
        &self,
        rt: RayType,
        mut coef: Color,
        dist: f64,
        opts: &RenderOptions,
        rand: f64,
    ) -> Option<(RayState, Color)> {
        let rw = coef.max_element().min(1.0);
        let mut child = RayState {
            rtype: rt,
            ctype: self.ctype.with(rt),
            depth: self.depth + u32::from(rt.has(RayType::RAYREFL)),
            weight: self.weight * rw,
            source: if rt.has(RayType::RAYREFL) {
                None
            } else {
                self.source
            },
            dist0: self.dist0 + dist,
            ..*self
        };
        let re = self.extinction.min_element() * dist;
        if re > 0.1 {
            child.weight = if re > 92.0 {
                0.0
            } else {
                child.weight * (-re).exp()
            };
        }
        if child.weight <= 0.0 || !child.weight.is_finite() {
            return None;
        }
        if child.ctype.has(RayType::SHADOW) {
            return Some((child, coef));
        }
        let limit = opts.lr.unsigned_abs();
        if opts.lr <= 0 {
            if opts.lr < 0 && child.depth > limit {
                return None;
            }
            if child.weight >= opts.lw {
                return Some((child, coef));
            }
            if rand > child.weight / opts.lw {
                return None;
            }
            coef *= opts.lw / child.weight;
            child.weight = opts.lw;
            return Some((child, coef));
        }
        (child.weight >= opts.lw && child.depth <= limit).then_some((child, coef))
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn depth_and_weight_limits() {
        let o = RenderOptions::default();
        let mut r = RayState::primary();
        for _ in 0..7 {
            r = r
                .spawn(RayType::REFLECTED, Color::ONE, 1.0, &o, 0.5)
                .unwrap()
                .0;
        }
        assert_eq!(r.depth, 7);
        assert!(r
            .spawn(RayType::REFLECTED, Color::ONE, 1.0, &o, 0.5)
            .is_none());
        // A transferred ray does not add a level.
        assert!(r.spawn(RayType::TRANS, Color::ONE, 1.0, &o, 0.5).is_some());
        let p = RayState::primary();
        assert!(p
            .spawn(RayType::REFLECTED, Color::splat(9e-4), 1.0, &o, 0.5)
            .is_none());
    }

    #[test]
    fn russian_roulette_is_unbiased() {
        // E[coef * survive] must equal the original coefficient.
        let o = RenderOptions {
            lr: -10,
            lw: 0.01,
            ..Default::default()
        };
        let p = RayState::primary();
        let c = Color::new(0.002, 0.003, 0.001);
        let n = 200_000;
        let mut sum = Color::ZERO;
        let mut alive = 0;
        for i in 0..n {
            let u = crate::random::RandomKey::pixel(0, i, 0, 0).get(0);
            if let Some((s, k)) = p.spawn(RayType::REFLECTED, c, 1.0, &o, u) {
                sum += k;
                alive += 1;
                assert_eq!(s.weight, 0.01);
            }
        }
        let mean = sum / f64::from(n);
        assert!(((mean - c) / c).abs().max_element() < 0.02, "{mean} vs {c}");
        assert!((f64::from(alive) / f64::from(n) - 0.3).abs() < 0.01);
    }

    #[test]
    fn clip_set_insert_remove() {
        let mut s = ClipSet::default();
        assert!(s.insert(3) && s.insert(5) && s.insert(3));
        assert!(s.contains(3) && s.contains(5) && !s.contains(4));
        s.remove(3);
        assert!(!s.contains(3) && s.contains(5));
    }
}
