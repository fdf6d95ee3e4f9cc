//! Surface hits and robust ray spawning.
//!
//! Spawned rays never use a fixed epsilon. Every intersection routine returns, together with the hit
//! point `p`, a conservative per-component bound `p_error` on its floating-point error (pbrt-v4,
//! "Managing Rounding Error", section 6.8). [`offset_ray_origin`] moves the origin just outside that
//! error box along the geometric normal, to the side the new ray travels into, and rounds away from the
//! surface, so a reflected ray cannot re-hit the surface it leaves and a refracted ray cannot miss it.

use super::frame::Frame;
use super::ray::Ray;
use glam::{Vec2, Vec3};

/// Everything the renderer needs to know about a ray-surface intersection.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SurfaceHit {
    /// Ray parameter (distance for unit directions) of the hit.
    pub t: f32,
    /// Hit point in world space.
    pub p: Vec3,
    /// Conservative per-component bound on the floating-point error of `p`.
    pub p_error: Vec3,
    /// Unit geometric normal, towards the shape's outside (flipped with `flip_normals`).
    pub ng: Vec3,
    /// The shading frame: the unit shading normal `n` (in the hemisphere of `ng`) and tangents, `s`
    /// along ∂p/∂u (from the shape's parameterisation or a mesh's UVs, else the first triangle edge),
    /// `t = n × s`. BSDFs work in this frame.
    pub shading: Frame,
    /// Surface parameterisation.
    pub uv: Vec2,
    /// ∂p/∂u, unnormalised, in world space, as Mitsuba 3 defines it per shape (what `bumpmap` needs):
    /// from a mesh's UVs, else the first triangle edge; the analytic shapes' own parameterisations.
    pub dp_du: Vec3,
    /// ∂p/∂v, unnormalised, in world space (a mesh without UVs: the second triangle edge).
    pub dp_dv: Vec3,
    /// Index of the shape in the list given to [`crate::accel::Geometry::new`].
    pub shape: u32,
    /// Global primitive id (triangles counted over all shapes in order, analytic shapes one id each).
    pub prim: u32,
}

/// pbrt-v4's robust origin for a ray leaving a surface point: `p` is pushed along `±ng` (towards the
/// side `w` travels into) by `dot(|ng|, p_error)`, which leaves the error box, then every moved
/// component is rounded one more `f32` away from the surface.
#[inline]
pub fn offset_ray_origin(p: Vec3, p_error: Vec3, ng: Vec3, w: Vec3) -> Vec3 {
    let d = ng.abs().dot(p_error);
    let mut offset = d * ng;
    if w.dot(ng) < 0.0 {
        offset = -offset;
    }
    let po = p + offset;
    Vec3::new(
        step_away(po.x, offset.x),
        step_away(po.y, offset.y),
        step_away(po.z, offset.z),
    )
}

/// `x` moved one `f32` in the direction of `sign`'s sign (unchanged for zero or a non-finite `x`):
/// exactly `next_float_up` / `next_float_down` (`core::ray`) for finite `x`, written as selects on the bits so
/// the offset's random signs cost no mispredicted branches.
#[inline(always)]
fn step_away(x: f32, sign: f32) -> f32 {
    let b = x.to_bits() as i32;
    // Up: +0 and positives grow, −0 becomes the smallest positive, negatives shrink in magnitude.
    let up = if b >= 0 {
        b + 1
    } else if b == i32::MIN {
        1
    } else {
        b - 1
    };
    // Down: positives shrink, +0 becomes the smallest negative, negatives (−0 too) grow in magnitude.
    let down = if b > 0 {
        b - 1
    } else if b == 0 {
        i32::MIN + 1
    } else {
        b + 1
    };
    let stepped = if sign > 0.0 {
        up
    } else if sign < 0.0 {
        down
    } else {
        b
    };
    if x.is_finite() {
        f32::from_bits(stepped as u32)
    } else {
        x
    }
}

/// A ray leaving `hit` in the unit direction `w`, from the robustly offset origin.
#[inline]
pub fn spawn_ray(hit: &SurfaceHit, w: Vec3) -> Ray {
    Ray::new(offset_ray_origin(hit.p, hit.p_error, hit.ng, w), w)
}

/// Relative shortening of shadow rays that end on a sampled point (pbrt-v4's `ShadowEpsilon`).
pub const SHADOW_EPSILON: f32 = 1e-4;

/// A shadow ray from `hit` towards `target` (e.g. a point sampled on a light) and its `t_max`.
///
/// The origin is offset robustly; the direction is normalised. Because `target` carries no error
/// bound, the segment is shortened relatively: `t_max = |target − o| (1 − SHADOW_EPSILON)`, as pbrt-v4's
/// `SpawnRayTo` does, so the surface the target lies on is not reported as an occluder. When the target
/// is itself an intersection, prefer [`spawn_ray_to_hit`], which offsets both ends by their error bounds.
pub fn spawn_ray_to(hit: &SurfaceHit, target: Vec3) -> (Ray, f32) {
    let o = offset_ray_origin(hit.p, hit.p_error, hit.ng, target - hit.p);
    let d = target - o;
    let dist = d.length();
    if dist == 0.0 || !dist.is_finite() {
        return (Ray::new(o, hit.ng), 0.0);
    }
    (Ray::new(o, d / dist), dist * (1.0 - SHADOW_EPSILON))
}

/// A shadow ray between two intersections: both ends are offset robustly (the far end towards the near
/// one), then shortened by the same relative [`SHADOW_EPSILON`].
pub fn spawn_ray_to_hit(from: &SurfaceHit, to: &SurfaceHit) -> (Ray, f32) {
    let o = offset_ray_origin(from.p, from.p_error, from.ng, to.p - from.p);
    let target = offset_ray_origin(to.p, to.p_error, to.ng, o - to.p);
    let d = target - o;
    let dist = d.length();
    if dist == 0.0 || !dist.is_finite() {
        return (Ray::new(o, from.ng), 0.0);
    }
    (Ray::new(o, d / dist), dist * (1.0 - SHADOW_EPSILON))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::core::ray::{next_float_down, next_float_up};

    #[test]
    fn step_away_is_next_float() {
        for x in [
            0.0f32,
            -0.0,
            1.0,
            -1.0,
            1e-38,
            -1e-38,
            f32::MIN_POSITIVE,
            3.5e37,
            -7.25,
            f32::MAX,
        ] {
            assert_eq!(
                step_away(x, 1.0).to_bits(),
                next_float_up(x).to_bits(),
                "{x} up"
            );
            assert_eq!(
                step_away(x, -1.0).to_bits(),
                next_float_down(x).to_bits(),
                "{x} down"
            );
            assert_eq!(step_away(x, 0.0).to_bits(), x.to_bits());
        }
        assert!(step_away(f32::INFINITY, -1.0).is_infinite() && step_away(f32::NAN, 1.0).is_nan());
    }

    #[test]
    fn offset_moves_to_the_side_of_w() {
        let p = Vec3::new(1.0, 2.0, 3.0);
        let e = Vec3::splat(1e-6);
        let po = offset_ray_origin(p, e, Vec3::Z, Vec3::new(0.0, 1.0, 1.0));
        assert!(po.z > p.z + 1e-6 * 0.99 && po.x == p.x);
        let po = offset_ray_origin(p, e, Vec3::Z, -Vec3::Z);
        assert!(po.z < p.z - 1e-6 * 0.99);
    }
}
