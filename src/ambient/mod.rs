//! Radiance's ambient (indirect, interreflected) calculation as a library,
//! decoupled from shading: ambient records and their validity check
//! (ambient.h's `AMBVAL`, ambio.c's `ambvalOK`), the shared cache octree and
//! its weighted lookup (ambient.c's `avinsert`, `sumambient`, `extambient`),
//! hemisphere sampling with super-samples and Hessian-based record radii
//! (ambcomp.c), and `-af` ambient files (ambio.c).
//!
//! The hemisphere's sample rays are traced by the caller through
//! [`AmbientTracer`], so this module needs no material code and no geometry.
//!
//! # Wiring it into shading
//!
//! One [`AmbientCalc`] per render (or per client), shared by `&` between all
//! worker threads: `AmbientCalc::new(params, origin)` with
//! `params.scene_size = geometry.scene_size()` and `origin` the low corner
//! of the scene cube (the bounds' minimum less oconv's margin).
//!
//! Where Radiance's materials call `multambient(aval, r, nrm)` — plastic,
//! metal and trans for their diffuse reflection (and trans's diffuse
//! transmission, with the normal flipped) — call
//! [`AmbientCalc::multambient`] with:
//! - an [`AmbientQuery`]: the hit point, the unperturbed normal turned to
//!   face the incoming ray, the shading (texture-perturbed) normal, the
//!   ray's ambient level (0 for primary rays and rays specularly derived
//!   from them; [`AmbientSample::level`] for rays of a hemisphere) and the
//!   ray's weight (`rweight`);
//! - the diffuse coefficient (Radiance's `aval`: the material's diffuse
//!   colour times its diffuse fraction);
//! - the hit's modifier name (for `-ae/-ai`), and a [`RandomKey`] for the
//!   new record's samples (the ray's own key, child of the pixel's);
//! - a tracer: `trace_sample` traces [`AmbientSample::ray`] from the hit
//!   (excluding the surface it leaves), declines (returns `None`) when
//!   `sample.weight` is below `-lw` or the depth limit is reached, and
//!   shades the hit with `sample.level` as its ambient level, `sample.weight`
//!   as its ray weight and `sample.key` for its random numbers; it returns
//!   the radiance and the hit distance (infinite for an escaping ray).
//!   Light sources that direct lighting samples must show 0 to ambient
//!   rays, as Radiance's `badcomponent` arranges. `occluded` answers the light-leak test with a shadow-style
//!   ray (the default says "never").
//!
//! To share records, [`AmbientCache::set_subscriber`] receives each record
//! computed here; records from other clients or files go in with
//! [`AmbientCache::insert`] (validated, not re-published). `-af`:
//! [`read_ambient_file`] at start, then [`AmbientFileWriter`] appends new
//! records (from the subscriber, behind a mutex) or [`write_ambient_file`]
//! writes [`AmbientCache::records`] at the end.
//!
//! [`RandomKey`]: crate::random::RandomKey

mod ambio;
mod cache;
mod calc;
mod compute;
mod dircode;
mod hemi;
mod hessian;
mod lookup;
mod params;
mod record;

pub use ambio::{read_ambient_file, write_ambient_file, AmbientFile, AmbientFileWriter};
pub use cache::AmbientCache;
pub use calc::AmbientCalc;
pub use compute::{
    compute_record, compute_value, facing, AmbientSample, AmbientTracer, Computed, SampleCounts,
};
pub use dircode::{decode_dir, encode_dir};
pub use lookup::AmbientQuery;
pub use params::{AmbientList, AmbientParams};
pub use record::AmbientRecord;

/// Radiance's assumed average reflectance (`AVGREFL`).
pub const AVGREFL: f64 = 0.5;
/// Radiance's small number (`FTINY`, double-precision build).
pub(crate) const FTINY: f64 = 1e-6;
/// Radiance's large number (`FHUGE`).
pub(crate) const FHUGE: f64 = 1e10;

/// What can go wrong with ambient records, options and files.
#[derive(Debug, thiserror::Error)]
pub enum AmbientError {
    /// A record failed the validity check (ambio.c's `ambvalOK`).
    #[error("bad ambient record: {0}")]
    BadRecord(&'static str),
    /// An ambient option with a bad argument.
    #[error("bad ambient option {option}: {reason}")]
    BadOption { option: String, reason: String },
    /// A `-aI`/`-aE` modifier list file that cannot be read.
    #[error("cannot open ambient {kind} file \"{path}\": {source}")]
    ListFile {
        kind: &'static str,
        path: String,
        source: std::io::Error,
    },
    /// An ambient file whose header or magic number is wrong.
    #[error("bad ambient file \"{path}\": {reason}")]
    BadFile { path: String, reason: String },
    /// An I/O error on an ambient file.
    #[error("ambient file \"{path}\": {source}")]
    Io {
        path: String,
        source: std::io::Error,
    },
}

#[cfg(test)]
mod calc_tests;
#[cfg(test)]
mod compute_tests;
#[cfg(test)]
mod lookup_tests;
