//! Fresnel reflectance of a conductor (metal) with a complex index η + iκ. Beyond the paper: the same
//! equations (27a, 27b, 29a) with η2 complex, needed for mirrors and metals.

use crate::Real;

/// A minimal complex number: just what (27) with a complex index needs.
#[derive(Clone, Copy, Debug)]
struct Complex<T> {
    re: T,
    im: T,
}

impl<T: Real> Complex<T> {
    fn new(re: T, im: T) -> Self {
        Complex { re, im }
    }
    fn add(self, o: Self) -> Self {
        Complex::new(self.re + o.re, self.im + o.im)
    }
    fn sub(self, o: Self) -> Self {
        Complex::new(self.re - o.re, self.im - o.im)
    }
    fn mul(self, o: Self) -> Self {
        Complex::new(
            self.re * o.re - self.im * o.im,
            self.re * o.im + self.im * o.re,
        )
    }
    fn scale(self, s: T) -> Self {
        Complex::new(self.re * s, self.im * s)
    }
    fn norm_sqr(self) -> T {
        self.re * self.re + self.im * self.im
    }
    /// Principal square root (Re ≥ 0), computed without cancellation.
    fn sqrt(self) -> Self {
        let r = self.norm_sqr().sqrt();
        if r == T::ZERO {
            return Complex::new(T::ZERO, T::ZERO);
        }
        if self.re >= T::ZERO {
            let re = (T::HALF * (r + self.re)).sqrt();
            Complex::new(re, self.im / (T::TWO * re))
        } else {
            let im_abs = (T::HALF * (r - self.re)).sqrt();
            let im = if self.im < T::ZERO { -im_abs } else { im_abs };
            Complex::new(self.im / (T::TWO * im), im)
        }
    }
}

/// |a − b|² / |a + b|², 0 when both vanish.
fn ratio_sqr<T: Real>(a: Complex<T>, b: Complex<T>) -> T {
    let den = a.add(b).norm_sqr();
    if den == T::ZERO {
        T::ZERO
    } else {
        // ≤ 1 in exact arithmetic for a passive medium (κ ≥ 0); rounding can give 1 + 1 ulp.
        (a.sub(b).norm_sqr() / den).min(T::ONE)
    }
}

/// s- and p-polarised reflectance (R⊥, R∥) of a conductor of complex index `eta + i·k`, seen from a
/// dielectric of real index `eta_outside`, at cos θi (clamped into [0, 1]).
///
/// With z = (η + iκ)/η_outside and w = √(z² − sin² θi) (w = z cos θt), (27a) becomes |(cos θi − w)/(cos θi + w)|²
/// and (27b) |(z² cos θi − w)/(z² cos θi + w)|². For κ = 0 this is exactly the dielectric case, total
/// internal reflection included (w is then imaginary and both ratios have modulus 1).
#[inline]
pub fn conductor_r_s_r_p<T: Real>(cos_theta_i: T, eta_outside: T, eta: T, k: T) -> (T, T) {
    let c = cos_theta_i.clamp_to(T::ZERO, T::ONE);
    let sin2 = T::ONE - c * c;
    let z = Complex::new(eta / eta_outside, k / eta_outside);
    let z2 = z.mul(z);
    let w = Complex::new(z2.re - sin2, z2.im).sqrt();
    let cc = Complex::new(c, T::ZERO);
    let r_s = ratio_sqr(cc, w);
    let r_p = ratio_sqr(z2.scale(c), w);
    (r_s, r_p)
}

/// Unpolarised reflectance (R⊥ + R∥)/2 of a conductor of complex index `eta + i·k` seen from a dielectric
/// of index `eta_outside` (29a with a complex η2), at cos θi.
///
/// At normal incidence this is ((η − η_o)² + κ²)/((η + η_o)² + κ²); it rises to 1 at grazing incidence.
#[inline]
pub fn conductor_reflectance<T: Real>(cos_theta_i: T, eta_outside: T, eta: T, k: T) -> T {
    let (r_s, r_p) = conductor_r_s_r_p(cos_theta_i, eta_outside, eta, k);
    T::HALF * (r_s + r_p)
}
