//! OpenEXR output: the picture's f32 RGB values as they are, no exposure
//! applied (the `exr` crate).

use std::path::Path;

use super::{Image, ImageError};

/// Writes `img` as an OpenEXR file with f32 R, G and B channels.
pub fn write_exr(path: &Path, img: &Image) -> Result<(), ImageError> {
    if img.width == 0 || img.height == 0 {
        return Err(ImageError::Exr("cannot write an empty picture".into()));
    }
    exr::prelude::write_rgb_file(path, img.width, img.height, |x, y| {
        let [r, g, b] = img.get(x, y);
        (r, g, b)
    })
    .map_err(|e| ImageError::Exr(e.to_string()))
}
