"""The paper's figures with matplotlib (``pip install snell[plot]``).

:func:`fresnel` draws reflectance curves against the angle of incidence for one interface;
:func:`paper_figures` writes the paper's Figures 2, 3 and 4 (η1 → η2 = 1 → 1.33, 1.33 → 1 and 1 → 5),
as ``snell plot --paper-figures`` does.
"""

from __future__ import annotations

import os
from pathlib import Path
from typing import Iterable, Sequence

import numpy as np

from . import optics

__all__ = ["CURVES", "PAPER_FIGURES", "fresnel", "paper_figures"]

#: The curves :func:`fresnel` can draw: name → (label, colour, dashed).
CURVES = {
    "r": ("R (29a)", "tab:blue", False),
    "t": ("T = 1 − R (29b)", "tab:green", False),
    "schlick2": ("Schlick2 (32)", "tab:red", True),
    "s": ("R⊥ (27a)", "tab:purple", True),
    "p": ("R∥ (27b)", "tab:orange", True),
    "schlick": ("Schlick (30)", "tab:gray", True),
}

#: The paper's figures: file stem, η1, η2.
PAPER_FIGURES = (("fig2", 1.0, 1.33), ("fig3", 1.33, 1.0), ("fig4", 1.0, 5.0))

_STEP_DEG = 0.05


def _angles_deg(eta1: float, eta2: float) -> np.ndarray:
    """0..90° every 0.05°, plus θc and points closing in on it from below (R is steep there)."""
    angles = [np.arange(0.0, 90.0 + _STEP_DEG / 2, _STEP_DEG)]
    tc = optics.critical_angle(eta1, eta2)
    if np.isfinite(tc):
        tc = np.degrees(tc)
        angles.append(np.array([tc]))
        angles.append(tc - _STEP_DEG * 0.5 ** np.arange(1, 31))
    return np.unique(np.concatenate(angles))


def fresnel(
    eta1: float,
    eta2: float,
    ax=None,
    curves: Sequence[str] = ("r", "t", "schlick2"),
    title: str | None = None,
):
    """Plots reflectance against θi (degrees) for light going from index ``eta1`` into ``eta2``.

    ``curves``: names from :data:`CURVES` (default R (29a), T (29b) and Schlick2 (32)). Brewster's angle
    and, when η1 > η2, the critical angle (26) are marked. Draws into ``ax`` (default: a new figure's
    axes) and returns the axes.
    """
    import matplotlib.pyplot as plt

    unknown = [c for c in curves if c not in CURVES]
    if unknown:
        raise ValueError(f"unknown curves {unknown}: expected names from {sorted(CURVES)}")
    if ax is None:
        _, ax = plt.subplots(figsize=(8, 5.6))
    deg = _angles_deg(eta1, eta2)
    cos_i = np.cos(np.radians(deg))
    for name in curves:
        label, colour, dashed = CURVES[name]
        if name == "r":
            y = optics.fresnel(cos_i, eta1, eta2)
        elif name == "t":
            y = optics.transmittance(cos_i, eta1, eta2)
        else:
            y = optics.fresnel(cos_i, eta1, eta2, model=name)
        ax.plot(deg, y, color=colour, linestyle="--" if dashed else "-", label=label)
    brewster = np.degrees(optics.brewster_angle(eta1, eta2))
    ax.axvline(brewster, color="0.6", linewidth=0.8, linestyle=":")
    ax.annotate(f"θB = {brewster:.2f}°", (brewster, 0.5), rotation=90, fontsize=8, color="0.4",
                xytext=(3, 0), textcoords="offset points")
    tc = optics.critical_angle(eta1, eta2)
    if np.isfinite(tc):
        tc = np.degrees(tc)
        ax.axvline(tc, color="0.3", linewidth=0.8, linestyle="--")
        ax.annotate(f"θc = {tc:.2f}°", (tc, 0.5), rotation=90, fontsize=8, color="0.2",
                    xytext=(3, 0), textcoords="offset points")
    ax.set_xlim(0, 90)
    ax.set_ylim(0, 1.02)
    ax.set_xlabel("angle of incidence θi (degrees)")
    ax.set_ylabel("reflectance / transmittance")
    ax.set_title(title or f"Fresnel reflectance, η1 = {eta1:g} → η2 = {eta2:g}")
    ax.grid(True, linewidth=0.3)
    ax.legend(loc="center left")
    return ax


def paper_figures(directory: str | os.PathLike, formats: Iterable[str] = ("png", "svg")) -> list[Path]:
    """Writes the paper's Figures 2, 3 and 4 (``fig2.png``, ``fig2.svg``, ...) into ``directory``
    (created if missing) and returns the paths written."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    out = Path(directory)
    out.mkdir(parents=True, exist_ok=True)
    written = []
    for stem, eta1, eta2 in PAPER_FIGURES:
        fig, ax = plt.subplots(figsize=(8, 5.6))
        fresnel(eta1, eta2, ax=ax)
        for ext in formats:
            path = out / f"{stem}.{ext}"
            fig.savefig(path, dpi=100)
            written.append(path)
        plt.close(fig)
    return written
