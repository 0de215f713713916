//! Unit tests of window renders: a window is its own small image, and
//! windows cost rays (DESIGN.md section 3, fact 2).

use super::tests::{params, Scene};
use super::*;
use crate::image::Image;

#[test]
fn whole_image_window_is_the_sequential_render() {
    for ps in [1, 3, 4, 8] {
        let p = params(61, 47, ps);
        let src = Scene {
            width: 61,
            height: 47,
        };
        let (seq, stats) = render_image(&p, &src);
        let window = Rect {
            x0: 0,
            y0: 0,
            width: 61,
            height: 47,
        };
        let win = render_window(&p, window, &src, &mut Memo::new());
        let mut image = Image::new(61, 47);
        assert_eq!(win.paste(&mut image), 0);
        assert_eq!(image, seq, "-ps {ps}");
        assert_eq!(win.traced, stats.traced);
    }
}

#[test]
fn tiled_windows_trace_more_than_the_sequential_render() {
    for ps in [2, 4, 6] {
        let (w, h) = (120, 90);
        let p = params(w, h, ps);
        let src = Scene {
            width: w,
            height: h,
        };
        let (_, stats) = render_image(&p, &src);
        let mut image = Image::new(w as usize, h as usize);
        let mut memo = Memo::new();
        let mut traced = 0;
        for (i, j) in (0..4).flat_map(|i| (0..4).map(move |j| (i, j))) {
            let window = Rect {
                x0: i * w / 4,
                y0: j * h / 4,
                width: (i + 1) * w / 4 - i * w / 4,
                height: (j + 1) * h / 4 - j * h / 4,
            };
            let out = render_window(&p, window, &src, &mut memo);
            assert_eq!(out.traced as usize, out.samples.len());
            traced += out.traced;
            out.paste(&mut image);
        }
        assert_eq!(traced, memo.traced());
        assert!(
            traced >= stats.traced,
            "-ps {ps}: {traced} < {}",
            stats.traced
        );
        // Every pixel written: no tile left black (the scene is never 0).
        assert!(image.pixels.iter().all(|c| c[0] > 0.0));
    }
}

#[test]
fn windows_tile_the_image_and_are_near_square() {
    for (w, h) in [(300, 200), (512, 512), (97, 41), (1, 1)] {
        let p = params(w, h, 4);
        for count in [1, 2, 4, 8, 16, 64, 256, 1024] {
            let Some(tiles) = windows(&p, count) else {
                assert!(count > w * h, "{w}x{h} in {count}");
                continue;
            };
            assert_eq!(tiles.len(), count as usize);
            let mut hits = vec![0u8; (w * h) as usize];
            for t in &tiles {
                assert!(t.width > 0 && t.height > 0);
                for (x, y) in (t.x0..t.x0 + t.width)
                    .flat_map(|x| (t.y0..t.y0 + t.height).map(move |y| (x, y)))
                {
                    hits[(y * w + x) as usize] += 1;
                }
            }
            assert!(
                hits.iter().all(|&n| n == 1),
                "{w}x{h} in {count}: not a tiling"
            );
        }
    }
    let t = windows(&params(512, 512, 4), 256).unwrap();
    assert_eq!(
        (t[0].width, t[0].height, t[0].x0, t[0].y0),
        (32, 32, 0, 480)
    );
    let t = windows(&params(300, 200, 4), 6).unwrap();
    assert_eq!((t[0].width, t[0].height), (100, 100));
}

#[test]
fn window_counts_are_measured_not_hidden() {
    // Primary rays for 1 to 1024 windows (DESIGN.md section 3, fact 2):
    // restarting the pattern in every window costs rays, more the more
    // windows there are.
    let (w, h) = (256, 192);
    let p = params(w, h, 4);
    let src = Scene {
        width: w,
        height: h,
    };
    let seq = render_image(&p, &src).1.traced;
    let mut counts = Vec::new();
    for count in [1, 4, 16, 64, 256, 1024] {
        let mut memo = Memo::new();
        let mut image = Image::new(w as usize, h as usize);
        for window in windows(&p, count).unwrap() {
            render_window(&p, window, &src, &mut memo).paste(&mut image);
        }
        assert!(
            image.pixels.iter().all(|c| c[0] > 0.0),
            "{count} windows left a hole"
        );
        counts.push((count, memo.traced()));
    }
    eprintln!("sequential {seq} rays; windows: {counts:?}");
    assert_eq!(counts[0].1, seq);
    assert!(counts.windows(2).all(|c| c[1].1 >= c[0].1), "{counts:?}");
}

/// The scene moved so that (dx, dy) is its origin.
struct Shifted<'a>(&'a Scene, u32, u32);
impl PixelSource for Shifted<'_> {
    fn trace(&self, x: u32, y: u32) -> Color {
        self.0.trace(x + self.1, y + self.2)
    }
}

#[test]
fn a_window_is_its_own_small_image() {
    let p = params(90, 70, 3);
    let src = Scene {
        width: 90,
        height: 70,
    };
    let window = Rect {
        x0: 17,
        y0: 9,
        width: 41,
        height: 33,
    };
    let out = render_window(&p, window, &src, &mut Memo::new());
    let small = params(41, 33, 3);
    let (image, stats) = render_image(&small, &Shifted(&src, 17, 9));
    assert_eq!(out.traced, stats.traced);
    let rgb: Vec<[f32; 3]> = out
        .pixels
        .iter()
        .map(|c| [c.x as f32, c.y as f32, c.z as f32])
        .collect();
    assert_eq!(rgb, image.pixels);
    assert!(out
        .samples
        .iter()
        .all(|&(x, y)| (17..58).contains(&x) && (9..42).contains(&y)));
}
