//! Record radii and gradients from the sampled hemisphere (ambcomp.c's
//! `ambHessian`, `comp_fftri`, `comp_hessian`, `comp_gradient`,
//! `eigenvectors`, `ambdirgrad`, `ambcorral`), after Schwarzhaupt, Jensen
//! and Jarosz, "Practical Hessian-Based Error Control for Irradiance
//! Caching" (2012): the sample hit points form a mesh of triangles over
//! the hemisphere; each triangle's form factor changes with the point's
//! position, and the sum over triangles of those changes times the
//! farthest vertex's brightness gives the irradiance's Hessian and
//! gradient in the tangent plane.

use super::hemi::Hemi;
use glam::DVec3;
use std::f64::consts::PI;

type Mat3 = [[f64; 3]; 3];

/// Vectors and coefficients of one mesh edge (`FFTRI`).
struct Edge {
    r_i: DVec3,
    r_i1: DVec3,
    e_i: DVec3,
    rcp: DVec3,
    ri2_ej2: DVec3,
    i1: f64,
    i2: f64,
}

fn edge(h: &Hemi, n0: usize, n1: usize) -> Edge {
    let r_i = h.sa[n0].p - h.pos;
    let r_i1 = h.sa[n1].p - h.pos;
    let e_i = h.sa[n1].p - h.sa[n0].p;
    let rcp = r_i.cross(r_i1);
    let rdot_cp = 1.0 / rcp.length_squared();
    let dot_e = e_i.length_squared();
    let dot_er = e_i.dot(r_i);
    let rdot_r = 1.0 / r_i.length_squared();
    let rdot_r1 = 1.0 / r_i1.length_squared();
    let cosang = (r_i.dot(r_i1) * (rdot_r * rdot_r1).sqrt()).clamp(-1.0, 1.0);
    let i1 = cosang.acos() * rdot_cp.sqrt();
    let i2 = (e_i.dot(r_i1) * rdot_r1 - dot_er * rdot_r + dot_e * i1) * 0.5 * rdot_cp;
    let j2 = (0.5 * (rdot_r - rdot_r1) - dot_er * i2) / dot_e;
    Edge {
        r_i,
        r_i1,
        e_i,
        rcp,
        ri2_ej2: r_i * i2 + e_i * j2,
        i1,
        i2,
    }
}

/// The symmetric matrix `a bᵀ + b aᵀ` (`compose_matrix`).
fn compose(a: DVec3, b: DVec3) -> Mat3 {
    let mut m = [[0.0; 3]; 3];
    for (i, row) in m.iter_mut().enumerate() {
        for (j, v) in row.iter_mut().enumerate() {
            *v = a[i] * b[j] + a[j] * b[i];
        }
    }
    m
}

/// One edge's part of the Hessian (`comp_hessian`).
fn edge_hessian(f: &Edge, nrm: DVec3) -> Mat3 {
    let d1 = 1.0 / f.r_i.length_squared();
    let d2 = 1.0 / f.r_i1.length_squared();
    let d3 = 1.0 / f.e_i.length_squared();
    let d4 = f.e_i.dot(f.r_i);
    let i3 = (f.e_i.dot(f.r_i1) * d2 * d2 - d4 * d1 * d1 + 3.0 / d3 * f.i2)
        / (4.0 * f.rcp.length_squared());
    let j3 = 0.25 * d3 * (d1 * d1 - d2 * d2) - d4 * d3 * i3;
    let k3 = d3 * (f.i2 - i3 / d1 - 2.0 * d4 * j3);
    let m1 = compose(nrm.cross(f.e_i), f.ri2_ej2);
    let m2 = compose(f.r_i, f.r_i);
    let m3 = compose(f.e_i, f.e_i);
    let m4 = compose(f.r_i, f.e_i);
    let dn = nrm.dot(f.rcp);
    let diag = -dn * f.i2;
    let dn2 = 2.0 * dn;
    let mut h = [[0.0; 3]; 3];
    for i in 0..3 {
        for j in 0..3 {
            let mut v = m1[i][j] + dn2 * (i3 * m2[i][j] + k3 * m3[i][j] + 2.0 * j3 * m4[i][j]);
            if i == j {
                v += diag;
            }
            h[i][j] = v * (-1.0 / PI);
        }
    }
    h
}

/// One edge's part of the position gradient (`comp_gradient`).
fn edge_gradient(f: &Edge, nrm: DVec3) -> DVec3 {
    let f1 = 2.0 * nrm.dot(f.rcp);
    (nrm.cross(f.e_i) * f.i1 + f.ri2_ej2 * f1) * (0.5 / PI)
}

fn neg(m: &Mat3) -> Mat3 {
    m.map(|r| r.map(|v| -v))
}

fn add3(acc: &mut Mat3, a: &Mat3, b: &Mat3, c: &Mat3, w: f64) {
    for i in 0..3 {
        for j in 0..3 {
            acc[i][j] += w * (a[i][j] + b[i][j] + c[i][j]);
        }
    }
}

/// The brightness of the farthest of three samples (`back_ambval`).
fn back_value(h: &Hemi, n1: usize, n2: usize, n3: usize) -> f64 {
    let s = &h.sa;
    let far = if s[n1].d <= s[n2].d {
        if s[n1].d <= s[n3].d {
            n1
        } else {
            n3
        }
    } else if s[n2].d <= s[n3].d {
        n2
    } else {
        n3
    };
    s[far].y
}

/// The Hessian and position gradient of the sampled irradiance, summed
/// over the mesh's triangles two per cell, each interior edge computed
/// once and used with opposite signs by its two triangles (`ambHessian`).
pub(crate) fn hessian_and_gradient(h: &Hemi) -> (Mat3, DVec3) {
    let ns = h.ns;
    let nrm = h.normal;
    let at = |i: usize, j: usize| i * ns + j;
    let mut hess = [[0.0; 3]; 3];
    let mut grad = DVec3::ZERO;
    let mut row_h: Vec<Mat3> = Vec::with_capacity(ns - 1);
    let mut row_g: Vec<DVec3> = Vec::with_capacity(ns - 1);
    for j in 0..ns - 1 {
        let f = edge(h, at(0, j), at(0, j + 1));
        row_h.push(edge_hessian(&f, nrm));
        row_g.push(edge_gradient(&f, nrm));
    }
    for i in 0..ns - 1 {
        let f = edge(h, at(i, 0), at(i + 1, 0));
        let mut col_h = edge_hessian(&f, nrm);
        let mut col_g = edge_gradient(&f, nrm);
        for j in 0..ns - 1 {
            let backg = back_value(h, at(i, j), at(i, j + 1), at(i + 1, j));
            let f = edge(h, at(i, j + 1), at(i + 1, j));
            let mut dia_h = edge_hessian(&f, nrm);
            let mut dia_g = edge_gradient(&f, nrm);
            col_h = neg(&col_h);
            col_g = -col_g;
            add3(&mut hess, &row_h[j], &dia_h, &col_h, backg);
            grad += (row_g[j] + dia_g + col_g) * backg;
            let f = edge(h, at(i + 1, j + 1), at(i + 1, j));
            row_h[j] = edge_hessian(&f, nrm);
            row_g[j] = edge_gradient(&f, nrm);
            let backg = back_value(h, at(i + 1, j + 1), at(i + 1, j), at(i, j + 1));
            let f = edge(h, at(i, j + 1), at(i + 1, j + 1));
            col_h = edge_hessian(&f, nrm);
            col_g = edge_gradient(&f, nrm);
            dia_h = neg(&dia_h);
            dia_g = -dia_g;
            add3(&mut hess, &row_h[j], &dia_h, &col_h, backg);
            grad += (row_g[j] + dia_g + col_g) * backg;
            if i < ns - 2 {
                row_h[j] = neg(&row_h[j]);
                row_g[j] = -row_g[j];
            }
        }
    }
    (hess, grad)
}

/// Radii from the Hessian projected to the tangent plane, and its
/// eigenvector axes (`eigenvectors`): `radius = (4 / |λ|)^(1/4)`, smaller
/// radius first. `None` (use the largest radius) when an eigenvalue is
/// zero.
pub(crate) fn eigen_radii(uv: &mut [DVec3; 2], hess: &Mat3) -> Option<[f64; 2]> {
    let mul = |v: DVec3| {
        DVec3::new(
            hess[0].iter().zip(v.to_array()).map(|(a, b)| a * b).sum(),
            hess[1].iter().zip(v.to_array()).map(|(a, b)| a * b).sum(),
            hess[2].iter().zip(v.to_array()).map(|(a, b)| a * b).sum(),
        )
    };
    let (a, b) = (mul(uv[0]), mul(uv[1]));
    let h2 = [[uv[0].dot(a), uv[0].dot(b)], [uv[1].dot(a), uv[1].dot(b)]];
    let tr = h2[0][0] + h2[1][1];
    let det = h2[0][0] * h2[1][1] - h2[0][1] * h2[1][0];
    let disc = 0.25 * tr * tr - det;
    const TINY2: f64 = super::FTINY * super::FTINY;
    if disc < -TINY2 {
        return None;
    }
    let s = if disc <= TINY2 { 0.0 } else { disc.sqrt() };
    let (e0, e1) = ((0.5 * tr - s).abs(), (0.5 * tr + s).abs());
    if e0 <= TINY2 || e1 <= TINY2 {
        return None;
    }
    let (big, small) = if e0 > e1 { (e0, e1) } else { (e1, e0) };
    let ra = [(4.0 / big).sqrt().sqrt(), (4.0 / small).sqrt().sqrt()];
    if h2[0][1].abs() <= super::FTINY {
        return Some(ra);
    }
    let slope = (small - h2[0][0]) / h2[0][1];
    let xmag = (1.0 / (1.0 + slope * slope)).sqrt();
    let (u0, u1) = (uv[0], uv[1]);
    uv[1] = u0 * xmag + u1 * (slope * xmag);
    uv[0] = u0 * (slope * xmag) - u1 * xmag;
    Some(ra)
}

/// The rotation (direction) gradient (`ambdirgrad`): each sample's
/// brightness over its cosine, times the sine toward u or v.
pub(crate) fn dir_gradient(h: &Hemi, uv: &[DVec3; 2]) -> [f64; 2] {
    let mut g = [0.0; 2];
    for s in &h.sa {
        let vd = s.p - h.pos;
        let gfact = s.y / h.normal.dot(vd);
        g[0] -= uv[1].dot(vd) * gfact;
        g[1] += uv[0].dot(vd) * gfact;
    }
    let n = (h.ns * h.ns) as f64;
    [g[0] / n, g[1] / n]
}

/// Sectors of the tangent plane where a sample hit an occluder inside the
/// record's ellipse (`ambcorral`): 32 flag bits, or 0 when the hemisphere
/// is coarse or the ceiling low.
pub(crate) fn corral(
    h: &Hemi,
    uv: &[DVec3; 2],
    r0: f64,
    r1: f64,
    min_radius: f64,
    acc: f64,
) -> u32 {
    let ns = h.ns;
    if ns < 8 {
        return 0;
    }
    let max_d = 1.0 / (min_radius * acc + 0.001);
    let ang_res = 0.5 * PI / ns as f64;
    let ang_step = ang_res / (((16.0 / PI * ang_res) as i64) as f64 + 1.01);
    let mut avg_d = 0.0;
    for i in ns / 4..ns * 3 / 4 {
        for j in ns / 4..ns * 3 / 4 {
            avg_d += h.sa[i * ns + j].d;
        }
    }
    avg_d *= 4.0 / (ns * ns) as f64;
    if avg_d * r0 >= 1.0 || avg_d >= max_d {
        return 0;
    }
    let mut flags = 0u32;
    for i in 0..ns {
        let step = if i == 0 || i == ns - 1 { 1 } else { ns - 1 };
        for j in (0..ns).step_by(step) {
            let ap = &h.sa[i * ns + j];
            if ap.d <= super::FTINY || ap.d >= max_d {
                continue;
            }
            let vec = ap.p - h.pos;
            let (u, v) = (vec.dot(uv[0]), vec.dot(uv[1]));
            if (r0 * r0 * u * u + r1 * r1 * v * v) * ap.d * ap.d <= u * u + v * v {
                continue;
            }
            let ang = v.atan2(u);
            let mut a1 = ang - ang_res;
            while a1 <= ang + ang_res {
                let a = if a1 < 0.0 { a1 + 2.0 * PI } else { a1 };
                flags |= 1u32 << ((16.0 / PI * a) as u32).min(31);
                a1 += ang_step;
            }
        }
    }
    flags
}
