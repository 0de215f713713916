//! RGB colour as used throughout the renderer (Radiance's `COLOR`, color.h).
//!
//! Shading is done in f64; images store f32.

/// An RGB radiance or reflectance triple (Radiance's `COLOR`).
pub type Color = glam::DVec3;

/// Radiance's luminous efficacy weighting for its standard RGB primaries
/// (`bright()` in color.h): the photometric brightness of a colour.
#[inline]
pub fn bright(c: Color) -> f64 {
    0.265 * c.x + 0.670 * c.y + 0.065 * c.z
}

/// The plain mean of the three channels (Radiance 6's `scolor_mean`),
/// which its ambient Hessian normalises by since spectral rendering.
#[inline]
pub fn mean(c: Color) -> f64 {
    (c.x + c.y + c.z) / 3.0
}

/// Luminous efficacy of white light in Radiance, lumens per watt (`WHTEFFICACY`).
pub const WHTEFFICACY: f64 = 179.0;

/// Luminance in cd/m² of a radiance colour, as Radiance's `luminance()`.
#[inline]
pub fn luminance(c: Color) -> f64 {
    WHTEFFICACY * bright(c)
}
