//! The function materials with known answers: a constant function is
//! plastic's diffuse part plus a lobe of that size, metal tints it and
//! trans transmits it, data files are looked up where the coordinate
//! functions say, back faces are shaded as front ones, and BRTDfunc
//! passes shadow rays by its transmission expressions.

use super::brdf::{dirbrdf, BrdfDat};
use super::*;
use crate::scene::{parse_str, LoadOptions};
use crate::testkit::{LitScene, Shape};
use std::f64::consts::PI;

/// A RAYPATH of one temporary directory holding a small rayinit.cal and
/// `files`.
pub(super) fn lib(files: &[(&str, &str)]) -> (tempfile::TempDir, RayPath) {
    let dir = tempfile::tempdir().unwrap();
    let init = "sq(x) : x*x; abs(x) : if(x, x, -x); PI : 3.14159265358979323846;";
    std::fs::write(dir.path().join("rayinit.cal"), init).unwrap();
    for (name, text) in files {
        std::fs::write(dir.path().join(name), text).unwrap();
    }
    let rp = RayPath::new(vec![dir.path().to_path_buf()]);
    (dir, rp)
}

/// The scene of `text` and its material table, or the error's text.
pub(super) fn table(text: &str, rp: &RayPath) -> Result<(SceneDescription, MaterialTable), String> {
    let loaded = parse_str(text, "test.rad", &LoadOptions::default()).map_err(|e| e.to_string())?;
    let t = MaterialTable::build_with(&loaded.scene, rp).map_err(|e| e.to_string())?;
    Ok((loaded.scene, t))
}

const CAL: &str = "
k(lx, ly, lz, om) = .25;
side(lx, ly, lz, om) = Nz + Rdot;
th(x, y, z, o) = acos(z)*180/PI;
v(d, x, y, z, o) = d;
bad(lx, ly, lz, om) = sqrt(-1 - lz*lz);
";

/// A sun 40 degrees from the zenith (over +x), of radiance 100.
const SUN: &str =
    "void light sunl 0 0 3 100 100 100\nsunl source sun 0 0 4 .6427876 0 .7660444 2\n";

/// The value of a ray 30 degrees from the vertical onto the ground made
/// of the scene's last material, from above or from below; `-av .1`.
fn ground(mats: &str, below: bool) -> Color {
    let opts = RenderOptions {
        av: Color::splat(0.1),
        ..Default::default()
    };
    ground_with(mats, below, opts)
}

/// [`ground`] under options `opts`.
fn ground_with(mats: &str, below: bool, opts: RenderOptions) -> Color {
    let (_d, rp) = lib(&[("f.cal", CAL)]);
    let (scene, t) = table(&format!("{SUN}{mats}"), &rp).unwrap();
    let m = scene.primitives.len() - 1;
    let lit = LitScene::build_with(&scene, t, &[(0, 1)]).with(opts);
    let far = Shape::Disc {
        c: DVec3::splat(1e300),
        n: DVec3::Z,
        r: 0.0,
    };
    let mut tr = lit.tracer(vec![(far, 0), (Shape::ground(f64::INFINITY), m)]);
    let up = if below { 1.0 } else { -1.0 };
    let dir = DVec3::new(-0.5, 0.0, up * 0.75f64.sqrt());
    tr.view(&Ray::new(-dir * 2.0, dir))
}

#[test]
fn a_constant_function_is_plastic_plus_a_constant_lobe() {
    // Plastic without specular gives the source's ldot * omega * L / pi
    // times its colour (and -av times the colour).
    let c = Color::new(0.6, 0.5, 0.4);
    let plastic = ground("void plastic g 0 0 5 .6 .5 .4 0 0\n", false);
    let direct = (plastic - c * 0.1) / c * PI;
    let s = 0.2;
    let want = c * (1.0 - s) * direct / PI + Color::splat(0.25 * s) * direct + c * 0.1;
    let got = ground("void plasfunc g 2 k f.cal 0 4 .6 .5 .4 .2\n", false);
    assert!((got - want).abs().max_element() < 1e-12, "{got} vs {want}");
    // Metal tints the lobe with its colour; both take ambient light by
    // their whole colour, not by the diffuse part.
    let want = c * (1.0 - s) * direct / PI + c * (0.25 * s) * direct + c * 0.1;
    let got = ground("void metfunc g 2 k f.cal 0 4 .6 .5 .4 .2\n", false);
    assert!((got - want).abs().max_element() < 1e-12, "{got} vs {want}");
}

#[test]
fn transfunc_transmits_a_tinted_lobe_from_behind() {
    // Seen from below, the sun is behind: the diffuse and specular
    // transmitted parts, both tinted; ambient by the reflected fraction
    // on the viewer's side and by the transmitted one on the other.
    let c = Color::new(0.6, 0.5, 0.4);
    let plastic = ground("void plastic g 0 0 5 .6 .5 .4 0 0\n", false);
    let direct = (plastic - c * 0.1) / c * PI;
    let (s, t, ts) = (0.1, 0.5, 0.4);
    let trans = t * (1.0 - s);
    let tspec = trans * ts;
    let want = c * (trans - tspec) * direct / PI
        + c * (0.25 * tspec) * direct
        + c * (0.1 * (1.0 - trans))
        + c * (0.1 * trans);
    let got = ground("void transfunc g 2 k f.cal 0 6 .6 .5 .4 .1 .5 .4\n", true);
    assert!((got - want).abs().max_element() < 1e-12, "{got} vs {want}");
    // Opaque m_brdf2 types never light their back.
    let plasfunc = "void plasfunc g 2 k f.cal 0 4 .6 .5 .4 .2\n";
    let got = ground(plasfunc, true);
    assert!((got - c * 0.1).abs().max_element() < 1e-12, "{got}");
    // Under -bv- a back face is not there: the ray goes on to the black
    // background.
    let opts = RenderOptions {
        av: Color::splat(0.1),
        bv: false,
        ..Default::default()
    };
    assert_eq!(ground_with(plasfunc, true, opts), Color::ZERO);
}

#[test]
fn a_failing_function_leaves_the_diffuse_part() {
    let (_d, rp) = lib(&[("f.cal", CAL)]);
    let text = "void plasfunc m 2 bad f.cal\n0\n4 1 1 1 .5\n\
                void BRTDfunc b 10 sqrt(-1-Dz*Dz) 0 0 .5 .5 .5 bad 0 0 f.cal\n0\n9 0 0 0 0 0 0 0 0 0\n";
    let (_, t) = table(text, &rp).unwrap();
    let m = brdf_of(&t, 0);
    let ctx = hit(false);
    let nd = BrdfDat::new(m, &ctx);
    let before = crate::raytrace::peek_counts().func_errors;
    let c = dirbrdf(&nd, DVec3::Z, 0.01);
    assert_eq!(c, Color::splat(0.5 * 0.01 / PI));
    assert_eq!(crate::raytrace::peek_counts().func_errors - before, 1);
    // BRTDfunc checks its reflection and transmission apart: the shadow
    // ray still passes.
    let env = ShadeEnv {
        materials: &t,
        opts: &RenderOptions::default(),
    };
    let pass = shadow_pass(t.get(1).unwrap(), &ctx, &env);
    assert!(matches!(pass, ShadowPass::Through { factor, .. } if factor == Color::splat(0.5)));
}

/// A hit at the origin of the ground (or its back) by a ray going down
/// at 45 degrees toward +x.
fn hit(back: bool) -> ShadeContext {
    ShadeContext {
        point: DVec3::ZERO,
        normal: if back { -DVec3::Z } else { DVec3::Z },
        dir: DVec3::new(1.0, 0.0, -1.0).normalize(),
        back,
        surface: 0,
        flat: true,
        dist: 2.0,
        state: RayState::primary(),
        pcol: Color::ONE,
        pert: DVec3::ZERO,
    }
}

fn brdf_of(t: &MaterialTable, i: PrimIndex) -> &BrdfFunc {
    match t.get(i) {
        Some(Material::BrdfFunc(m)) => m,
        m => panic!("not a function material: {m:?}"),
    }
}

#[test]
fn back_faces_are_turned_toward_the_ray() {
    // The function sees Nz and Rdot of the turned surface: 1 + cos 45.
    let (_d, rp) = lib(&[("f.cal", CAL)]);
    let (_, t) = table("void plasfunc m 2 side f.cal\n0\n4 1 1 1 .5\n", &rp).unwrap();
    let m = brdf_of(&t, 0);
    let omega = 0.01;
    let want = 0.5 * omega / PI + (1.0 + 0.5f64.sqrt()) * 0.5 * omega;
    for back in [false, true] {
        let ctx = hit(back);
        let nd = BrdfDat::new(m, &ctx);
        let c = dirbrdf(&nd, DVec3::Z, omega);
        assert!((c.x - want).abs() < 1e-15, "back {back}: {} vs {want}", c.x);
        // A source under the surface (as the ray sees it) gives nothing.
        assert_eq!(dirbrdf(&nd, -DVec3::Z, omega), Color::ZERO);
    }
}

#[test]
fn data_values_are_interpolated_where_the_coordinates_say() {
    // A 1-D data file over the source's angle from the normal: linear
    // from 0 at 0 degrees to .9 at 90, so .45 at 45.
    let data = ("lin.dat", "1\n0 90 4\n0 .3 .6 .9\n");
    let (_d, rp) = lib(&[("f.cal", CAL), data]);
    let text = "void plasdata m 4 v lin.dat f.cal th\n0\n4 1 1 1 .5\n";
    let (_, t) = table(text, &rp).unwrap();
    let m = brdf_of(&t, 0);
    let ctx = hit(false);
    let nd = BrdfDat::new(m, &ctx);
    let omega = 0.01;
    let ldir = DVec3::new(1.0, 0.0, 1.0).normalize();
    let ldot = 0.5f64.sqrt();
    let want = 0.5 * ldot * omega / PI + 0.45 * 0.5 * ldot * omega;
    let c = dirbrdf(&nd, ldir, omega);
    // (Data files hold single precision.)
    assert!((c.x - want).abs() < 1e-7 * want, "{} vs {want}", c.x);
}

#[test]
fn brtdfunc_passes_shadows_by_its_transmission() {
    let (_d, rp) = lib(&[("f.cal", CAL)]);
    let text = "void BRTDfunc b 10 0 0 0 .5 .25*CrP abs(Dz) 0 0 0 f.cal\n0\n9 0 0 0 0 0 0 0 0 0\n\
                void BRTDfunc z 10 0 0 0 0 0 0 0 0 0 .\n0\n9 0 0 0 0 0 0 0 0 0\n\
                void transfunc t 2 k f.cal\n0\n6 1 1 1 0 1 1\n";
    let (_, t) = table(text, &rp).unwrap();
    let env = ShadeEnv {
        materials: &t,
        opts: &RenderOptions::default(),
    };
    let mut ctx = hit(true);
    ctx.pcol = Color::splat(0.8);
    let pass = shadow_pass(t.get(0).unwrap(), &ctx, &env);
    let ShadowPass::Through { factor, dir, .. } = pass else {
        panic!("{pass:?}")
    };
    let want = Color::new(0.5, 0.2, 0.5f64.sqrt());
    assert!((factor - want).abs().max_element() < 1e-15, "{factor}");
    assert_eq!(dir, ctx.dir);
    // Zero transmission stops it; transfunc is opaque.
    assert_eq!(
        shadow_pass(t.get(1).unwrap(), &ctx, &env),
        ShadowPass::Blocked
    );
    assert_eq!(
        shadow_pass(t.get(2).unwrap(), &ctx, &env),
        ShadowPass::Blocked
    );
}

#[test]
fn materials_of_one_file_keep_their_own_functions() {
    // The loader shares compiled code between modifiers of one file with
    // the same expressions; the functions called are part of that.
    let (_d, rp) = lib(&[("f.cal", CAL)]);
    let text = "void plasfunc a 2 k f.cal\n0\n4 1 1 1 .5\n\
                void plasfunc b 2 side f.cal\n0\n4 1 1 1 .5\n";
    let (_, t) = table(text, &rp).unwrap();
    let ctx = hit(false);
    let lobe = |i| {
        let nd = BrdfDat::new(brdf_of(&t, i), &ctx);
        dirbrdf(&nd, DVec3::Z, 1.0).x - 0.5 / PI
    };
    assert!((lobe(0) - 0.25 * 0.5).abs() < 1e-12, "{}", lobe(0));
    let side = (1.0 + 0.5f64.sqrt()) * 0.5;
    assert!((lobe(1) - side).abs() < 1e-12, "{}", lobe(1));
}
