//! Pictures as data: the two dimensions Radiance's `getpict` makes (y
//! then x, the shorter side 0 to 1 in units of the pixel aspect), the
//! pixels on the grid points, every scanline order read the same, and the
//! errors for files that are not pictures (XYZE ones among them).

use super::peer_tests::write_pict;
use super::*;

/// A 3 by 2 picture from `write_pict`, with these header lines.
fn three_by_two(dir: &std::path::Path, header: &str) -> std::path::PathBuf {
    let p = dir.join("p.hdr");
    write_pict(&p, header, "-Y 2 +X 3", 3, 2);
    p
}

/// Pixel (x, y) of `write_pict`: red mantissa 40 + 13x + 7y, green
/// 200 - 9y, exponent 129 (a factor 1/128); linear in x and y, so
/// bilinear interpolation between pixels is exact.
fn red(x: f64, y: f64) -> f64 {
    (40.0 + 13.0 * x + 7.0 * y + 0.5) / 128.0
}

fn near(got: f64, want: f64) {
    assert!((got - want).abs() <= 1e-12 * want.abs(), "{got} vs {want}");
}

fn regular(d: &Dim) -> (f32, f32, usize) {
    match d {
        Dim::Regular { org, siz, ne } => (*org, *siz, *ne),
        other => panic!("{other:?}"),
    }
}

#[test]
fn a_wide_picture_is_y_then_x_with_height_one() {
    let dir = tempfile::tempdir().unwrap();
    let pic = read_pict(&three_by_two(dir.path(), "")).unwrap();
    let dims = pic.channels[0].dims();
    assert_eq!(regular(&dims[0]), (0.0, 1.0, 2));
    assert_eq!(regular(&dims[1]), (0.0, 1.5, 3));
    assert_eq!(pic.size(), (1.5, 1.0));
    // Pixels on the grid points (columns 0.75 apart), y from the bottom.
    assert_eq!(pic.value(0, 0.0, 0.0), red(0.0, 0.0));
    assert_eq!(pic.value(0, 1.5, 0.0), red(2.0, 0.0));
    assert_eq!(pic.value(0, 0.0, 1.0), red(0.0, 1.0));
    assert_eq!(pic.value(1, 0.75, 1.0), (200.0 - 9.0 + 0.5) / 128.0);
    // Between them, bilinear.
    near(pic.value(0, 0.375, 0.5), red(0.5, 0.5));
    near(pic.channels[0].value(&[0.25, 1.2]), red(1.6, 0.25));
}

#[test]
fn the_pixel_aspect_stretches_y() {
    let dir = tempfile::tempdir().unwrap();
    // 3 <= 2 * 2: height 2 * 2 / 3 in units of the width, which is 1.
    let pic = read_pict(&three_by_two(dir.path(), "PIXASPECT=2\n")).unwrap();
    let dims = pic.channels[0].dims();
    assert_eq!(regular(&dims[0]), (0.0, (4.0f64 / 3.0) as f32, 2));
    assert_eq!(regular(&dims[1]), (0.0, 1.0, 3));
    // Two lines multiply; a garbled one is C's atof, 0: no picture.
    let p = three_by_two(dir.path(), "PIXASPECT=0.5\nPIXASPECT= 3\n");
    let pic = read_pict(&p).unwrap();
    assert_eq!(
        regular(&pic.channels[0].dims()[1]).1,
        (3.0f64 / 2.0 / 1.5) as f32
    );
    let p = three_by_two(dir.path(), "PIXASPECT=wide\n");
    assert_eq!(
        read_pict(&p).unwrap_err().to_string(),
        format!(
            "\"{}\" is not a picture Radiance can read as data: pixel aspect 0 in its header",
            p.display()
        )
    );
}

#[test]
fn every_scanline_order_gives_the_same_arrays() {
    let dir = tempfile::tempdir().unwrap();
    let mut seen = Vec::new();
    for res in ["-Y 3 +X 5", "-Y 3 -X 5", "+Y 3 +X 5", "+Y 3 -X 5"]
        .into_iter()
        .chain(["+X 5 +Y 3", "+X 5 -Y 3", "-X 5 +Y 3", "-X 5 -Y 3"])
    {
        let p = dir.path().join("o.pic");
        write_pict(&p, "", res, 5, 3);
        seen.push(read_pict(&p).unwrap());
    }
    assert!(seen.iter().all(|p| *p == seen[0]));
    let (w, h) = seen[0].size();
    assert_eq!((w, h), (f64::from((5.0f64 / 3.0) as f32), 1.0));
    assert_eq!(seen[0].value(0, 0.0, 0.0), red(0.0, 0.0));
    assert_eq!(seen[0].value(0, w, h), red(4.0, 2.0));
    assert_eq!(seen[0].value(0, 0.0, h), red(0.0, 2.0));
}

#[test]
fn what_is_not_a_picture() {
    let dir = tempfile::tempdir().unwrap();
    let named = |p: &std::path::Path, why: &str| {
        format!(
            "\"{}\" is not a picture Radiance can read as data: {why}",
            p.display()
        )
    };
    let p = dir.path().join("d.dat");
    std::fs::write(&p, "1 0 1 2 3 4\n").unwrap();
    assert_eq!(
        read_pict(&p).unwrap_err().to_string(),
        named(&p, "not a Radiance picture: no #? line at the start")
    );
    // Radiance 6 reads only RGBE pictures as data.
    let p = dir.path().join("f.hdr");
    write_pict(&p, "FORMAT=32-bit_rle_xyze\n", "-Y 2 +X 2", 2, 2);
    assert_eq!(
        read_pict(&p).unwrap_err().to_string(),
        named(
            &p,
            "its format is \"32-bit_rle_xyze\"; Radiance reads only 32-bit_rle_rgbe as data"
        )
    );
    let p = dir.path().join("t.hdr");
    write_pict(&p, "", "-Y 1 +X 4", 4, 1);
    assert_eq!(
        read_pict(&p).unwrap_err().to_string(),
        named(&p, "4x1 pixels; data needs at least 2 each way")
    );
    let p = dir.path().join("none.hdr");
    assert_eq!(
        read_pict(&p).unwrap_err().to_string(),
        format!(
            "cannot read \"{}\": No such file or directory (os error 2)",
            p.display()
        )
    );
}
