//! Triangle meshes: the indexed object-space [`TriangleMesh`] (validated; generators for tests and
//! benchmarks), and its world-space form inside a [`super::Shape`]. File parsing lives in `crate::io`.

use std::collections::HashMap;

use glam::{Affine3A, Vec2, Vec3};

use super::check_transform;
use crate::RenderError;
use crate::core::{Aabb, Frame, SurfaceHit, gamma};

/// An indexed triangle mesh in object space.
#[derive(Clone, Debug, Default, PartialEq)]
pub struct TriangleMesh {
    /// Vertex positions.
    pub positions: Vec<Vec3>,
    /// Optional per-vertex normals (same length as `positions`).
    pub normals: Option<Vec<Vec3>>,
    /// Optional per-vertex texture coordinates (same length as `positions`).
    pub uvs: Option<Vec<Vec2>>,
    /// Triangles as vertex indices; counter-clockwise winding is the front (outside).
    pub indices: Vec<[u32; 3]>,
}

fn invalid(what: String, found: impl ToString, expected: &str) -> RenderError {
    RenderError::invalid(what, found, expected)
}

impl TriangleMesh {
    /// A validated mesh: attribute arrays as long as `positions`, every index in range, finite
    /// positions and normals, non-zero normals. Errors name the offending element.
    pub fn new(
        positions: Vec<Vec3>,
        normals: Option<Vec<Vec3>>,
        uvs: Option<Vec<Vec2>>,
        indices: Vec<[u32; 3]>,
    ) -> Result<Self, RenderError> {
        for (i, p) in positions.iter().enumerate() {
            if !p.is_finite() {
                return Err(invalid(
                    format!("mesh vertex {i} position"),
                    p,
                    "finite values",
                ));
            }
        }
        if let Some(n) = &normals {
            if n.len() != positions.len() {
                return Err(invalid(
                    "mesh normal count".into(),
                    n.len(),
                    &format!("one per vertex ({})", positions.len()),
                ));
            }
            for (i, v) in n.iter().enumerate() {
                if !v.is_finite() || v.length_squared() == 0.0 {
                    return Err(invalid(
                        format!("mesh vertex {i} normal"),
                        v,
                        "finite, non-zero",
                    ));
                }
            }
        }
        if let Some(uv) = &uvs {
            if uv.len() != positions.len() {
                return Err(invalid(
                    "mesh uv count".into(),
                    uv.len(),
                    &format!("one per vertex ({})", positions.len()),
                ));
            }
            for (i, v) in uv.iter().enumerate() {
                if !v.is_finite() {
                    return Err(invalid(format!("mesh vertex {i} uv"), v, "finite values"));
                }
            }
        }
        let n = positions.len();
        for (f, tri) in indices.iter().enumerate() {
            for &v in tri {
                if v as usize >= n {
                    return Err(invalid(
                        format!("mesh triangle {f} vertex index"),
                        v,
                        &format!("< vertex count {n}"),
                    ));
                }
            }
        }
        Ok(TriangleMesh {
            positions,
            normals,
            uvs,
            indices,
        })
    }

    /// Number of triangles.
    pub fn triangle_count(&self) -> usize {
        self.indices.len()
    }

    /// A subdivided icosahedron on the unit sphere: `20 · 4^subdivisions` triangles, vertex normals
    /// equal to positions, counter-clockwise seen from outside. `subdivisions` is capped at 10.
    pub fn icosphere(subdivisions: u32) -> Self {
        let t = (1.0 + 5.0f32.sqrt()) / 2.0;
        let mut positions: Vec<Vec3> = [
            [-1.0, t, 0.0],
            [1.0, t, 0.0],
            [-1.0, -t, 0.0],
            [1.0, -t, 0.0],
            [0.0, -1.0, t],
            [0.0, 1.0, t],
            [0.0, -1.0, -t],
            [0.0, 1.0, -t],
            [t, 0.0, -1.0],
            [t, 0.0, 1.0],
            [-t, 0.0, -1.0],
            [-t, 0.0, 1.0],
        ]
        .iter()
        .map(|&p| Vec3::from_array(p).normalize())
        .collect();
        let mut indices: Vec<[u32; 3]> = vec![
            [0, 11, 5],
            [0, 5, 1],
            [0, 1, 7],
            [0, 7, 10],
            [0, 10, 11],
            [1, 5, 9],
            [5, 11, 4],
            [11, 10, 2],
            [10, 7, 6],
            [7, 1, 8],
            [3, 9, 4],
            [3, 4, 2],
            [3, 2, 6],
            [3, 6, 8],
            [3, 8, 9],
            [4, 9, 5],
            [2, 4, 11],
            [6, 2, 10],
            [8, 6, 7],
            [9, 8, 1],
        ];
        for _ in 0..subdivisions.min(10) {
            let mut cache: HashMap<(u32, u32), u32> = HashMap::with_capacity(indices.len() * 2);
            let mut midpoint = |a: u32, b: u32, positions: &mut Vec<Vec3>| -> u32 {
                let key = (a.min(b), a.max(b));
                *cache.entry(key).or_insert_with(|| {
                    let m = (positions[a as usize] + positions[b as usize]).normalize();
                    positions.push(m);
                    positions.len() as u32 - 1
                })
            };
            let mut next = Vec::with_capacity(indices.len() * 4);
            for &[a, b, c] in &indices {
                let ab = midpoint(a, b, &mut positions);
                let bc = midpoint(b, c, &mut positions);
                let ca = midpoint(c, a, &mut positions);
                next.extend([[a, ab, ca], [b, bc, ab], [c, ca, bc], [ab, bc, ca]]);
            }
            indices = next;
        }
        TriangleMesh {
            normals: Some(positions.clone()),
            positions,
            uvs: None,
            indices,
        }
    }

    /// A height field over `[-1, 1]²` in the xy plane with `n × n` quads (`2 n²` triangles), a sum of
    /// sines as height, uv over `[0, 1]²` and no vertex normals; front faces +z.
    pub fn terrain(n: u32) -> Self {
        let n = n.max(1);
        let mut positions = Vec::with_capacity(((n + 1) * (n + 1)) as usize);
        let mut uvs = Vec::with_capacity(positions.capacity());
        for j in 0..=n {
            for i in 0..=n {
                let u = i as f32 / n as f32;
                let v = j as f32 / n as f32;
                let (x, y) = (2.0 * u - 1.0, 2.0 * v - 1.0);
                let h = 0.15 * (7.0 * x).sin() * (5.0 * y).cos()
                    + 0.05 * (23.0 * x + 17.0 * y).sin()
                    + 0.02 * (61.0 * x * y).cos();
                positions.push(Vec3::new(x, y, h));
                uvs.push(Vec2::new(u, v));
            }
        }
        let mut indices = Vec::with_capacity((2 * n * n) as usize);
        let w = n + 1;
        for j in 0..n {
            for i in 0..n {
                let a = j * w + i;
                let (b, c, d) = (a + 1, a + w, a + w + 1);
                indices.push([a, b, d]);
                indices.push([a, d, c]);
            }
        }
        TriangleMesh {
            positions,
            normals: None,
            uvs: Some(uvs),
            indices,
        }
    }
}

/// A mesh in world space, as a shape holds it.
#[derive(Clone, Debug)]
pub(super) struct MeshData {
    pub(super) positions: Vec<Vec3>,
    normals: Option<Vec<Vec3>>,
    uvs: Option<Vec<Vec2>>,
    /// Non-degenerate triangles only.
    pub(super) indices: Vec<[u32; 3]>,
    /// Negate the winding normal (transform swaps handedness).
    pub(super) mirror: bool,
    /// Cumulative triangle areas, normalised to end at 1.
    pub(super) area_cdf: Vec<f32>,
    pub(super) degenerate: usize,
}

impl MeshData {
    /// `mesh` mapped to world space by `to_world`: zero-area triangles dropped and counted, the area
    /// CDF for uniform sampling, the world bounds and total area.
    pub(super) fn new(
        mesh: TriangleMesh,
        to_world: Affine3A,
    ) -> Result<(MeshData, f32, Aabb), RenderError> {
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
        Ok((
            MeshData {
                positions,
                normals,
                uvs,
                indices: kept,
                mirror,
                area_cdf,
                degenerate,
            },
            total as f32,
            bounds,
        ))
    }

    /// A point uniform by area (`u.z` picks the triangle by the area CDF, `(u.x, u.y)` the point),
    /// its geometric normal and its uv (as [`MeshData::hit`] reports it).
    #[inline]
    pub(super) fn sample(&self, u: Vec3) -> (Vec3, Vec3, Vec2) {
        let i = self
            .area_cdf
            .partition_point(|&c| c <= u.z)
            .min(self.indices.len() - 1);
        let [p0, p1, p2] = self.indices[i].map(|v| self.positions[v as usize]);
        let su = u.x.sqrt();
        let (b1, b2) = (u.y * su, 1.0 - su);
        let b0 = 1.0 - b1 - b2;
        let p = b0 * p0 + b1 * p1 + b2 * p2;
        let mut n = (p1 - p0).cross(p2 - p0).normalize();
        if self.mirror {
            n = -n;
        }
        let uv = match &self.uvs {
            Some(uv) => {
                let [a, bb, c] = self.indices[i].map(|v| uv[v as usize]);
                b0 * a + b1 * bb + b2 * c
            }
            None => Vec2::new(b1, b2),
        };
        (p, n, uv)
    }

    /// The full hit record for triangle `local` with world-space vertices `verts`, from the distance and
    /// barycentrics of [`super::intersect_triangle`].
    #[allow(clippy::too_many_arguments)]
    #[inline]
    pub(super) fn hit(
        &self,
        local: usize,
        verts: &[Vec3; 3],
        t: f32,
        b: [f32; 3],
        flip: bool,
        shape: u32,
        prim: u32,
    ) -> Option<SurfaceHit> {
        let m = self;
        let [p0, p1, p2] = *verts;
        let p = b[0] * p0 + b[1] * p1 + b[2] * p2;
        // pbrt-v4 (6.8.5): barycentric reconstruction error.
        let p_error = ((b[0] * p0).abs() + (b[1] * p1).abs() + (b[2] * p2).abs()) * gamma(7);
        let mut ng = (p1 - p0).cross(p2 - p0).normalize();
        if m.mirror {
            ng = -ng;
        }
        if flip {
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
        // ∂p/∂u as Mitsuba 3 computes it: the first edge, or solved from the texture coordinates.
        let (dp0, dp1) = (p1 - p0, p2 - p0);
        // Without UVs (or with degenerate ones) Mitsuba 3.9.1 reports the two edges as ∂p/∂u, ∂p/∂v.
        let (uv, dpdu, dpdv) = match &m.uvs {
            Some(uv) => {
                let [a, bb, c] = idx.map(|v| uv[v as usize]);
                let (duv0, duv1) = (bb - a, c - a);
                let det = duv0.x * duv1.y - duv0.y * duv1.x;
                let (dpdu, dpdv) = if det != 0.0 {
                    (
                        (duv1.y * dp0 - duv0.y * dp1) / det,
                        (duv0.x * dp1 - duv1.x * dp0) / det,
                    )
                } else {
                    (dp0, dp1)
                };
                (b[0] * a + b[1] * bb + b[2] * c, dpdu, dpdv)
            }
            None => (Vec2::new(b[1], b[2]), dp0, dp1),
        };
        Some(SurfaceHit {
            t,
            p,
            p_error,
            ng,
            shading: Frame::from_normal_tangent(ns, dpdu),
            uv,
            dp_du: dpdu,
            dp_dv: dpdv,
            shape,
            prim,
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn icosphere_counts_and_winding() {
        let m = TriangleMesh::icosphere(2);
        assert_eq!(m.indices.len(), 20 * 16);
        assert_eq!(m.positions.len(), 10 * 16 + 2);
        for &[a, b, c] in &m.indices {
            let (p0, p1, p2) = (
                m.positions[a as usize],
                m.positions[b as usize],
                m.positions[c as usize],
            );
            assert!(
                (p1 - p0).cross(p2 - p0).dot(p0 + p1 + p2) > 0.0,
                "outward winding"
            );
        }
    }

    #[test]
    fn new_rejects_bad_index_and_normal() {
        let p = vec![Vec3::ZERO, Vec3::X, Vec3::Y];
        assert!(TriangleMesh::new(p.clone(), None, None, vec![[0, 1, 3]]).is_err());
        assert!(
            TriangleMesh::new(
                p.clone(),
                Some(vec![Vec3::Z, Vec3::ZERO, Vec3::Z]),
                None,
                vec![]
            )
            .is_err()
        );
        assert!(TriangleMesh::new(vec![Vec3::NAN], None, None, vec![]).is_err());
        assert!(TriangleMesh::new(p, None, None, vec![[0, 1, 2]]).is_ok());
    }
}
