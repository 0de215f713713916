//! Per-pixel cost maps: how many rays each pixel of a real render cost,
//! written by `render --cost-map FILE` and read by `render simulate`, so
//! the partitioning strategies can be studied for many clients on the cost
//! of a real scene (the paper's section 7 method).

use crate::color::Color;
use crate::pict::{PixelSource, SourceRegion};
use crate::raytrace::peek_counts;
use serde::{Deserialize, Serialize};
use std::sync::Mutex;

/// A cost map file: rays per pixel (row 0 at the top) and the seconds one
/// ray took in the render that made it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CostMapFile {
    pub width: u32,
    pub height: u32,
    /// Wall seconds per ray of the measured render (all threads).
    pub seconds_per_ray: f64,
    /// Rays traced for each pixel, row-major from the top row.
    pub rays: Vec<u32>,
    /// The `static` strategy's cost estimates of the render's scanbars
    /// (`-ps` layout), made as a real render makes them.
    #[serde(default)]
    pub estimates: Vec<BarEstimate>,
}

/// One cost estimate of every scanbar: `rays_per_bar` random primary rays
/// per bar, counted as rays or as ray/object intersection tests.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BarEstimate {
    pub rays_per_bar: u32,
    /// `rays` or `intersections`.
    pub by: String,
    pub costs: Vec<f64>,
}

impl CostMapFile {
    /// Per-pixel cost in seconds, row-major from the top.
    pub fn seconds(&self) -> Vec<f64> {
        self.rays
            .iter()
            .map(|&r| f64::from(r) * self.seconds_per_ray)
            .collect()
    }

    /// Reads a cost map written by `render --cost-map`.
    pub fn read(path: &std::path::Path) -> Result<Self, String> {
        let text = std::fs::read_to_string(path).map_err(|e| format!("{}: {e}", path.display()))?;
        let map: CostMapFile = serde_json::from_str(&text)
            .map_err(|e| format!("{}: not a cost map: {e}", path.display()))?;
        if map.rays.len() != map.width as usize * map.height as usize {
            return Err(format!(
                "{}: {} costs for a {}x{} map",
                path.display(),
                map.rays.len(),
                map.width,
                map.height
            ));
        }
        Ok(map)
    }
}

/// A pixel source that records the rays each traced pixel cost.
pub struct CostRecorder<'a, S: PixelSource> {
    pub inner: &'a S,
    pub width: u32,
    pub height: u32,
    rays: Mutex<Vec<u32>>,
}

impl<'a, S: PixelSource> CostRecorder<'a, S> {
    pub fn new(inner: &'a S, width: u32, height: u32) -> Self {
        let rays = Mutex::new(vec![0; width as usize * height as usize]);
        CostRecorder {
            inner,
            width,
            height,
            rays,
        }
    }

    /// The map, with `seconds_per_ray` from the render's wall time.
    pub fn into_map(self, seconds_per_ray: f64) -> CostMapFile {
        let rays = self.rays.into_inner().unwrap_or_else(|e| e.into_inner());
        CostMapFile {
            width: self.width,
            height: self.height,
            seconds_per_ray,
            rays,
            estimates: Vec::new(),
        }
    }
}

impl<S: PixelSource> PixelSource for CostRecorder<'_, S> {
    fn trace(&self, x: u32, y: u32) -> Color {
        let before = peek_counts().total();
        let c = self.inner.trace(x, y);
        let spent = peek_counts().total().saturating_sub(before);
        let row = (self.height - 1 - y) as usize;
        if let Ok(mut rays) = self.rays.lock() {
            let cell = &mut rays[row * self.width as usize + x as usize];
            *cell = cell.saturating_add(spent.min(u64::from(u32::MAX)) as u32);
        }
        c
    }

    fn draw_sources(&self, region: &mut SourceRegion<'_>) {
        self.inner.draw_sources(region);
    }
}
