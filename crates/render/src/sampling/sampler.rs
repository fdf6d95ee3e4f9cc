//! The pixel sampler: Owen-scrambled Sobol points, a function of (seed, pixel, sample index) alone.

use glam::Vec2;

use super::rng::{mix64 as splitmix64, to_unit};

/// The random numbers of one pixel sample: an Owen-scrambled Sobol sequence (Burley 2020, "Practical
/// Hash-based Owen Scrambling"), a function of (seed, pixel, sample index) alone.
///
/// Each call to [`Sampler::next_1d`] or [`Sampler::next_2d`] takes the next *dimension*. Dimension `d` of
/// sample `s` is point `shuffle_d(s)` of the first (or first two) Sobol dimensions, Owen-scrambled with
/// seeds hashed from (seed, pixel, d): every dimension is stratified over a pixel's samples (best at
/// power-of-two sample counts), the shuffle decorrelates dimensions, and the samples of a pixel are still
/// independent of threads, tiles, crops and machines. A sample range `a..b` rendered alone draws exactly
/// the numbers it would draw inside `0..spp`: nothing depends on the sample count.
///
/// **Hand-written on purpose** (a few dozen lines with SplitMix64 hashing), so images stay bit-identical
/// across dependency upgrades; changing it changes every image, which is a format change for partial films.
///
/// The render driver draws, in this order: `next_2d()` for the reconstruction-filter offset,
/// `next_2d()` for the lens; everything after that belongs to the integrator.
#[derive(Clone, Debug)]
pub struct Sampler {
    pixel_seed: u64,
    index: u32,
    dim: u32,
}

/// Burley's improved Laine–Karras permutation: a hash that only lets lower bits affect higher ones.
#[inline]
fn laine_karras(mut x: u32, seed: u32) -> u32 {
    x ^= x.wrapping_mul(0x3d20_adea);
    x = x.wrapping_add(seed);
    x = x.wrapping_mul((seed >> 16) | 1);
    x ^= x.wrapping_mul(0x0552_6c56);
    x ^= x.wrapping_mul(0x53a2_2864);
    x
}

/// Nested uniform (Owen) scrambling of a 32-bit fixed-point number in [0, 1).
#[inline]
fn owen_scramble(x: u32, seed: u32) -> u32 {
    laine_karras(x.reverse_bits(), seed).reverse_bits()
}

/// Direction numbers of the second Sobol dimension: Pascal's triangle mod 2 (`v ← v ^ (v >> 1)`).
const SOBOL_DIM1: [u32; 32] = {
    let mut v = [0u32; 32];
    let mut x: u32 = 1 << 31;
    let mut i = 0;
    while i < 32 {
        v[i] = x;
        x ^= x >> 1;
        i += 1;
    }
    v
};

/// The second Sobol dimension (the first is `index.reverse_bits()`): the XOR of the direction numbers
/// of the index's set bits.
#[inline]
fn sobol_dim1(mut index: u32) -> u32 {
    let mut result = 0;
    while index != 0 {
        result ^= SOBOL_DIM1[index.trailing_zeros() as usize];
        index &= index - 1;
    }
    result
}

impl Sampler {
    /// The numbers of sample `sample_index` of pixel (`pixel_x`, `pixel_y`) of a render with `seed`.
    pub fn new(seed: u64, pixel_x: u32, pixel_y: u32, sample_index: u32) -> Sampler {
        let pixel = (u64::from(pixel_y) << 32) | u64::from(pixel_x);
        Sampler {
            pixel_seed: splitmix64(splitmix64(seed) ^ pixel),
            index: sample_index,
            dim: 0,
        }
    }

    /// Seeds for the next dimension: one for the index shuffle, two for the coordinates.
    #[inline]
    fn next_seeds(&mut self) -> (u32, u32, u32) {
        let h =
            splitmix64(self.pixel_seed ^ u64::from(self.dim).wrapping_mul(0xA076_1D64_78BD_642F));
        let h2 = splitmix64(h);
        self.dim = self.dim.wrapping_add(1);
        (h as u32, (h >> 32) as u32, h2 as u32)
    }

    /// A number in `[0, 1)` (at most [`ONE_MINUS_EPSILON`], never 1): the next dimension.
    #[inline]
    pub fn next_1d(&mut self) -> f32 {
        let (shuffle, sx, _) = self.next_seeds();
        let i = owen_scramble(self.index, shuffle);
        to_unit(owen_scramble(i.reverse_bits(), sx))
    }

    /// A point in `[0, 1)²`, stratified jointly in both coordinates: the next dimension.
    #[inline]
    pub fn next_2d(&mut self) -> Vec2 {
        let (shuffle, sx, sy) = self.next_seeds();
        let i = owen_scramble(self.index, shuffle);
        Vec2::new(
            to_unit(owen_scramble(i.reverse_bits(), sx)),
            to_unit(owen_scramble(sobol_dim1(i), sy)),
        )
    }
}
