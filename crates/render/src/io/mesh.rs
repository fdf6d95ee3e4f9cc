//! Mesh files: OBJ (through `tobj`) and PLY (through `ply-rs-bw`) into [`TriangleMesh`].
//!
//! Loading never panics on malformed files: every failure is a [`RenderError::Mesh`] naming the file
//! and, where the parser knows it, the line or element.

use std::io::{BufRead, BufReader, Read};
use std::path::{Path, PathBuf};

use glam::{Vec2, Vec3};
use ply_rs_bw::parser::Parser;
use ply_rs_bw::ply::DefaultElement;

use crate::RenderError;
use crate::shape::TriangleMesh;

impl TriangleMesh {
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

/// A mesh file's size, read without loading it (for memory estimates before loading).
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub struct MeshFileSize {
    /// Vertices (positions) in the file.
    pub vertices: u64,
    /// Triangles after polygons are triangulated as fans (for PLY: one per face, as the face sizes
    /// are only known by reading the faces).
    pub triangles: u64,
}

/// Counts a mesh file's vertices and triangles without building it: OBJ by one pass over its lines
/// (`v` lines; each `f` line of n vertices gives n − 2 triangles), PLY from its header's `element
/// vertex` and `element face` counts.
pub fn mesh_file_size(path: &Path) -> Result<MeshFileSize, RenderError> {
    let ext = path
        .extension()
        .and_then(|e| e.to_str())
        .map(str::to_ascii_lowercase);
    let reader = BufReader::new(open(path)?);
    let mut size = MeshFileSize::default();
    match ext.as_deref() {
        Some("obj") => {
            for line in reader.split(b'\n') {
                let line = line.map_err(|e| mesh_err(path, e.to_string()))?;
                let mut words = line
                    .split(|b| b.is_ascii_whitespace())
                    .filter(|w| !w.is_empty());
                match words.next() {
                    Some(b"v") => size.vertices += 1,
                    Some(b"f") => size.triangles += (words.count() as u64).saturating_sub(2),
                    _ => {}
                }
            }
        }
        Some("ply") => {
            for line in reader.split(b'\n').take(10_000) {
                let line = line.map_err(|e| mesh_err(path, e.to_string()))?;
                let text = String::from_utf8_lossy(&line);
                let words: Vec<&str> = text.split_whitespace().collect();
                match words.as_slice() {
                    ["element", "vertex", n] => size.vertices = n.parse().unwrap_or(0),
                    ["element", "face", n] => size.triangles = n.parse().unwrap_or(0),
                    ["end_header"] => break,
                    _ => {}
                }
            }
        }
        _ => {
            return Err(mesh_err(
                path,
                "unknown mesh format (expected .obj or .ply)",
            ));
        }
    }
    Ok(size)
}
