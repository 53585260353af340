"""fsw: Fourier-domain and pre-integrated shear-warp volume rendering.

    import fsw, numpy as np
    a = np.zeros((64, 64, 64), np.uint8); a[16:48, 16:48, 16:48] = 200   # a[z, y, x]
    r = fsw.Renderer(fsw.volume(a), method="fourier")                     # reads it once
    img = r.render(fsw.TransferFunction.preset("ct-bone"), azimuth=30)    # (512, 512, 4)
    fsw.save_image(img, "cube.png")

Volumes: fsw.volume(array) views a numpy array without copying it (a[z, y, x], x fastest in
C order); fsw.load(path) reads .nrrd/.nhdr, .nii(.gz), .mhd/.mha, .den or raw files;
fsw.marschner_lobb(n) is the classic test volume.
Rendering: fsw.Renderer(volume, method, backend, device, **options) and Renderer.render();
images are (height, width, 4) float32 arrays of premultiplied RGBA, row 0 at the top.
Bricks (sort-last, e.g. one per mpi4py rank): fsw.split_into_slabs, fsw.BrickRenderer,
fsw.compositing_order, fsw.composite_behind, fsw.warp_intermediate (fsw/brick.hpp).
Errors: fsw.InputError (a ValueError) for bad input, fsw.Cancelled, fsw.Error (a
RuntimeError) for the rest; each carries the library's message.
"""

from ._fsw import (  # noqa: F401
    Brick,
    BrickRenderer,
    Cancelled,
    Error,
    InputError,
    Renderer,
    TransferFunction,
    Volume,
    __version__,
    brick_ghost_layers,
    clfft_version,
    composite_behind,
    compositing_order,
    devices,
    ert_brick_bound,
    header_version,
    load,
    marschner_lobb,
    read_image,
    save_image,
    split_into_slabs,
    volume,
    warp_intermediate,
)

__all__ = [
    "Brick",
    "BrickRenderer",
    "Cancelled",
    "Error",
    "InputError",
    "Renderer",
    "TransferFunction",
    "Volume",
    "__version__",
    "brick_ghost_layers",
    "clfft_version",
    "composite_behind",
    "compositing_order",
    "devices",
    "ert_brick_bound",
    "load",
    "marschner_lobb",
    "read_image",
    "save_image",
    "split_into_slabs",
    "volume",
    "warp_intermediate",
]
