//! Pixel reconstruction filters, applied by **splatting**, as Mitsuba 3 does.
//!
//! A camera sample is taken at a position uniform in its pixel and added to **every** pixel whose
//! centre lies within the filter radius, with the weight `f(dx)·f(dy)` (`dx`, `dy`: the pixel centre
//! minus the sample position). A pixel's value is `Σ w·L / Σ w` ([`crate::film`]). The filters are
//! separable and their 1D profiles are Mitsuba 3's (`src/rfilters/*.cpp`):
//!
//! | Filter | parameters (Mitsuba 3 names, defaults) | radius | 1D profile `f(x)` for `|x| < radius` |
//! |---|---|---|---|
//! | `box` | — | 0.5 | 1 |
//! | `tent` | `radius` = 1 | `radius` | `max(0, 1 − |x|/r)` |
//! | `gaussian` | `stddev` = 0.5 | 4·stddev | `max(0, exp(−x²/2σ²) − exp(−r²/2σ²))` (Mitsuba 3.9's CUDA form; its CPU variants evaluate a polynomial fit of it, within 10⁻³) |
//! | `mitchell` | `B` = ⅓, `C` = ⅓ | 2 | the Mitchell–Netravali cubic (1988, eq. 8), signed |
//! | `catmullrom` | — | 2 | the Mitchell–Netravali cubic with B = 0, C = ½, signed |
//! | `lanczos` | `lobes` = 3 | `lobes` | `sinc(x)·sinc(x/lobes)`, signed |
//!
//! **Box of radius ½ is not splatted**: its splat covers exactly the sample's own pixel with weight 1,
//! so the driver adds the sample to its pixel (Mitsuba 3 drops a box filter of radius ½ from its image
//! block for the same reason). A box of another radius is splatted like the others.
//!
//! **Tabulated weights.** Like Mitsuba 3's scalar variants (`ReconstructionFilter::eval_discretized`),
//! the film does not evaluate the profile per splat but looks it up in a table of 31 values
//! `f(r·i/31)`, `i = 0..31`, indexed by `⌊|x|·31/r⌋` (and 0 from `|x| ≥ r` on): [`FilterTable`]. The
//! table costs one comparison and one load per weight, and gives the same weights as the references.
//!
//! **Why not filter importance sampling (pbrt-v4).** Earlier versions drew each sample's film offset
//! from the filter and added it to its own pixel only. That estimates the same filtered image, but each
//! pixel then averages only its own samples instead of every sample within the filter's footprint, so
//! its noise is larger (about √π× the RMSE for the default Gaussian, which kept four real scenes from
//! agreeing with Mitsuba 3), and signed filters (`mitchell`, `lanczos`) would need signed sample
//! weights anyway. Splatting needs a margin of the filter radius around tiles and crops (see
//! [`crate::render`]), which the fixed-point film merges exactly; importance sampling is therefore not
//! kept.
//!
//! [`Filter::default`] is the **box** filter (one sample per pixel, the plain pixel average most tests
//! expect), not Mitsuba's default Gaussian: scenes imported from Mitsuba XML pass their `rfilter`
//! (Gaussian when none is given) explicitly.

use std::f32::consts::PI;

use crate::RenderError;

/// Entries of a [`FilterTable`] before its final 0 (Mitsuba 3's `MI_FILTER_RESOLUTION`).
pub const FILTER_RESOLUTION: usize = 31;

/// Largest accepted filter radius in pixels.
pub const MAX_FILTER_RADIUS: f32 = 16.0;

/// A separable reconstruction filter. Offsets are in pixels.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum Filter {
    /// Constant weight on `[-radius, radius]`. Radius ½ covers exactly the pixel (and is not splatted).
    Box {
        /// Half-width in pixels (Mitsuba 3's `box` has 0.5).
        radius: f32,
    },
    /// The triangle (tent) filter `max(0, 1 − |x|/r)` per axis.
    Tent {
        /// Half-width in pixels (Mitsuba 3's `tent` default: 1).
        radius: f32,
    },
    /// A Gaussian shifted down to reach 0 at `radius`.
    Gaussian {
        /// Standard deviation in pixels (Mitsuba 3's default: 0.5).
        stddev: f32,
        /// Truncation radius in pixels (Mitsuba 3 uses 4·stddev).
        radius: f32,
    },
    /// The Mitchell–Netravali cubic of radius 2 (Mitchell & Netravali 1988, "Reconstruction filters in
    /// computer graphics", eq. 8). Negative lobes for `B < 1`.
    Mitchell {
        /// `B` (Mitsuba 3's default: ⅓).
        b: f32,
        /// `C` (Mitsuba 3's default: ⅓).
        c: f32,
    },
    /// The Catmull–Rom spline: the Mitchell–Netravali cubic with `B = 0`, `C = ½`.
    CatmullRom,
    /// The Lanczos-windowed sinc `sinc(πx)·sinc(πx/lobes)` of radius `lobes`. Signed.
    Lanczos {
        /// Number of lobes, which is the radius in pixels (Mitsuba 3's default: 3).
        lobes: u32,
    },
}

impl Default for Filter {
    /// The box filter of radius 0.5 (see the module documentation for why not Mitsuba's Gaussian).
    fn default() -> Self {
        Filter::BOX
    }
}

/// The Mitchell–Netravali cubic (1988, eq. 8) at `|x|`.
fn mitchell(x: f32, b: f32, c: f32) -> f32 {
    let x = x.abs();
    let (x2, x3) = (x * x, x * x * x);
    let v = if x < 1.0 {
        (12.0 - 9.0 * b - 6.0 * c) * x3 + (-18.0 + 12.0 * b + 6.0 * c) * x2 + (6.0 - 2.0 * b)
    } else if x < 2.0 {
        (-b - 6.0 * c) * x3
            + (6.0 * b + 30.0 * c) * x2
            + (-12.0 * b - 48.0 * c) * x
            + (8.0 * b + 24.0 * c)
    } else {
        0.0
    };
    v / 6.0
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
    /// Mitsuba 3's `mitchell`: B = C = ⅓.
    pub const MITCHELL: Filter = Filter::Mitchell {
        b: 1.0 / 3.0,
        c: 1.0 / 3.0,
    };
    /// Mitsuba 3's `lanczos`: 3 lobes.
    pub const LANCZOS: Filter = Filter::Lanczos { lobes: 3 };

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
            Filter::Mitchell { .. } | Filter::CatmullRom => 2.0,
            Filter::Lanczos { lobes } => lobes as f32,
        }
    }

    /// Whether the driver adds each sample to its own pixel only: the box of radius ½ (Mitsuba 3's
    /// `is_box_filter`).
    pub fn is_pixel_box(&self) -> bool {
        matches!(*self, Filter::Box { radius } if radius == 0.5)
    }

    /// How many pixels beyond a window a splat from inside it can reach: `⌊radius + ½⌋` (0 for the
    /// pixel box). Tiles and crops keep this margin.
    pub fn margin(&self) -> u32 {
        if self.is_pixel_box() {
            0
        } else {
            (self.radius() + 0.5).floor() as u32
        }
    }

    /// Checks the parameters: radius finite and in (0, 16] pixels, stddev finite and > 0, B and C
    /// finite, at least one lobe.
    pub fn validate(&self) -> Result<(), RenderError> {
        let r = self.radius();
        if !(r.is_finite() && r > 0.0 && r <= MAX_FILTER_RADIUS) {
            return Err(RenderError::invalid(
                "filter radius",
                r,
                format!("a finite number in (0, {MAX_FILTER_RADIUS}] pixels"),
            ));
        }
        match *self {
            Filter::Gaussian { stddev, .. } if !(stddev.is_finite() && stddev > 0.0) => Err(
                RenderError::invalid("gaussian filter stddev", stddev, "a finite number > 0"),
            ),
            Filter::Mitchell { b, c } if !(b.is_finite() && c.is_finite()) => {
                Err(RenderError::invalid(
                    "mitchell filter B, C",
                    format!("{b}, {c}"),
                    "finite numbers",
                ))
            }
            Filter::Box { .. }
            | Filter::Tent { .. }
            | Filter::Gaussian { .. }
            | Filter::Mitchell { .. }
            | Filter::CatmullRom
            | Filter::Lanczos { .. } => Ok(()),
        }
    }

    /// The 1D profile `f(x)` (not normalised; Mitsuba 3's `eval`). Zero outside `(-radius, radius)`
    /// except for the box, which includes its end points.
    pub fn eval(&self, x: f32) -> f32 {
        let r = self.radius();
        if x.is_nan() || x.abs() > r {
            return 0.0;
        }
        match *self {
            Filter::Box { .. } => 1.0,
            Filter::Tent { radius } => (1.0 - (x / radius).abs()).max(0.0),
            Filter::Gaussian { stddev, radius } => {
                let alpha = -1.0 / (2.0 * stddev * stddev);
                ((alpha * x * x).exp() - (alpha * radius * radius).exp()).max(0.0)
            }
            Filter::Mitchell { b, c } => mitchell(x, b, c),
            Filter::CatmullRom => mitchell(x, 0.0, 0.5),
            Filter::Lanczos { lobes } => {
                let x = x.abs();
                if x < f32::EPSILON {
                    return 1.0;
                }
                let x1 = PI * x;
                let x2 = x1 / lobes as f32;
                x1.sin() * x2.sin() / (x1 * x2)
            }
        }
    }

    /// The tabulated profile the film splats with.
    pub fn table(&self) -> FilterTable {
        let r = self.radius();
        let mut values = [0.0; FILTER_RESOLUTION + 1];
        for (i, v) in values.iter_mut().take(FILTER_RESOLUTION).enumerate() {
            *v = self.eval(r * i as f32 / FILTER_RESOLUTION as f32);
        }
        FilterTable {
            filter: *self,
            radius: r,
            scale: FILTER_RESOLUTION as f32 / r,
            values,
        }
    }
}

/// A filter's 1D profile tabulated at [`FILTER_RESOLUTION`] points (Mitsuba 3's
/// `eval_discretized`): what [`crate::film::Film::splat`] weighs with. Build it once with
/// [`Filter::table`].
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct FilterTable {
    filter: Filter,
    radius: f32,
    scale: f32,
    values: [f32; FILTER_RESOLUTION + 1],
}

impl FilterTable {
    /// The filter it tabulates.
    pub fn filter(&self) -> Filter {
        self.filter
    }

    /// The filter radius in pixels.
    pub fn radius(&self) -> f32 {
        self.radius
    }

    /// The tabulated weight at offset `x`: `values[min(⌊|x|·31/r⌋, 31)]`, the last entry 0.
    #[inline]
    pub fn weight(&self, x: f32) -> f32 {
        let i = ((x.abs() * self.scale) as usize).min(FILTER_RESOLUTION);
        self.values[i]
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn validation() {
        assert!(Filter::BOX.validate().is_ok());
        assert!(Filter::GAUSSIAN.validate().is_ok());
        assert!(Filter::MITCHELL.validate().is_ok());
        assert!(Filter::Box { radius: 0.0 }.validate().is_err());
        assert!(Filter::Tent { radius: f32::NAN }.validate().is_err());
        assert!(Filter::Lanczos { lobes: 0 }.validate().is_err());
        assert!(Filter::Lanczos { lobes: 17 }.validate().is_err());
        assert!(
            Filter::Mitchell {
                b: f32::INFINITY,
                c: 0.0
            }
            .validate()
            .is_err()
        );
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
        assert!(Filter::BOX.is_pixel_box() && !Filter::Box { radius: 1.0 }.is_pixel_box());
        assert_eq!(Filter::BOX.margin(), 0);
        assert_eq!(Filter::GAUSSIAN.margin(), 2);
        assert_eq!(Filter::TENT.margin(), 1);
        assert_eq!(Filter::Tent { radius: 1.5 }.margin(), 2);
    }

    #[test]
    fn profiles_match_closed_forms() {
        // Mitchell–Netravali: f(0) = (6 − 2B)/6; at x = 1 the inner branch gives
        // (12 − 9B − 6C − 18 + 12B + 6C + 6 − 2B)/6 = B/6, and the outer branch joins it there.
        let m = Filter::MITCHELL;
        assert!((m.eval(0.0) - (6.0 - 2.0 / 3.0) / 6.0).abs() < 1e-6);
        let below = mitchell(1.0 - 1e-4, 1.0 / 3.0, 1.0 / 3.0);
        let above = mitchell(1.0 + 1e-4, 1.0 / 3.0, 1.0 / 3.0);
        assert!((below - above).abs() < 1e-3 && (below - 1.0 / 18.0).abs() < 1e-3);
        assert_eq!(m.eval(2.0), 0.0);
        // Catmull–Rom interpolates: 1 at 0, 0 at ±1 and ±2, negative in between 1 and 2.
        let c = Filter::CatmullRom;
        assert!((c.eval(0.0) - 1.0).abs() < 1e-6);
        assert!(c.eval(1.0).abs() < 1e-6 && c.eval(1.5) < 0.0);
        // Lanczos: 1 at 0, zeros at the integers, negative on (1, 2).
        let l = Filter::LANCZOS;
        assert_eq!(l.eval(0.0), 1.0);
        assert!(l.eval(1.0).abs() < 1e-6 && l.eval(2.0).abs() < 1e-6 && l.eval(1.5) < 0.0);
        assert_eq!(l.eval(3.5), 0.0);
        // Gaussian reaches 0 at the radius; tent is linear.
        assert!(Filter::GAUSSIAN.eval(2.0).abs() < 1e-7);
        assert!((Filter::TENT.eval(0.25) - 0.75).abs() < 1e-7);
    }

    /// `eval` and `eval_discretized` of Mitsuba 3.9.1 (`scalar_rgb`) at x = 0, 0.3, 0.75, 1.2, 1.7,
    /// 2.5: `mi.load_dict({'type': 'mitchell'}).eval(x)` and so on.
    #[test]
    fn profiles_and_tables_match_mitsuba() {
        let xs = [0.0, 0.3, 0.75, 1.2, 1.7, 2.5];
        #[rustfmt::skip]
        let cases: [(Filter, [f32; 6], [f32; 6], f32); 8] = [
            (Filter::Tent { radius: 1.5 },
             [1.0, 0.8, 0.5, 0.2, 0.0, 0.0],
             [1.0, 0.806_451_6, 0.516_129, 0.225_806_5, 0.0, 0.0], 1e-6),
            (Filter::MITCHELL,
             [0.888_889, 0.740_389, 0.256_076_4, -0.014_222_3, -0.019_499_9, 0.0],
             [0.888_889, 0.775_745_1, 0.298_598_8, -0.005_042_5, -0.021_632_2, 0.0], 1e-6),
            (Filter::Mitchell { b: 0.5, c: 0.25 },
             [0.833_333_4, 0.702_833_4, 0.270_833_3, 0.010_666_6, -0.013_499_9, 0.0],
             [0.833_333_4, 0.733_974_5, 0.309_383_2, 0.020_800_5, -0.014_825_7, 0.0], 1e-6),
            (Filter::CatmullRom,
             [1.0, 0.8155, 0.226_562_5, -0.064_000_1, -0.031_499_9, 0.0],
             [1.0, 0.859_286_4, 0.277_03, -0.056_728_5, -0.035_245_7, 0.0], 1e-6),
            (Filter::LANCZOS,
             [1.0, 0.844_343_1, 0.270_189_8, -0.118_000_6, -0.083_231_1, 0.024_317_1],
             [1.0, 0.853_712_2, 0.366_151_9, -0.102_574_6, -0.099_666_5, 0.028_719_2], 1e-5),
            (Filter::Lanczos { lobes: 2 },
             [1.0, 0.826_974_6, 0.235_346_7, -0.078_667, -0.025_753_5, 0.0],
             [1.0, 0.869_712_7, 0.285_656, -0.070_594_5, -0.029_660_9, 0.0], 1e-5),
            (Filter::BOX, [1.0, 1.0, 0.0, 0.0, 0.0, 0.0], [1.0, 1.0, 0.0, 0.0, 0.0, 0.0], 0.0),
            // Mitsuba's CPU variants evaluate a degree-9 polynomial fit of the Gaussian (its CUDA
            // variant the exponential, as snell): they differ by less than 10⁻³.
            (Filter::GAUSSIAN,
             [0.999_247_1, 0.835_047_8, 0.324_242_6, 0.055_808_4, 0.002_744_1, 0.0],
             [0.999_247_1, 0.874_983_3, 0.364_836_2, 0.067_070_5, 0.003_252_9, 0.0], 1e-3),
        ];
        for (f, eval, table, tol) in cases {
            let t = f.table();
            for (k, &x) in xs.iter().enumerate() {
                // Mitsuba's box is 1 on [−½, ½): the end point 0.5 is outside; snell's includes it,
                // which no tabulated weight sees.
                assert!(
                    (f.eval(x) - eval[k]).abs() <= tol,
                    "{f:?} eval({x}) = {}",
                    f.eval(x)
                );
                assert!(
                    (t.weight(x) - table[k]).abs() <= tol,
                    "{f:?} table({x}) = {}",
                    t.weight(x)
                );
            }
        }
    }

    #[test]
    fn table_steps_like_mitsuba() {
        let f = Filter::TENT;
        let t = f.table();
        assert_eq!(t.weight(0.0), 1.0);
        // Bin i covers [i/31, (i+1)/31) and holds f(i/31).
        let x = 10.5 / 31.0;
        assert!((t.weight(x) - f.eval(10.0 / 31.0)).abs() < 1e-7);
        assert!((t.weight(-x) - t.weight(x)).abs() == 0.0);
        assert_eq!(t.weight(1.0), 0.0);
        assert_eq!(t.weight(100.0), 0.0);
    }
}
