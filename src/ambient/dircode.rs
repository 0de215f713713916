//! Radiance's 4-byte direction codes for unit vectors (dircode.c's
//! `encodedir`, `decodedir`): the two smaller components of the vector in
//! 13 bits each, which axis is the largest, and the three signs. Ambient
//! files store record normals and u-directions this way.

use glam::DVec3;

/// `((1 << 13) - 0.5) * sqrt(2)`: the scale of the two stored components.
const DCSCALE: f64 = 11584.5;
const FXNEG: i32 = 0o1;
const F1X: i32 = 0o10;
const F2Z: i32 = 0o20;
const F1SFT: i32 = 5;
const F2SFT: i32 = 18;
const FMASK: i32 = 0x1fff;

/// The code of a unit vector; 0 for a zero vector.
pub fn encode_dir(v: DVec3) -> i32 {
    let mut code = 0i32;
    let mut cd = [0i32; 3];
    for i in 0..3 {
        if v[i] < 0.0 {
            cd[i] = (v[i] * -DCSCALE + 0.5) as i32;
            code |= FXNEG << i;
        } else {
            cd[i] = (v[i] * DCSCALE + 0.5) as i32;
        }
    }
    if cd == [0, 0, 0] {
        return 0;
    }
    let largest_of_xy = if cd[0] <= cd[1] {
        code |= F1X | cd[0] << F1SFT;
        cd[1]
    } else {
        code |= cd[1] << F1SFT;
        cd[0]
    };
    if cd[2] <= largest_of_xy {
        code |= F2Z | cd[2] << F2SFT;
    } else {
        code |= largest_of_xy << F2SFT;
    }
    if code == 0 {
        F1X
    } else {
        code
    }
}

/// The unit vector of a code; the zero vector for code 0.
pub fn decode_dir(code: i32) -> DVec3 {
    const AXES: [[usize; 3]; 4] = [[1, 0, 2], [0, 1, 2], [1, 2, 0], [0, 2, 1]];
    if code == 0 {
        return DVec3::ZERO;
    }
    let ndx = usize::from(code & F2Z != 0) << 1 | usize::from(code & F1X != 0);
    let d1 = f64::from(code >> F1SFT & FMASK) / DCSCALE;
    let d2 = f64::from(code >> F2SFT & FMASK) / DCSCALE;
    let der = (1.0 - d1 * d1 - d2 * d2).max(0.0).sqrt();
    let mut v = DVec3::ZERO;
    v[AXES[ndx][0]] = d1;
    v[AXES[ndx][1]] = d2;
    v[AXES[ndx][2]] = der;
    for i in 0..3 {
        if code & (FXNEG << i) != 0 {
            v[i] = -v[i];
        }
    }
    v
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::random::RandomKey;

    #[test]
    fn round_trip_within_radiance_accuracy() {
        let mut worst: f64 = 0.0;
        for i in 0..20_000 {
            let k = RandomKey::pixel(0, i, 7, 0);
            let z = 2.0 * k.get(0) - 1.0;
            let phi = std::f64::consts::TAU * k.get(1);
            let r = (1.0 - z * z).sqrt();
            let v = DVec3::new(r * phi.cos(), r * phi.sin(), z);
            let w = decode_dir(encode_dir(v));
            worst = worst.max(v.angle_between(w));
        }
        // dircode.c: maximum error 0.0058 degrees.
        assert!(
            worst.to_degrees() < 0.006,
            "worst {} degrees",
            worst.to_degrees()
        );
        for v in [DVec3::X, DVec3::NEG_Y, DVec3::Z, DVec3::NEG_Z] {
            assert_eq!(decode_dir(encode_dir(v)), v);
        }
        assert_eq!(encode_dir(DVec3::ZERO), 0);
    }

    #[test]
    fn codes_as_radiance_writes_them() {
        // +z: the two small components are 0, z the largest, x <= y.
        assert_eq!(encode_dir(DVec3::Z), F1X);
        // -x: negative-x flag, |x| largest of x and y, z below it.
        assert_eq!(
            encode_dir(DVec3::NEG_X),
            FXNEG | F2Z | 0 << F2SFT | 0 << F1SFT
        );
    }
}
