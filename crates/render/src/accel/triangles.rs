//! Ray casting against one triangle mesh, for users who cast rays from their own code (Python's
//! `snell.accel`, like Embree's or Open3D's ray-casting scenes): the renderer's BVH and watertight
//! triangle test, returning `(t, face, u, v)`.
//!
//! Directions need not be normalised: `t` is in units of the direction's length (as Embree's `tfar`),
//! since neither the slab test nor the Woop–Benthin–Wald triangle test assumes unit directions. The
//! closest hit is deterministic: among hits at exactly the same `t` the lowest face index wins, whatever
//! the BVH order. Barycentrics follow Embree: the hit point is `(1 − u − v) p0 + u p1 + v p2`.

use glam::Vec3;

use super::bvh::Bvh;
use crate::RenderError;
use crate::core::{Aabb, Ray};
use crate::shape::{TriangleRay, intersect_triangle};

/// The closest hit of a ray.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct TriangleHit {
    /// Distance along the ray, in units of the direction's length.
    pub t: f32,
    /// Index of the face hit.
    pub face: u32,
    /// Barycentric weight of the face's second vertex.
    pub u: f32,
    /// Barycentric weight of the face's third vertex.
    pub v: f32,
}

/// A triangle mesh under a BVH, for closest-hit and any-hit queries.
#[derive(Clone, Debug)]
pub struct TriangleAccel {
    bvh: Bvh,
    /// Triangle vertices in BVH slot order.
    slots: Vec<[Vec3; 3]>,
    faces: usize,
}

impl TriangleAccel {
    /// Builds over `faces` (vertex indices) of `vertices`. Errors name what is wrong: a vertex that is
    /// not finite, an index out of range, a face of zero area (Embree would silently never hit it).
    pub fn new(vertices: &[Vec3], faces: &[[u32; 3]]) -> Result<TriangleAccel, RenderError> {
        if let Some(i) = vertices.iter().position(|v| !v.is_finite()) {
            return Err(RenderError::invalid(
                format!("vertices[{i}]"),
                vertices[i],
                "finite coordinates",
            ));
        }
        if faces.len() > u32::MAX as usize / 2 {
            return Err(RenderError::invalid(
                "faces",
                faces.len(),
                "fewer than 2³¹ faces",
            ));
        }
        let mut tris = Vec::with_capacity(faces.len());
        for (f, face) in faces.iter().enumerate() {
            if let Some(&bad) = face.iter().find(|&&i| i as usize >= vertices.len()) {
                return Err(RenderError::invalid(
                    format!("faces[{f}]"),
                    bad,
                    format!("vertex indices below {}", vertices.len()),
                ));
            }
            let [a, b, c] = face.map(|i| vertices[i as usize]);
            let area2 = (b - a).cross(c - a).length_squared();
            if !(area2 > 0.0 && area2.is_finite()) {
                return Err(RenderError::invalid(
                    format!("faces[{f}]"),
                    format!("{face:?} (zero area)"),
                    "a triangle of non-zero area",
                ));
            }
            tris.push([a, b, c]);
        }
        let bounds: Vec<Aabb> = tris.iter().map(|t| Aabb::from_points(*t)).collect();
        let centroids: Vec<Vec3> = bounds.iter().map(Aabb::centroid).collect();
        let bvh = Bvh::build(&bounds, &centroids);
        let slots = bvh
            .prim_indices()
            .iter()
            .map(|&p| tris[p as usize])
            .collect();
        Ok(TriangleAccel {
            bvh,
            slots,
            faces: faces.len(),
        })
    }

    /// Number of faces.
    pub fn face_count(&self) -> usize {
        self.faces
    }

    /// Bytes of the structure (BVH nodes, the face index array and the slot-ordered vertex copies).
    pub fn memory_bytes(&self) -> usize {
        self.bvh.memory_bytes() + self.slots.len() * size_of::<[Vec3; 3]>()
    }

    /// The closest hit with `0 < t < t_max` of the ray from `o` along `d` (any non-zero length).
    pub fn intersect(&self, o: Vec3, d: Vec3, t_max: f32) -> Option<TriangleHit> {
        let ray = Ray::new(o, d);
        let tr = TriangleRay::new(&ray);
        let prims = self.bvh.prim_indices();
        // The traversal keeps the strictly closest; an exact tie is settled here by the lower face.
        let mut best: Option<(usize, f32)> = None;
        self.bvh.traverse_slots(&ray, t_max, |slot, _, t_bound| {
            // Look up to the bound inclusive, so a later face at exactly the best t is seen too.
            let bound = if best.is_some() {
                crate::core::next_float_up(t_bound)
            } else {
                t_bound
            };
            let (t, _) = intersect_triangle(&tr, &self.slots[slot], bound)?;
            let better = match best {
                None => true,
                Some((b, bt)) => t < bt || (t == bt && prims[slot] < prims[b]),
            };
            if better {
                best = Some((slot, t));
            }
            (t < t_bound).then_some(t)
        });
        let (slot, _) = best?;
        let (t, b) = intersect_triangle(&tr, &self.slots[slot], f32::INFINITY)?;
        Some(TriangleHit {
            t,
            face: prims[slot],
            u: b[1],
            v: b[2],
        })
    }

    /// Whether anything lies on the ray with `0 < t < t_max`.
    pub fn occluded(&self, o: Vec3, d: Vec3, t_max: f32) -> bool {
        let ray = Ray::new(o, d);
        let tr = TriangleRay::new(&ray);
        self.bvh.any_hit_slots(&ray, t_max, |slot, _, t| {
            intersect_triangle(&tr, &self.slots[slot], t).is_some()
        })
    }

    /// [`TriangleAccel::intersect`] by testing every face in index order (for tests).
    pub fn intersect_brute_force(&self, o: Vec3, d: Vec3, t_max: f32) -> Option<TriangleHit> {
        let ray = Ray::new(o, d);
        let tr = TriangleRay::new(&ray);
        let prims = self.bvh.prim_indices();
        let mut by_face: Vec<usize> = (0..self.slots.len()).collect();
        by_face.sort_unstable_by_key(|&s| prims[s]);
        let mut best: Option<TriangleHit> = None;
        for s in by_face {
            if let Some((t, b)) = intersect_triangle(&tr, &self.slots[s], t_max)
                && best.is_none_or(|h| t < h.t)
            {
                best = Some(TriangleHit {
                    t,
                    face: prims[s],
                    u: b[1],
                    v: b[2],
                });
            }
        }
        best
    }
}
