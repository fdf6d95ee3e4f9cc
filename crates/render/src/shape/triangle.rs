//! The watertight ray-triangle test (Woop, Benthin and Wald, JCGT 2013; pbrt-v4 §6.5.3).
//!
//! The arithmetic here is the reference for the SIMD packet test of the wide BVH
//! (`accel::wide::intersect4`): both evaluate the same operations in the same order, without fused
//! multiply-adds, so a triangle tested in a packet gives bit for bit the `t` and barycentrics of this
//! scalar test.

use glam::Vec3;

use crate::core::{Ray, gamma};

/// Per-ray precomputation for the watertight ray-triangle test of Woop, Benthin and Wald (JCGT 2013),
/// in the form of pbrt-v4 §6.5.3: permute so z is the largest direction component, shear so the ray
/// is +z, and evaluate 2-D edge functions at the origin.
///
/// A vertex `p` maps to `(q[kx] + Sx q[kz], q[ky] + Sy q[kz], Sz q[kz])` with `q = p − o`, rounded exactly
/// as in pbrt, so pbrt's error bounds apply.
#[derive(Clone, Copy, Debug)]
pub struct TriangleRay {
    /// Ray origin.
    pub(crate) o: Vec3,
    /// Permutation `[kx, ky, kz]`: `kz` is the axis of the largest direction component.
    pub(crate) k: [usize; 3],
    /// Shear `[Sx, Sy, Sz]`.
    pub(crate) s: [f32; 3],
}

impl TriangleRay {
    /// Precompute for `ray`.
    #[inline]
    pub fn new(ray: &Ray) -> Self {
        let a = ray.d.abs();
        let kz = if a.x > a.y && a.x > a.z {
            0
        } else if a.y > a.z {
            1
        } else {
            2
        };
        let kx = if kz == 2 { 0 } else { kz + 1 };
        let ky = if kx == 2 { 0 } else { kx + 1 };
        let dz = ray.d[kz];
        TriangleRay {
            o: ray.o,
            k: [kx, ky, kz],
            s: [-ray.d[kx] / dz, -ray.d[ky] / dz, 1.0 / dz],
        }
    }

    /// A vertex in the ray's sheared frame.
    #[inline(always)]
    fn transform(&self, p: Vec3) -> [f32; 3] {
        let q = p - self.o;
        let [kx, ky, kz] = self.k;
        let c = q[kz];
        [q[kx] + self.s[0] * c, q[ky] + self.s[1] * c, self.s[2] * c]
    }
}

/// The 2-D edge function `a × b` in double precision, for when the single-precision one is zero.
#[inline(always)]
pub(crate) fn edge64(ax: f32, ay: f32, bx: f32, by: f32) -> f32 {
    (ax as f64 * by as f64 - ay as f64 * bx as f64) as f32
}

/// `max` as SSE's `maxps` computes it (`b` unless `a > b`), so scalar and SIMD lanes agree.
#[inline(always)]
pub(crate) fn max_ps(a: f32, b: f32) -> f32 {
    if a > b { a } else { b }
}

/// Watertight ray-triangle intersection: `Some((t, [b0, b1, b2]))` for `0 < t < t_max`, with pbrt-v4's
/// conservative bound on the error of `t` used to reject hits that could lie at `t ≤ 0`. Rays through
/// a shared edge or vertex hit at least one of the triangles (the edge functions of a shared edge are
/// exact negatives of each other).
#[inline(always)]
pub fn intersect_triangle(r: &TriangleRay, p: &[Vec3; 3], t_max: f32) -> Option<(f32, [f32; 3])> {
    let [p0x, p0y, z0] = r.transform(p[0]);
    let [p1x, p1y, z1] = r.transform(p[1]);
    let [p2x, p2y, z2] = r.transform(p[2]);
    let mut e0 = p1x * p2y - p1y * p2x;
    let mut e1 = p2x * p0y - p2y * p0x;
    let mut e2 = p0x * p1y - p0y * p1x;
    if e0 == 0.0 || e1 == 0.0 || e2 == 0.0 {
        e0 = edge64(p1x, p1y, p2x, p2y);
        e1 = edge64(p2x, p2y, p0x, p0y);
        e2 = edge64(p0x, p0y, p1x, p1y);
    }
    if (e0 < 0.0 || e1 < 0.0 || e2 < 0.0) && (e0 > 0.0 || e1 > 0.0 || e2 > 0.0) {
        return None;
    }
    let det = e0 + e1 + e2;
    if det == 0.0 {
        return None;
    }
    let t_scaled = e0 * z0 + e1 * z1 + e2 * z2;
    if det < 0.0 && (t_scaled >= 0.0 || t_scaled < t_max * det) {
        return None;
    }
    if det > 0.0 && (t_scaled <= 0.0 || t_scaled > t_max * det) {
        return None;
    }
    let inv_det = 1.0 / det;
    let t = t_scaled * inv_det;
    // pbrt-v4: conservative bound on the error of t; reject hits not surely in front of the origin.
    let max_zt = max_ps(max_ps(z0.abs(), z1.abs()), z2.abs());
    let delta_z = gamma(3) * max_zt;
    let max_xt = max_ps(max_ps(p0x.abs(), p1x.abs()), p2x.abs());
    let max_yt = max_ps(max_ps(p0y.abs(), p1y.abs()), p2y.abs());
    let delta_x = gamma(5) * (max_xt + max_zt);
    let delta_y = gamma(5) * (max_yt + max_zt);
    let delta_e = 2.0 * (gamma(2) * max_xt * max_yt + delta_y * max_xt + delta_x * max_yt);
    let max_e = max_ps(max_ps(e0.abs(), e1.abs()), e2.abs());
    let delta_t =
        3.0 * (gamma(3) * max_e * max_zt + delta_e * max_zt + delta_z * max_e) * inv_det.abs();
    if t <= delta_t || t >= t_max {
        return None;
    }
    Some((t, [e0 * inv_det, e1 * inv_det, e2 * inv_det]))
}
