//! The CPU-side image type that rendered faces and references are compared in.

use std::sync::OnceLock;

/// Linear-light RGBA float image, row-major, top row first (wgpu's framebuffer origin).
///
/// The fields are public so that read-back code can fill `pixels` directly; an image
/// whose `pixels.len()` is not `width * height` is treated as malformed by
/// [`compare`](crate::compare), which reports it as a size mismatch instead of panicking.
#[derive(Clone, Debug, PartialEq)]
pub struct FloatImage {
    pub width: u32,
    pub height: u32,
    pub pixels: Vec<[f32; 4]>,
}

/// Colour that [`FloatImage::to_rgba8`] shows for a pixel holding a NaN, chosen because no
/// plausible rendering is pure magenta, so NaNs stand out in a report.
pub const NAN_RGBA8: [u8; 4] = [255, 0, 255, 255];

/// Colour that [`FloatImage::to_rgba8`] shows for a pixel holding +Inf or -Inf.
pub const INF_RGBA8: [u8; 4] = [0, 255, 255, 255];

impl FloatImage {
    /// Creates a `width` x `height` image with every pixel set to `fill`.
    pub fn new(width: u32, height: u32, fill: [f32; 4]) -> Self {
        Self {
            width,
            height,
            pixels: vec![fill; width as usize * height as usize],
        }
    }

    /// Creates an image by evaluating `f(x, y)` for every pixel, top row first.
    pub fn from_fn(width: u32, height: u32, mut f: impl FnMut(u32, u32) -> [f32; 4]) -> Self {
        let mut pixels = Vec::with_capacity(width as usize * height as usize);
        for y in 0..height {
            for x in 0..width {
                pixels.push(f(x, y));
            }
        }
        Self {
            width,
            height,
            pixels,
        }
    }

    /// Returns whether `pixels` holds exactly `width * height` entries.
    ///
    /// The fields are public, so this cannot be an invariant of the type; the comparison
    /// checks it so that a broken read-back fails a face instead of crashing the grader.
    pub fn is_consistent(&self) -> bool {
        (self.width as u64) * (self.height as u64) == self.pixels.len() as u64
    }

    /// Returns the pixel at column `x`, row `y` (row 0 is the top row).
    ///
    /// # Panics
    ///
    /// Panics if `x` or `y` is outside the image, because a silent clamp would hide an
    /// indexing bug in the caller.
    pub fn get(&self, x: u32, y: u32) -> [f32; 4] {
        assert!(
            x < self.width && y < self.height,
            "pixel ({x}, {y}) is outside a {}x{} image",
            self.width,
            self.height
        );
        self.pixels[y as usize * self.width as usize + x as usize]
    }

    /// Returns the image mirrored left to right (column `x` becomes `width - 1 - x`).
    pub fn flipped_horizontally(&self) -> Self {
        let w = self.width as usize;
        let mut pixels = Vec::with_capacity(self.pixels.len());
        for row in self.pixels.chunks_exact(w.max(1)) {
            pixels.extend(row.iter().rev());
        }
        Self {
            width: self.width,
            height: self.height,
            pixels,
        }
    }

    /// Returns the image mirrored top to bottom (row `y` becomes `height - 1 - y`).
    pub fn flipped_vertically(&self) -> Self {
        let w = self.width as usize;
        let mut pixels = Vec::with_capacity(self.pixels.len());
        for row in self.pixels.chunks_exact(w.max(1)).rev() {
            pixels.extend_from_slice(row);
        }
        Self {
            width: self.width,
            height: self.height,
            pixels,
        }
    }

    /// Returns the image rotated by 90 degrees clockwise.
    ///
    /// Cube faces are square, which is what the diagnosis needs; a non-square image is
    /// rotated too, and its width and height swap.
    pub fn rotated_90(&self) -> Self {
        // The output pixel (x, y) shows the input pixel (y, h - 1 - x): the bottom-left
        // input corner ends up top-left, which is a clockwise turn.
        let h = self.height;
        self.remapped(self.height, self.width, |x, y| (y, h - 1 - x))
    }

    /// Returns the image rotated by 180 degrees.
    pub fn rotated_180(&self) -> Self {
        let mut pixels = self.pixels.clone();
        pixels.reverse();
        Self {
            width: self.width,
            height: self.height,
            pixels,
        }
    }

    /// Returns the image rotated by 270 degrees clockwise (90 degrees counter-clockwise).
    pub fn rotated_270(&self) -> Self {
        let w = self.width;
        self.remapped(self.height, self.width, |x, y| (w - 1 - y, x))
    }

    /// Returns the image mirrored about its main diagonal (pixel (x, y) moves to (y, x)).
    pub fn transposed(&self) -> Self {
        self.remapped(self.height, self.width, |x, y| (y, x))
    }

    /// Returns the image mirrored about its anti-diagonal (the one from top-right to
    /// bottom-left).
    pub fn anti_transposed(&self) -> Self {
        let (w, h) = (self.width, self.height);
        self.remapped(h, w, |x, y| (w - 1 - y, h - 1 - x))
    }

    /// Builds a `width` x `height` image whose pixel (x, y) is this image's pixel
    /// `source(x, y)`; all the square symmetries are written in terms of it so that each
    /// one is a single, checkable coordinate formula.
    fn remapped(&self, width: u32, height: u32, source: impl Fn(u32, u32) -> (u32, u32)) -> Self {
        let sw = self.width as usize;
        Self::from_fn(width, height, |x, y| {
            let (sx, sy) = source(x, y);
            self.pixels[sy as usize * sw + sx as usize]
        })
    }

    /// Returns tightly packed RGBA8 bytes, sRGB-encoded, ready to be written as a PNG.
    ///
    /// Colour channels are clamped to [0, 1] and then sRGB-encoded; alpha is stored
    /// linearly, as PNG expects. A pixel with a NaN in any channel is shown as
    /// [`NAN_RGBA8`] and one with an infinity (but no NaN) as [`INF_RGBA8`], because an
    /// 8-bit image would otherwise hide them, which is exactly what a float target is
    /// read back to reveal.
    pub fn to_rgba8(&self) -> Vec<u8> {
        let mut out = Vec::with_capacity(self.pixels.len() * 4);
        for p in &self.pixels {
            let rgba = match classify(*p) {
                Finiteness::Nan => NAN_RGBA8,
                Finiteness::Inf => INF_RGBA8,
                Finiteness::Finite => [
                    linear_to_srgb8(p[0]),
                    linear_to_srgb8(p[1]),
                    linear_to_srgb8(p[2]),
                    unorm8(p[3]),
                ],
            };
            out.extend_from_slice(&rgba);
        }
        out
    }
}

/// Whether a pixel is finite; NaN takes precedence over Inf so that every non-finite
/// pixel is counted exactly once.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub(crate) enum Finiteness {
    Finite,
    Nan,
    Inf,
}

/// Classifies a pixel by all four channels: a NaN written to alpha is as much a shader
/// bug as one written to a colour channel, even though alpha is not compared.
pub(crate) fn classify(p: [f32; 4]) -> Finiteness {
    if p.iter().any(|c| c.is_nan()) {
        Finiteness::Nan
    } else if p.iter().any(|c| c.is_infinite()) {
        Finiteness::Inf
    } else {
        Finiteness::Finite
    }
}

/// Converts a linear value in [0, 1] (clamped) to an 8-bit unorm with round-to-nearest.
fn unorm8(v: f32) -> u8 {
    // `as` saturates and maps NaN to 0, and the clamp makes the rounding exact.
    (v.clamp(0.0, 1.0) * 255.0 + 0.5) as u8
}

/// Encodes a linear value as an 8-bit sRGB code, clamping to [0, 1].
///
/// Instead of evaluating the sRGB curve per channel, this counts how many of the 255
/// decision boundaries (the linear values whose encoding lies exactly half-way between two
/// codes, computed once in f64) lie at or below `v`. That gives the correctly rounded
/// code without a `powf` per channel, which matters because every comparison encodes
/// both images for FLIP. A 4096-entry table gives the count at the start of `v`'s bin;
/// the curve's steepest slope is under one code per bin, so at most one boundary more
/// has to be tested, but the loop does not rely on that. NaN encodes as 0; callers that
/// care map NaN themselves first.
pub(crate) fn linear_to_srgb8(v: f32) -> u8 {
    if v.is_nan() || v <= 0.0 {
        return 0;
    }
    if v >= 1.0 {
        return 255;
    }
    let tables = srgb_tables();
    // Scaling by a power of two is exact, so the bin start `bin / BINS` is at most `v`
    // and the table's count is a lower bound for `v`'s.
    let bin = (v * SRGB_BINS as f32) as usize;
    let mut code = tables.bin_start[bin] as usize;
    while code < 255 && tables.bounds[code] <= v {
        code += 1;
    }
    code as u8
}

const SRGB_BINS: usize = 4096;

struct SrgbTables {
    /// The 255 linear values at which the rounded sRGB code steps from `k` to `k + 1`.
    bounds: [f32; 255],
    /// For each bin `i`, the code of the linear value `i / SRGB_BINS`.
    bin_start: [u8; SRGB_BINS],
}

fn srgb_tables() -> &'static SrgbTables {
    static TABLES: OnceLock<SrgbTables> = OnceLock::new();
    TABLES.get_or_init(|| {
        let mut bounds = [0.0f32; 255];
        for (k, b) in bounds.iter_mut().enumerate() {
            *b = srgb_to_linear_f64((k as f64 + 0.5) / 255.0) as f32;
        }
        let mut bin_start = [0u8; SRGB_BINS];
        for (i, c) in bin_start.iter_mut().enumerate() {
            let start = i as f32 / SRGB_BINS as f32;
            *c = bounds.partition_point(|&b| b <= start) as u8;
        }
        SrgbTables { bounds, bin_start }
    })
}

/// The sRGB decoding curve (IEC 61966-2-1), used to place the encoding boundaries.
fn srgb_to_linear_f64(s: f64) -> f64 {
    if s <= 0.04045 {
        s / 12.92
    } else {
        ((s + 0.055) / 1.055).powf(2.4)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// An image in which every pixel is distinct, so that any wrong coordinate formula in
    /// a transform shows up.
    fn numbered(w: u32, h: u32) -> FloatImage {
        FloatImage::from_fn(w, h, |x, y| [x as f32, y as f32, 0.0, 1.0])
    }

    fn srgb_reference(v: f32) -> u8 {
        let v = v.clamp(0.0, 1.0) as f64;
        let s = if v <= 0.0031308 {
            v * 12.92
        } else {
            1.055 * v.powf(1.0 / 2.4) - 0.055
        };
        (s * 255.0).round() as u8
    }

    #[test]
    fn new_and_get() {
        let img = FloatImage::new(3, 2, [0.25, 0.5, 0.75, 1.0]);
        assert_eq!(img.pixels.len(), 6);
        assert!(img.is_consistent());
        assert_eq!(img.get(2, 1), [0.25, 0.5, 0.75, 1.0]);
        let n = numbered(3, 2);
        assert_eq!(n.get(2, 1), [2.0, 1.0, 0.0, 1.0]);
    }

    #[test]
    #[should_panic(expected = "outside")]
    fn get_out_of_range_panics() {
        FloatImage::new(2, 2, [0.0; 4]).get(2, 0);
    }

    #[test]
    fn mirrors() {
        let n = numbered(3, 2);
        let h = n.flipped_horizontally();
        assert_eq!(h.get(0, 0), n.get(2, 0));
        assert_eq!(h.get(2, 1), n.get(0, 1));
        let v = n.flipped_vertically();
        assert_eq!(v.get(0, 0), n.get(0, 1));
        assert_eq!(v.get(2, 1), n.get(2, 0));
        assert_eq!(h.flipped_horizontally(), n);
        assert_eq!(v.flipped_vertically(), n);
    }

    #[test]
    fn rotation_is_clockwise() {
        let n = numbered(4, 4);
        let r = n.rotated_90();
        // Clockwise: the top-left corner moves to the top-right, the bottom-left to the
        // top-left.
        assert_eq!(r.get(3, 0), n.get(0, 0));
        assert_eq!(r.get(0, 0), n.get(0, 3));
        assert_eq!(r.get(3, 3), n.get(3, 0));
        assert_eq!(r.rotated_90(), n.rotated_180());
        assert_eq!(r.rotated_90().rotated_90(), n.rotated_270());
        assert_eq!(n.rotated_270().rotated_90(), n);
        assert_eq!(
            n.rotated_180(),
            n.flipped_horizontally().flipped_vertically()
        );
    }

    #[test]
    fn rotation_of_non_square_swaps_size() {
        let n = numbered(3, 2);
        let r = n.rotated_90();
        assert_eq!((r.width, r.height), (2, 3));
        assert_eq!(r.get(1, 0), n.get(0, 0));
        assert_eq!(r.rotated_270(), n);
        assert_eq!(n.rotated_270().rotated_90(), n);
    }

    #[test]
    fn transposes() {
        let n = numbered(4, 4);
        assert_eq!(n.transposed().get(1, 3), n.get(3, 1));
        assert_eq!(n.transposed(), n.rotated_90().flipped_horizontally());
        assert_eq!(n.anti_transposed(), n.rotated_90().flipped_vertically());
        assert_eq!(n.anti_transposed().anti_transposed(), n);
    }

    #[test]
    fn empty_image_transforms() {
        let e = FloatImage::new(0, 0, [0.0; 4]);
        assert_eq!(e.flipped_horizontally(), e);
        assert_eq!(e.flipped_vertically(), e);
        assert_eq!(e.rotated_90(), e);
        assert!(e.to_rgba8().is_empty());
    }

    #[test]
    fn srgb_encoding_matches_the_curve() {
        for i in 0..=10_000 {
            let v = i as f32 / 10_000.0;
            let got = linear_to_srgb8(v);
            let want = srgb_reference(v);
            // The boundary table is exact in f64; the reference computes the curve
            // forwards, and the two may only disagree where `v` sits on a boundary.
            assert!(got.abs_diff(want) <= 1, "v={v}: {got} vs {want}");
        }
        // The table shortcut must agree with a plain search of the boundaries everywhere,
        // including just either side of every boundary.
        let bounds = &srgb_tables().bounds;
        let plain = |v: f32| bounds.partition_point(|&b| b <= v) as u8;
        for &b in bounds.iter() {
            for v in [
                b,
                f32::from_bits(b.to_bits() - 1),
                f32::from_bits(b.to_bits() + 1),
            ] {
                assert_eq!(linear_to_srgb8(v), plain(v), "v={v}");
            }
        }
        for i in 0..=100_000 {
            let v = i as f32 / 100_000.0;
            assert_eq!(linear_to_srgb8(v), plain(v), "v={v}");
        }
        assert_eq!(linear_to_srgb8(f32::NAN), 0);
        assert_eq!(linear_to_srgb8(0.0), 0);
        assert_eq!(linear_to_srgb8(1.0), 255);
        assert_eq!(linear_to_srgb8(0.5), 188);
        assert_eq!(linear_to_srgb8(-3.0), 0);
        assert_eq!(linear_to_srgb8(7.0), 255);
    }

    #[test]
    fn rgba8_marks_non_finite() {
        let img = FloatImage {
            width: 4,
            height: 1,
            pixels: vec![
                [0.5, 2.0, -1.0, 0.5],
                [f32::NAN, 0.0, 0.0, 1.0],
                [0.0, f32::INFINITY, 0.0, 1.0],
                [0.0, 0.0, 0.0, f32::NEG_INFINITY],
            ],
        };
        let bytes = img.to_rgba8();
        assert_eq!(&bytes[0..4], &[188, 255, 0, 128]);
        assert_eq!(&bytes[4..8], &NAN_RGBA8);
        assert_eq!(&bytes[8..12], &INF_RGBA8);
        assert_eq!(&bytes[12..16], &INF_RGBA8);
    }
}
