//! Per-pixel cost maps: how many rays each pixel of a real render cost,
//! written by `render --cost-map FILE` and read by `render simulate`, so
//! the partitioning strategies can be studied for many clients on the cost
//! of a real scene (the paper's section 7 method).
//!
//! A sequential render's map gives every pixel the rays rpict's sampling
//! traced for it. A window render's map (`--strategy window --clients 1
//! --client-threads 1`) adds what each window really cost: windows restart
//! the sampling pattern (DESIGN.md section 3, fact 2), so a window traces
//! more primary rays than its pixels cost in the sequential render, and
//! only a window render can say how many. Times are the rendering thread's
//! CPU seconds, so a map made on a loaded machine still says what an idle
//! one would take. (No Radiance part: Radiance's rpiece does not measure.)

use super::CostMapError;
use crate::color::Color;
use crate::image::flip_y;
use crate::pict::{PixelSource, SourceRegion};
use crate::raytrace::peek_counts;
use radfarm_actors::CostMeasure;
use serde::{Deserialize, Serialize};
use std::path::Path;
use std::sync::Mutex;

/// A cost map file: rays per pixel (row 0 at the top) and the seconds one
/// ray took in the render that made it.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct CostMapFile {
    pub width: u32,
    pub height: u32,
    /// CPU seconds per ray of the measured render's rendering thread.
    pub seconds_per_ray: f64,
    /// Rays traced for each pixel, row-major from the top row.
    pub rays: Vec<u32>,
    /// The `static` strategy's cost estimates of the render's scanbars
    /// (`-ps` layout), made as a real render makes them.
    #[serde(default)]
    pub estimates: Vec<BarEstimate>,
    /// The window count of the window render that made the map (none for
    /// a sequential render).
    #[serde(default)]
    pub windows: Option<u32>,
    /// Every piece that render rendered, as it was measured.
    #[serde(default)]
    pub pieces: Vec<PieceCost>,
}

/// One measured piece: its pixels (the actors' rectangle, rows from the
/// top), its rays and the rendering thread's CPU seconds for it.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub struct PieceCost {
    pub x0: u32,
    pub y0: u32,
    pub x1: u32,
    pub y1: u32,
    pub rays: u64,
    pub primary_rays: u64,
    pub seconds: f64,
}

/// One cost estimate of every scanbar: `rays_per_bar` random primary rays
/// per bar, counted as rays or as ray/object intersection tests.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct BarEstimate {
    pub rays_per_bar: u32,
    /// What was counted; `"rays"` or `"intersections"` in the file.
    #[serde(with = "measure_name")]
    pub by: CostMeasure,
    pub costs: Vec<f64>,
}

/// A [`CostMeasure`] as a cost map file names it.
mod measure_name {
    use radfarm_actors::CostMeasure;
    use serde::{de::Error, Deserialize, Deserializer, Serializer};

    pub fn name(m: CostMeasure) -> &'static str {
        match m {
            CostMeasure::Rays => "rays",
            CostMeasure::Intersections => "intersections",
        }
    }

    pub fn serialize<S: Serializer>(m: &CostMeasure, s: S) -> Result<S::Ok, S::Error> {
        s.serialize_str(name(*m))
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<CostMeasure, D::Error> {
        let text = String::deserialize(d)?;
        match text.as_str() {
            "rays" => Ok(CostMeasure::Rays),
            "intersections" => Ok(CostMeasure::Intersections),
            other => Err(D::Error::unknown_variant(other, &["rays", "intersections"])),
        }
    }
}

impl BarEstimate {
    /// The estimate's short name in `render simulate`'s rows: rays per bar
    /// and `r` (rays) or `i` (intersections), as `5r`.
    pub fn short_name(&self) -> String {
        let letter = match self.by {
            CostMeasure::Rays => 'r',
            CostMeasure::Intersections => 'i',
        };
        format!("{}{letter}", self.rays_per_bar)
    }
}

impl PieceCost {
    /// What a piece over `rect` cost: its counters and `seconds`.
    pub fn of(
        rect: &radfarm_actors::Rect,
        c: &radfarm_actors::PieceCounters,
        seconds: f64,
    ) -> Self {
        PieceCost {
            x0: rect.x0,
            y0: rect.y0,
            x1: rect.x1,
            y1: rect.y1,
            rays: c.rays,
            primary_rays: c.primary_rays,
            seconds,
        }
    }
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
    pub fn read(path: &Path) -> Result<Self, CostMapError> {
        let path_buf = || path.to_path_buf();
        let text = std::fs::read_to_string(path).map_err(|source| CostMapError::Read {
            path: path_buf(),
            source,
        })?;
        let map: CostMapFile =
            serde_json::from_str(&text).map_err(|source| CostMapError::Parse {
                path: path_buf(),
                source,
            })?;
        if map.rays.len() != map.width as usize * map.height as usize {
            return Err(CostMapError::Size {
                path: path_buf(),
                costs: map.rays.len(),
                width: map.width,
                height: map.height,
            });
        }
        Ok(map)
    }
}

/// CPU seconds this thread has run (`CLOCK_THREAD_CPUTIME_ID`).
pub fn thread_cpu_seconds() -> f64 {
    let mut t = libc::timespec {
        tv_sec: 0,
        tv_nsec: 0,
    };
    // SAFETY: clock_gettime writes into the timespec we own.
    if unsafe { libc::clock_gettime(libc::CLOCK_THREAD_CPUTIME_ID, &mut t) } != 0 {
        return 0.0;
    }
    t.tv_sec as f64 + t.tv_nsec as f64 * 1e-9
}

/// Rays per pixel of a frame, filled by [`CostRecorder`]s, and the pieces
/// of a farm render as they were measured.
pub struct PixelCosts {
    pub width: u32,
    pub height: u32,
    rays: Mutex<Vec<u32>>,
    pieces: Mutex<Vec<PieceCost>>,
}

impl PixelCosts {
    pub fn new(width: u32, height: u32) -> Self {
        PixelCosts {
            width,
            height,
            rays: Mutex::new(vec![0; width as usize * height as usize]),
            pieces: Mutex::new(Vec::new()),
        }
    }

    /// `spent` rays more for pixel (x, y) (rpict's y, from the bottom).
    fn add(&self, x: u32, y: u32, spent: u64) {
        let row = flip_y(self.height, y) as usize;
        let mut rays = self.rays.lock().unwrap_or_else(|e| e.into_inner());
        let cell = &mut rays[row * self.width as usize + x as usize];
        *cell = cell.saturating_add(spent.min(u64::from(u32::MAX)) as u32);
    }

    /// Keeps one measured piece.
    pub fn add_piece(&self, piece: PieceCost) {
        self.pieces
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .push(piece);
    }

    /// A pixel source that adds what `inner` traces to these costs.
    pub fn recorder<'a, S: PixelSource>(&'a self, inner: &'a S) -> CostRecorder<'a, S> {
        CostRecorder { inner, costs: self }
    }

    /// The map, with `seconds_per_ray` from the render's rendering time;
    /// pieces sorted top to bottom, left to right.
    pub fn to_map(&self, seconds_per_ray: f64) -> CostMapFile {
        let rays = self.rays.lock().unwrap_or_else(|e| e.into_inner()).clone();
        let mut pieces = self
            .pieces
            .lock()
            .unwrap_or_else(|e| e.into_inner())
            .clone();
        pieces.sort_by_key(|p| (p.y0, p.x0));
        CostMapFile {
            width: self.width,
            height: self.height,
            seconds_per_ray,
            rays,
            estimates: Vec::new(),
            windows: None,
            pieces,
        }
    }
}

/// A pixel source that records the rays each traced pixel cost.
pub struct CostRecorder<'a, S: PixelSource> {
    inner: &'a S,
    costs: &'a PixelCosts,
}

impl<S: PixelSource> PixelSource for CostRecorder<'_, S> {
    fn trace(&self, x: u32, y: u32) -> Color {
        let before = peek_counts().total();
        let c = self.inner.trace(x, y);
        self.costs
            .add(x, y, peek_counts().total().saturating_sub(before));
        c
    }

    fn draw_sources(&self, region: &mut SourceRegion<'_>) {
        self.inner.draw_sources(region);
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn estimates_are_named_as_before() {
        let e = BarEstimate {
            rays_per_bar: 20,
            by: CostMeasure::Intersections,
            costs: vec![1.0],
        };
        let json = serde_json::to_string(&e).unwrap();
        assert_eq!(
            json,
            r#"{"rays_per_bar":20,"by":"intersections","costs":[1.0]}"#
        );
        let back: BarEstimate = serde_json::from_str(&json).unwrap();
        assert_eq!((back, e.short_name()), (e, "20i".to_string()));
        let old = r#"{"rays_per_bar":5,"by":"rays","costs":[]}"#;
        let rays: BarEstimate = serde_json::from_str(old).unwrap();
        assert_eq!(
            (rays.by, rays.short_name().as_str()),
            (CostMeasure::Rays, "5r")
        );
        for bad in [r#""""#, r#""x""#] {
            let text = format!(r#"{{"rays_per_bar":5,"by":{bad},"costs":[]}}"#);
            let e = serde_json::from_str::<BarEstimate>(&text).unwrap_err();
            assert!(e.to_string().starts_with("unknown variant"), "{e}");
        }
    }
}
