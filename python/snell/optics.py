"""The paper's optics over numpy arrays.

Conventions (the paper's): ``i`` travels *towards* the surface and ``n`` is the unit normal on the side
``i`` comes from, so cos θi = −i·n ≥ 0; η1 is the index of the medium ``i`` travels in, η2 of the medium
beyond. Angles are in radians.

Every function broadcasts its arguments as numpy does (vectors are arrays of shape ``(..., 3)``, the
last axis the vector). float32 stays float32 and float64 stays float64; mixed inputs follow numpy's
promotion rules (:func:`numpy.result_type`); integers and Python floats alone become float64. The GIL is
released and large arrays are split across all cores. Each element is computed by the same generic
function of the Rust crate ``snell-optics``, so results are the Rust ones bit for bit at the same
precision. Indices of refraction must be finite and > 0 (a ``ValueError`` names the first bad one).
A 0-d result is returned as a numpy scalar.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

from . import _native

__all__ = [
    "MODELS",
    "brewster_angle",
    "conductor_fresnel",
    "critical_angle",
    "fresnel",
    "reflect",
    "refract",
    "transmittance",
]

#: The reflectance models of :func:`fresnel`.
MODELS = ("exact", "s", "p", "schlick", "schlick2")


def _dtype(*args) -> np.dtype:
    """The computation type: numpy's promotion of the arguments, as float32 or float64."""
    scalars = (int, float, bool, np.ndarray, np.generic)
    dt = np.result_type(*[a if isinstance(a, scalars) else np.asarray(a) for a in args])
    if dt.kind == "c":
        raise TypeError("complex inputs are not supported")
    if dt.kind not in "biuf":
        raise TypeError(f"expected real numbers, got dtype {dt}")
    if dt == np.float32 or dt == np.float16:
        return np.dtype(np.float32)
    return np.dtype(np.float64)


def _flat(a, shape, dtype) -> np.ndarray:
    """``a`` broadcast to ``shape`` as a contiguous 1-D array of ``dtype``."""
    return np.ascontiguousarray(np.broadcast_to(np.asarray(a, dtype=dtype), shape)).reshape(-1)


def _vec(a, name: str) -> np.ndarray:
    a = np.asarray(a)
    if a.ndim == 0 or a.shape[-1] != 3:
        raise ValueError(f"{name}: expected an array of 3-vectors, shape (..., 3), got shape {a.shape}")
    return a


def _out(flat: np.ndarray, shape):
    out = flat.reshape(shape)
    return out[()] if out.ndim == 0 else out


def _native_fn(name: str, dtype: np.dtype):
    return getattr(_native, f"{name}_{'f32' if dtype == np.float32 else 'f64'}")


def reflect(i: ArrayLike, n: ArrayLike) -> NDArray[np.floating]:
    """The reflected direction r = i − 2 (i·n) n (13), of the length of ``i`` (14).

    ``i`` and ``n``: arrays of shape (..., 3), broadcast together. Returns shape (..., 3).
    """
    i, n = _vec(i, "i"), _vec(n, "n")
    dt = _dtype(i, n)
    batch = np.broadcast_shapes(i.shape[:-1], n.shape[:-1])
    shape = batch + (3,)
    r = _native_fn("reflect", dt)(_flat(i, shape, dt), _flat(n, shape, dt))
    return r.reshape(shape)


def refract(
    i: ArrayLike, n: ArrayLike, eta1: ArrayLike, eta2: ArrayLike
) -> tuple[NDArray[np.floating], NDArray[np.bool_] | np.bool_]:
    """The refracted direction t = (η1/η2) i + ((η1/η2) cos θi − cos θt) n (22) and the total internal
    reflection mask (24).

    ``i``, ``n``: (..., 3); ``eta1``, ``eta2``: broadcast against the batch shape ``...``. Returns
    ``(t, tir)``: ``t`` of shape (..., 3), a unit vector for unit ``i`` and ``n`` and zero where ``tir``;
    ``tir`` a boolean array of shape ``...``, true where sin² θt ≥ 1 (no transmitted ray).
    """
    i, n = _vec(i, "i"), _vec(n, "n")
    dt = _dtype(i, n, eta1, eta2)
    batch = np.broadcast_shapes(i.shape[:-1], n.shape[:-1], np.shape(eta1), np.shape(eta2))
    shape = batch + (3,)
    t, tir = _native_fn("refract", dt)(
        _flat(i, shape, dt), _flat(n, shape, dt), _flat(eta1, batch, dt), _flat(eta2, batch, dt)
    )
    return t.reshape(shape), _out(tir, batch)


def _fresnel(cos_theta_i, eta1, eta2, model: str, transmit: bool):
    if model not in MODELS:
        raise ValueError(f"unknown Fresnel model {model!r}: expected one of {', '.join(MODELS)}")
    dt = _dtype(cos_theta_i, eta1, eta2)
    shape = np.broadcast_shapes(np.shape(cos_theta_i), np.shape(eta1), np.shape(eta2))
    r = _native_fn("fresnel", dt)(
        _flat(cos_theta_i, shape, dt), _flat(eta1, shape, dt), _flat(eta2, shape, dt), model, transmit
    )
    return _out(r, shape)


def fresnel(cos_theta_i: ArrayLike, eta1: ArrayLike, eta2: ArrayLike, model: str = "exact") -> Any:
    """Reflectance of a dielectric interface at cos θi (clamped into [0, 1]), from η1 into η2.

    ``model``: ``"exact"`` the unpolarised R = (R⊥ + R∥)/2 (29a); ``"s"`` R⊥ (27a); ``"p"`` R∥ (27b);
    ``"schlick"`` Schlick's approximation (30) with R0 (31); ``"schlick2"`` the paper's extension (32),
    correct about total internal reflection. Every model gives 1 on total internal reflection except
    ``"schlick"``, which ignores it. Returns one array of the broadcast shape.
    """
    return _fresnel(cos_theta_i, eta1, eta2, model, False)


def transmittance(cos_theta_i: ArrayLike, eta1: ArrayLike, eta2: ArrayLike, model: str = "exact") -> Any:
    """Transmittance T = 1 − R (29b) for the ``model`` of :func:`fresnel`."""
    return _fresnel(cos_theta_i, eta1, eta2, model, True)


def _angle(eta1, eta2, brewster: bool):
    dt = _dtype(eta1, eta2)
    shape = np.broadcast_shapes(np.shape(eta1), np.shape(eta2))
    a = _native_fn("special_angle", dt)(_flat(eta1, shape, dt), _flat(eta2, shape, dt), brewster)
    return _out(a, shape)


def critical_angle(eta1: ArrayLike, eta2: ArrayLike) -> Any:
    """The critical angle θc = arcsin(η2/η1) (26) in radians, beyond which total internal reflection
    occurs; NaN where η1 ≤ η2 (there is none)."""
    return _angle(eta1, eta2, False)


def brewster_angle(eta1: ArrayLike, eta2: ArrayLike) -> Any:
    """Brewster's angle θB = atan(η2/η1) in radians, where R∥ (27b) vanishes. It exists for every pair of
    valid indices, so the result is never NaN for valid input."""
    return _angle(eta1, eta2, True)


def conductor_fresnel(cos_theta_i: ArrayLike, eta: ArrayLike, k: ArrayLike, eta_outside: ArrayLike = 1.0) -> Any:
    """Unpolarised reflectance of a conductor of complex index η + iκ seen from a dielectric of index
    ``eta_outside``: (27a, 27b, 29a) with a complex η2 (beyond the paper). ``eta``, ``k`` ≥ 0.

    At normal incidence ((η − η_o)² + κ²)/((η + η_o)² + κ²); it rises to 1 at grazing incidence.
    """
    dt = _dtype(cos_theta_i, eta, k, eta_outside)
    shape = np.broadcast_shapes(np.shape(cos_theta_i), np.shape(eta), np.shape(k), np.shape(eta_outside))
    r = _native_fn("conductor_fresnel", dt)(
        _flat(cos_theta_i, shape, dt), _flat(eta, shape, dt), _flat(k, shape, dt), _flat(eta_outside, shape, dt)
    )
    return _out(r, shape)
