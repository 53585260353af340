"""fsw.volume, fsw.load, fsw.marschner_lobb: axis order, zero copy, dtypes, bad inputs."""
import os
import tempfile

import numpy as np
import pytest

import fsw
from conftest import cube

SIZE = (96, 80)
TF = "grey-ramp"


def render(vol, method="classic", **kw):
    return fsw.Renderer(vol, method=method, threads=1).render(TF, azimuth=30, elevation=20,
                                                               size=SIZE, **kw)


def test_axis_order_and_properties():
    a = np.zeros((5, 6, 7), np.uint16)  # a[z, y, x]
    a[4, 5, 6] = 9
    v = fsw.volume(a, spacing=(1, 2, 3))
    assert v.dims == (7, 6, 5)
    assert v.shape == (5, 6, 7)
    assert v.strides == (1, 7, 42)
    assert v.spacing == (1.0, 2.0, 3.0)
    assert v.value_range == (0.0, 9.0)
    assert v.dtype == np.uint16
    assert not v.copied
    assert v.array is a
    f = fsw.volume(np.asfortranarray(a))
    assert f.dims == (7, 6, 5) and f.strides == (30, 5, 1) and not f.copied
    assert "dims=(7, 6, 5)" in repr(v)


def test_zero_copy_new_renderer_sees_change(cube_u8):
    a = cube_u8
    v = fsw.volume(a)
    before = render(v)
    a[:, :, : a.shape[2] // 2] = 0  # change the array behind the view
    after = render(v)  # a renderer made afterwards on the same view
    assert not np.array_equal(before, after)
    # The same as a fresh view of a copy of the changed data: the view reads the memory.
    assert np.array_equal(after, render(fsw.volume(a.copy(), value_range=v.value_range)))


def test_zero_copy_invalidate(cube_u8):
    a = cube_u8
    v = fsw.volume(a)
    r = fsw.Renderer(v, method="classic", threads=1)
    before = r.render(TF, azimuth=30, size=SIZE)
    a[a > 0] = 100
    assert np.array_equal(before, r.render(TF, azimuth=30, size=SIZE))  # read once
    r.invalidate()
    after = r.render(TF, azimuth=30, size=SIZE)
    assert not np.array_equal(before, after)
    fresh = fsw.Renderer(fsw.volume(a.copy(), value_range=v.value_range), method="classic",
                         threads=1).render(TF, azimuth=30, size=SIZE)
    assert np.array_equal(after, fresh)


def test_volume_keeps_array_alive():
    v = fsw.volume(cube() * 1)  # the only reference to the array is the volume's
    import gc
    gc.collect()
    img = render(v)
    assert img[..., 3].max() > 0


def test_update_range():
    a = cube()
    v = fsw.volume(a)
    a[a == 200] = 250
    assert v.value_range == (0.0, 200.0)
    v.update_range()
    assert v.value_range == (0.0, 250.0)


def layouts(a):
    """The same a[z, y, x] values in other memory layouts: (name, array, copied)."""
    nz, ny, nx = a.shape
    yield "fortran", np.asfortranarray(a), False
    yield "x slowest", np.ascontiguousarray(a.transpose(2, 1, 0)).transpose(2, 1, 0), False
    big = np.zeros((2 * nz, ny + 1, nx + 3), a.dtype)
    big[::2, 1:, 1:nx + 1] = a
    yield "strided slice", big[::2, 1:, 1:nx + 1], False
    yield "byte-swapped", a.astype(a.dtype.newbyteorder("S")), a.dtype.itemsize > 1
    yield "reversed", np.ascontiguousarray(a[::-1])[::-1], True
    if a.dtype == np.float32:  # a list of floats: float64, converted back to float32
        yield "list", a.tolist(), True


@pytest.mark.parametrize("dtype", [np.uint8, np.uint16, np.int16, np.float32, np.int8, np.int32,
                                   np.uint32, np.float64])
@pytest.mark.parametrize("method", ["classic", "fourier"])
def test_layouts_render_bit_for_bit(dtype, method):
    a = cube(24, dtype, value=100)  # int8 holds it
    ref_vol = fsw.volume(a)
    assert not ref_vol.copied
    ref = render(ref_vol, method)
    assert ref[..., 3].max() > 0
    for name, b, copied in layouts(a):
        v = fsw.volume(b)
        assert v.copied == copied, name
        assert v.dims == ref_vol.dims and v.value_range == ref_vol.value_range, name
        assert np.array_equal(render(v, method), ref), f"{np.dtype(dtype).name} {name}"


@pytest.mark.parametrize("src,dst", [(np.float16, np.float32), (np.bool_, np.uint8)])
def test_converted_dtypes(src, dst):
    a = cube(24, np.uint8, value=1 if src is np.bool_ else 100).astype(src)
    v = fsw.volume(a)
    assert v.copied and v.dtype == dst
    assert np.array_equal(render(v), render(fsw.volume(a.astype(dst))))


def test_dtypes_agree():
    """Integer data of the same values renders the same in every accepted dtype."""
    imgs = [render(fsw.volume(cube(24, t, value=100))) for t in (np.uint8, np.uint16, np.int16, np.float32,
                                                      np.int8, np.int32, np.uint32, np.float64)]
    for img in imgs[1:]:
        np.testing.assert_allclose(img, imgs[0], atol=1e-6)


@pytest.mark.parametrize("bad,words", [
    (np.zeros((4, 4), np.uint8), ["2 dimensions", "(4, 4)"]),
    (np.zeros((2, 2, 2, 2), np.uint8), ["4 dimensions"]),
    (np.zeros((0, 4, 4), np.uint8), ["empty"]),
    (np.zeros((2, 2, 2), object), ["dtype object", "uint8, int8, uint16, int16, uint32, int32"]),
    (np.zeros((2, 2, 2), np.int64), ["dtype int64", "astype"]),
    (np.zeros((2, 2, 2), np.uint64), ["dtype uint64"]),
    (np.zeros((2, 2, 2), np.complex64), ["dtype complex64"]),
])
def test_bad_arrays(bad, words):
    with pytest.raises(fsw.InputError) as e:
        fsw.volume(bad)
    for w in words:
        assert w in str(e.value)


def test_nan_and_inf_name_the_voxel():
    a = np.zeros((3, 4, 5), np.float32)
    a[2, 1, 3] = np.nan  # z=2, y=1, x=3
    with pytest.raises(fsw.InputError, match=r"\(3, 1, 2\)"):
        fsw.volume(a)
    a[2, 1, 3] = np.inf
    with pytest.raises(fsw.InputError, match="3, 1, 2"):
        fsw.volume(a)
    fsw.volume(a, value_range=(0, 1))  # a given range skips the scan


@pytest.mark.parametrize("dtype", [np.int8, np.int32, np.uint32, np.float64])
def test_new_dtypes_read_in_place_and_round_trip(dtype):
    info = np.iinfo(dtype) if np.dtype(dtype).kind in "iu" else np.finfo(dtype)
    lo, hi = (info.min, info.max) if np.dtype(dtype).kind in "iu" else (-1e300, 1e300)
    a = np.zeros((3, 4, 5), dtype)
    a[0, 0, 0], a[2, 3, 4] = lo, hi
    v = fsw.volume(a)
    assert not v.copied and v.dtype == dtype and v.array is a
    assert v.value_range == (float(lo), float(hi))
    with tempfile.TemporaryDirectory() as d:
        raw = os.path.join(d, "v.raw")
        a.tofile(raw)
        w = fsw.load(raw, dims=(5, 4, 3), dtype=np.dtype(dtype).name)
        assert w.dtype == dtype and np.array_equal(w.array, a)
        assert w.frames == 1 and w.components == 1 and w.nan_count == 0


@pytest.mark.parametrize("dtype", [np.float32, np.float64])
def test_nan_transparent_renders_as_the_minimum(dtype):
    a = cube(24, dtype, value=100).astype(dtype) + 10
    b = a.copy()
    a[:8, :, 12:] = np.nan
    b[:8, :, 12:] = np.nanmin(a)
    with pytest.raises(fsw.InputError, match="NaN"):
        fsw.volume(a)  # refused by default
    v = fsw.volume(a, nan="transparent")
    count = int(np.isnan(a).sum())
    assert count > 1000 and v.nan_count == count
    assert v.value_range == fsw.volume(b).value_range
    for method in ("classic", "fourier", "preintegrated", "spatial"):
        assert np.array_equal(render(v, method), render(fsw.volume(b), method)), method
    with pytest.raises(fsw.InputError, match="nan"):
        fsw.volume(a, nan="maybe")
    with tempfile.TemporaryDirectory() as d:
        raw = os.path.join(d, "nan.raw")
        a.tofile(raw)
        nz, ny, nx = a.shape
        w = fsw.load(raw, dims=(nx, ny, nz), dtype=np.dtype(dtype).name)
        assert w.nan_count == count and np.array_equal(w.array, b)
        with pytest.raises(fsw.InputError, match="NaN"):
            fsw.load(raw, dims=(nx, ny, nz), dtype=np.dtype(dtype).name, nan="refuse")


def test_load_one_frame_of_a_4d_nrrd():
    frames = np.stack([cube(8, np.int16, value=10 * (f + 1)) for f in range(3)])  # [t, z, y, x]
    with tempfile.TemporaryDirectory() as d:
        p = os.path.join(d, "t.nrrd")
        with open(p, "wb") as f:
            nz, ny, nx = frames.shape[1:]
            f.write(f"NRRD0004\ntype: short\ndimension: 4\nsizes: {nx} {ny} {nz} 3\n"
                    "endian: little\nencoding: raw\n\n".encode())
            f.write(frames.astype("<i2").tobytes())
        for t in range(3):
            v = fsw.load(p, frame=t)
            assert v.frames == 3 and np.array_equal(v.array, frames[t])
        with pytest.raises(fsw.InputError, match="frame 3 is out of range: the file has 3 frames"):
            fsw.load(p, frame=3)


@pytest.mark.parametrize("spacing", [(-1, 1, 1), (1, 0, 1), (1, 1, float("nan")), (1, 2), "x"])
def test_bad_spacing(spacing):
    with pytest.raises(fsw.InputError, match="spacing"):
        fsw.volume(cube(), spacing=spacing)


def test_bad_range():
    with pytest.raises(fsw.InputError):
        fsw.volume(cube(), value_range=(2, 1))
    with pytest.raises(fsw.InputError, match="value_range"):
        fsw.volume(cube(), value_range=(1,))


def test_input_error_is_value_error():
    assert issubclass(fsw.InputError, ValueError)
    assert issubclass(fsw.InputError, fsw.Error)
    assert issubclass(fsw.Error, RuntimeError)
    assert issubclass(fsw.Cancelled, fsw.Error)


def test_load_raw_and_nrrd_like_the_array():
    a = cube(20, np.uint16, value=1000)
    with tempfile.TemporaryDirectory() as d:
        raw = os.path.join(d, "v.raw")
        a.tofile(raw)  # C order a[z, y, x]: x fastest in the file
        nz, ny, nx = a.shape
        v = fsw.load(raw, dims=(nx, ny, nz), dtype="uint16", spacing=(1, 1, 2))
        assert v.dims == (nx, ny, nz) and v.dtype == np.uint16 and v.spacing == (1, 1, 2)
        assert np.array_equal(v.array, a)
        assert np.array_equal(render(v), render(fsw.volume(a, spacing=(1, 1, 2))))
        big = os.path.join(d, "b.raw")
        a.astype(">u2").tofile(big)
        vb = fsw.load(big, dims=(nx, ny, nz), dtype=np.uint16, endian="big")
        assert np.array_equal(vb.array, a)
        with pytest.raises(fsw.InputError, match="v.raw"):
            fsw.load(raw)  # raw needs dims
        with pytest.raises(fsw.InputError):
            fsw.load(raw, dims=(nx, ny, nz + 1), dtype="uint16")  # truncated
        with pytest.raises(fsw.InputError, match="give dims"):
            fsw.load(raw, dtype="uint16")
        with pytest.raises(fsw.InputError, match="endian"):
            fsw.load(raw, dims=(nx, ny, nz), endian="middle")
        with pytest.raises(fsw.InputError, match="nothing.nrrd"):
            fsw.load(os.path.join(d, "nothing.nrrd"))


DEN = "/usr/share/doc/libvolpack1-dev/examples/brainsmall.den"


@pytest.mark.skipif(not os.path.exists(DEN), reason="libvolpack1-dev's brainsmall.den absent")
def test_load_den():
    v = fsw.load(DEN)
    assert v.dtype == np.uint8 and min(v.dims) > 1


def test_marschner_lobb(ml41):
    assert ml41.dims == (41, 41, 41) and ml41.dtype == np.float32
    assert ml41.value_range == (0.0, 1.0)
    arr = ml41.array
    assert arr.shape == (41, 41, 41) and 0 <= arr.min() and arr.max() <= 1
    with pytest.raises(fsw.InputError):
        fsw.marschner_lobb(1)
