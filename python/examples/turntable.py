#!/usr/bin/env python3
"""A 36-frame turntable of a volume: a contact sheet PNG and an animated GIF (matplotlib, Agg).

    PYTHONPATH=build/python /usr/bin/python3 python/examples/turntable.py [VOLUME] \
        [--method classic] [--tf grey-ramp] [--size 256] [--out turntable]

VOLUME: any file fsw.load reads (.nrrd, .nii, .mhd, .den, ...); default: the built-in
Marschner-Lobb volume (fsw.marschner_lobb(41)) with the iso-solid transfer function.
Writes OUT.png (a 6 x 6 sheet of the frames) and OUT.gif.
"""
import argparse
import time

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
from matplotlib import animation  # noqa: E402
import numpy as np  # noqa: E402

import fsw  # noqa: E402


def over_black(img):
    """Premultiplied RGBA over black is its RGB; clipped for display."""
    return np.clip(img[..., :3], 0, 1)


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("volume", nargs="?", help="volume file (default: Marschner-Lobb 41^3)")
    p.add_argument("--method", default="fourier",
                   help="fourier, classic, preintegrated or spatial (default fourier)")
    p.add_argument("--tf", help="preset or JSON file (default: iso-solid for the built-in "
                                "volume, grey-ramp for a file)")
    p.add_argument("--size", type=int, default=256, help="frame width and height in pixels")
    p.add_argument("--frames", type=int, default=36)
    p.add_argument("--elevation", type=float, default=20)
    p.add_argument("--out", default="turntable", help="output prefix (OUT.png, OUT.gif)")
    a = p.parse_args()

    vol = fsw.load(a.volume) if a.volume else fsw.marschner_lobb(41)
    tf = a.tf or ("grey-ramp" if a.volume else "iso-solid")
    renderer = fsw.Renderer(vol, method=a.method)
    frames = np.empty((a.frames, a.size, a.size, 4), np.float32)
    t0 = time.perf_counter()
    for i in range(a.frames):
        renderer.render(tf, azimuth=360.0 * i / a.frames, elevation=a.elevation,
                        size=(a.size, a.size), out=frames[i])
    dt = time.perf_counter() - t0
    print(f"{vol!r}: {a.frames} frames ({a.method}, {a.size}^2) in {dt:.2f} s, "
          f"{1000 * dt / a.frames:.1f} ms per frame")

    cols = int(np.ceil(np.sqrt(a.frames)))
    rows = int(np.ceil(a.frames / cols))
    fig, axes = plt.subplots(rows, cols, figsize=(1.6 * cols, 1.6 * rows), facecolor="black")
    for i, ax in enumerate(np.ravel(axes)):
        ax.axis("off")
        if i < a.frames:
            ax.imshow(over_black(frames[i]))
            ax.set_title(f"{360 * i // a.frames}\N{DEGREE SIGN}", color="white", fontsize=7)
    fig.tight_layout(pad=0.3)
    fig.savefig(a.out + ".png", dpi=100, facecolor="black")
    plt.close(fig)

    fig = plt.figure(figsize=(a.size / 100, a.size / 100), dpi=100)
    ax = fig.add_axes([0, 0, 1, 1])
    ax.axis("off")
    shown = ax.imshow(over_black(frames[0]))

    def frame(i):
        shown.set_data(over_black(frames[i]))
        return (shown,)

    anim = animation.FuncAnimation(fig, frame, frames=a.frames, blit=True)
    anim.save(a.out + ".gif", writer=animation.PillowWriter(fps=12))
    plt.close(fig)
    print(f"wrote {a.out}.png and {a.out}.gif")


if __name__ == "__main__":
    main()
