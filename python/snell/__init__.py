"""snell: the optics of de Greve's "Reflections and Refractions in Ray Tracing" over numpy arrays, and
the snell ray tracer rendering to numpy arrays, locally or across a Ray cluster.

- :mod:`snell.optics`: reflect (13), refract (22) with TIR (24), Fresnel (27a, 27b, 29a, 29b), Schlick
  (30, 31), Schlick2 (32), critical (26) and Brewster's angles, conductor Fresnel; broadcasting,
  float32/float64, GIL released, multithreaded, bit-identical to the Rust crate.
- :func:`load_scene`, :func:`render`, :func:`write_image`: scenes (Mitsuba 3 XML) to float32 arrays.
- :func:`explain`: one pixel sample's ray tree (η1 → η2, θi, θt, R, T, ... per interface) as dataclasses.
- :mod:`snell.accel`: cast millions of rays against a triangle mesh from numpy (closest and any hit).
- :mod:`snell.plot`: the paper's figures with matplotlib (``pip install snell[plot]``).
- :mod:`snell.distributed`: one frame or an animation across a Ray cluster, merged exactly.
"""

from __future__ import annotations

from . import accel, optics
from ._native import Scene, SceneError, SnellError, __version__
from ._explain import Explanation, explain
from ._render import SceneWarning, load_scene, render, showcase, write_image

__all__ = [
    "Scene",
    "SceneError",
    "SceneWarning",
    "SnellError",
    "__version__",
    "accel",
    "distributed",
    "explain",
    "Explanation",
    "load_scene",
    "optics",
    "plot",
    "render",
    "showcase",
    "write_image",
]


def __getattr__(name: str):
    # `snell.plot` and `snell.distributed` import matplotlib / ray only when first used.
    if name in ("plot", "distributed"):
        import importlib

        return importlib.import_module(f".{name}", __name__)
    raise AttributeError(f"module 'snell' has no attribute {name!r}")
