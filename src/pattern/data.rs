//! The stored patterns (Radiance's p_data.c, t_data.c, mx_data.c and
//! text.c): data files and pictures interpolated at coordinates the
//! modifier's expressions give, passed through its named functions; and
//! text drawn from a font. Set-up here, evaluation in [`apply_stored`].

use super::func::{apply_vector, Extra, FuncMod};
use super::load::{FuncLoader, PatternError};
use super::{Applied, Pattern};
use crate::color::Color;
use crate::data::{DataArray, Picture};
use crate::raytrace::ShadeContext;
use crate::scene::raypath::FileKind;
use crate::scene::{PrimIndex, PrimType, Primitive};
use crate::text::{text_file_lines, Font, Site, TextArgs, TextPattern, TextSource, TextValue};
use glam::DVec3;
use std::sync::Arc;

/// Expression flags for `n` coordinates starting at string argument `at`.
fn coords(n: usize, at: usize) -> u32 {
    ((1u32 << n) - 1) << at
}

impl FuncLoader<'_> {
    /// Data file `sargs[i]` of `p`, checked to have `nd` dimensions when
    /// given.
    fn data_arg(
        &mut self,
        p: &Primitive,
        i: usize,
        nd: Option<usize>,
    ) -> Result<Arc<DataArray>, PatternError> {
        let name = p.sargs.get(i).ok_or(PatternError::TooFew {
            found: p.sargs.len(),
            want: i + 1,
        })?;
        let d = self.data(name)?;
        match nd {
            Some(want) if d.nd() != want => Err(PatternError::Dimensions {
                what: "data file",
                file: name.clone(),
                found: d.nd(),
                want,
            }),
            _ => Ok(d),
        }
    }

    /// The font of a text pattern, parsed once.
    fn font(&mut self, name: &str) -> Result<Arc<Font>, PatternError> {
        let bytes = self.read(name, FileKind::Font)?;
        let text = String::from_utf8_lossy(&bytes);
        Font::parse(&text, name)
            .map(Arc::new)
            .map_err(|e| PatternError::Text(e.to_string()))
    }
}

/// Reads a stored pattern of type `p.ptype`; `lookup` resolves modifier
/// names (Radiance's `lastmod`).
pub(super) fn load_stored(
    l: &mut FuncLoader,
    p: &Primitive,
    lookup: &dyn Fn(&str) -> Result<Option<PrimIndex>, PatternError>,
) -> Result<Option<Pattern>, PatternError> {
    use PrimType as T;
    let too_few = |want: usize| {
        if p.sargs.len() < want {
            Err(PatternError::TooFew {
                found: p.sargs.len(),
                want,
            })
        } else {
            Ok(())
        }
    };
    let sides = |p: &Primitive| -> Result<(Option<PrimIndex>, Option<PrimIndex>), PatternError> {
        Ok((lookup(&p.sargs[0])?, lookup(&p.sargs[1])?))
    };
    Ok(Some(match p.ptype {
        T::Brightdata => {
            too_few(4)?;
            let data = l.data_arg(p, 1, None)?;
            let f = l.func_calls(p, 2, coords(data.nd(), 3), &[(&p.sargs[0], Some(1))])?;
            Pattern::BrightData { f, data }
        }
        T::Colordata | T::Texdata => {
            too_few(8)?;
            let first = l.data_arg(p, 3, None)?;
            let nd = first.nd();
            let data = [
                first,
                l.data_arg(p, 4, Some(nd))?,
                l.data_arg(p, 5, Some(nd))?,
            ];
            let n = if p.ptype == T::Texdata { Some(3) } else { None };
            let calls: Vec<(&str, Option<usize>)> =
                (0..3).map(|i| (p.sargs[i].as_str(), n)).collect();
            let f = l.func_calls(p, 6, coords(nd, 7), &calls)?;
            match p.ptype {
                T::Colordata => Pattern::ColorData { f, data },
                _ => Pattern::TexData { f, data },
            }
        }
        T::Colorpict => {
            too_few(7)?;
            let pict = l.picture(&p.sargs[3])?;
            let calls: Vec<(&str, Option<usize>)> =
                (0..3).map(|i| (p.sargs[i].as_str(), None)).collect();
            let f = l.func_calls(p, 4, 0x3 << 5, &calls)?;
            Pattern::ColorPict { f, pict }
        }
        T::Mixdata => {
            too_few(6)?;
            let (fore, back) = sides(p)?;
            let data = l.data_arg(p, 3, None)?;
            let f = l.func_calls(p, 4, coords(data.nd(), 5), &[(&p.sargs[2], Some(1))])?;
            Pattern::MixData {
                fore,
                back,
                f,
                data,
            }
        }
        T::Mixpict => {
            too_few(7)?;
            let (fore, back) = sides(p)?;
            let pict = l.picture(&p.sargs[3])?;
            let f = l.func_calls(p, 4, 0x3 << 5, &[(&p.sargs[2], Some(3))])?;
            Pattern::MixPict {
                fore,
                back,
                f,
                pict,
            }
        }
        T::Brighttext | T::Colortext | T::Mixtext => {
            let site = Site::of(p);
            let text_err = |e: crate::text::TextError| PatternError::Text(e.to_string());
            let args = TextArgs::parse(&site, &p.sargs).map_err(text_err)?;
            let font = l.font(&args.font_file)?;
            let lines = match &args.text {
                TextSource::File(name) => text_file_lines(&l.read(name, FileKind::Text)?),
                TextSource::Line(line) => vec![line.as_bytes().to_vec()],
            };
            let text = TextPattern::new(&site, &args, font, lines, &p.rargs).map_err(text_err)?;
            let (fore, back) = match &args.modifiers {
                Some((f, b)) => (lookup(f)?, lookup(b)?),
                None => (None, None),
            };
            Pattern::Text {
                text: Arc::new(text),
                fore,
                back,
            }
        }
        _ => return Ok(None),
    }))
}

/// Interpolates `data` at the first `nd` expressions of `f`.
fn at(f: &FuncMod, data: &DataArray, ctx: &ShadeContext, extra: Option<&Extra>) -> Option<f64> {
    let mut pt = [0.0; crate::data::MAXDDIM];
    let pt = &mut pt[..data.nd()];
    f.eval_into(pt, ctx, extra).then(|| data.value(pt))
}

/// A picture's pixel at the two expressions of `f` (Radiance passes them
/// in y-major order: the first is x).
fn pixel(
    f: &FuncMod,
    pict: &Picture,
    ctx: &ShadeContext,
    extra: Option<&Extra>,
) -> Option<[f64; 3]> {
    let [x, y] = f.eval::<2>(ctx, extra)?;
    Some(std::array::from_fn(|c| pict.value(c, x, y)))
}

/// Calls `f`'s function `k` on one value, or on all three when it takes
/// three (Radiance's `fundefined(name) < 3`).
fn through(
    f: &FuncMod,
    k: usize,
    v: &[f64; 3],
    ctx: &ShadeContext,
    extra: Option<&Extra>,
) -> Option<f64> {
    match f.calls[k].1 {
        3 => f.call(k, v, ctx, extra),
        _ => f.call(k, &v[k..=k], ctx, extra),
    }
}

/// Applies a stored pattern (the data, picture and text types).
pub(super) fn apply_stored(p: &Pattern, ctx: &mut ShadeContext, extra: Option<&Extra>) -> Applied {
    let mix = |fore, back, coef: Option<f64>| Applied::Mix {
        fore,
        back,
        coef: coef.unwrap_or(0.0),
    };
    match p {
        Pattern::BrightData { f, data } => {
            if let Some(v) = at(f, data, ctx, extra).and_then(|v| f.call(0, &[v], ctx, extra)) {
                ctx.pcol *= v;
            }
        }
        Pattern::ColorData { f, data } => {
            let vals = (|| {
                Some([
                    at(f, &data[0], ctx, extra)?,
                    at(f, &data[1], ctx, extra)?,
                    at(f, &data[2], ctx, extra)?,
                ])
            })();
            let col = vals.and_then(|v| {
                Some(Color::new(
                    through(f, 0, &v, ctx, extra)?,
                    through(f, 1, &v, ctx, extra)?,
                    through(f, 2, &v, ctx, extra)?,
                ))
            });
            if let Some(c) = col {
                ctx.pcol *= c;
            }
        }
        Pattern::ColorPict { f, pict } => {
            let col = pixel(f, pict, ctx, extra).and_then(|v| {
                Some(Color::new(
                    through(f, 0, &v, ctx, extra)?,
                    through(f, 1, &v, ctx, extra)?,
                    through(f, 2, &v, ctx, extra)?,
                ))
            });
            if let Some(c) = col {
                ctx.pcol *= c;
            }
        }
        Pattern::TexData { f, data } => {
            let vals = (|| {
                Some([
                    at(f, &data[0], ctx, extra)?,
                    at(f, &data[1], ctx, extra)?,
                    at(f, &data[2], ctx, extra)?,
                ])
            })();
            let disp = vals.and_then(|v| {
                Some(DVec3::new(
                    f.call(0, &v, ctx, extra)?,
                    f.call(1, &v, ctx, extra)?,
                    f.call(2, &v, ctx, extra)?,
                ))
            });
            if let Some(d) = disp {
                ctx.pert += apply_vector(&f.fxp, d) / f.fxp.sca;
            }
        }
        Pattern::MixData {
            fore,
            back,
            f,
            data,
        } => {
            let c = at(f, data, ctx, extra).and_then(|v| f.call(0, &[v], ctx, extra));
            return mix(*fore, *back, c);
        }
        Pattern::MixPict {
            fore,
            back,
            f,
            pict,
        } => {
            let c = pixel(f, pict, ctx, extra).and_then(|v| f.call(0, &v, ctx, extra));
            return mix(*fore, *back, c);
        }
        Pattern::Text { text, fore, back } => match text.value(ctx.point) {
            TextValue::Bright(v) => ctx.pcol *= v,
            TextValue::Color(c) => ctx.pcol *= c,
            TextValue::Modifier(_) => {
                let coef = if text.inside(ctx.point) { 1.0 } else { 0.0 };
                return mix(*fore, *back, Some(coef));
            }
        },
        _ => unreachable!("not a stored pattern"),
    }
    Applied::Next
}
