//! Smooth conductors: a perfect mirror, or a metal with a complex index η + iκ per RGB channel whose
//! reflectance is the exact conductor Fresnel equation (Mitsuba's `conductor`).

use super::{Branch, BsdfSample, shading_normal};
use crate::Color;
use crate::geometry::SurfaceHit;
use glam::Vec3;
use snell_optics::{Interface, conductor_reflectance};

/// A smooth conductor.
#[derive(Clone, Debug)]
pub struct Conductor {
    /// The complex index (η, κ) per channel; `None` is a perfect mirror (R = 1, Mitsuba's `none`).
    pub index: Option<(Color, Color)>,
    /// A tint multiplied into the reflectance (Mitsuba's `specular_reflectance`, default 1).
    pub specular_reflectance: Color,
}

impl Conductor {
    /// A perfect mirror.
    pub fn mirror() -> Self {
        Conductor {
            index: None,
            specular_reflectance: Color::ONE,
        }
    }

    /// A metal of complex index `eta + i k` per channel, seen from vacuum.
    pub fn metal(eta: Color, k: Color) -> Self {
        Conductor {
            index: Some((eta, k)),
            specular_reflectance: Color::ONE,
        }
    }

    /// Reflectance per channel at cos θi.
    pub fn reflectance(&self, cos_theta_i: f32) -> Color {
        let r = match self.index {
            None => Color::ONE,
            Some((eta, k)) => Color::new(
                conductor_reflectance(cos_theta_i, 1.0, eta.x, k.x),
                conductor_reflectance(cos_theta_i, 1.0, eta.y, k.y),
                conductor_reflectance(cos_theta_i, 1.0, eta.z, k.z),
            ),
        };
        r * self.specular_reflectance
    }

    /// The mirror direction and its weight, or `None` seen from the back.
    fn reflect(&self, d: Vec3, hit: &SurfaceHit) -> Option<(Vec3, Color)> {
        if d.dot(hit.ng) >= 0.0 {
            return None; // one-sided, as in Mitsuba
        }
        let n = shading_normal(hit);
        // The indices do not matter for the direction (13) and cos θi; the conductor supplies R.
        let it = Interface::from_directions(d, n, 1.0, 1.0);
        let wi = it.reflect(d, n);
        (wi.dot(hit.ng) > 0.0).then(|| (wi, self.reflectance(it.cos_theta_i)))
    }

    pub(crate) fn sample(&self, d: Vec3, hit: &SurfaceHit) -> Option<BsdfSample> {
        let (wi, weight) = self.reflect(d, hit)?;
        Some(BsdfSample {
            wi,
            weight,
            pdf: 1.0,
            delta: true,
            eta: 1.0,
        })
    }

    pub(crate) fn branches(&self, d: Vec3, hit: &SurfaceHit) -> Vec<Branch> {
        self.reflect(d, hit)
            .map(|(wi, weight)| Branch { wi, weight })
            .into_iter()
            .collect()
    }
}
