//! The job's setup as a worker receives it (issue 7): the scene bundle, the
//! shading options in rpict's words, the frames' views, rpict's sampling
//! settings. The actors crate carries it as an opaque blob; this module
//! fills it on the server and turns it back into a [`FarmRenderer`] on the
//! worker. rpiece's counterpart is every process reading the same files
//! and options from the shared file system.
//!
//! Nothing in a setup names a file outside the bundle: options that take
//! a path (`-af`, `-aE`, `-aI`, `--views`) are resolved on the server or
//! refused there.

use super::args::RenderArgs;
use super::run::{render_options, RenderError};
use crate::bundle::Bundle;
use crate::farm::FarmRenderer;
use crate::pict::PictParams;
use crate::render::Renderer;
use crate::scene::{self, CommandPolicy, LoadOptions};
use crate::view::View;
use clap::Parser;
use serde::{Deserialize, Serialize};
use std::path::Path;
use std::sync::Arc;

/// What a worker needs to render the job's pieces.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct JobSetup {
    /// [`Bundle::to_bytes`] of the expanded scene and its data files.
    #[serde(with = "serde_bytes_vec")]
    pub bundle: Vec<u8>,
    /// The shading and ambient options, as `render` option words.
    pub words: Vec<String>,
    /// The frames' views, in rpict's option words (one string a frame).
    pub views: Vec<String>,
    /// rpict's sampling settings.
    pub params: PictParams,
    /// rpict -pj.
    pub jitter: f64,
    /// Whether clients share ambient values.
    pub share_ambient: bool,
    /// Leave out unsupported primitives instead of failing.
    pub skip_unsupported: bool,
    /// Ambient records per batch sent while pieces render (`--ambient-batch`).
    pub ambient_batch: usize,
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

/// The options a worker's renderer takes from the command line, in
/// `render`'s long spelling, with their values.
fn option_words(args: &RenderArgs) -> Vec<String> {
    let on = |s: super::args::Switch| if s.on() { "on" } else { "off" };
    let mut w: Vec<String> = Vec::new();
    let mut put = |k: &str, v: String| {
        w.push(format!("--{k}={v}"));
    };
    put("dj", args.dj.to_string());
    put("ds", args.ds.to_string());
    put("dt", args.dt.to_string());
    put("dc", args.dc.to_string());
    put("dr", args.dr.to_string());
    put("dp", args.dp.to_string());
    put("dv", on(args.dv).into());
    put("irradiance", on(args.irradiance).into());
    put("bv", on(args.bv).into());
    put("st", args.st.to_string());
    put("ss", args.ss.to_string());
    put("lr", args.lr.to_string());
    put("lw", args.lw.to_string());
    put("ab", args.ab.to_string());
    put("aa", args.aa.to_string());
    put("ar", args.ar.to_string());
    put("ad", args.ad.to_string());
    put("as", args.r#as.to_string());
    put("aw", args.aw.to_string());
    put("seed", args.seed.to_string());
    w.push("--av".into());
    w.extend(args.av.iter().map(|v| v.to_string()));
    w
}

impl JobSetup {
    /// The setup of this run, on the server.
    pub fn new(
        args: &RenderArgs,
        ambient_list: &[String],
        views: &[View],
        params: PictParams,
    ) -> Result<JobSetup, RenderError> {
        if args.af.is_some() {
            return Err(RenderError::Usage(
                "-af with --listen is not supported: each worker has its own cache".into(),
            ));
        }
        if !ambient_list.is_empty() {
            return Err(RenderError::Usage(
                "-ae/-ai/-aE/-aI with --listen are not supported yet".into(),
            ));
        }
        let load = LoadOptions {
            skip_unsupported: args.skip_unsupported,
        };
        let bundle = Bundle::from_scene_with(&args.scenes, &load)
            .map_err(|e| RenderError::Usage(format!("cannot bundle the scene: {e}")))?;
        Ok(JobSetup {
            bundle: bundle.to_bytes(),
            words: option_words(args),
            views: views.iter().map(|v| v.to_string()).collect(),
            params,
            jitter: args.pj,
            share_ambient: args.farm.ambient_share.on(),
            skip_unsupported: args.skip_unsupported,
            ambient_batch: args.farm.ambient_batch,
        })
    }

    /// MessagePack of the setup.
    pub fn to_bytes(&self) -> Vec<u8> {
        rmp_serde::to_vec(self).expect("a job setup encodes")
    }

    /// Decodes a setup a server sent.
    pub fn from_bytes(bytes: &[u8]) -> Result<JobSetup, String> {
        rmp_serde::from_slice(bytes).map_err(|e| format!("undecodable job setup: {e}"))
    }

    /// On a worker: unpacks the bundle into `cache`, loads the scene
    /// (running no command) and builds the client's renderer.
    pub fn renderer(&self, cache: &Path) -> Result<Arc<FarmRenderer>, String> {
        let bundle = Bundle::from_bytes(&self.bundle).map_err(|e| e.to_string())?;
        let scene_file = bundle.unpack(cache).map_err(|e| e.to_string())?;
        let mut argv = vec!["render".to_string(), scene_file.display().to_string()];
        argv.extend(self.words.iter().cloned());
        let args = RenderArgs::try_parse_from(&argv).map_err(|e| format!("bad options: {e}"))?;
        let opts = LoadOptions {
            skip_unsupported: self.skip_unsupported,
        };
        let text = std::fs::read_to_string(&scene_file)
            .map_err(|e| format!("cannot read \"{}\": {e}", scene_file.display()))?;
        let name = scene_file.to_string_lossy();
        let loaded = scene::parse_str_with(&text, &name, &opts, CommandPolicy::Refuse)
            .map_err(|e| e.to_string())?;
        let mut renderer = Renderer::new(
            loaded.scene,
            render_options(&args).map_err(|e| e.to_string())?,
        )
        .map_err(|e| e.to_string())?;
        if args.ab > 0 {
            let p = super::ambient::params(&args, &[]).map_err(|e| e.to_string())?;
            renderer.set_ambient(p);
        }
        let mut views = Vec::new();
        for words in &self.views {
            let mut v = View::default();
            v.apply_words(words)
                .and_then(|_| v.setup())
                .map_err(|e| format!("bad view \"{words}\": {e}"))?;
            views.push(v);
        }
        let mut farm = FarmRenderer::new(Arc::new(renderer), views, self.params, self.jitter);
        farm.live_batch = self.ambient_batch;
        if self.share_ambient && args.ab > 0 {
            farm.share_ambient();
        }
        Ok(Arc::new(farm))
    }
}
