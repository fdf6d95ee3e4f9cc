//! The two numeric abstractions the optics core is generic over: a real scalar ([`Real`], for `f32` and
//! `f64`) and a 3-vector of it ([`Vector`], for glam's `Vec3`, `Vec3A` and `DVec3`).
//!
//! The renderer works in `f32`; reference checks and tables work in `f64`. Writing every formula once,
//! generically, guarantees the two precisions compute the same expression in the same order.

use core::fmt::{Debug, Display};
use core::ops::{Add, Div, Mul, Neg, Sub};

/// A real floating-point scalar: implemented for `f32` and `f64`.
pub trait Real:
    Copy
    + Debug
    + Display
    + PartialOrd
    + Default
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Send
    + Sync
    + 'static
{
    /// 0
    const ZERO: Self;
    /// 1
    const ONE: Self;
    /// 2
    const TWO: Self;
    /// 1/2
    const HALF: Self;
    /// Converts from `f64`, rounding to nearest.
    fn from_f64(x: f64) -> Self;
    /// Converts to `f64` (exact for both implementations).
    fn to_f64(self) -> f64;
    /// Square root.
    fn sqrt(self) -> Self;
    /// Absolute value.
    fn abs(self) -> Self;
    /// `self` raised to a real power (the libm `pow`).
    fn powf(self, e: Self) -> Self;
    /// Arc sine, in radians.
    fn asin(self) -> Self;
    /// Arc cosine, in radians.
    fn acos(self) -> Self;
    /// Four-quadrant arc tangent of `self / x`, in radians.
    fn atan2(self, x: Self) -> Self;
    /// Sine of an angle in radians.
    fn sin(self) -> Self;
    /// Cosine of an angle in radians.
    fn cos(self) -> Self;
    /// True when neither NaN nor infinite.
    fn is_finite(self) -> bool;
    /// The smaller of two values (NaN-ignoring, as `f64::min`).
    fn min(self, o: Self) -> Self;
    /// The larger of two values (NaN-ignoring, as `f64::max`).
    fn max(self, o: Self) -> Self;
    /// Clamps into `[lo, hi]`; NaN maps to `lo`.
    #[inline]
    fn clamp_to(self, lo: Self, hi: Self) -> Self {
        // `max` ignores a NaN operand, so a NaN input becomes `lo` rather than propagating.
        lo.max(self).min(hi)
    }
}

macro_rules! impl_real {
    ($t:ty) => {
        impl Real for $t {
            const ZERO: Self = 0.0;
            const ONE: Self = 1.0;
            const TWO: Self = 2.0;
            const HALF: Self = 0.5;
            #[inline]
            fn from_f64(x: f64) -> Self {
                x as $t
            }
            #[inline]
            fn to_f64(self) -> f64 {
                self as f64
            }
            #[inline]
            fn sqrt(self) -> Self {
                <$t>::sqrt(self)
            }
            #[inline]
            fn abs(self) -> Self {
                <$t>::abs(self)
            }
            #[inline]
            fn powf(self, e: Self) -> Self {
                <$t>::powf(self, e)
            }
            #[inline]
            fn asin(self) -> Self {
                <$t>::asin(self)
            }
            #[inline]
            fn acos(self) -> Self {
                <$t>::acos(self)
            }
            #[inline]
            fn atan2(self, x: Self) -> Self {
                <$t>::atan2(self, x)
            }
            #[inline]
            fn sin(self) -> Self {
                <$t>::sin(self)
            }
            #[inline]
            fn cos(self) -> Self {
                <$t>::cos(self)
            }
            #[inline]
            fn is_finite(self) -> bool {
                <$t>::is_finite(self)
            }
            #[inline]
            fn min(self, o: Self) -> Self {
                <$t>::min(self, o)
            }
            #[inline]
            fn max(self, o: Self) -> Self {
                <$t>::max(self, o)
            }
        }
    };
}
impl_real!(f32);
impl_real!(f64);

/// A 3-vector of [`Real`]s: implemented for `glam::Vec3`, `glam::Vec3A` and `glam::DVec3`.
pub trait Vector:
    Copy
    + Debug
    + PartialEq
    + Add<Output = Self>
    + Sub<Output = Self>
    + Neg<Output = Self>
    + Mul<<Self as Vector>::Scalar, Output = Self>
{
    /// The component type.
    type Scalar: Real;
    /// Dot product.
    fn dot(self, o: Self) -> Self::Scalar;
    /// Cross product.
    fn cross(self, o: Self) -> Self;
    /// Euclidean length.
    #[inline]
    fn length(self) -> Self::Scalar {
        self.dot(self).sqrt()
    }
}

macro_rules! impl_vector {
    ($v:ty, $s:ty) => {
        impl Vector for $v {
            type Scalar = $s;
            #[inline]
            fn dot(self, o: Self) -> $s {
                <$v>::dot(self, o)
            }
            #[inline]
            fn cross(self, o: Self) -> Self {
                <$v>::cross(self, o)
            }
        }
    };
}
impl_vector!(glam::Vec3, f32);
impl_vector!(glam::Vec3A, f32);
impl_vector!(glam::DVec3, f64);
