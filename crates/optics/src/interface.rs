//! The per-hit interface value: everything about one ray meeting one boundary that refraction and every
//! Fresnel function need, computed once.

use crate::{FresnelModel, Real, Vector};

/// One ray meeting one interface between two dielectrics: η1 (the side the ray comes from), η2 (the side
/// it goes to) and the angles, computed once per hit.
///
/// Refraction ([`Interface::refract`]) and every Fresnel function ([`Interface::r_s`],
/// [`Interface::reflectance`], [`Interface::schlick2`], ...) read these fields, so a renderer never
/// computes cos θi or cos θt twice.
///
/// Edge cases are defined, not left to rounding:
/// - cos θi is clamped into [0, 1] (a dot product of unit vectors can come out a hair above 1);
/// - η1 = η2 gives cos θt = cos θi exactly, so `t = i` and R = 0 at every angle, grazing included;
/// - sin² θt ≥ 1 is total internal reflection, including sin² θt = 1 exactly (the tangent ray): cos θt is
///   then 0 and every reflectance is 1.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Interface<T> {
    /// Index of refraction of the medium the ray comes from.
    pub eta1: T,
    /// Index of refraction of the medium the ray goes into.
    pub eta2: T,
    /// The relative index η1/η2.
    pub eta: T,
    /// cos θi, in [0, 1].
    pub cos_theta_i: T,
    /// sin² θt = (η1/η2)² (1 − cos² θi) (23); ≥ 1 on total internal reflection.
    pub sin2_theta_t: T,
    /// cos θt = √(1 − sin² θt) (28); 0 on total internal reflection.
    pub cos_theta_t: T,
    /// Total internal reflection: no transmitted ray (24).
    pub tir: bool,
}

impl<T: Real> Interface<T> {
    /// The interface for a ray at cos θi going from index `eta1` into `eta2`.
    ///
    /// Indices must be positive and finite (callers validate user input; see [`crate::media`]).
    #[inline]
    pub fn new(cos_theta_i: T, eta1: T, eta2: T) -> Self {
        let c = cos_theta_i.clamp_to(T::ZERO, T::ONE);
        let eta = eta1 / eta2;
        let sin2_theta_t = eta * eta * (T::ONE - c * c); // (23)
        let (cos_theta_t, tir) = if eta1 == eta2 {
            // No interface at all: 1 − sin² θt would round away from cos² θi, so pin it.
            (c, false)
        } else if sin2_theta_t >= T::ONE {
            (T::ZERO, true) // (24) fails: total internal reflection
        } else {
            ((T::ONE - sin2_theta_t).sqrt(), false) // (28)
        };
        Interface {
            eta1,
            eta2,
            eta,
            cos_theta_i: c,
            sin2_theta_t,
            cos_theta_t,
            tir,
        }
    }

    /// The interface for the incident direction `i` and the normal `n` on its side: cos θi = −i·n (8).
    #[inline]
    pub fn from_directions<V: Vector<Scalar = T>>(i: V, n: V, eta1: T, eta2: T) -> Self {
        Self::new(-i.dot(n), eta1, eta2)
    }

    /// The reflected direction `r = i + 2 cos θi n` (13), using the stored cos θi.
    #[inline]
    pub fn reflect<V: Vector<Scalar = T>>(&self, i: V, n: V) -> V {
        i + n * (T::TWO * self.cos_theta_i)
    }

    /// The refracted direction `t = (η1/η2) i + ((η1/η2) cos θi − cos θt) n` (22), or `None` on total
    /// internal reflection.
    ///
    /// For unit `i` and `n` the result is a unit vector without normalising; for η1 = η2 it is `i` exactly.
    #[inline]
    pub fn refract<V: Vector<Scalar = T>>(&self, i: V, n: V) -> Option<V> {
        if self.tir {
            None
        } else if self.eta1 == self.eta2 {
            Some(i) // bitwise: (22) would turn a −0.0 component of `i` into +0.0
        } else {
            Some(i * self.eta + n * (self.eta * self.cos_theta_i - self.cos_theta_t))
        }
    }

    /// Sine of the refraction angle, `(η1/η2) sin θi` (15); ≥ 1 on TIR.
    #[inline]
    pub fn sin_theta_t(&self) -> T {
        self.sin2_theta_t.sqrt()
    }

    /// Reflectance at normal incidence, R0 = ((η1 − η2)/(η1 + η2))² (31).
    #[inline]
    pub fn r0(&self) -> T {
        r0(self.eta1, self.eta2)
    }

    /// s-polarised (perpendicular, TE) reflectance R⊥ (27a); 1 on TIR.
    #[inline]
    pub fn r_s(&self) -> T {
        if self.tir {
            return T::ONE;
        }
        if self.eta == T::ONE {
            return T::ZERO; // matched indices: no reflection, even at grazing where (27a) is 0/0
        }
        // (27a) divided through by η2, so only η1/η2 appears.
        let a = self.eta * self.cos_theta_i;
        let b = self.cos_theta_t;
        let q = (a - b) / (a + b);
        q * q
    }

    /// p-polarised (parallel, TM) reflectance R∥ (27b); 1 on TIR, 0 at Brewster's angle.
    #[inline]
    pub fn r_p(&self) -> T {
        if self.tir {
            return T::ONE;
        }
        if self.eta == T::ONE {
            return T::ZERO;
        }
        // (27b) divided through by η2.
        let a = self.cos_theta_i;
        let b = self.eta * self.cos_theta_t;
        let q = (a - b) / (a + b);
        q * q
    }

    /// Unpolarised reflectance R = (R⊥ + R∥)/2, or 1 on TIR (29a).
    #[inline]
    pub fn reflectance(&self) -> T {
        if self.tir {
            T::ONE
        } else {
            T::HALF * (self.r_s() + self.r_p())
        }
    }

    /// Unpolarised transmittance T = 1 − R (29b).
    #[inline]
    pub fn transmittance(&self) -> T {
        T::ONE - self.reflectance()
    }

    /// Schlick's approximation R0 + (1 − R0)(1 − cos θi)⁵ (30), the fifth power by multiplication.
    ///
    /// Symmetric in η1 and η2, so it never reaches 1 at the critical angle: see [`Interface::schlick2`].
    #[inline]
    pub fn schlick(&self) -> T {
        schlick_from_cos(self.r0(), self.cos_theta_i)
    }

    /// [`Interface::schlick`] with the fifth power by `powf`, as the paper's timing compares.
    #[inline]
    pub fn schlick_powf(&self) -> T {
        let r0 = self.r0();
        r0 + (T::ONE - r0) * (T::ONE - self.cos_theta_i).powf(T::from_f64(5.0))
    }

    /// The paper's extended Schlick approximation (32), fifth power by multiplication: Schlick in cos θi
    /// when η1 ≤ η2, in cos θt when η1 > η2, and 1 on TIR.
    #[inline]
    pub fn schlick2(&self) -> T {
        self.schlick2_with_r0(self.r0())
    }

    /// [`Interface::schlick2`] with R0 (31) given, as a renderer hoists it (it depends only on the
    /// material's two indices). Branch-free: both choices are selects on computed values (cos θt is 0
    /// on TIR, and TIR gives exactly 1), so a mixed stream of η1 ≤ η2, η1 > η2 and TIR costs no
    /// mispredicted branch. Same bits as the branching form.
    #[inline]
    pub fn schlick2_with_r0(&self, r0: T) -> T {
        let c = if self.eta1 <= self.eta2 {
            self.cos_theta_i
        } else {
            self.cos_theta_t
        };
        let r = schlick_from_cos(r0, c);
        if self.tir { T::ONE } else { r }
    }

    /// [`Interface::schlick2`] with the fifth power by `powf`.
    #[inline]
    pub fn schlick2_powf(&self) -> T {
        let c = if self.eta1 <= self.eta2 {
            self.cos_theta_i
        } else if self.tir {
            return T::ONE;
        } else {
            self.cos_theta_t
        };
        let r0 = self.r0();
        r0 + (T::ONE - r0) * (T::ONE - c).powf(T::from_f64(5.0))
    }

    /// Reflectance by the chosen model: exact (29a), Schlick (30) or Schlick2 (32).
    #[inline]
    pub fn fresnel(&self, model: FresnelModel) -> T {
        match model {
            FresnelModel::Exact => self.reflectance(),
            FresnelModel::Schlick => self.schlick(),
            FresnelModel::Schlick2 => self.schlick2(),
        }
    }
}

/// Reflectance at normal incidence R0 = ((η1 − η2)/(η1 + η2))² (31), symmetric in η1 and η2.
#[inline]
pub fn r0<T: Real>(eta1: T, eta2: T) -> T {
    let q = (eta1 - eta2) / (eta1 + eta2);
    q * q
}

/// (1 − c)⁵ by three multiplications.
#[inline]
pub fn pow5_one_minus<T: Real>(c: T) -> T {
    let x = T::ONE - c;
    let x2 = x * x;
    x2 * x2 * x
}

/// R0 + (1 − R0)(1 − c)⁵, the shape shared by (30) and (32).
#[inline]
fn schlick_from_cos<T: Real>(r0: T, c: T) -> T {
    r0 + (T::ONE - r0) * pow5_one_minus(c)
}
