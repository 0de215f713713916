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
    /// settings as they came, except the library path: the server's is
    /// replaced by the bundle's ([`Bundle::raypath`]), so the worker
    /// reads the files the server found and nothing of its own machine.
    pub fn renderer(&self, cache: &Path) -> Result<Arc<FarmRenderer>, FarmError> {
        self.settings.check()?;
        let bundle = Bundle::from_bytes(&self.bundle)?;
        let scene_file = bundle.unpack(cache)?;
        let settings = &RenderSettings {
            raypath: bundle.raypath(&scene_file),
            ..self.settings.clone()
        };
        let loaded = load_unpacked_with(&scene_file, &settings.load_options())?;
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
    use crate::scene::RayPath;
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
        let unpacked = cache
            .path()
            .join(bundle.hash())
            .join(crate::bundle::MAIN_SCENE);
        let bundled = RenderSettings {
            raypath: bundle.raypath(&unpacked),
            ..settings.clone()
        };
        assert_eq!(farm.settings, bundled, "all as sent but the library path");
        assert!(farm.renderer.raypath.is_bundled());
        assert_eq!(farm.renderer.opts, settings.options);
        let calc = farm.renderer.ambient.as_ref().expect("-ab 1 has a cache");
        assert_eq!(calc.params.bounces, 1);
        let e = JobSetup::from_bytes(b"\x01").unwrap_err().to_string();
        assert!(e.starts_with("undecodable job setup: "), "{e}");
    }

    /// A primitive naming `file` as its function file, at `scene.rad:2:1`.
    fn skyfunc(file: &str) -> crate::scene::Primitive {
        let span = crate::scene::Span {
            file: "scene.rad".into(),
            line: 2,
            col: 1,
        };
        let sargs = vec!["skybright".to_string(), file.to_string()];
        let t = crate::scene::PrimType::Brightfunc;
        crate::scene::Primitive::new(None, t, "skyfunc", sargs, vec![], vec![], span).unwrap()
    }

    #[test]
    fn a_worker_finds_the_servers_files_in_its_bundle_and_nothing_of_its_own() {
        // The server's library and, on the "worker's machine", a directory
        // with other files by the same names (the server's RAYPATH, sent
        // in the settings, names it; the worker must not look there).
        let server_lib = tempfile::tempdir().unwrap();
        let (sky, init) = ("skybright = 1; {server sky}", "{server init}");
        std::fs::write(server_lib.path().join("sky.cal"), sky).unwrap();
        std::fs::write(server_lib.path().join("rayinit.cal"), init).unwrap();
        let elsewhere = tempfile::tempdir().unwrap();
        for name in ["sky.cal", "rayinit.cal", "other.cal"] {
            std::fs::write(elsewhere.path().join(name), "skybright = 2;").unwrap();
        }
        let scene = crate::scene::SceneDescription {
            primitives: vec![skyfunc("sky.cal")],
        };
        let server_path = RayPath::new(vec![server_lib.path().to_path_buf()]);
        let bundle = Bundle::from_loaded(&scene, &server_path).unwrap();
        let settings = RenderSettings {
            views: vec![View::default()],
            skip_unsupported: true,
            raypath: RayPath::new(vec![elsewhere.path().to_path_buf()]),
            ..RenderSettings::default()
        };
        let setup = JobSetup::from_bytes(&JobSetup::new(&bundle, &settings).to_bytes()).unwrap();
        let cache = tempfile::tempdir().unwrap();
        let farm = setup.renderer(cache.path()).unwrap();
        let rp = &farm.renderer.raypath;
        let read = |name: &str| std::fs::read_to_string(rp.find(name).unwrap()).unwrap();
        assert_eq!(read("sky.cal"), sky);
        assert_eq!(read("rayinit.cal"), init);
        assert!(rp.find("sky.cal").unwrap().starts_with(cache.path()));
        assert_eq!(rp.find("other.cal"), None);
        let abs = elsewhere.path().join("other.cal");
        assert_eq!(rp.find(abs.to_str().unwrap()), None);
        assert_eq!(
            rp.find_for("other.cal", crate::scene::FileKind::Data, &skyfunc("x"))
                .unwrap_err()
                .to_string(),
            "scene.rad:2:1: brightfunc \"skyfunc\": cannot find data file \"other.cal\" \
             (not in the job's bundle)"
        );
    }
}
