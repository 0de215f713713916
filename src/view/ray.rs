//! Checking a view and tracing its primary rays (Radiance's `setview`,
//! `viewray` and `normaspect` in src/common/image.c).

use std::f64::consts::PI;

use glam::DVec3;

use super::{View, ViewError, ViewFrame, ViewType, FTINY};
use crate::raytrace::Ray;

/// Normalises `v` in place; returns its former length (0 leaves it alone).
fn normalize(v: &mut DVec3) -> f64 {
    let len = v.length();
    if len > 0.0 {
        *v /= len;
    }
    len
}

impl View {
    /// Checks the view and computes its image vectors, as Radiance's
    /// `setview`: normalises `vd` (its length becomes `vdist`) and `vu`, and
    /// rejects impossible clipping planes, sizes and up vectors with
    /// Radiance's messages. Idempotent; call again after changing a field.
    pub fn setup(&mut self) -> Result<(), ViewError> {
        let bad_clip = self.vo < -FTINY || self.va < -FTINY;
        if bad_clip || (self.va > FTINY && self.va <= self.vo) {
            return Err(ViewError::ClippingPlanes);
        }
        if self.vdist.is_nan() || self.vdist <= FTINY {
            return Err(ViewError::ViewDistance);
        }
        let dlen = normalize(&mut self.vd);
        if dlen == 0.0 || !dlen.is_finite() {
            return Err(ViewError::ZeroDirection);
        }
        self.vdist *= dlen;
        let ulen = normalize(&mut self.vu);
        if ulen == 0.0 || !ulen.is_finite() {
            return Err(ViewError::ZeroUp);
        }
        let mut hvec = self.vd.cross(self.vu);
        if normalize(&mut hvec) == 0.0 {
            return Err(ViewError::UpParallel);
        }
        let vvec = hvec.cross(self.vd);
        let (h, v) = (self.vh, self.vv);
        if h.is_nan() || h <= FTINY {
            return Err(ViewError::HorizontalSize);
        }
        if v.is_nan() || v <= FTINY {
            return Err(ViewError::VerticalSize);
        }
        let half = |a: f64| a * (PI / 180.0 / 2.0);
        let (hn, vn, hmax, vmax) = match self.vt {
            ViewType::Parallel => (h, v, f64::INFINITY, f64::INFINITY),
            ViewType::Perspective => (2.0 * half(h).tan(), 2.0 * half(v).tan(), 180.0, 180.0),
            ViewType::Cylindrical => (h * (PI / 180.0), 2.0 * half(v).tan(), 360.0, 180.0),
            ViewType::Angular => (h * (PI / 180.0), v * (PI / 180.0), 360.0, 360.0),
            ViewType::Hemispherical => (2.0 * half(h).sin(), 2.0 * half(v).sin(), 180.0, 180.0),
            ViewType::Planisphere => {
                let stereo = |a: f64| 2.0 * half(a).sin() / (1.0 + half(a).cos());
                (stereo(h), stereo(v), 360.0, 360.0)
            }
        };
        // Perspective, cylinder and planisphere exclude their limit angle;
        // the fisheyes and the cylinder's horizontal sweep include it.
        let open = |t: ViewType| matches!(t, ViewType::Perspective | ViewType::Planisphere);
        let too_big = |a: f64, max: f64, exclusive: bool| {
            if exclusive {
                a >= max - FTINY
            } else {
                a > max + FTINY
            }
        };
        if too_big(h, hmax, open(self.vt)) {
            return Err(ViewError::HorizontalSize);
        }
        let v_open = open(self.vt) || self.vt == ViewType::Cylindrical;
        if too_big(v, vmax, v_open) {
            return Err(ViewError::VerticalSize);
        }
        let (hs, vs) = match self.vt {
            ViewType::Angular | ViewType::Planisphere => (1.0, 1.0),
            ViewType::Cylindrical => (1.0, vn),
            _ => (hn, vn),
        };
        self.frame = ViewFrame {
            hvec: hvec * hs,
            vvec: vvec * vs,
            hn2: hn * hn,
            vn2: vn * vn,
        };
        Ok(())
    }

    /// The view's aspect ratio, height over width (Radiance's `viewaspect`).
    pub fn aspect(&self) -> f64 {
        (self.frame.vn2 / self.frame.hn2).sqrt()
    }

    /// The primary ray through image point `(x, y)`, both in [0, 1] across
    /// the view, `y = 0` at the bottom (Radiance's `viewray`). `None` outside
    /// a fisheye's circle. The origin lies on the fore clipping plane.
    pub fn ray(&self, x: f64, y: f64) -> Option<Ray> {
        self.ray_clip(x, y).map(|(ray, _)| ray)
    }

    /// As [`View::ray`], also giving the distance along the ray to the aft
    /// clipping plane (`f64::INFINITY` without `-va`).
    pub fn ray_clip(&self, x: f64, y: f64) -> Option<(Ray, f64)> {
        debug_assert!(self.frame.hn2 > 0.0, "View::setup was not called");
        let x = x + self.vs - 0.5;
        let y = y + self.vl - 0.5;
        let ViewFrame {
            hvec: hv,
            vvec: vv,
            hn2,
            vn2,
        } = self.frame;
        let vd = self.vd;
        let aft = if self.va > FTINY {
            self.va - self.vo
        } else {
            f64::INFINITY
        };
        let along = |z: f64, x: f64, y: f64| z * vd + x * hv + y * vv;
        let (org, dir, tmax) = match self.vt {
            ViewType::Parallel => (self.vp + self.vo * vd + x * hv + y * vv, vd, aft),
            ViewType::Perspective | ViewType::Cylindrical => {
                let mut dir = if self.vt == ViewType::Perspective {
                    along(1.0, x, y)
                } else {
                    let a = x * self.vh * (PI / 180.0);
                    along(a.cos(), a.sin(), y)
                };
                let org = self.vp + self.vo * dir;
                let len = normalize(&mut dir);
                (org, dir, aft * len)
            }
            ViewType::Hemispherical => {
                let z = 1.0 - x * x * hn2 - y * y * vn2;
                if z < 0.0 {
                    return None;
                }
                let dir = along(z.sqrt(), x, y);
                (self.vp + self.vo * dir, dir, aft)
            }
            ViewType::Angular => {
                let (x, y) = (x * self.vh / 180.0, y * self.vv / 180.0);
                let r = (x * x + y * y).sqrt();
                if r > 1.0 {
                    return None;
                }
                let z = (PI * r).cos();
                let s = if r <= FTINY {
                    PI
                } else {
                    (1.0 - z * z).sqrt() / r
                };
                let dir = along(z, x * s, y * s);
                (self.vp + self.vo * dir, dir, aft)
            }
            ViewType::Planisphere => {
                let (x, y) = (x * hn2.sqrt(), y * vn2.sqrt());
                let d = x * x + y * y;
                let z = (1.0 - d) / (1.0 + d);
                let dir = along(z, x * (1.0 + z), y * (1.0 + z));
                (self.vp + self.vo * dir, dir, aft)
            }
        };
        Some((Ray::new(org, dir), tmax))
    }

    /// The image point of world point `p` (Radiance's `viewloc`): `x` and
    /// `y` in [0, 1] across the view (`y = 0` at the bottom) and `z` the
    /// distance from the fore clipping plane, negative when `p` is behind
    /// the view. `None` where the projection is undefined (on a
    /// perspective view's infinite edge, a cylinder's pole, opposite a
    /// planisphere's axis).
    pub fn locate(&self, p: DVec3) -> Option<DVec3> {
        let ViewFrame {
            hvec,
            vvec,
            hn2,
            vn2,
        } = self.frame;
        let (vd, vo) = (self.vd, self.vo);
        let mut disp = p - self.vp;
        let plane = |disp: DVec3| {
            (
                disp.dot(hvec) / hn2 + 0.5 - self.vs,
                disp.dot(vvec) / vn2 + 0.5 - self.vl,
            )
        };
        let (x, y, z) = match self.vt {
            ViewType::Parallel => {
                let (x, y) = plane(disp);
                (x, y, disp.dot(vd) - vo)
            }
            ViewType::Perspective => {
                let mut d = disp.dot(vd);
                let mut z = disp.length();
                if d < -FTINY {
                    z = -z;
                    d = -d;
                } else if d <= FTINY {
                    return None;
                }
                let (x, y) = plane(disp / d);
                let inv = if z < 0.0 { -1.0 / d } else { 1.0 / d };
                (x, y, z * (1.0 - vo * inv))
            }
            ViewType::Hemispherical => {
                let d = normalize(&mut disp);
                let (x, y) = plane(disp);
                let z = if disp.dot(vd) < 0.0 { -d } else { d };
                (x, y, z - vo)
            }
            ViewType::Cylindrical => {
                let (dh, dd) = (disp.dot(hvec), disp.dot(vd));
                let x = dh.atan2(dd).to_degrees() / self.vh + 0.5 - self.vs;
                let r2 = dh * dh + dd * dd;
                if r2 <= FTINY * FTINY {
                    return None;
                }
                let inv = 1.0 / r2.sqrt();
                let y = disp.dot(vvec) * inv / vn2 + 0.5 - self.vl;
                (x, y, disp.length() * (1.0 - vo * inv))
            }
            ViewType::Angular | ViewType::Planisphere => {
                let (mut x, mut y) = (0.5 - self.vs, 0.5 - self.vl);
                let z = normalize(&mut disp) - vo;
                let d = disp.dot(vd);
                if d <= -(1.0 - FTINY) {
                    if self.vt == ViewType::Planisphere {
                        return None;
                    }
                    x += 180.0 / self.vh;
                } else if d < 1.0 - FTINY {
                    if self.vt == ViewType::Angular {
                        let s = d.acos().to_degrees() / (1.0 - d * d).sqrt();
                        x += disp.dot(hvec) * s / self.vh;
                        y += disp.dot(vvec) * s / self.vv;
                    } else {
                        x += disp.dot(hvec) / ((1.0 + d) * hn2.sqrt());
                        y += disp.dot(vvec) / ((1.0 + d) * vn2.sqrt());
                    }
                }
                (x, y, z)
            }
        };
        Some(DVec3::new(x, y, z))
    }

    /// rpict's resolution for `-x xres -y yres -pa pa` (Radiance's
    /// `normaspect` with this view's aspect): with `pa > 0` one of the two
    /// is reduced so that pixels have aspect `pa` (height over width); with
    /// `pa` 0 the resolution is kept.
    pub fn fit_resolution(&self, xres: u32, yres: u32, pa: f64) -> (u32, u32) {
        let va = self.aspect();
        let (x, y) = (f64::from(xres), f64::from(yres));
        if pa <= FTINY {
            (xres, yres)
        } else if va * x > pa * y {
            ((y / va * pa + 0.5) as u32, yres)
        } else {
            (xres, (x * va / pa + 0.5) as u32)
        }
    }
}
