//! Sampling the cone of directions a sphere subtends (pbrt-v4, Mitsuba 3).

use glam::{Vec2, Vec3};

use crate::core::Frame;

/// The cone of directions in which a sphere (centre `c`, radius `r`) is seen from a point outside it:
/// sampling it uniformly (pbrt-v4, Mitsuba 3) wastes no sample on the sphere's far side and gives a
/// pdf that does not blow up for small, distant spheres.
#[derive(Clone, Copy, Debug)]
pub(super) struct SphereCone {
    /// 1 − cos θmax, computed as sin² θmax / (1 + cos θmax) so that small cones keep their precision.
    one_minus_cos_max: f64,
}

impl SphereCone {
    /// The cone seen from `p`, or `None` when `p` is inside or on the sphere (area sampling then).
    #[inline]
    pub(super) fn new(p: Vec3, c: Vec3, r: f32) -> Option<SphereCone> {
        let d2 = (c - p).as_dvec3().length_squared();
        let r2 = f64::from(r) * f64::from(r);
        // A small margin: points on the surface itself (its error bound) use area sampling.
        if !d2.is_finite() || d2 <= r2 * (1.0 + 1e-4) {
            return None;
        }
        let sin2_max = r2 / d2;
        let cos_max = (1.0 - sin2_max).max(0.0).sqrt();
        let one_minus_cos_max = sin2_max / (1.0 + cos_max);
        (one_minus_cos_max > 0.0).then_some(SphereCone { one_minus_cos_max })
    }

    /// Solid-angle pdf of every direction in the cone.
    #[inline]
    pub(super) fn pdf(&self) -> f32 {
        (1.0 / (2.0 * std::f64::consts::PI * self.one_minus_cos_max)) as f32
    }

    /// A direction uniform in the cone and the point where it meets the sphere.
    #[inline]
    pub(super) fn sample(&self, p: Vec3, c: Vec3, r: f32, u: Vec2) -> (Vec3, Vec3) {
        let to_c = (c - p).as_dvec3();
        let dist = to_c.length();
        let w = to_c / dist;
        // cos θ = 1 − u (1 − cos θmax); sin θ from the same product to keep precision.
        let x = f64::from(u.x) * self.one_minus_cos_max;
        let cos_t = 1.0 - x;
        let sin_t = (x * (2.0 - x)).max(0.0).sqrt();
        let phi = 2.0 * std::f64::consts::PI * f64::from(u.y);
        let frame = Frame::from_normal(w.as_vec3());
        let local = Vec3::new(
            (sin_t * phi.cos()) as f32,
            (sin_t * phi.sin()) as f32,
            cos_t as f32,
        );
        let wi = frame.to_world(local).normalize();
        // The nearer intersection of p + t wi with the sphere (clamped to the tangent point).
        let wi64 = wi.as_dvec3();
        let b = wi64.dot(to_c);
        let disc = (b * b - (dist * dist - f64::from(r) * f64::from(r))).max(0.0);
        let t = b - disc.sqrt();
        (wi, (p.as_dvec3() + t * wi64).as_vec3())
    }
}
