//! View options, view files, printing and `setview` errors, and primary
//! rays with values worked out by hand.

use std::io::Write;

use glam::DVec3;
use radfarm::view::{is_view_line, View, ViewError, ViewType};

fn args(s: &str) -> Vec<String> {
    s.split_whitespace().map(String::from).collect()
}

fn close(a: DVec3, b: DVec3) -> bool {
    (a - b).length() < 1e-12
}

#[test]
fn defaults_are_rpicts() {
    let v = View::default();
    assert_eq!(
        v.to_string(),
        "-vtv -vp 0 0 0 -vd 0 1 0 -vu 0 0 1 -vh 45 -vv 45 -vo 0 -va 0 -vs 0 -vl 0"
    );
    assert_eq!(v.header_line(), format!("VIEW= {v}"));
}

#[test]
fn each_option_consumes_its_values() {
    let mut v = View::default();
    let a =
        args("-vtc -vp 1 2 3 -vd 0 2 0 -vu 1 0 0 -vh 60 -vv 30 -vo 1 -va 9 -vs .5 -vl -0.25 -x 7");
    let mut used = vec![];
    let mut i = 0;
    while i < a.len() {
        let n = v.parse_view_arg(&a[i..]).unwrap();
        if n == 0 {
            break;
        }
        used.push(n);
        i += n;
    }
    assert_eq!(used, [1, 4, 4, 4, 2, 2, 2, 2, 2, 2]);
    assert_eq!(a[i], "-x");
    v.setup().unwrap();
    assert_eq!(v.vt, ViewType::Cylindrical);
    assert_eq!(v.vdist, 2.0);
    assert_eq!(v.vd, DVec3::Y);
    assert_eq!(
        v.to_string(),
        "-vtc -vp 1 2 3 -vd 0 2 0 -vu 1 0 0 -vh 60 -vv 30 -vo 1 -va 9 -vs 0.5 -vl -0.25"
    );
    assert_eq!(v.parse_view_arg(&args("-version")).unwrap(), 0);
    assert_eq!(v.parse_view_arg(&args("-ab 2")).unwrap(), 0);
    assert_eq!(v.parse_view_arg(&[]).unwrap(), 0);
}

#[test]
fn bad_options_have_exact_messages() {
    let mut v = View::default();
    let err = |s: &str, v: &mut View| v.parse_view_arg(&args(s)).unwrap_err().to_string();
    assert_eq!(
        err("-vp 1 2", &mut v),
        "bad view option '-vp': expected 3 numbers"
    );
    assert_eq!(
        err("-vd 1 x 2", &mut v),
        "bad view option '-vd': expected 3 numbers"
    );
    assert_eq!(
        err("-vh inf", &mut v),
        "bad view option '-vh': expected a number"
    );
    assert_eq!(
        err("-vv", &mut v),
        "bad view option '-vv': expected a number"
    );
    assert_eq!(err("-vtq", &mut v), "unknown view type 'q'");
    assert_eq!(
        err("-vtvv", &mut v),
        "bad view option '-vtvv': expected one view type letter: v, l, h, a, c or s"
    );
    assert_eq!(
        err("-vf", &mut v),
        "bad view option '-vf': expected a view file"
    );
    let missing = err("-vf /nonexistent/x.vf", &mut v);
    assert!(
        missing.starts_with("cannot open view file \"/nonexistent/x.vf\": "),
        "{missing}"
    );
    assert_eq!(v, View::default(), "failed options change nothing");
}

fn setup_err(s: &str) -> String {
    let mut v = View::default();
    let a = args(s);
    let mut i = 0;
    while i < a.len() {
        i += v.parse_view_arg(&a[i..]).unwrap();
    }
    v.setup().unwrap_err().to_string()
}

#[test]
fn setview_errors_are_radiances() {
    assert_eq!(setup_err("-vd 0 0 0"), "zero view direction");
    assert_eq!(setup_err("-vu 0 0 0"), "zero view up vector");
    assert_eq!(setup_err("-vd 0 0 2"), "view up parallel to view direction");
    assert_eq!(setup_err("-vh 0"), "illegal horizontal view size");
    assert_eq!(setup_err("-vv -3"), "illegal vertical view size");
    assert_eq!(setup_err("-vh 180"), "illegal horizontal view size");
    assert_eq!(
        setup_err("-vtc -vh 360 -vv 180"),
        "illegal vertical view size"
    );
    assert_eq!(setup_err("-vth -vh 181"), "illegal horizontal view size");
    assert_eq!(setup_err("-vta -vv 361"), "illegal vertical view size");
    assert_eq!(setup_err("-vts -vh 360"), "illegal horizontal view size");
    assert_eq!(setup_err("-vo 5 -va 2"), "illegal fore/aft clipping plane");
    assert_eq!(setup_err("-vo -1"), "illegal fore/aft clipping plane");
    // The limits themselves are legal where Radiance allows them.
    for ok in [
        "-vtc -vh 360 -vv 90",
        "-vth -vh 180 -vv 180",
        "-vta -vh 360 -vv 360",
        "-vtl -vh 1000",
    ] {
        let mut v = View::default();
        let a = args(ok);
        let mut i = 0;
        while i < a.len() {
            i += v.parse_view_arg(&a[i..]).unwrap();
        }
        v.setup().unwrap_or_else(|e| panic!("{ok}: {e}"));
    }
}

#[test]
fn perspective_rays_by_hand() {
    // -vh 90 -vv 90 looking along +y: the right edge is at 45 degrees.
    let mut v = View {
        vh: 90.0,
        vv: 90.0,
        ..View::default()
    };
    v.setup().unwrap();
    let c = v.ray(0.5, 0.5).unwrap();
    assert!(close(c.dir, DVec3::Y) && c.org == DVec3::ZERO);
    let r = v.ray(1.0, 0.5).unwrap();
    assert!(close(r.dir, DVec3::new(1.0, 1.0, 0.0).normalize()), "{r:?}");
    let corner = v.ray(0.0, 1.0).unwrap();
    assert!(close(corner.dir, DVec3::new(-1.0, 1.0, 1.0).normalize()));
    // Fore plane at 2, aft at 6: the centre ray starts 2 out, ends 4 later;
    // the 45-degree ray is sqrt(2) longer to each plane.
    let mut v = View {
        vh: 90.0,
        vv: 90.0,
        vo: 2.0,
        va: 6.0,
        ..View::default()
    };
    v.setup().unwrap();
    let (c, tmax) = v.ray_clip(0.5, 0.5).unwrap();
    assert!(close(c.org, DVec3::new(0.0, 2.0, 0.0)) && (tmax - 4.0).abs() < 1e-12);
    let (r, tmax) = v.ray_clip(1.0, 0.5).unwrap();
    assert!(close(r.org, DVec3::new(2.0, 2.0, 0.0)));
    assert!((tmax - 4.0 * 2f64.sqrt()).abs() < 1e-12);
    assert_eq!(View::default().ray_clip(0.5, 0.5).unwrap().1, f64::INFINITY);
}

#[test]
fn shift_and_lift_move_the_image() {
    let mut v = View {
        vh: 90.0,
        vv: 90.0,
        vs: 0.5,
        vl: -0.5,
        ..View::default()
    };
    v.setup().unwrap();
    let r = v.ray(0.5, 0.5).unwrap();
    assert!(
        close(r.dir, DVec3::new(1.0, 1.0, -1.0).normalize()),
        "{r:?}"
    );
}

#[test]
fn parallel_rays_by_hand() {
    let mut v = View {
        vt: ViewType::Parallel,
        vh: 4.0,
        vv: 2.0,
        vp: DVec3::new(0.0, -10.0, 0.0),
        ..View::default()
    };
    v.setup().unwrap();
    let r = v.ray(1.0, 0.0).unwrap();
    assert!(close(r.org, DVec3::new(2.0, -10.0, -1.0)) && close(r.dir, DVec3::Y));
    assert_eq!(v.aspect(), 0.5);
}

#[test]
fn fisheye_rays_by_hand() {
    // Angular 180: the circle's edge is 90 degrees off axis; the image
    // corners see 90 * sqrt(2) degrees off axis, still inside the view.
    let mut v = View {
        vt: ViewType::Angular,
        vh: 180.0,
        vv: 180.0,
        ..View::default()
    };
    v.setup().unwrap();
    assert!(close(v.ray(1.0, 0.5).unwrap().dir, DVec3::X));
    assert!(close(v.ray(0.5, 0.0).unwrap().dir, -DVec3::Z));
    let (x, y) = (0.5 + 0.25 * 0.5f64.sqrt(), 0.5 + 0.25 * 0.5f64.sqrt());
    let d = v.ray(x, y).unwrap().dir; // 45 degrees off axis, up and right
    assert!(close(d, DVec3::new(0.5, 0.5f64.sqrt(), 0.5)), "{d:?}");
    let corner = v.ray(0.0, 0.0).unwrap().dir;
    assert!((corner.dot(DVec3::Y) - (90f64 * 2f64.sqrt()).to_radians().cos()).abs() < 1e-12);
    // Angular 360: the corners are beyond 180 degrees, so outside.
    let mut full = View {
        vt: ViewType::Angular,
        vh: 360.0,
        vv: 360.0,
        ..View::default()
    };
    full.setup().unwrap();
    assert!(full.ray(0.0, 0.0).is_none() && full.ray(0.5, 1.0).is_some());
    assert!(close(full.ray(0.5, 1.0).unwrap().dir, -DVec3::Y));
    // Hemispherical 180: image radius is the sine of the angle off axis.
    let mut h = View {
        vt: ViewType::Hemispherical,
        vh: 180.0,
        vv: 180.0,
        ..View::default()
    };
    h.setup().unwrap();
    let d = h.ray(0.75, 0.5).unwrap().dir; // sin 30 degrees = 0.5 of the radius
    assert!(close(d, DVec3::new(0.5, 0.75f64.sqrt(), 0.0)), "{d:?}");
    assert!(h.ray(0.0, 0.0).is_none());
    // Planisphere 180: image radius is tan(angle / 2), edge at 90 degrees.
    let mut s = View {
        vt: ViewType::Planisphere,
        vh: 180.0,
        vv: 180.0,
        ..View::default()
    };
    s.setup().unwrap();
    assert!(close(s.ray(1.0, 0.5).unwrap().dir, DVec3::X));
    let a = 2.0 * 0.5f64.atan(); // half the radius: tan(a / 2) = 0.5
    let d = s.ray(0.75, 0.5).unwrap().dir;
    assert!(close(d, DVec3::new(a.sin(), a.cos(), 0.0)), "{d:?}");
    // Cylinder 360: the left edge looks backwards, vertical is perspective.
    let mut c = View {
        vt: ViewType::Cylindrical,
        vh: 360.0,
        vv: 90.0,
        ..View::default()
    };
    c.setup().unwrap();
    assert!(close(c.ray(0.0, 0.5).unwrap().dir, -DVec3::Y));
    assert!(close(
        c.ray(0.75, 1.0).unwrap().dir,
        DVec3::new(1.0, 0.0, 1.0).normalize()
    ));
}

#[test]
fn fit_resolution_by_hand() {
    let mut v = View {
        vh: 90.0,
        vv: 2.0 * (0.5f64).atan().to_degrees(),
        ..View::default()
    };
    v.setup().unwrap();
    assert!((v.aspect() - 0.5).abs() < 1e-12);
    assert_eq!(v.fit_resolution(512, 512, 1.0), (512, 256));
    assert_eq!(v.fit_resolution(100, 20, 1.0), (40, 20));
    assert_eq!(v.fit_resolution(512, 512, 0.0), (512, 512));
    assert_eq!(v.fit_resolution(512, 512, 2.0), (512, 128));
}

fn temp_file(text: &[u8]) -> tempfile::NamedTempFile {
    let mut f = tempfile::NamedTempFile::new().unwrap();
    f.write_all(text).unwrap();
    f
}

#[test]
fn view_files_apply_in_order_later_overriding() {
    let f = temp_file(
        b"# a comment line is ignored -vh 10\n\
          rview -vtv -vp 1 2 3 -vd 0 1 0 -vh 60 -vv 40\n\
          something else -vp 9 9 9\n\
          VIEW= -vp 4 5 6 -vtl\n\
          /usr/local/bin/rpict -x 100 -vh 20 -t 5 foo.oct\n",
    );
    let mut v = View::default();
    assert_eq!(v.apply_file(f.path()).unwrap(), 3);
    v.setup().unwrap();
    assert_eq!(
        v.to_string(),
        "-vtl -vp 4 5 6 -vd 0 1 0 -vu 0 0 1 -vh 20 -vv 40 -vo 0 -va 0 -vs 0 -vl 0"
    );
    // -vf as an option, then a later option overriding the file.
    let mut w = View::default();
    let a = args(&format!("-vf {} -vh 33", f.path().display()));
    assert_eq!(w.parse_view_arg(&a).unwrap(), 2);
    assert_eq!(w.parse_view_arg(&a[2..]).unwrap(), 2);
    assert_eq!((w.vt, w.vh, w.vv), (ViewType::Parallel, 33.0, 40.0));
    assert_eq!(View::from_file(f.path()).unwrap(), v);
}

#[test]
fn a_picture_header_is_a_view_file() {
    let mut bytes = b"#?RADIANCE\nrpict -vta -vh 180 -vv 80\nVIEW= -vtv -vh 50\nFORMAT=32-bit_rle_rgbe\n\n-Y 1 +X 1\n".to_vec();
    bytes.extend([0xff, 0x01, 0xff, 0x80]);
    bytes.extend(b"\nVIEW= -vtl\n");
    let f = temp_file(&bytes);
    let v = View::from_file(f.path()).unwrap();
    assert_eq!((v.vt, v.vh, v.vv), (ViewType::Perspective, 50.0, 80.0));
}

#[test]
fn bad_view_files_say_why() {
    let none = temp_file(b"nothing here -vp 1 2 3\n");
    let path = none.path().display().to_string();
    let e = View::from_file(none.path()).unwrap_err();
    assert_eq!(e, ViewError::NoView(path.clone()));
    assert_eq!(e.to_string(), format!("bad view file \"{path}\""));
    let bad = temp_file(b"rvu -vtv\nVIEW= -vp 1 2\n");
    let e = View::from_file(bad.path()).unwrap_err().to_string();
    let path = bad.path().display();
    assert_eq!(
        e,
        format!("{path}:2: bad view option '-vp': expected 3 numbers")
    );
    let binary = temp_file(&[0x01, b'V', b'I', b'E', b'W', b'=', b'\n']);
    assert!(matches!(
        View::from_file(binary.path()),
        Err(ViewError::NoView(_))
    ));
}

#[test]
fn view_lines_are_recognised_as_radiance_does() {
    assert!(is_view_line("VIEW= -vtv"));
    assert!(is_view_line("rvu -vp 0 0 0"));
    assert!(is_view_line("/opt/radiance/bin/rpict -vh 20"));
    assert!(is_view_line("render -vf x.vf"));
    assert!(!is_view_line("# VIEW= -vtv"));
    assert!(!is_view_line("-vtv -vp 1 2 3"));
    assert!(!is_view_line(""));
}

#[test]
fn display_uses_six_significant_digits() {
    let mut v = View {
        vp: DVec3::new(1234567.0, 0.000012345678, -1.0 / 3.0),
        vh: 12.5,
        ..View::default()
    };
    v.setup().unwrap();
    assert!(v
        .to_string()
        .starts_with("-vtv -vp 1.23457e+06 1.23457e-05 -0.333333 -vd 0 1 0"));
    assert!(v.to_string().contains("-vh 12.5 "));
}
