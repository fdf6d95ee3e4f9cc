//! The watertight ray-triangle test (Woop, Benthin and Wald, JCGT 2013; pbrt-v4 §6.5.3).

use glam::{Mat3A, Vec3, Vec3A};

use crate::core::{Ray, gamma};

/// Per-ray precomputation for the watertight ray-triangle test of Woop, Benthin and Wald (JCGT 2013),
/// in the form of pbrt-v4 §6.5.3: permute so z is the largest direction component, shear so the ray
/// is +z, and evaluate 2-D edge functions at the origin.
///
/// The permutation and shear are folded into one matrix applied to `p − o`: each row has at most two
/// non-zero entries (1 and S), the other products are exact zeros, so every transformed coordinate
/// is rounded exactly as in pbrt (`q[kx] + Sx q[kz]`, `Sz q[kz]`) and pbrt's error bounds apply.
#[derive(Clone, Copy, Debug)]
pub struct TriangleRay {
    o: Vec3A,
    m: Mat3A,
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
        let (sx, sy, sz) = (-ray.d[kx] / dz, -ray.d[ky] / dz, 1.0 / dz);
        // Row r of the matrix maps q to the r-th sheared coordinate.
        let mut rows = [Vec3A::ZERO; 3];
        rows[0][kx] = 1.0;
        rows[0][kz] = sx;
        rows[1][ky] = 1.0;
        rows[1][kz] = sy;
        rows[2][kz] = sz;
        TriangleRay {
            o: Vec3A::from(ray.o),
            m: Mat3A::from_cols(rows[0], rows[1], rows[2]).transpose(),
        }
    }
}

#[inline(always)]
fn edge64(ax: f32, ay: f32, bx: f32, by: f32) -> f32 {
    (ax as f64 * by as f64 - ay as f64 * bx as f64) as f32
}

/// Watertight ray-triangle intersection: `Some((t, [b0, b1, b2]))` for `0 < t < t_max`, with pbrt-v4's
/// conservative bound on the error of `t` used to reject hits that could lie at `t ≤ 0`. Rays through
/// a shared edge or vertex hit at least one of the triangles (the edge functions of a shared edge are
/// exact negatives of each other).
#[inline(always)]
pub fn intersect_triangle(r: &TriangleRay, p: &[Vec3; 3], t_max: f32) -> Option<(f32, [f32; 3])> {
    let tr = |v: Vec3| r.m * (Vec3A::from(v) - r.o);
    let (p0, p1, p2) = (tr(p[0]), tr(p[1]), tr(p[2]));
    let mut e0 = p1.x * p2.y - p1.y * p2.x;
    let mut e1 = p2.x * p0.y - p2.y * p0.x;
    let mut e2 = p0.x * p1.y - p0.y * p1.x;
    if e0 == 0.0 || e1 == 0.0 || e2 == 0.0 {
        e0 = edge64(p1.x, p1.y, p2.x, p2.y);
        e1 = edge64(p2.x, p2.y, p0.x, p0.y);
        e2 = edge64(p0.x, p0.y, p1.x, p1.y);
    }
    if (e0 < 0.0 || e1 < 0.0 || e2 < 0.0) && (e0 > 0.0 || e1 > 0.0 || e2 > 0.0) {
        return None;
    }
    let det = e0 + e1 + e2;
    if det == 0.0 {
        return None;
    }
    let (z0, z1, z2) = (p0.z, p1.z, p2.z);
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
    let max_zt = z0.abs().max(z1.abs()).max(z2.abs());
    let delta_z = gamma(3) * max_zt;
    let max_xt = p0.x.abs().max(p1.x.abs()).max(p2.x.abs());
    let max_yt = p0.y.abs().max(p1.y.abs()).max(p2.y.abs());
    let delta_x = gamma(5) * (max_xt + max_zt);
    let delta_y = gamma(5) * (max_yt + max_zt);
    let delta_e = 2.0 * (gamma(2) * max_xt * max_yt + delta_y * max_xt + delta_x * max_yt);
    let max_e = e0.abs().max(e1.abs()).max(e2.abs());
    let delta_t =
        3.0 * (gamma(3) * max_e * max_zt + delta_e * max_zt + delta_z * max_e) * inv_det.abs();
    if t <= delta_t || t >= t_max {
        return None;
    }
    Some((t, [e0 * inv_det, e1 * inv_det, e2 * inv_det]))
}
