//! Rendering options that shading and direct lighting read (the globals
//! of Radiance's rpict.c and renderopts.c: `-d*`, `-s*`, `-l*`, `-av`, `-i`,
//! `-bv`).

use crate::color::Color;

/// The rpict options that govern shading, with rpict's defaults.
///
/// Unsupported here (the lead lists them in `--help` and the README):
/// `-dr` (virtual source relays through mirrors) and `-dp` (virtual source
/// pretest density) are accepted but have no effect, since mirrors are not
/// virtual sources yet; a mirror still shows a light when a ray sees it.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RenderOptions {
    /// `-dj`: source jitter, 0 (aim at partition centres) to 1 (anywhere in
    /// the partition). Radiance's `dstrsrc`.
    pub dj: f64,
    /// `-ds`: source subdivision ratio, the largest partition size over its
    /// distance; 0 turns subdivision off. Radiance's `srcsizerat`.
    pub ds: f64,
    /// `-dt`: direct threshold; contributions below it (relative to the
    /// ray's value so far) are not shadow tested. Radiance's `shadthresh`.
    pub dt: f64,
    /// `-dc`: direct certainty, 0 to 1. Radiance's `shadcert`.
    pub dc: f64,
    /// `-dr`: source relays (accepted, not supported).
    pub dr: i32,
    /// `-dp`: virtual source pretest density (accepted, not supported).
    pub dp: i32,
    /// `-dv`: light sources are visible to view and specular rays.
    /// Radiance's `directvis`.
    pub dv: bool,
    /// `-st`: specular threshold; rough specular components at or below it
    /// are folded into the diffuse ambient term instead of sampled.
    /// Radiance's `specthresh`.
    pub st: f64,
    /// `-ss`: specular sampling; in [0, 1) it scales the jitter of a single
    /// sample (0 aims at the mirror direction), above 1.5 it is the number of
    /// samples (times the ray weight). Radiance's `specjitter`.
    pub ss: f64,
    /// `-lr`: maximum reflection depth; negative means Russian roulette
    /// with `|lr|` as a hard limit, zero Russian roulette without limit.
    /// Radiance's `maxdepth`.
    pub lr: i32,
    /// `-lw`: minimum ray weight. Radiance's `minweight`.
    pub lw: f64,
    /// `-av r g b`: the constant ambient radiance. Radiance's `ambval`.
    pub av: Color,
    /// `-i`: irradiance mode; view (and transferred) rays report the
    /// irradiance at the surfaces they hit. Radiance's `do_irrad`.
    pub irradiance: bool,
    /// `-bv`: back faces are visible (otherwise rays pass through them).
    /// Radiance's `backvis`.
    pub bv: bool,
}

impl Default for RenderOptions {
    /// rpict's defaults (rpict.c): `-dj 0 -ds .25 -dt .05 -dc .5 -dr 1
    /// -dp 512 -dv+ -st .15 -ss 1 -lr 7 -lw 1e-3 -av 0 0 0 -i- -bv+`.
    fn default() -> Self {
        RenderOptions {
            dj: 0.0,
            ds: 0.25,
            dt: 0.05,
            dc: 0.5,
            dr: 1,
            dp: 512,
            dv: true,
            st: 0.15,
            ss: 1.0,
            lr: 7,
            lw: 1e-3,
            av: Color::ZERO,
            irradiance: false,
            bv: true,
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn defaults_are_rpicts() {
        let o = RenderOptions::default();
        assert_eq!((o.dj, o.ds, o.dt, o.dc), (0.0, 0.25, 0.05, 0.5));
        assert_eq!((o.st, o.ss, o.lr, o.lw), (0.15, 1.0, 7, 1e-3));
        assert!(o.dv && o.bv && !o.irradiance);
    }
}
