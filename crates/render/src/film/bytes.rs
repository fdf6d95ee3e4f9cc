//! Films as bytes (`snell-film-bytes 1`), for passing partial films between processes without a file.

use super::{FIXED_POINT_BITS, Film, Piece, check_crop};
use crate::RenderError;

/// The first bytes of [`Film::to_bytes`].
const FILM_BYTES_MAGIC: &[u8; 8] = b"SNELLFLM";

impl Film {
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
}
