//! Random numbers and sample warps.
//!
//! - [`Sampler`]: per-sample Owen-scrambled Sobol points. Every pixel sample `(seed, x, y, s)` gets its
//!   own numbers, so an image is bit-identical for any number of threads, tiles, crops or machines, and a
//!   sample range `a..b` rendered alone draws exactly the numbers it would draw inside `0..spp`.
//! - Warps from `[0,1)²` to disks, hemispheres, spheres, cones and triangles, each with its pdf (with
//!   respect to area on the disk/triangle, solid angle on the sphere), as in pbrt-v4 §A.5 and Mitsuba 3's
//!   `warp` namespace.
//! - [`power_heuristic`] for multiple importance sampling (Veach's β = 2).
//! - [`Distribution1D`] / [`Distribution2D`]: piecewise-constant densities on `[0,1)` and `[0,1)²` for
//!   importance-sampling tabulated functions such as environment maps.

use std::f32::consts::{FRAC_PI_2, FRAC_PI_4, PI};

use glam::{Vec2, Vec3};

use crate::RenderError;

/// The largest `f32` strictly below 1 (`1 - 2⁻²⁴`): the upper end of every `[0,1)` sample.
pub const ONE_MINUS_EPSILON: f32 = 1.0 - f32::EPSILON / 2.0;

/// SplitMix64's finaliser (Steele, Lea & Flood 2014): a bijective 64-bit mix with full avalanche.
#[inline]
fn splitmix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The PCG32 multiplier (O'Neill 2014, `pcg32` = XSH-RR output on a 64-bit LCG).
const PCG_MULT: u64 = 6_364_136_223_846_793_005;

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

/// 32 fixed-point bits to `[0, 1)`: the top 24 bits times 2⁻²⁴, so at most [`ONE_MINUS_EPSILON`].
#[inline]
fn to_unit(x: u32) -> f32 {
    (x >> 8) as f32 * (1.0 / 16_777_216.0)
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

/// A general-purpose PCG32 generator (O'Neill 2014, XSH-RR output on a 64-bit LCG) for long streams:
/// test inputs, procedural scenes. Pixel samples use [`Sampler`].
#[derive(Clone, Debug)]
pub struct Pcg32 {
    state: u64,
    inc: u64,
}

impl Pcg32 {
    /// O'Neill's `pcg32_srandom_r(initstate, initseq)`.
    pub fn new(initstate: u64, initseq: u64) -> Pcg32 {
        let mut rng = Pcg32 {
            state: 0,
            inc: (initseq << 1) | 1,
        };
        rng.next_u32();
        rng.state = rng.state.wrapping_add(initstate);
        rng.next_u32();
        rng
    }

    /// The next 32 uniformly distributed bits.
    #[inline]
    pub fn next_u32(&mut self) -> u32 {
        let old = self.state;
        self.state = old.wrapping_mul(PCG_MULT).wrapping_add(self.inc);
        let xorshifted = (((old >> 18) ^ old) >> 27) as u32;
        xorshifted.rotate_right((old >> 59) as u32)
    }

    /// A uniform number in `[0, 1)`.
    #[inline]
    pub fn next_f32(&mut self) -> f32 {
        to_unit(self.next_u32())
    }
}

/// Shirley & Chiu's concentric map from `[0,1)²` to the unit disk (area-preserving, low distortion).
/// Density: uniform, pdf [`uniform_disk_pdf`] = 1/π with respect to area.
pub fn uniform_disk_concentric(u: Vec2) -> Vec2 {
    let o = 2.0 * u - Vec2::ONE;
    if o.x == 0.0 && o.y == 0.0 {
        return Vec2::ZERO;
    }
    let (r, theta) = if o.x.abs() > o.y.abs() {
        (o.x, FRAC_PI_4 * (o.y / o.x))
    } else {
        (o.y, FRAC_PI_2 - FRAC_PI_4 * (o.x / o.y))
    };
    r * Vec2::new(theta.cos(), theta.sin())
}

/// The area density of [`uniform_disk_concentric`]: 1/π.
pub fn uniform_disk_pdf() -> f32 {
    1.0 / PI
}

/// A cosine-weighted direction on the hemisphere around local +z (Malley's method: a uniform disk
/// point lifted onto the hemisphere). Density [`cosine_hemisphere_pdf`] = cos θ / π per steradian.
pub fn cosine_hemisphere(u: Vec2) -> Vec3 {
    let d = uniform_disk_concentric(u);
    let z = (1.0 - d.length_squared()).max(0.0).sqrt();
    Vec3::new(d.x, d.y, z)
}

/// The solid-angle density of [`cosine_hemisphere`] for a direction with `cos θ = cos_theta`:
/// `max(cos θ, 0) / π`.
pub fn cosine_hemisphere_pdf(cos_theta: f32) -> f32 {
    cos_theta.max(0.0) / PI
}

/// A uniform direction on the hemisphere around local +z. Density [`uniform_hemisphere_pdf`].
pub fn uniform_hemisphere(u: Vec2) -> Vec3 {
    let z = u.x;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let phi = 2.0 * PI * u.y;
    Vec3::new(r * phi.cos(), r * phi.sin(), z)
}

/// The solid-angle density of [`uniform_hemisphere`]: 1/(2π).
pub fn uniform_hemisphere_pdf() -> f32 {
    1.0 / (2.0 * PI)
}

/// A uniform direction on the unit sphere (Archimedes: z uniform in `[-1,1]`, φ uniform).
/// Density [`uniform_sphere_pdf`] = 1/(4π) per steradian.
pub fn uniform_sphere(u: Vec2) -> Vec3 {
    let z = 1.0 - 2.0 * u.x;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let phi = 2.0 * PI * u.y;
    Vec3::new(r * phi.cos(), r * phi.sin(), z)
}

/// The solid-angle density of [`uniform_sphere`]: 1/(4π).
pub fn uniform_sphere_pdf() -> f32 {
    1.0 / (4.0 * PI)
}

/// A uniform direction in the cone around local +z with `cos θ ≥ cos_theta_max` (e.g. the cone a
/// sphere light subtends). Density [`uniform_cone_pdf`] = 1/(2π(1 − cos θmax)).
pub fn uniform_cone(u: Vec2, cos_theta_max: f32) -> Vec3 {
    let cos_theta = (1.0 - u.x) + u.x * cos_theta_max;
    let sin_theta = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
    let phi = 2.0 * PI * u.y;
    Vec3::new(sin_theta * phi.cos(), sin_theta * phi.sin(), cos_theta)
}

/// The solid-angle density of [`uniform_cone`]: 1/(2π(1 − cos θmax)).
pub fn uniform_cone_pdf(cos_theta_max: f32) -> f32 {
    1.0 / (2.0 * PI * (1.0 - cos_theta_max))
}

/// Uniform barycentrics `(b0, b1)` on a triangle (`b2 = 1 − b0 − b1`), by the square-root map
/// (pbrt-v3 §13.6.5): `b0 = 1 − √u₀`, `b1 = u₁√u₀`. The density is 1/area of the triangle.
pub fn uniform_triangle(u: Vec2) -> (f32, f32) {
    let su0 = u.x.sqrt();
    (1.0 - su0, u.y * su0)
}

/// Veach's power heuristic (β = 2) weight for a sample drawn from strategy f, with `nf` samples of f at
/// density `f_pdf` and `ng` samples of g at density `g_pdf`: `(nf·f)² / ((nf·f)² + (ng·g)²)`.
/// Returns 1 when f's density is infinite (a delta) and 0 when both are zero.
pub fn power_heuristic(nf: u32, f_pdf: f32, ng: u32, g_pdf: f32) -> f32 {
    // In f64 so that squaring large densities cannot overflow.
    let f = f64::from(nf) * f64::from(f_pdf);
    let g = f64::from(ng) * f64::from(g_pdf);
    if f.is_infinite() {
        return 1.0;
    }
    if g.is_infinite() {
        return 0.0;
    }
    let (f2, g2) = (f * f, g * g);
    if f2 + g2 > 0.0 {
        (f2 / (f2 + g2)) as f32
    } else {
        0.0
    }
}

/// A piecewise-constant density on `[0, 1)` with `n` equal bins (pbrt-v4's
/// `PiecewiseConstant1D`): bin `i` covers `[i/n, (i+1)/n)` and has density
/// `func[i] / ∫func`, where `∫func = Σ func / n`.
///
/// Negative and non-finite values count as zero. An all-zero function samples uniformly.
#[derive(Clone, Debug)]
pub struct Distribution1D {
    func: Vec<f32>,
    /// `cdf[0] = 0 … cdf[n] = 1`.
    cdf: Vec<f32>,
    func_int: f32,
}

impl Distribution1D {
    /// Tabulates `func` (at least one value).
    pub fn new(func: &[f32]) -> Result<Distribution1D, RenderError> {
        if func.is_empty() {
            return Err(RenderError::invalid(
                "distribution",
                "0 values",
                "at least one value",
            ));
        }
        let n = func.len();
        let mut func: Vec<f32> = func
            .iter()
            .map(|&v| if v.is_finite() && v > 0.0 { v } else { 0.0 })
            .collect();
        // Accumulate in f64 so long tables keep their precision.
        let mut cdf64 = Vec::with_capacity(n + 1);
        let mut acc = 0.0f64;
        cdf64.push(0.0);
        for &v in &func {
            acc += f64::from(v) / n as f64;
            cdf64.push(acc);
        }
        let mut func_int = acc as f32;
        if acc.is_nan() || acc <= 0.0 || !func_int.is_finite() || func_int == 0.0 {
            func.iter_mut().for_each(|v| *v = 1.0);
            func_int = 1.0;
            cdf64 = (0..=n).map(|i| i as f64 / n as f64).collect();
            acc = 1.0;
        }
        let mut cdf: Vec<f32> = cdf64.iter().map(|&c| (c / acc) as f32).collect();
        cdf[n] = 1.0;
        Ok(Distribution1D {
            func,
            cdf,
            func_int,
        })
    }

    /// The number of bins.
    pub fn len(&self) -> usize {
        self.func.len()
    }

    /// Always false: a distribution has at least one bin.
    pub fn is_empty(&self) -> bool {
        self.func.is_empty()
    }

    /// `∫₀¹ func` (the mean of the clamped values).
    pub fn integral(&self) -> f32 {
        self.func_int
    }

    /// The (clamped) value of bin `i`.
    pub fn func(&self, i: usize) -> f32 {
        self.func[i]
    }

    /// Draws `x ∈ [0, 1)` with density [`Self::pdf`] by inverting the piecewise-linear CDF.
    /// Returns `(x, pdf(x), bin index)`. Never lands in a zero-density bin.
    pub fn sample_continuous(&self, u: f32) -> (f32, f32, usize) {
        let n = self.func.len();
        let u = u.clamp(0.0, ONE_MINUS_EPSILON);
        // Last i with cdf[i] <= u, kept in 0..n.
        let i = (self.cdf.partition_point(|&c| c <= u).max(1) - 1).min(n - 1);
        let width = self.cdf[i + 1] - self.cdf[i];
        let du = if width > 0.0 {
            ((u - self.cdf[i]) / width).clamp(0.0, 1.0)
        } else {
            0.0
        };
        let x = ((i as f32 + du) / n as f32).min(ONE_MINUS_EPSILON);
        (x, self.func[i] / self.func_int, i)
    }

    /// The density at `x ∈ [0, 1)` (0 outside).
    pub fn pdf(&self, x: f32) -> f32 {
        if !(0.0..1.0).contains(&x) {
            return 0.0;
        }
        let n = self.func.len();
        let i = ((x * n as f32) as usize).min(n - 1);
        self.func[i] / self.func_int
    }
}

/// A piecewise-constant density on `[0,1)²` from a `width × height` table (row-major, row 0 at
/// `v ∈ [0, 1/height)`): a marginal [`Distribution1D`] over rows and one conditional per row, as in
/// pbrt-v4's `PiecewiseConstant2D`. For an environment map, weight each row by `sin θ` before building.
#[derive(Clone, Debug)]
pub struct Distribution2D {
    conditional: Vec<Distribution1D>,
    marginal: Distribution1D,
}

impl Distribution2D {
    /// Tabulates `func` (`width * height` values, row-major, both ≥ 1).
    pub fn new(func: &[f32], width: usize, height: usize) -> Result<Distribution2D, RenderError> {
        if width == 0 || height == 0 || width.checked_mul(height) != Some(func.len()) {
            return Err(RenderError::invalid(
                "2D distribution size",
                format!("{width}×{height} with {} values", func.len()),
                "width, height ≥ 1 and width·height values",
            ));
        }
        let conditional = func
            .chunks_exact(width)
            .map(Distribution1D::new)
            .collect::<Result<Vec<_>, _>>()?;
        // A row that was all zero samples uniformly inside itself but must weigh 0 in the marginal.
        let row_integrals: Vec<f32> = func
            .chunks_exact(width)
            .zip(&conditional)
            .map(|(row, c)| {
                if row.iter().any(|&v| v.is_finite() && v > 0.0) {
                    c.integral()
                } else {
                    0.0
                }
            })
            .collect();
        let marginal = Distribution1D::new(&row_integrals)?;
        Ok(Distribution2D {
            conditional,
            marginal,
        })
    }

    /// Draws `uv ∈ [0,1)²` (`u` along a row, `v` across rows) with density [`Self::pdf`]: `u.y` picks
    /// the row from the marginal, `u.x` the position within it. Returns `(uv, pdf)`.
    pub fn sample(&self, u: Vec2) -> (Vec2, f32) {
        let (v, pdf_v, row) = self.marginal.sample_continuous(u.y);
        let (x, pdf_u, _) = self.conditional[row].sample_continuous(u.x);
        (Vec2::new(x, v), pdf_v * pdf_u)
    }

    /// The density at `uv` (0 outside `[0,1)²`).
    pub fn pdf(&self, uv: Vec2) -> f32 {
        if !(0.0..1.0).contains(&uv.x) || !(0.0..1.0).contains(&uv.y) {
            return 0.0;
        }
        let rows = self.conditional.len();
        let row = ((uv.y * rows as f32) as usize).min(rows - 1);
        self.marginal.pdf(uv.y) * self.conditional[row].pdf(uv.x)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn samples(n: u32) -> impl Iterator<Item = Sampler> {
        (0..n).map(|i| Sampler::new(7, i % 97, i / 97, i))
    }

    #[test]
    fn sampler_is_deterministic_and_in_unit_interval() {
        let mut a = Sampler::new(1, 2, 3, 4);
        let mut b = Sampler::new(1, 2, 3, 4);
        let mut c = Sampler::new(1, 2, 3, 5);
        let xs: Vec<f32> = (0..64).map(|_| a.next_1d()).collect();
        let ys: Vec<f32> = (0..64).map(|_| b.next_1d()).collect();
        let zs: Vec<f32> = (0..64).map(|_| c.next_1d()).collect();
        assert_eq!(xs, ys);
        assert_ne!(xs, zs);
        assert!(xs.iter().all(|&x| (0.0..1.0).contains(&x)));
        // Mean of many draws is close to 1/2.
        let mut s = Sampler::new(0, 0, 0, 0);
        let mean = (0..100_000).map(|_| f64::from(s.next_1d())).sum::<f64>() / 1e5;
        assert!((mean - 0.5).abs() < 0.005, "{mean}");
        const { assert!(ONE_MINUS_EPSILON < 1.0) };
        assert_eq!(
            (u32::MAX >> 8) as f32 * (1.0 / 16_777_216.0),
            ONE_MINUS_EPSILON
        );
    }

    #[test]
    fn pcg32_matches_reference_sequence() {
        // pcg32_srandom_r(42, 54) from the PCG reference implementation's demo.
        let mut rng = Pcg32::new(42, 54);
        let got: Vec<u32> = (0..6).map(|_| rng.next_u32()).collect();
        assert_eq!(
            got,
            [
                0xa15c02b7, 0x7b47f409, 0xba1d3330, 0x83d2f293, 0xbfa4784b, 0xcbed606e
            ]
        );
    }

    #[test]
    fn warps_land_on_their_domains() {
        for mut s in samples(20_000) {
            let u = s.next_2d();
            let d = uniform_disk_concentric(u);
            assert!(d.length() <= 1.0 + 1e-6);
            let h = cosine_hemisphere(u);
            assert!((h.length() - 1.0).abs() < 1e-5 && h.z >= 0.0);
            let h = uniform_hemisphere(u);
            assert!((h.length() - 1.0).abs() < 1e-5 && h.z >= 0.0);
            let w = uniform_sphere(u);
            assert!((w.length() - 1.0).abs() < 1e-5);
            let c = uniform_cone(u, 0.8);
            assert!((c.length() - 1.0).abs() < 1e-5 && c.z >= 0.8 - 1e-6);
            let (b0, b1) = uniform_triangle(u);
            assert!(b0 >= 0.0 && b1 >= 0.0 && b0 + b1 <= 1.0 + 1e-6);
        }
    }

    #[test]
    fn warps_match_their_pdfs() {
        // Cosine hemisphere: E[1/pdf] over the hemisphere = its solid angle 2π.
        let n = 200_000;
        let mut acc = 0.0f64;
        let mut cone_acc = 0.0f64;
        let mut disk_quadrant = 0u32;
        let mut sphere_up = 0u32;
        let mut tri_b0_small = 0u32;
        for mut s in samples(n) {
            let u = s.next_2d();
            let w = cosine_hemisphere(u);
            acc += 1.0 / f64::from(cosine_hemisphere_pdf(w.z).max(1e-12));
            // E[cos θ] under the cosine density is 2/3.
            cone_acc += f64::from(w.z);
            if uniform_disk_concentric(u).min_element() > 0.0 {
                disk_quadrant += 1;
            }
            if uniform_sphere(u).z > 0.5 {
                sphere_up += 1;
            }
            if uniform_triangle(u).0 < 0.5 {
                tri_b0_small += 1;
            }
        }
        let n = f64::from(n);
        assert!((acc / n / (2.0 * std::f64::consts::PI) - 1.0).abs() < 0.05);
        assert!((cone_acc / n - 2.0 / 3.0).abs() < 0.005);
        assert!((f64::from(disk_quadrant) / n - 0.25).abs() < 0.005);
        assert!((f64::from(sphere_up) / n - 0.25).abs() < 0.005);
        // Area of {b0 < 1/2} in the triangle is 3/4.
        assert!((f64::from(tri_b0_small) / n - 0.75).abs() < 0.005);
        // Densities integrate: uniform densities times measure are 1.
        assert!((uniform_sphere_pdf() * 4.0 * PI - 1.0).abs() < 1e-6);
        assert!((uniform_cone_pdf(0.5) * 2.0 * PI * 0.5 - 1.0).abs() < 1e-6);
        assert!((uniform_disk_pdf() * PI - 1.0).abs() < 1e-6);
    }

    #[test]
    fn power_heuristic_weights() {
        assert_eq!(power_heuristic(1, 1.0, 1, 1.0), 0.5);
        assert_eq!(power_heuristic(1, f32::INFINITY, 1, 1.0), 1.0);
        assert_eq!(power_heuristic(1, 0.0, 1, 0.0), 0.0);
        let w = power_heuristic(1, 2.0, 1, 1.0) + power_heuristic(1, 1.0, 1, 2.0);
        assert!((w - 1.0).abs() < 1e-6);
    }

    #[test]
    fn distribution1d_pdf_integrates_and_sampling_matches() {
        let func = [0.0, 1.0, 3.0, 0.0, 4.0, 2.0, f32::NAN, -1.0];
        let d = Distribution1D::new(&func).unwrap();
        let n = func.len();
        // ∫pdf = Σ pdf(bin centre) / n = 1.
        let integral: f32 = (0..n)
            .map(|i| d.pdf((i as f32 + 0.5) / n as f32))
            .sum::<f32>()
            / n as f32;
        assert!((integral - 1.0).abs() < 1e-6);
        let mut hist = vec![0u32; n];
        let draws = 100_000;
        for mut s in samples(draws) {
            let (x, pdf, i) = d.sample_continuous(s.next_1d());
            assert!((0.0..1.0).contains(&x));
            assert_eq!(i, ((x * n as f32) as usize).min(n - 1));
            assert!((pdf - d.pdf(x)).abs() < 1e-6 && pdf > 0.0);
            hist[i] += 1;
        }
        for (i, &count) in hist.iter().enumerate() {
            let expected = d.pdf((i as f32 + 0.5) / n as f32) / n as f32;
            let got = count as f32 / draws as f32;
            assert!(
                (got - expected).abs() < 0.01,
                "bin {i}: {got} vs {expected}"
            );
        }
        assert!(Distribution1D::new(&[]).is_err());
        // All zero → uniform.
        let z = Distribution1D::new(&[0.0, 0.0]).unwrap();
        assert_eq!(z.pdf(0.3), 1.0);
        assert_eq!(z.sample_continuous(0.75).0, 0.75);
    }

    #[test]
    fn distribution2d_pdf_integrates_and_sampling_matches() {
        let (w, h) = (6, 4);
        let func: Vec<f32> = (0..w * h)
            .map(|i| {
                if i / w == 2 {
                    0.0
                } else {
                    ((i * 7) % 5) as f32 + 0.25
                }
            })
            .collect();
        let d = Distribution2D::new(&func, w, h).unwrap();
        let mut integral = 0.0;
        for y in 0..h {
            for x in 0..w {
                let uv = Vec2::new((x as f32 + 0.5) / w as f32, (y as f32 + 0.5) / h as f32);
                integral += d.pdf(uv) / (w * h) as f32;
            }
        }
        assert!((integral - 1.0).abs() < 1e-5, "{integral}");
        let mut hist = vec![0u32; w * h];
        let draws = 200_000;
        for mut s in samples(draws) {
            let (uv, pdf) = d.sample(s.next_2d());
            assert!((0.0..1.0).contains(&uv.x) && (0.0..1.0).contains(&uv.y));
            assert!(
                (pdf - d.pdf(uv)).abs() <= 1e-5 * pdf.max(1.0),
                "{pdf} {}",
                d.pdf(uv)
            );
            let (x, y) = ((uv.x * w as f32) as usize, (uv.y * h as f32) as usize);
            assert_ne!(y, 2, "sampled a zero row");
            hist[y * w + x] += 1;
        }
        for y in 0..h {
            for x in 0..w {
                let uv = Vec2::new((x as f32 + 0.5) / w as f32, (y as f32 + 0.5) / h as f32);
                let expected = d.pdf(uv) / (w * h) as f32;
                let got = hist[y * w + x] as f32 / draws as f32;
                assert!(
                    (got - expected).abs() < 0.005,
                    "({x},{y}): {got} vs {expected}"
                );
            }
        }
        assert!(Distribution2D::new(&func, 5, 4).is_err());
        assert!(Distribution2D::new(&[], 0, 0).is_err());
    }
}
