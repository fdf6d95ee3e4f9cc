"""``snell.explain``: one pixel sample's ray tree as dataclasses (re-exported by :mod:`snell`).

The tree is the one ``snell explain`` prints: traced by the render's own code (the same camera
sample, the integrator with a recorder), so the radiance it adds up to is the pixel
``render(scene, crop=(x, y, x + 1, y + 1), samples=(k, k + 1))`` returns (with a box filter). The
fields are the keys of ``snell explain --format json`` (docs/explain.md); angles are in degrees.
"""

from __future__ import annotations

import os
from dataclasses import dataclass, field
from typing import Any

from . import _native
from ._native import Scene

__all__ = ["Branch", "Explanation", "Hit", "Interface", "Nee", "Node", "Roulette", "explain"]

Vec3 = tuple[float, float, float]


def _v3(v: Any) -> Vec3:
    return (float(v[0]), float(v[1]), float(v[2]))


@dataclass(frozen=True)
class Interface:
    """A dielectric interface: η1 → η2, the angles, the Fresnel values and the one the material used."""

    eta1: float
    eta2: float
    theta_i_deg: float
    theta_t_deg: float | None  # None on total internal reflection
    tir: bool
    theta_c_deg: float | None  # None unless eta1 > eta2
    r_s: float
    r_p: float
    r: float
    t: float
    schlick: float
    schlick2: float
    model: str
    used: float


@dataclass(frozen=True)
class Hit:
    """A surface hit: the shape (``label``: its ``id`` or ``file:line``), the material, the geometry."""

    shape: int
    label: str
    material: str
    point: Vec3
    normal: Vec3
    side: str
    t: float
    interface: Interface | None
    media: list[int] | None


@dataclass(frozen=True)
class Branch:
    """How a node's ray left its parent: the lobe, the sample's weight and pdf, the direction."""

    lobe: str
    weight: Vec3
    pdf: float
    direction: Vec3


@dataclass(frozen=True)
class Nee:
    """The path tracer's next-event estimate at a vertex."""

    light: int
    wi: Vec3
    f: Vec3
    li: Vec3
    light_pdf: float
    bsdf_pdf: float
    mis: float
    occluded: bool
    contribution: Vec3


@dataclass(frozen=True)
class Roulette:
    """Russian roulette after a vertex."""

    q: float
    survived: bool


@dataclass(frozen=True)
class Node:
    """A hit (``hit``) or a miss (``direction``), what it adds, and its children."""

    id: int
    depth: int
    branch: Branch | None
    event: str
    hit: Hit | None
    direction: Vec3 | None
    throughput: Vec3
    emitted: Vec3
    emission_mis: float
    direct: Vec3
    nee: Nee | None
    roulette: Roulette | None
    added: Vec3
    children: list[Node] = field(default_factory=list)

    def total(self) -> Vec3:
        """Σ of ``added`` over this node and its descendants."""
        s = list(self.added)
        for c in self.children:
            for i, v in enumerate(c.total()):
                s[i] += v
        return (s[0], s[1], s[2])

    def walk(self):
        """This node and its descendants, depth first."""
        yield self
        for c in self.children:
            yield from c.walk()


@dataclass(frozen=True)
class Explanation:
    """One explained pixel sample."""

    integrator: str
    pixel: tuple[int, int]
    sample: int
    film_point: tuple[float, float]
    lens: tuple[float, float]
    origin: Vec3
    direction: Vec3
    radiance: Vec3  # what the integrator returned (what the film adds)
    tree_total: Vec3
    root: Node | None


def _node(d: dict[str, Any]) -> Node:
    b = d["branch"]
    h = d.get("hit")
    hit = None
    if h is not None:
        i = h["interface"]
        hit = Hit(
            shape=h["shape"],
            label=h["label"],
            material=h["material"],
            point=_v3(h["point"]),
            normal=_v3(h["normal"]),
            side=h["side"],
            t=h["t"],
            interface=None if i is None else Interface(**i),
            media=h["media"],
        )
    n = d["nee"]
    r = d["roulette"]
    return Node(
        id=d["id"],
        depth=d["depth"],
        branch=None
        if b is None
        else Branch(b["lobe"], _v3(b["weight"]), b["pdf"], _v3(b["direction"])),
        event=d["event"],
        hit=hit,
        direction=_v3(d["direction"]) if "direction" in d else None,
        throughput=_v3(d["throughput"]),
        emitted=_v3(d["emitted"]),
        emission_mis=d["emission_mis"],
        direct=_v3(d["direct"]),
        nee=None
        if n is None
        else Nee(**{k: (_v3(v) if isinstance(v, (list, tuple)) else v) for k, v in n.items()}),
        roulette=None if r is None else Roulette(r["q"], r["survived"]),
        added=_v3(d["added"]),
        children=[_node(c) for c in d["children"]],
    )


def explain(
    scene: Scene | str | os.PathLike,
    pixel: tuple[int, int],
    *,
    sample: int = 0,
    integrator: str | None = None,
    max_depth: int | None = None,
    seed: int = 0,
) -> Explanation:
    """Sample ``sample`` of ``pixel`` = (x, y), traced as :func:`snell.render` traces it, as a tree.

    ``integrator`` is ``"whitted"`` or ``"path"`` (default: the scene's); ``seed`` is the render's
    (0 by default, as for :func:`snell.render`). A scene may be given as a path. A pixel outside the film or a sample index not below the scene's spp raises
    :class:`snell.SnellError`.
    """
    if not isinstance(scene, Scene):
        from ._render import load_scene

        scene = load_scene(scene)
    x, y = pixel
    d = _native.explain(scene, x, y, sample, seed, integrator, max_depth)
    return Explanation(
        integrator=d["integrator"],
        pixel=(d["pixel"][0], d["pixel"][1]),
        sample=d["sample"],
        film_point=(d["film_point"][0], d["film_point"][1]),
        lens=(d["lens"][0], d["lens"][1]),
        origin=_v3(d["origin"]),
        direction=_v3(d["direction"]),
        radiance=_v3(d["radiance"]),
        tree_total=_v3(d["tree_total"]),
        root=None if d["root"] is None else _node(d["root"]),
    )
