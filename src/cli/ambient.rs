//! The `-af` ambient file of a `render` run (ambient.c's `setambient`:
//! load what the file holds, then append every new value as it is made)
//! and the ambient figures of `--stats`.

use super::error::RenderError;
use super::stats::AmbientStats;
use crate::ambient::{read_ambient_file, AmbientError, AmbientFileWriter};
use crate::render::Renderer;
use std::path::Path;
use std::sync::{Arc, Mutex};

/// An `-af` file being appended to while the render runs.
pub struct AmbientFileState {
    writer: Arc<Mutex<(AmbientFileWriter, Option<AmbientError>)>>,
    /// Valid records loaded from the file before rendering.
    pub loaded: u64,
}

impl AmbientFileState {
    /// Flushes the file; the first write error, if any, is returned.
    pub fn finish(&self) -> Result<(), RenderError> {
        let mut w = self.writer.lock().unwrap_or_else(|e| e.into_inner());
        if let Some(e) = w.1.take() {
            return Err(e.into());
        }
        w.0.flush()?;
        Ok(())
    }
}

/// With `-af` (and `-ab` above 0), loads the file's records into the
/// renderer's cache and arranges for new ones to be appended (a new file
/// gets Radiance's header, naming `scene`).
pub fn setup(
    renderer: &Renderer,
    af: Option<&Path>,
    scene: &str,
) -> Result<Option<AmbientFileState>, RenderError> {
    let (Some(calc), Some(path)) = (renderer.ambient.as_ref(), af) else {
        return Ok(None);
    };
    let path = path.to_string_lossy();
    let mut loaded = 0;
    let writer = if std::path::Path::new(path.as_ref()).exists() {
        let file = read_ambient_file(&path)?;
        if file.dropped > 0 {
            eprintln!(
                "render: warning: ignoring last {} values in ambient file \"{path}\" \
                 (truncated or corrupted)",
                file.dropped
            );
        }
        for r in file.records {
            loaded += u64::from(calc.cache.insert(r));
        }
        AmbientFileWriter::append(&path)?
    } else {
        AmbientFileWriter::create(&path, &calc.params, scene)?
    };
    let writer = Arc::new(Mutex::new((writer, None)));
    let sink = Arc::clone(&writer);
    calc.cache.set_subscriber(move |rec| {
        let mut w = sink.lock().unwrap_or_else(|e| e.into_inner());
        if w.1.is_none() {
            if let Err(e) = w.0.write(rec) {
                w.1 = Some(e);
            }
        }
    });
    Ok(Some(AmbientFileState { writer, loaded }))
}

/// The `ambient` figures of `--stats`.
pub fn stats(renderer: &Renderer, af: Option<&AmbientFileState>) -> AmbientStats {
    let Some(calc) = renderer.ambient.as_ref() else {
        return AmbientStats::default();
    };
    let loaded = af.map_or(0, |a| a.loaded);
    let (hits, computed) = calc.counts();
    AmbientStats {
        records_created: (calc.cache.len() as u64).saturating_sub(loaded),
        records_loaded: loaded,
        lookups_hit: hits,
        values_computed: computed,
    }
}
