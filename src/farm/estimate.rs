//! The `static` strategy's cost estimate (the paper's section 5): a few
//! random primary rays per scanbar, counted as rays or as ray/object
//! intersection tests, and the estimates a cost map stores. Radiance has
//! no counterpart: rpiece hands out equal pieces.

use super::costmap::BarEstimate;
use super::renderer::{actor_bars, FarmRenderer};
use super::RenderSettings;
use crate::image::flip_y;
use crate::random::RandomKey;
use crate::raytrace::take_counts;
use crate::render::Renderer;
use crate::view::View;
use radfarm_actors::{BarSpan, CostMeasure, PieceRenderer};
use std::sync::Arc;

impl FarmRenderer {
    /// The estimated cost of each of `bars` of frame `frame`:
    /// `rays_per_bar` random primary rays each, counted by `by`.
    pub(super) fn estimate_bars(
        &self,
        frame: u32,
        bars: &[BarSpan],
        rays_per_bar: u32,
        by: CostMeasure,
    ) -> Vec<f64> {
        let Ok(rays) = self.rays(frame) else {
            return vec![1.0; bars.len()];
        };
        let (width, h) = (self.params().width, self.params().height);
        bars.iter()
            .enumerate()
            .map(|(i, b)| {
                let _ = take_counts();
                // The shadow cache saves intersections; start each bar
                // without it so its count is a function of the bar alone.
                crate::render::forget_blockers();
                for k in 0..rays_per_bar {
                    let key = RandomKey::pixel(frame, i as u32, k, u32::MAX);
                    let x = (key.get(0) * f64::from(width)) as u32;
                    let row = b.y0 + (key.get(1) * f64::from(b.y1 - b.y0)) as u32;
                    let y = flip_y(h, row.min(b.y1 - 1));
                    if let Some((ray, tmax)) = rays.primary_ray(key, x.min(width - 1), y) {
                        self.renderer.trace_primary(&ray, tmax, key.child(1));
                    }
                }
                let c = take_counts();
                self.estimate.lock().expect("estimate lock").merge(&c);
                match by {
                    CostMeasure::Rays => c.total() as f64,
                    CostMeasure::Intersections => c.intersections as f64,
                }
            })
            .collect()
    }
}

/// The `static` estimates of every scanbar of one view (5 and 20 rays per
/// bar, counted as rays and as intersections), as a cost map stores them.
pub fn bar_estimates(
    renderer: &Arc<Renderer>,
    view: &View,
    settings: &RenderSettings,
) -> Vec<BarEstimate> {
    let _ = take_counts();
    let one = RenderSettings {
        views: vec![view.clone()],
        seed: 0,
        ..settings.clone()
    };
    let farm = FarmRenderer::new(renderer.clone(), one);
    let bars = actor_bars(farm.params());
    let mut out = Vec::new();
    for k in [5, 20] {
        for by in [CostMeasure::Rays, CostMeasure::Intersections] {
            let costs = farm.estimate_cost(0, &bars, k, by);
            out.push(BarEstimate {
                rays_per_bar: k,
                by,
                costs,
            });
        }
    }
    out
}
