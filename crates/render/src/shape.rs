//! Shapes: analytic spheres, rectangles, disks and cuboids (Mitsuba 3's `sphere`, `rectangle`, `disk`,
//! `cube`) under affine transforms, and triangle meshes stored in world space.
//!
//! | shape     | object space                        | outside / normal        | uv                      |
//! |-----------|-------------------------------------|-------------------------|-------------------------|
//! | sphere    | unit sphere at the origin           | outward                 | (φ/2π, θ/π), z the pole |
//! | rectangle | the square [-1,1]² in z = 0         | +z                      | ((x+1)/2, (y+1)/2)      |
//! | disk      | the unit disk in z = 0              | +z                      | (r, φ/2π) as Mitsuba    |
//! | cuboid    | the cube [-1,1]³                    | outward                 | face coords in [0,1]²   |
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
//! root's sign test `t > 0` is exact far beyond the offsets [`crate::geometry::offset_ray_origin`]
//! applies, so rays leaving a surface never re-hit it.

use glam::{Affine3A, DAffine3, DMat3, DVec3, Mat3A, Vec2, Vec3, Vec3A};

use crate::RenderError;
use crate::geometry::{Aabb, Ray, SurfaceHit, gamma};
use crate::mesh::TriangleMesh;

/// A point sampled on a shape's surface.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct AreaSample {
    /// The point, world space.
    pub p: Vec3,
    /// Unit geometric normal at `p`, towards the outside (after `flip_normals`).
    pub n: Vec3,
    /// Density with respect to surface area (world space).
    pub pdf_area: f32,
}

#[derive(Clone, Copy, Debug, PartialEq, Eq)]
enum AnalyticKind {
    Sphere,
    Rectangle,
    Disk,
    Cuboid,
}

#[derive(Clone, Debug)]
struct Analytic {
    kind: AnalyticKind,
    to_world: DAffine3,
    to_object: DAffine3,
    /// Inverse transpose of the linear part (object normals to world normals).
    normal_matrix: DMat3,
    /// |linear part| (element-wise) and |translation|, for the f64 error bound.
    abs_linear: DMat3,
    abs_translation: DVec3,
    /// Sphere: whether the transform is a similarity (uniform area sampling is then direct).
    similarity: bool,
    /// Sphere under a non-similarity: a bound on |L⁻ᵀ n| for rejection sampling.
    jacobian_bound: f64,
    /// Cuboid: cumulative areas of the six faces (−x, +x, −y, +y, −z, +z), normalised.
    face_cdf: [f64; 6],
}

#[derive(Clone, Debug)]
struct MeshData {
    positions: Vec<Vec3>,
    normals: Option<Vec<Vec3>>,
    uvs: Option<Vec<Vec2>>,
    /// Non-degenerate triangles only.
    indices: Vec<[u32; 3]>,
    /// Negate the winding normal (transform swaps handedness).
    mirror: bool,
    /// Cumulative triangle areas, normalised to end at 1.
    area_cdf: Vec<f32>,
    degenerate: usize,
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

fn check_transform(what: &str, m: &Affine3A) -> Result<(), RenderError> {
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

fn unit_sphere_dir(u: f64, v: f64) -> DVec3 {
    let z = 1.0 - 2.0 * u;
    let r = (1.0 - z * z).max(0.0).sqrt();
    let phi = 2.0 * std::f64::consts::PI * v;
    DVec3::new(r * phi.cos(), r * phi.sin(), z)
}

impl Shape {
    fn analytic(kind: AnalyticKind, what: &str, to_world: Affine3A) -> Result<Shape, RenderError> {
        check_transform(what, &to_world)?;
        let tw = to_world.as_daffine3();
        let to_object = tw.inverse();
        let l = tw.matrix3;
        let normal_matrix = l.inverse().transpose();
        let abs_linear = DMat3::from_cols(l.x_axis.abs(), l.y_axis.abs(), l.z_axis.abs());
        let det_abs = l.determinant().abs();
        let (cx, cy, cz) = (l.x_axis, l.y_axis, l.z_axis);
        let mut a = Analytic {
            kind,
            to_world: tw,
            to_object,
            normal_matrix,
            abs_linear,
            abs_translation: tw.translation.abs(),
            similarity: true,
            jacobian_bound: 0.0,
            face_cdf: [0.0; 6],
        };
        let area = match kind {
            AnalyticKind::Sphere => {
                let (lx, ly, lz) = (cx.length(), cy.length(), cz.length());
                let tol = 1e-6 * lx.max(ly).max(lz);
                let orth = cx.dot(cy).abs() <= tol * lx.max(ly)
                    && cy.dot(cz).abs() <= tol * ly.max(lz)
                    && cz.dot(cx).abs() <= tol * lz.max(lx);
                a.similarity = orth && (lx - ly).abs() <= tol && (ly - lz).abs() <= tol;
                if a.similarity {
                    let r2 = det_abs.powf(2.0 / 3.0);
                    4.0 * std::f64::consts::PI * r2
                } else {
                    // |L⁻ᵀ n| ≤ ‖L⁻ᵀ‖_F for unit n.
                    let nm = normal_matrix;
                    a.jacobian_bound = (nm.x_axis.length_squared()
                        + nm.y_axis.length_squared()
                        + nm.z_axis.length_squared())
                    .sqrt();
                    // Area = ∫ |det L| |L⁻ᵀ n| dω over the unit sphere; midpoint rule in (z, φ),
                    // smooth and periodic integrand: relative error ~1e-6.
                    let (nz, nphi) = (512usize, 512usize);
                    let mut sum = 0.0;
                    for i in 0..nz {
                        for j in 0..nphi {
                            let n = unit_sphere_dir(
                                (i as f64 + 0.5) / nz as f64,
                                (j as f64 + 0.5) / nphi as f64,
                            );
                            sum += (nm * n).length();
                        }
                    }
                    det_abs * sum * 4.0 * std::f64::consts::PI / (nz * nphi) as f64
                }
            }
            AnalyticKind::Rectangle => 4.0 * cx.cross(cy).length(),
            AnalyticKind::Disk => std::f64::consts::PI * cx.cross(cy).length(),
            AnalyticKind::Cuboid => {
                let fx = 4.0 * cy.cross(cz).length();
                let fy = 4.0 * cz.cross(cx).length();
                let fz = 4.0 * cx.cross(cy).length();
                let faces = [fx, fx, fy, fy, fz, fz];
                let total: f64 = faces.iter().sum();
                let mut acc = 0.0;
                for (k, f) in faces.iter().enumerate() {
                    acc += f / total;
                    a.face_cdf[k] = acc;
                }
                a.face_cdf[5] = 1.0;
                total
            }
        };
        if !(area > 0.0 && area.is_finite() && (area as f32).is_finite() && area as f32 > 0.0) {
            return Err(RenderError::invalid(
                format!("{what} area"),
                area,
                "a positive, finite surface area",
            ));
        }
        let corners: Vec<Vec3> = (0..8)
            .map(|k| {
                let c = DVec3::new(
                    if k & 1 == 0 { -1.0 } else { 1.0 },
                    if k & 2 == 0 { -1.0 } else { 1.0 },
                    if matches!(kind, AnalyticKind::Rectangle | AnalyticKind::Disk) {
                        0.0
                    } else if k & 4 == 0 {
                        -1.0
                    } else {
                        1.0
                    },
                );
                tw.transform_point3(c).as_vec3()
            })
            .collect();
        let b = Aabb::from_points(corners);
        // Pad by the rounding of the corners to f32.
        let pad = (b.min.abs().max(b.max.abs())) * gamma(2);
        let bounds = Aabb {
            min: b.min - pad,
            max: b.max + pad,
        };
        Ok(Shape {
            kind: Kind::Analytic(Box::new(a)),
            flip: false,
            area: area as f32,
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

    /// Mitsuba's `cube`: the cube [-1,1]³ with outward normals, under `to_world`.
    pub fn cuboid(to_world: Affine3A) -> Result<Shape, RenderError> {
        Shape::analytic(AnalyticKind::Cuboid, "cuboid", to_world)
    }

    /// A triangle mesh under `to_world`. Vertices are transformed to world space here; triangles of
    /// zero area there are dropped and counted ([`Shape::degenerate_triangles`]). A mesh with no
    /// non-degenerate triangle is an error.
    pub fn mesh(mesh: TriangleMesh, to_world: Affine3A) -> Result<Shape, RenderError> {
        check_transform("mesh", &to_world)?;
        let TriangleMesh {
            positions,
            normals,
            uvs,
            indices,
        } = TriangleMesh::new(mesh.positions, mesh.normals, mesh.uvs, mesh.indices)?;
        let positions: Vec<Vec3> = positions
            .into_iter()
            .map(|p| to_world.transform_point3(p))
            .collect();
        if let Some(i) = positions.iter().position(|p| !p.is_finite()) {
            return Err(RenderError::invalid(
                format!("mesh vertex {i} in world space"),
                positions[i],
                "finite values (the transform overflows)",
            ));
        }
        let nm = to_world.matrix3.inverse().transpose();
        let normals = normals.map(|ns| {
            ns.into_iter()
                .map(|n| (nm * n).normalize_or_zero())
                .collect::<Vec<_>>()
        });
        let mirror = to_world.matrix3.determinant() < 0.0;
        let mut kept = Vec::with_capacity(indices.len());
        let mut areas = Vec::with_capacity(indices.len());
        let mut degenerate = 0;
        for tri in indices {
            let [p0, p1, p2] = tri.map(|i| positions[i as usize]);
            let a = 0.5 * (p1 - p0).cross(p2 - p0).length();
            if a > 0.0 && a.is_finite() {
                kept.push(tri);
                areas.push(a as f64);
            } else {
                degenerate += 1;
            }
        }
        if kept.is_empty() {
            return Err(RenderError::invalid(
                "mesh",
                format!("{degenerate} degenerate triangles"),
                "at least one triangle of non-zero area",
            ));
        }
        let total: f64 = areas.iter().sum();
        let mut acc = 0.0;
        let mut area_cdf: Vec<f32> = areas
            .iter()
            .map(|a| {
                acc += a;
                (acc / total) as f32
            })
            .collect();
        if let Some(last) = area_cdf.last_mut() {
            *last = 1.0;
        }
        let bounds = Aabb::from_points(kept.iter().flat_map(|t| t.map(|i| positions[i as usize])));
        Ok(Shape {
            kind: Kind::Mesh(Box::new(MeshData {
                positions,
                normals,
                uvs,
                indices: kept,
                mirror,
                area_cdf,
                degenerate,
            })),
            flip: false,
            area: total as f32,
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
    pub fn as_sphere(&self) -> Option<(Vec3, f32)> {
        match &self.kind {
            Kind::Analytic(a) if a.kind == AnalyticKind::Sphere && a.similarity && !self.flip => {
                Some((
                    a.to_world.translation.as_vec3(),
                    a.to_world.matrix3.x_axis.length() as f32,
                ))
            }
            _ => None,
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
    pub fn area(&self) -> f32 {
        self.area
    }

    /// Density of [`Shape::sample_area`] with respect to area: `1 / area()` (sampling is uniform).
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
    pub fn sample_area(&self, u: Vec3) -> AreaSample {
        let u = u.clamp(Vec3::ZERO, Vec3::splat(1.0 - f32::EPSILON / 2.0));
        let (p, n) = match &self.kind {
            Kind::Mesh(m) => {
                let i = m
                    .area_cdf
                    .partition_point(|&c| c <= u.z)
                    .min(m.indices.len() - 1);
                let [p0, p1, p2] = m.indices[i].map(|v| m.positions[v as usize]);
                // u.z picks the triangle, (u.x, u.y) the point in it.
                let su = u.x.sqrt();
                let (b1, b2) = (u.y * su, 1.0 - su);
                let b0 = 1.0 - b1 - b2;
                let p = b0 * p0 + b1 * p1 + b2 * p2;
                let mut n = (p1 - p0).cross(p2 - p0).normalize();
                if m.mirror {
                    n = -n;
                }
                (p, n)
            }
            Kind::Analytic(a) => {
                let (po, no) = a.sample_object(u);
                (
                    a.to_world.transform_point3(po).as_vec3(),
                    (a.normal_matrix * no).normalize().as_vec3(),
                )
            }
        };
        AreaSample {
            p,
            n: if self.flip { -n } else { n },
            pdf_area: self.pdf_area(),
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
    pub fn hit_analytic(&self, ray: &Ray, t_max: f32, shape: u32, prim: u32) -> Option<SurfaceHit> {
        let Kind::Analytic(a) = &self.kind else {
            return None;
        };
        let h = a.intersect(ray, t_max)?;
        let p64 = a.to_world.transform_point3(h.p_obj);
        let p = p64.as_vec3();
        let f64_err = (a.abs_linear * h.p_obj.abs() + a.abs_translation) * (2f64).powi(-46);
        // |fl(p) − p| ≤ u |p| ≤ γ(1) |fl(p)| per component, plus the f64 arithmetic.
        let p_error = p.abs() * gamma(1) + f64_err.as_vec3();
        let mut ng = (a.normal_matrix * h.n_obj).normalize().as_vec3();
        if self.flip {
            ng = -ng;
        }
        Some(SurfaceHit {
            t: h.t as f32,
            p,
            p_error,
            ng,
            ns: ng,
            uv: h.uv,
            shape,
            prim,
        })
    }

    /// Full hit record for triangle `local` of a mesh, whose world-space vertices are `verts` (as
    /// given by [`Shape::triangle`]), from the distance and barycentrics of [`intersect_triangle`].
    #[allow(clippy::too_many_arguments)]
    pub fn hit_triangle(
        &self,
        local: usize,
        verts: &[Vec3; 3],
        t: f32,
        b: [f32; 3],
        shape: u32,
        prim: u32,
    ) -> Option<SurfaceHit> {
        let Kind::Mesh(m) = &self.kind else {
            return None;
        };
        let [p0, p1, p2] = *verts;
        let p = b[0] * p0 + b[1] * p1 + b[2] * p2;
        // pbrt-v4 (6.8.5): barycentric reconstruction error.
        let p_error = ((b[0] * p0).abs() + (b[1] * p1).abs() + (b[2] * p2).abs()) * gamma(7);
        let mut ng = (p1 - p0).cross(p2 - p0).normalize();
        if m.mirror {
            ng = -ng;
        }
        if self.flip {
            ng = -ng;
        }
        // Vertex attributes are only fetched when present (they cost cache misses).
        let idx = if m.normals.is_some() || m.uvs.is_some() {
            *m.indices.get(local)?
        } else {
            [0; 3]
        };
        let mut ns = match &m.normals {
            Some(n) => {
                let [n0, n1, n2] = idx.map(|v| n[v as usize]);
                let ns = (b[0] * n0 + b[1] * n1 + b[2] * n2).normalize_or_zero();
                if ns == Vec3::ZERO { ng } else { ns }
            }
            None => ng,
        };
        if ns.dot(ng) < 0.0 {
            ns = -ns;
        }
        let uv = match &m.uvs {
            Some(uv) => {
                let [a, bb, c] = idx.map(|v| uv[v as usize]);
                b[0] * a + b[1] * bb + b[2] * c
            }
            None => Vec2::new(b[1], b[2]),
        };
        Some(SurfaceHit {
            t,
            p,
            p_error,
            ng,
            ns,
            uv,
            shape,
            prim,
        })
    }
}

struct ObjectHit {
    t: f64,
    p_obj: DVec3,
    n_obj: DVec3,
    uv: Vec2,
}

impl Analytic {
    /// The full object-space hit (point, normal, uv): for the closest hit only.
    #[inline]
    fn intersect(&self, ray: &Ray, t_max: f32) -> Option<ObjectHit> {
        self.intersect_impl::<true>(ray, t_max)
    }

    /// Only the distance: what BVH traversal needs for every candidate (no atan2/acos, no normal).
    #[inline]
    fn intersect_t(&self, ray: &Ray, t_max: f32) -> Option<f64> {
        self.intersect_impl::<false>(ray, t_max).map(|h| h.t)
    }

    /// The hit on a rectangle or disk at distance `t` and object-space point `p` (z = 0), or `None`
    /// outside the shape; only the distance unless `FULL`.
    #[inline]
    fn planar_hit<const FULL: bool>(&self, t: f64, p: DVec3) -> Option<ObjectHit> {
        if !FULL {
            let inside = if self.kind == AnalyticKind::Rectangle {
                p.x.abs() <= 1.0 && p.y.abs() <= 1.0
            } else {
                p.x * p.x + p.y * p.y <= 1.0
            };
            return inside.then_some(ObjectHit {
                t,
                p_obj: DVec3::ZERO,
                n_obj: DVec3::ZERO,
                uv: Vec2::ZERO,
            });
        }
        let uv = if self.kind == AnalyticKind::Rectangle {
            if p.x.abs() > 1.0 || p.y.abs() > 1.0 {
                return None;
            }
            Vec2::new(((p.x + 1.0) * 0.5) as f32, ((p.y + 1.0) * 0.5) as f32)
        } else {
            let r2 = p.x * p.x + p.y * p.y;
            if r2 > 1.0 {
                return None;
            }
            let mut phi = p.y.atan2(p.x);
            if phi < 0.0 {
                phi += 2.0 * std::f64::consts::PI;
            }
            Vec2::new(
                r2.sqrt() as f32,
                (phi / (2.0 * std::f64::consts::PI)) as f32,
            )
        };
        Some(ObjectHit {
            t,
            p_obj: p,
            n_obj: DVec3::Z,
            uv,
        })
    }

    #[inline]
    fn intersect_impl<const FULL: bool>(&self, ray: &Ray, t_max: f32) -> Option<ObjectHit> {
        let t_only = |t: f64| ObjectHit {
            t,
            p_obj: DVec3::ZERO,
            n_obj: DVec3::ZERO,
            uv: Vec2::ZERO,
        };
        // The sign test is exact in f64; the range test uses the f32 distance that is reported.
        let valid = |t: f64| t > 0.0 && (t as f32) < t_max;
        if matches!(self.kind, AnalyticKind::Rectangle | AnalyticKind::Disk) {
            // Planar shapes: the object-space z rows alone decide the distance, so transform those
            // first and the x, y rows only for rays that reach the plane in range. Each coordinate is
            // evaluated exactly as `DAffine3::transform_point3` / `transform_vector3` would.
            let m = &self.to_object.matrix3;
            let tr = self.to_object.translation;
            let (ro, rd) = (ray.o.as_dvec3(), ray.d.as_dvec3());
            let dz = m.x_axis.z * rd.x + m.y_axis.z * rd.y + m.z_axis.z * rd.z;
            if dz == 0.0 {
                return None;
            }
            let oz = m.x_axis.z * ro.x + m.y_axis.z * ro.y + m.z_axis.z * ro.z + tr.z;
            let t = -oz / dz;
            if !valid(t) {
                return None;
            }
            let ox = m.x_axis.x * ro.x + m.y_axis.x * ro.y + m.z_axis.x * ro.z + tr.x;
            let oy = m.x_axis.y * ro.x + m.y_axis.y * ro.y + m.z_axis.y * ro.z + tr.y;
            let dx = m.x_axis.x * rd.x + m.y_axis.x * rd.y + m.z_axis.x * rd.z;
            let dy = m.x_axis.y * rd.x + m.y_axis.y * rd.y + m.z_axis.y * rd.z;
            return self.planar_hit::<FULL>(t, DVec3::new(ox + t * dx, oy + t * dy, 0.0));
        }
        let o = self.to_object.transform_point3(ray.o.as_dvec3());
        let d = self.to_object.transform_vector3(ray.d.as_dvec3());
        match self.kind {
            AnalyticKind::Sphere => {
                let a = d.length_squared();
                let b = o.dot(d);
                let c = o.length_squared() - 1.0;
                // b² − ac = a (1 − |v|²) with v = o − (b/a) d (pbrt-v4's accurate discriminant).
                let v = (o - (b / a) * d).length();
                let disc = a * (1.0 - v) * (1.0 + v);
                if disc < 0.0 || a == 0.0 {
                    return None;
                }
                let root = disc.sqrt();
                let q = -(b + root.copysign(b));
                let (mut t0, mut t1) = (q / a, if q != 0.0 { c / q } else { q / a });
                if t0 > t1 {
                    std::mem::swap(&mut t0, &mut t1);
                }
                let t = if valid(t0) {
                    t0
                } else if valid(t1) {
                    t1
                } else {
                    return None;
                };
                if !FULL {
                    return Some(t_only(t));
                }
                let p = o + t * d;
                let len = p.length();
                if len == 0.0 {
                    return None;
                }
                let p = p / len;
                let mut phi = p.y.atan2(p.x);
                if phi < 0.0 {
                    phi += 2.0 * std::f64::consts::PI;
                }
                let theta = p.z.clamp(-1.0, 1.0).acos();
                Some(ObjectHit {
                    t,
                    p_obj: p,
                    n_obj: p,
                    uv: Vec2::new(
                        (phi / (2.0 * std::f64::consts::PI)) as f32,
                        (theta / std::f64::consts::PI) as f32,
                    ),
                })
            }
            // Planar shapes returned above.
            AnalyticKind::Rectangle | AnalyticKind::Disk => None,
            AnalyticKind::Cuboid => {
                let (mut t0, mut t1) = (f64::NEG_INFINITY, f64::INFINITY);
                let (mut a0, mut a1) = (0usize, 0usize);
                for k in 0..3 {
                    if d[k] == 0.0 {
                        if o[k].abs() > 1.0 {
                            return None;
                        }
                        continue;
                    }
                    let inv = 1.0 / d[k];
                    let (mut near, mut far) = ((-1.0 - o[k]) * inv, (1.0 - o[k]) * inv);
                    if near > far {
                        std::mem::swap(&mut near, &mut far);
                    }
                    if near > t0 {
                        t0 = near;
                        a0 = k;
                    }
                    if far < t1 {
                        t1 = far;
                        a1 = k;
                    }
                }
                if t0 > t1 {
                    return None;
                }
                let (t, axis, sign) = if valid(t0) {
                    (t0, a0, -d[a0].signum())
                } else if valid(t1) {
                    (t1, a1, d[a1].signum())
                } else {
                    return None;
                };
                if !FULL {
                    return Some(t_only(t));
                }
                let mut p = (o + t * d).clamp(DVec3::splat(-1.0), DVec3::splat(1.0));
                p[axis] = sign;
                let mut n = DVec3::ZERO;
                n[axis] = sign;
                let (i, j) = ((axis + 1) % 3, (axis + 2) % 3);
                Some(ObjectHit {
                    t,
                    p_obj: p,
                    n_obj: n,
                    uv: Vec2::new(((p[i] + 1.0) * 0.5) as f32, ((p[j] + 1.0) * 0.5) as f32),
                })
            }
        }
    }

    /// A point and normal in object space whose world image is uniform by world area.
    fn sample_object(&self, u: Vec3) -> (DVec3, DVec3) {
        let u = u.as_dvec3();
        match self.kind {
            AnalyticKind::Sphere => {
                let mut n = unit_sphere_dir(u.x, u.y);
                if !self.similarity {
                    // Rejection against the area scale factor J(n) = |det L| |L⁻ᵀ n|; extra
                    // numbers from a SplitMix64 stream seeded by u (deterministic per sample).
                    let mut state = (u.x.to_bits()
                        ^ u.y.to_bits().rotate_left(21)
                        ^ u.z.to_bits().rotate_left(42))
                    .wrapping_add(0x9E37_79B9_7F4A_7C15);
                    let mut next = || {
                        state = state.wrapping_add(0x9E37_79B9_7F4A_7C15);
                        let mut z = state;
                        z = (z ^ (z >> 30)).wrapping_mul(0xBF58_476D_1CE4_E5B9);
                        z = (z ^ (z >> 27)).wrapping_mul(0x94D0_49BB_1331_11EB);
                        ((z ^ (z >> 31)) >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
                    };
                    let mut accept = u.z;
                    for _ in 0..256 {
                        if accept * self.jacobian_bound <= (self.normal_matrix * n).length() {
                            break;
                        }
                        n = unit_sphere_dir(next(), next());
                        accept = next();
                    }
                }
                (n, n)
            }
            AnalyticKind::Rectangle => {
                (DVec3::new(2.0 * u.x - 1.0, 2.0 * u.y - 1.0, 0.0), DVec3::Z)
            }
            AnalyticKind::Disk => {
                let r = u.x.sqrt();
                let phi = 2.0 * std::f64::consts::PI * u.y;
                (DVec3::new(r * phi.cos(), r * phi.sin(), 0.0), DVec3::Z)
            }
            AnalyticKind::Cuboid => {
                // u.z picks the face, (u.x, u.y) the point: a stratified 2-D sample stays stratified.
                let face = self.face_cdf.partition_point(|&c| c <= u.z).min(5);
                let axis = face / 2;
                let sign = if face % 2 == 0 { -1.0 } else { 1.0 };
                let mut p = DVec3::ZERO;
                p[axis] = sign;
                p[(axis + 1) % 3] = 2.0 * u.x - 1.0;
                p[(axis + 2) % 3] = 2.0 * u.y - 1.0;
                let mut n = DVec3::ZERO;
                n[axis] = sign;
                (p, n)
            }
        }
    }
}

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
