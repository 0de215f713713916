//! The in-process `xform` (Radiance's src/gen/xform.c; the transform
//! words are parsed by [`super::xf`], Radiance's xf.c): options `-m mat`, `-n name` (repeatable,
//! joined with `.`), `-c`, `-e`, `-I`, then the transform `-t x y z`,
//! `-rx/-ry/-rz deg`, `-s f`, `-mx/-my/-mz`, `-i N` (repeat what follows N
//! times), `-a N` (N copies, the k-th with `-i k`, named `a<k>` or
//! `<name>.<k>`), then files (or the previous pipeline stage's output).
//! Like xform's `openmain`, a file is found along the library path
//! (`getpath` with RAYPATH, no `.rad` added): a name that is absolute or
//! starts with `.` or `~` as it is, any other searched in the load's
//! [`RayPath`](super::RayPath) directories. xform runs as if started in
//! the directory of the file holding the command (where the other inline
//! commands run), so `.` and relative directories of the path, and
//! `./`-names, start there.
//!
//! Like xform, `-n` prefixes and `-m` replace only on surfaces; transforms
//! apply to points (with translation), vectors (without) and radii (by the
//! absolute scale); a mirror reverses polygon vertex order so normals stay
//! outward.

use super::parser::{RawPrim, Reader};
use super::xf::{parse_xf, Xf};
use super::{PrimType, SceneError, SceneErrorKind as K, Span};
use std::collections::HashMap;
use std::path::{Path, PathBuf};

/// Where an xform runs: the load's reader, the command's span, the
/// directory of the file holding it, and the nesting depth.
pub struct Ctx<'a> {
    pub reader: &'a mut Reader,
    pub span: &'a Span,
    pub dir: &'a Path,
    pub depth: usize,
}

/// Run `xform args`; `stdin` is the previous pipeline stage's output.
pub fn run(
    ctx: &mut Ctx,
    args: &[String],
    stdin: Option<&[RawPrim]>,
) -> Result<Vec<RawPrim>, SceneError> {
    let mut cache = HashMap::new();
    let mut out = Vec::new();
    run_args(ctx, args, stdin, &mut cache, &mut out)?;
    Ok(out)
}

fn usage(span: &Span, reason: String) -> SceneError {
    SceneError::new(
        span.clone(),
        K::CommandUsage {
            program: "xform",
            reason,
        },
    )
}

/// The leading integer of a word, as C's `atoi`.
fn atoi(word: &str) -> i64 {
    let end = word
        .char_indices()
        .find(|&(k, c)| !(c.is_ascii_digit() || (k == 0 && (c == '-' || c == '+'))))
        .map_or(word.len(), |(k, _)| k);
    word[..end].parse().unwrap_or(0)
}

type Cache = HashMap<PathBuf, Vec<RawPrim>>;

fn run_args(
    ctx: &mut Ctx,
    args: &[String],
    stdin: Option<&[RawPrim]>,
    cache: &mut Cache,
    out: &mut Vec<RawPrim>,
) -> Result<(), SceneError> {
    if args.iter().any(|a| a == "-f") {
        return Err(usage(
            ctx.span,
            "-f argument files are not supported".into(),
        ));
    }
    if let Some(ai) = args.iter().position(|a| a == "-a") {
        return array(ctx, args, ai, stdin, cache, out);
    }
    let opts = Options::parse(args, ctx.span)?;
    if opts.files.is_empty() {
        let Some(input) = stdin else {
            return Err(usage(ctx.span, "no input files".into()));
        };
        return emit(ctx, &opts, input, out);
    }
    for file in &opts.files {
        let path = find(ctx, file)?;
        if !cache.contains_key(&path) {
            let mut prims = Vec::new();
            ctx.reader
                .read_file(&path, ctx.span, ctx.depth + 1, &mut |p| {
                    prims.push(p);
                    Ok(())
                })?;
            cache.insert(path.clone(), prims);
        }
        emit(ctx, &opts, &cache[&path], out)?;
    }
    Ok(())
}

/// The scene file `name` of an xform command, found along the load's
/// library path from the command's directory.
fn find(ctx: &Ctx, name: &str) -> Result<PathBuf, SceneError> {
    let raypath = &ctx.reader.raypath;
    raypath.find_from(ctx.dir, name).ok_or_else(|| {
        SceneError::new(
            ctx.span.clone(),
            K::SceneFileNotOnPath {
                program: "xform",
                file: name.to_string(),
                searched: raypath.searched(),
            },
        )
    })
}

/// Transform `prims` into `out`; a transform that overflows is an error.
fn emit(
    ctx: &mut Ctx,
    opts: &Options,
    prims: &[RawPrim],
    out: &mut Vec<RawPrim>,
) -> Result<(), SceneError> {
    ctx.reader.charge(prims.len(), ctx.span)?;
    for p in prims {
        let q = opts.apply(p);
        if q.rargs.iter().any(|v| !v.is_finite()) {
            let reason = format!(
                "transform makes non-finite numbers for {} \"{}\"",
                q.ptype, q.name
            );
            return Err(usage(ctx.span, reason));
        }
        out.push(q);
    }
    Ok(())
}

/// `-a N` at `ai`: N runs with `-i k` in its place and `-n` names
/// extended by `.k` (or `-n a<k>` added), as xform's `doarray`.
fn array(
    ctx: &mut Ctx,
    args: &[String],
    ai: usize,
    stdin: Option<&[RawPrim]>,
    cache: &mut Cache,
    out: &mut Vec<RawPrim>,
) -> Result<(), SceneError> {
    let n = args.get(ai + 1).map_or(0, |w| atoi(w));
    if n <= 0 {
        return Err(usage(ctx.span, "missing count for -a option".into()));
    }
    let oldid = (1..args.len())
        .rev()
        .find(|&i| args[i - 1] == "-n")
        .map(|i| args[i].clone());
    for k in 0..n {
        ctx.reader.charge(1, ctx.span)?;
        let newid = match &oldid {
            Some(old) => format!("{old}.{k}"),
            None => format!("a{k}"),
        };
        let mut av: Vec<String> = args
            .iter()
            .enumerate()
            .map(|(i, a)| match i {
                i if i > 0 && args[i - 1] == "-n" => newid.clone(),
                i if i == ai => "-i".to_string(),
                i if i == ai + 1 => k.to_string(),
                _ => a.clone(),
            })
            .collect();
        if oldid.is_none() {
            av.splice(0..0, ["-n".to_string(), newid]);
        }
        run_args(ctx, &av, stdin, cache, out)?;
    }
    Ok(())
}

/// The options of one xform run.
struct Options {
    newmod: Option<String>,
    prefix: Option<String>,
    invert: bool,
    /// Polygon vertex order is reversed (mirror xor `-I`).
    reverse: bool,
    xf: Xf,
    /// The transform words, appended to function-file primitives.
    xf_args: Vec<String>,
    files: Vec<String>,
}

impl Options {
    /// The options of `args`; a stray option is a usage error at `span`.
    fn parse(args: &[String], span: &Span) -> Result<Options, SceneError> {
        let (mut newmod, mut prefix, mut invert) = (None::<String>, None::<String>, false);
        let mut a = 0;
        while let Some(word) = args.get(a) {
            let next = args.get(a + 1);
            match (word.as_str(), next) {
                ("-m", Some(m)) => {
                    newmod.get_or_insert_with(|| m.clone());
                    a += 2;
                }
                ("-n", Some(n)) => {
                    prefix = Some(match prefix {
                        Some(p) => format!("{p}.{n}"),
                        None => n.clone(),
                    });
                    a += 2;
                }
                ("-c" | "-e", _) => a += 1,
                ("-I", _) => {
                    invert = !invert;
                    a += 1;
                }
                _ => break,
            }
        }
        let (mut xf, used) = parse_xf(&args[a..]);
        let xf_args = args[a..a + used].to_vec();
        a += used;
        if let Some(bad) = args.get(a).filter(|w| w.starts_with('-')) {
            return Err(usage(span, format!("command line error at \"{bad}\"")));
        }
        let reverse = (xf.sca < 0.0) != invert;
        xf.sca = xf.sca.abs();
        Ok(Options {
            newmod,
            prefix,
            invert,
            reverse,
            xf,
            xf_args,
            files: args[a..].to_vec(),
        })
    }

    /// Transform one primitive (xform's `xfobject`).
    fn apply(&self, p: &RawPrim) -> RawPrim {
        let mut q = p.clone();
        let surface = !p.ptype.is_modifier();
        if surface {
            if let Some(m) = &self.newmod {
                q.modifier = m.clone();
            }
            if self.invert {
                q.ptype = p.ptype.inverse();
            }
            if let Some(pre) = &self.prefix {
                q.name = format!("{pre}.{}", p.name);
            }
        }
        self.apply_args(p.ptype, &mut q);
        q
    }

    fn apply_args(&self, ptype: PrimType, q: &mut RawPrim) {
        use PrimType as T;
        let (xf, r) = (&self.xf, &mut q.rargs);
        let pt = |r: &mut [f64], k: usize| {
            let v = xf.point([r[k], r[k + 1], r[k + 2]]);
            r[k..k + 3].copy_from_slice(&v);
        };
        let vec = |r: &mut [f64], k: usize, flip: bool| {
            let v = xf.vector([r[k], r[k + 1], r[k + 2]]);
            let s = if flip { -1.0 } else { 1.0 };
            r[k..k + 3].copy_from_slice(&v.map(|c| c * s));
        };
        match (ptype, r.len()) {
            (T::Polygon, n) if n % 3 == 0 => {
                for k in (0..n).step_by(3) {
                    pt(r, k);
                }
                if self.reverse {
                    let verts: Vec<[f64; 3]> = r
                        .chunks_exact(3)
                        .rev()
                        .map(|c| [c[0], c[1], c[2]])
                        .collect();
                    *r = verts.concat();
                }
            }
            (T::Sphere | T::Bubble, 4) => {
                pt(r, 0);
                r[3] *= xf.sca;
            }
            (T::Cone | T::Cup, 8) | (T::Cylinder | T::Tube, 7) => {
                pt(r, 0);
                pt(r, 3);
                r[6..].iter_mut().for_each(|v| *v *= xf.sca);
            }
            (T::Ring, 8) => {
                pt(r, 0);
                vec(r, 3, self.invert);
                r[6..].iter_mut().for_each(|v| *v *= xf.sca);
            }
            (T::Source, 4) => vec(r, 0, false),
            (T::Glow, 4) => r[3] *= xf.sca,
            (T::Spotlight, 7) => vec(r, 4, false),
            (T::Dielectric, 5) => r[..3].iter_mut().for_each(|v| *v = v.powf(1.0 / xf.sca)),
            (t, _) if t.has_func() || t == T::Instance || t == T::Mesh => {
                if self.xf_args.first().is_some_and(|a| a != "-i") {
                    q.sargs.extend(["-i".to_string(), "1".to_string()]);
                }
                q.sargs.extend(self.xf_args.iter().cloned());
            }
            _ => {}
        }
    }
}

#[cfg(test)]
#[path = "xform_tests.rs"]
mod tests;
