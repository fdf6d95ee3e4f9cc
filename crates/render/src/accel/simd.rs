//! Four-lane arithmetic for the wide BVH, with one implementation per instruction set, chosen at run
//! time ([`SimdPath`]).
//!
//! Every implementation computes each lane with the same IEEE-754 operation the scalar code uses (add,
//! subtract, multiply, correctly rounded divide, comparisons; `min`/`max` with SSE's `minps`/`maxps`
//! rule, which differs from `f32::min` only for NaN), and none fuses a multiply-add, so the traversal
//! returns bit-identical results on every path.

use std::ops::{Add, BitAnd, BitOr, Div, Mul, Not, Sub};
use std::sync::OnceLock;

/// A lane mask of four comparisons.
pub(crate) trait Mask:
    Copy + BitAnd<Output = Self> + BitOr<Output = Self> + Not<Output = Self>
{
    /// Bit `i` set when lane `i` is true.
    fn bits(self) -> u32;
}

/// Four `f32` lanes.
pub(crate) trait Lanes:
    Copy + Add<Output = Self> + Sub<Output = Self> + Mul<Output = Self> + Div<Output = Self>
{
    /// The comparison result type.
    type M: Mask;
    /// All lanes `x`.
    fn splat(x: f32) -> Self;
    /// Lanes from memory.
    fn load(a: &[f32; 4]) -> Self;
    /// Lanes to memory.
    fn to_array(self) -> [f32; 4];
    /// `minps`: per lane `self < o ? self : o`.
    fn min(self, o: Self) -> Self;
    /// `maxps`: per lane `self > o ? self : o`.
    fn max(self, o: Self) -> Self;
    /// Absolute value (sign bit cleared).
    fn abs(self) -> Self;
    /// `self < o`.
    fn lt(self, o: Self) -> Self::M;
    /// `self <= o`.
    fn le(self, o: Self) -> Self::M;
    /// `self > o`.
    fn gt(self, o: Self) -> Self::M;
    /// `self >= o`.
    fn ge(self, o: Self) -> Self::M;
    /// `self == o`.
    fn eq(self, o: Self) -> Self::M;
}

/// The portable path: four `f32`s in a row, one lane after the other.
#[derive(Clone, Copy, Debug)]
pub(crate) struct Scalar4([f32; 4]);

/// Lane mask of [`Scalar4`].
#[derive(Clone, Copy, Debug)]
pub(crate) struct ScalarMask(u32);

impl BitAnd for ScalarMask {
    type Output = Self;
    #[inline(always)]
    fn bitand(self, o: Self) -> Self {
        ScalarMask(self.0 & o.0)
    }
}
impl BitOr for ScalarMask {
    type Output = Self;
    #[inline(always)]
    fn bitor(self, o: Self) -> Self {
        ScalarMask(self.0 | o.0)
    }
}
impl Not for ScalarMask {
    type Output = Self;
    #[inline(always)]
    fn not(self) -> Self {
        ScalarMask(!self.0 & 0xF)
    }
}
impl Mask for ScalarMask {
    #[inline(always)]
    fn bits(self) -> u32 {
        self.0
    }
}

macro_rules! scalar_binop {
    ($tr:ident, $f:ident, $op:tt) => {
        impl $tr for Scalar4 {
            type Output = Self;
            #[inline(always)]
            fn $f(self, o: Self) -> Self {
                let (a, b) = (self.0, o.0);
                Scalar4([a[0] $op b[0], a[1] $op b[1], a[2] $op b[2], a[3] $op b[3]])
            }
        }
    };
}
scalar_binop!(Add, add, +);
scalar_binop!(Sub, sub, -);
scalar_binop!(Mul, mul, *);
scalar_binop!(Div, div, /);

#[inline(always)]
fn cmp4(a: [f32; 4], b: [f32; 4], f: impl Fn(f32, f32) -> bool) -> ScalarMask {
    ScalarMask(
        f(a[0], b[0]) as u32
            | (f(a[1], b[1]) as u32) << 1
            | (f(a[2], b[2]) as u32) << 2
            | (f(a[3], b[3]) as u32) << 3,
    )
}

impl Lanes for Scalar4 {
    type M = ScalarMask;
    #[inline(always)]
    fn splat(x: f32) -> Self {
        Scalar4([x; 4])
    }
    #[inline(always)]
    fn load(a: &[f32; 4]) -> Self {
        Scalar4(*a)
    }
    #[inline(always)]
    fn to_array(self) -> [f32; 4] {
        self.0
    }
    #[inline(always)]
    fn min(self, o: Self) -> Self {
        Scalar4(std::array::from_fn(|i| {
            if self.0[i] < o.0[i] {
                self.0[i]
            } else {
                o.0[i]
            }
        }))
    }
    #[inline(always)]
    fn max(self, o: Self) -> Self {
        Scalar4(std::array::from_fn(|i| {
            if self.0[i] > o.0[i] {
                self.0[i]
            } else {
                o.0[i]
            }
        }))
    }
    #[inline(always)]
    fn abs(self) -> Self {
        Scalar4(self.0.map(f32::abs))
    }
    #[inline(always)]
    fn lt(self, o: Self) -> ScalarMask {
        cmp4(self.0, o.0, |a, b| a < b)
    }
    #[inline(always)]
    fn le(self, o: Self) -> ScalarMask {
        cmp4(self.0, o.0, |a, b| a <= b)
    }
    #[inline(always)]
    fn gt(self, o: Self) -> ScalarMask {
        cmp4(self.0, o.0, |a, b| a > b)
    }
    #[inline(always)]
    fn ge(self, o: Self) -> ScalarMask {
        cmp4(self.0, o.0, |a, b| a >= b)
    }
    #[inline(always)]
    fn eq(self, o: Self) -> ScalarMask {
        cmp4(self.0, o.0, |a, b| a == b)
    }
}

/// SSE2 through `std::arch` (the x86-64 baseline, so always available there).
#[cfg(any(
    target_arch = "x86_64",
    all(target_arch = "x86", target_feature = "sse2")
))]
pub(crate) mod sse {
    #[cfg(target_arch = "x86")]
    use std::arch::x86::*;
    #[cfg(target_arch = "x86_64")]
    use std::arch::x86_64::*;
    use std::ops::{Add, BitAnd, BitOr, Div, Mul, Not, Sub};

    use super::{Lanes, Mask};

    /// Evaluates an SSE/SSE2 intrinsic.
    // SAFETY (every use): SSE and SSE2 are part of the x86-64 baseline (and required by this module's
    // `cfg` on 32-bit x86), so the instructions exist on every CPU this code runs on; the pointer
    // intrinsics get pointers to four valid f32s.
    macro_rules! sse {
        ($e:expr) => {
            unsafe { $e }
        };
    }

    /// Four lanes in one SSE register.
    #[derive(Clone, Copy, Debug)]
    pub(crate) struct Sse4(__m128);

    /// Lane mask of [`Sse4`] (all-ones or all-zeros lanes).
    #[derive(Clone, Copy, Debug)]
    pub(crate) struct SseMask(__m128);

    impl BitAnd for SseMask {
        type Output = Self;
        #[inline(always)]
        fn bitand(self, o: Self) -> Self {
            SseMask(sse!(_mm_and_ps(self.0, o.0)))
        }
    }
    impl BitOr for SseMask {
        type Output = Self;
        #[inline(always)]
        fn bitor(self, o: Self) -> Self {
            SseMask(sse!(_mm_or_ps(self.0, o.0)))
        }
    }
    impl Not for SseMask {
        type Output = Self;
        #[inline(always)]
        fn not(self) -> Self {
            SseMask(sse!(_mm_xor_ps(
                self.0,
                _mm_castsi128_ps(_mm_set1_epi32(-1))
            )))
        }
    }
    impl Mask for SseMask {
        #[inline(always)]
        fn bits(self) -> u32 {
            sse!(_mm_movemask_ps(self.0)) as u32
        }
    }

    macro_rules! sse_binop {
        ($tr:ident, $f:ident, $intr:ident) => {
            impl $tr for Sse4 {
                type Output = Self;
                #[inline(always)]
                fn $f(self, o: Self) -> Self {
                    Sse4(sse!($intr(self.0, o.0)))
                }
            }
        };
    }
    sse_binop!(Add, add, _mm_add_ps);
    sse_binop!(Sub, sub, _mm_sub_ps);
    sse_binop!(Mul, mul, _mm_mul_ps);
    sse_binop!(Div, div, _mm_div_ps);

    impl Lanes for Sse4 {
        type M = SseMask;
        #[inline(always)]
        fn splat(x: f32) -> Self {
            Sse4(sse!(_mm_set1_ps(x)))
        }
        #[inline(always)]
        fn load(a: &[f32; 4]) -> Self {
            // `loadu`: no alignment requirement.
            Sse4(sse!(_mm_loadu_ps(a.as_ptr())))
        }
        #[inline(always)]
        fn to_array(self) -> [f32; 4] {
            let mut a = [0.0f32; 4];
            sse!(_mm_storeu_ps(a.as_mut_ptr(), self.0));
            a
        }
        #[inline(always)]
        fn min(self, o: Self) -> Self {
            Sse4(sse!(_mm_min_ps(self.0, o.0)))
        }
        #[inline(always)]
        fn max(self, o: Self) -> Self {
            Sse4(sse!(_mm_max_ps(self.0, o.0)))
        }
        #[inline(always)]
        fn abs(self) -> Self {
            Sse4(sse!(_mm_and_ps(
                self.0,
                _mm_castsi128_ps(_mm_set1_epi32(0x7FFF_FFFF)),
            )))
        }
        #[inline(always)]
        fn lt(self, o: Self) -> SseMask {
            SseMask(sse!(_mm_cmplt_ps(self.0, o.0)))
        }
        #[inline(always)]
        fn le(self, o: Self) -> SseMask {
            SseMask(sse!(_mm_cmple_ps(self.0, o.0)))
        }
        #[inline(always)]
        fn gt(self, o: Self) -> SseMask {
            SseMask(sse!(_mm_cmpgt_ps(self.0, o.0)))
        }
        #[inline(always)]
        fn ge(self, o: Self) -> SseMask {
            SseMask(sse!(_mm_cmpge_ps(self.0, o.0)))
        }
        #[inline(always)]
        fn eq(self, o: Self) -> SseMask {
            SseMask(sse!(_mm_cmpeq_ps(self.0, o.0)))
        }
    }
}

/// Which instruction set the traversal runs on. Every path returns bit-identical results; they differ
/// only in speed.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash)]
pub enum SimdPath {
    /// Portable code, one lane after the other (every target).
    Scalar,
    /// SSE2, four lanes per instruction (x86 and x86-64).
    Sse2,
    /// The SSE2 code compiled with AVX2 enabled (VEX encoding, three-operand forms; no FMA), when the
    /// CPU has it.
    Avx2,
    /// The SSE2 code compiled with AVX-512 F and VL enabled (32 vector registers, so fewer spills; no
    /// FMA), when the CPU has them.
    Avx512,
}

impl SimdPath {
    /// Every path, fastest last.
    pub const ALL: [SimdPath; 4] = [
        SimdPath::Scalar,
        SimdPath::Sse2,
        SimdPath::Avx2,
        SimdPath::Avx512,
    ];

    /// Whether this CPU can run the path.
    pub fn is_available(self) -> bool {
        match self {
            SimdPath::Scalar => true,
            SimdPath::Sse2 => cfg!(any(
                target_arch = "x86_64",
                all(target_arch = "x86", target_feature = "sse2")
            )),
            SimdPath::Avx2 => avx2_detected(),
            SimdPath::Avx512 => avx512_detected(),
        }
    }

    /// The paths this CPU can run.
    pub fn available() -> impl Iterator<Item = SimdPath> {
        SimdPath::ALL.into_iter().filter(|p| p.is_available())
    }

    /// The path used by default: the fastest available one, unless the environment variable
    /// `SNELL_SIMD` names another (`scalar`, `sse2`, `avx2`, `avx512`; an unavailable or unknown name falls back
    /// to the fastest). Decided once per process.
    pub fn auto() -> SimdPath {
        static AUTO: OnceLock<SimdPath> = OnceLock::new();
        *AUTO.get_or_init(|| {
            let fastest = SimdPath::available().last().unwrap_or(SimdPath::Scalar);
            let wanted = std::env::var("SNELL_SIMD").ok().and_then(|s| {
                SimdPath::ALL
                    .into_iter()
                    .find(|p| p.name().eq_ignore_ascii_case(s.trim()))
            });
            wanted.filter(|p| p.is_available()).unwrap_or(fastest)
        })
    }

    /// Lower-case name, as `SNELL_SIMD` takes it.
    pub fn name(self) -> &'static str {
        match self {
            SimdPath::Scalar => "scalar",
            SimdPath::Sse2 => "sse2",
            SimdPath::Avx2 => "avx2",
            SimdPath::Avx512 => "avx512",
        }
    }
}

#[cfg(target_arch = "x86_64")]
fn avx2_detected() -> bool {
    std::arch::is_x86_feature_detected!("avx2")
}

#[cfg(not(target_arch = "x86_64"))]
fn avx2_detected() -> bool {
    false
}

#[cfg(target_arch = "x86_64")]
fn avx512_detected() -> bool {
    std::arch::is_x86_feature_detected!("avx512f")
        && std::arch::is_x86_feature_detected!("avx512vl")
}

#[cfg(not(target_arch = "x86_64"))]
fn avx512_detected() -> bool {
    false
}

/// Hints the CPU to fetch the cache line at `p` (no effect on results; a no-op off x86).
#[inline(always)]
pub(crate) fn prefetch<T>(p: *const T) {
    #[cfg(any(
        target_arch = "x86_64",
        all(target_arch = "x86", target_feature = "sse")
    ))]
    {
        #[cfg(target_arch = "x86")]
        use std::arch::x86::{_MM_HINT_T0, _mm_prefetch};
        #[cfg(target_arch = "x86_64")]
        use std::arch::x86_64::{_MM_HINT_T0, _mm_prefetch};
        // SAFETY: a prefetch never faults, whatever the address; SSE is baseline here.
        unsafe { _mm_prefetch::<_MM_HINT_T0>(p.cast::<i8>()) };
    }
    #[cfg(not(any(
        target_arch = "x86_64",
        all(target_arch = "x86", target_feature = "sse")
    )))]
    let _ = p;
}
