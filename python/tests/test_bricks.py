"""fsw.BrickRenderer and friends: slabs of a numpy volume rendered apart, composited in
fsw.compositing_order and warped once give fsw.Renderer's image (fsw/brick.hpp)."""
import numpy as np
import pytest

import fsw


def smooth(dims):
    x, y, z = np.meshgrid(*[np.arange(n) for n in dims], indexing="ij")
    t = 2 * np.pi / 24
    s = 0.5 + 0.2 * np.sin(t * x) * np.cos(2 * t * y) + 0.25 * np.cos(t * z + 0.3)
    return np.ascontiguousarray(s.transpose(2, 1, 0).astype(np.float32))  # a[z, y, x]


@pytest.mark.parametrize("method", ["classic", "preintegrated"])
@pytest.mark.parametrize("azimuth,elevation", [(30, 20), (95, 5), (200, -70)])
def test_slabs_give_the_renderers_image(method, azimuth, elevation):
    a = smooth((30, 26, 33))
    whole = fsw.volume(a)
    lo, hi = whole.value_range
    view = dict(azimuth=azimuth, elevation=elevation, size=(80, 64))
    want = fsw.Renderer(whole, method=method, ert=1).render("grey-ramp", **view)
    bricks = fsw.split_into_slabs(whole.dims, 3)
    assert [b.owned[0][2] for b in bricks] == [0, 11, 22]
    layers = []
    for b in bricks:
        part = fsw.volume(a[b.stored_slices], value_range=(lo, hi))
        layers.append(fsw.BrickRenderer(part, b, method=method, ert=1)
                      .render_layer("grey-ramp", **view))
    order = fsw.compositing_order(bricks, **view)
    assert sorted(order) == [0, 1, 2]
    inter = layers[order[0]].copy()
    for i in order[1:]:
        fsw.composite_behind(inter, layers[i])
    got = fsw.warp_intermediate(inter, whole.dims, **view)
    assert got.shape == want.shape
    assert want[..., 3].mean() > 0.05
    assert np.abs(got - want).max() < 1e-5


def test_bad_requests_name_what_is_wrong():
    a = smooth((12, 10, 16))
    b = fsw.split_into_slabs((12, 10, 16), 2)[0]
    with pytest.raises(fsw.InputError, match="not yet"):
        fsw.BrickRenderer(fsw.volume(a[b.stored_slices]), b, method="fourier")
    with pytest.raises(fsw.InputError, match="expected Brick::stored"):
        fsw.BrickRenderer(fsw.volume(a), b)
    with pytest.raises(fsw.InputError, match="parts"):
        fsw.split_into_slabs((12, 10, 16), 17)
    with pytest.raises(fsw.InputError):
        fsw.composite_behind(np.zeros((4, 4, 4), np.float32), np.zeros((4, 5, 4), np.float32))
    assert fsw.ert_brick_bound(1.0) == 0
    assert abs(fsw.ert_brick_bound(0.9) - 0.1) < 1e-15
