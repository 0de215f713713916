//! EXR and PNG output reopened with the `exr` and `image` readers, the
//! exposure conventions, and choosing the format by extension.

use std::path::Path;

use radfarm::image::{auto_exposure, parse_exposure, write_by_extension, Image, ImageError};

fn gradient(w: usize, h: usize) -> Image {
    let mut img = Image::new(w, h);
    for row in 0..h {
        for x in 0..w {
            img.set(
                x,
                row,
                [x as f32 * 0.5, row as f32 * 1e4, 1e-7 * (x + row) as f32],
            );
        }
    }
    img
}

#[test]
fn exr_keeps_every_f32_value() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("g.EXR");
    let img = gradient(13, 7);
    write_by_extension(&path, &img, &[], None).unwrap();
    let read = exr::prelude::read_first_rgba_layer_from_file(
        &path,
        |res, _| vec![[0f32; 3]; res.width() * res.height()],
        move |px: &mut Vec<[f32; 3]>, pos, (r, g, b, _a): (f32, f32, f32, f32)| {
            px[pos.y() * 13 + pos.x()] = [r, g, b];
        },
    )
    .unwrap();
    let size = read.layer_data.size;
    assert_eq!((size.width(), size.height()), (13, 7));
    assert_eq!(read.layer_data.channel_data.pixels, img.pixels);
}

#[test]
fn png_is_srgb_with_the_given_exposure() {
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("t.png");
    let mut img = Image::new(4, 2);
    img.pixels = vec![
        [0.0, 0.25, 0.5],
        [1.0, 2.0, 0.001],
        [0.0005, 0.0, 0.0],
        [f32::NAN, -1.0, 0.125],
        [0.5; 3],
        [0.5; 3],
        [0.5; 3],
        [0.5; 3],
    ];
    write_by_extension(&path, &img, &[], Some(2.0)).unwrap();
    let png = image::open(&path).unwrap().to_rgb8();
    assert_eq!(png.dimensions(), (4, 2));
    // sRGB of 2x: 0 -> 0, 0.5 -> 188, 1 -> 255, 0.002 -> 12.92*0.002*255 = 6.6 -> 7,
    // 0.001 -> 3.3 -> 3, 0.25 -> 137, clipped above 1, NaN and negatives black.
    assert_eq!(png.get_pixel(0, 0).0, [0, 188, 255]);
    assert_eq!(png.get_pixel(1, 0).0, [255, 255, 7]);
    assert_eq!(png.get_pixel(2, 0).0, [3, 0, 0]);
    assert_eq!(png.get_pixel(3, 0).0, [0, 0, 137]);
    assert_eq!(png.get_pixel(2, 1).0, [255, 255, 255]);
}

#[test]
fn automatic_exposure_maps_the_log_average_to_grey() {
    // Half the pixels at brightness 2, half at 8 (black ones are ignored):
    // the geometric mean is 4, so the multiplier is 0.18 / 4.
    let mut img = Image::new(3, 2);
    img.pixels = vec![[2.0; 3], [8.0; 3], [0.0; 3], [2.0; 3], [8.0; 3], [0.0; 3]];
    assert!((auto_exposure(&img) - 0.18 / 4.0).abs() < 1e-12);
    assert_eq!(auto_exposure(&Image::new(2, 2)), 1.0);
    let dir = tempfile::tempdir().unwrap();
    let path = dir.path().join("auto.png");
    let mut grey = Image::new(2, 2);
    grey.pixels = vec![[37.0; 3]; 4];
    write_by_extension(&path, &grey, &[], None).unwrap();
    // 0.18 in sRGB is 0.4614 -> 118.
    assert_eq!(
        image::open(&path).unwrap().to_rgb8().get_pixel(1, 1).0,
        [118; 3]
    );
}

#[test]
fn exposure_follows_radiance_conventions() {
    assert_eq!(parse_exposure("+2").unwrap(), 4.0);
    assert_eq!(parse_exposure("-1").unwrap(), 0.5);
    assert_eq!(parse_exposure("4").unwrap(), 4.0);
    assert_eq!(parse_exposure("0.25").unwrap(), 0.25);
    for bad in ["0", "x", "", "-inf"] {
        assert_eq!(
            parse_exposure(bad).unwrap_err().to_string(),
            format!("bad exposure \"{bad}\": give a multiplier (4) or f-stops (+2, -1.5)")
        );
    }
}

#[test]
fn the_extension_picks_the_format() {
    let dir = tempfile::tempdir().unwrap();
    let img = gradient(9, 3);
    for name in ["a.hdr", "b.pic", "c.HDR"] {
        let path = dir.path().join(name);
        write_by_extension(&path, &img, &["VIEW= -vtv".into()], None).unwrap();
        let (back, header) = radfarm::image::read_hdr_file(&path).unwrap();
        assert_eq!((back.width, back.height), (9, 3));
        assert!(header.lines.contains(&"VIEW= -vtv".to_string()));
    }
    let err = write_by_extension(&dir.path().join("x.tiff"), &img, &[], None).unwrap_err();
    let shown = dir.path().join("x.tiff").display().to_string();
    assert_eq!(
        err.to_string(),
        format!("cannot tell the picture format of \"{shown}\": use .hdr, .pic, .exr or .png")
    );
    let err = write_by_extension(Path::new("/nonexistent/dir/y.hdr"), &img, &[], None).unwrap_err();
    assert!(matches!(err, ImageError::InFile { .. }));
    assert!(
        err.to_string().starts_with("/nonexistent/dir/y.hdr: "),
        "{err}"
    );
    let err = radfarm::image::read_hdr_file(Path::new("/nonexistent/z.hdr")).unwrap_err();
    assert!(err.to_string().starts_with("/nonexistent/z.hdr: "), "{err}");
}

/// Run as a child by `dash_writes_hdr_to_stdout`: writes a picture to "-".
#[test]
fn stdout_child() {
    if std::env::var_os("RADFARM_STDOUT_CHILD").is_none() {
        return;
    }
    write_by_extension(
        Path::new("-"),
        &gradient(10, 2),
        &["VIEW= -vtl".into()],
        None,
    )
    .unwrap();
}

#[test]
fn dash_writes_hdr_to_stdout() {
    let out = std::process::Command::new(std::env::current_exe().unwrap())
        .args([
            "--exact",
            "stdout_child",
            "--nocapture",
            "--test-threads",
            "1",
        ])
        .env("RADFARM_STDOUT_CHILD", "1")
        .output()
        .unwrap();
    assert!(out.status.success(), "{out:?}");
    // The test harness prints its own lines around the picture.
    let start = out
        .stdout
        .windows(10)
        .position(|w| w == b"#?RADIANCE")
        .expect("a picture on stdout");
    let (img, header) = radfarm::image::read_hdr(&out.stdout[start..]).unwrap();
    assert_eq!((img.width, img.height), (10, 2));
    assert!(header.lines.contains(&"VIEW= -vtl".to_string()));
}
