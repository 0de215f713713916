//! The in-process `genbox` (Radiance's src/gen/genbox.c):
//! `genbox mat name xsize ysize zsize [-i] [-r rad | -b bev]`.
//!
//! A box from the origin to (xsize, ysize, zsize) as six polygons named
//! `name.1540` ... with outward normals (`-i`: inward). `-b` bevels the
//! edges: six smaller faces, twelve bevel strips and eight corner
//! triangles. `-r` rounds them: the six faces, twelve cylinders and eight
//! spheres. Vertices are numbered as genbox does: bits 0-2 say whether x,
//! y, z sit at the far side, bits 3-5 whether that coordinate is drawn in
//! by the bevel; names spell vertex numbers in genbox's alphabet.

use super::parser::{parse_real, RawPrim, Real};
use super::{PrimType, SceneError, SceneErrorKind as K, Span};

/// genbox's letters for vertex numbers 0..63.
const LETTERS: &[u8; 64] = b"0123456789._ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz";

const MAJOR_FACES: [[u8; 4]; 6] = [
    [1, 5, 4, 0],
    [4, 6, 2, 0],
    [2, 3, 1, 0],
    [3, 2, 6, 7],
    [5, 1, 3, 7],
    [6, 4, 5, 7],
];

const MINOR_FACES: [[u8; 4]; 6] = [
    [0o51, 0o55, 0o54, 0o50],
    [0o64, 0o66, 0o62, 0o60],
    [0o32, 0o33, 0o31, 0o30],
    [0o53, 0o52, 0o56, 0o57],
    [0o65, 0o61, 0o63, 0o67],
    [0o36, 0o34, 0o35, 0o37],
];

const BEVEL_FACES: [[u8; 4]; 12] = [
    [0o31, 0o51, 0o50, 0o30],
    [0o60, 0o62, 0o32, 0o30],
    [0o50, 0o54, 0o64, 0o60],
    [0o34, 0o36, 0o66, 0o64],
    [0o37, 0o57, 0o56, 0o36],
    [0o52, 0o62, 0o66, 0o56],
    [0o52, 0o53, 0o33, 0o32],
    [0o57, 0o67, 0o63, 0o53],
    [0o61, 0o31, 0o33, 0o63],
    [0o65, 0o67, 0o37, 0o35],
    [0o55, 0o51, 0o61, 0o65],
    [0o34, 0o54, 0o55, 0o35],
];

const BEVEL_CORNERS: [[u8; 3]; 8] = [
    [0o30, 0o50, 0o60],
    [0o51, 0o31, 0o61],
    [0o32, 0o62, 0o52],
    [0o64, 0o54, 0o34],
    [0o36, 0o56, 0o66],
    [0o65, 0o35, 0o55],
    [0o53, 0o63, 0o33],
    [0o37, 0o67, 0o57],
];

const ROUND_EDGES: [[u8; 2]; 12] = [
    [0o70, 0o71],
    [0o70, 0o74],
    [0o70, 0o72],
    [0o73, 0o71],
    [0o73, 0o72],
    [0o73, 0o77],
    [0o75, 0o71],
    [0o75, 0o74],
    [0o75, 0o77],
    [0o76, 0o72],
    [0o76, 0o74],
    [0o76, 0o77],
];

/// The box being made.
struct BoxSpec {
    mat: String,
    name: String,
    size: [f64; 3],
    bevel: f64,
    rev: bool,
    span: Span,
}

impl BoxSpec {
    fn vertex(&self, v: u8) -> [f64; 3] {
        std::array::from_fn(|i| {
            let far = ((v >> i) & 1 == 1) != self.rev;
            let inset = (v >> i) & 0o10 != 0;
            match (inset, far) {
                (true, true) => self.size[i] - self.bevel,
                (true, false) => self.bevel,
                (false, true) => self.size[i],
                (false, false) => 0.0,
            }
        })
    }

    fn prim(&self, ptype: PrimType, verts: &[u8], rargs: Vec<f64>) -> RawPrim {
        let letters: String = verts.iter().map(|&v| LETTERS[v as usize] as char).collect();
        RawPrim {
            modifier: self.mat.clone(),
            ptype,
            name: format!("{}.{letters}", self.name),
            sargs: Vec::new(),
            iargs: Vec::new(),
            rargs,
            span: self.span.clone(),
        }
    }

    fn polygon(&self, verts: &[u8]) -> RawPrim {
        let r = verts.iter().flat_map(|&v| self.vertex(v)).collect();
        self.prim(PrimType::Polygon, verts, r)
    }
}

fn usage(span: &Span, reason: &str) -> SceneError {
    SceneError::new(
        span.clone(),
        K::CommandUsage {
            program: "genbox",
            reason: format!(
                "{reason} (usage: genbox material name xsize ysize zsize [-i] [-r round | -b bevel])"
            ),
        },
    )
}

fn positive(word: Option<&String>, span: &Span, what: &str) -> Result<f64, SceneError> {
    match word.map(|w| parse_real(w)) {
        Some(Real::Finite(v)) if v > 0.0 => Ok(v),
        _ => Err(usage(span, &format!("{what} must be a positive number"))),
    }
}

/// Run `genbox args` found at `span`.
pub fn run(args: &[String], span: &Span) -> Result<Vec<RawPrim>, SceneError> {
    if args.len() < 5 {
        return Err(usage(span, "too few arguments"));
    }
    let mut spec = BoxSpec {
        mat: args[0].clone(),
        name: args[1].clone(),
        size: [0.0; 3],
        bevel: 0.0,
        rev: false,
        span: span.clone(),
    };
    for (k, what) in ["xsize", "ysize", "zsize"].iter().enumerate() {
        spec.size[k] = positive(args.get(2 + k), span, what)?;
    }
    let mut round = false;
    let mut i = 5;
    while let Some(opt) = args.get(i) {
        match opt.as_str() {
            "-i" => spec.rev = true,
            "-r" | "-b" => {
                round |= opt == "-r";
                i += 1;
                spec.bevel = positive(args.get(i), span, &format!("the {opt} size"))?;
            }
            other => return Err(usage(span, &format!("unsupported option \"{other}\""))),
        }
        i += 1;
    }
    if round && spec.rev {
        return Err(usage(
            span,
            "-r with -i (segmented rounding) is not supported",
        ));
    }
    Ok(make(&spec, round))
}

fn make(spec: &BoxSpec, round: bool) -> Vec<RawPrim> {
    if spec.bevel == 0.0 {
        return MAJOR_FACES.iter().map(|f| spec.polygon(f)).collect();
    }
    let mut out: Vec<RawPrim> = MINOR_FACES.iter().map(|f| spec.polygon(f)).collect();
    if round {
        for e in ROUND_EDGES {
            let mut r: Vec<f64> = e.iter().flat_map(|&v| spec.vertex(v)).collect();
            r.push(spec.bevel);
            out.push(spec.prim(PrimType::Cylinder, &e, r));
        }
        for v in [0o70, 0o71, 0o72, 0o73, 0o74, 0o75, 0o76, 0o77] {
            let mut r = spec.vertex(v).to_vec();
            r.push(spec.bevel);
            out.push(spec.prim(PrimType::Sphere, &[v], r));
        }
    } else {
        out.extend(BEVEL_FACES.iter().map(|f| spec.polygon(f)));
        out.extend(BEVEL_CORNERS.iter().map(|c| spec.polygon(c)));
    }
    out
}

#[cfg(test)]
#[path = "genbox_tests.rs"]
mod tests;
