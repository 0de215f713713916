//! Pictures: Radiance `.hdr` (RGBE), OpenEXR and tone-mapped PNG, and the
//! comparison of two pictures (Radiance's color.c, header.c; pfilt and
//! radcompare for [`compare`]).

pub mod compare;
mod formats;
pub mod hdr;
pub mod rgbe;

pub use self::formats::{
    auto_exposure, parse_exposure, read_hdr_file, srgb8, write_by_extension, write_exr, write_png,
    KEY_GREY,
};
pub use self::hdr::{read_hdr, write_hdr, HdrHeader};

/// The row (0 at the top) of rpict's scanline `y` (0 at the bottom) in a
/// picture `height` rows tall, and, the same arithmetic, the scanline of a
/// row: Radiance writes scanlines top first (`-Y height +X width`), while
/// rpict and `pict` count y from the bottom. Every conversion between the
/// two goes through here.
#[inline]
pub const fn flip_y(height: u32, y: u32) -> u32 {
    height - 1 - y
}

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

/// Why a picture could not be read, written or compared.
#[derive(Debug, thiserror::Error)]
pub enum ImageError {
    #[error("{0}")]
    Io(#[from] std::io::Error),
    /// Not a Radiance picture, or its header is broken.
    #[error("not a Radiance picture: {0}")]
    NotRadiance(String),
    /// A picture format other than RGBE.
    #[error("unsupported picture format \"{0}\" (only 32-bit_rle_rgbe is read)")]
    Format(String),
    /// A header line that cannot be read or written as given.
    #[error("bad header line \"{0}\"")]
    HeaderLine(String),
    #[error("bad resolution line \"{0}\"")]
    Resolution(String),
    #[error("picture of {width}x{height} pixels is too large")]
    TooLarge { width: usize, height: usize },
    #[error("picture ends early, in scanline {scanline} of {scanlines}")]
    Truncated { scanline: usize, scanlines: usize },
    #[error("corrupt picture: scanline {scanline}: {reason}")]
    Corrupt {
        scanline: usize,
        reason: &'static str,
    },
    /// The output file's extension names no format we write.
    #[error("cannot tell the picture format of \"{0}\": use .hdr, .pic, .exr or .png")]
    Extension(String),
    #[error("bad exposure \"{0}\": give a multiplier (4) or f-stops (+2, -1.5)")]
    Exposure(String),
    #[error("OpenEXR: {0}")]
    Exr(String),
    #[error("PNG: {0}")]
    Png(String),
    /// Two pictures to compare differ in size.
    #[error("pictures differ in size: {0}x{1} and {2}x{3}")]
    SizeMismatch(usize, usize, usize, usize),
    /// An error with the file it happened in.
    #[error("{path}: {error}")]
    InFile {
        path: String,
        error: Box<ImageError>,
    },
}
