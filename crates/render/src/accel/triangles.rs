//! Ray casting against one triangle mesh, for users who cast rays from their own code (Python's
//! `snell.accel`, like Embree's or Open3D's ray-casting scenes): the renderer's wide BVH, packet
//! traversal and watertight triangle test, returning `(t, face, u, v)`.
//!
//! Directions need not be normalised: `t` is in units of the direction's length (as Embree's `tfar`),
//! since neither the slab test nor the Woop–Benthin–Wald triangle test assumes unit directions. The
//! closest hit is deterministic: among hits at exactly the same `t` the lowest face index wins, whatever
//! the BVH order. Barycentrics follow Embree: the hit point is `(1 − u − v) p0 + u p1 + v p2`.

use glam::Vec3;

use super::simd::SimdPath;
use super::wide::{FoundKind, Prim, WideBvh};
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
    /// The BVH; its packets hold copies of the vertices.
    bvh: WideBvh,
}

/// What is wrong with a face.
enum FaceError {
    /// A vertex index out of range.
    Index(u32),
    /// Zero (or non-finite) area.
    ZeroArea,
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
        // Each face checked on its own (in parallel with the `parallel` feature); the first bad face, in
        // face order, is then looked for only when there is one.
        let check = |face: &[u32; 3]| -> Result<Aabb, FaceError> {
            if let Some(&bad) = face.iter().find(|&&i| i as usize >= vertices.len()) {
                return Err(FaceError::Index(bad));
            }
            let [a, b, c] = face.map(|i| vertices[i as usize]);
            let area2 = (b - a).cross(c - a).length_squared();
            if !(area2 > 0.0 && area2.is_finite()) {
                return Err(FaceError::ZeroArea);
            }
            Ok(Aabb::from_points([a, b, c]))
        };
        #[cfg(feature = "parallel")]
        let bounds: Option<Vec<Aabb>> = {
            use rayon::prelude::*;
            faces.par_iter().map(|f| check(f).ok()).collect()
        };
        #[cfg(not(feature = "parallel"))]
        let bounds: Option<Vec<Aabb>> = faces.iter().map(|f| check(f).ok()).collect();
        let Some(bounds) = bounds else {
            let (f, err) = faces
                .iter()
                .enumerate()
                .find_map(|(f, face)| check(face).err().map(|e| (f, e)))
                .expect("a face failed the check");
            let face = faces[f];
            return Err(match err {
                FaceError::Index(bad) => RenderError::invalid(
                    format!("faces[{f}]"),
                    bad,
                    format!("vertex indices below {}", vertices.len()),
                ),
                FaceError::ZeroArea => RenderError::invalid(
                    format!("faces[{f}]"),
                    format!("{face:?} (zero area)"),
                    "a triangle of non-zero area",
                ),
            });
        };
        // The packets copy the vertices straight from the mesh.
        let bvh = WideBvh::build(&bounds, |i| {
            Prim::Triangle(faces[i as usize].map(|v| vertices[v as usize]))
        });
        Ok(TriangleAccel { bvh })
    }

    /// Number of faces.
    pub fn face_count(&self) -> usize {
        self.bvh.primitive_count()
    }

    /// Bytes of the structure (BVH nodes and packets, which hold the vertex copies).
    pub fn memory_bytes(&self) -> usize {
        self.bvh.memory_bytes()
    }

    /// The closest hit with `0 < t < t_max` of the ray from `o` along `d` (any non-zero length).
    pub fn intersect(&self, o: Vec3, d: Vec3, t_max: f32) -> Option<TriangleHit> {
        self.intersect_on(SimdPath::auto(), o, d, t_max)
    }

    /// [`TriangleAccel::intersect`] on a given SIMD path (every path gives the same bits).
    pub fn intersect_on(
        &self,
        path: SimdPath,
        o: Vec3,
        d: Vec3,
        t_max: f32,
    ) -> Option<TriangleHit> {
        let ray = Ray::new(o, d);
        let found = self.bvh.closest(path, &ray, t_max, |_, _, _, _| None)?;
        let FoundKind::Triangle { packet, lane } = found.kind else {
            return None;
        };
        let v = self.bvh.packet(packet).triangle(lane as usize);
        let (t, b) = intersect_triangle(&TriangleRay::new(&ray), &v, f32::INFINITY)?;
        Some(TriangleHit {
            t,
            face: found.prim,
            u: b[1],
            v: b[2],
        })
    }

    /// Whether anything lies on the ray with `0 < t < t_max`.
    pub fn occluded(&self, o: Vec3, d: Vec3, t_max: f32) -> bool {
        self.occluded_on(SimdPath::auto(), o, d, t_max)
    }

    /// [`TriangleAccel::occluded`] on a given SIMD path.
    pub fn occluded_on(&self, path: SimdPath, o: Vec3, d: Vec3, t_max: f32) -> bool {
        self.bvh
            .any(path, &Ray::new(o, d), t_max, |_, _, _, _| None)
    }

    /// [`TriangleAccel::intersect`] by testing every face in index order (for tests).
    pub fn intersect_brute_force(&self, o: Vec3, d: Vec3, t_max: f32) -> Option<TriangleHit> {
        let ray = Ray::new(o, d);
        let tr = TriangleRay::new(&ray);
        let mut best: Option<TriangleHit> = None;
        for (f, prim) in self.bvh.primitives() {
            let Prim::Triangle(tri) = prim else { continue };
            if let Some((t, b)) = intersect_triangle(&tr, &tri, t_max)
                && best.is_none_or(|h| t < h.t)
            {
                best = Some(TriangleHit {
                    t,
                    face: f,
                    u: b[1],
                    v: b[2],
                });
            }
        }
        best
    }
}
