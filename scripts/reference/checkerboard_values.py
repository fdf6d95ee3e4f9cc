"""Print Mitsuba 3.9.1's checkerboard at the centres of its four squares, through its colour
lookup (`eval`) and its float lookup (`eval_1`): the float lookup gives the other colour.
snell's `Texture::eval_1` follows it (crates/render/src/texture.rs, test
`checkerboard_squares_as_mitsuba`).

    /tmp/mitsuba-venv/bin/python scripts/reference/checkerboard_values.py
"""
import drjit as dr
import mitsuba as mi

mi.set_variant("scalar_rgb")
t = mi.load_dict({"type": "checkerboard", "color0": 0.05, "color1": 0.8})
for uv in [(0.25, 0.25), (0.75, 0.25), (0.25, 0.75), (0.75, 0.75), (1.25, -0.75)]:
    si = dr.zeros(mi.SurfaceInteraction3f)
    si.uv = mi.Point2f(*uv)
    print(uv, "eval", t.eval(si)[0], "eval_1", t.eval_1(si))
