//! Light sources smaller than a pixel, drawn in after pixel sampling
//! (rpict's `drawsources` under `-dv`; src/source/draw.rs): a 1 mm lamp of
//! hard.rad seen from 2 m at `-ps 4`, which interpolation alone loses.
//! Its drawn energy is the lamp's image area times its radiance, the
//! drawing is the same whichever piece draws it, and the pixels agree with
//! rpict's (when Radiance's programs are at hand).

mod common;

use radfarm::color::Color;
use radfarm::image::Image;
use radfarm::pict::{
    reconcile, render_bars, render_image, scanbars, Memo, PictParams, PixelSource,
};
use radfarm::raytrace::RenderOptions;
use radfarm::render::{FrameRays, Renderer};
use radfarm::source::small_sources;
use radfarm::view::View;
use std::process::Command;

/// The lamp a little off the view's axis, so that it falls on no pixel's
/// centre, across a pixel boundary and on a base line (at `-ps 4`).
const VIEW: &str = "-vtv -vp 0.13 -2 2.07 -vd 0 1 0.05 -vu 0 0 1 -vh 40 -vv 30";
const OPTS: &str = "-ab 0 -ps 4 -pt .05 -pj 0 -dj 0 -ss 0";
const EMISSION: f64 = 2e7;

fn view() -> View {
    let mut v = View::default();
    v.apply_words(VIEW).unwrap();
    v.setup().unwrap();
    v
}

fn options() -> RenderOptions {
    RenderOptions {
        ss: 0.0,
        ..RenderOptions::default()
    }
}

fn params(v: &View) -> PictParams {
    let (width, height) = v.fit_resolution(64, 64, 1.0);
    PictParams {
        width,
        height,
        ps: 4,
        pt: 0.05,
    }
}

fn rays<'a>(r: &'a Renderer, v: &'a View, p: &PictParams) -> FrameRays<'a> {
    FrameRays {
        renderer: r,
        view: v,
        width: p.width,
        height: p.height,
        jitter: 0.0,
        frame: 0,
    }
}

/// The same rays without the drawing.
struct Undrawn<'a>(&'a FrameRays<'a>);
impl PixelSource for Undrawn<'_> {
    fn trace(&self, x: u32, y: u32) -> Color {
        self.0.trace(x, y)
    }
}

fn total(img: &Image) -> f64 {
    (0..img.height)
        .flat_map(|row| (0..img.width).map(move |x| (x, row)))
        .map(|(x, row)| f64::from(img.get(x, row)[0]))
        .sum()
}

#[test]
fn the_tiny_lamp_is_drawn_with_its_image_area() {
    let r = common::load(&["scenes/hard/hard.rad"], options());
    let v = view();
    let p = params(&v);
    let fr = rays(&r, &v, &p);
    let small = small_sources(&r.sources, &v, p.width, 4);
    assert_eq!(small.len(), 1, "only the lamp is small: {small:?}");
    let area = small[0].poly.area() * f64::from(p.width * p.height);
    assert!(area > 0.0 && area < 0.05, "lamp image {area} pixels");

    let (drawn, _) = render_image(&p, &fr);
    let (undrawn, _) = render_image(&p, &Undrawn(&fr));
    let brightest = |img: &Image| {
        (0..img.height)
            .flat_map(|row| (0..img.width).map(move |x| img.get(x, row)[0]))
            .fold(0.0f32, f32::max)
    };
    assert!(brightest(&undrawn) < 1e3, "sampling alone misses the lamp");
    let added = total(&drawn) - total(&undrawn);
    let want = EMISSION * area;
    eprintln!("lamp: {area:.5} pixels, drawn energy {added:.4e}, expected {want:.4e}");
    assert!((added / want - 1.0).abs() < 0.01, "{added} vs {want}");
}

#[test]
fn pieces_draw_the_lamp_as_the_sequential_render_does() {
    let r = common::load(&["scenes/hard/hard.rad"], options());
    let v = view();
    let p = params(&v);
    let fr = rays(&r, &v, &p);
    // The lamp's image crosses a base line, shared by two pieces.
    let small = small_sources(&r.sources, &v, p.width, 4);
    let ys: Vec<f64> = small[0].poly.verts().iter().map(|q| q[1]).collect();
    let row = |y: f64| (y * f64::from(p.height)) as u32;
    let lo = row(ys.iter().copied().fold(1.0, f64::min));
    let hi = row(ys.iter().copied().fold(0.0, f64::max));
    let bottoms: Vec<u32> = scanbars(&p).iter().map(|b| b.bottom).collect();
    assert!(
        bottoms.iter().any(|y| (lo..=hi).contains(y)),
        "lamp rows {lo}..={hi}"
    );
    let (whole, _) = render_image(&p, &fr);
    // Every bar its own piece, bottom first: all but the top one speculate
    // and are reconciled when the line above arrives.
    let n = scanbars(&p).len();
    let mut memo = Memo::new();
    let spec: Vec<_> = (1..n)
        .rev()
        .map(|b| render_bars(&p, b..b + 1, None, &fr, &mut memo))
        .collect();
    let mut img = Image::new(p.width as usize, p.height as usize);
    let mut above = render_bars(&p, 0..1, None, &fr, &mut memo);
    above.paste(&mut img);
    for s in spec.iter().rev() {
        let out = reconcile(&p, s, &above.bottom, &fr, &mut memo).output;
        out.paste(&mut img);
        above = out;
    }
    assert!(
        img.pixels == whole.pixels,
        "pieces differ from the sequential image"
    );
}

#[test]
fn the_tiny_lamp_matches_rpict() {
    let Some(bin) = common::radiance_bin() else {
        return;
    };
    let work = common::repo("target/test-pict-sources");
    std::fs::create_dir_all(&work).unwrap();
    let lib = bin.parent().unwrap().join("lib");
    let run = |prog: &str, args: &[&str], out: &std::path::Path| {
        let o = Command::new(bin.join(prog))
            .args(args)
            .current_dir(common::repo("scenes/hard"))
            .env("RAYPATH", format!(".:{}", lib.display()))
            .output()
            .unwrap();
        assert!(
            o.status.success(),
            "{prog}: {}",
            String::from_utf8_lossy(&o.stderr)
        );
        std::fs::write(out, o.stdout).unwrap();
    };
    let oct = work.join("hard.oct");
    run("oconv", &["hard.rad"], &oct);
    let v = view();
    let p = params(&v);
    let (w, h) = (p.width.to_string(), p.height.to_string());
    let mut args: Vec<&str> = OPTS.split(' ').chain(VIEW.split(' ')).collect();
    args.extend(["-x", &w, "-y", &h, oct.to_str().unwrap()]);
    let pic = work.join("rpict.hdr");
    run("rpict", &args, &pic);
    let (theirs, _) = radfarm::image::read_hdr_file(&pic).unwrap();

    let r = common::load(&["scenes/hard/hard.rad"], options());
    let (ours, _) = render_image(&p, &rays(&r, &v, &p));
    assert_eq!((theirs.width, theirs.height), (ours.width, ours.height));
    // The lamp's pixels: where either image is far above the background.
    let (mut lamp, mut sum_a, mut sum_b) = (0, 0.0, 0.0);
    for row in 0..ours.height {
        for x in 0..ours.width {
            let (a, b) = (ours.get(x, row)[0], theirs.get(x, row)[0]);
            if a.max(b) > 1e3 {
                lamp += 1;
                (sum_a, sum_b) = (sum_a + f64::from(a), sum_b + f64::from(b));
                // rpict's picture holds 8-bit mantissas: 1% is its precision.
                assert!(
                    (a / b - 1.0).abs() < 0.01,
                    "pixel {x},{row}: ours {a}, rpict {b}"
                );
            }
        }
    }
    eprintln!("lamp pixels: {lamp}, energy ours {sum_a:.4e}, rpict {sum_b:.4e}");
    assert!(lamp >= 1, "rpict drew the lamp");
    assert!(
        (sum_a / sum_b - 1.0).abs() < 0.01,
        "lamp energy: ours {sum_a}, rpict {sum_b}"
    );
}
