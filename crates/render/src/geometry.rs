//! Rays, bounding boxes, surface hits, orthonormal frames and robust ray spawning.
//!
//! Spawned rays never use a fixed epsilon. Every intersection routine returns, together with the hit
//! point `p`, a conservative per-component bound `p_error` on its floating-point error (pbrt-v4,
//! "Managing Rounding Error", section 6.8). [`offset_ray_origin`] moves the origin just outside that
//! error box along the geometric normal, to the side the new ray travels into, and rounds away from the
//! surface, so a reflected ray cannot re-hit the surface it leaves and a refracted ray cannot miss it.

use glam::{Vec2, Vec3};

/// A ray `o + t d`. By convention `d` has unit length, so `t` is a distance.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Ray {
    /// Origin.
    pub o: Vec3,
    /// Direction (unit length by convention).
    pub d: Vec3,
}

impl Ray {
    /// A ray from `o` in direction `d` (`d` is taken as given: normalise it first).
    #[inline]
    pub fn new(o: Vec3, d: Vec3) -> Self {
        Ray { o, d }
    }

    /// The point at parameter `t`: `o + t d`.
    #[inline]
    pub fn at(&self, t: f32) -> Vec3 {
        self.o + t * self.d
    }
}

/// Half the distance between 1 and the next `f32` (the unit roundoff, 2⁻²⁴).
pub const MACHINE_EPSILON: f32 = f32::EPSILON * 0.5;

/// pbrt's γ(n) = n ε / (1 − n ε): bounds the relative error of `n` chained roundings.
#[inline]
pub const fn gamma(n: u32) -> f32 {
    let ne = n as f32 * MACHINE_EPSILON;
    ne / (1.0 - ne)
}

/// The smallest `f32` greater than `v` (`v` itself for +∞ and NaN).
#[inline]
pub fn next_float_up(v: f32) -> f32 {
    if v.is_infinite() && v > 0.0 || v.is_nan() {
        return v;
    }
    let v = if v == -0.0 { 0.0 } else { v };
    let bits = v.to_bits();
    let bits = if v >= 0.0 { bits + 1 } else { bits - 1 };
    f32::from_bits(bits)
}

/// The largest `f32` smaller than `v` (`v` itself for −∞ and NaN).
#[inline]
pub fn next_float_down(v: f32) -> f32 {
    if v.is_infinite() && v < 0.0 || v.is_nan() {
        return v;
    }
    let v = if v == 0.0 { -0.0 } else { v };
    let bits = v.to_bits();
    let bits = if v > 0.0 { bits - 1 } else { bits + 1 };
    f32::from_bits(bits)
}

/// An axis-aligned bounding box. The empty box has `min = +∞`, `max = −∞`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Aabb {
    /// Lower corner.
    pub min: Vec3,
    /// Upper corner.
    pub max: Vec3,
}

impl Default for Aabb {
    fn default() -> Self {
        Aabb::empty()
    }
}

impl Aabb {
    /// The empty box (the identity of [`Aabb::union`]).
    #[inline]
    pub const fn empty() -> Self {
        Aabb {
            min: Vec3::splat(f32::INFINITY),
            max: Vec3::splat(f32::NEG_INFINITY),
        }
    }

    /// The box spanned by two corners, in any order.
    #[inline]
    pub fn from_corners(a: Vec3, b: Vec3) -> Self {
        Aabb {
            min: a.min(b),
            max: a.max(b),
        }
    }

    /// The smallest box holding all `points`.
    pub fn from_points(points: impl IntoIterator<Item = Vec3>) -> Self {
        points.into_iter().fold(Aabb::empty(), Aabb::grow)
    }

    /// Whether the box holds no point.
    #[inline]
    pub fn is_empty(&self) -> bool {
        self.min.cmpgt(self.max).any()
    }

    /// The smallest box holding both boxes.
    #[inline]
    pub fn union(self, other: Aabb) -> Aabb {
        Aabb {
            min: self.min.min(other.min),
            max: self.max.max(other.max),
        }
    }

    /// The smallest box holding this box and `p`.
    #[inline]
    pub fn grow(self, p: Vec3) -> Aabb {
        Aabb {
            min: self.min.min(p),
            max: self.max.max(p),
        }
    }

    /// `max − min` (negative components for the empty box).
    #[inline]
    pub fn diagonal(&self) -> Vec3 {
        self.max - self.min
    }

    /// Surface area `2 (dx dy + dy dz + dz dx)`; 0 for the empty box.
    #[inline]
    pub fn surface_area(&self) -> f32 {
        if self.is_empty() {
            return 0.0;
        }
        let d = self.diagonal();
        2.0 * (d.x * d.y + d.y * d.z + d.z * d.x)
    }

    /// The centre of the box.
    #[inline]
    pub fn centroid(&self) -> Vec3 {
        0.5 * (self.min + self.max)
    }

    /// Whether `p` lies inside or on the box.
    #[inline]
    pub fn contains(&self, p: Vec3) -> bool {
        p.cmpge(self.min).all() && p.cmple(self.max).all()
    }

    /// Index (0, 1, 2) of the longest axis.
    #[inline]
    pub fn max_extent_axis(&self) -> usize {
        let d = self.diagonal();
        if d.x >= d.y && d.x >= d.z {
            0
        } else if d.y >= d.z {
            1
        } else {
            2
        }
    }

    /// Slab test against `ray` restricted to `[0, t_max]`, with `inv_d = 1 / ray.d` precomputed.
    /// Returns the parametric overlap `(t0, t1)` or `None`. The far distance is enlarged by
    /// `1 + 2γ(3)` (pbrt-v4) so rounding never culls a box the ray truly grazes; zero direction
    /// components (infinite `inv_d`) are handled by NaN-ignoring comparisons.
    #[inline]
    pub fn intersect(&self, ray: &Ray, inv_d: Vec3, t_max: f32) -> Option<(f32, f32)> {
        let t_lo = (self.min - ray.o) * inv_d;
        let t_hi = (self.max - ray.o) * inv_d;
        let mut t0 = 0.0f32;
        let mut t1 = t_max;
        for a in 0..3 {
            let (mut near, mut far) = (t_lo[a], t_hi[a]);
            if near > far {
                std::mem::swap(&mut near, &mut far);
            }
            let far = far * (1.0 + 2.0 * gamma(3));
            // NaN (0 · ∞ on a slab boundary) compares false and is ignored.
            if near > t0 {
                t0 = near;
            }
            if far < t1 {
                t1 = far;
            }
            if t0 > t1 {
                return None;
            }
        }
        Some((t0, t1))
    }

    /// Whether `ray` meets the box within `[0, t_max]`.
    #[inline]
    pub fn hit(&self, ray: &Ray, t_max: f32) -> bool {
        self.intersect(ray, ray.d.recip(), t_max).is_some()
    }
}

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
    /// Unit shading normal, in the hemisphere of `ng`.
    pub ns: Vec3,
    /// Surface parameterisation.
    pub uv: Vec2,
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
    let mut po = p + offset;
    for i in 0..3 {
        if offset[i] > 0.0 {
            po[i] = next_float_up(po[i]);
        } else if offset[i] < 0.0 {
            po[i] = next_float_down(po[i]);
        }
    }
    po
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

/// An orthonormal basis `(s, t, n)` around a unit normal `n`.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Frame {
    /// First tangent.
    pub s: Vec3,
    /// Second tangent (`n × s`).
    pub t: Vec3,
    /// The normal.
    pub n: Vec3,
}

impl Frame {
    /// The branchless basis of Duff et al., "Building an Orthonormal Basis, Revisited" (JCGT 2017),
    /// through glam's `any_orthonormal_pair`. `n` must have unit length.
    #[inline]
    pub fn from_normal(n: Vec3) -> Self {
        let (s, t) = n.any_orthonormal_pair();
        Frame { s, t, n }
    }

    /// World direction `v` expressed in the frame: `(v·s, v·t, v·n)`.
    #[inline]
    pub fn to_local(&self, v: Vec3) -> Vec3 {
        Vec3::new(v.dot(self.s), v.dot(self.t), v.dot(self.n))
    }

    /// Local direction `v` back in world space: `v.x s + v.y t + v.z n`.
    #[inline]
    pub fn to_world(&self, v: Vec3) -> Vec3 {
        v.x * self.s + v.y * self.t + v.z * self.n
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn frame_is_orthonormal_and_right_handed() {
        for n in [
            Vec3::Z,
            -Vec3::Z,
            Vec3::X,
            Vec3::new(0.3, -0.4, 0.866).normalize(),
            Vec3::new(1e-8, 0.0, -1.0).normalize(),
        ] {
            let f = Frame::from_normal(n);
            assert!((f.s.length() - 1.0).abs() < 1e-6);
            assert!((f.t.length() - 1.0).abs() < 1e-6);
            assert!(f.s.dot(f.t).abs() < 1e-6 && f.s.dot(n).abs() < 1e-6);
            assert!((f.s.cross(f.t) - n).length() < 1e-5);
            let v = Vec3::new(0.2, -0.7, 0.5);
            assert!((f.to_world(f.to_local(v)) - v).length() < 1e-6);
        }
    }

    #[test]
    fn next_float_steps_one_ulp() {
        assert_eq!(next_float_up(1.0), 1.0 + f32::EPSILON);
        assert_eq!(next_float_down(1.0), 1.0 - f32::EPSILON / 2.0);
        assert!(next_float_up(0.0) > 0.0 && next_float_up(-0.0) > 0.0);
        assert!(next_float_down(0.0) < 0.0);
        assert!(next_float_up(-1.0) > -1.0);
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

    #[test]
    fn slab_test() {
        let b = Aabb::from_corners(Vec3::splat(-1.0), Vec3::splat(1.0));
        let r = Ray::new(Vec3::new(0.0, 0.0, -5.0), Vec3::Z);
        let (t0, t1) = b.intersect(&r, r.d.recip(), f32::INFINITY).unwrap();
        assert!((t0 - 4.0).abs() < 1e-6 && (t1 - 6.0).abs() < 1e-5);
        assert!(!b.hit(&r, 3.0));
        let r = Ray::new(Vec3::new(1.0, 0.0, -5.0), Vec3::Z); // on a slab boundary: 0·∞
        assert!(b.hit(&r, 10.0));
        assert!(Aabb::empty().is_empty() && Aabb::empty().surface_area() == 0.0);
    }
}
