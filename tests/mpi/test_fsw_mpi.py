"""fsw-mpi against fsw render (CTest label mpi): `mpirun -np P fsw-mpi render` on P = 1..4 ranks
(OpenMPI on loopback and shared memory, oversubscribed) gives the one-process image within 1e-5
(max abs, premultiplied RGBA) for every method bricks render, with early ray termination off;
with it on, within the bound of fsw/brick.hpp; a brick that fails to read stops every rank with
one message naming it; the Fourier method is refused as not yet.

Run: /usr/bin/python3 test_fsw_mpi.py FSW FSW_MPI [unittest names...]
"""
import json
import os
import subprocess
import sys
import tempfile
import unittest

import numpy as np
import OpenImageIO as oiio

FSW = FSW_MPI = None
MPIRUN = ["mpirun", "--oversubscribe", "--mca", "btl", "self,vader",
          "--mca", "oob_tcp_if_include", "lo"]
if os.geteuid() == 0:
    MPIRUN.insert(1, "--allow-run-as-root")
ENGINE = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "..", "shared",
                      "data", "engine.nii.gz")
TIMEOUT = 180  # seconds: a rank left waiting on one that gave up fails the test, not CI


def smooth_volume(dims, dtype):
    """Low frequencies on a grid of dims (x, y, z), values in [0, 1] (as uint8: 0..255)."""
    x, y, z = np.meshgrid(*[np.arange(n) for n in dims], indexing="ij")
    t = 2 * np.pi / 24
    s = (0.5 + 0.2 * np.sin(t * x) * np.cos(2 * t * y) + 0.25 * np.cos(t * z + 0.3)
         + 0.05 * np.sin(t * (x + y + z)))
    s = s.transpose(2, 1, 0)  # z slowest, x fastest
    return np.round(255 * s).astype(np.uint8) if dtype == np.uint8 else s.astype(dtype)


def write_nrrd(path, vol, spacing):
    kind = {np.dtype(np.uint8): "uint8", np.dtype(np.float32): "float"}[vol.dtype]
    nz, ny, nx = vol.shape
    header = ("NRRD0004\ntype: %s\ndimension: 3\nsizes: %d %d %d\nencoding: raw\n"
              "endian: little\nspacings: %g %g %g\n\n" % ((kind, nx, ny, nz) + tuple(spacing)))
    with open(path, "wb") as f:
        f.write(header.encode())
        f.write(vol.astype(vol.dtype.newbyteorder("<")).tobytes())


def read_exr(path):
    buf = oiio.ImageBuf(path)
    if buf.has_error:
        raise AssertionError(path + ": " + buf.geterror())
    return buf.get_pixels(oiio.FLOAT)


def run(cmd):
    return subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                          timeout=TIMEOUT)


class FswMpi(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.TemporaryDirectory(prefix="fsw_mpi_")
        cls.coded = os.path.join(cls.dir.name, "coded.nrrd")
        cls.floats = os.path.join(cls.dir.name, "floats.nrrd")
        write_nrrd(cls.coded, smooth_volume((37, 29, 41), np.uint8), (1.0, 1.2, 0.9))
        write_nrrd(cls.floats, smooth_volume((33, 30, 36), np.float32), (1, 1, 1))

    @classmethod
    def tearDownClass(cls):
        cls.dir.cleanup()

    def render_one(self, volume, args, name):
        out = os.path.join(self.dir.name, name + "-one.exr")
        r = run([FSW, "render", volume, "-o", out, "--background", "none", "-q"] + args)
        self.assertEqual(r.returncode, 0, r.stderr)
        return read_exr(out)

    def render_mpi(self, volume, args, ranks, name):
        out = os.path.join(self.dir.name, "%s-mpi%d.exr" % (name, ranks))
        r = run(MPIRUN + ["-np", str(ranks), FSW_MPI, "render", volume, "-o", out,
                          "--background", "none", "-q"] + args)
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        return read_exr(out)

    def same_image(self, method, extra):
        views = [["--azimuth", "30", "--elevation", "20"], ["--azimuth", "95", "--elevation", "5"],
                 ["--azimuth", "200", "--elevation", "-70"]]
        for volume, shading in ((self.coded, []), (self.floats, ["--shading"])):
            for n, view in enumerate(views):
                args = ["--method", method, "--ert", "1", "--size", "160x128"] + extra + view
                args += shading
                name = "%s-%s-%d" % (method, os.path.basename(volume), n)
                one = self.render_one(volume, args, name)
                self.assertGreater(one[..., 3].mean(), 0.05, "the test image is nearly empty")
                for ranks in (1, 2, 3, 4):
                    got = self.render_mpi(volume, args, ranks, name)
                    err = float(np.abs(got - one).max())
                    self.assertLess(err, 1e-5, "%s, %d ranks: max %g" % (name, ranks, err))

    def test_classic_gives_the_one_process_image(self):
        self.same_image("classic", [])

    def test_preintegrated_gives_the_one_process_image(self):
        self.same_image("preintegrated", ["--lookup", "bilinear"])

    def test_early_ray_termination_stays_within_the_bound(self):
        # fsw/brick.hpp: 1 - t per channel of the intermediate image; the bilinear warp's
        # weights are positive and sum to 1, so the image keeps the bound.
        t = 0.9
        bound = 1 - t
        for method in ("classic", "preintegrated"):
            args = ["--method", method, "--ert", str(t), "--warp", "bilinear", "--tf", "iso-solid",
                    "--size", "160x128"]
            one = self.render_one(self.coded, args, method + "-ert")
            got = self.render_mpi(self.coded, args, 3, method + "-ert")
            self.assertLessEqual(float(np.abs(got - one).max()), bound + 1e-5, method)

    def test_only_the_layers_covered_rectangles_travel(self):
        # Seen along x, each z-slab covers a band of the intermediate image: a rank sends the
        # part of that band in each other rank's rows, not its whole layer.
        args = ["--method", "classic", "--ert", "1", "--size", "160x128", "--azimuth", "90",
                "--elevation", "0"]
        one = self.render_one(self.coded, args, "edge-on")
        report = os.path.join(self.dir.name, "edge-on.json")
        got = self.render_mpi(self.coded, args + ["--report", report], 4, "edge-on")
        self.assertLess(float(np.abs(got - one).max()), 1e-5)
        with open(report) as f:
            rep = json.load(f)
        w, h = rep["intermediate"]
        full = 4 * (3 / 4) * w * h * 16 + (3 / 4) * w * h * 16  # whole layers and bands
        sent = sum(r["bytes_sent"] for r in rep["per_rank"])
        self.assertGreater(sent, 0)
        self.assertLess(sent, 0.6 * full, "sent %d of %d bytes" % (sent, full))

    def test_a_brick_that_fails_to_read_stops_every_rank_with_one_message(self):
        vol = smooth_volume((20, 18, 24), np.float32)
        vol[-1, 5, 7] = np.inf  # the last slice: only the last rank's brick holds it
        raw = os.path.join(self.dir.name, "inf.raw")
        vol.tofile(raw)
        out = os.path.join(self.dir.name, "inf.exr")
        r = run(MPIRUN + ["-np", "4", FSW_MPI, "render", raw, "--dims", "20", "18", "24",
                          "--type", "float32", "--method", "classic", "-o", out])
        self.assertEqual(r.returncode, 2, r.stderr)
        lines = [l for l in r.stderr.splitlines() if l.startswith("fsw-mpi: rank")]
        self.assertEqual(len(lines), 1, r.stderr)
        self.assertIn("rank 3 of 4", lines[0])
        self.assertIn(raw, lines[0])
        self.assertIn("Inf", lines[0])
        self.assertFalse(os.path.exists(out))

    def test_slabs_all_nan_take_the_finite_range_of_the_others(self):
        # NaN is no data (--nan transparent): a slab holding nothing else must not widen the
        # whole range the transfer function maps (its own range would be {0, 0}).
        vol = smooth_volume((16, 16, 16), np.float32) * 100 + 100
        vol[8:] = np.nan  # z >= 8: the last ranks' slabs of 4 are all NaN
        path = os.path.join(self.dir.name, "half_nan.nrrd")
        write_nrrd(path, vol, (1, 1, 1))
        for method in ("classic", "preintegrated"):
            args = ["--method", method, "--ert", "1", "--size", "96x96"]
            one = self.render_one(path, args, "nan-" + method)
            self.assertGreater(one[..., 3].mean(), 0.01)
            for ranks in (3, 4):
                got = self.render_mpi(path, args, ranks, "nan-" + method)
                self.assertLess(float(np.abs(got - one).max()), 1e-5, "%s %d" % (method, ranks))

    def test_a_report_that_cannot_be_written_is_refused_before_rendering(self):
        r = run(MPIRUN + ["-np", "2", FSW_MPI, "render", self.coded, "--method", "classic",
                          "--report", "/nonexistent-dir/r.json",
                          "-o", os.path.join(self.dir.name, "r.png")])
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("--report /nonexistent-dir/r.json: cannot write the report", r.stderr)

    def test_the_fourier_method_is_not_yet_over_mpi(self):
        r = run(MPIRUN + ["-np", "2", FSW_MPI, "render", self.coded, "-o",
                          os.path.join(self.dir.name, "f.png")])
        self.assertEqual(r.returncode, 2, r.stderr)
        self.assertIn("--method fourier: not yet over MPI", r.stderr)
        self.assertEqual(r.stderr.count("fsw-mpi: rank"), 1, r.stderr)

    def test_the_mpi4py_example_gives_the_one_process_image(self):
        build_python = os.path.join(os.path.dirname(os.path.abspath(FSW)), "python")
        example = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "python",
                               "examples", "mpi_bricks.py")
        if not os.path.isdir(os.path.join(build_python, "fsw")):
            self.skipTest("the Python module is not built (FSW_BUILD_PYTHON=OFF)")
        out = os.path.join(self.dir.name, "mpi4py.exr")
        r = run(MPIRUN + ["-np", "3", "env", "PYTHONPATH=" + build_python, "/usr/bin/python3",
                          example, self.coded, "--size", "128", "--out", out])
        self.assertEqual(r.returncode, 0, r.stdout + r.stderr)
        one = self.render_one(self.coded, ["--method", "classic", "--ert", "1", "--size",
                                           "128x128"], "mpi4py")
        self.assertLess(float(np.abs(read_exr(out) - one).max()), 1e-5)

    def test_engine_on_four_ranks_gives_the_one_process_image(self):
        if not os.path.exists(ENGINE):
            self.skipTest("no ../shared/data/engine.nii.gz")
        for method in ("classic", "preintegrated"):
            args = ["--method", method, "--ert", "1"]
            one = self.render_one(ENGINE, args, "engine-" + method)
            got = self.render_mpi(ENGINE, args, 4, "engine-" + method)
            self.assertLess(float(np.abs(got - one).max()), 1e-5, method)


if __name__ == "__main__":
    FSW, FSW_MPI = sys.argv[1], sys.argv[2]
    unittest.main(argv=[sys.argv[0]] + sys.argv[3:], verbosity=2)
