//! The job's setup as a worker receives it (issue 7): the scene bundle and
//! the render's [`RenderSettings`], typed. The actors crate carries it as
//! an opaque blob; the server fills it from the scene it loaded and the
//! settings its command line made, and a worker turns it back into a
//! [`FarmRenderer`] without parsing any option word. rpiece's counterpart
//! is every process reading the same files and options from the shared
//! file system.
//!
//! Nothing in a setup names a file outside the bundle: options that take
//! a path (`-af`, `-aE`, `-aI`, `--views`) are resolved on the server or
//! refused there.

use super::{FarmError, FarmRenderer, RenderSettings};
use crate::bundle::{load_unpacked_with, Bundle};
use crate::scene::LoadOptions;
use serde::{Deserialize, Serialize};
use std::path::Path;
use std::sync::Arc;

/// What a worker needs to render the job's pieces.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct JobSetup {
    /// [`Bundle::to_bytes`] of the expanded scene and its data files.
    #[serde(with = "serde_bytes_vec")]
    pub bundle: Vec<u8>,
    /// Every setting of the render.
    pub settings: RenderSettings,
}

mod serde_bytes_vec {
    use radfarm_actors::Blob;
    use serde::{Deserialize, Deserializer, Serialize, Serializer};

    pub fn serialize<S: Serializer>(v: &[u8], s: S) -> Result<S::Ok, S::Error> {
        Blob(v.to_vec()).serialize(s)
    }

    pub fn deserialize<'de, D: Deserializer<'de>>(d: D) -> Result<Vec<u8>, D::Error> {
        Blob::deserialize(d).map(|b| b.0)
    }
}

impl JobSetup {
    /// The setup of a job: the scene the server loaded, bundled, and the
    /// render's settings.
    pub fn new(bundle: &Bundle, settings: &RenderSettings) -> JobSetup {
        JobSetup {
            bundle: bundle.to_bytes(),
            settings: settings.clone(),
        }
    }

    /// MessagePack of the setup.
    pub fn to_bytes(&self) -> Vec<u8> {
        rmp_serde::to_vec(self).expect("a job setup encodes")
    }

    /// Decodes a setup a server sent.
    pub fn from_bytes(bytes: &[u8]) -> Result<JobSetup, FarmError> {
        Ok(rmp_serde::from_slice(bytes)?)
    }

    /// On a worker: unpacks the bundle into `cache`, loads the scene
    /// (running no command) and builds the client's renderer from the
    /// settings as they came.
    pub fn renderer(&self, cache: &Path) -> Result<Arc<FarmRenderer>, FarmError> {
        let settings = &self.settings;
        settings.check()?;
        let bundle = Bundle::from_bytes(&self.bundle)?;
        let scene_file = bundle.unpack(cache)?;
        let opts = LoadOptions {
            skip_unsupported: settings.skip_unsupported,
        };
        let loaded = load_unpacked_with(&scene_file, &opts)?;
        let renderer = settings.renderer(loaded.scene)?;
        let farm = FarmRenderer::new(Arc::new(renderer), settings.clone());
        if settings.share_ambient {
            farm.share_ambient();
        }
        Ok(Arc::new(farm))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::view::View;

    #[test]
    fn a_worker_builds_the_servers_renderer_from_the_setup() {
        let scene = "void plastic grey 0 0 5 .5 .5 .5 0 0\n\
                     grey sphere ball 0 0 4 0 5 0 1\n";
        let bundle = Bundle::from_parts(scene.into(), []).unwrap();
        let mut settings = RenderSettings {
            views: vec![View::default()],
            seed: 3,
            ..RenderSettings::default()
        };
        settings.ambient.bounces = 1;
        settings.options.dj = 0.5;
        let setup = JobSetup::new(&bundle, &settings);
        let back = JobSetup::from_bytes(&setup.to_bytes()).unwrap();
        assert_eq!(back, setup);
        let cache = tempfile::tempdir().unwrap();
        let farm = back.renderer(cache.path()).unwrap();
        assert_eq!(farm.settings, settings);
        assert_eq!(farm.renderer.opts, settings.options);
        let calc = farm.renderer.ambient.as_ref().expect("-ab 1 has a cache");
        assert_eq!(calc.params.bounces, 1);
        let e = JobSetup::from_bytes(b"\x01").unwrap_err().to_string();
        assert!(e.starts_with("undecodable job setup: "), "{e}");
    }
}
