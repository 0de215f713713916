//! Distant sources (Radiance's `source`, `ssetsrc` in srcsupp.c and
//! `sourcehit` in source.c).
//!
//! Arguments `dx dy dz angle`: the direction towards the source and its
//! angular diameter in degrees. A distant source is not in the BVH: a ray
//! that hits nothing hits every source whose cone contains its direction.
//! Radiance tests `2 pi (1 - cos a) <= solid angle`, which for 180 degrees
//! is a hemisphere (a sky) and for 360 the whole sphere; the same test is
//! used here, so larger angles behave exactly as they do in Radiance.

use super::{degenerate, real_args, vec_at};
use crate::scene::{PrimIndex, Primitive, SceneError};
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
    /// Builds the distant source of primitive number `prim`.
    pub fn from_primitive(p: &Primitive, prim: PrimIndex) -> Result<DistantSource, SceneError> {
        let a = real_args(p, 4)?;
        let dir = vec_at(a, 0)
            .try_normalize()
            .ok_or_else(|| degenerate(p, "zero direction"))?;
        let half_angle = a[3].to_radians() / 2.0;
        if half_angle <= 0.0 {
            return Err(degenerate(p, format!("angle {} is not positive", a[3])));
        }
        Ok(DistantSource {
            prim,
            dir,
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
    use super::super::testutil::prim;
    use super::DistantSource;
    use glam::DVec3;

    fn source(args: &[f64]) -> DistantSource {
        DistantSource::from_primitive(&prim("source", "sun", args), 3).unwrap()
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
        let err = |args: &[f64]| {
            DistantSource::from_primitive(&prim("source", "sun", args), 0)
                .unwrap_err()
                .to_string()
        };
        assert_eq!(
            err(&[0.0, 0.0, 0.0, 0.5]),
            "test.rad:7:1: degenerate source \"sun\": zero direction"
        );
        assert_eq!(
            err(&[0.0, 0.0, 1.0, 0.0]),
            "test.rad:7:1: degenerate source \"sun\": angle 0 is not positive"
        );
        assert_eq!(
            err(&[0.0, 0.0, 1.0]),
            "test.rad:7:1: bad arguments for source \"sun\": expected 4 real arguments, got 3"
        );
    }
}
