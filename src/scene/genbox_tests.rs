//! genbox: counts, names, vertex positions and outward normals.

use super::*;

fn span() -> Span {
    Span {
        file: "t.rad".into(),
        line: 1,
        col: 1,
    }
}

fn genbox(cmd: &str) -> Vec<RawPrim> {
    let args: Vec<String> = cmd.split_whitespace().map(String::from).collect();
    run(&args, &span()).unwrap()
}

fn normal(r: &[f64]) -> [f64; 3] {
    let v = |k: usize| [r[3 * k], r[3 * k + 1], r[3 * k + 2]];
    let (a, b, c) = (v(0), v(1), v(2));
    let (u, w) = (
        [b[0] - a[0], b[1] - a[1], b[2] - a[2]],
        [c[0] - a[0], c[1] - a[1], c[2] - a[2]],
    );
    [
        u[1] * w[2] - u[2] * w[1],
        u[2] * w[0] - u[0] * w[2],
        u[0] * w[1] - u[1] * w[0],
    ]
}

fn centre(r: &[f64]) -> [f64; 3] {
    let n = (r.len() / 3) as f64;
    std::array::from_fn(|c| r.iter().skip(c).step_by(3).sum::<f64>() / n)
}

/// Sign of (normal . (face centre - box centre)) for every polygon.
fn facing(prims: &[RawPrim], mid: [f64; 3]) -> Vec<f64> {
    prims
        .iter()
        .filter(|p| p.ptype == PrimType::Polygon)
        .map(|p| {
            let (n, c) = (normal(&p.rargs), centre(&p.rargs));
            (0..3).map(|k| n[k] * (c[k] - mid[k])).sum::<f64>().signum()
        })
        .collect()
}

#[test]
fn plain_box() {
    let b = genbox("wood crate 1 2 3");
    let names: Vec<&str> = b.iter().map(|p| p.name.as_str()).collect();
    assert_eq!(
        names,
        [
            "crate.1540",
            "crate.4620",
            "crate.2310",
            "crate.3267",
            "crate.5137",
            "crate.6457"
        ]
    );
    assert!(b
        .iter()
        .all(|p| p.modifier == "wood" && p.rargs.len() == 12));
    assert_eq!(
        b[0].rargs,
        [1.0, 0.0, 0.0, 1.0, 0.0, 3.0, 0.0, 0.0, 3.0, 0.0, 0.0, 0.0]
    );
    assert_eq!(facing(&b, [0.5, 1.0, 1.5]), [1.0; 6]);
    let inside = genbox("wood crate 1 2 3 -i");
    assert_eq!(facing(&inside, [0.5, 1.0, 1.5]), [-1.0; 6]);
}

#[test]
fn bevelled_box() {
    let b = genbox("m b 2 2 2 -b 0.25");
    assert_eq!(b.len(), 6 + 12 + 8);
    assert_eq!(b.iter().filter(|p| p.rargs.len() == 9).count(), 8);
    assert_eq!(b[0].name, "b.dhgc");
    // The first minor face lies in y = 0, drawn in by the bevel in x and z.
    assert_eq!(b[0].rargs[..3], [1.75, 0.0, 0.25]);
    assert_eq!(facing(&b, [1.0; 3]), [1.0; 26]);
    assert_eq!(
        facing(&genbox("m b 2 2 2 -b 0.25 -i"), [1.0; 3]),
        [-1.0; 26]
    );
}

#[test]
fn rounded_box() {
    let b = genbox("m b 2 2 2 -r 0.25");
    let count = |t: &str| b.iter().filter(|p| p.ptype.name() == t).count();
    assert_eq!(
        (count("polygon"), count("cylinder"), count("sphere")),
        (6, 12, 8)
    );
    let cyl = b.iter().find(|p| p.ptype == PrimType::Cylinder).unwrap();
    assert_eq!(cyl.rargs, [0.25, 0.25, 0.25, 1.75, 0.25, 0.25, 0.25]);
    let sph = b.iter().find(|p| p.ptype == PrimType::Sphere).unwrap();
    assert_eq!(
        (sph.name.as_str(), sph.rargs.as_slice()),
        ("b.s", &[0.25, 0.25, 0.25, 0.25][..])
    );
}

#[test]
fn bad_genbox_arguments() {
    let bad = |cmd: &str| {
        let args: Vec<String> = cmd.split_whitespace().map(String::from).collect();
        run(&args, &span()).unwrap_err().to_string()
    };
    assert!(bad("m b 1 0 1").starts_with("t.rad:1:1: genbox: ysize must be a positive number"));
    assert!(bad("m b 1 1").contains("too few arguments"));
    assert!(bad("m b 1 1 1 -q").contains("unsupported option \"-q\""));
    assert!(bad("m b 1 1 1 -b").contains("the -b size must be a positive number"));
}
