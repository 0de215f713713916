//! radfarm: a renderer for Radiance scenes.
//!
//! The modules follow Radiance's own split of the renderer (see
//! `../shared/DESIGN.md` section 2): `scene` reads scene files (readobj.c),
//! `object` holds the surfaces (o_face.c, o_cone.c), `accel` the BVH that
//! stands in for Radiance's octree, `ambient` the indirect calculation and
//! its shared cache (ambient.c, ambcomp.c, ambio.c), `view` the view types
//! (image.c), `image` the picture formats (color.c, header.c), `pict`
//! rpict's pixel sampling (rpict.c), `cal` the function language
//! (calcomp), `data` Radiance's data files and pictures as interpolated
//! arrays (data.c), `text` the text patterns and their fonts (text.c,
//! font.c), `pattern` the patterns, textures and mixtures that use them
//! (p_func.c, t_func.c, mx_func.c ...), `bundle` the expanded scene and
//! data files a server ships to its workers, `farm` the renderer as the
//! actor system sees it (cost maps, job set-up, transport set-up), and
//! `cli` the `render` command.

pub mod accel;
pub mod ambient;
pub mod bundle;
pub mod cal;
pub mod cli;
pub mod color;
pub mod data;
pub mod farm;
pub mod image;
pub mod material;
pub mod object;
pub mod pattern;
pub mod pict;
pub mod random;
pub mod raytrace;
pub mod render;
pub mod scene;
pub mod source;
#[cfg(test)]
pub(crate) mod testkit;
pub mod text;
pub mod view;
