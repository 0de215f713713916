//! Light sources too small for pixel sampling, drawn into the image
//! afterwards (Radiance's src/rt/srcdraw.c: `init_drawsources`,
//! `drawsources`, `sourcepoly` and its polygon helpers).
//!
//! rpict traces one pixel in `-ps` or so and interpolates the rest, so a
//! source narrower than the sample spacing is usually missed. Under `-dv`
//! it finds, per frame, every source whose image (the projection of its
//! bounding box) is narrower than `-ps` pixels, and after each scanbar is
//! filled it sends, for each pixel that image overlaps, one shadow ray from
//! the view through the centre of the overlap; a pixel the source is seen
//! in becomes the source's value weighted by the covered fraction of the
//! pixel, blended with the old value. A pixel's new value depends only on
//! its position and old value, as `crate::pict::PixelSource::draw_sources`
//! requires.
//!
//! Where this differs from srcdraw.c: there is no depth buffer (rpict's
//! `-z`); the ray's value is the shadow transmission to the source where it
//! reaches the source's surface ([`LightSource::aim`]) and black where it
//! misses, which is what Radiance's shadow ray aimed at that source returns
//! when it hits another surface or nothing.

use super::{LightSource, SourceSet};
use crate::color::Color;
use crate::pict::{bigdiff, SourceRegion};
use crate::raytrace::Ray;
use crate::view::{View, ViewType};

/// Most vertices a source image can have: a box's hexagonal outline clipped
/// by the four sides of a rectangle (Radiance's `MAXVERT`).
const MAXVERT: usize = 10;
const FTINY: f64 = 1e-6;

/// A convex polygon in image coordinates (x and y in [0, 1] across the
/// view), held without allocation.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ImagePoly {
    n: usize,
    v: [[f64; 2]; MAXVERT],
}

/// The side of a clipping line that is kept.
#[derive(Clone, Copy)]
enum Keep {
    Below(f64),
    AtOrAbove(f64),
    LeftOf(f64),
    AtOrRightOf(f64),
}

impl Keep {
    fn inside(self, p: [f64; 2]) -> bool {
        match self {
            Keep::Below(c) => p[1] < c,
            Keep::AtOrAbove(c) => p[1] >= c,
            Keep::LeftOf(c) => p[0] < c,
            Keep::AtOrRightOf(c) => p[0] >= c,
        }
    }

    /// Where the edge from `a` to `b` crosses the clipping line.
    fn crossing(self, a: [f64; 2], b: [f64; 2]) -> [f64; 2] {
        match self {
            Keep::Below(c) | Keep::AtOrAbove(c) => {
                [a[0] + (c - a[1]) / (b[1] - a[1]) * (b[0] - a[0]), c]
            }
            Keep::LeftOf(c) | Keep::AtOrRightOf(c) => {
                [c, a[1] + (c - a[0]) / (b[0] - a[0]) * (b[1] - a[1])]
            }
        }
    }
}

impl ImagePoly {
    /// A polygon with vertices `pts` (the first ten).
    pub fn new(pts: &[[f64; 2]]) -> Self {
        let mut p = ImagePoly {
            n: 0,
            v: [[0.0; 2]; MAXVERT],
        };
        for &q in pts {
            p.push(q);
        }
        p
    }

    fn push(&mut self, q: [f64; 2]) {
        if self.n < MAXVERT {
            self.v[self.n] = q;
            self.n += 1;
        }
    }

    /// Its vertices in order.
    pub fn verts(&self) -> &[[f64; 2]] {
        &self.v[..self.n]
    }

    /// The part on the kept side of a line (Sutherland-Hodgman, Radiance's
    /// `hp_clip_poly`).
    fn clip(&self, keep: Keep) -> Self {
        let mut out = ImagePoly::new(&[]);
        let Some(&last) = self.verts().last() else {
            return out;
        };
        let mut s = last;
        for &p in self.verts() {
            if keep.inside(p) {
                if !keep.inside(s) {
                    out.push(keep.crossing(s, p));
                }
                out.push(p);
            } else if keep.inside(s) {
                out.push(keep.crossing(s, p));
            }
            s = p;
        }
        out
    }

    /// The part inside the box `[xl, xr) x [yb, ya)` (`box_clip_poly`).
    pub fn clip_box(&self, xl: f64, xr: f64, yb: f64, ya: f64) -> Self {
        self.clip(Keep::AtOrAbove(yb))
            .clip(Keep::Below(ya))
            .clip(Keep::AtOrRightOf(xl))
            .clip(Keep::LeftOf(xr))
    }

    /// Its area (`poly_area`; 0 with fewer than three vertices).
    pub fn area(&self) -> f64 {
        let v = self.verts();
        if v.len() < 3 {
            return 0.0;
        }
        let a: f64 = v[1..]
            .windows(2)
            .map(|e| {
                let (p, q) = (e[0], e[1]);
                (p[0] - v[0][0]) * (q[1] - v[0][1]) - (p[1] - v[0][1]) * (q[0] - v[0][0])
            })
            .sum();
        0.5 * a.abs()
    }

    /// The mean of its vertices (`convex_center`).
    pub fn center(&self) -> [f64; 2] {
        let n = self.n.max(1) as f64;
        let s = self
            .verts()
            .iter()
            .fold([0.0, 0.0], |s, p| [s[0] + p[0], s[1] + p[1]]);
        [s[0] / n, s[1] / n]
    }

    /// The square of its smallest width, y scaled by `sqrt(ar2)`
    /// (`minw2`): over its edges, the least of the greatest height of a
    /// vertex above the edge.
    pub fn min_width2(&self, ar2: f64) -> f64 {
        let v = self.verts();
        let n = v.len();
        let mut w2min = f64::INFINITY;
        for i in 0..n {
            let (p0, p1) = (v[(i + n - 1) % n], v[i]);
            let (ex, ey) = (p1[0] - p0[0], p1[1] - p0[1]);
            let d2 = ex * ex + ey * ey * ar2;
            let w2max = (1..n.saturating_sub(1))
                .map(|j| {
                    let p2 = v[(i + j) % n];
                    let c = ex * (p2[1] - p0[1]) - ey * (p2[0] - p0[0]);
                    c * c * ar2 / d2
                })
                .fold(0.0, f64::max);
            w2min = w2min.min(w2max);
        }
        w2min
    }
}

/// The convex outline of `pts` given in outline order, found as Radiance's
/// `convex_hull` does: drop any vertex whose removal does not shrink the
/// area.
fn convex_outline(pts: &[[f64; 2]]) -> ImagePoly {
    let mut poly = ImagePoly::new(pts);
    let mut area = poly.area();
    let mut i = 0;
    while i < poly.n {
        let mut without = ImagePoly::new(&poly.v[..i]);
        for &q in &poly.v[i + 1..poly.n] {
            without.push(q);
        }
        let a = without.area();
        if a >= area {
            (poly, area) = (without, a);
        } else {
            i += 1;
        }
    }
    poly
}

/// The image of a source's bounding box (Radiance's `sourcepoly`): four
/// corners for flat and distant sources, the six-vertex outline of the box
/// for the others. `None` when no part of it needs drawing: a distant
/// source under a parallel view or wider than 0.05 rad, a flat one facing
/// away, or a corner behind the view.
pub fn source_poly(src: &LightSource, view: &View) -> Option<ImagePoly> {
    let [su, sv, sw] = src.ss;
    let image = |p| {
        view.locate(p)
            .filter(|ip| ip.z > 0.0)
            .map(|ip| [ip.x, ip.y])
    };
    if src.is_distant() || src.is_flat() {
        if src.is_distant() && (view.vt == ViewType::Parallel || src.srad >= 0.05) {
            return None;
        }
        if src.is_flat() && (src.sloc - view.vp).dot(src.snorm) >= 0.0 {
            return None;
        }
        let mut poly = ImagePoly::new(&[]);
        for (a, b) in [(-1.0, -1.0), (1.0, -1.0), (1.0, 1.0), (-1.0, 1.0)] {
            let mut p = src.sloc + su * a + sv * b;
            if src.is_distant() {
                p = p * (1.0 + view.vo) + view.vp;
            }
            poly.push(image(p)?);
        }
        return Some(poly);
    }
    // The corner furthest from the view (bit k: +ss[k]); the outline is
    // the ring of the six corners that are neither it nor its opposite.
    let ap = src.sloc - view.vp;
    let far = (0..3).fold(0usize, |d, k| {
        d | (usize::from(ap.dot(src.ss[k]) > 0.0) << k)
    });
    let mut pts = [[0.0; 2]; 6];
    for (j, c) in [1usize, 3, 2, 6, 4, 5].into_iter().enumerate() {
        let c = c ^ far;
        let sign = |k: usize| if c >> k & 1 == 1 { 1.0 } else { -1.0 };
        pts[j] = image(src.sloc + su * sign(0) + sv * sign(1) + sw * sign(2))?;
    }
    Some(convex_outline(&pts))
}

/// A source that pixel sampling would lose, with its image clipped to the
/// frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SmallSource {
    /// Index into [`SourceSet::sources`].
    pub source: usize,
    pub poly: ImagePoly,
}

/// The sources to draw in a frame of `hres` by `vres` pixels sampled at
/// spacing `rad` (`-ps`; Radiance's `init_drawsources`): those, other than
/// illums, whose image lies partly in the frame and is at most `rad`
/// pixels wide.
pub fn small_sources(sources: &SourceSet, view: &View, hres: u32, rad: u32) -> Vec<SmallSource> {
    let ar2 = view.aspect() * view.aspect();
    let limit = (f64::from(rad) / f64::from(hres)).powi(2);
    let mut out = Vec::new();
    for (i, src) in sources.sources.iter().enumerate().rev() {
        if src.illum {
            continue;
        }
        let Some(poly) = source_poly(src, view) else {
            continue;
        };
        let poly = poly.clip_box(0.0, 1.0, 0.0, 1.0);
        if poly.n == 0 || poly.min_width2(ar2) > limit {
            continue;
        }
        out.push(SmallSource { source: i, poly });
    }
    out.reverse();
    out
}

/// Draw `small` sources into `region` of a frame `hres` by `vres`
/// (Radiance's `drawsources` without a depth buffer). For each pixel a
/// source's image overlaps, a ray from the view through the centre of the
/// overlap that reaches the source is valued by `transmit(source, ray,
/// distance)` (the shadow transmission to it) times its emission; where
/// that is not black, the pixel becomes the value weighted by the covered
/// fraction `w`, plus `1 - w` of the old value (or just `w` times the old
/// value when that already is the source's).
pub fn draw_sources(
    small: &[SmallSource],
    sources: &SourceSet,
    view: &View,
    (hres, vres): (u32, u32),
    region: &mut SourceRegion<'_>,
    mut transmit: impl FnMut(usize, &Ray, f64) -> Color,
) {
    let (h, v) = (f64::from(hres), f64::from(vres));
    let (x0, y0, x1, y1) = (
        region.x0,
        region.y0,
        region.x0 + region.width,
        region.y0 + region.rows(),
    );
    for s in small {
        let src = &sources.sources[s.source];
        let poly = s.poly.clip_box(
            f64::from(x0) / h,
            f64::from(x1) / h,
            f64::from(y0) / v,
            f64::from(y1) / v,
        );
        if poly.n == 0 {
            continue;
        }
        let (mut xmin, mut xmax, mut ymin, mut ymax) = (x1, x0, y1, y0);
        for p in poly.verts() {
            if f64::from(xmin) / h > p[0] {
                xmin = (p[0] * h + FTINY) as u32;
            }
            if f64::from(xmax) / h < p[0] {
                xmax = (p[0] * h - FTINY) as u32;
            }
            if f64::from(ymin) / v > p[1] {
                ymin = (p[1] * v + FTINY) as u32;
            }
            if f64::from(ymax) / v < p[1] {
                ymax = (p[1] * v - FTINY) as u32;
            }
        }
        for y in ymin..=ymax.min(y1 - 1) {
            for x in xmin..=xmax.min(x1 - 1) {
                let (fx, fy) = (f64::from(x), f64::from(y));
                let part = poly.clip_box(fx / h, (fx + 1.0) / h, fy / v, (fy + 1.0) / v);
                if part.n == 0 {
                    continue;
                }
                let c = part.center();
                let Some((ray, aft)) = view.ray_clip(c[0], c[1]) else {
                    continue;
                };
                if src
                    .spot
                    .is_some_and(|sp| crate::material::spot_out(sp.siz, sp.aim, ray.dir))
                {
                    continue;
                }
                let Some(dist) = src.aim(ray.org, ray.dir).filter(|d| *d <= aft) else {
                    continue;
                };
                let col = transmit(s.source, &ray, dist) * src.emission;
                if crate::color::bright(col) <= FTINY {
                    continue;
                }
                let w = part.area() * h * v;
                let pix = region.get_mut(x, y);
                if bigdiff(col, *pix, 0.01) {
                    *pix = col * w + *pix * (1.0 - w);
                } else {
                    *pix *= w;
                }
            }
        }
    }
}
