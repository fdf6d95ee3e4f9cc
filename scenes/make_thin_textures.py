"""Writes the float textures of scenes/principled_thin.xml (committed; rerun only to change them):

    /tmp/mitsuba-venv/bin/python scenes/make_thin_textures.py

Each is a 48 x 48 grey RGB float EXR of 3 x 3 squares alternating between two values, for the
`spec_trans`, `diff_trans` and `eta` of the right-hand sheet. Bitmaps rather than `checkerboard`s:
Mitsuba 3.9.1's checkerboard swaps color0 and color1 when it is read as a float (its `eval_1`
tests the opposite parity to its `eval`), which snell does not copy.
"""
import os

import mitsuba as mi
import numpy as np

HERE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "textures")
TEXTURES = {"thin_spec_trans": (0.85, 0.2), "thin_diff_trans": (0.3, 1.6), "thin_eta": (1.33, 1.8)}


def main():
    mi.set_variant("scalar_rgb")
    n, squares = 48, 3
    i = np.arange(n) // (n // squares)
    parity = (i[:, None] + i[None, :]) % 2
    for name, (a, b) in TEXTURES.items():
        img = np.where(parity == 0, a, b).astype(np.float32)
        rgb = np.ascontiguousarray(np.repeat(img[:, :, None], 3, axis=2))
        mi.Bitmap(rgb, pixel_format=mi.Bitmap.PixelFormat.RGB).write(os.path.join(HERE, name + ".exr"))
        print(name + ".exr")


if __name__ == "__main__":
    main()
