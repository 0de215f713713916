//! The server's frames under assembly: pieces' pixel blocks are copied in,
//! and every pixel of every frame must be written exactly once (the check the
//! paper's server does implicitly when it writes the picture file in order,
//! as rpict.c does scanline by scanline).

use serde::{Deserialize, Serialize};

use crate::layout::Rect;
use crate::messages::PixelBlock;

/// One finished frame: `3 * width * height` f32, row 0 = top.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct FrameImage {
    /// Columns.
    pub width: u32,
    /// Rows.
    pub height: u32,
    /// RGB, row-major.
    pub rgb: Vec<f32>,
}

impl FrameImage {
    /// The pixel at (x, y).
    pub fn get(&self, x: u32, y: u32) -> [f32; 3] {
        let i = 3 * (y * self.width + x) as usize;
        [self.rgb[i], self.rgb[i + 1], self.rgb[i + 2]]
    }
}

/// A broken promise about the pixels.
#[derive(Debug, Clone, PartialEq, Eq, thiserror::Error)]
pub enum AssemblyError {
    /// A pixel came twice.
    #[error("frame {frame}: pixel ({x}, {y}) written twice")]
    Twice { frame: u32, x: u32, y: u32 },
    /// A pixel never came.
    #[error("frame {frame}: {missing} pixels never written, first at ({x}, {y})")]
    Missing {
        frame: u32,
        missing: u64,
        x: u32,
        y: u32,
    },
    /// A block that does not fit.
    #[error(
        "frame {frame}: block {rect:?} with {bytes} bytes does not fit a {width}x{height} frame"
    )]
    BadBlock {
        frame: u32,
        rect: Rect,
        bytes: usize,
        width: u32,
        height: u32,
    },
}

/// Frames being assembled.
#[derive(Clone, Debug)]
pub struct Assembly {
    frames: Vec<FrameImage>,
    written: Vec<Vec<u8>>,
}

impl Assembly {
    /// `frames` empty frames of `width x height`.
    pub fn new(frames: u32, width: u32, height: u32) -> Assembly {
        let n = (width * height) as usize;
        Assembly {
            frames: (0..frames)
                .map(|_| FrameImage {
                    width,
                    height,
                    rgb: vec![0.0; 3 * n],
                })
                .collect(),
            written: (0..frames).map(|_| vec![0; n]).collect(),
        }
    }

    /// Copies a block into `frame`; refuses a block that does not fit or
    /// that writes a pixel already written (nothing is copied then).
    pub fn write(&mut self, frame: u32, block: &PixelBlock) -> Result<(), AssemblyError> {
        let f = frame as usize;
        let r = block.rect;
        let img = self.frames.get(f);
        let (width, height) = img.map_or((0, 0), |i| (i.width, i.height));
        let fits = img.is_some()
            && r.x0 <= r.x1
            && r.y0 <= r.y1
            && r.x1 <= width
            && r.y1 <= height
            && block.data.0.len() as u64 == 12 * r.area();
        if !fits {
            let bytes = block.data.0.len();
            return Err(AssemblyError::BadBlock {
                frame,
                rect: r,
                bytes,
                width,
                height,
            });
        }
        for y in r.y0..r.y1 {
            for x in r.x0..r.x1 {
                if self.written[f][(y * width + x) as usize] != 0 {
                    return Err(AssemblyError::Twice { frame, x, y });
                }
            }
        }
        let mut i = 0;
        for y in r.y0..r.y1 {
            for x in r.x0..r.x1 {
                let at = (y * width + x) as usize;
                self.written[f][at] = 1;
                let rgb = block.rgb(i);
                self.frames[f].rgb[3 * at..3 * at + 3].copy_from_slice(&rgb);
                i += 1;
            }
        }
        Ok(())
    }

    /// The frames, if every pixel was written.
    pub fn finish(self) -> Result<Vec<FrameImage>, AssemblyError> {
        for (f, w) in self.written.iter().enumerate() {
            let missing = w.iter().filter(|&&c| c == 0).count() as u64;
            if missing > 0 {
                let first = w.iter().position(|&c| c == 0).unwrap_or(0) as u32;
                let width = self.frames[f].width;
                let (x, y) = (first % width, first / width);
                return Err(AssemblyError::Missing {
                    frame: f as u32,
                    missing,
                    x,
                    y,
                });
            }
        }
        Ok(self.frames)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn block(x0: u32, y0: u32, x1: u32, y1: u32, v: f32) -> PixelBlock {
        let r = Rect { x0, y0, x1, y1 };
        PixelBlock::from_rgb(r, &vec![[v, v, v]; r.area() as usize])
    }

    #[test]
    fn every_pixel_once() {
        let mut a = Assembly::new(1, 4, 2);
        a.write(0, &block(0, 0, 4, 1, 1.0)).unwrap();
        assert_eq!(
            a.write(0, &block(3, 0, 4, 2, 2.0)),
            Err(AssemblyError::Twice {
                frame: 0,
                x: 3,
                y: 0
            })
        );
        let err = a.clone().finish().unwrap_err();
        assert_eq!(
            err.to_string(),
            "frame 0: 4 pixels never written, first at (0, 1)"
        );
        a.write(0, &block(0, 1, 4, 2, 2.0)).unwrap();
        let f = a.finish().unwrap();
        assert_eq!(f[0].get(3, 0), [1.0; 3]);
        assert_eq!(f[0].get(3, 1), [2.0; 3]);
    }

    #[test]
    fn blocks_must_fit() {
        let mut a = Assembly::new(1, 4, 2);
        assert!(matches!(
            a.write(0, &block(0, 0, 5, 1, 1.0)),
            Err(AssemblyError::BadBlock { .. })
        ));
        assert!(matches!(
            a.write(1, &block(0, 0, 1, 1, 1.0)),
            Err(AssemblyError::BadBlock { .. })
        ));
        let mut short = block(0, 0, 2, 1, 1.0);
        short.data.0.pop();
        assert!(matches!(
            a.write(0, &short),
            Err(AssemblyError::BadBlock { .. })
        ));
    }
}
