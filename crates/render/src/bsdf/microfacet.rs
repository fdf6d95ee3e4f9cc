//! Microfacet distributions (Mitsuba 3's `MicrofacetDistribution`): Beckmann and GGX
//! (Trowbridge–Reitz), isotropic or anisotropic (α_u along the frame's `s` = ∂p/∂u, α_v along `t`),
//! with Smith's shadowing-masking and two ways to sample a microfacet normal: the visible normals
//! seen from `wo` (Heitz 2018 for GGX, the numerically inverted CDF Mitsuba uses for Beckmann) or
//! the whole distribution D(m) cos θm.
//!
//! Equation numbers are Walter et al. 2007, "Microfacet Models for Refraction through Rough
//! Surfaces" (D: (25) Beckmann, (33) GGX; G1: (27) Beckmann's rational fit, (34) GGX; sampling
//! (28) and (35)); the visible-normal method is Heitz 2018, "Sampling the GGX Distribution of
//! Visible Normals", and Heitz and d'Eon 2014 for the Beckmann slope CDF.
//!
//! Everything is in the local shading frame with the macro normal at +z; directions on the lower
//! side are the callers' business (they mirror the frame first).

use crate::Color;
use crate::texture::Texture;
use glam::{Vec2, Vec3};

/// Which microfacet normal distribution.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq, Hash)]
pub enum MicrofacetType {
    /// Beckmann: Gaussian random slopes (Mitsuba's default).
    #[default]
    Beckmann,
    /// GGX / Trowbridge–Reitz: longer tails.
    Ggx,
}

/// The smallest roughness used, as Mitsuba's `configure()`: below it D overflows f32 ranges near
/// the peak and the lobe is a delta in all but name.
pub const MIN_ALPHA: f32 = 1e-4;

/// Roughness parameters (α_u, α_v) as float textures evaluated at the hit's uv, so a texture can
/// replace a constant without changing the BSDFs. Constants are `Texture::Constant` of a grey
/// colour; a colour texture is read as its luminance ([`Texture::eval_1`]).
#[derive(Clone, Debug)]
pub struct Roughness {
    /// α along the tangent `s` (∂p/∂u).
    pub alpha_u: Texture,
    /// α along the bitangent `t`.
    pub alpha_v: Texture,
}

impl Roughness {
    /// The same constant α in every direction.
    pub fn isotropic(alpha: f32) -> Self {
        Roughness::anisotropic(alpha, alpha)
    }

    /// Constant α_u along ∂p/∂u and α_v across it.
    pub fn anisotropic(alpha_u: f32, alpha_v: f32) -> Self {
        Roughness {
            alpha_u: Texture::Constant(Color::splat(alpha_u)),
            alpha_v: Texture::Constant(Color::splat(alpha_v)),
        }
    }

    /// (α_u, α_v) at `uv`.
    #[inline]
    pub fn eval(&self, uv: Vec2) -> (f32, f32) {
        (self.alpha_u.eval_1(uv), self.alpha_v.eval_1(uv))
    }

    /// The constant values, when both are constant (what validation can check up front).
    pub fn constant(&self) -> Option<(f32, f32)> {
        match (&self.alpha_u, &self.alpha_v) {
            (Texture::Constant(_), Texture::Constant(_)) => Some(self.eval(Vec2::ZERO)),
            (Texture::Constant(_), _)
            | (Texture::Checkerboard { .. }, _)
            | (Texture::Bitmap { .. }, _) => None,
        }
    }
}

/// One distribution with concrete roughness, as a BSDF builds it at a hit.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MicrofacetDistribution {
    /// Beckmann or GGX.
    pub kind: MicrofacetType,
    /// α along x (the tangent `s`).
    pub alpha_u: f32,
    /// α along y.
    pub alpha_v: f32,
    /// Sample the normals visible from `wo` (else the whole distribution).
    pub sample_visible: bool,
}

impl MicrofacetDistribution {
    /// A distribution; α below [`MIN_ALPHA`] (or not finite) is raised to it.
    pub fn new(kind: MicrofacetType, alpha_u: f32, alpha_v: f32, sample_visible: bool) -> Self {
        let clamp = |a: f32| if a >= MIN_ALPHA { a } else { MIN_ALPHA };
        MicrofacetDistribution {
            kind,
            alpha_u: clamp(alpha_u),
            alpha_v: clamp(alpha_v),
            sample_visible,
        }
    }

    /// Whether α_u = α_v.
    #[inline]
    pub fn is_isotropic(&self) -> bool {
        self.alpha_u == self.alpha_v
    }

    /// Both α scaled by `s` (Walter et al.'s wider sampling lobe, section 5.3).
    pub fn scaled(mut self, s: f32) -> Self {
        self.alpha_u *= s;
        self.alpha_v *= s;
        self
    }

    /// The normal distribution D(m) (25, 33), per unit solid angle of m, normalised so that
    /// ∫ D(m) cos θm dωm = 1; 0 for m below the macro surface or where it underflows.
    pub fn d(&self, m: Vec3) -> f32 {
        let cos2 = m.z * m.z;
        if m.z <= 0.0 {
            return 0.0;
        }
        let (ax, ay) = (m.x / self.alpha_u, m.y / self.alpha_v);
        let a_uv = self.alpha_u * self.alpha_v;
        let r = match self.kind {
            MicrofacetType::Beckmann => {
                (-(ax * ax + ay * ay) / cos2).exp() / (std::f32::consts::PI * a_uv * cos2 * cos2)
            }
            MicrofacetType::Ggx => {
                let q = ax * ax + ay * ay + cos2;
                1.0 / (std::f32::consts::PI * a_uv * q * q)
            }
        };
        // Mitsuba's guard against tiny values that only cause trouble downstream; also catches NaN
        // and infinity from a horizontal m.
        if r * m.z > 1e-20 && r.is_finite() {
            r
        } else {
            0.0
        }
    }

    /// Smith's masking G1(v, m) (27 for Beckmann, its rational fit, < 0.35 % error; 34 for GGX),
    /// 0 when v sees the back of the microfacet or the microfacet from below.
    pub fn g1(&self, v: Vec3, m: Vec3) -> f32 {
        if v.dot(m) * v.z <= 0.0 {
            return 0.0; // the back of a microfacet is not visible from the front, nor vice versa
        }
        let xy_alpha_2 = (self.alpha_u * v.x).powi(2) + (self.alpha_v * v.y).powi(2);
        if xy_alpha_2 == 0.0 {
            return 1.0; // normal incidence: nothing shadows
        }
        let tan_theta_alpha_2 = xy_alpha_2 / (v.z * v.z);
        match self.kind {
            MicrofacetType::Beckmann => {
                let a = 1.0 / tan_theta_alpha_2.sqrt();
                if a >= 1.6 {
                    1.0
                } else {
                    (3.535 * a + 2.181 * a * a) / (1.0 + 2.276 * a + 2.577 * a * a)
                }
            }
            MicrofacetType::Ggx => 2.0 / (1.0 + (1.0 + tan_theta_alpha_2).sqrt()),
        }
    }

    /// The separable Smith shadowing-masking G(wo, wi, m) = G1(wo, m) G1(wi, m) (23).
    #[inline]
    pub fn g(&self, wo: Vec3, wi: Vec3, m: Vec3) -> f32 {
        self.g1(wo, m) * self.g1(wi, m)
    }

    /// The density of [`MicrofacetDistribution::sample`] over m: D(m) G1(wo, m) |wo·m| / cos θo for
    /// visible normals (Heitz 2018, eq. 1 there), D(m) cos θm otherwise (Walter et al. (24)).
    pub fn pdf(&self, wo: Vec3, m: Vec3) -> f32 {
        let d = self.d(m);
        if d == 0.0 {
            return 0.0;
        }
        let p = if self.sample_visible {
            if wo.z <= 0.0 {
                return 0.0;
            }
            d * self.g1(wo, m) * wo.dot(m).abs() / wo.z
        } else {
            d * m.z
        };
        if p.is_finite() { p } else { 0.0 }
    }

    /// A microfacet normal for `u` ∈ [0,1)², with its pdf (`pdf(wo, m)`); `wo` must be on the
    /// upper side for visible-normal sampling. A zero pdf marks a sample to discard.
    pub fn sample(&self, wo: Vec3, u: Vec2) -> (Vec3, f32) {
        let m = if self.sample_visible {
            match self.kind {
                MicrofacetType::Ggx => self.sample_visible_ggx(wo, u),
                MicrofacetType::Beckmann => self.sample_visible_beckmann(wo, u),
            }
        } else {
            self.sample_all(u)
        };
        if !m.is_finite() || m.z <= 0.0 {
            return (Vec3::Z, 0.0);
        }
        (m, self.pdf(wo, m))
    }

    /// The whole distribution: φ from u.y (anisotropic: Walter-style stretch of tan φ), θm by
    /// inverting the CDF of D cos θm in u.x ((28) Beckmann, (35) GGX).
    fn sample_all(&self, u: Vec2) -> Vec3 {
        let (sin_phi, cos_phi, alpha_2) = if self.is_isotropic() {
            let (s, c) = (2.0 * std::f32::consts::PI * u.y).sin_cos();
            (s, c, self.alpha_u * self.alpha_u)
        } else {
            let tmp = self.alpha_v / self.alpha_u * (2.0 * std::f32::consts::PI * u.y).tan();
            let c = (1.0 / (tmp * tmp + 1.0).sqrt()).copysign((u.y - 0.5).abs() - 0.25);
            let s = c * tmp;
            let a2 = 1.0 / ((c / self.alpha_u).powi(2) + (s / self.alpha_v).powi(2));
            (s, c, a2)
        };
        let cos_theta = match self.kind {
            MicrofacetType::Beckmann => 1.0 / (1.0 - alpha_2 * (1.0 - u.x).ln()).sqrt(),
            MicrofacetType::Ggx => {
                let tan2 = alpha_2 * u.x / (1.0 - u.x);
                1.0 / (1.0 + tan2).sqrt()
            }
        };
        let sin_theta = (1.0 - cos_theta * cos_theta).max(0.0).sqrt();
        Vec3::new(cos_phi * sin_theta, sin_phi * sin_theta, cos_theta)
    }

    /// Heitz 2018, listing 1: stretch `wo` to the α = 1 configuration, sample the projected area of
    /// the hemisphere it sees (a disk, its lower half squashed by (1 + cos θ)/2), lift to the
    /// hemisphere, unstretch.
    fn sample_visible_ggx(&self, wo: Vec3, u: Vec2) -> Vec3 {
        let vh = Vec3::new(self.alpha_u * wo.x, self.alpha_v * wo.y, wo.z).normalize();
        let lensq = vh.x * vh.x + vh.y * vh.y;
        let t1 = if lensq > 0.0 {
            Vec3::new(-vh.y, vh.x, 0.0) / lensq.sqrt()
        } else {
            Vec3::X
        };
        let t2 = vh.cross(t1);
        let r = u.x.sqrt();
        let (sp, cp) = (2.0 * std::f32::consts::PI * u.y).sin_cos();
        let p1 = r * cp;
        let s = 0.5 * (1.0 + vh.z);
        let p2 = (1.0 - s) * (1.0 - p1 * p1).max(0.0).sqrt() + s * (r * sp);
        let nh = t1 * p1 + t2 * p2 + vh * (1.0 - p1 * p1 - p2 * p2).max(0.0).sqrt();
        Vec3::new(self.alpha_u * nh.x, self.alpha_v * nh.y, nh.z.max(0.0)).normalize()
    }

    /// Visible Beckmann normals as Mitsuba samples them: stretch `wo`, sample the α = 1 slope
    /// distribution seen from θ (the x slope by inverting its CDF in the erf domain, the y slope
    /// Gaussian), rotate by φ of the stretched `wo` and unstretch.
    fn sample_visible_beckmann(&self, wo: Vec3, u: Vec2) -> Vec3 {
        let wi = Vec3::new(self.alpha_u * wo.x, self.alpha_v * wo.y, wo.z).normalize();
        let sin_theta = (1.0 - wi.z * wi.z).max(0.0).sqrt();
        let (sin_phi, cos_phi) = if sin_theta > 0.0 {
            (
                (wi.y / sin_theta).clamp(-1.0, 1.0),
                (wi.x / sin_theta).clamp(-1.0, 1.0),
            )
        } else {
            (0.0, 1.0)
        };
        let (sx, sy) = beckmann_slopes_11(f64::from(wi.z), u);
        let (sx, sy) = (sx as f32, sy as f32);
        let slope_x = (cos_phi * sx - sin_phi * sy) * self.alpha_u;
        let slope_y = (sin_phi * sx + cos_phi * sy) * self.alpha_v;
        Vec3::new(-slope_x, -slope_y, 1.0).normalize()
    }
}

const INV_SQRT_PI: f64 = 0.564_189_583_547_756_3;

/// Slopes (x, y) of the α = 1 Beckmann distribution of normals visible from cos θi (Heitz and
/// d'Eon 2014; Mitsuba's inversion): the CDF of the x slope, written in x' = erf(slope),
/// is (1 + x' + tan θ e^{−erfinv(x')²}/√π) / (1 + erf(cot θ) + tan θ e^{−cot² θ}/√π), inverted by
/// safeguarded Newton steps from Mitsuba's initial guess; f64 throughout so the inversion does not
/// bias the distribution.
fn beckmann_slopes_11(cos_theta_i: f64, u: Vec2) -> (f64, f64) {
    let c = cos_theta_i.clamp(1e-7, 1.0);
    let s = (1.0 - c * c).max(0.0).sqrt();
    let tan = s / c;
    let cot = if s > 0.0 { c / s } else { f64::INFINITY };
    let maxval = erf(cot);
    let ux = f64::from(u.x).clamp(1e-6, 1.0 - 1e-6);
    let uy = f64::from(u.y).clamp(1e-6, 1.0 - 1e-6);
    let tail = if cot.is_finite() {
        INV_SQRT_PI * tan * (-cot * cot).exp()
    } else {
        0.0
    };
    let target = ux * (1.0 + maxval + tail);
    // The analytic solution for θ = π/2, the most nonlinear case, as the first guess.
    let mut x = maxval - (maxval + 1.0) * erf((-ux.ln()).sqrt());
    let (mut lo, mut hi) = (-1.0f64, maxval);
    for _ in 0..12 {
        if !(x > lo && x < hi) {
            x = 0.5 * (lo + hi);
        }
        let slope = erfinv(x);
        let value = 1.0 + x + INV_SQRT_PI * tan * (-slope * slope).exp() - target;
        // Below f32's resolution of u: further steps would not move the sample.
        if value.abs() < 1e-8 {
            break;
        }
        if value > 0.0 {
            hi = x;
        } else {
            lo = x;
        }
        let derivative = 1.0 - slope * tan;
        x = if derivative > 0.0 {
            x - value / derivative
        } else {
            0.5 * (lo + hi)
        };
    }
    (erfinv(x), erfinv(2.0 * uy - 1.0))
}

/// erf(x) (Abramowitz and Stegun 7.1.26, absolute error < 1.5e-7: far below what a histogram of
/// samples can resolve).
fn erf(x: f64) -> f64 {
    if x.is_infinite() {
        return x.signum();
    }
    let t = 1.0 / (1.0 + 0.327_591_1 * x.abs());
    let p = t
        * (0.254_829_592
            + t * (-0.284_496_736
                + t * (1.421_413_741 + t * (-1.453_152_027 + t * 1.061_405_429))));
    let y = 1.0 - p * (-x * x).exp();
    y.copysign(x)
}

/// erf⁻¹(x) (Giles 2010, the single-precision branch, relative error ~1e-7), evaluated in f64;
/// clamped to ±6 at ±1. The slope CDF below is written in x = erf(slope) and read back through this
/// function alone, so its error only moves a sample by ~1e-7: far below a histogram's resolution.
fn erfinv(x: f64) -> f64 {
    if x <= -1.0 {
        return -6.0;
    }
    if x >= 1.0 {
        return 6.0;
    }
    let mut w = -((1.0 - x) * (1.0 + x)).ln();
    let p = if w < 5.0 {
        w -= 2.5;
        let mut p = 2.810_226_36e-08;
        p = 3.432_739_39e-07 + p * w;
        p = -3.523_387_7e-06 + p * w;
        p = -4.391_506_54e-06 + p * w;
        p = 0.000_218_580_87 + p * w;
        p = -0.001_253_725_03 + p * w;
        p = -0.004_177_681_64 + p * w;
        p = 0.246_640_727 + p * w;
        1.501_409_41 + p * w
    } else {
        w = w.sqrt() - 3.0;
        let mut p = -0.000_200_214_257;
        p = 0.000_100_950_558 + p * w;
        p = 0.001_349_343_22 + p * w;
        p = -0.003_673_428_44 + p * w;
        p = 0.005_739_507_73 + p * w;
        p = -0.007_622_461_3 + p * w;
        p = 0.009_438_870_47 + p * w;
        p = 1.001_674_06 + p * w;
        2.832_976_82 + p * w
    };
    (p * x).clamp(-6.0, 6.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::PI as PI64;

    #[test]
    fn erfinv_inverts_erf() {
        for i in -99..=99 {
            let x = f64::from(i) / 100.0;
            assert!((erf(erfinv(x)) - x).abs() < 5e-7, "{x}");
        }
    }

    #[test]
    fn distributions_are_normalised() {
        // ∫ D(m) cos θm dωm = 1 by a midpoint rule in (cos θ, φ).
        for kind in [MicrofacetType::Beckmann, MicrofacetType::Ggx] {
            for (au, av) in [(0.3, 0.3), (0.2, 0.6)] {
                let d = MicrofacetDistribution::new(kind, au, av, true);
                let (nt, np) = (2000, 64);
                let mut sum = 0.0f64;
                for i in 0..nt {
                    let c = (i as f64 + 0.5) / nt as f64;
                    let s = (1.0 - c * c).sqrt();
                    for j in 0..np {
                        let phi = (j as f64 + 0.5) / np as f64 * 2.0 * PI64;
                        let m = Vec3::new((s * phi.cos()) as f32, (s * phi.sin()) as f32, c as f32);
                        sum += f64::from(d.d(m)) * c;
                    }
                }
                let integral = sum * 2.0 * PI64 / (nt * np) as f64;
                assert!(
                    (integral - 1.0).abs() < 2e-3,
                    "{kind:?} {au} {av}: {integral}"
                );
            }
        }
    }
}
