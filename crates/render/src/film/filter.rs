//! Pixel reconstruction filters, applied by **filter importance sampling**.
//!
//! Instead of splatting each sample into its neighbours with a filter weight (Mitsuba 3's default), the
//! driver draws the sample's film offset from the filter itself ([`Filter::sample`]) and adds the sample to
//! its own pixel with weight 1 (pbrt-v4's `FilterSampler`, Ernst et al. 2006). Each pixel's value is then
//! the filter-weighted average of radiance around its centre, and, crucially for distributed rendering,
//! a pixel depends on its own samples only: a crop never needs its neighbours' samples, and crops merge
//! exactly.
//!
//! The filters are separable: a 2D offset is two independent 1D draws, `x` from `u.x` and `y` from `u.y`.
//!
//! | Filter | parameters (Mitsuba 3 names, defaults) | 1D profile on `[-r, r]` |
//! |---|---|---|
//! | `box` | `radius` = 0.5 | constant |
//! | `tent` | `radius` = 1 | `r − |x|` |
//! | `gaussian` | `stddev` = 0.5, radius = 4·stddev | `exp(−x²/2σ²)`, truncated at `r` (not shifted to 0 at `r`, as the sampled density needs no shift) |
//!
//! [`Filter::default`] is the **box** filter of radius 0.5 (one sample anywhere in its pixel), not
//! Mitsuba's default Gaussian: it gives the sharpest image and the plain pixel average that most tests and
//! comparisons expect. Scenes imported from Mitsuba XML should pass their `rfilter` (Gaussian when none is
//! given) explicitly.
//!
//! ```xml
//! <rfilter type="gaussian"><float name="stddev" value="0.5"/></rfilter>
//! ```

use std::f64::consts::{PI, SQRT_2};

use glam::Vec2;

use crate::RenderError;

/// A separable reconstruction filter. Offsets are in pixels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Filter {
    /// Uniform offsets in `[-radius, radius]²`. Radius 0.5 covers exactly the pixel.
    Box {
        /// Half-width in pixels (Mitsuba 3's `box` has 0.5).
        radius: f32,
    },
    /// The triangle (tent) filter `max(0, r − |x|)` per axis.
    Tent {
        /// Half-width in pixels (Mitsuba 3's `tent` default: 1).
        radius: f32,
    },
    /// A Gaussian truncated at `radius`.
    Gaussian {
        /// Standard deviation in pixels (Mitsuba 3's default: 0.5).
        stddev: f32,
        /// Truncation radius in pixels (Mitsuba 3 uses 4·stddev).
        radius: f32,
    },
}

impl Default for Filter {
    /// The box filter of radius 0.5 (see the module documentation for why not Mitsuba's Gaussian).
    fn default() -> Self {
        Filter::BOX
    }
}

/// The error function erf(x), by Numerical Recipes' Chebyshev fit of erfc (fractional error below
/// 1.2·10⁻⁷ everywhere).
fn erf(x: f64) -> f64 {
    let z = x.abs();
    let t = 1.0 / (1.0 + 0.5 * z);
    let poly = -z * z - 1.265_512_23
        + t * (1.000_023_68
            + t * (0.374_091_96
                + t * (0.096_784_18
                    + t * (-0.186_288_06
                        + t * (0.278_868_07
                            + t * (-1.135_203_98
                                + t * (1.488_515_87 + t * (-0.822_152_23 + t * 0.170_872_77))))))));
    let erfc = t * poly.exp();
    if x >= 0.0 { 1.0 - erfc } else { erfc - 1.0 }
}

/// The inverse error function on (−1, 1), by Giles' (2010) single-precision polynomial fits, refined by
/// two Newton steps on [`erf`].
fn erf_inv(a: f64) -> f64 {
    let a = a.clamp(-1.0 + 1e-15, 1.0 - 1e-15);
    let mut w = -((1.0 - a) * (1.0 + a)).ln();
    let p = if w < 5.0 {
        w -= 2.5;
        let mut p = 2.810_226_36e-08;
        for c in [
            3.432_739_39e-07,
            -3.523_387_7e-06,
            -4.391_506_54e-06,
            0.000_218_580_87,
            -0.001_253_725_03,
            -0.004_177_681_64,
            0.246_640_727,
            1.501_409_41,
        ] {
            p = c + p * w;
        }
        p
    } else {
        w = w.sqrt() - 3.0;
        let mut p = -0.000_200_214_257;
        for c in [
            0.000_100_950_558,
            0.001_349_343_22,
            -0.003_673_428_44,
            0.005_739_507_73,
            -0.007_622_461_3,
            0.009_438_870_47,
            1.001_674_06,
            2.832_976_82,
        ] {
            p = c + p * w;
        }
        p
    };
    let mut x = p * a;
    for _ in 0..2 {
        let deriv = 2.0 / PI.sqrt() * (-x * x).exp();
        if deriv > 0.0 {
            x -= (erf(x) - a) / deriv;
        }
    }
    x
}

impl Filter {
    /// Mitsuba 3's `box`: radius 0.5.
    pub const BOX: Filter = Filter::Box { radius: 0.5 };
    /// Mitsuba 3's `tent`: radius 1.
    pub const TENT: Filter = Filter::Tent { radius: 1.0 };
    /// Mitsuba 3's `gaussian`: stddev 0.5, radius 4·stddev = 2.
    pub const GAUSSIAN: Filter = Filter::Gaussian {
        stddev: 0.5,
        radius: 2.0,
    };

    /// A Gaussian with Mitsuba 3's truncation radius 4·`stddev`.
    pub fn gaussian(stddev: f32) -> Filter {
        Filter::Gaussian {
            stddev,
            radius: 4.0 * stddev,
        }
    }

    /// The support's half-width in pixels.
    pub fn radius(&self) -> f32 {
        match *self {
            Filter::Box { radius } | Filter::Tent { radius } | Filter::Gaussian { radius, .. } => {
                radius
            }
        }
    }

    /// Checks the parameters: radius finite and > 0 (and ≤ 64 pixels), stddev finite and > 0.
    pub fn validate(&self) -> Result<(), RenderError> {
        let r = self.radius();
        if !(r.is_finite() && r > 0.0 && r <= 64.0) {
            return Err(RenderError::invalid(
                "filter radius",
                r,
                "a finite number in (0, 64] pixels",
            ));
        }
        if let Filter::Gaussian { stddev, .. } = *self
            && !(stddev.is_finite() && stddev > 0.0)
        {
            return Err(RenderError::invalid(
                "gaussian filter stddev",
                stddev,
                "a finite number > 0",
            ));
        }
        Ok(())
    }

    /// A film offset (in pixels, relative to the pixel centre) drawn with density [`Self::pdf`] from
    /// `u ∈ [0,1)²`: box uniformly, tent by inverting its quadratic CDF, Gaussian by the inverse CDF of
    /// the truncated normal. Always within `[-radius, radius]²`.
    pub fn sample(&self, u: Vec2) -> Vec2 {
        Vec2::new(self.sample_1d(u.x), self.sample_1d(u.y))
    }

    fn sample_1d(&self, u: f32) -> f32 {
        let u = f64::from(u);
        let x = match *self {
            Filter::Box { radius } => f64::from(radius) * (2.0 * u - 1.0),
            Filter::Tent { radius } => {
                // CDF on [-r, 0]: (1 + x/r)²/2.
                let r = f64::from(radius);
                if u < 0.5 {
                    r * ((2.0 * u).sqrt() - 1.0)
                } else {
                    r * (1.0 - (2.0 - 2.0 * u).sqrt())
                }
            }
            Filter::Gaussian { stddev, radius } => {
                let s = SQRT_2 * f64::from(stddev);
                let e = erf(f64::from(radius) / s);
                s * erf_inv(e * (2.0 * u - 1.0))
            }
        };
        let r = self.radius();
        (x as f32).clamp(-r, r)
    }

    /// The normalised 1D profile (integrates to 1 over `[-radius, radius]`).
    pub fn pdf_1d(&self, x: f32) -> f32 {
        let r = self.radius();
        if x.is_nan() || x.abs() > r {
            return 0.0;
        }
        match *self {
            Filter::Box { radius } => 0.5 / radius,
            Filter::Tent { radius } => (radius - x.abs()) / (radius * radius),
            Filter::Gaussian { stddev, radius } => {
                let (x, sd, r) = (f64::from(x), f64::from(stddev), f64::from(radius));
                let norm = sd * (2.0 * PI).sqrt() * erf(r / (SQRT_2 * sd));
                ((-x * x / (2.0 * sd * sd)).exp() / norm) as f32
            }
        }
    }

    /// The normalised 2D density of [`Self::sample`]'s offsets: `pdf_1d(x)·pdf_1d(y)`.
    pub fn pdf(&self, offset: Vec2) -> f32 {
        self.pdf_1d(offset.x) * self.pdf_1d(offset.y)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn erf_and_inverse_agree() {
        assert!((erf(0.5) - 0.520_499_877_813_046_5).abs() < 2e-7);
        assert!((erf(-1.5) + 0.966_105_146_475_310_7).abs() < 2e-7);
        for i in 1..200 {
            let a = -0.9999 + 1.9998 * f64::from(i) / 200.0;
            assert!((erf(erf_inv(a)) - a).abs() < 1e-9, "{a}");
        }
    }

    #[test]
    fn validation() {
        assert!(Filter::BOX.validate().is_ok());
        assert!(Filter::GAUSSIAN.validate().is_ok());
        assert!(Filter::Box { radius: 0.0 }.validate().is_err());
        assert!(Filter::Tent { radius: f32::NAN }.validate().is_err());
        assert!(
            Filter::Gaussian {
                stddev: -1.0,
                radius: 2.0
            }
            .validate()
            .is_err()
        );
        assert_eq!(Filter::default(), Filter::Box { radius: 0.5 });
        assert_eq!(Filter::gaussian(0.5), Filter::GAUSSIAN);
    }

    #[test]
    fn sample_endpoints() {
        for f in [Filter::BOX, Filter::TENT, Filter::GAUSSIAN] {
            let r = f.radius();
            assert!(f.sample(Vec2::ZERO).x >= -r);
            assert!(f.sample(Vec2::splat(crate::sampling::ONE_MINUS_EPSILON)).x <= r);
            assert!(f.sample(Vec2::splat(0.5)).length() < 1e-6);
        }
    }
}
