//! Every rpict setting a render client needs besides the scene, as typed
//! data: the shading options (`-d* -s* -l* -av -i -bv`), the ambient
//! parameters (`-a*`), the frames' views (`-v*`, `--views`), the pixel
//! sampling (`-x -y -ps -pt -pj`), the seed and the library path
//! (`RAYPATH`) files are found along. The command line builds it
//! once; local clients take it as it is and a worker receives it in its
//! [`super::JobSetup`], so no worker parses an option word (rpiece's
//! counterpart: every process reading the same options).

use super::FarmError;
use crate::ambient::AmbientParams;
use crate::pict::PictParams;
use crate::raytrace::RenderOptions;
use crate::render::{seeded_frame, Renderer};
use crate::scene::{LoadOptions, RayPath, SceneDescription};
use crate::view::View;
use serde::{Deserialize, Serialize};

/// The settings of one render, shared by every client.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct RenderSettings {
    /// The shading options.
    pub options: RenderOptions,
    /// The ambient parameters (`bounces` 0: no ambient calculation).
    pub ambient: AmbientParams,
    /// One view a frame, each set up ([`View::setup`]).
    pub views: Vec<View>,
    /// rpict's sampling of the picture (`-x`, `-y` fitted to the view).
    pub pict: PictParams,
    /// rpict -pj: pixel jitter.
    pub jitter: f64,
    /// `--seed`: mixed into the frame part of every random key.
    pub seed: u32,
    /// `--skip-unsupported`: leave out primitives of unsupported types.
    pub skip_unsupported: bool,
    /// `--ambient-share`: clients hand the ambient values they make to
    /// each other.
    pub share_ambient: bool,
    /// `--ambient-batch`: records per batch a client sends out while its
    /// pieces render (0: only at the end of each piece).
    pub ambient_batch: usize,
    /// Each thread tests the last blocker of a shadow ray to a source
    /// first (Radiance's shadow cache); it changes no picture, only the
    /// time. The command line turns it off with `RADFARM_SHADOW_CACHE=0`.
    pub shadow_cache: bool,
    /// Where the renderer finds the function, data, picture and font
    /// files the scene names (Radiance's RAYPATH). The command line takes
    /// the environment's; a worker replaces the server's with the path of
    /// its unpacked bundle ([`RayPath::bundled`]) before building its
    /// renderer, so it never reads its own machine's files.
    pub raypath: RayPath,
}

impl Default for RenderSettings {
    /// rpict's defaults, no view and no pixel: fill in `views` and `pict`.
    fn default() -> Self {
        RenderSettings {
            options: RenderOptions::default(),
            ambient: AmbientParams::default(),
            views: Vec::new(),
            pict: PictParams {
                width: 0,
                height: 0,
                ps: 4,
                pt: 0.05,
            },
            jitter: 0.67,
            seed: 0,
            skip_unsupported: false,
            share_ambient: true,
            ambient_batch: 16,
            shadow_cache: true,
            raypath: RayPath::default(),
        }
    }
}

impl RenderSettings {
    /// The renderer of `scene` with these shading options and, when
    /// `-ab` is above 0, its ambient calculation (an empty cache).
    pub fn renderer(&self, scene: SceneDescription) -> Result<Renderer, FarmError> {
        let mut r = Renderer::with_raypath(scene, self.options.clone(), self.raypath.clone())?;
        r.set_ambient(self.ambient.clone());
        r.set_shadow_cache(self.shadow_cache);
        Ok(r)
    }

    /// How the scene is loaded for this render: unsupported types skipped
    /// or not, and `!xform` finding its files along [`Self::raypath`].
    pub fn load_options(&self) -> LoadOptions {
        LoadOptions {
            skip_unsupported: self.skip_unsupported,
            raypath: self.raypath.clone(),
        }
    }

    /// The frame part of the random keys of frame `frame` (`--seed`).
    pub fn keyed_frame(&self, frame: u32) -> u32 {
        seeded_frame(frame, self.seed)
    }

    /// Checks settings received from elsewhere: every view must set up as
    /// `setview` requires. The views are used as received (setting them
    /// up again could move their vectors by a rounding step).
    pub fn check(&self) -> Result<(), FarmError> {
        for (frame, v) in self.views.iter().enumerate() {
            v.clone()
                .setup()
                .map_err(|source| FarmError::View { frame, source })?;
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn settings_travel_exactly() {
        let mut view = View::default();
        view.apply_words("-vp 0.1234567891 2 3 -vd 1 1 0.3 -vh 61.00000001")
            .unwrap();
        view.setup().unwrap();
        let s = RenderSettings {
            views: vec![view],
            seed: 7,
            raypath: RayPath::parse(".:/usr/local/lib/ray:lib"),
            ..RenderSettings::default()
        };
        let bytes = rmp_serde::to_vec(&s).unwrap();
        let back: RenderSettings = rmp_serde::from_slice(&bytes).unwrap();
        assert_eq!(back, s, "every value, bit for bit");
        back.check().unwrap();
    }

    #[test]
    fn a_bad_view_is_refused() {
        let mut s = RenderSettings {
            views: vec![View::default()],
            ..RenderSettings::default()
        };
        s.views[0].vh = -1.0;
        let e = s.check().unwrap_err().to_string();
        assert_eq!(e, "bad view of frame 0: illegal horizontal view size");
    }
}
