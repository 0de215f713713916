//! Cutting a polygon source into triangles at load time, so it can be
//! sampled by area (radfarm's own; Radiance's srcsupp.c samples a polygon
//! that is not a parallelogram from a square of its area and drops the
//! samples that miss it, which loses coverage near its corners).
//!
//! Ear clipping in the plane's projection that drops the normal's largest
//! axis. It handles what the scene language allows: convex and concave
//! polygons, and holes joined to the outline by seams (an edge walked out
//! and back): a candidate ear is cut only if no other vertex lies inside it
//! or on its sides, a seam's second copy of one of its corners apart.

use glam::DVec3;

/// The two coordinate axes kept when projecting onto a plane of normal `n`.
pub(super) fn plane_axes(n: DVec3) -> (usize, usize) {
    let a = n.abs();
    if a.x >= a.y && a.x >= a.z {
        (1, 2)
    } else if a.y >= a.z {
        (2, 0)
    } else {
        (0, 1)
    }
}

/// True if the four vertices form a parallelogram (within rounding), which
/// is sampled directly along its two sides.
pub(super) fn is_parallelogram(v: &[DVec3]) -> bool {
    if v.len() != 4 {
        return false;
    }
    let size = (v[1] - v[0]).length() + (v[3] - v[0]).length();
    (v[2] - (v[1] + v[3] - v[0])).length() <= 1e-9 * size
}

fn cross(o: [f64; 2], a: [f64; 2], b: [f64; 2]) -> f64 {
    (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
}

/// Triangles covering polygon `verts` (normal `n`) exactly once; their
/// areas sum to the polygon's. Zero-area pieces are left out.
pub(super) fn triangulate(verts: &[DVec3], n: DVec3) -> Vec<[DVec3; 3]> {
    let (x, y) = plane_axes(n);
    let p: Vec<[f64; 2]> = verts.iter().map(|v| [v[x], v[y]]).collect();
    let (lo, hi) = p.iter().fold(
        ([f64::INFINITY; 2], [f64::NEG_INFINITY; 2]),
        |(lo, hi), q| {
            (
                [lo[0].min(q[0]), lo[1].min(q[1])],
                [hi[0].max(q[0]), hi[1].max(q[1])],
            )
        },
    );
    let eps = 1e-12 * ((hi[0] - lo[0]).powi(2) + (hi[1] - lo[1]).powi(2));
    // Drop repeated consecutive vertices.
    let mut idx: Vec<usize> = Vec::with_capacity(p.len());
    for i in 0..p.len() {
        if idx.last().is_none_or(|&j| p[j] != p[i]) {
            idx.push(i);
        }
    }
    while idx.len() > 1 && p[idx[0]] == p[idx[idx.len() - 1]] {
        idx.pop();
    }
    let twice_area: f64 = (0..idx.len())
        .map(|k| {
            let (a, b) = (p[idx[k]], p[idx[(k + 1) % idx.len()]]);
            a[0] * b[1] - a[1] * b[0]
        })
        .sum();
    let sgn = twice_area.signum();
    let mut out = Vec::with_capacity(idx.len().saturating_sub(2));
    let emit = |a: usize, b: usize, c: usize, out: &mut Vec<[DVec3; 3]>| {
        if sgn * cross(p[a], p[b], p[c]) > eps {
            out.push([verts[a], verts[b], verts[c]]);
        }
    };
    while idx.len() > 3 {
        let m = idx.len();
        let corner = |k: usize| (idx[(k + m - 1) % m], idx[k], idx[(k + 1) % m]);
        let mut best = (0, f64::NEG_INFINITY);
        let mut ear = None;
        for k in 0..m {
            let (a, b, c) = corner(k);
            let turn = sgn * cross(p[a], p[b], p[c]);
            if turn.abs() <= eps {
                // Collinear or a zero-width spike: encloses nothing.
                ear = Some(k);
                break;
            }
            if turn < 0.0 {
                continue;
            }
            if turn > best.1 {
                best = (k, turn);
            }
            // Another vertex inside or on the candidate blocks it (one on
            // its new side may start an edge across it); copies of its own
            // corners, as at a seam, do not.
            let corner_at = |q: [f64; 2]| {
                [a, b, c]
                    .iter()
                    .any(|&i| (p[i][0] - q[0]).powi(2) + (p[i][1] - q[1]).powi(2) <= eps)
            };
            let blocks = |q: [f64; 2]| {
                sgn * cross(p[a], p[b], q) >= -eps
                    && sgn * cross(p[b], p[c], q) >= -eps
                    && sgn * cross(p[c], p[a], q) >= -eps
                    && !corner_at(q)
            };
            if !idx.iter().any(|&j| blocks(p[j])) {
                ear = Some(k);
                break;
            }
        }
        // No ear is found only through rounding: cut the sharpest corner.
        let k = ear.unwrap_or(best.0);
        let (a, b, c) = corner(k);
        emit(a, b, c, &mut out);
        idx.remove(k);
    }
    if idx.len() == 3 {
        emit(idx[0], idx[1], idx[2], &mut out);
    }
    out
}

/// The area of a triangle.
pub(super) fn tri_area(t: &[DVec3; 3]) -> f64 {
    0.5 * (t[1] - t[0]).cross(t[2] - t[0]).length()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn flat(v: &[(f64, f64)]) -> Vec<DVec3> {
        v.iter().map(|&(x, y)| DVec3::new(x, y, 1.0)).collect()
    }

    fn total(t: &[[DVec3; 3]]) -> f64 {
        t.iter().map(tri_area).sum()
    }

    #[test]
    fn areas_add_up() {
        let tri = flat(&[(0.0, 0.0), (1.0, 0.0), (0.0, 1.0)]);
        assert_eq!(triangulate(&tri, DVec3::Z).len(), 1);
        let l = flat(&[
            (0.0, 0.0),
            (2.0, 0.0),
            (2.0, 1.0),
            (1.0, 1.0),
            (1.0, 2.0),
            (0.0, 2.0),
        ]);
        let t = triangulate(&l, DVec3::Z);
        assert_eq!(t.len(), 4);
        assert!((total(&t) - 3.0).abs() < 1e-12, "{} {t:?}", total(&t));
        // Clockwise the same.
        let rev: Vec<DVec3> = l.iter().rev().copied().collect();
        assert!((total(&triangulate(&rev, -DVec3::Z)) - 3.0).abs() < 1e-12);
        // No triangle covers the notch.
        for t in &t {
            let c = (t[0] + t[1] + t[2]) / 3.0;
            assert!(!(c.x > 1.0 && c.y > 1.0), "{t:?}");
        }
    }

    #[test]
    fn seam_hole_is_left_out() {
        // A 4 x 4 square with a 2 x 2 hole, joined by a seam from (0, 0)
        // to (1, 1): area 12, and no piece inside the hole.
        let v = flat(&[
            (0.0, 0.0),
            (4.0, 0.0),
            (4.0, 4.0),
            (0.0, 4.0),
            (0.0, 0.0),
            (1.0, 1.0),
            (1.0, 3.0),
            (3.0, 3.0),
            (3.0, 1.0),
            (1.0, 1.0),
        ]);
        let t = triangulate(&v, DVec3::Z);
        assert!((total(&t) - 12.0).abs() < 1e-12, "{}", total(&t));
        for t in &t {
            let c = (t[0] + t[1] + t[2]) / 3.0;
            assert!(!(1.0..=3.0).contains(&c.x) || !(1.0..=3.0).contains(&c.y));
        }
    }

    /// How many of `tris` contain `q` (all in the plane z = 1).
    fn cover(tris: &[[DVec3; 3]], q: DVec3) -> usize {
        let side = |a: DVec3, b: DVec3| (b - a).cross(q - a).z;
        tris.iter()
            .filter(|t| {
                let s = [side(t[0], t[1]), side(t[1], t[2]), side(t[2], t[0])];
                s.iter().all(|&x| x > 0.0) || s.iter().all(|&x| x < 0.0)
            })
            .count()
    }

    #[test]
    fn pieces_tile_the_polygon_from_any_start() {
        // Every rotation and both orientations of the L, a comb and the
        // seamed frame: each point of a grid is in exactly one triangle if
        // it is in the polygon, else in none.
        let l = [(0., 0.), (2., 0.), (2., 1.), (1., 1.), (1., 2.), (0., 2.)];
        let comb = [
            (0., 0.),
            (3., 0.),
            (3., 2.),
            (2.5, 2.),
            (2.5, 1.),
            (2., 1.),
            (2., 2.),
            (1., 2.),
            (1., 1.),
            (0.5, 1.),
            (0.5, 2.),
            (0., 2.),
        ];
        let frame = [
            (0., 0.),
            (4., 0.),
            (4., 4.),
            (0., 4.),
            (0., 0.),
            (1., 1.),
            (1., 3.),
            (3., 3.),
            (3., 1.),
            (1., 1.),
        ];
        for shape in [&l[..], &comb[..], &frame[..]] {
            for start in 0..shape.len() {
                for rev in [false, true] {
                    let mut v = flat(shape);
                    v.rotate_left(start);
                    if rev {
                        v.reverse();
                    }
                    let n = if rev { -DVec3::Z } else { DVec3::Z };
                    let t = triangulate(&v, n);
                    for i in 0..90 {
                        for j in 0..90 {
                            let q = DVec3::new(
                                0.0123 + 0.0447 * i as f64,
                                0.0071 + 0.0449 * j as f64,
                                1.0,
                            );
                            let want = usize::from(super::super::shape::inside_polygon(&v, n, q));
                            assert_eq!(cover(&t, q), want, "start {start} rev {rev} at {q}: {t:?}");
                        }
                    }
                }
            }
        }
    }

    #[test]
    fn parallelograms() {
        assert!(is_parallelogram(&flat(&[
            (0.0, 0.0),
            (2.0, 0.0),
            (3.0, 1.0),
            (1.0, 1.0)
        ])));
        assert!(!is_parallelogram(&flat(&[
            (0.0, 0.0),
            (2.0, 0.0),
            (1.5, 1.0),
            (0.5, 1.0)
        ])));
    }
}
