//! Indexed triangle meshes: validation, OBJ loading (through `tobj`), PLY loading (through
//! `ply-rs-bw`) and generators for tests and benchmarks (icosphere, terrain).
//!
//! Loading never panics on malformed files: every failure is a [`RenderError::Mesh`] naming the file
//! and, where the parser knows it, the line or element.

use std::collections::HashMap;
use std::io::{BufRead, BufReader, Read};
use std::path::{Path, PathBuf};

use glam::{Vec2, Vec3};
use ply_rs_bw::parser::Parser;
use ply_rs_bw::ply::DefaultElement;

use crate::RenderError;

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

    /// Load a mesh by file extension: `.obj` or `.ply` (case-insensitive).
    pub fn load(path: impl AsRef<Path>) -> Result<Self, RenderError> {
        let path = path.as_ref();
        let ext = path
            .extension()
            .and_then(|e| e.to_str())
            .map(str::to_ascii_lowercase);
        match ext.as_deref() {
            Some("obj") => Self::load_obj(path),
            Some("ply") => Self::load_ply(path),
            _ => Err(mesh_err(
                path,
                "unknown mesh format (expected .obj or .ply)",
            )),
        }
    }

    /// Load a Wavefront OBJ file (all objects merged; polygons triangulated; materials ignored).
    pub fn load_obj(path: impl AsRef<Path>) -> Result<Self, RenderError> {
        let path = path.as_ref();
        let file = open(path)?;
        let mut reader = LineCounter {
            inner: BufReader::new(file),
            newlines: 0,
            at_line_start: true,
        };
        let options = tobj::LoadOptions {
            single_index: true,
            triangulate: true,
            ignore_points: true,
            ignore_lines: true,
        };
        let (models, _materials) = tobj::load_obj_buf(&mut reader, &options, |_| {
            // Materials belong to the scene description, not to the mesh.
            Ok((Vec::new(), Default::default()))
        })
        .map_err(|e| mesh_err(path, format!("line {}: {e}", reader.line())))?;

        let mut positions = Vec::new();
        let mut normals = Vec::new();
        let mut uvs = Vec::new();
        let mut indices = Vec::new();
        let mut all_normals = true;
        let mut all_uvs = true;
        for model in &models {
            let m = &model.mesh;
            let base = positions.len() as u32;
            let nv = m.positions.len() / 3;
            positions.extend(
                m.positions
                    .chunks_exact(3)
                    .map(|c| Vec3::new(c[0], c[1], c[2])),
            );
            if m.normals.len() == 3 * nv {
                normals.extend(
                    m.normals
                        .chunks_exact(3)
                        .map(|c| Vec3::new(c[0], c[1], c[2])),
                );
            } else {
                all_normals = false;
            }
            if m.texcoords.len() == 2 * nv {
                uvs.extend(m.texcoords.chunks_exact(2).map(|c| Vec2::new(c[0], c[1])));
            } else {
                all_uvs = false;
            }
            if m.indices.len() % 3 != 0 {
                return Err(mesh_err(
                    path,
                    format!("object '{}': face list is not triangles", model.name),
                ));
            }
            for c in m.indices.chunks_exact(3) {
                let tri = [c[0], c[1], c[2]].map(|i| base.wrapping_add(i));
                indices.push(tri);
            }
        }
        if positions.is_empty() {
            return Err(mesh_err(path, "no vertices"));
        }
        // Degenerate zero normals (e.g. "vn 0 0 0") are dropped instead of failing the whole file.
        let normals =
            (all_normals && normals.iter().all(|n| n.length_squared() > 0.0)).then_some(normals);
        let uvs = all_uvs.then_some(uvs);
        TriangleMesh::new(positions, normals, uvs, indices)
            .map_err(|e| mesh_err(path, e.to_string()))
    }

    /// Load a PLY file (ASCII or binary): vertex `x y z`, optional `nx ny nz` and `u v` / `s t` /
    /// `texture_u texture_v` / `texture_s texture_t`; faces from `vertex_indices` or `vertex_index`,
    /// polygons triangulated as fans.
    pub fn load_ply(path: impl AsRef<Path>) -> Result<Self, RenderError> {
        let path = path.as_ref();
        let mut file = open(path)?;
        let parser = Parser::<DefaultElement>::new();
        let ply = parser
            .read_ply(&mut file)
            .map_err(|e| mesh_err(path, e.to_string()))?;
        let Some(vertices) = ply.payload.get("vertex") else {
            return Err(mesh_err(path, "no 'vertex' element"));
        };
        let scalar =
            |el: &DefaultElement, i: usize, key: &str| -> Result<Option<f32>, RenderError> {
                match el.get(key) {
                    None => Ok(None),
                    Some(p) => p.to_f32_lossy().map(Some).ok_or_else(|| {
                        mesh_err(path, format!("vertex {i}: property '{key}' is a list"))
                    }),
                }
            };
        let get3 =
            |el: &DefaultElement, i: usize, k: [&str; 3]| -> Result<Option<Vec3>, RenderError> {
                match (
                    scalar(el, i, k[0])?,
                    scalar(el, i, k[1])?,
                    scalar(el, i, k[2])?,
                ) {
                    (Some(x), Some(y), Some(z)) => Ok(Some(Vec3::new(x, y, z))),
                    (None, None, None) => Ok(None),
                    _ => Err(mesh_err(
                        path,
                        format!("vertex {i}: incomplete {}/{}/{}", k[0], k[1], k[2]),
                    )),
                }
            };
        const UV_NAMES: [[&str; 2]; 4] = [
            ["u", "v"],
            ["s", "t"],
            ["texture_u", "texture_v"],
            ["texture_s", "texture_t"],
        ];
        let mut positions = Vec::with_capacity(vertices.len());
        let mut normals = Vec::with_capacity(vertices.len());
        let mut uvs = Vec::with_capacity(vertices.len());
        for (i, el) in vertices.iter().enumerate() {
            let p = get3(el, i, ["x", "y", "z"])?
                .ok_or_else(|| mesh_err(path, format!("vertex {i}: missing x/y/z")))?;
            positions.push(p);
            if let Some(n) = get3(el, i, ["nx", "ny", "nz"])? {
                normals.push(n);
            }
            for [a, b] in UV_NAMES {
                if let (Some(u), Some(v)) = (scalar(el, i, a)?, scalar(el, i, b)?) {
                    uvs.push(Vec2::new(u, v));
                    break;
                }
            }
        }
        let mut indices = Vec::new();
        if let Some(faces) = ply.payload.get("face") {
            for (f, el) in faces.iter().enumerate() {
                let list = el
                    .get("vertex_indices")
                    .or_else(|| el.get("vertex_index"))
                    .ok_or_else(|| {
                        mesh_err(path, format!("face {f}: no vertex_indices/vertex_index"))
                    })?;
                let idx = list.to_u32_list().ok_or_else(|| {
                    mesh_err(
                        path,
                        format!("face {f}: indices are not a non-negative integer list"),
                    )
                })?;
                if idx.len() < 3 {
                    return Err(mesh_err(path, format!("face {f}: fewer than 3 vertices")));
                }
                for k in 1..idx.len() - 1 {
                    indices.push([idx[0], idx[k], idx[k + 1]]);
                }
            }
        }
        if positions.is_empty() {
            return Err(mesh_err(path, "no vertices"));
        }
        let n = positions.len();
        let normals = (normals.len() == n && normals.iter().all(|v| v.length_squared() > 0.0))
            .then_some(normals);
        let uvs = (uvs.len() == n).then_some(uvs);
        TriangleMesh::new(positions, normals, uvs, indices)
            .map_err(|e| mesh_err(path, e.to_string()))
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

fn mesh_err(path: &Path, message: impl Into<String>) -> RenderError {
    RenderError::Mesh {
        path: PathBuf::from(path),
        message: message.into(),
    }
}

fn open(path: &Path) -> Result<std::fs::File, RenderError> {
    std::fs::File::open(path).map_err(|source| RenderError::Io {
        path: path.to_path_buf(),
        source,
    })
}

/// A `BufRead` that counts the newlines consumed, so parse errors can name the line.
struct LineCounter<R> {
    inner: R,
    newlines: usize,
    at_line_start: bool,
}

impl<R> LineCounter<R> {
    /// 1-based number of the line read last (the one a parse error is about).
    fn line(&self) -> usize {
        if self.at_line_start {
            self.newlines.max(1)
        } else {
            self.newlines + 1
        }
    }

    fn count(&mut self, bytes: &[u8]) {
        if let Some(&last) = bytes.last() {
            self.newlines += bytes.iter().filter(|&&b| b == b'\n').count();
            self.at_line_start = last == b'\n';
        }
    }
}

impl<R: BufRead> Read for LineCounter<R> {
    fn read(&mut self, buf: &mut [u8]) -> std::io::Result<usize> {
        let n = self.inner.read(buf)?;
        self.count(&buf[..n]);
        Ok(n)
    }
}

impl<R: BufRead> BufRead for LineCounter<R> {
    fn fill_buf(&mut self) -> std::io::Result<&[u8]> {
        self.inner.fill_buf()
    }

    fn consume(&mut self, amt: usize) {
        let mut newlines = 0;
        let mut last = None;
        if let Ok(buf) = self.inner.fill_buf() {
            let buf = &buf[..amt.min(buf.len())];
            newlines = buf.iter().filter(|&&b| b == b'\n').count();
            last = buf.last().copied();
        }
        if let Some(last) = last {
            self.newlines += newlines;
            self.at_line_start = last == b'\n';
        }
        self.inner.consume(amt);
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
