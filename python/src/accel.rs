//! Ray casting against a triangle mesh (`snell_render::accel::triangles`) over flat numpy arrays. The
//! Python side (`snell.accel`) checks shapes, dtypes and values and passes contiguous `float32` and
//! `uint32` arrays; this side checks again (never a crash), releases the GIL and splits the rays across
//! rayon's threads (or none: `threads=1` runs on the calling thread).

use std::sync::{Arc, Mutex};

use glam::Vec3;
use numpy::{PyArray1, PyArrayMethods, PyReadonlyArray1};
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

/// Runs `work(parallel)` on `threads` workers: `work(true)` splits its rays across rayon's global
/// pool (None) or a pool of `t` threads; `threads=1` runs `work(false)` on this thread, in order.
fn on_threads(threads: Option<usize>, work: impl FnOnce(bool) + Send) -> PyResult<()> {
    match threads {
        Some(0) => Err(PyValueError::new_err("threads must be at least 1")),
        Some(1) => {
            work(false);
            Ok(())
        }
        Some(t) => {
            pool(t)?.install(|| work(true));
            Ok(())
        }
        None => {
            work(true);
            Ok(())
        }
    }
}

/// The thread pool of `t` workers, built on first use and kept: starting threads on every call
/// would cost more than a small batch of rays.
fn pool(t: usize) -> PyResult<Arc<rayon::ThreadPool>> {
    static POOLS: Mutex<Vec<(usize, Arc<rayon::ThreadPool>)>> = Mutex::new(Vec::new());
    let mut pools = POOLS.lock().unwrap_or_else(|e| e.into_inner());
    if let Some((_, p)) = pools.iter().find(|(n, _)| *n == t) {
        return Ok(Arc::clone(p));
    }
    let p = Arc::new(
        rayon::ThreadPoolBuilder::new()
            .num_threads(t)
            .build()
            .map_err(|e| PyValueError::new_err(format!("threads: {e}")))?,
    );
    pools.push((t, Arc::clone(&p)));
    Ok(p)
}

/// The rays' origins, directions and t_max (one value for all, or one per ray), read in place from
/// the numpy arrays (flat, three values per ray).
struct Rays<'a> {
    o: &'a [f32],
    d: &'a [f32],
    t_max: &'a [f32],
}

impl<'a> Rays<'a> {
    fn new(origins: &'a [f32], directions: &'a [f32], t_max: &'a [f32]) -> PyResult<Rays<'a>> {
        for (name, a) in [("origins", origins), ("directions", directions)] {
            if !a.len().is_multiple_of(3) {
                return Err(PyValueError::new_err(format!(
                    "{name}: {} values are not whole 3-vectors",
                    a.len()
                )));
            }
        }
        let n = origins.len() / 3;
        if directions.len() != origins.len() {
            return Err(PyValueError::new_err(format!(
                "origins and directions: {} and {} rays",
                n,
                directions.len() / 3
            )));
        }
        if t_max.len() != 1 && t_max.len() != n {
            return Err(PyValueError::new_err(format!(
                "t_max: {} values for {} rays (expected one, or one per ray)",
                t_max.len(),
                n
            )));
        }
        for (name, a) in [
            ("origins", origins),
            ("directions", directions),
            ("t_max", t_max),
        ] {
            // A fold rather than `any`: no early exit, so it vectorises (the check is a few
            // milliseconds per million rays either way, but it runs on every call).
            if a.iter().fold(false, |bad, x| bad | x.is_nan()) {
                return Err(PyValueError::new_err(format!(
                    "{name} must not contain NaN"
                )));
            }
        }
        Ok(Rays {
            o: origins,
            d: directions,
            t_max,
        })
    }

    fn len(&self) -> usize {
        self.o.len() / 3
    }

    /// Ray `k`: (origin, direction, t_max).
    #[inline]
    fn ray(&self, k: usize) -> (Vec3, Vec3, f32) {
        let t = if self.t_max.len() == 1 {
            self.t_max[0]
        } else {
            self.t_max[k]
        };
        (
            Vec3::from_slice(&self.o[3 * k..3 * k + 3]),
            Vec3::from_slice(&self.d[3 * k..3 * k + 3]),
            t,
        )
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
        let rays = Rays::new(
            origins.as_slice()?,
            directions.as_slice()?,
            t_max.as_slice()?,
        )?;
        let n = rays.len();
        // The four result arrays, written in place by the workers (no intermediate copy).
        let (t_arr, face_arr) = (
            PyArray1::<f32>::zeros(py, n, false),
            PyArray1::<i64>::zeros(py, n, false),
        );
        let (u_arr, v_arr) = (
            PyArray1::<f32>::zeros(py, n, false),
            PyArray1::<f32>::zeros(py, n, false),
        );
        // SAFETY: the arrays were just created here, are contiguous, and nothing else refers to them
        // until they are returned.
        let (t, face, u, v) = unsafe {
            (
                t_arr.as_slice_mut()?,
                face_arr.as_slice_mut()?,
                u_arr.as_slice_mut()?,
                v_arr.as_slice_mut()?,
            )
        };
        let accel = &self.accel;
        let fill = |first: usize, t: &mut [f32], face: &mut [i64], u: &mut [f32], v: &mut [f32]| {
            for k in 0..t.len() {
                let (o, d, t_max) = rays.ray(first + k);
                (t[k], face[k], u[k], v[k]) = match accel.intersect(o, d, t_max) {
                    Some(h) => (h.t, i64::from(h.face), h.u, h.v),
                    None => (f32::INFINITY, -1, 0.0, 0.0),
                };
            }
        };
        py.detach(|| {
            on_threads(threads, |parallel| {
                if parallel {
                    t.par_chunks_mut(CHUNK)
                        .zip(face.par_chunks_mut(CHUNK))
                        .zip(u.par_chunks_mut(CHUNK))
                        .zip(v.par_chunks_mut(CHUNK))
                        .enumerate()
                        .for_each(|(c, (((t, face), u), v))| fill(c * CHUNK, t, face, u, v));
                } else {
                    fill(0, t, face, u, v);
                }
            })
        })?;
        Ok((t_arr, face_arr, u_arr, v_arr))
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
        let rays = Rays::new(
            origins.as_slice()?,
            directions.as_slice()?,
            t_max.as_slice()?,
        )?;
        let mut out = vec![false; rays.len()];
        let accel = &self.accel;
        let fill = |first: usize, out: &mut [bool]| {
            for (k, b) in out.iter_mut().enumerate() {
                let (o, d, t) = rays.ray(first + k);
                *b = accel.occluded(o, d, t);
            }
        };
        py.detach(|| {
            on_threads(threads, |parallel| {
                if parallel {
                    out.par_chunks_mut(CHUNK)
                        .enumerate()
                        .for_each(|(c, chunk)| fill(c * CHUNK, chunk));
                } else {
                    fill(0, &mut out);
                }
            })
        })?;
        Ok(PyArray1::from_vec(py, out))
    }
}

/// Adds the class to the module.
pub fn register(m: &Bound<'_, PyModule>) -> PyResult<()> {
    m.add_class::<PyAccelMesh>()
}
