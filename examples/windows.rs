//! Primary rays traced when the image is cut into windows, each rendered as
//! its own small rpict image (`pict::windows` + `pict::render_window`, one
//! memo per window as one client per window would have): DESIGN.md section
//! 3, fact 2. Run by bench/windows.sh:
//!
//!   cargo run --example windows -- [scene.rad view.vf] [-x 512 -y 512 -ps 4 -pt .05]
//!
//! Prints, per window count, the primary rays, their ratio to the
//! sequential render's and the time taken.

use radfarm::pict::{render_image, render_window, windows, Memo, PictParams};
use radfarm::raytrace::RenderOptions;
use radfarm::render::{FrameRays, Renderer};
use radfarm::scene::{load_files, LoadOptions};
use radfarm::view::View;
use std::path::{Path, PathBuf};
use std::time::Instant;

struct Args {
    scene: PathBuf,
    view: PathBuf,
    x: u32,
    y: u32,
    ps: u32,
    pt: f64,
}

fn args() -> Args {
    let root = Path::new(env!("CARGO_MANIFEST_DIR"));
    let mut a = Args {
        scene: root.join("scenes/conference/conference.rad"),
        view: root.join("scenes/conference/overview.vf"),
        x: 512,
        y: 512,
        ps: 4,
        pt: 0.05,
    };
    let argv: Vec<String> = std::env::args().skip(1).collect();
    let mut files = Vec::new();
    let mut i = 0;
    while i < argv.len() {
        let val = || argv.get(i + 1).expect("option value").as_str();
        match argv[i].as_str() {
            "-x" => a.x = val().parse().expect("-x"),
            "-y" => a.y = val().parse().expect("-y"),
            "-ps" => a.ps = val().parse().expect("-ps"),
            "-pt" => a.pt = val().parse().expect("-pt"),
            f => {
                files.push(PathBuf::from(f));
                i += 1;
                continue;
            }
        }
        i += 2;
    }
    if let [scene, view] = &files[..] {
        (a.scene, a.view) = (scene.clone(), view.clone());
    }
    a
}

fn main() {
    let a = args();
    let loaded = load_files(&[&a.scene], &LoadOptions::default()).expect("scene loads");
    let opts = RenderOptions {
        ss: 0.0,
        ..RenderOptions::default()
    };
    let renderer = Renderer::new(loaded.scene, opts).expect("scene builds");
    let view = View::from_file(&a.view).expect("view file");
    let (width, height) = view.fit_resolution(a.x, a.y, 1.0);
    let rays = FrameRays {
        renderer: &renderer,
        view: &view,
        width,
        height,
        jitter: 0.0,
        frame: 0,
    };
    let p = PictParams {
        width,
        height,
        ps: a.ps,
        pt: a.pt,
    };
    let t = Instant::now();
    let (_, seq) = render_image(&p, &rays);
    println!(
        "{} {} at {width}x{height} -ab 0 -ps {} -pt {} -pj 0: sequential {} primary rays \
         ({} pixels, {:.1} s)",
        a.scene.display(),
        a.view.display(),
        a.ps,
        a.pt,
        seq.traced,
        seq.pixels,
        t.elapsed().as_secs_f64()
    );
    println!(
        "{:>8} {:>12} {:>8} {:>9}",
        "windows", "primary", "ratio", "time_s"
    );
    for count in [1, 4, 16, 64, 256, 1024] {
        let Some(rects) = windows(&p, count) else {
            println!("{count:>8} {:>12}", "(too many)");
            continue;
        };
        let t = Instant::now();
        let traced: u64 = rects
            .iter()
            .map(|w| render_window(&p, *w, &rays, &mut Memo::new()).traced)
            .sum();
        println!(
            "{count:>8} {traced:>12} {:>8.3} {:>9.1}",
            traced as f64 / seq.traced as f64,
            t.elapsed().as_secs_f64()
        );
    }
}
