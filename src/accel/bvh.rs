//! The bounding volume hierarchy: a binary tree of f32 boxes built by
//! `obvhs` (PLOC), traversed here with a conservative f32 slab test.
//!
//! Boxes are rounded outward from the f64 object bounds and padded, and the
//! ray-box test widens every slab by a bound on its own rounding error (the
//! f32 origin, direction and arithmetic), so a box the f64 ray enters is
//! never culled. Only the object tests decide hits, in f64.

use glam::{DVec3, Vec3A};
use obvhs::aabb::Aabb;
use obvhs::bvh2::{leaf_collapser::collapse, reinsertion::ReinsertionOptimizer, Bvh2};
use obvhs::ploc::{PlocBuilder, PlocSearchDistance, SortPrecision};

/// Depth of the fixed traversal stack. A tree from `obvhs` deeper than this
/// is replaced by a median-split tree, whose depth is at most 33.
pub(crate) const STACK: usize = 64;

/// Coordinates are clamped to this magnitude in f32 so no box is infinite.
const COORD_LIMIT: f64 = 1e30;

/// Relative error bound of an f32 slab distance `(b - o) * inv`: three
/// roundings (the subtraction, the product, the inverse) and two more for
/// widening, with room to spare: 8 units of f32 rounding.
const REL32: f32 = f32::EPSILON * 4.0;

/// A direction component smaller than this is treated as this (keeps the
/// f32 inverse finite); the position error that causes is in the slack.
const MIN_DIR: f64 = 1e-12;

/// A node: inner nodes (`count == 0`) have children `first` and `first + 1`;
/// leaves hold `items[first..first + count]`.
#[derive(Clone, Copy, Debug)]
struct Node {
    min: Vec3A,
    max: Vec3A,
    first: u32,
    count: u32,
}

/// The tree, the leaf items (indices into the caller's list) and the numbers
/// the ray-box slack is computed from.
#[derive(Clone, Debug, Default)]
pub(crate) struct Bvh {
    nodes: Vec<Node>,
    items: Vec<u32>,
    /// Centre of all boxes.
    center: DVec3,
    /// Half the diagonal of all boxes.
    radius: f64,
}

/// The f32 form of a ray for box tests, with its slack: a bound on the
/// error, in distance along the ray, of rounding its origin to f32 and of
/// bounding its direction components away from 0. The relative error of
/// the f32 slab arithmetic is added per box ([`REL32`]).
pub(crate) struct RayBox {
    org: Vec3A,
    inv: Vec3A,
    slack: Vec3A,
}

/// `x` as an f32 not greater than `x`.
fn f32_down(x: f64) -> f32 {
    let x = x.clamp(-COORD_LIMIT, COORD_LIMIT);
    let f = x as f32;
    if f as f64 > x {
        next_toward_neg(f)
    } else {
        f
    }
}

/// `x` as an f32 not less than `x`.
fn f32_up(x: f64) -> f32 {
    -f32_down(-x)
}

/// The next f32 below a finite `f`.
fn next_toward_neg(f: f32) -> f32 {
    if f == 0.0 {
        -f32::from_bits(1)
    } else if f > 0.0 {
        f32::from_bits(f.to_bits() - 1)
    } else {
        f32::from_bits(f.to_bits() + 1)
    }
}

/// The f32 box containing the f64 box `(lo, hi)`, padded by 1e-12 of its
/// magnitude to cover the rounding of the f64 bounds themselves.
pub(crate) fn outward(lo: DVec3, hi: DVec3) -> Aabb {
    let pad = (lo.abs().max(hi.abs()) * 1e-12).max(DVec3::splat(1e-37));
    let (lo, hi) = (lo - pad, hi + pad);
    Aabb::new(
        Vec3A::new(f32_down(lo.x), f32_down(lo.y), f32_down(lo.z)),
        Vec3A::new(f32_up(hi.x), f32_up(hi.y), f32_up(hi.z)),
    )
}

/// An f32 upper bound of a positive distance (infinite if out of range).
#[inline]
pub(crate) fn t_up(t: f64) -> f32 {
    if t >= f32::MAX as f64 {
        f32::INFINITY
    } else {
        (t as f32) * (1.0 + 1e-6) + f32::MIN_POSITIVE
    }
}

/// The steps of obvhs's `build_bvh2` with its `medium_build` parameters,
/// without the debug-build validation, which panics on trees deeper than it
/// expects (many identical boxes); such trees are replaced, see [`STACK`].
fn ploc(boxes: &[Aabb]) -> Bvh2 {
    let indices = (0..boxes.len() as u32).collect();
    let mut bvh = PlocBuilder::with_capacity(boxes.len()).build(
        PlocSearchDistance::Medium,
        boxes,
        indices,
        SortPrecision::U64,
        3,
    );
    let mut reinsertion = ReinsertionOptimizer::default();
    reinsertion.run(&mut bvh, 0.05, None);
    collapse(&mut bvh, 8, 3.0);
    reinsertion.run(&mut bvh, 0.1, None);
    bvh
}

impl Bvh {
    /// Builds the tree over f64 bounds (one per item, in item order).
    pub(crate) fn build(bounds: &[(DVec3, DVec3)]) -> Bvh {
        let boxes: Vec<Aabb> = bounds.iter().map(|(lo, hi)| outward(*lo, *hi)).collect();
        if boxes.is_empty() {
            return Bvh::default();
        }
        let built = ploc(&boxes);
        let mut bvh = Bvh {
            nodes: built
                .nodes
                .iter()
                .map(|n| Node {
                    min: n.aabb.min,
                    max: n.aabb.max,
                    first: n.first_index,
                    count: n.prim_count,
                })
                .collect(),
            items: built.primitive_indices,
            ..Bvh::default()
        };
        if bvh.depth() > STACK {
            bvh = Bvh::median_split(&boxes);
        }
        bvh.set_extent();
        bvh
    }

    /// A balanced tree: items split at the median centre along the longest
    /// axis of their centres, down to leaves of at most 4.
    pub(crate) fn median_split(boxes: &[Aabb]) -> Bvh {
        let mut bvh = Bvh {
            items: (0..boxes.len() as u32).collect(),
            ..Bvh::default()
        };
        bvh.nodes.push(Node {
            min: Vec3A::ZERO,
            max: Vec3A::ZERO,
            first: 0,
            count: 0,
        });
        let mut work = vec![(0usize, 0usize, boxes.len())];
        while let Some((node, start, end)) = work.pop() {
            let slice = &mut bvh.items[start..end];
            let all = slice
                .iter()
                .fold(Aabb::empty(), |b, &i| b.union(&boxes[i as usize]));
            let (min, max) = (all.min, all.max);
            if end - start <= 4 {
                bvh.nodes[node] = Node {
                    min,
                    max,
                    first: start as u32,
                    count: (end - start) as u32,
                };
                continue;
            }
            let centres = slice.iter().fold(Aabb::empty(), |mut b, &i| {
                *b.extend(boxes[i as usize].center())
            });
            let axis = centres.largest_axis();
            let mid = (end - start) / 2;
            slice.select_nth_unstable_by(mid, |a, b| {
                let (ca, cb) = (boxes[*a as usize].center(), boxes[*b as usize].center());
                ca[axis].total_cmp(&cb[axis])
            });
            let first = bvh.nodes.len();
            bvh.nodes.extend([bvh.nodes[node]; 2]);
            bvh.nodes[node] = Node {
                min,
                max,
                first: first as u32,
                count: 0,
            };
            work.push((first, start, start + mid));
            work.push((first + 1, start + mid, end));
        }
        bvh
    }

    /// The depth of the tree (a single leaf has depth 1).
    pub(crate) fn depth(&self) -> usize {
        if self.nodes.is_empty() {
            return 0;
        }
        let mut deepest = 0;
        let mut work = vec![(0u32, 1usize)];
        while let Some((n, d)) = work.pop() {
            deepest = deepest.max(d);
            let node = self.nodes[n as usize];
            if node.count == 0 {
                work.extend([(node.first, d + 1), (node.first + 1, d + 1)]);
            }
        }
        deepest
    }

    pub(crate) fn set_extent(&mut self) {
        let root = self.nodes[0];
        let (lo, hi) = (root.min.as_dvec3(), root.max.as_dvec3());
        self.center = 0.5 * (lo + hi);
        self.radius = 0.5 * (hi - lo).length();
    }

    /// The f32 ray for box tests, with the slack that makes them conservative.
    pub(crate) fn ray_box(&self, org: DVec3, dir: DVec3) -> RayBox {
        let o32 = org.as_vec3a();
        let o_err = (org - o32.as_dvec3()).abs();
        let tiny = dir.abs().cmplt(DVec3::splat(MIN_DIR));
        let d = DVec3::select(tiny, DVec3::splat(MIN_DIR).copysign(dir), dir);
        let inv = d.recip();
        let reach = (org - self.center).length() + self.radius;
        let slack = 2.0 * o_err + DVec3::splat(MIN_DIR * reach + 1e-37);
        RayBox {
            org: o32,
            inv: inv.as_vec3a(),
            slack: (slack * inv.abs() * (1.0 + 1e-5)).as_vec3a(),
        }
    }

    /// Visits the items whose boxes the ray may enter in (0, `tmax`), nearer
    /// boxes first. `test(item, tmax)` returns a closer hit distance, which
    /// becomes the new `tmax`; with `any` the first hit ends the walk.
    /// Returns the final `tmax`.
    #[inline]
    pub(crate) fn traverse(
        &self,
        ray: &RayBox,
        mut tmax: f64,
        any: bool,
        mut test: impl FnMut(u32, f64) -> Option<f64>,
    ) -> f64 {
        if self.nodes.is_empty() {
            return tmax;
        }
        let mut stack = [(0u32, 0f32); STACK];
        let mut sp = 0;
        let mut t32 = t_up(tmax);
        let mut node = self.nodes[0];
        if ray.enter(&node, t32) == f32::INFINITY {
            return tmax;
        }
        loop {
            if node.count > 0 {
                for &item in &self.items[node.first as usize..(node.first + node.count) as usize] {
                    if let Some(t) = test(item, tmax) {
                        tmax = t;
                        t32 = t_up(t);
                        if any {
                            return tmax;
                        }
                    }
                }
            } else {
                let (a, b) = (node.first as usize, node.first as usize + 1);
                let (ta, tb) = (
                    ray.enter(&self.nodes[a], t32),
                    ray.enter(&self.nodes[b], t32),
                );
                let ((near, tn), (far, tf)) = if ta <= tb {
                    ((a, ta), (b, tb))
                } else {
                    ((b, tb), (a, ta))
                };
                if tn != f32::INFINITY {
                    if tf != f32::INFINITY {
                        stack[sp] = (far as u32, tf);
                        sp += 1;
                    }
                    node = self.nodes[near];
                    continue;
                }
            }
            // Pop the next box that is still nearer than the nearest hit.
            loop {
                if sp == 0 {
                    return tmax;
                }
                sp -= 1;
                let (n, t) = stack[sp];
                if t <= t32 {
                    node = self.nodes[n as usize];
                    break;
                }
            }
        }
    }
}

impl RayBox {
    /// Entry distance of the ray into the node's box, or infinity if it does
    /// not enter it before `tmax`.
    #[inline]
    fn enter(&self, node: &Node, tmax: f32) -> f32 {
        let t1 = (node.min - self.org) * self.inv;
        let t2 = (node.max - self.org) * self.inv;
        let (lo, hi) = (t1.min(t2), t1.max(t2));
        let near = (lo - self.slack - lo.abs() * REL32).max_element().max(0.0);
        let far = (hi + self.slack + hi.abs() * REL32).min_element().min(tmax);
        if near <= far {
            near
        } else {
            f32::INFINITY
        }
    }
}
