#!/usr/bin/env python3
"""Distributed (Ray, local cluster) vs local render speed of one frame, at several task granularities.

Usage (in the .venv that ./scripts/test builds):
    RAY_AUTH_MODE=disabled .venv/bin/python bench/distributed.py [--res 256] [--spp 64] [--repeats 3]

Renders the test scene of python/tests (a textured OBJ floor, a glass sphere, constant environment) with
the path tracer. Times are wall-clock medians over --repeats rounds that interleave all configurations,
after one warm-up round (which also warms the workers' scene cache). Every distributed image is checked to be
bit-identical to the local one. Prints a Markdown table.
"""

from __future__ import annotations

import argparse
import os
import statistics
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "python" / "tests"))
from conftest import write_scene  # noqa: E402

import ray  # noqa: E402

import snell  # noqa: E402
import snell.distributed as sd  # noqa: E402

GRANULARITIES = [((1, 1), 2), ((2, 1), 1), ((2, 2), 1), ((2, 2), 2), ((4, 4), 1), ((4, 4), 4), ((8, 8), 4)]


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--res", type=int, default=256)
    ap.add_argument("--spp", type=int, default=64)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--cpus", type=int, default=os.cpu_count())
    args = ap.parse_args()

    tmp = Path(tempfile.mkdtemp(prefix="snell-bench-"))
    path = write_scene(tmp / "scene")
    scene = snell.load_scene(path, res=args.res)
    samples = args.res * args.res * args.spp

    os.environ.setdefault("RAY_AUTH_MODE", "disabled")
    t = time.perf_counter()
    ray.init(num_cpus=args.cpus, _temp_dir=tempfile.mkdtemp(prefix="r", dir="/tmp"), include_dashboard=False,
             log_to_driver=False)
    init_s = time.perf_counter() - t

    runs = {"local": lambda: snell.render(scene, spp=args.spp, seed=0)}
    for tiles, batches in GRANULARITIES:
        runs[(tiles, batches)] = (
            lambda tiles=tiles, batches=batches: sd.render(
                path, spp=args.spp, seed=0, tiles=tiles, sample_batches=batches, defaults={"res": args.res},
                progress=False,
            )
        )
    # Rounds interleave every configuration, so that a change of machine load hits all of them alike.
    times = {k: [] for k in runs}
    images = {k: f() for k, f in runs.items()}  # warm-up (and the workers' scene cache)
    for _ in range(args.repeats):
        for k, f in runs.items():
            t = time.perf_counter()
            f()
            times[k].append(time.perf_counter() - t)
    local_s = statistics.median(times["local"])
    local = images["local"]

    print(f"{args.res}×{args.res}, {args.spp} spp ({samples / 1e6:.2f} M samples), {os.cpu_count()} cores, "
          f"Ray local cluster with {args.cpus} CPUs (ray.init {init_s:.1f} s, not counted below); "
          f"load average before: {os.getloadavg()[0]:.1f}\n")
    print("| run | tasks | wall s (median) | min | speed vs local | identical to local |")
    print("|---|---:|---:|---:|---:|:---:|")
    print(f"| local `snell.render` (all cores) | – | {local_s:.3f} | {min(times['local']):.3f} | 1.00× | – |")
    for tiles, batches in GRANULARITIES:
        k = (tiles, batches)
        n = len(sd.split_frame(args.res, args.res, args.spp, tiles, batches))
        s = statistics.median(times[k])
        same = np.array_equal(images[k].view(np.uint32), local.view(np.uint32))
        print(f"| distributed tiles={tiles} × batches={batches} | {n} | {s:.3f} | {min(times[k]):.3f} | "
              f"{local_s / s:.2f}× | {'yes' if same else '**NO**'} |")
    ray.shutdown()


if __name__ == "__main__":
    main()
