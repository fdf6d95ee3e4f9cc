//! Ray casting against a triangle mesh (`snell_render::accel::triangles`) over flat numpy arrays. The
//! Python side (`snell.accel`) checks shapes, dtypes and values and passes contiguous `float32` and
//! `uint32` arrays; this side checks again (never a crash), releases the GIL and splits the rays across
//! rayon's threads (or none: `threads=1` runs on the calling thread).

use glam::Vec3;
use numpy::{PyArray1, PyReadonlyArray1};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use rayon::prelude::*;
use snell_render::accel::triangles::TriangleAccel;

/// Rays per rayon task.
const CHUNK: usize = 4096;

/// A mesh under the renderer's BVH (immutable; share it freely between threads).
#[pyclass(frozen, name = "AccelMesh", module = "snell._native")]
pub struct PyAccelMesh {
    accel: TriangleAccel,
}

fn vec3s(name: &str, a: &[f32]) -> PyResult<Vec<Vec3>> {
    if !a.len().is_multiple_of(3) {
        return Err(PyValueError::new_err(format!(
            "{name}: {} values are not whole 3-vectors",
            a.len()
        )));
    }
    Ok(a.chunks_exact(3)
        .map(|c| Vec3::new(c[0], c[1], c[2]))
        .collect())
}

/// Runs `f(ray index)` for `n` rays into `out`, on `threads` workers (None: rayon's global pool; 1:
/// this thread).
fn for_rays<T: Send>(
    n: usize,
    threads: Option<usize>,
    out: &mut [T],
    f: impl Fn(usize) -> T + Sync,
) -> PyResult<()> {
    let work = |out: &mut [T]| {
        out.par_chunks_mut(CHUNK)
            .enumerate()
            .for_each(|(c, chunk)| {
                for (k, o) in chunk.iter_mut().enumerate() {
                    *o = f(c * CHUNK + k);
                }
            })
    };
    debug_assert_eq!(out.len(), n);
    match threads {
        Some(0) => Err(PyValueError::new_err("threads must be at least 1")),
        Some(1) => {
            for (k, o) in out.iter_mut().enumerate() {
                *o = f(k);
            }
            Ok(())
        }
        Some(t) => {
            let pool = rayon::ThreadPoolBuilder::new()
                .num_threads(t)
                .build()
                .map_err(|e| PyValueError::new_err(format!("threads: {e}")))?;
            pool.install(|| work(out));
            Ok(())
        }
        None => {
            work(out);
            Ok(())
        }
    }
}

/// The rays' origins, directions and per-ray t_max (one value for all, or one per ray).
struct Rays {
    o: Vec<Vec3>,
    d: Vec<Vec3>,
    t_max: Vec<f32>,
}

impl Rays {
    fn new(origins: &[f32], directions: &[f32], t_max: &[f32]) -> PyResult<Rays> {
        let (o, d) = (vec3s("origins", origins)?, vec3s("directions", directions)?);
        if o.len() != d.len() {
            return Err(PyValueError::new_err(format!(
                "origins and directions: {} and {} rays",
                o.len(),
                d.len()
            )));
        }
        if t_max.len() != 1 && t_max.len() != o.len() {
            return Err(PyValueError::new_err(format!(
                "t_max: {} values for {} rays (expected one, or one per ray)",
                t_max.len(),
                o.len()
            )));
        }
        for (name, a) in [
            ("origins", origins),
            ("directions", directions),
            ("t_max", t_max),
        ] {
            if a.iter().any(|x| x.is_nan()) {
                return Err(PyValueError::new_err(format!(
                    "{name} must not contain NaN"
                )));
            }
        }
        Ok(Rays {
            o,
            d,
            t_max: t_max.to_vec(),
        })
    }

    fn t_max(&self, k: usize) -> f32 {
        if self.t_max.len() == 1 {
            self.t_max[0]
        } else {
            self.t_max[k]
        }
    }
}

/// The closest hit's (t, face, u, v) per ray: t = inf and face = -1 where the ray misses.
type HitArrays<'py> = (
    Bound<'py, PyArray1<f32>>,
    Bound<'py, PyArray1<i64>>,
    Bound<'py, PyArray1<f32>>,
    Bound<'py, PyArray1<f32>>,
);

#[pymethods]
impl PyAccelMesh {
    /// Builds the BVH over `faces` (flat uint32, 3 per face) of `vertices` (flat float32, 3 per vertex).
    #[new]
    fn new(
        py: Python<'_>,
        vertices: PyReadonlyArray1<'_, f32>,
        faces: PyReadonlyArray1<'_, u32>,
    ) -> PyResult<Self> {
        let v = vec3s("vertices", vertices.as_slice()?)?;
        let f = faces.as_slice()?;
        if !f.len().is_multiple_of(3) {
            return Err(PyValueError::new_err(format!(
                "faces: {} indices are not whole triangles",
                f.len()
            )));
        }
        let f: Vec<[u32; 3]> = f.chunks_exact(3).map(|c| [c[0], c[1], c[2]]).collect();
        let accel = py
            .detach(|| TriangleAccel::new(&v, &f))
            .map_err(|e| PyValueError::new_err(e.to_string()))?;
        Ok(PyAccelMesh { accel })
    }

    /// Number of faces.
    #[getter]
    fn face_count(&self) -> usize {
        self.accel.face_count()
    }

    /// Bytes of the acceleration structure.
    #[getter]
    fn memory_bytes(&self) -> usize {
        self.accel.memory_bytes()
    }

    /// The closest hit of each ray.
    #[pyo3(signature = (origins, directions, t_max, threads=None))]
    fn intersect<'py>(
        &self,
        py: Python<'py>,
        origins: PyReadonlyArray1<'py, f32>,
        directions: PyReadonlyArray1<'py, f32>,
        t_max: PyReadonlyArray1<'py, f32>,
        threads: Option<usize>,
    ) -> PyResult<HitArrays<'py>> {
        let hits = self.cast(py, &origins, &directions, &t_max, threads, |a, o, d, t| {
            a.intersect(o, d, t)
        })?;
        let t: Vec<f32> = hits
            .iter()
            .map(|h| h.map_or(f32::INFINITY, |h| h.t))
            .collect();
        let face: Vec<i64> = hits
            .iter()
            .map(|h| h.map_or(-1, |h| i64::from(h.face)))
            .collect();
        let u: Vec<f32> = hits.iter().map(|h| h.map_or(0.0, |h| h.u)).collect();
        let v: Vec<f32> = hits.iter().map(|h| h.map_or(0.0, |h| h.v)).collect();
        Ok((
            PyArray1::from_vec(py, t),
            PyArray1::from_vec(py, face),
            PyArray1::from_vec(py, u),
            PyArray1::from_vec(py, v),
        ))
    }

    /// Whether each ray is blocked before its t_max.
    #[pyo3(signature = (origins, directions, t_max, threads=None))]
    fn occluded<'py>(
        &self,
        py: Python<'py>,
        origins: PyReadonlyArray1<'py, f32>,
        directions: PyReadonlyArray1<'py, f32>,
        t_max: PyReadonlyArray1<'py, f32>,
        threads: Option<usize>,
    ) -> PyResult<Bound<'py, PyArray1<bool>>> {
        let out = self.cast(py, &origins, &directions, &t_max, threads, |a, o, d, t| {
            a.occluded(o, d, t)
        })?;
        Ok(PyArray1::from_vec(py, out))
    }
}

impl PyAccelMesh {
    /// `query(mesh, origin, direction, t_max)` for every ray, with the GIL released: the rays are
    /// checked, then split across `threads` workers.
    fn cast<T: Clone + Default + Send>(
        &self,
        py: Python<'_>,
        origins: &PyReadonlyArray1<'_, f32>,
        directions: &PyReadonlyArray1<'_, f32>,
        t_max: &PyReadonlyArray1<'_, f32>,
        threads: Option<usize>,
        query: impl Fn(&TriangleAccel, Vec3, Vec3, f32) -> T + Sync,
    ) -> PyResult<Vec<T>> {
        let rays = Rays::new(
            origins.as_slice()?,
            directions.as_slice()?,
            t_max.as_slice()?,
        )?;
        let n = rays.o.len();
        let mut out = vec![T::default(); n];
        py.detach(|| {
            for_rays(n, threads, &mut out, |k| {
                query(&self.accel, rays.o[k], rays.d[k], rays.t_max(k))
            })
        })?;
        Ok(out)
    }
}

/// Adds the class to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyAccelMesh>()
}
