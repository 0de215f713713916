//! Pictures: Radiance `.hdr` (RGBE), OpenEXR and tone-mapped PNG, and the
//! comparison of two pictures (Radiance's color.c, header.c; pfilt and
//! radcompare for [`compare`]).

pub mod compare;
mod exr;
pub mod hdr;
mod png;
pub mod rgbe;

use std::path::Path;

pub use self::exr::write_exr;
pub use self::hdr::{read_hdr, write_hdr, HdrHeader};
pub use self::png::{auto_exposure, parse_exposure, write_png};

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

/// Writes `img` in the format named by `path`'s extension: `.hdr`, `.pic`
/// (Radiance RGBE, with the `header` lines), `.exr` (f32 RGB) or `.png`
/// (8-bit sRGB, with `exposure` as a multiplier or, if `None`, the
/// automatic one of [`auto_exposure`]). A path of `-` writes `.hdr` to
/// standard output, as rpict does. The extension is not case sensitive.
pub fn write_by_extension(
    path: &Path,
    img: &Image,
    header: &[String],
    exposure: Option<f64>,
) -> Result<(), ImageError> {
    if path.as_os_str() == "-" {
        let stdout = std::io::stdout().lock();
        return write_hdr(std::io::BufWriter::new(stdout), img, header);
    }
    let shown = path.display().to_string();
    let in_file = |error| ImageError::InFile {
        path: shown.clone(),
        error: Box::new(error),
    };
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase)
        .unwrap_or_default();
    let create =
        || -> Result<_, ImageError> { Ok(std::io::BufWriter::new(std::fs::File::create(path)?)) };
    match ext.as_str() {
        "hdr" | "pic" => write_hdr(create().map_err(in_file)?, img, header).map_err(in_file),
        "exr" => write_exr(path, img).map_err(in_file),
        "png" => write_png(create().map_err(in_file)?, img, exposure).map_err(in_file),
        _ => Err(ImageError::Extension(shown.clone())),
    }
}

/// Reads a Radiance picture file (see [`read_hdr`]).
pub fn read_hdr_file(path: &Path) -> Result<(Image, HdrHeader), ImageError> {
    let in_file = |error| ImageError::InFile {
        path: path.display().to_string(),
        error: Box::new(error),
    };
    let file = std::fs::File::open(path).map_err(|e| in_file(e.into()))?;
    read_hdr(std::io::BufReader::new(file)).map_err(in_file)
}
