//! The `.hdr` files we write, read by Radiance's own `getinfo` (same header
//! lines) and `pvalue` (same pixel values). Runs when ../shared is present,
//! as in CI; otherwise says it is skipped.

mod common;
use common::radiance_bin as peer_bin;

use std::process::Command;

use radfarm::image::rgbe::{from_rgbe, to_rgbe};
use radfarm::image::{write_by_extension, Image};

/// A picture with runs, gradients, black, tiny and huge values; `width`
/// below 8 forces flat scanlines.
fn test_image(width: usize, height: usize) -> Image {
    let mut img = Image::new(width, height);
    for row in 0..height {
        for x in 0..width {
            let c = match (x / 7 + row) % 5 {
                0 => [0.0, 0.0, 0.0],
                1 => [1.5, 0.25, 0.125],
                2 => [x as f32 * 0.37, row as f32 * 1e3, 1e-20],
                3 => [1e20 * (x + 1) as f32, 3.0, 0.0],
                _ => [(x as f32).sin().abs(), (row as f32).cos().abs(), 0.5],
            };
            img.set(x, row, c);
        }
    }
    img
}

#[test]
fn getinfo_and_pvalue_read_what_we_write() {
    let Some(bin) = peer_bin() else { return };
    let dir = tempfile::tempdir().unwrap();
    for (width, height) in [(5, 3), (37, 11), (300, 4)] {
        let img = test_image(width, height);
        let path = dir.path().join(format!("t{width}.hdr"));
        let header = vec![
            "VIEW= -vtv -vp 0 0 0 -vd 0 1 0 -vh 45 -vv 45".to_string(),
            "EXPOSURE=2".to_string(),
        ];
        write_by_extension(&path, &img, &header, None).unwrap();

        let out = Command::new(bin.join("getinfo"))
            .arg(&path)
            .output()
            .unwrap();
        assert!(out.status.success(), "{out:?}");
        let text = String::from_utf8(out.stdout).unwrap();
        let lines: Vec<&str> = text
            .lines()
            .skip(1)
            .map(|l| l.trim_start_matches('\t'))
            .collect();
        let software = format!("SOFTWARE=radfarm {}", env!("CARGO_PKG_VERSION"));
        let expected = [
            "#?RADIANCE",
            &software,
            &header[0],
            &header[1],
            "FORMAT=32-bit_rle_rgbe",
            "",
        ];
        assert_eq!(lines, expected);

        // -o undoes EXPOSURE=2; -df prints binary floats, top row first.
        let out = Command::new(bin.join("pvalue"))
            .args(["-h", "-H", "-o", "-df"])
            .arg(&path)
            .output()
            .unwrap();
        assert!(out.status.success(), "{out:?}");
        let values: Vec<f32> = out
            .stdout
            .chunks_exact(4)
            .map(|b| f32::from_ne_bytes(b.try_into().unwrap()))
            .collect();
        assert_eq!(values.len(), 3 * width * height);
        for (i, (p, v)) in img.pixels.iter().zip(values.chunks_exact(3)).enumerate() {
            let ours = from_rgbe(to_rgbe(*p)).map(|c| c / 2.0);
            for k in 0..3 {
                let (a, b) = (ours[k], v[k]);
                assert!(
                    (a - b).abs() <= 1e-6 * a.abs(),
                    "pixel {i} of {width}x{height}: {ours:?} vs {v:?}"
                );
            }
        }
    }
}

#[test]
fn we_read_what_radiance_writes() {
    let Some(bin) = peer_bin() else { return };
    // pvalue -r turns "x y r g b" text into a picture, run-length encoded.
    let (w, h) = (40, 3);
    let img = test_image(w, h);
    let mut text = String::new();
    for row in 0..h {
        for x in 0..w {
            let c = img.get(x, row);
            text.push_str(&format!("{:e} {:e} {:e}\n", c[0], c[1], c[2]));
        }
    }
    let dir = tempfile::tempdir().unwrap();
    let input = dir.path().join("in.txt");
    std::fs::write(&input, text).unwrap();
    let out = Command::new(bin.join("pvalue"))
        .args(["-r", "-h", "-d", "-y", &h.to_string(), "+x", &w.to_string()])
        .arg(&input)
        .output()
        .unwrap();
    assert!(out.status.success(), "{out:?}");
    let (back, _) = radfarm::image::read_hdr(&out.stdout[..]).unwrap();
    assert_eq!((back.width, back.height), (w, h));
    for (p, q) in img.pixels.iter().zip(&back.pixels) {
        assert_eq!(from_rgbe(to_rgbe(*p)), *q);
    }
}
