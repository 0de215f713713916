//! One ambient record (Radiance's `AMBVAL`, ambient.h) and its validity
//! check (ambio.c's `ambvalOK`, made stricter: every field is checked).

use super::{AmbientError, FHUGE, FTINY};
use crate::color::Color;
use glam::DVec3;
use serde::{Deserialize, Serialize};

/// A cached indirect irradiance value: Radiance's `AMBVAL`.
///
/// `value` is the irradiance the hemisphere delivered, divided by π and
/// with the assumed reflectance undone, so a surface of reflectance ρ
/// shows `ρ * value` (Radiance's `multambient`). `radii[0] <= radii[1]`
/// are the record's validity radii along `up` and along `normal × up`;
/// the gradients are in the same (u, v) frame.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct AmbientRecord {
    /// Where it was computed.
    #[serde(with = "vec3")]
    pub pos: DVec3,
    /// The unperturbed surface normal there, facing the incoming ray.
    #[serde(with = "vec3")]
    pub normal: DVec3,
    /// The u direction (`udir`): unit, perpendicular to `normal`, the axis
    /// of `radii[0]`.
    #[serde(with = "vec3")]
    pub up: DVec3,
    /// Ambient bounce level of the ray that asked for it (0: first bounce).
    pub level: u32,
    /// Weight of that ray (in (0, 1]).
    pub weight: f64,
    /// Validity radii along u and v (`rad`), `radii[0] <= radii[1]`.
    pub radii: [f64; 2],
    /// The ambient value.
    #[serde(with = "vec3")]
    pub value: Color,
    /// Relative change of the value per unit move along u and v (`gpos`).
    pub pos_gradient: [f64; 2],
    /// Relative change of the value per radian of normal rotation about
    /// u and v (`gdir`).
    pub dir_gradient: [f64; 2],
    /// Directions (32 sectors of the tangent plane) in which an occluder
    /// is close enough that the record may leak light (`corral`).
    pub corral: u32,
}

/// Vectors as `[x, y, z]` on the wire (glam's serde feature is off).
mod vec3 {
    use glam::DVec3;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer>(v: &DVec3, s: S) -> Result<S::Ok, S::Error> {
        v.to_array().serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<DVec3, D::Error> {
        <[f64; 3]>::deserialize(d).map(DVec3::from_array)
    }
}

/// Highest bounce level a record may have (the file stores it in a byte).
pub const MAX_LEVEL: u32 = 255;

fn finite_in(v: f64, lo: f64, hi: f64) -> bool {
    v.is_finite() && v >= lo && v <= hi
}

impl AmbientRecord {
    /// Checks every field: finite position and gradients within Radiance's
    /// `FHUGE`, unit perpendicular normal and u direction, weight in
    /// (0, 1], radii in (0, FHUGE) with `radii[0] <= radii[1]`, a
    /// non-negative finite value, level at most 255. Records made
    /// elsewhere (files, other clients) are checked before insertion.
    pub fn validate(&self) -> Result<(), AmbientError> {
        let bad = |what| Err(AmbientError::BadRecord(what));
        if !self
            .pos
            .to_array()
            .iter()
            .all(|&c| finite_in(c, -FHUGE, FHUGE))
        {
            return bad("position not finite");
        }
        for (v, what) in [(self.normal, "normal"), (self.up, "u direction")] {
            if !v.is_finite() || (v.length() - 1.0).abs() > 1e-3 {
                return bad(if what == "normal" {
                    "normal not a unit vector"
                } else {
                    "u direction not a unit vector"
                });
            }
        }
        if self.normal.dot(self.up).abs() > 1e-2 {
            return bad("u direction not perpendicular to normal");
        }
        if self.level > MAX_LEVEL {
            return bad("level above 255");
        }
        if !(self.weight > 0.0 && self.weight <= 1.0) {
            return bad("weight not in (0,1]");
        }
        if !self
            .radii
            .iter()
            .all(|&r| r.is_finite() && r > 0.0 && r < FHUGE)
        {
            return bad("radius not in (0,FHUGE)");
        }
        if self.radii[0] > self.radii[1] + FTINY {
            return bad("radii out of order");
        }
        if !self
            .value
            .to_array()
            .iter()
            .all(|&c| c.is_finite() && (0.0..FHUGE).contains(&c))
        {
            return bad("value negative or not finite");
        }
        let grads = self.pos_gradient.iter().chain(&self.dir_gradient);
        if !grads.into_iter().all(|&g| finite_in(g, -FHUGE, FHUGE)) {
            return bad("gradient not finite");
        }
        Ok(())
    }

    /// The v direction, `normal × up`.
    #[inline]
    pub fn v_dir(&self) -> DVec3 {
        self.normal.cross(self.up)
    }
}

#[cfg(test)]
pub(crate) fn sample_record() -> AmbientRecord {
    AmbientRecord {
        pos: DVec3::new(1.0, 2.0, 3.0),
        normal: DVec3::Z,
        up: DVec3::X,
        level: 0,
        weight: 1.0,
        radii: [0.5, 0.8],
        value: Color::new(0.1, 0.2, 0.3),
        pos_gradient: [0.1, -0.2],
        dir_gradient: [0.3, 0.05],
        corral: 0,
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn every_field_checked() {
        let ok = sample_record();
        assert!(ok.validate().is_ok());
        let cases: Vec<(AmbientRecord, &str)> = vec![
            (
                AmbientRecord {
                    pos: DVec3::new(f64::NAN, 0.0, 0.0),
                    ..ok
                },
                "position not finite",
            ),
            (
                AmbientRecord {
                    normal: DVec3::new(0.0, 0.0, 2.0),
                    ..ok
                },
                "normal not a unit vector",
            ),
            (
                AmbientRecord {
                    up: DVec3::ZERO,
                    ..ok
                },
                "u direction not a unit vector",
            ),
            (
                AmbientRecord { up: DVec3::Z, ..ok },
                "u direction not perpendicular to normal",
            ),
            (AmbientRecord { level: 300, ..ok }, "level above 255"),
            (AmbientRecord { weight: 0.0, ..ok }, "weight not in (0,1]"),
            (AmbientRecord { weight: 1.5, ..ok }, "weight not in (0,1]"),
            (
                AmbientRecord {
                    radii: [0.0, 1.0],
                    ..ok
                },
                "radius not in (0,FHUGE)",
            ),
            (
                AmbientRecord {
                    radii: [2.0, 1.0],
                    ..ok
                },
                "radii out of order",
            ),
            (
                AmbientRecord {
                    value: Color::new(-1.0, 0.0, 0.0),
                    ..ok
                },
                "value negative or not finite",
            ),
            (
                AmbientRecord {
                    value: Color::new(0.0, f64::INFINITY, 0.0),
                    ..ok
                },
                "value negative or not finite",
            ),
            (
                AmbientRecord {
                    dir_gradient: [f64::NAN, 0.0],
                    ..ok
                },
                "gradient not finite",
            ),
        ];
        for (rec, msg) in cases {
            assert_eq!(
                rec.validate().unwrap_err().to_string(),
                format!("bad ambient record: {msg}")
            );
        }
    }

    #[test]
    fn serde_round_trip() {
        let r = sample_record();
        let bytes = rmp_serde::to_vec(&r).unwrap();
        let back: AmbientRecord = rmp_serde::from_slice(&bytes).unwrap();
        assert_eq!(back, r);
    }
}
