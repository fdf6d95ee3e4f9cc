//! A thin dielectric pane (a window): both faces' reflections and the light bouncing between them are
//! summed in closed form, and transmission passes straight through (Mitsuba's `thindielectric`).

use super::{Branch, BsdfSample};
use crate::Color;
use crate::geometry::SurfaceHit;
use glam::Vec3;
use snell_optics::{FresnelModel, Interface};

/// A thin pane of a dielectric of index `int_ior` in a medium of index `ext_ior`.
#[derive(Clone, Debug)]
pub struct ThinDielectric {
    /// Index of the pane.
    pub int_ior: f32,
    /// Index of the medium around it.
    pub ext_ior: f32,
    /// The Fresnel model of each face.
    pub fresnel: FresnelModel,
}

impl ThinDielectric {
    /// A pane with exact Fresnel.
    pub fn new(int_ior: f32, ext_ior: f32) -> Self {
        ThinDielectric {
            int_ior,
            ext_ior,
            fresnel: FresnelModel::Exact,
        }
    }

    /// Total reflectance of the pane at cos θi: with r of one face, R = r + (1−r)² r / (1 − r²),
    /// the geometric series of interreflections, which simplifies to 2r / (1 + r).
    pub fn reflectance(&self, cos_theta_i: f32) -> f32 {
        let it = Interface::new(cos_theta_i, self.ext_ior, self.int_ior);
        let r = if it.tir {
            1.0
        } else {
            it.fresnel(self.fresnel).clamp(0.0, 1.0)
        };
        if r >= 1.0 { 1.0 } else { 2.0 * r / (1.0 + r) }
    }

    /// (reflected direction, R) for a ray along `d`; either side of the pane.
    fn split(&self, d: Vec3, hit: &SurfaceHit) -> (Vec3, f32) {
        let n = if d.dot(hit.ng) < 0.0 { hit.ng } else { -hit.ng };
        let cos = -d.dot(n);
        (snell_optics::reflect(d, n), self.reflectance(cos))
    }

    pub(crate) fn sample(&self, d: Vec3, hit: &SurfaceHit, u1: f32) -> Option<BsdfSample> {
        let (wr, r) = self.split(d, hit);
        Some(if u1 < r {
            BsdfSample {
                wi: wr,
                weight: Color::ONE,
                pdf: r,
                delta: true,
                eta: 1.0,
            }
        } else {
            BsdfSample {
                wi: d, // straight through: the pane's two refractions cancel
                weight: Color::ONE,
                pdf: 1.0 - r,
                delta: true,
                eta: 1.0,
            }
        })
    }

    pub(crate) fn branches(&self, d: Vec3, hit: &SurfaceHit) -> Vec<Branch> {
        let (wr, r) = self.split(d, hit);
        let mut out = Vec::with_capacity(2);
        if r > 0.0 {
            out.push(Branch {
                wi: wr,
                weight: Color::splat(r),
            });
        }
        if r < 1.0 {
            out.push(Branch {
                wi: d,
                weight: Color::splat(1.0 - r),
            });
        }
        out
    }
}
