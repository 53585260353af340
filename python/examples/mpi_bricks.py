#!/usr/bin/env python3
"""Sort-last rendering with mpi4py: each rank renders one z-slab of a volume, rank 0 composites
the layers front to back and warps once (fsw.BrickRenderer; fsw-mpi does the same in C++).

    mpirun -np 4 env PYTHONPATH=build/python /usr/bin/python3 python/examples/mpi_bricks.py \
        [VOLUME] [--method classic] [--tf grey-ramp] [--size 512] [--out bricks.png]

VOLUME: any file fsw.load reads (each rank loads it and keeps its slab; fsw-mpi reads only
the slab of raw, NRRD, NIfTI and MetaImage files); default: the built-in Marschner-Lobb
volume with the iso-solid transfer function. Early ray termination is off (--ert 1), so the
image is one renderer's within 1e-5.
"""
import argparse

import numpy as np
from mpi4py import MPI

import fsw


def main():
    p = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    p.add_argument("volume", nargs="?")
    p.add_argument("--method", default="classic", help="classic or preintegrated")
    p.add_argument("--tf", help="preset or JSON file (default iso-solid / grey-ramp)")
    p.add_argument("--size", type=int, default=512)
    p.add_argument("--azimuth", type=float, default=30)
    p.add_argument("--elevation", type=float, default=20)
    p.add_argument("--ert", type=float, default=1.0)
    p.add_argument("--out", default="bricks.png", help=".png, .exr (float) or .tif")
    a = p.parse_args()
    comm = MPI.COMM_WORLD
    rank, size = comm.Get_rank(), comm.Get_size()

    whole = fsw.load(a.volume) if a.volume else fsw.marschner_lobb(41)
    tf = a.tf or ("grey-ramp" if a.volume else "iso-solid")
    bricks = fsw.split_into_slabs(whole.dims, size)
    mine = bricks[rank]
    part = fsw.volume(whole.array[mine.stored_slices], spacing=whole.spacing,
                      value_range=whole.value_range)
    view = dict(azimuth=a.azimuth, elevation=a.elevation, size=a.size)
    layer = fsw.BrickRenderer(part, mine, method=a.method, ert=a.ert).render_layer(tf, **view)

    layers = comm.gather(layer, root=0)  # direct send would scale better (fsw-mpi does)
    if rank == 0:
        order = fsw.compositing_order(bricks, spacing=whole.spacing, **view)
        inter = layers[order[0]].copy()
        for i in order[1:]:
            fsw.composite_behind(inter, layers[i])
        img = fsw.warp_intermediate(inter, whole.dims, whole.spacing, **view)
        fsw.save_image(img, a.out)
        print("mpi_bricks: %d ranks, %s, wrote %s" % (size, a.method, a.out))


if __name__ == "__main__":
    main()
