//! The one small hash and random-number generator of the whole project (renderer, tests and benches):
//! SplitMix64's finaliser as a hash, and PCG32 for long streams.
//!
//! **Hand-written on purpose** (a few lines each), so images stay bit-identical across dependency
//! upgrades: the pixel sampler hashes its seeds with [`mix64`].

/// SplitMix64's finaliser (Steele, Lea & Flood 2014): a bijective 64-bit mix with full avalanche.
#[inline]
pub fn mix64(mut z: u64) -> u64 {
    z = z.wrapping_add(0x9E37_79B9_7F4A_7C15);
    z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
    z ^ (z >> 31)
}

/// The PCG32 multiplier (O'Neill 2014, `pcg32` = XSH-RR output on a 64-bit LCG).
const PCG_MULT: u64 = 6_364_136_223_846_793_005;

/// 32 fixed-point bits to `[0, 1)`: the top 24 bits times 2⁻²⁴, so at most
/// [`super::ONE_MINUS_EPSILON`].
#[inline]
pub(crate) fn to_unit(x: u32) -> f32 {
    (x >> 8) as f32 * (1.0 / 16_777_216.0)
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

impl Pcg32 {
    /// A uniform `f64` in `[0, 1)` from two outputs (53 random bits).
    #[inline]
    pub fn next_f64(&mut self) -> f64 {
        let hi = u64::from(self.next_u32()) << 21;
        let lo = u64::from(self.next_u32() >> 11);
        (hi | lo) as f64 * (1.0 / (1u64 << 53) as f64)
    }

    /// A uniform integer in `0..n` (0 when `n` is 0): Lemire's multiply-shift on 64 random bits,
    /// negligibly biased for any `n` a test or bench uses.
    #[inline]
    pub fn below(&mut self, n: usize) -> usize {
        let r = (u64::from(self.next_u32()) << 32) | u64::from(self.next_u32());
        ((u128::from(r) * n as u128) >> 64) as usize
    }
}

impl Pcg32 {
    /// A uniform number in `[lo, hi)`.
    #[inline]
    pub fn next_range(&mut self, lo: f32, hi: f32) -> f32 {
        lo + (hi - lo) * self.next_f32()
    }

    /// A point uniform in the cube `[lo, hi)³`.
    #[inline]
    pub fn next_vec3(&mut self, lo: f32, hi: f32) -> glam::Vec3 {
        glam::Vec3::new(
            self.next_range(lo, hi),
            self.next_range(lo, hi),
            self.next_range(lo, hi),
        )
    }

    /// A unit vector uniform on the sphere (rejection from the cube, so no warp is involved).
    pub fn unit_vector(&mut self) -> glam::Vec3 {
        loop {
            let v = self.next_vec3(-1.0, 1.0);
            let l = v.length_squared();
            if l > 1e-4 && l <= 1.0 {
                return v / l.sqrt();
            }
        }
    }
}
