#!/usr/bin/env python3
"""Per-frame time of a Python render loop against the library's own frame time.

    PYTHONPATH=build/python /usr/bin/python3 python/bench.py [--frames 40] [--method classic]

Volume: VolPack's brainsmall.den (libvolpack1-dev) when present, else Marschner-Lobb 128^3;
512^2 frames into one reused out= array, the view turning 9 degrees a frame. Prints JSON:
the wall time per frame of the Python loop (Renderer.render, argument handling, GIL release,
the copy into out=), the C++ frame time (RenderStats totalMs, Renderer.stats["total_ms"]) of
the same frames, and the difference: the overhead of the Python layer.
"""
import argparse
import json
import os
import statistics
import sys
import time

import numpy as np

# This script sits next to the source package python/fsw (without the built extension):
# import the built one from PYTHONPATH (build/python) or site-packages instead.
_here = os.path.dirname(os.path.abspath(__file__))
sys.path = [p for p in sys.path if os.path.abspath(p or ".") != _here]
import fsw  # noqa: E402

DEN = "/usr/share/doc/libvolpack1-dev/examples/brainsmall.den"


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("--frames", type=int, default=40)
    p.add_argument("--method", default="classic")
    p.add_argument("--size", type=int, default=512)
    p.add_argument("--threads", type=int, default=0)
    a = p.parse_args()

    if os.path.exists(DEN):
        vol, name, tf = fsw.load(DEN), "brainsmall.den", "grey-ramp"
    else:
        vol, name, tf = fsw.marschner_lobb(128), "marschner-lobb 128^3", "iso-solid"
    tf = fsw.TransferFunction.preset(tf)
    r = fsw.Renderer(vol, method=a.method, threads=a.threads)
    out = np.empty((a.size, a.size, 4), np.float32)
    size = (a.size, a.size)
    for i in range(3):  # warm-up: caches, page faults
        r.render(tf, azimuth=9 * i, elevation=20, size=size, out=out)
    wall, lib = [], []
    for i in range(a.frames):
        t0 = time.perf_counter()
        r.render(tf, azimuth=9 * i, elevation=20, size=size, out=out)
        wall.append((time.perf_counter() - t0) * 1e3)
        lib.append(r.stats["total_ms"])
    over = [w - c for w, c in zip(wall, lib)]
    res = {
        "volume": name,
        "dims": vol.dims,
        "method": a.method,
        "size": size,
        "frames": a.frames,
        "threads": a.threads,
        "python_ms_median": round(statistics.median(wall), 3),
        "python_ms_mean": round(statistics.fmean(wall), 3),
        "cpp_total_ms_median": round(statistics.median(lib), 3),
        "cpp_total_ms_mean": round(statistics.fmean(lib), 3),
        "overhead_ms_median": round(statistics.median(over), 3),
        "overhead_percent": round(100 * statistics.median(over) / statistics.median(lib), 2),
        "fsw_version": fsw.__version__,
    }
    print(json.dumps(res, indent=2))


if __name__ == "__main__":
    main()
