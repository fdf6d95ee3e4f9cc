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
use std::path::Path;

use crate::image_io::Image;
use crate::{Color, RenderError};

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
/// The first bytes of [`Film::to_bytes`].
const FILM_BYTES_MAGIC: &[u8; 8] = b"SNELLFLM";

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

    /// Writes the film as a partial film file (format in the module documentation).
    pub fn write_partial(&self, path: &Path) -> Result<(), RenderError> {
        use exr::prelude::{
            AnyChannel, AnyChannels, AttributeValue, Encoding, Error, FlatSamples, ImageAttributes,
            IntegerBounds, Layer, LayerAttributes, SmallVec, Text, Vec2, WritableImage,
        };
        let (w, h) = self.crop_size();
        let n = self.counts.len();
        let means = self.to_rgb();
        let mut channels: Vec<AnyChannel<FlatSamples>> = Vec::with_capacity(10);
        for (c, name) in ["R", "G", "B"].into_iter().enumerate() {
            let hi: Vec<u32> = self
                .sums
                .iter()
                .map(|s| ((s[c] as u64) >> 32) as u32)
                .collect();
            let lo: Vec<u32> = self.sums.iter().map(|s| s[c] as u64 as u32).collect();
            let mean: Vec<f32> = means.iter().map(|m| m[c]).collect();
            channels.push(AnyChannel::new(
                format!("{name}.hi").as_str(),
                FlatSamples::U32(hi),
            ));
            channels.push(AnyChannel::new(
                format!("{name}.lo").as_str(),
                FlatSamples::U32(lo),
            ));
            channels.push(AnyChannel::new(name, FlatSamples::F32(mean)));
        }
        channels.push(AnyChannel::new("N", FlatSamples::U32(self.counts.clone())));
        debug_assert!(channels.iter().all(|c| c.sample_data.len() == n));

        let pieces = self
            .meta
            .pieces
            .iter()
            .map(|p| {
                format!(
                    "{},{},{},{},{},{}",
                    p.crop[0], p.crop[1], p.crop[2], p.crop[3], p.samples.start, p.samples.end
                )
            })
            .collect::<Vec<_>>()
            .join(";");
        let samples = match self.meta.sample_range() {
            Some(r) => format!("{}..{}", r.start, r.end),
            None => "mixed".to_string(),
        };
        let mut attributes = LayerAttributes::default()
            .with_position(Vec2(self.crop[0] as i32, self.crop[1] as i32));
        attributes.software_name = Some(Text::from(concat!(
            "snell-render ",
            env!("CARGO_PKG_VERSION")
        )));
        let text = |s: &str| AttributeValue::Text(Text::from(s));
        attributes
            .other
            .insert(Text::from("snellFormat"), text(PARTIAL_FORMAT_TAG));
        attributes.other.insert(
            Text::from("snellFixedPoint"),
            AttributeValue::I32(FIXED_POINT_BITS as i32),
        );
        attributes
            .other
            .insert(Text::from("snellSeed"), text(&self.meta.seed.to_string()));
        attributes
            .other
            .insert(Text::from("snellPieces"), text(&pieces));
        attributes
            .other
            .insert(Text::from("snellSamples"), text(&samples));

        let layer = Layer::new(
            (w as usize, h as usize),
            attributes,
            Encoding::SMALL_LOSSLESS,
            AnyChannels::sort(SmallVec::from_vec(channels)),
        );
        let display = IntegerBounds::new(
            Vec2(0, 0),
            Vec2(self.meta.width as usize, self.meta.height as usize),
        );
        exr::prelude::Image::new(ImageAttributes::new(display), layer)
            .write()
            .to_file(path)
            .map_err(|e| match e {
                Error::Io(source) => RenderError::Io {
                    path: path.to_path_buf(),
                    source,
                },
                other => RenderError::Image {
                    path: path.to_path_buf(),
                    message: other.to_string(),
                },
            })
    }

    /// The film as bytes (`snell-film-bytes 1`), for passing partial films between processes without a
    /// file: every sum, count and piece, exactly; [`Film::from_bytes`] reads it back to an equal film.
    ///
    /// Layout, all little-endian: the 8 bytes `SNELLFLM`; `u32` version (1); `u32` fixed-point bits (20);
    /// `u32` width, height; `u32` crop `x0, y0, x1, y1`; `u64` seed; `u32` piece count, then per piece
    /// `u32` `x0, y0, x1, y1, s0, s1`; then per crop pixel (row-major, top row first) three `i64` sums;
    /// then per crop pixel one `u32` count.
    pub fn to_bytes(&self) -> Vec<u8> {
        let n = self.counts.len();
        let mut out = Vec::with_capacity(48 + 24 * self.meta.pieces.len() + 28 * n);
        out.extend_from_slice(FILM_BYTES_MAGIC);
        let words = [1, FIXED_POINT_BITS, self.meta.width, self.meta.height];
        for w in words.into_iter().chain(self.crop) {
            out.extend_from_slice(&w.to_le_bytes());
        }
        out.extend_from_slice(&self.meta.seed.to_le_bytes());
        out.extend_from_slice(&(self.meta.pieces.len() as u32).to_le_bytes());
        for p in &self.meta.pieces {
            for w in p.crop.into_iter().chain([p.samples.start, p.samples.end]) {
                out.extend_from_slice(&w.to_le_bytes());
            }
        }
        for s in &self.sums {
            for v in s {
                out.extend_from_slice(&v.to_le_bytes());
            }
        }
        for c in &self.counts {
            out.extend_from_slice(&c.to_le_bytes());
        }
        out
    }

    /// Reads bytes written by [`Film::to_bytes`]. Errors (never panics) on another magic or version,
    /// truncated or trailing data, bad windows, or pieces outside the crop.
    pub fn from_bytes(bytes: &[u8]) -> Result<Film, RenderError> {
        let bad =
            |what: &str| RenderError::invalid("film bytes", what, "bytes from Film::to_bytes");
        let mut rest = bytes
            .strip_prefix(FILM_BYTES_MAGIC.as_slice())
            .ok_or_else(|| bad("no SNELLFLM magic"))?;
        let mut take = |k: usize| -> Result<&[u8], RenderError> {
            if rest.len() < k {
                return Err(bad("truncated data"));
            }
            let (head, tail) = rest.split_at(k);
            rest = tail;
            Ok(head)
        };
        let mut u32_at = || -> Result<u32, RenderError> {
            Ok(u32::from_le_bytes(take(4)?.try_into().unwrap_or([0; 4])))
        };
        if u32_at()? != 1 {
            return Err(bad("unsupported version"));
        }
        if u32_at()? != FIXED_POINT_BITS {
            return Err(bad("other fixed-point bits"));
        }
        let (width, height) = (u32_at()?, u32_at()?);
        let crop = [u32_at()?, u32_at()?, u32_at()?, u32_at()?];
        let lo = u64::from(u32_at()?);
        let hi = u64::from(u32_at()?);
        let seed = lo | (hi << 32);
        let pieces_len = u32_at()?;
        let mut film = Film::new(width, height, crop)?;
        film.meta.seed = seed;
        for _ in 0..pieces_len {
            let v = [
                u32_at()?,
                u32_at()?,
                u32_at()?,
                u32_at()?,
                u32_at()?,
                u32_at()?,
            ];
            let inside = v[0] >= crop[0]
                && v[1] >= crop[1]
                && v[2] <= crop[2]
                && v[3] <= crop[3]
                && check_crop(width, height, [v[0], v[1], v[2], v[3]]).is_ok();
            if !(inside && v[4] < v[5]) {
                return Err(bad("a piece outside the crop or with no samples"));
            }
            film.meta.pieces.push(Piece {
                crop: [v[0], v[1], v[2], v[3]],
                samples: v[4]..v[5],
            });
        }
        let n = film.counts.len();
        let sums = take(24 * n)?;
        for (s, chunk) in film.sums.iter_mut().zip(sums.chunks_exact(24)) {
            for (c, b) in s.iter_mut().zip(chunk.chunks_exact(8)) {
                *c = i64::from_le_bytes(b.try_into().unwrap_or([0; 8]));
            }
        }
        let counts = take(4 * n)?;
        for (c, b) in film.counts.iter_mut().zip(counts.chunks_exact(4)) {
            *c = u32::from_le_bytes(b.try_into().unwrap_or([0; 4]));
        }
        if !rest.is_empty() {
            return Err(bad("trailing data"));
        }
        Ok(film)
    }

    /// Reads a partial film file written by [`Film::write_partial`]. Errors name the file and what is
    /// wrong: not an EXR, not a partial film (no `snellFormat`), another format version, missing or
    /// mistyped channels, inconsistent windows, bad attributes.
    pub fn read_partial(path: &Path) -> Result<Film, RenderError> {
        use exr::prelude::{
            AttributeValue, Error, FlatSamples, ReadChannels, ReadLayers, Text, Vec2,
        };
        let bad = |message: String| RenderError::Image {
            path: path.to_path_buf(),
            message,
        };
        let image = exr::prelude::read()
            .no_deep_data()
            .largest_resolution_level()
            .all_channels()
            .first_valid_layer()
            .all_attributes()
            .from_file(path)
            .map_err(|e| match e {
                Error::Io(source) => RenderError::Io {
                    path: path.to_path_buf(),
                    source,
                },
                other => bad(format!("not a readable OpenEXR file: {other}")),
            })?;
        let layer = &image.layer_data;
        let attrs = &layer.attributes.other;
        let text_attr = |name: &str| -> Option<String> {
            match attrs.get(&Text::from(name)) {
                Some(AttributeValue::Text(t)) => Some(t.to_string()),
                _ => None,
            }
        };
        match text_attr("snellFormat") {
            Some(tag) if tag == PARTIAL_FORMAT_TAG => {}
            Some(tag) => {
                return Err(bad(format!(
                    "partial film format {tag:?} is not supported (expected {PARTIAL_FORMAT_TAG:?})"
                )));
            }
            None => {
                return Err(bad(format!(
                    "not a snell partial film: no snellFormat = {PARTIAL_FORMAT_TAG:?} attribute"
                )));
            }
        }
        match attrs.get(&Text::from("snellFixedPoint")) {
            Some(AttributeValue::I32(b)) if *b == FIXED_POINT_BITS as i32 => {}
            other => {
                return Err(bad(format!(
                    "snellFixedPoint is {other:?}, expected int {FIXED_POINT_BITS}"
                )));
            }
        }
        let seed: u64 = text_attr("snellSeed")
            .and_then(|s| s.parse().ok())
            .ok_or_else(|| bad("missing or malformed snellSeed (a decimal u64)".into()))?;

        let display = image.attributes.display_window;
        if display.position != Vec2(0, 0) {
            return Err(bad(format!(
                "display window starts at {:?}, expected (0, 0)",
                display.position
            )));
        }
        let (width, height) = (display.size.width() as u32, display.size.height() as u32);
        let pos = layer.attributes.layer_position;
        let size = layer.size;
        if pos.x() < 0 || pos.y() < 0 {
            return Err(bad(format!(
                "data window starts at {pos:?}, outside the image"
            )));
        }
        let crop = [
            pos.x() as u32,
            pos.y() as u32,
            pos.x() as u32 + size.width() as u32,
            pos.y() as u32 + size.height() as u32,
        ];
        let mut film =
            Film::new(width, height, crop).map_err(|e| bad(format!("bad windows: {e}")))?;
        film.meta.seed = seed;

        let n = film.counts.len();
        let channel = |name: &str| -> Result<&Vec<u32>, RenderError> {
            let c = layer
                .channel_data
                .list
                .iter()
                .find(|c| c.name == *name)
                .ok_or_else(|| bad(format!("missing channel {name}")))?;
            match &c.sample_data {
                FlatSamples::U32(v) if v.len() == n => Ok(v),
                FlatSamples::U32(v) => Err(bad(format!(
                    "channel {name} has {} samples, expected {n}",
                    v.len()
                ))),
                _ => Err(bad(format!("channel {name} is not of type UINT"))),
            }
        };
        for (c, name) in ["R", "G", "B"].into_iter().enumerate() {
            let hi = channel(&format!("{name}.hi"))?;
            let lo = channel(&format!("{name}.lo"))?;
            for (i, s) in film.sums.iter_mut().enumerate() {
                s[c] = ((u64::from(hi[i]) << 32) | u64::from(lo[i])) as i64;
            }
        }
        film.counts.copy_from_slice(channel("N")?);

        let pieces_text =
            text_attr("snellPieces").ok_or_else(|| bad("missing snellPieces attribute".into()))?;
        for part in pieces_text.split(';').filter(|p| !p.trim().is_empty()) {
            let v: Vec<u32> = part
                .split(',')
                .map(|x| x.trim().parse::<u32>())
                .collect::<Result<_, _>>()
                .map_err(|_| bad(format!("malformed snellPieces entry {part:?}")))?;
            let ok = v.len() == 6
                && v[4] < v[5]
                && check_crop(width, height, [v[0], v[1], v[2], v[3]]).is_ok()
                && v[0] >= crop[0]
                && v[1] >= crop[1]
                && v[2] <= crop[2]
                && v[3] <= crop[3];
            if !ok {
                return Err(bad(format!(
                    "snellPieces entry {part:?} is not x0,y0,x1,y1,s0,s1 inside the data window"
                )));
            }
            film.meta.pieces.push(Piece {
                crop: [v[0], v[1], v[2], v[3]],
                samples: v[4]..v[5],
            });
        }
        Ok(film)
    }
}
