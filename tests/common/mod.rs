//! Helpers shared by the end-to-end tests: load a shipped scene, render a
//! view of it through the library, and find Radiance's peer binaries.
#![allow(dead_code)]

use radfarm::pict::PictParams;
use radfarm::raytrace::RenderOptions;
use radfarm::render::{render_frame, render_frame_threads, FrameRays, FrameResult, Renderer};
use radfarm::scene::{load_files, LoadOptions};
use radfarm::view::View;
use std::path::{Path, PathBuf};

mod peer;
#[allow(unused_imports)] // not every test binary compares with Radiance
pub use peer::radiance_bin;

/// The path of a file in the repository.
pub fn repo(rel: &str) -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR")).join(rel)
}

/// Loads scene files (repository paths) into a renderer.
pub fn load(scenes: &[&str], opts: RenderOptions) -> Renderer {
    let paths: Vec<PathBuf> = scenes.iter().map(|s| repo(s)).collect();
    let loaded = load_files(&paths, &LoadOptions::default()).expect("scene loads");
    Renderer::new(loaded.scene, opts).expect("scene builds")
}

/// A view file of the repository, set up.
pub fn view(vf: &str) -> View {
    View::from_file(&repo(vf)).expect("view file")
}

/// Renders a view sequentially at `x` by `y` (fitted to the view) with
/// `-ps ps -pj jitter`.
pub fn render(r: &Renderer, v: &View, x: u32, y: u32, ps: u32, jitter: f64) -> FrameResult {
    render_on(r, v, (x, y), ps, jitter, 0, 1)
}

/// Renders frame `frame` (its number keys the randomness) of a view at
/// `size` (x, y; fitted to the view) with `-ps ps -pj jitter -pt .05` on
/// `threads` threads (1: the sequential render).
pub fn render_on(
    r: &Renderer,
    v: &View,
    size: (u32, u32),
    ps: u32,
    jitter: f64,
    frame: u32,
    threads: usize,
) -> FrameResult {
    let (width, height) = v.fit_resolution(size.0, size.1, 1.0);
    let rays = FrameRays {
        renderer: r,
        view: v,
        width,
        height,
        jitter,
        frame,
    };
    let params = PictParams {
        width,
        height,
        ps,
        pt: 0.05,
    };
    if threads == 1 {
        render_frame(&rays, &params, |_, _, _| {})
    } else {
        render_frame_threads(&rays, &params, threads, &Default::default(), |_| {})
    }
}
