//! Radiance's ambient (indirect, interreflected) calculation as a library,
//! decoupled from shading: ambient records and their validity check
//! (ambient.h's `AMBVAL`, ambio.c's `ambvalOK`), the shared cache octree and
//! its weighted lookup (ambient.c's `avinsert`, `sumambient`, `extambient`),
//! hemisphere sampling with super-samples and Hessian-based record radii
//! (ambcomp.c), and `-af` ambient files (ambio.c).
//!
//! The shading code calls [`AmbientCalc::multambient`] (Radiance's
//! `multambient`) at a diffuse hit; the hemisphere's sample rays are traced
//! by the caller through [`AmbientTracer`], so this module needs no material
//! code and no geometry.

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
mod tests_calc;
#[cfg(test)]
mod tests_compute;
#[cfg(test)]
mod tests_lookup;
