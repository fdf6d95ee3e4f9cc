//! Axis-aligned bounding boxes and the conservative slab test.

use super::ray::{Ray, gamma};
use glam::Vec3;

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

#[cfg(test)]
mod tests {
    use super::*;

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
