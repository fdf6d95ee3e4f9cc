//! Two-level instancing (Mitsuba 3's `shapegroup` and `instance`): a [`ShapeGroup`] is a set of shapes
//! built once under its own [`Geometry`] (its own BVH, in the group's space); an [`Instance`] places a
//! group in the scene under an affine `to_world`. The scene's top-level BVH holds each instance as one
//! primitive whose bounds are the transformed group bounds, so a group instanced N times is stored once.
//!
//! **An instance hit** maps the world ray into the group's space with the f64 inverse of `to_world`
//! (the direction is not renormalised, so the ray parameter `t` is the same in both spaces), rounds it
//! to `f32`, intersects the nested geometry, and maps the hit back: the point with `to_world` in f64,
//! normals with the inverse transpose, the shading frame as (inverse-transposed normal, ∂p/∂u mapped with
//! the linear part) made orthonormal again. Shape ids inside a group are the group's shape ids offset by
//! [`ShapeGroup::shape_base`], so each shape of a group keeps its own BSDF (Mitsuba: "the material
//! assignment specified within the shape group is the one that matters").
//!
//! **Error bounds.** A ray spawned from an instance hit is mapped into the group's space again, which
//! rounds its origin once more. The world bound is therefore `|L| e + γ(1)|p| + (f64 terms)`, with `L`
//! the linear part, `|L|` its element-wise absolute value and `e` the group-space bound plus two
//! roundings of the group-space point (`γ(2)|p_obj|`). For any unit group-space normal `n` and world
//! normal `m ∝ L⁻ᵀn`, `Σᵢ |(L⁻ᵀn)ᵢ| (|L| e)ᵢ ≥ Σⱼ |nⱼ| eⱼ` (triangle inequality, since `Lᵀ L⁻ᵀ n = n`),
//! so the world offset `|m|·bound` along `m` maps to at least the group-space offset `|n|·e` that the
//! nested shape needs: rays leaving an instanced surface do not re-hit it.
//!
//! **Identity.** An instance whose `to_world` is exactly the identity maps rays exactly (f32 → f64 → f32
//! is exact), so it returns the nested hit record unchanged (only the shape id is offset and `prim`
//! is the instance's): bit-identical to the group's shapes placed directly, for any ray that meets no
//! exact tie between primitives.

use std::sync::Arc;

use glam::{Affine3A, DAffine3, DMat3, DVec3, Vec3};

use super::Geometry;
use crate::RenderError;
use crate::core::{Aabb, Frame, Ray, SurfaceHit, gamma};
use crate::shape::{Shape, check_transform};

/// Shapes stored and built once (their own BVH), to be placed by [`Instance`]s.
#[derive(Debug)]
pub struct ShapeGroup {
    geometry: Geometry,
    shape_base: u32,
}

impl ShapeGroup {
    /// Builds the group's BVH over `shapes` (in the group's own space). A hit on the group's shape `i`
    /// reports shape id `shape_base + i`.
    pub fn new(shapes: Vec<Shape>, shape_base: u32) -> Result<ShapeGroup, RenderError> {
        if shape_base as usize + shapes.len() > u32::MAX as usize / 2 {
            return Err(RenderError::invalid(
                "shape count",
                shape_base as usize + shapes.len(),
                "fewer than 2³¹ shapes",
            ));
        }
        Ok(ShapeGroup {
            geometry: Geometry::new(shapes)?,
            shape_base,
        })
    }

    /// The group's geometry, in the group's space.
    pub fn geometry(&self) -> &Geometry {
        &self.geometry
    }

    /// The scene shape id of the group's first shape.
    pub fn shape_base(&self) -> u32 {
        self.shape_base
    }

    /// Number of shapes in the group.
    pub fn len(&self) -> usize {
        self.geometry.shapes().len()
    }

    /// Whether the group has no shapes.
    pub fn is_empty(&self) -> bool {
        self.geometry.shapes().is_empty()
    }
}

/// A [`ShapeGroup`] placed under an affine transform; one primitive of the top-level BVH.
#[derive(Clone, Debug)]
pub struct Instance {
    group: Arc<ShapeGroup>,
    to_world: DAffine3,
    to_object: DAffine3,
    /// Inverse transpose of the linear part (group-space normals to world normals).
    normal_matrix: DMat3,
    /// |linear part| (element-wise) and |translation|, for the error bound.
    abs_linear: DMat3,
    abs_translation: DVec3,
    /// `to_world` is exactly the identity: rays and hits pass through unchanged.
    identity: bool,
    bounds: Aabb,
}

impl Instance {
    /// Places `group` under `to_world` (finite and invertible).
    pub fn new(group: Arc<ShapeGroup>, to_world: Affine3A) -> Result<Instance, RenderError> {
        check_transform("instance", &to_world)?;
        let tw = to_world.as_daffine3();
        let l = tw.matrix3;
        let gb = group.geometry.bounds();
        let bounds = if group.is_empty() || gb.is_empty() {
            Aabb::empty()
        } else {
            let b = Aabb::from_points((0..8).map(|k| {
                let c = DVec3::new(
                    if k & 1 == 0 { gb.min.x } else { gb.max.x } as f64,
                    if k & 2 == 0 { gb.min.y } else { gb.max.y } as f64,
                    if k & 4 == 0 { gb.min.z } else { gb.max.z } as f64,
                );
                tw.transform_point3(c).as_vec3()
            }));
            // Pad by the rounding of the corners to f32 and of the group-space ray (the nested BVH
            // decides in group space; this box only has to contain the image of the group's box).
            let pad = b.min.abs().max(b.max.abs()) * gamma(4);
            Aabb {
                min: b.min - pad,
                max: b.max + pad,
            }
        };
        Ok(Instance {
            group,
            to_world: tw,
            to_object: tw.inverse(),
            normal_matrix: l.inverse().transpose(),
            abs_linear: DMat3::from_cols(l.x_axis.abs(), l.y_axis.abs(), l.z_axis.abs()),
            abs_translation: tw.translation.abs(),
            identity: to_world == Affine3A::IDENTITY,
            bounds,
        })
    }

    /// The group this instance places.
    pub fn group(&self) -> &Arc<ShapeGroup> {
        &self.group
    }

    /// World bounds: the transformed group bounds (empty for an empty group).
    pub fn bounds(&self) -> Aabb {
        self.bounds
    }

    /// The ray in the group's space and the power of two `s` with `t_group = s · t_world`.
    ///
    /// The mapped direction is scaled by a power of two to a length in [1, 2): exact, so distances
    /// convert exactly, and the watertight triangle test's error bound (which mixes sheared x, y with
    /// z/d_z and so assumes directions of about unit length) does not reject real hits of a strongly
    /// scaled group.
    #[inline]
    fn object_ray(&self, ray: &Ray) -> (Ray, f32) {
        if self.identity {
            return (*ray, 1.0);
        }
        let d = self.to_object.transform_vector3(ray.d.as_dvec3());
        let len = d.length();
        let mut s = 1.0f32;
        let mut d = d;
        if len > 0.0 && len.is_finite() {
            let e = ((len.to_bits() >> 52) & 0x7ff) as i32 - 1023;
            // |e| stays far inside f32's exponent range for any direction a finite f32 transform maps.
            let e = e.clamp(-100, 100);
            d *= f64::from_bits(((1023 - e) as u64) << 52);
            s = f32::from_bits(((127 + e) as u32) << 23);
        }
        (
            Ray::new(
                self.to_object.transform_point3(ray.o.as_dvec3()).as_vec3(),
                d.as_vec3(),
            ),
            s,
        )
    }

    /// Distance of the closest hit before `t_max`.
    #[inline]
    pub fn intersect_t(&self, ray: &Ray, t_max: f32) -> Option<f32> {
        let (r, s) = self.object_ray(ray);
        self.group
            .geometry
            .intersect_t(&r, t_max * s)
            .map(|t| t / s)
            .filter(|&t| t < t_max)
    }

    /// Whether anything of the group lies on the ray before `t_max`.
    #[inline]
    pub fn occluded(&self, ray: &Ray, t_max: f32) -> bool {
        let (r, s) = self.object_ray(ray);
        self.group.geometry.occluded(&r, t_max * s)
    }

    /// The closest hit before `t_max` in world space; `prim` is the instance's primitive id.
    #[inline]
    pub fn hit(&self, ray: &Ray, t_max: f32, prim: u32) -> Option<SurfaceHit> {
        let (r, s) = self.object_ray(ray);
        let mut h = self.group.geometry.intersect(&r, t_max * s)?;
        h.t /= s;
        let shape = self.group.shape_base + h.shape;
        if self.identity {
            return Some(SurfaceHit { shape, prim, ..h });
        }
        let po = h.p.as_dvec3();
        let pw = self.to_world.transform_point3(po);
        let p = pw.as_vec3();
        // Group-space bound plus the two roundings of a spawned origin's group-space image.
        let e = h.p_error.as_dvec3() + h.p.abs().as_dvec3() * f64::from(gamma(2));
        let f64_err = (self.abs_linear * po.abs() + self.abs_translation) * 2f64.powi(-46);
        let p_error =
            (self.abs_linear * e * (1.0 + 2f64.powi(-40)) + f64_err).as_vec3() + p.abs() * gamma(1);
        let ng = (self.normal_matrix * h.ng.as_dvec3()).normalize().as_vec3();
        let mut n = (self.normal_matrix * h.shading.n.as_dvec3())
            .normalize()
            .as_vec3();
        if n.dot(ng) <= 0.0 || !n.is_finite() {
            // A strongly anisotropic map can turn an interpolated normal past the geometric one.
            n = ng;
        }
        let s = (self.to_world.matrix3 * h.shading.s.as_dvec3()).as_vec3();
        Some(SurfaceHit {
            t: h.t,
            p,
            p_error,
            ng,
            shading: Frame::from_normal_tangent(n, s),
            uv: h.uv,
            dp_du: (self.to_world.matrix3 * h.dp_du.as_dvec3()).as_vec3(),
            dp_dv: (self.to_world.matrix3 * h.dp_dv.as_dvec3()).as_vec3(),
            shape,
            prim,
        })
    }

    /// Bytes of this instance's own record (the group is shared, not counted).
    pub fn memory_bytes(&self) -> usize {
        size_of::<Instance>()
    }

    /// The world-space point of group-space point `p` (for tests and diagnostics).
    pub fn to_world_point(&self, p: Vec3) -> Vec3 {
        self.to_world.transform_point3(p.as_dvec3()).as_vec3()
    }
}
