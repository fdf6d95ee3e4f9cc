//! A smooth dielectric boundary (glass, water): the paper's reflection (13), refraction (22), TIR (24)
//! and Fresnel weights (29a, 30, 32), all from one [`Interface`] per hit (Mitsuba's `dielectric`).

use super::{Branch, BsdfSample, shading_normal};
use crate::Color;
use crate::geometry::SurfaceHit;
use glam::Vec3;
use snell_optics::{FresnelModel, Interface, orient};

/// A smooth boundary between an outside medium (`ext_ior`) and an inside one (`int_ior`).
#[derive(Clone, Debug)]
pub struct Dielectric {
    /// Index of the inside (the side opposite the geometric normal).
    pub int_ior: f32,
    /// Index of the outside (the side the geometric normal points to).
    pub ext_ior: f32,
    /// Which reflectance decides between reflection and refraction.
    pub fresnel: FresnelModel,
    /// Tint of reflected light (Mitsuba's `specular_reflectance`, default 1; not physical unless 1).
    pub specular_reflectance: Color,
    /// Tint of transmitted light (Mitsuba's `specular_transmittance`, default 1).
    pub specular_transmittance: Color,
}

/// The oriented interface at a hit: shading normal on the ray's side and the interface value.
struct Oriented {
    n: Vec3,
    it: Interface<f32>,
}

impl Dielectric {
    /// A clear dielectric with exact Fresnel.
    pub fn new(int_ior: f32, ext_ior: f32) -> Self {
        Dielectric {
            int_ior,
            ext_ior,
            fresnel: FresnelModel::Exact,
            specular_reflectance: Color::ONE,
            specular_transmittance: Color::ONE,
        }
    }

    /// The same with another Fresnel model.
    pub fn with_fresnel(mut self, model: FresnelModel) -> Self {
        self.fresnel = model;
        self
    }

    /// The paper's "very important concept": the side the ray arrives on (decided by the geometric
    /// normal) fixes which index is η1, and the shading normal is flipped to that side.
    fn orient(&self, d: Vec3, hit: &SurfaceHit) -> Oriented {
        let o = orient(hit.ng, d, self.ext_ior, self.int_ior);
        let ns = shading_normal(hit);
        let n = if o.entering { ns } else { -ns };
        Oriented {
            n,
            it: Interface::from_directions(d, n, o.eta1, o.eta2),
        }
    }

    /// The reflectance used to weigh or choose: the chosen model, 1 on TIR, clamped into [0, 1].
    fn reflectance(&self, it: &Interface<f32>) -> f32 {
        if it.tir {
            1.0 // no refracted ray exists (24): every model must reflect everything
        } else {
            it.fresnel(self.fresnel).clamp(0.0, 1.0)
        }
    }

    /// Whether `wi` leaves on the side expected for reflection (`same_side`) or refraction: with
    /// interpolated shading normals a direction can end up on the wrong side of the real surface.
    fn valid_side(d: Vec3, wi: Vec3, hit: &SurfaceHit, reflected: bool) -> bool {
        let before = d.dot(hit.ng);
        let after = wi.dot(hit.ng);
        if reflected {
            before * after < 0.0
        } else {
            before * after > 0.0
        }
    }

    pub(crate) fn sample(&self, d: Vec3, hit: &SurfaceHit, u1: f32) -> Option<BsdfSample> {
        let Oriented { n, it } = self.orient(d, hit);
        let r = self.reflectance(&it);
        let refracted = if u1 < r { None } else { it.refract(d, n) };
        let s = match refracted {
            None => BsdfSample {
                wi: it.reflect(d, n),
                weight: self.specular_reflectance,
                pdf: r,
                delta: true,
                eta: 1.0,
            },
            Some(t) => BsdfSample {
                wi: t,
                // Radiance is not invariant across the boundary: it scales by (η1/η2)².
                weight: self.specular_transmittance * (it.eta * it.eta),
                pdf: 1.0 - r,
                delta: true,
                eta: 1.0 / it.eta,
            },
        };
        Self::valid_side(d, s.wi, hit, refracted.is_none()).then_some(s)
    }

    pub(crate) fn branches(&self, d: Vec3, hit: &SurfaceHit) -> Vec<Branch> {
        let Oriented { n, it } = self.orient(d, hit);
        let r = self.reflectance(&it);
        let mut out = Vec::with_capacity(2);
        let wr = it.reflect(d, n);
        if r > 0.0 && Self::valid_side(d, wr, hit, true) {
            out.push(Branch {
                wi: wr,
                weight: self.specular_reflectance * r,
            });
        }
        if let Some(t) = it.refract(d, n)
            && r < 1.0
            && Self::valid_side(d, t, hit, false)
        {
            out.push(Branch {
                wi: t,
                weight: self.specular_transmittance * ((1.0 - r) * it.eta * it.eta),
            });
        }
        out
    }
}
