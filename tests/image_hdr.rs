//! Radiance `.hdr` writing and reading: round trips within RGBE precision,
//! the three scanline encodings, orientations, and broken files.

use proptest::prelude::*;
use radfarm::image::rgbe::{from_rgbe, to_rgbe};
use radfarm::image::{read_hdr, write_hdr, Image, ImageError};

fn round_trip(img: &Image, header: &[String]) -> (Image, Vec<u8>) {
    let mut bytes = Vec::new();
    write_hdr(&mut bytes, img, header).unwrap();
    let (back, _) = read_hdr(&bytes[..]).unwrap();
    (back, bytes)
}

/// Within RGBE precision: half a mantissa unit of the largest component,
/// which is at most 1/256 of it; colours up to 1e-32 are stored as black.
fn rgbe_close(a: [f32; 3], b: [f32; 3]) -> bool {
    let max = a.iter().fold(0f32, |m, &v| m.max(v)) as f64;
    let tol = (max / 256.0) * (1.0 + 1e-6) + 1e-32;
    a.iter()
        .zip(&b)
        .all(|(&x, &y)| (f64::from(x) - f64::from(y)).abs() <= tol)
}

fn value() -> impl Strategy<Value = f32> {
    prop_oneof![
        Just(0.0f32),
        1e-36f32..1e-30,
        0.0f32..1.0,
        0.0f32..1000.0,
        1e30f32..1e38,
    ]
}

fn image() -> impl Strategy<Value = Image> {
    (1usize..300, 1usize..4)
        .prop_flat_map(|(w, h)| {
            let runs = prop::collection::vec(([value(), value(), value()], 1usize..200), 1..40);
            (Just(w), Just(h), runs)
        })
        .prop_map(|(w, h, runs)| {
            let mut pixels: Vec<[f32; 3]> = runs
                .iter()
                .flat_map(|&(c, n)| std::iter::repeat_n(c, n))
                .cycle()
                .take(w * h)
                .collect();
            pixels.truncate(w * h);
            Image {
                width: w,
                height: h,
                pixels,
            }
        })
}

proptest! {
    #[test]
    fn write_then_read_is_equal_within_rgbe_precision(img in image()) {
        let (back, _) = round_trip(&img, &[]);
        prop_assert_eq!((back.width, back.height), (img.width, img.height));
        for (a, b) in img.pixels.iter().zip(&back.pixels) {
            prop_assert!(rgbe_close(*a, *b), "{:?} came back as {:?}", a, b);
            // The encoding itself is lossless: exactly what one RGBE trip gives.
            prop_assert_eq!(*b, from_rgbe(to_rgbe(*a)));
        }
    }

    #[test]
    fn damaged_files_give_errors_not_panics(img in image(), cut in 0.0f64..1.0, flips in prop::collection::vec((0.0f64..1.0, any::<u8>()), 0..8)) {
        let (_, bytes) = round_trip(&img, &["VIEW= -vtv".to_string()]);
        let cut_at = (bytes.len() as f64 * cut) as usize;
        prop_assert!(read_hdr(&bytes[..cut_at]).is_err());
        let mut mutated = bytes.clone();
        for (at, b) in flips {
            let i = ((mutated.len() - 1) as f64 * at) as usize;
            mutated[i] = b;
        }
        let _ = read_hdr(&mutated[..]);
    }
}

#[test]
fn rgbe_conversion_matches_setcolr() {
    assert_eq!(to_rgbe([1.0, 0.5, 0.25]), [128, 64, 32, 129]);
    assert_eq!(to_rgbe([0.0, 0.0, 0.0]), [0, 0, 0, 0]);
    assert_eq!(to_rgbe([1e-33, 0.0, 0.0]), [0, 0, 0, 0]);
    assert_eq!(to_rgbe([-1.0, f32::NAN, f32::INFINITY]), [0, 0, 0, 0]);
    // Truncation, not rounding: 0.999 * 256 = 255.74.
    assert_eq!(to_rgbe([0.999, 0.0, 0.0]), [255, 0, 0, 128]);
    assert_eq!(
        from_rgbe([128, 64, 32, 129]),
        [128.5 / 128.0, 64.5 / 128.0, 32.5 / 128.0]
    );
    assert_eq!(from_rgbe([7, 7, 7, 0]), [0.0; 3]);
    // Values beyond the exponent byte saturate instead of wrapping.
    assert_eq!(to_rgbe([3e38, 1.0, 0.0]), [255, 0, 0, 255]);
    // Every exponent whose colours are above the 1e-32 black limit.
    for e in 24..=255u8 {
        for m in [128u8, 200, 255] {
            assert_eq!(
                to_rgbe(from_rgbe([m, m / 2, 0, e])),
                [m, m / 2, 0, e],
                "e {e} m {m}"
            );
        }
    }
}

#[test]
fn header_is_radiance_style() {
    let img = Image::new(3, 2);
    let (_, bytes) = round_trip(&img, &["VIEW= -vtv -vh 30".into(), "EXPOSURE=2".into()]);
    let text = String::from_utf8_lossy(&bytes);
    let expected = format!(
        "#?RADIANCE\nSOFTWARE=radfarm {}\nVIEW= -vtv -vh 30\nEXPOSURE=2\nFORMAT=32-bit_rle_rgbe\n\n-Y 2 +X 3\n",
        env!("CARGO_PKG_VERSION")
    );
    assert!(text.starts_with(&expected), "{text}");
    let (_, header) = read_hdr(&bytes[..]).unwrap();
    assert_eq!(header.format.as_deref(), Some("32-bit_rle_rgbe"));
    assert_eq!(header.exposure, 2.0);
    assert_eq!(header.lines[1..], ["VIEW= -vtv -vh 30", "EXPOSURE=2"]);
    let empty = write_hdr(Vec::new(), &Image::new(0, 3), &[]).unwrap_err();
    assert_eq!(empty.to_string(), "bad resolution line \"-Y 3 +X 0\"");
    for bad in ["", "two\nlines", "FORMAT=32-bit_rle_xyze"] {
        let err = write_hdr(Vec::new(), &img, &[bad.to_string()]).unwrap_err();
        assert_eq!(err.to_string(), format!("bad header line \"{bad}\""));
    }
}

/// A picture file from raw scanline bytes.
fn picture(res: &str, body: &[u8]) -> Vec<u8> {
    let mut v = format!("#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n\n{res}\n").into_bytes();
    v.extend_from_slice(body);
    v
}

#[test]
fn reads_flat_scanlines() {
    // Width 10 is long enough to be run-length encoded but written flat.
    let pixels: Vec<[u8; 4]> = (0..20).map(|i| [128 + i as u8, 0, 10, 129]).collect();
    let (img, _) = read_hdr(&picture("-Y 2 +X 10", pixels.concat().as_slice())[..]).unwrap();
    for (i, p) in pixels.iter().enumerate() {
        assert_eq!(img.pixels[i], from_rgbe(*p));
    }
    // Width 5 is too short for run-length encoding.
    let (img, _) = read_hdr(&picture("-Y 4 +X 5", pixels.concat().as_slice())[..]).unwrap();
    assert_eq!(img.pixels[19], from_rgbe(pixels[19]));
}

#[test]
fn reads_old_style_run_length() {
    let (a, b) = ([200u8, 100, 50, 130], [130u8, 140, 150, 120]);
    // a, then runs 44 and 1 << 8 (consecutive run pixels shift by 8): 300
    // more a's; then 99 b's, with a 1-pixel run in the middle.
    let mut body = vec![a, [1, 1, 1, 44], [1, 1, 1, 1]];
    body.extend(std::iter::repeat_n(b, 49));
    body.push([1, 1, 1, 1]);
    body.extend(std::iter::repeat_n(b, 49));
    let (img, _) = read_hdr(&picture("-Y 1 +X 400", body.concat().as_slice())[..]).unwrap();
    assert!(img.pixels[..301].iter().all(|&p| p == from_rgbe(a)));
    assert!(img.pixels[301..].iter().all(|&p| p == from_rgbe(b)));
    // A run at the start of a line repeats the previous line's last pixel.
    let body = [b, a, [1, 1, 1, 2]].concat();
    let (img, _) = read_hdr(&picture("-Y 3 +X 1", &body)[..]).unwrap();
    assert_eq!(img.pixels, [b, a, a].map(from_rgbe));
}

#[test]
fn turns_other_orientations_to_standard() {
    // "+X 3 -Y 2": scanlines are columns, left to right, each top first.
    let px = |x: u8, row: u8| [128 + 10 * x + row, 0, 0, 129];
    let body: Vec<u8> = (0..3)
        .flat_map(|x| (0..2).flat_map(move |r| px(x, r)))
        .collect();
    let (img, _) = read_hdr(&picture("+X 3 -Y 2", &body)[..]).unwrap();
    assert_eq!((img.width, img.height), (3, 2));
    for x in 0..3u8 {
        for row in 0..2u8 {
            assert_eq!(img.get(x.into(), row.into()), from_rgbe(px(x, row)));
        }
    }
    // "+Y 2 -X 3": rows bottom first, each right to left.
    let body: Vec<u8> = [1u8, 0]
        .iter()
        .flat_map(|&r| (0..3).rev().flat_map(move |x| px(x, r)))
        .collect();
    let (img, _) = read_hdr(&picture("+Y 2 -X 3", &body)[..]).unwrap();
    assert_eq!(img.get(2, 0), from_rgbe(px(2, 0)));
    assert_eq!(img.get(0, 1), from_rgbe(px(0, 1)));
}

#[test]
fn broken_files_say_what_is_wrong() {
    let err = |bytes: &[u8]| read_hdr(bytes).unwrap_err().to_string();
    assert_eq!(
        err(b"P6\n"),
        "not a Radiance picture: no #? line at the start"
    );
    assert_eq!(
        err(b"#?RADIANCE\nFORMAT=32-bit_rle_rgbe\n"),
        "not a Radiance picture: the header has no end"
    );
    assert_eq!(
        err(b"#?RADIANCE\nFORMAT=32-bit_rle_xyze\n\n-Y 1 +X 1\n"),
        "unsupported picture format \"32-bit_rle_xyze\" (only 32-bit_rle_rgbe is read)"
    );
    assert_eq!(
        err(&picture("-Y 0 +X 3", &[])),
        "bad resolution line \"-Y 0 +X 3\""
    );
    assert_eq!(
        err(&picture("-Y 2 -Y 3", &[])),
        "bad resolution line \"-Y 2 -Y 3\""
    );
    assert_eq!(
        err(&picture("-Y 1 +X 2", &[1, 2, 3, 4])),
        "picture ends early, in scanline 0 of 1"
    );
    assert_eq!(
        err(&picture("-Y 1 +X 8", &[2, 2, 0, 9])),
        "corrupt picture: scanline 0: scanline length mismatch"
    );
    assert_eq!(
        err(&picture("-Y 1 +X 8", &[2, 2, 0, 8, 128 + 9, 1])),
        "corrupt picture: scanline 0: run overruns the scanline"
    );
    assert_eq!(
        err(&picture("-Y 1 +X 2", &[1, 1, 1, 3, 0, 0, 0, 0])),
        "corrupt picture: scanline 0: run with no pixel before it"
    );
    assert_eq!(
        err(&picture("-Y 100000 +X 100000", &[])),
        "picture of 100000x100000 pixels is too large"
    );
    assert!(matches!(
        read_hdr(&b"#?RADIANCE\nEXPOSURE=abc\n\n"[..]),
        Err(ImageError::HeaderLine(_))
    ));
}
