"""Ray casting against triangle meshes from numpy, on snell's BVH and watertight triangle test.

    mesh = snell.accel.TriangleMesh(vertices, faces)   # (V, 3) float32/float64, (F, 3) int32/int64/uint32
    hits = mesh.intersect(origins, directions)          # (N, 3) arrays; t_max scalar or (N,)
    hits.t, hits.prim, hits.u, hits.v                   # inf / -1 where a ray misses
    blocked = mesh.occluded(origins, directions, t_max=10.0)

Directions need not be normalised: ``t`` is in units of the direction's length (as Embree's ``tfar``).
``threads=None`` uses all cores, ``threads=1`` the calling thread; the GIL is released. The closest hit
is deterministic: ties go to the lowest face index. Barycentrics follow Embree: the hit point is
``(1 - u - v) * p0 + u * p1 + v * p2``. Geometry is stored in float32. Bad input raises ``ValueError``
naming the argument.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from . import _native

__all__ = ["Hits", "TriangleMesh"]

_FLOATS = (np.float32, np.float64)
_INDICES = (np.int32, np.int64, np.uint32)


@dataclass(frozen=True)
class Hits:
    """The closest hit of each ray."""

    t: np.ndarray
    """(N,) float32 distance in units of the direction's length; inf where the ray misses."""
    prim: np.ndarray
    """(N,) int64 face index; -1 where the ray misses."""
    u: np.ndarray
    """(N,) float32 barycentric weight of the face's second vertex."""
    v: np.ndarray
    """(N,) float32 barycentric weight of the face's third vertex."""


def _array(name: str, a, kinds, width: int | None) -> np.ndarray:
    a = np.asarray(a)
    if a.dtype.type not in kinds:
        names = ", ".join(np.dtype(k).name for k in kinds)
        raise ValueError(f"{name}: dtype {a.dtype} (expected one of {names})")
    if width is not None and (a.ndim != 2 or a.shape[1] != width):
        raise ValueError(f"{name}: shape {a.shape} (expected (n, {width}))")
    return a


def _threads(threads) -> int | None:
    if threads is None:
        return None
    if isinstance(threads, bool) or not isinstance(threads, (int, np.integer)) or threads < 1:
        raise ValueError(f"threads: {threads!r} (expected None or an integer >= 1)")
    return int(threads)


class TriangleMesh:
    """A triangle mesh under a BVH, for closest-hit and any-hit ray queries."""

    def __init__(self, vertices, faces):
        v = _array("vertices", vertices, _FLOATS, 3)
        f = _array("faces", faces, _INDICES, 3)
        if not np.all(np.isfinite(v)):
            bad = int(np.argwhere(~np.isfinite(v))[0, 0])
            raise ValueError(f"vertices: row {bad} is not finite ({v[bad]})")
        v32 = v.astype(np.float32)
        if not np.all(np.isfinite(v32)):
            raise ValueError("vertices: coordinates overflow float32")
        if f.size and (f.min() < 0 or f.max() >= len(v)):
            bad = int(np.argwhere((f < 0) | (f >= len(v)))[0, 0])
            raise ValueError(f"faces: row {bad} {f[bad].tolist()} indexes outside the {len(v)} vertices")
        self._mesh = _native.AccelMesh(
            np.ascontiguousarray(v32).ravel(), np.ascontiguousarray(f.astype(np.uint32)).ravel()
        )
        self.vertex_count = len(v)

    @property
    def face_count(self) -> int:
        """Number of faces."""
        return self._mesh.face_count

    @property
    def memory_bytes(self) -> int:
        """Bytes of the acceleration structure (BVH nodes, face indices, vertex copies)."""
        return self._mesh.memory_bytes

    def _rays(self, origins, directions, t_max):
        o = _array("origins", origins, _FLOATS, 3)
        d = _array("directions", directions, _FLOATS, 3)
        if o.shape != d.shape:
            raise ValueError(f"origins and directions: shapes {o.shape} and {d.shape} differ")
        for name, a in (("origins", o), ("directions", d)):
            if np.isnan(a).any():
                raise ValueError(f"{name}: contains NaN")
        if t_max is None:
            t = np.array([np.inf], np.float32)
        else:
            t = np.asarray(t_max, dtype=np.float64)
            if t.ndim == 0:
                t = t.reshape(1)
            elif t.shape != (len(o),):
                raise ValueError(f"t_max: shape {t.shape} (expected a scalar or ({len(o)},))")
            if np.isnan(t).any():
                raise ValueError("t_max: contains NaN")
            t = t.astype(np.float32)
        flat = lambda a: np.ascontiguousarray(a, dtype=np.float32).ravel()  # noqa: E731
        return flat(o), flat(d), np.ascontiguousarray(t)

    def intersect(self, origins, directions, t_max=None, threads=None) -> Hits:
        """The closest hit with ``0 < t < t_max`` of each ray ``origins[k] + t * directions[k]``."""
        o, d, t = self._rays(origins, directions, t_max)
        th, prim, u, v = self._mesh.intersect(o, d, t, _threads(threads))
        return Hits(t=th, prim=prim, u=u, v=v)

    def occluded(self, origins, directions, t_max=None, threads=None) -> np.ndarray:
        """Whether each ray meets the mesh with ``0 < t < t_max``: (N,) bool."""
        o, d, t = self._rays(origins, directions, t_max)
        return self._mesh.occluded(o, d, t, _threads(threads))

    def __repr__(self) -> str:
        return f"<snell.accel.TriangleMesh: {self.vertex_count} vertices, {self.face_count} faces>"
