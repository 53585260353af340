"""fsw.Renderer: the done-criterion frame, options, out=, stats, the CLI's image."""
import json
import os
import shutil
import subprocess
import tempfile

import numpy as np
import pytest

import fsw
from conftest import cube


def test_done_criterion():
    a = np.zeros((64, 64, 64), np.uint8)
    a[16:48, 16:48, 16:48] = 200
    img = fsw.Renderer(fsw.volume(a), method="fourier").render(fsw.TransferFunction.preset("ct-bone"))
    assert img.shape == (512, 512, 4) and img.dtype == np.float32
    assert img[..., 3].max() > 0
    assert img.flags.c_contiguous


@pytest.mark.parametrize("method", ["fourier", "classic", "preintegrated", "spatial"])
def test_every_method(ml41, method):
    r = fsw.Renderer(ml41, method=method, threads=1)
    img = r.render("iso-solid", azimuth=30, elevation=20, size=(64, 48))
    assert img.shape == (48, 64, 4)
    assert 0 < img[..., 3].max() <= 1 + 1e-6
    assert np.all(img[..., :3] <= img[..., 3:] + 1e-5)  # premultiplied
    s = r.stats
    assert s["total_ms"] > 0 and s["samples"] > 0 and s["slices"] > 0
    assert set(s) >= {"composite_ms", "warp_ms", "preprocess_ms", "inter_width", "zoom"}
    assert r.method == method and r.backend == "cpu" and r.device is None
    assert method in repr(r)


def test_all_options_accepted(ml41):
    r = fsw.Renderer(ml41, method="fourier", step=0.25, zoom=2, window="hann", border=2,
                     precision="double", classify="preintegrated", lookup="bilinear",
                     table_size=64, shading=True, warp="bilinear", ert=0.95, threads=1,
                     skip_empty=False)
    o = r.options
    assert (o["step"], o["zoom"], o["window"], o["border"], o["precision"]) == \
        (0.25, 2, "hann", 2, "double")
    assert (o["classify"], o["lookup"], o["table_size"], o["shading"], o["warp"], o["ert"]) == \
        ("preintegrated", "bilinear", 64, True, "bilinear", 0.95)
    assert r.render("iso-solid", size=32)[..., 3].max() > 0
    p = fsw.Renderer(ml41, method="preintegrated", lookup="bilinear", buffer="image",
                     opacity_correction=False, table_size=128, threads=1)
    assert p.options["buffer"] == "image" and p.options["opacity_correction"] is False
    assert p.render("iso-solid", size=32)[..., 3].max() > 0
    s = fsw.Renderer(ml41, method="spatial", filter="do-c1-3ef", threads=1)
    assert s.options["filter"] == "do-c1-3ef"


@pytest.mark.parametrize("kw,words", [
    ({"stepp": 1}, ["stepp", "accepted"]),
    ({"step": -1}, ["step"]),
    ({"step": "big"}, ["step", "'big'"]),
    ({"zoom": 1000}, ["zoom"]),
    ({"window": "kaiser"}, ["window", "kaiser"]),
    ({"precision": "half"}, ["precision"]),
    ({"classify": "x"}, ["classify"]),
    ({"filter": "do-c1-3ef"}, ["filter", "spatial"]),
    ({"table_size": 1}, ["table_size", "2..4096"]),
    ({"table_size": 2.5}, ["table_size"]),
    ({"ert": 1.5}, ["ert"]),
    ({"threads": -2}, ["threads"]),
    ({"shading": "yes"}, ["shading"]),
    ({"warp": "sinc"}, ["sinc"]),
    ({"lookup": "linear"}, ["lookup"]),
    ({"method": "raytrace"}, ["raytrace"]),
    ({"backend": "cuda"}, ["cuda"]),
    ({"device": 0}, ["device", "opencl"]),
])
def test_bad_options(ml41, kw, words):
    with pytest.raises(fsw.InputError) as e:
        fsw.Renderer(ml41, **kw)
    for w in words:
        assert w in str(e.value), str(e.value)


def test_max_memory_bounds_what_a_renderer_holds(ml41):
    r = fsw.Renderer(ml41, method="classic", threads=1, max_memory=2**30)
    assert r.options["max_memory"] == 2**30
    assert r.render("iso-solid", size=32)[..., 3].max() > 0
    # The built-in volume's slice stack needs more than 1 KiB: refused before allocating.
    tiny = fsw.Renderer(ml41, method="classic", threads=1, max_memory=1024)
    with pytest.raises(fsw.InputError, match="memory budget"):
        tiny.render("iso-solid", size=32)
    with pytest.raises(fsw.InputError, match="max_memory"):
        fsw.Renderer(ml41, method="classic", max_memory=-1)


def test_option_of_another_method_refused(ml41):
    with pytest.raises(fsw.InputError, match="fourier"):
        fsw.Renderer(ml41, method="classic", step=0.25)


def test_bad_render_arguments(ml41):
    r = fsw.Renderer(ml41, method="classic", threads=1)
    with pytest.raises(fsw.InputError, match="size"):
        r.render("iso-solid", size=(0, 10))
    with pytest.raises(fsw.InputError, match="magnify"):
        r.render("iso-solid", magnify=-1)
    with pytest.raises(fsw.InputError, match="no-such-preset"):
        r.render("no-such-preset")
    with pytest.raises(TypeError):
        r.render("iso-solid", colour="red")


def test_out_reuse(ml41):
    r = fsw.Renderer(ml41, method="classic", threads=1)
    out = np.full((40, 50, 4), 7, np.float32)
    got = r.render("iso-solid", azimuth=10, size=(50, 40), out=out)
    assert got is out
    fresh = r.render("iso-solid", azimuth=10, size=(50, 40))
    assert np.array_equal(out, fresh)
    r.render("iso-solid", azimuth=70, size=(50, 40), out=out)  # another frame in the same array
    assert np.array_equal(out, r.render("iso-solid", azimuth=70, size=(50, 40)))
    for bad in (np.zeros((40, 50, 4), np.float64), np.zeros((50, 40, 4), np.float32),
                np.zeros((40, 50, 4), np.float32, order="F"), np.zeros((40, 50, 3), np.float32),
                [[0.0]]):
        with pytest.raises(fsw.InputError, match="out="):
            r.render("iso-solid", size=(50, 40), out=bad)
    ro = np.zeros((40, 50, 4), np.float32)
    ro.flags.writeable = False
    with pytest.raises(fsw.InputError, match="writeable"):
        r.render("iso-solid", size=(50, 40), out=ro)


def test_array_accepted_as_volume():
    a = cube(24)
    r = fsw.Renderer(a, method="classic", threads=1)
    assert np.array_equal(r.render("grey-ramp", size=64),
                          fsw.Renderer(fsw.volume(a), method="classic", threads=1)
                          .render("grey-ramp", size=64))
    assert r.volume.dims == (28, 26, 24)


def test_invalidate_with_another_volume(ml41):
    r = fsw.Renderer(cube(24), method="classic", threads=1)
    r.invalidate(ml41)
    assert r.volume is not None and r.volume.dims == (41, 41, 41)
    assert np.array_equal(r.render("iso-solid", size=64),
                          fsw.Renderer(ml41, method="classic", threads=1).render("iso-solid", size=64))


def test_transfer_function_file_in_data_units():
    a = cube(24, np.int16, value=1000)
    doc = {"units": "data", "points": [{"x": 0, "rgb": [0, 0, 0], "alpha": 0},
                                       {"x": 1000, "rgb": [1, 1, 1], "alpha": 1}]}
    with tempfile.TemporaryDirectory() as d:
        p = os.path.join(d, "tf.json")
        with open(p, "w") as f:
            json.dump(doc, f)
        r = fsw.Renderer(a, method="classic", threads=1)
        ramp = fsw.TransferFunction([{"x": 0, "rgb": [0, 0, 0], "alpha": 0},
                                     {"x": 1, "rgb": [1, 1, 1], "alpha": 1}])
        assert np.array_equal(r.render(p, size=64), r.render(ramp, size=64))


def test_save_and_read_image(ml41):
    img = fsw.Renderer(ml41, method="classic", threads=1).render("iso-solid", size=(40, 30))
    with tempfile.TemporaryDirectory() as d:
        for ext in ("png", "exr", "tif"):
            p = os.path.join(d, "x." + ext)
            fsw.save_image(img, p)
            back = fsw.read_image(p)
            assert back.shape == img.shape
            if ext == "exr":
                assert np.array_equal(back, img)
        with pytest.raises(fsw.InputError, match="extension|expected"):
            fsw.save_image(img, os.path.join(d, "x.unknown"))
        with pytest.raises(fsw.InputError, match="height, width, 4"):
            fsw.save_image(np.zeros((4, 4)), os.path.join(d, "y.png"))


def test_version_and_devices():
    assert fsw.__version__ == fsw.header_version
    assert fsw.__version__.count(".") == 2
    devs = fsw.devices()
    assert isinstance(devs, list)
    for d in devs:
        assert {"index", "name", "platform", "type"} <= set(d)


def test_opencl_if_present(ml41):
    if not fsw.devices():
        pytest.skip("no OpenCL device")
    r = fsw.Renderer(ml41, method="classic", backend="opencl", device=0)
    assert r.backend == "opencl" and r.device
    assert r.render("iso-solid", size=64)[..., 3].max() > 0
    with pytest.raises(fsw.InputError, match="device|index"):
        fsw.Renderer(ml41, backend="opencl", device=999)


def test_help_reads_well():
    doc = fsw.Renderer.__doc__
    for w in ("method", "backend", "step", "table_size", "GIL"):
        assert w in doc
    assert "premultiplied" in fsw.Renderer.render.__doc__
    assert "a[z, y, x]" in fsw.volume.__doc__ and "copy" in fsw.volume.__doc__
    assert fsw.Renderer.__module__ == "fsw"


def oiio():
    try:
        import OpenImageIO
        return OpenImageIO
    except ImportError:
        return None


@pytest.mark.skipif(not os.environ.get("FSW_CLI"), reason="FSW_CLI (the fsw tool) not set")
def test_same_image_as_the_cli():
    """The CLI's float EXR of a raw file equals fsw.load(file) rendered with the same settings
    (read back with OpenImageIO's Python module; fsw.read_image when that is absent)."""
    a = cube(28, np.uint16, value=3000)
    nz, ny, nx = a.shape
    with tempfile.TemporaryDirectory() as d:
        raw, exr = os.path.join(d, "v.raw"), os.path.join(d, "cli.exr")
        a.tofile(raw)
        subprocess.run([os.environ["FSW_CLI"], "render", raw, "--dims", str(nx), str(ny),
                        str(nz), "--type", "uint16", "--method", "classic", "--size", "96x80",
                        "--background", "none", "--threads", "1", "-q", "-o", exr], check=True)
        mod = oiio()
        if mod is not None:
            inp = mod.ImageInput.open(exr)
            assert inp.spec().format == mod.FLOAT
            cli = inp.read_image("float")
            inp.close()
        else:
            cli = fsw.read_image(exr)
        # The CLI's defaults: azimuth 30, elevation 20, grey-ramp for a file.
        r = fsw.Renderer(fsw.load(raw, dims=(nx, ny, nz), dtype="uint16"), method="classic",
                         threads=1)
        mine = r.render("grey-ramp", azimuth=30, elevation=20, size=(96, 80))
        assert cli.shape == mine.shape
        assert np.array_equal(cli, mine)
        assert np.array_equal(mine, fsw.Renderer(fsw.volume(a), method="classic", threads=1)
                              .render("grey-ramp", azimuth=30, elevation=20, size=(96, 80)))
        if mod is None:
            pytest.skip("OpenImageIO's Python module absent: compared through fsw.read_image")
