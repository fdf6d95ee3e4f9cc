//! Lambertian reflection: f = ρ/π (Mitsuba's `diffuse`).

use super::{BsdfSample, shading_normal};
use crate::Color;
use crate::geometry::{Frame, SurfaceHit};
use crate::sampling::{cosine_hemisphere, cosine_hemisphere_pdf};
use crate::texture::Texture;
use glam::{Vec2, Vec3};
use std::f32::consts::FRAC_1_PI;

/// A Lambertian surface with a reflectance texture.
#[derive(Clone, Debug)]
pub struct Diffuse {
    /// Albedo ρ in [0, 1] per channel.
    pub reflectance: Texture,
}

impl Diffuse {
    /// A diffuse surface of constant reflectance.
    pub fn new(reflectance: Color) -> Self {
        Diffuse {
            reflectance: Texture::Constant(reflectance),
        }
    }

    /// The reflectance at the hit when the ray arrives on the front side, else `None` (one-sided).
    pub(crate) fn reflectance_if_front(&self, d: Vec3, hit: &SurfaceHit) -> Option<Color> {
        (d.dot(hit.ng) < 0.0).then(|| self.reflectance.eval(hit.uv))
    }

    pub(crate) fn sample(&self, d: Vec3, hit: &SurfaceHit, u: Vec2) -> Option<BsdfSample> {
        let rho = self.reflectance_if_front(d, hit)?;
        let n = shading_normal(hit);
        let local = cosine_hemisphere(u);
        let wi = Frame::from_normal(n).to_world(local);
        let pdf = cosine_hemisphere_pdf(local.z);
        // The sampled direction must leave on the front of the *geometric* surface too, else light leaks.
        if pdf <= 0.0 || wi.dot(hit.ng) <= 0.0 {
            return None;
        }
        Some(BsdfSample {
            wi,
            weight: rho, // (ρ/π) cos θ / (cos θ/π)
            pdf,
            delta: false,
            eta: 1.0,
        })
    }

    pub(crate) fn eval(&self, d: Vec3, wi: Vec3, hit: &SurfaceHit) -> Color {
        let Some(rho) = self.reflectance_if_front(d, hit) else {
            return Color::ZERO;
        };
        let cos = wi.dot(shading_normal(hit));
        if cos <= 0.0 || wi.dot(hit.ng) <= 0.0 {
            return Color::ZERO;
        }
        rho * (FRAC_1_PI * cos)
    }

    pub(crate) fn pdf(&self, d: Vec3, wi: Vec3, hit: &SurfaceHit) -> f32 {
        if d.dot(hit.ng) >= 0.0 || wi.dot(hit.ng) <= 0.0 {
            return 0.0;
        }
        cosine_hemisphere_pdf(wi.dot(shading_normal(hit)).max(0.0))
    }
}
