//! The ambient options of a `render` run (rpict's `-a*`, renderopts.c) and
//! its `-af` file (ambient.c's `setambient`: load what the file holds, then
//! append every new value as it is made).

use super::args::RenderArgs;
use super::run::RenderError;
use super::stats::AmbientStats;
use crate::ambient::{read_ambient_file, AmbientError, AmbientFileWriter, AmbientParams};
use crate::color::Color;
use crate::render::Renderer;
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

/// The ambient parameters of the command line (`-lw` is the weight limit
/// the calculation shares with ray spawning).
pub fn params(args: &RenderArgs, list: &[String]) -> Result<AmbientParams, RenderError> {
    let mut p = AmbientParams {
        bounces: args.ab,
        accuracy: args.aa,
        resolution: args.ar,
        divisions: args.ad,
        super_samples: args.r#as,
        value: Color::new(args.av[0], args.av[1], args.av[2]),
        value_weight: args.aw,
        min_weight: args.lw,
        ..AmbientParams::default()
    };
    for pair in list.chunks(2) {
        let values: Vec<&str> = pair[1..].iter().map(String::as_str).collect();
        p.apply(&pair[0], &values)?;
    }
    Ok(p)
}

/// Turns on the renderer's ambient calculation as the options say and, with
/// `-af` (and `-ab` above 0), loads the file's records and arranges for new
/// ones to be appended (a new file gets Radiance's header).
pub fn setup(
    renderer: &mut Renderer,
    args: &RenderArgs,
    list: &[String],
    scene: &str,
) -> Result<Option<AmbientFileState>, RenderError> {
    let p = params(args, list)?;
    renderer.set_ambient(p.clone());
    let (Some(calc), Some(path)) = (renderer.ambient.as_ref(), args.af.as_deref()) else {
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
