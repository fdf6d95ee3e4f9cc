"""Writes crates/scene/data/mitsuba_cie.txt: the colour-matching data Mitsuba 3.9.1's scalar_rgb variant
uses to turn a `<spectrum value="λ:v, ...">` into RGB (`spectrum_list_to_srgb`), read from Mitsuba itself.

Mitsuba integrates over 1000 evenly spaced wavelengths w_i = 360 + i/999 * 470 nm; this file holds, for
each w_i, Mitsuba's CIE 1931 x̄, ȳ, z̄ (`mi.cie1931_xyz`) and its normalised D65 (`mi.cie_d65`), plus
MI_CIE_Y_NORMALIZATION and the XYZ → linear sRGB matrix (`mi.xyz_to_srgb` applied to the unit vectors).
It also writes crates/scene/data/mitsuba_spectra_check.tsv: spectra with the RGB Mitsuba itself gives
them (for reflectances, unbounded parameters such as a conductor's eta, and emitters), which the tests
compare snell's conversion with.

    python3 -m venv /tmp/mitsuba-venv && /tmp/mitsuba-venv/bin/pip install mitsuba==3.9.1 numpy
    /tmp/mitsuba-venv/bin/python scripts/reference/cie_tables.py
"""
import os

import mitsuba as mi

mi.set_variant("scalar_rgb")
ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DATA = os.path.join(ROOT, "crates", "scene", "data")


def main():
    os.makedirs(DATA, exist_ok=True)
    with open(os.path.join(DATA, "mitsuba_cie.txt"), "w") as f:
        f.write(f"# Written by scripts/reference/cie_tables.py from mitsuba {mi.__version__} (scalar_rgb).\n")
        f.write(f"# cie_min {mi.MI_CIE_MIN!r} cie_max {mi.MI_CIE_MAX!r}\n")
        f.write(f"y_normalization {float(mi.MI_CIE_Y_NORMALIZATION)!r}\n")
        rows = [mi.xyz_to_srgb(mi.Color3f(*e)) for e in ((1, 0, 0), (0, 1, 0), (0, 0, 1))]
        # rows[j] is column j of the matrix; write the matrix row by row.
        m = [[float(rows[j][i]) for j in range(3)] for i in range(3)]
        f.write("xyz_to_srgb " + " ".join(repr(v) for row in m for v in row) + "\n")
        f.write("# i wavelength x y z d65\n")
        for i in range(1000):
            w = mi.MI_CIE_MIN + (i / 999.0) * (mi.MI_CIE_MAX - mi.MI_CIE_MIN)
            x, y, z = (float(c) for c in mi.cie1931_xyz(w))
            d = float(mi.cie_d65(w))
            f.write(f"{i} {w!r} {x!r} {y!r} {z!r} {d!r}\n")

    checks = [
        "400:0.1, 550:0.5, 700:0.9",
        "400:0, 500:0.8, 600:0.2, 700:0",
        "360:0.3, 830:0.3",
        "450:1.0, 460:1.0",
        "400:2.0, 700:3.0",
        "380:0.05, 420:0.6, 480:0.9, 560:0.4, 640:0.1, 780:0.7",
    ]
    with open(os.path.join(DATA, "mitsuba_spectra_check.tsv"), "w") as f:
        f.write(f"# Written by scripts/reference/cie_tables.py from mitsuba {mi.__version__} (scalar_rgb):\n")
        f.write("# spectrum<TAB>role<TAB>r g b (Mitsuba's spectrum_list_to_srgb and emitter constants)\n")
        for s in checks:
            pairs = [p.split(":") for p in s.split(",")]
            wl = [float(a) for a, _ in pairs]
            vals = [float(b) for _, b in pairs]
            for role, bounded, d65 in (("reflectance", True, True), ("unbounded", False, True),
                                       ("emission", False, False)):
                c = mi.spectrum_list_to_srgb(wl, vals, bounded, d65)
                f.write(f"{s}\t{role}\t{float(c[0])!r} {float(c[1])!r} {float(c[2])!r}\n")
        for v in (1.0, 5.0):
            c = mi.xyz_to_srgb(mi.Color3f(1.0)) * v
            f.write(f"{v}\temission\t{float(c[0])!r} {float(c[1])!r} {float(c[2])!r}\n")


if __name__ == "__main__":
    main()
