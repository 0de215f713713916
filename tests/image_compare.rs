//! Box reduction and picture comparison against figures worked by hand.

use proptest::prelude::*;
use radfarm::image::compare::{box_reduce, compare, reduced_size};
use radfarm::image::Image;

/// A picture of grey pixels (luminance 179 x value).
fn grey(w: usize, h: usize, values: &[f32]) -> Image {
    Image {
        width: w,
        height: h,
        pixels: values.iter().map(|&v| [v; 3]).collect(),
    }
}

fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-6 * b.abs().max(1.0)
}

#[test]
fn box_reduce_averages_whole_and_partial_pixels() {
    let img = grey(4, 2, &[1.0, 3.0, 5.0, 7.0, 3.0, 5.0, 7.0, 9.0]);
    let out = box_reduce(&img, 2, 1);
    assert_eq!(out.pixels, vec![[3.0; 3], [7.0; 3]]);
    // 3 -> 2: each output pixel is 1.5 input pixels wide.
    let out = box_reduce(&grey(3, 1, &[1.0, 4.0, 7.0]), 2, 1);
    let v: Vec<f32> = out.pixels.iter().map(|p| p[0]).collect();
    assert!(
        (v[0] - 2.0).abs() < 1e-6 && (v[1] - 6.0).abs() < 1e-6,
        "{v:?}"
    );
    // Channels are kept apart.
    let mut c = Image::new(2, 1);
    c.pixels = vec![[1.0, 0.0, 0.0], [0.0, 0.0, 1.0]];
    assert_eq!(box_reduce(&c, 1, 1).pixels, vec![[0.5, 0.0, 0.5]]);
    assert_eq!(box_reduce(&c, 0, 1).pixels.len(), 0);
}

proptest! {
    #[test]
    fn box_reduce_keeps_the_mean(w in 1usize..40, h in 1usize..40, ow in 1usize..40, oh in 1usize..40, seed in 0u32..1000) {
        let values: Vec<f32> = (0..w * h).map(|i| (((i as u32).wrapping_mul(2654435761) ^ seed) % 1000) as f32).collect();
        let img = grey(w, h, &values);
        let out = box_reduce(&img, ow, oh);
        let mean = |im: &Image| im.pixels.iter().map(|p| f64::from(p[0])).sum::<f64>() / im.pixels.len() as f64;
        prop_assert!((mean(&img) - mean(&out)).abs() < 1e-3 * mean(&img).max(1.0));
    }
}

#[test]
fn reduced_size_fits_and_keeps_aspect() {
    assert_eq!(reduced_size(512, 256, 128), (128, 64));
    assert_eq!(reduced_size(300, 1000, 128), (38, 128));
    assert_eq!(reduced_size(100, 50, 128), (100, 50));
    assert_eq!(reduced_size(5000, 1, 128), (128, 1));
}

#[test]
fn figures_match_the_hand_computation() {
    let b = grey(2, 2, &[1.0, 1.0, 1.0, 1.0]);
    let a = grey(2, 2, &[1.0, 1.0, 1.1, 0.5]);
    let c = compare(&a, &b, None).unwrap();
    let l = 179.0;
    assert_eq!(c.pixels, 4);
    assert!(close(c.mean_ref, l) && close(c.mean_test, 0.9 * l), "{c:?}");
    assert!(close(c.bias, -0.1));
    assert!((c.rel_rmse - 0.065f64.sqrt()).abs() < 1e-6);
    // r = |a-b| / ((a+b)/2): 0, 0, 0.1/1.05, 0.5/0.75.
    let r = [0.0, 0.0, 0.1 / 1.05, 0.5 / 0.75];
    assert!((c.mean_rel_error - r.iter().sum::<f64>() / 4.0).abs() < 1e-6);
    let rms = (r.iter().map(|v| v * v).sum::<f64>() / 4.0).sqrt();
    assert!((c.rms_rel_error - rms).abs() < 1e-6);
    assert!((c.max_error - 2.0 / 3.0).abs() < 1e-6);
    assert!((c.max_abs_error - 0.5 * l).abs() < 1e-3);
    assert_eq!(c.frac_over_10pct, 0.25);
}

#[test]
fn black_pixels_are_counted_but_never_divide_by_zero() {
    // Mean reference 1 (grey units), so the floor is 0.01 x 179.
    let b = grey(2, 1, &[0.0, 2.0]);
    let a = grey(2, 1, &[0.5, 2.0]);
    let c = compare(&a, &b, None).unwrap();
    assert!((c.max_error - 2.0).abs() < 1e-6, "{c:?}"); // 0.5 / 0.25
    assert!((c.frac_over_10pct - 0.5).abs() < 1e-12);
    let same = compare(&b, &b, None).unwrap();
    assert_eq!(
        (
            same.rel_rmse,
            same.mean_rel_error,
            same.max_error,
            same.bias
        ),
        (0.0, 0.0, 0.0, 0.0)
    );
    let black = grey(2, 1, &[0.0, 0.0]);
    let c = compare(&black, &black, None).unwrap();
    assert_eq!((c.rel_rmse, c.bias, c.mean_rel_error), (0.0, 0.0, 0.0));
    let c = compare(&a, &black, None).unwrap();
    assert!(c.rel_rmse.is_infinite() && c.bias.is_infinite());
}

#[test]
fn reduction_averages_away_pixel_noise() {
    let b = grey(4, 4, &[1.0; 16]);
    let checker: Vec<f32> = (0..16)
        .map(|i| if (i % 4 + i / 4) % 2 == 0 { 0.5 } else { 1.5 })
        .collect();
    let a = grey(4, 4, &checker);
    assert!((compare(&a, &b, None).unwrap().rel_rmse - 0.5).abs() < 1e-6);
    let reduced = compare(&a, &b, Some(2)).unwrap();
    assert_eq!(reduced.pixels, 4);
    assert!(reduced.rel_rmse < 1e-6, "{reduced:?}");
}

#[test]
fn different_sizes_are_an_error() {
    let err = compare(&Image::new(3, 2), &Image::new(2, 3), None).unwrap_err();
    assert_eq!(err.to_string(), "pictures differ in size: 3x2 and 2x3");
}

#[test]
fn sizes_that_reduce_alike_compare() {
    let b = grey(2, 2, &[1.0; 4]);
    let c = compare(&grey(4, 4, &[1.0; 16]), &b, Some(2)).unwrap();
    assert_eq!(c.pixels, 4);
    assert!(c.rel_rmse < 1e-6, "{c:?}");
    let err = compare(&grey(4, 2, &[1.0; 8]), &b, Some(2)).unwrap_err();
    assert_eq!(err.to_string(), "pictures differ in size: 4x2 and 2x2");
}
