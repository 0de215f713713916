//! Distant sources (Radiance's `source`, `ssetsrc` in srcsupp.c and
//! `sourcehit` in source.c).
//!
//! Arguments `dx dy dz angle`: the direction towards the source and its
//! angular diameter in degrees. A distant source is not in the BVH: a ray
//! that hits nothing hits every source whose cone contains its direction.
//! Radiance tests `2 pi (1 - cos a) <= solid angle`, which for 180 degrees
//! is a hemisphere (a sky) and for 360 the whole sphere; the same test is
//! used here, so larger angles behave exactly as they do in Radiance.

use crate::scene::{PrimIndex, Primitive, SurfaceArgs};
use glam::DVec3;
use std::f64::consts::PI;

/// A light at infinite distance: the sun, or a sky (hemi)sphere.
#[derive(Clone, Debug, PartialEq)]
pub struct DistantSource {
    /// The `source` primitive.
    pub prim: PrimIndex,
    /// Unit direction towards the source.
    pub dir: DVec3,
    /// Half the angular diameter, in radians.
    pub half_angle: f64,
    /// Solid angle, `2 pi (1 - cos half_angle)` steradians.
    pub solid_angle: f64,
}

impl DistantSource {
    /// The distant source of primitive number `prim`, from its decoded
    /// arguments (direction and angle checked when read); `None` if `p` is
    /// not a `source`.
    pub fn from_primitive(p: &Primitive, prim: PrimIndex) -> Option<DistantSource> {
        let &SurfaceArgs::Source { dir, angle } = p.surface()? else {
            return None;
        };
        let half_angle = angle.to_radians() / 2.0;
        Some(DistantSource {
            prim,
            dir: dir.normalize(),
            half_angle,
            solid_angle: 2.0 * PI * (1.0 - half_angle.cos()),
        })
    }

    /// Whether a ray going in direction `dir` (unit) reaches this source.
    #[inline]
    pub fn contains(&self, dir: DVec3) -> bool {
        2.0 * PI * (1.0 - self.dir.dot(dir)) <= self.solid_angle
    }
}

#[cfg(test)]
mod tests {
    use super::super::testutil::{prim, try_prim};
    use super::DistantSource;
    use glam::DVec3;

    fn source(args: &[f64]) -> DistantSource {
        DistantSource::from_primitive(&prim("source", "sun", args), 3).expect("a source")
    }

    #[test]
    fn sun_cone() {
        let s = source(&[0.0, 0.0, 2.0, 0.5]);
        assert_eq!(s.dir, DVec3::Z);
        assert_eq!(s.prim, 3);
        assert!((s.half_angle - 0.25f64.to_radians()).abs() < 1e-15);
        let h = s.half_angle;
        let series = std::f64::consts::PI * h * h * (1.0 - h * h / 12.0);
        assert!((s.solid_angle - series).abs() < 1e-15);
        assert!(s.contains(DVec3::Z));
        let inside = 0.24f64.to_radians();
        let outside = 0.26f64.to_radians();
        assert!(s.contains(DVec3::new(inside.sin(), 0.0, inside.cos())));
        assert!(!s.contains(DVec3::new(outside.sin(), 0.0, outside.cos())));
        assert!(!s.contains(-DVec3::Z));
    }

    #[test]
    fn sky_hemisphere_and_sphere() {
        let sky = source(&[0.0, 0.0, 1.0, 180.0]);
        assert!((sky.solid_angle - 2.0 * std::f64::consts::PI).abs() < 1e-12);
        assert!(sky.contains(DVec3::new(1.0, 0.0, 0.01).normalize()));
        assert!(!sky.contains(DVec3::new(1.0, 0.0, -0.01).normalize()));
        let all = source(&[0.0, 0.0, 1.0, 360.0]);
        assert!(all.contains(-DVec3::Z));
        assert!(all.contains(DVec3::X));
    }

    #[test]
    fn bad_input() {
        let err = |args: &[f64]| try_prim("source", "sun", args).unwrap_err().to_string();
        assert_eq!(
            err(&[0.0, 0.0, 0.0, 0.5]),
            "test.rad:7:1: degenerate source \"sun\": zero direction vector"
        );
        assert_eq!(
            err(&[0.0, 0.0, 1.0, 0.0]),
            "test.rad:7:1: degenerate source \"sun\": zero angle"
        );
        assert_eq!(
            err(&[0.0, 0.0, 1.0, 5e-324]),
            "test.rad:7:1: degenerate source \"sun\": zero angle"
        );
        assert_eq!(
            err(&[0.0, 0.0, 1.0, -1.0]),
            "test.rad:7:1: degenerate source \"sun\": negative angle -1"
        );
        assert_eq!(
            err(&[0.0, 0.0, 1.0]),
            "test.rad:7:1: wrong number of reals for source \"sun\": found 3, expected 4"
        );
        assert!(
            DistantSource::from_primitive(&prim("sphere", "s", &[0.0, 0.0, 0.0, 1.0]), 0).is_none()
        );
    }
}
