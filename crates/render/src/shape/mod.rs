//! Shapes: analytic spheres, rectangles, disks, cuboids and cylinders (Mitsuba 3's `sphere`,
//! `rectangle`, `disk`, `cube`, `cylinder`) under affine transforms, and triangle meshes stored in world
//! space.
//!
//! | shape     | object space                        | outside / normal        | uv                      |
//! |-----------|-------------------------------------|-------------------------|-------------------------|
//! | sphere    | unit sphere at the origin           | outward                 | (φ/2π, θ/π), z the pole |
//! | rectangle | the square [-1,1]² in z = 0         | +z                      | ((x+1)/2, (y+1)/2)      |
//! | disk      | the unit disk in z = 0              | +z                      | (r, φ/2π) as Mitsuba    |
//! | cuboid    | the cube [-1,1]³                    | outward                 | face coords in [0,1]²   |
//! | cylinder  | x²+y² = 1, 0 ≤ z ≤ 1 (open ends)    | outward (x, y, 0)       | (φ/2π, z) as Mitsuba    |
//! | mesh      | triangles, counter-clockwise = front| (p1−p0)×(p2−p0)         | vertex uvs or (b1, b2)  |
//!
//! Normals are transformed with the inverse transpose, so "outside" stays outside under any
//! invertible transform, mirrors included (for meshes the winding normal is negated when the transform
//! swaps handedness). `flip_normals(true)` reverses the outside.
//!
//! **Analytic shapes are intersected in double precision** in object space: the ray is mapped with the
//! f64 inverse of the transform, the hit point is solved, reprojected exactly onto the surface
//! (`|p| = 1`, `z = 0`, or the face plane) and mapped back with the f64 transform, then rounded to
//! `f32`. Its error bound is therefore the final rounding (γ(1)|p|) plus a generous bound on the f64
//! arithmetic (2⁻⁴⁶ times the magnitudes involved, the transform's own error included), and the
//! root's sign test `t > 0` is exact far beyond the offsets [`crate::core::offset_ray_origin`]
//! applies, so rays leaving a surface never re-hit it.
//!
//! Files: `mod.rs` the [`Shape`] interface (construction, bounds, area sampling, hit records);
//! `analytic.rs` the f64 analytic shapes; `mesh.rs` [`TriangleMesh`] and its world-space form;
//! `triangle.rs` the watertight ray-triangle test. Must not know: materials, lights, files.

mod analytic;
mod mesh;
pub(crate) mod triangle;

pub use mesh::TriangleMesh;
pub use triangle::{TriangleRay, intersect_triangle};

use glam::{Affine3A, Vec2, Vec3};

use crate::RenderError;
use crate::core::{Aabb, Ray, SurfaceHit};
use analytic::{Analytic, AnalyticKind};
use mesh::MeshData;

/// A point sampled on a shape's surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AreaSample {
    /// The point, world space.
    pub p: Vec3,
    /// Unit geometric normal at `p`, towards the outside (after `flip_normals`).
    pub n: Vec3,
    /// Density with respect to surface area (world space).
    pub pdf_area: f32,
    /// The surface's (u, v) at `p`, as a ray hitting `p` would report it (for textured emitters).
    pub uv: Vec2,
}

#[derive(Clone, Debug)]
enum Kind {
    Analytic(Box<Analytic>),
    Mesh(Box<MeshData>),
}

/// A surface in the scene: an analytic shape or a triangle mesh, with a world-space bound and area.
#[derive(Clone, Debug)]
pub struct Shape {
    kind: Kind,
    flip: bool,
    area: f32,
    bounds: Aabb,
}

/// Rejects transforms that are not finite and invertible (in f64).
pub(crate) fn check_transform(what: &str, m: &Affine3A) -> Result<(), RenderError> {
    if !m.is_finite() {
        return Err(RenderError::invalid(
            format!("{what} transform"),
            format!("{m:?}"),
            "finite values",
        ));
    }
    let det = m.matrix3.as_dmat3().determinant();
    let inv = m.as_daffine3().inverse();
    if det == 0.0 || !det.is_finite() || !inv.is_finite() || inv.matrix3.determinant() == 0.0 {
        return Err(RenderError::invalid(
            format!("{what} transform"),
            format!("determinant {det}"),
            "an invertible transform",
        ));
    }
    Ok(())
}

impl Shape {
    fn analytic(kind: AnalyticKind, what: &str, to_world: Affine3A) -> Result<Shape, RenderError> {
        let (a, area, bounds) = Analytic::new(kind, what, to_world)?;
        Ok(Shape {
            kind: Kind::Analytic(Box::new(a)),
            flip: false,
            area,
            bounds,
        })
    }

    /// A sphere of `radius` around `center`.
    pub fn sphere(center: Vec3, radius: f32) -> Result<Shape, RenderError> {
        if !center.is_finite() {
            return Err(RenderError::invalid(
                "sphere center",
                center,
                "finite values",
            ));
        }
        if !(radius > 0.0 && radius.is_finite()) {
            return Err(RenderError::invalid(
                "sphere radius",
                radius,
                "a finite value > 0",
            ));
        }
        Shape::analytic(
            AnalyticKind::Sphere,
            "sphere",
            Affine3A::from_scale_rotation_translation(
                Vec3::splat(radius),
                glam::Quat::IDENTITY,
                center,
            ),
        )
    }

    /// The unit sphere at the origin under `to_world` (any invertible affine map: an ellipsoid).
    ///
    /// Sampling stays uniform by world area: for a non-similarity transform, points uniform on the
    /// unit sphere are accepted with probability `J(n)/J_bound` (J the area scale factor), with the
    /// extra random numbers derived deterministically from `u`; the area is integrated numerically at
    /// construction (relative error ~1e-6), so `pdf_area() = 1/area()` holds for all shapes.
    pub fn sphere_transformed(to_world: Affine3A) -> Result<Shape, RenderError> {
        Shape::analytic(AnalyticKind::Sphere, "sphere", to_world)
    }

    /// Mitsuba's `rectangle`: the square [-1,1]² in the z = 0 plane, normal +z, under `to_world`.
    pub fn rectangle(to_world: Affine3A) -> Result<Shape, RenderError> {
        Shape::analytic(AnalyticKind::Rectangle, "rectangle", to_world)
    }

    /// Mitsuba's `disk`: the unit disk in the z = 0 plane, normal +z, under `to_world`.
    pub fn disk(to_world: Affine3A) -> Result<Shape, RenderError> {
        Shape::analytic(AnalyticKind::Disk, "disk", to_world)
    }

    /// Mitsuba's `cylinder` from `p0` to `p1` with `radius`, under `to_world`: open (no end caps),
    /// normals outwards, uv = (φ/2π, z/ℓ) around and along the axis, ∂p/∂u along φ (see
    /// `analytic::cylinder_transform` for how Mitsuba places it; as there, a shear or a non-uniform
    /// scale across the axis in `to_world` is dropped). Sampling is uniform by area, 1/(2π r ℓ).
    pub fn cylinder(
        p0: Vec3,
        p1: Vec3,
        radius: f32,
        to_world: Affine3A,
    ) -> Result<Shape, RenderError> {
        check_transform("cylinder", &to_world)?;
        if !(p0.is_finite() && p1.is_finite() && p0 != p1) {
            return Err(RenderError::invalid(
                "cylinder p0, p1",
                format!("{p0}, {p1}"),
                "two different finite points",
            ));
        }
        if !(radius.is_finite() && radius != 0.0) {
            return Err(RenderError::invalid(
                "cylinder radius",
                radius,
                "a finite, non-zero value",
            ));
        }
        let m = analytic::cylinder_transform(p0, p1, radius, to_world).ok_or_else(|| {
            RenderError::invalid(
                "cylinder transform",
                format!("{to_world:?}"),
                "an invertible transform",
            )
        })?;
        Shape::analytic(AnalyticKind::Cylinder, "cylinder", m)
    }

    /// Mitsuba's `cube`: the cube [-1,1]³ with outward normals, under `to_world`.
    pub fn cuboid(to_world: Affine3A) -> Result<Shape, RenderError> {
        Shape::analytic(AnalyticKind::Cuboid, "cuboid", to_world)
    }

    /// A triangle mesh under `to_world`. Vertices are transformed to world space here; triangles of
    /// zero area there are dropped and counted ([`Shape::degenerate_triangles`]). A mesh with no
    /// non-degenerate triangle is an error.
    pub fn mesh(mesh: TriangleMesh, to_world: Affine3A) -> Result<Shape, RenderError> {
        let (m, area, bounds) = MeshData::new(mesh, to_world)?;
        Ok(Shape {
            kind: Kind::Mesh(Box::new(m)),
            flip: false,
            area,
            bounds,
        })
    }

    /// Reverse the shape's outside (normals point inward).
    pub fn flip_normals(mut self, flip: bool) -> Shape {
        self.flip = flip;
        self
    }

    /// The centre and radius of a sphere whose transform is a similarity and whose normals point
    /// outwards, else `None`. Lights use it to sample the cone of directions a sphere subtends.
    #[inline]
    pub fn as_sphere(&self) -> Option<(Vec3, f32)> {
        match &self.kind {
            Kind::Analytic(a) if a.kind == AnalyticKind::Sphere && a.similarity && !self.flip => {
                Some((
                    a.to_world.translation.as_vec3(),
                    a.to_world.matrix3.x_axis.length() as f32,
                ))
            }
            Kind::Analytic(_) | Kind::Mesh(_) => None,
        }
    }

    /// Whether normals are flipped.
    pub fn normals_flipped(&self) -> bool {
        self.flip
    }

    /// World-space bounds.
    pub fn bounds(&self) -> Aabb {
        self.bounds
    }

    /// World-space surface area.
    #[inline]
    pub fn area(&self) -> f32 {
        self.area
    }

    /// Density of [`Shape::sample_area`] with respect to area: `1 / area()` (sampling is uniform).
    #[inline]
    pub fn pdf_area(&self) -> f32 {
        1.0 / self.area
    }

    /// Whether this is a triangle mesh.
    pub fn is_mesh(&self) -> bool {
        matches!(self.kind, Kind::Mesh(_))
    }

    /// Number of primitives this shape gives the BVH: its triangles, or 1.
    pub fn primitive_count(&self) -> usize {
        match &self.kind {
            Kind::Mesh(m) => m.indices.len(),
            Kind::Analytic(_) => 1,
        }
    }

    /// Zero-area triangles dropped by [`Shape::mesh`] (0 for analytic shapes).
    pub fn degenerate_triangles(&self) -> usize {
        match &self.kind {
            Kind::Mesh(m) => m.degenerate,
            Kind::Analytic(_) => 0,
        }
    }

    /// How many edges of the surface do not border exactly two of its triangles (vertices welded by
    /// position): 0 for a closed surface (a sphere, a cuboid, a watertight mesh). An open analytic
    /// shape (rectangle, disk, Mitsuba's capless cylinder) counts 1.
    pub fn open_edges(&self) -> usize {
        match &self.kind {
            Kind::Analytic(a) => match a.kind {
                analytic::AnalyticKind::Sphere | analytic::AnalyticKind::Cuboid => 0,
                analytic::AnalyticKind::Rectangle
                | analytic::AnalyticKind::Disk
                | analytic::AnalyticKind::Cylinder => 1,
            },
            Kind::Mesh(m) => {
                let key = |v: u32| m.positions[v as usize].to_array().map(f32::to_bits);
                let mut edges: std::collections::HashMap<([u32; 3], [u32; 3]), u32> =
                    std::collections::HashMap::new();
                for t in &m.indices {
                    for (a, b) in [(t[0], t[1]), (t[1], t[2]), (t[2], t[0])] {
                        let (ka, kb) = (key(a), key(b));
                        let e = if ka <= kb { (ka, kb) } else { (kb, ka) };
                        *edges.entry(e).or_insert(0) += 1;
                    }
                }
                edges.values().filter(|&&n| n != 2).count()
            }
        }
    }

    /// World-space vertices of triangle `i` of a mesh (`None` for analytic shapes or out of range).
    pub fn triangle(&self, i: usize) -> Option<[Vec3; 3]> {
        match &self.kind {
            Kind::Mesh(m) => m.indices.get(i).map(|t| t.map(|v| m.positions[v as usize])),
            Kind::Analytic(_) => None,
        }
    }

    /// Bounds of primitive `i` (a triangle, or the whole analytic shape).
    pub fn primitive_bounds(&self, i: usize) -> Aabb {
        match self.triangle(i) {
            Some(t) => Aabb::from_points(t),
            None => self.bounds,
        }
    }

    /// A point uniformly distributed by world area. `(u.x, u.y)` places the point (so a stratified 2-D
    /// sample stays stratified); meshes use `u.z` to pick the triangle by the area CDF, cuboids the face.
    #[inline]
    pub fn sample_area(&self, u: Vec3) -> AreaSample {
        let u = u.clamp(Vec3::ZERO, Vec3::splat(1.0 - f32::EPSILON / 2.0));
        let (p, n, uv) = match &self.kind {
            Kind::Mesh(m) => m.sample(u),
            Kind::Analytic(a) => {
                let (po, no) = a.sample_object(u);
                (
                    a.to_world.transform_point3(po).as_vec3(),
                    (a.normal_matrix * no).normalize().as_vec3(),
                    a.uv_of_sample(po, no),
                )
            }
        };
        AreaSample {
            p,
            n: if self.flip { -n } else { n },
            pdf_area: self.pdf_area(),
            uv,
        }
    }

    /// Intersection distance of the analytic shape (`None` for meshes: their triangles are separate
    /// primitives, see [`intersect_triangle`]).
    #[inline]
    pub fn intersect_analytic(&self, ray: &Ray, t_max: f32) -> Option<f32> {
        match &self.kind {
            Kind::Analytic(a) => a.intersect_t(ray, t_max).map(|t| t as f32),
            Kind::Mesh(_) => None,
        }
    }

    /// Full hit record for the analytic shape, or `None` if the ray misses within `t_max`.
    #[inline]
    pub fn hit_analytic(&self, ray: &Ray, t_max: f32, shape: u32, prim: u32) -> Option<SurfaceHit> {
        match &self.kind {
            Kind::Analytic(a) => a.hit(ray, t_max, self.flip, shape, prim),
            Kind::Mesh(_) => None,
        }
    }

    /// Full hit record for triangle `local` of a mesh, whose world-space vertices are `verts` (as
    /// given by [`Shape::triangle`]), from the distance and barycentrics of [`intersect_triangle`].
    #[inline]
    pub fn hit_triangle(
        &self,
        local: usize,
        verts: &[Vec3; 3],
        t: f32,
        b: [f32; 3],
        shape: u32,
        prim: u32,
    ) -> Option<SurfaceHit> {
        match &self.kind {
            Kind::Mesh(m) => m.hit(local, verts, t, b, self.flip, shape, prim),
            Kind::Analytic(_) => None,
        }
    }
}
