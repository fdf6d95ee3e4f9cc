//! The film: exactly mergeable accumulation of pixel samples, and the partial-film file format.
//!
//! # Fixed-point accumulation
//!
//! Float addition is not associative, so a pixel summed in a different order (other threads, tiles,
//! crops or sample ranges, merged in any order) would give different bits. The film therefore keeps,
//! per pixel, **integer** sums: each channel of each sample is rounded to a signed fixed-point number
//! with [`FIXED_POINT_BITS`] = 20 fractional bits (a quantum of 2⁻²⁰ ≈ 9.5·10⁻⁷) after clamping to
//! `±`[`MAX_SAMPLE_VALUE`] = `±2²⁰` (NaN counts as 0), and added to an `i64`; a `u32` counts the pixel's
//! samples. One sample is below 2⁴⁰ in magnitude, so a pixel holds at least
//! [`MAX_EXACT_SAMPLES_PER_PIXEL`] = 2²³ samples without any chance of overflow. Integer addition is
//! associative and commutative, so **any split into crops and sample ranges merges to the same bits,
//! in any order**. The mean is `sum / 2²⁰ / count`, computed in f64 and rounded to f32.
//!
//! The quantisation costs at most 2⁻²¹ of absolute error on a pixel's mean (invisible in an 8-bit image
//! and far below Monte Carlo noise); the clamp only touches radiance samples above 2²⁰ ≈ 10⁶.
//!
//! # Partial film file format (`snell-partial-film 1`)
//!
//! A partial film is a single-part, single-layer, scanline **OpenEXR** file (ZIP compression, lossless):
//!
//! - **display window**: `(0, 0) – (width − 1, height − 1)`, the full image;
//!   **data window**: the crop `[x0, x1) × [y0, y1)`, i.e. `(x0, y0) – (x1 − 1, y1 − 1)`.
//!   Pixel data is row-major over the data window, row `y0` first.
//! - **channels**, all of one sample per pixel:
//!   - `R.hi`, `R.lo`, `G.hi`, `G.lo`, `B.hi`, `B.lo` (`UINT`): the high and low 32 bits of the
//!     two's-complement `i64` fixed-point sum of each channel: `sum = ((hi as u64) << 32 | lo) as i64`;
//!     the value is `sum / 2^snellFixedPoint`.
//!   - `N` (`UINT`): the number of samples accumulated in the pixel (dropped non-finite samples included).
//!   - `R`, `G`, `B` (`FLOAT`): the pixel mean (0 where `N = 0`), for viewers only; ignored on reading.
//! - **header attributes** (of the part):
//!   - `snellFormat` (`string`) = `snell-partial-film 1`: the format and its version. A file without it
//!     is not a partial film; another version is refused.
//!   - `snellFixedPoint` (`int`) = 20: fractional bits of the sums.
//!   - `snellSeed` (`string`): the render seed, a decimal `u64`.
//!   - `snellPieces` (`string`): what the sums contain, as `;`-separated pieces
//!     `x0,y0,x1,y1,s0,s1`: every pixel of the crop `[x0,x1)×[y0,y1)` holds samples `s0..s1` (sample
//!     indices of [`crate::sampling::Sampler::new`]). Empty when unknown (a film filled by hand).
//!   - `snellSamples` (`string`): `s0..s1` when all pieces hold the same sample range, else `mixed`;
//!     informative only.
//!   - `software` (`string`) = `snell-render <version>`.
//!
//! [`Film::merge`] refuses films of different resolutions or seeds, and films whose pieces overlap in
//! both pixels and sample indices (which would count samples twice).

use std::ops::Range;

use crate::core::Image;
use crate::{Color, RenderError};

mod bytes;
#[cfg(feature = "io")]
mod exr;
pub mod filter;

pub use filter::Filter;

/// Fractional bits of the fixed-point sums.
pub const FIXED_POINT_BITS: u32 = 20;
/// `2^FIXED_POINT_BITS`.
pub const FIXED_POINT_SCALE: f64 = (1u64 << FIXED_POINT_BITS) as f64;
/// Largest magnitude of one sample's channel value; larger values are clamped.
pub const MAX_SAMPLE_VALUE: f32 = (1u32 << 20) as f32;
/// Samples per pixel guaranteed not to overflow the sums (2²³).
pub const MAX_EXACT_SAMPLES_PER_PIXEL: u32 = 1 << 23;
/// The `snellFormat` attribute of a partial film file.
pub const PARTIAL_FORMAT_TAG: &str = "snell-partial-film 1";

/// What part of the image a film's sums hold: the crop `[x0, y0, x1, y1)` rendered with sample
/// indices `samples`.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Piece {
    /// Half-open pixel window `[x0, y0, x1, y1)`.
    pub crop: [u32; 4],
    /// Sample indices.
    pub samples: Range<u32>,
}

/// A partial film's provenance: full resolution, seed, and which pixels hold which samples.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct PartialMeta {
    /// Full image width.
    pub width: u32,
    /// Full image height.
    pub height: u32,
    /// The render seed.
    pub seed: u64,
    /// Non-overlapping pieces; empty when unknown (a film filled by hand).
    pub pieces: Vec<Piece>,
}

impl PartialMeta {
    /// The sample range when every piece holds the same one.
    pub fn sample_range(&self) -> Option<Range<u32>> {
        let first = self.pieces.first()?.samples.clone();
        self.pieces
            .iter()
            .all(|p| p.samples == first)
            .then_some(first)
    }
}

fn rects_overlap(a: &[u32; 4], b: &[u32; 4]) -> bool {
    a[0] < b[2] && b[0] < a[2] && a[1] < b[3] && b[1] < a[3]
}

fn ranges_overlap(a: &Range<u32>, b: &Range<u32>) -> bool {
    a.start < b.end && b.start < a.end
}

/// Joins pieces that form one rectangle with one sample range, until none can be joined.
fn coalesce(pieces: &mut Vec<Piece>) {
    'again: loop {
        for i in 0..pieces.len() {
            for j in 0..pieces.len() {
                if i == j {
                    continue;
                }
                let (a, b) = (&pieces[i], &pieces[j]);
                let joined = if a.crop == b.crop && a.samples.end == b.samples.start {
                    Some(Piece {
                        crop: a.crop,
                        samples: a.samples.start..b.samples.end,
                    })
                } else if a.samples == b.samples
                    && ((a.crop[0] == b.crop[0]
                        && a.crop[2] == b.crop[2]
                        && a.crop[3] == b.crop[1])
                        || (a.crop[1] == b.crop[1]
                            && a.crop[3] == b.crop[3]
                            && a.crop[2] == b.crop[0]))
                {
                    Some(Piece {
                        crop: [a.crop[0], a.crop[1], b.crop[2], b.crop[3]],
                        samples: a.samples.clone(),
                    })
                } else {
                    None
                };
                if let Some(p) = joined {
                    pieces[i] = p;
                    pieces.remove(j);
                    continue 'again;
                }
            }
        }
        break;
    }
    pieces.sort_by_key(|p| (p.crop[1], p.crop[0], p.samples.start));
}

/// Checks that `crop` is a non-empty window inside a `width × height` image.
pub(crate) fn check_crop(width: u32, height: u32, crop: [u32; 4]) -> Result<(), RenderError> {
    let [x0, y0, x1, y1] = crop;
    if x0 < x1 && y0 < y1 && x1 <= width && y1 <= height {
        Ok(())
    } else {
        Err(RenderError::invalid(
            "crop",
            format!("[{x0}, {y0}, {x1}, {y1})"),
            format!(
                "a non-empty window [x0, y0, x1, y1) with x0 < x1 ≤ {width}, y0 < y1 ≤ {height}"
            ),
        ))
    }
}

/// Accumulated pixel samples over a crop of a full image, with exact, order-independent merging.
/// See the module documentation.
#[derive(Clone, Debug, PartialEq, Eq)]
pub struct Film {
    meta: PartialMeta,
    crop: [u32; 4],
    sums: Vec<[i64; 3]>,
    counts: Vec<u32>,
}

impl Film {
    /// An empty film for the window `crop = [x0, y0, x1, y1)` of a `width × height` image
    /// (sides `1..=2¹⁵`), with seed 0 and unknown provenance (no pieces).
    pub fn new(width: u32, height: u32, crop: [u32; 4]) -> Result<Film, RenderError> {
        for (what, side) in [("film width", width), ("film height", height)] {
            if !(1..=crate::camera::MAX_RESOLUTION).contains(&side) {
                return Err(RenderError::invalid(
                    what,
                    side,
                    format!("1 ..= {} pixels", crate::camera::MAX_RESOLUTION),
                ));
            }
        }
        check_crop(width, height, crop)?;
        let n = ((crop[2] - crop[0]) as usize) * ((crop[3] - crop[1]) as usize);
        Ok(Film {
            meta: PartialMeta {
                width,
                height,
                seed: 0,
                pieces: Vec::new(),
            },
            crop,
            sums: vec![[0; 3]; n],
            counts: vec![0; n],
        })
    }

    /// Records that this film holds samples `samples` of every crop pixel, rendered with `seed`
    /// (replacing any earlier provenance). The render driver calls this.
    pub fn set_provenance(&mut self, seed: u64, samples: Range<u32>) {
        self.meta.seed = seed;
        self.meta.pieces = vec![Piece {
            crop: self.crop,
            samples,
        }];
    }

    /// Full image width.
    pub fn width(&self) -> u32 {
        self.meta.width
    }

    /// Full image height.
    pub fn height(&self) -> u32 {
        self.meta.height
    }

    /// The window `[x0, y0, x1, y1)` this film covers.
    pub fn crop(&self) -> [u32; 4] {
        self.crop
    }

    /// The crop's width and height.
    pub fn crop_size(&self) -> (u32, u32) {
        (self.crop[2] - self.crop[0], self.crop[3] - self.crop[1])
    }

    /// Provenance: resolution, seed, pieces.
    pub fn meta(&self) -> &PartialMeta {
        &self.meta
    }

    /// One channel value as a fixed-point number: clamped to `±MAX_SAMPLE_VALUE`, NaN → 0, times
    /// 2²⁰, rounded to nearest (ties away from zero).
    #[inline]
    pub fn quantize(v: f32) -> i64 {
        if v.is_nan() {
            return 0;
        }
        (f64::from(v.clamp(-MAX_SAMPLE_VALUE, MAX_SAMPLE_VALUE)) * FIXED_POINT_SCALE).round() as i64
    }

    #[inline]
    fn index(&self, x: u32, y: u32) -> Option<usize> {
        let [x0, y0, x1, y1] = self.crop;
        (x >= x0 && x < x1 && y >= y0 && y < y1)
            .then(|| (y - y0) as usize * (x1 - x0) as usize + (x - x0) as usize)
    }

    /// Adds one sample of value `c` to pixel (`x`, `y`) (full-image coordinates, inside the crop).
    /// Values are quantised by [`Film::quantize`]; sums and the count saturate beyond the exact range
    /// (more than [`MAX_EXACT_SAMPLES_PER_PIXEL`] samples). Errors outside the crop.
    pub fn add_sample(&mut self, x: u32, y: u32, c: Color) -> Result<(), RenderError> {
        let i = self.index(x, y).ok_or_else(|| {
            RenderError::invalid(
                "film sample position",
                format!("({x}, {y})"),
                format!("a pixel in the crop {:?}", self.crop),
            )
        })?;
        self.add_at(
            i,
            [
                Self::quantize(c.x),
                Self::quantize(c.y),
                Self::quantize(c.z),
            ],
        );
        Ok(())
    }

    #[inline]
    pub(crate) fn add_at(&mut self, i: usize, q: [i64; 3]) {
        for (s, v) in self.sums[i].iter_mut().zip(q) {
            *s = s.saturating_add(v);
        }
        self.counts[i] = self.counts[i].saturating_add(1);
    }

    /// The fixed-point sums of pixel (`x`, `y`), or `None` outside the crop.
    pub fn pixel_sums(&self, x: u32, y: u32) -> Option<[i64; 3]> {
        self.index(x, y).map(|i| self.sums[i])
    }

    /// The sample count of pixel (`x`, `y`), or `None` outside the crop.
    pub fn pixel_count(&self, x: u32, y: u32) -> Option<u32> {
        self.index(x, y).map(|i| self.counts[i])
    }

    /// Total samples over the crop.
    pub fn total_samples(&self) -> u64 {
        self.counts.iter().map(|&c| u64::from(c)).sum()
    }

    /// Adds `other` into `self`. The result covers the bounding window of both crops; pixels covered by
    /// both add their sums and counts; pixels covered by neither are empty (black, count 0).
    ///
    /// Errors (leaving `self` unchanged): different full resolutions; different seeds or pieces that
    /// overlap in both pixels and sample indices (when both films have known provenance); a sum or count
    /// that would overflow.
    pub fn merge(&mut self, other: &Film) -> Result<(), RenderError> {
        if (self.meta.width, self.meta.height) != (other.meta.width, other.meta.height) {
            return Err(RenderError::invalid(
                "film merge",
                format!(
                    "{}×{} into {}×{}",
                    other.meta.width, other.meta.height, self.meta.width, self.meta.height
                ),
                "films of the same full resolution",
            ));
        }
        let both_known = !self.meta.pieces.is_empty() && !other.meta.pieces.is_empty();
        if both_known {
            if self.meta.seed != other.meta.seed {
                return Err(RenderError::invalid(
                    "film merge",
                    format!("seed {} into seed {}", other.meta.seed, self.meta.seed),
                    "films rendered with the same seed (use disjoint sample ranges for more samples)",
                ));
            }
            for a in &self.meta.pieces {
                for b in &other.meta.pieces {
                    if rects_overlap(&a.crop, &b.crop) && ranges_overlap(&a.samples, &b.samples) {
                        return Err(RenderError::invalid(
                            "film merge",
                            format!(
                                "crop {:?} samples {:?} overlaps crop {:?} samples {:?}",
                                b.crop, b.samples, a.crop, a.samples
                            ),
                            "films holding disjoint samples (the same samples would count twice)",
                        ));
                    }
                }
            }
        }
        // Check for overflow before changing anything.
        for y in other.crop[1]..other.crop[3] {
            for x in other.crop[0]..other.crop[2] {
                let Some(j) = other.index(x, y) else { continue };
                let Some(i) = self.index(x, y) else { continue };
                let ok = self.counts[i].checked_add(other.counts[j]).is_some()
                    && (0..3).all(|c| self.sums[i][c].checked_add(other.sums[j][c]).is_some());
                if !ok {
                    return Err(RenderError::invalid(
                        "film merge",
                        format!("pixel ({x}, {y}) overflows"),
                        format!("at most {MAX_EXACT_SAMPLES_PER_PIXEL} samples per pixel"),
                    ));
                }
            }
        }
        let union = [
            self.crop[0].min(other.crop[0]),
            self.crop[1].min(other.crop[1]),
            self.crop[2].max(other.crop[2]),
            self.crop[3].max(other.crop[3]),
        ];
        if union != self.crop {
            let mut grown = Film::new(self.meta.width, self.meta.height, union)?;
            grown.meta = self.meta.clone();
            let row = (self.crop[2] - self.crop[0]) as usize;
            for y in self.crop[1]..self.crop[3] {
                let src = (y - self.crop[1]) as usize * row;
                let dst = grown.index(self.crop[0], y).unwrap_or(0);
                grown.sums[dst..dst + row].copy_from_slice(&self.sums[src..src + row]);
                grown.counts[dst..dst + row].copy_from_slice(&self.counts[src..src + row]);
            }
            *self = grown;
        }
        let row = (other.crop[2] - other.crop[0]) as usize;
        for y in other.crop[1]..other.crop[3] {
            let src = (y - other.crop[1]) as usize * row;
            let dst = self.index(other.crop[0], y).unwrap_or(0);
            for k in 0..row {
                let (s, o) = (&mut self.sums[dst + k], &other.sums[src + k]);
                for c in 0..3 {
                    s[c] += o[c];
                }
                self.counts[dst + k] += other.counts[src + k];
            }
        }
        if self.meta.pieces.is_empty() {
            self.meta.seed = other.meta.seed;
        }
        self.meta.pieces.extend(other.meta.pieces.iter().cloned());
        coalesce(&mut self.meta.pieces);
        Ok(())
    }

    #[inline]
    fn mean(sum: [i64; 3], count: u32) -> Color {
        if count == 0 {
            return Color::ZERO;
        }
        let d = FIXED_POINT_SCALE * f64::from(count);
        Color::new(
            (sum[0] as f64 / d) as f32,
            (sum[1] as f64 / d) as f32,
            (sum[2] as f64 / d) as f32,
        )
    }

    /// The crop's pixel means (row-major over the crop, top row first): `sum / 2²⁰ / count` in f64,
    /// rounded to f32; black where no sample landed.
    pub fn to_rgb(&self) -> Vec<Color> {
        self.sums
            .iter()
            .zip(&self.counts)
            .map(|(&s, &n)| Self::mean(s, n))
            .collect()
    }

    /// The crop as an image of the crop's size.
    pub fn crop_image(&self) -> Image {
        let (w, h) = self.crop_size();
        Image {
            width: w,
            height: h,
            pixels: self.to_rgb(),
        }
    }

    /// The full frame with the crop in place and black elsewhere.
    pub fn full_image(&self) -> Image {
        let mut image = Image::new(self.meta.width, self.meta.height);
        let rgb = self.to_rgb();
        let row = (self.crop[2] - self.crop[0]) as usize;
        for y in self.crop[1]..self.crop[3] {
            let src = (y - self.crop[1]) as usize * row;
            let dst = y as usize * self.meta.width as usize + self.crop[0] as usize;
            image.pixels[dst..dst + row].copy_from_slice(&rgb[src..src + row]);
        }
        image
    }
}
