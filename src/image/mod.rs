//! Pictures: Radiance `.hdr` (RGBE), OpenEXR and tone-mapped PNG
//! (Radiance's color.c, header.c).

/// A floating-point RGB picture. Row 0 is the top row, as in a Radiance file
/// written `-Y height +X width`; Radiance's pixel `y` (0 at the bottom) is
/// row `height - 1 - y`.
#[derive(Clone, Debug, PartialEq)]
pub struct Image {
    pub width: usize,
    pub height: usize,
    /// Row-major, top row first.
    pub pixels: Vec<[f32; 3]>,
}

impl Image {
    /// A black picture.
    pub fn new(width: usize, height: usize) -> Self {
        Image {
            width,
            height,
            pixels: vec![[0.0; 3]; width * height],
        }
    }

    /// The pixel in column `x` of row `row` (row 0 at the top).
    #[inline]
    pub fn get(&self, x: usize, row: usize) -> [f32; 3] {
        self.pixels[row * self.width + x]
    }

    #[inline]
    pub fn set(&mut self, x: usize, row: usize, c: [f32; 3]) {
        self.pixels[row * self.width + x] = c;
    }
}
