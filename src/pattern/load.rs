//! Reading a scene's patterns, textures and mixtures (the set-up half of
//! Radiance's `getfunc`): which string arguments are expressions and which
//! is the function file, the transform after them, the files found on
//! RAYPATH and parsed once each, and the compiled code shared by every
//! modifier with the same file and expressions (an xform array of a
//! textured object compiles once).

use super::func::{inverse, FuncHost, FuncMod};
use super::{Pattern, PatternTable};
use crate::cal::State;
use crate::cal::{CalError, Compiled, Def, Program};
use crate::color::Color;
use crate::data::{parse_pict, DataArray, Picture};
use crate::raytrace::{RayState, ShadeContext};
use crate::scene::raypath::FileKind;
use crate::scene::xf::{parse_xf, Xf};
use crate::scene::{
    PrimIndex, PrimType, Primitive, RayPath, SceneDescription, SceneError, SceneErrorKind,
};
use glam::DVec3;
use rustc_hash::FxHashMap;
use std::path::PathBuf;
use std::sync::atomic::{AtomicU64, Ordering};
use std::sync::Arc;

/// Radiance's initialisation file, loaded before any function file.
pub const RAYINIT: &str = "rayinit.cal";

/// What is wrong with a pattern's set-up; shown after the primitive's
/// location, type and name.
#[derive(Debug, thiserror::Error)]
pub enum PatternError {
    #[error("cannot find {what} \"{name}\" ({searched})")]
    NotFound {
        what: FileKind,
        name: String,
        searched: String,
    },
    #[error("cannot read function file \"{}\": {reason}", file.display())]
    Unreadable { file: PathBuf, reason: String },
    #[error("{0}")]
    Cal(#[from] CalError),
    #[error("too few string arguments (found {found}, expected at least {want})")]
    TooFew { found: usize, want: usize },
    #[error("bad transform \"{0}\"")]
    BadTransform(String),
    #[error("undefined modifier \"{0}\"")]
    UndefinedModifier(String),
    #[error("{0}")]
    Data(#[from] crate::data::DataError),
    #[error("{0}")]
    Text(String),
    #[error("{0}")]
    Run(String),
    #[error("{what} \"{file}\" has {found} dimensions, expected {want}")]
    Dimensions {
        what: &'static str,
        file: String,
        found: usize,
        want: usize,
    },
}

impl PatternError {
    /// This error as a scene error of primitive `p`.
    pub fn at(self, p: &Primitive) -> SceneError {
        let (ptype, name) = (p.ptype, p.name.clone());
        let kind = match self {
            PatternError::NotFound {
                what,
                name: file,
                searched,
            } => SceneErrorKind::FileNotOnPath {
                ptype,
                name,
                what,
                file,
                searched,
            },
            e => SceneErrorKind::Function {
                ptype,
                name,
                reason: e.to_string(),
            },
        };
        SceneError::new(p.span.clone(), kind)
    }
}

/// Reads function files and compiles modifiers' functions, sharing both:
/// one per scene, for its patterns and for the materials that have
/// functions. Every [`FuncMod`] it makes has its own evaluation slot.
pub struct FuncLoader<'a> {
    raypath: &'a RayPath,
    files: FxHashMap<String, Arc<Vec<Def>>>,
    compiled: FxHashMap<(String, Vec<String>), Arc<Compiled>>,
    data: FxHashMap<String, Arc<DataArray>>,
    picts: FxHashMap<String, Arc<Picture>>,
    table: u64,
    slots: usize,
}

/// Called functions: each one's slot and argument count.
type Calls = Vec<(u32, usize)>;

static NEXT_TABLE: AtomicU64 = AtomicU64::new(1);

impl<'a> FuncLoader<'a> {
    /// A loader finding files on `raypath`.
    pub fn new(raypath: &'a RayPath) -> FuncLoader<'a> {
        FuncLoader {
            raypath,
            files: FxHashMap::default(),
            compiled: FxHashMap::default(),
            data: FxHashMap::default(),
            picts: FxHashMap::default(),
            table: NEXT_TABLE.fetch_add(1, Ordering::Relaxed),
            slots: 0,
        }
    }

    /// Where file `name` of kind `what` is on RAYPATH.
    pub fn find(&self, name: &str, what: FileKind) -> Result<PathBuf, PatternError> {
        self.raypath
            .find(name)
            .ok_or_else(|| PatternError::NotFound {
                what,
                name: name.into(),
                searched: self.raypath.searched(),
            })
    }

    /// The bytes of file `name` of kind `what`.
    pub fn read(&self, name: &str, what: FileKind) -> Result<Vec<u8>, PatternError> {
        let path = self.find(name, what)?;
        std::fs::read(&path).map_err(|e| PatternError::Unreadable {
            file: path.clone(),
            reason: e.to_string(),
        })
    }

    /// Data file `name` (Radiance's `getdata`), read once per scene.
    pub fn data(&mut self, name: &str) -> Result<Arc<DataArray>, PatternError> {
        if let Some(d) = self.data.get(name) {
            return Ok(d.clone());
        }
        let bytes = self.read(name, FileKind::Data)?;
        let d = Arc::new(DataArray::from_bytes(&bytes, name)?);
        self.data.insert(name.into(), d.clone());
        Ok(d)
    }

    /// Picture `name` as three data arrays (Radiance's `getpict`), read
    /// once per scene.
    pub fn picture(&mut self, name: &str) -> Result<Arc<Picture>, PatternError> {
        if let Some(d) = self.picts.get(name) {
            return Ok(d.clone());
        }
        let bytes = self.read(name, FileKind::Picture)?;
        let d = Arc::new(parse_pict(&bytes, name)?);
        self.picts.insert(name.into(), d.clone());
        Ok(d)
    }

    /// The definitions of function file `name` (found on RAYPATH).
    fn file(&mut self, name: &str) -> Result<Arc<Vec<Def>>, PatternError> {
        if let Some(d) = self.files.get(name) {
            return Ok(d.clone());
        }
        let path = self.find(name, FileKind::Function)?;
        let text = std::fs::read_to_string(&path).map_err(|e| PatternError::Unreadable {
            file: path.clone(),
            reason: e.to_string(),
        })?;
        let defs = Arc::new(crate::cal::parse_defs(&text, name)?);
        self.files.insert(name.into(), defs.clone());
        Ok(defs)
    }

    /// The code for `exprs` (each with its origin) against rayinit.cal and
    /// `file` (`.` for none), with a wrapper per function of `calls`
    /// taking `n` arguments.
    fn compile(
        &mut self,
        file: &str,
        exprs: &[(String, String)],
        calls: &[(&str, Option<usize>)],
    ) -> Result<(Arc<Compiled>, Calls), PatternError> {
        let mut prog = Program::new();
        prog.add_defs(self.file(RAYINIT)?.iter().cloned());
        if file != "." {
            prog.add_defs(self.file(file)?.iter().cloned());
        }
        let mut roots = exprs.to_vec();
        let (mut wrappers, mut texts) = (Vec::new(), Vec::new());
        for (k, (name, n)) in calls.iter().enumerate() {
            // A function of the scene's arguments: 3 arguments if its
            // definition takes 3 or more (Radiance's `fundefined`), else 1.
            let n = n.unwrap_or(match prog.params(name) {
                Some(p) if p >= 3 => 3,
                _ => 1,
            });
            let params: Vec<String> = (1..=n).map(|i| format!("x{i}")).collect();
            // Radiance's `funvalue` passes its n values whatever the
            // definition takes: one defined with fewer sees the first ones.
            let used = prog.params(name).map_or(n, |p| p.min(n));
            let wrapper = format!("radfarm`call{k}");
            let text = format!(
                "{wrapper}({}) : {name}({});",
                params.join(","),
                params[..used].join(",")
            );
            prog.add_defs(crate::cal::parse_defs(
                &text,
                &format!("string argument \"{name}\""),
            )?);
            roots.push((
                format!("{wrapper}({})", vec!["0"; n].join(",")),
                String::new(),
            ));
            wrappers.push((wrapper, n));
            texts.push(text);
        }
        // The wrappers' texts name the functions called: part of the key.
        let key = (
            file.to_string(),
            roots.iter().map(|e| e.0.clone()).chain(texts).collect(),
        );
        let code = match self.compiled.get(&key) {
            Some(c) => c.clone(),
            None => {
                let list: Vec<(&str, &str)> = roots
                    .iter()
                    .map(|(e, o)| (e.as_str(), o.as_str()))
                    .collect();
                let code = Arc::new(prog.compile(&list)?);
                self.compiled.insert(key, code.clone());
                code
            }
        };
        let slots = wrappers
            .iter()
            .map(|(w, n)| (code.func(w).expect("wrapper is reachable"), *n))
            .collect();
        Ok((code, slots))
    }

    /// Radiance's `getfunc(m, ff, ef, dofwd)`: string argument `ff` is the
    /// function file, those flagged in `ef` are expressions, and the words
    /// from the first one after them that starts with `-` are a transform.
    pub fn func(&mut self, p: &Primitive, ff: usize, ef: u32) -> Result<FuncMod, PatternError> {
        self.func_calls(p, ff, ef, &[])
    }

    /// [`FuncLoader::func`] with functions to call by name (`calls`: the
    /// name and its number of arguments, `None` for 1 or 3 as the
    /// definition takes), reached through [`FuncMod::call`].
    pub fn func_calls(
        &mut self,
        p: &Primitive,
        ff: usize,
        ef: u32,
        calls: &[(&str, Option<usize>)],
    ) -> Result<FuncMod, PatternError> {
        let na = p.sargs.len();
        let last_expr = (0..32).filter(|i| ef & (1 << i) != 0).max().unwrap_or(0);
        let want = (ff + 1).max(last_expr as usize + 1);
        if na < want {
            return Err(PatternError::TooFew { found: na, want });
        }
        let exprs: Vec<(String, String)> = (0..na)
            .filter(|&i| i < 32 && ef & (1 << i) != 0)
            .map(|i| (p.sargs[i].clone(), format!("string argument {}", i + 1)))
            .collect();
        let (code, calls) = self.compile(&p.sargs[ff], &exprs, calls)?;
        let start = (ff + 1).max(last_expr as usize + 1);
        let (bxp, fxp) = match (start..na).find(|&i| p.sargs[i].starts_with('-')) {
            None => (Xf::identity(), Xf::identity()),
            Some(i) => {
                let words = &p.sargs[i..];
                let (fwd, used) = parse_xf(words);
                if used != words.len() {
                    return Err(PatternError::BadTransform(words.join(" ")));
                }
                let mut fxp = fwd;
                fxp.sca = fxp.sca.abs();
                (inverse(&fwd), fxp)
            }
        };
        let slot = self.slots;
        self.slots += 1;
        let f = FuncMod {
            code,
            table: self.table,
            slot,
            bxp,
            fxp,
            args: p.rargs.clone().into(),
            calls,
        };
        self.trial(&f, &p.sargs[ff])?;
        Ok(f)
    }

    /// Evaluates every expression of `f` once for a ray at the origin, so
    /// that what fails for every ray (recursion without end, a missing
    /// real argument, a function used as a number) is an error now, not
    /// a count after the render. Domain and range warnings are not errors.
    fn trial(&self, f: &FuncMod, file: &str) -> Result<(), PatternError> {
        let ctx = ShadeContext {
            point: DVec3::ZERO,
            normal: DVec3::Z,
            dir: -DVec3::Z,
            back: false,
            surface: 0,
            flat: true,
            dist: 1.0,
            state: RayState::primary(),
            pcol: Color::ONE,
            pert: DVec3::ZERO,
        };
        let host = FuncHost {
            ctx: &ctx,
            f,
            extra: None,
        };
        let mut st = State::new(&f.code);
        for i in 0..f.code.roots.len() {
            f.code.eval(i, &mut st, &host);
            if let Some(e) = st.error.take() {
                return Err(PatternError::Run(self.locate(file, &e.message)));
            }
        }
        Ok(())
    }

    /// `message` prefixed with where the function it names in quotes is
    /// defined in `file` (or rayinit.cal), when it is.
    fn locate(&self, file: &str, message: &str) -> String {
        let name = message.rsplit('"').nth(1).unwrap_or("");
        let def = [file, RAYINIT]
            .iter()
            .filter_map(|f| self.files.get(*f))
            .flat_map(|d| d.iter())
            .find(|d| d.name == name);
        match def {
            Some(d) => format!("{}:{}:{}: {message}", d.file, d.pos.line, d.pos.col),
            None if file != "." => format!("{file}: {message}"),
            None => message.to_string(),
        }
    }
}

impl PatternTable {
    /// Reads every pattern, texture and mixture of `scene`, finding files
    /// on `raypath`; the first bad one is an error naming the primitive.
    pub fn build(scene: &SceneDescription, raypath: &RayPath) -> Result<PatternTable, SceneError> {
        PatternTable::build_with(scene, &mut FuncLoader::new(raypath))
    }

    /// [`PatternTable::build`] with a loader shared with the materials.
    pub fn build_with(
        scene: &SceneDescription,
        l: &mut FuncLoader,
    ) -> Result<PatternTable, SceneError> {
        use PrimType as T;
        let mut pats = Vec::with_capacity(scene.primitives.len());
        let mut seen: FxHashMap<&str, PrimIndex> = FxHashMap::default();
        for (i, p) in scene.primitives.iter().enumerate() {
            let lookup = |name: &str| -> Result<Option<PrimIndex>, PatternError> {
                match name {
                    "void" => Ok(None),
                    _ => seen
                        .get(name)
                        .map(|&m| Some(m))
                        .ok_or_else(|| PatternError::UndefinedModifier(name.into())),
                }
            };
            let made = match p.ptype {
                T::Brightfunc => l.func(p, 1, 0x1).map(Pattern::BrightFunc).map(Some),
                T::Colorfunc => l.func(p, 3, 0x7).map(Pattern::ColorFunc).map(Some),
                T::Texfunc => l.func(p, 3, 0x7).map(Pattern::TexFunc).map(Some),
                T::Mixfunc => (|| {
                    let (fore, back) = match p.sargs.as_slice() {
                        [a, b, ..] => (lookup(a)?, lookup(b)?),
                        s => {
                            return Err(PatternError::TooFew {
                                found: s.len(),
                                want: 4,
                            })
                        }
                    };
                    let f = l.func(p, 3, 0x4)?;
                    Ok(Some(Pattern::MixFunc { fore, back, f }))
                })(),
                _ => super::data::load_stored(l, p, &lookup),
            };
            pats.push(made.map_err(|e| e.at(p))?);
            if p.ptype.is_modifier() {
                seen.insert(&p.name, i);
            }
        }
        Ok(PatternTable::from_vec(pats))
    }
}
