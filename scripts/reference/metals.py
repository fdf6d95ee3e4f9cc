"""Prints the RGB complex index (eta, k) that Mitsuba 3's `conductor` uses for each named material in
the `scalar_rgb` variant, as a Rust table for crates/scene/src/metals.rs.

    /tmp/mitsuba-venv/bin/python scripts/reference/metals.py > /tmp/metals.rs
"""
import os
import mitsuba as mi

mi.set_variant("scalar_rgb")
ior_dir = os.path.join(os.path.dirname(mi.__file__), "data", "ior")
names = sorted({f[: -len(".eta.spd")] for f in os.listdir(ior_dir) if f.endswith(".eta.spd")})
print(f"// Mitsuba {mi.__version__}, scalar_rgb: conductor material -> (eta, k) per RGB channel.")
for name in names:
    if not os.path.exists(os.path.join(ior_dir, name + ".k.spd")):
        continue
    try:
        bsdf = mi.load_dict({"type": "conductor", "material": name})
    except Exception as e:  # not in the conductor's list
        continue
    p = mi.traverse(bsdf)
    eta = p["eta.value"]
    k = p["k.value"]
    def v(c):
        return ", ".join(f"{float(x):.6}" for x in (c[0], c[1], c[2]))
    print(f'    ("{name}", [{v(eta)}], [{v(k)}]),')
