"""`cmake --install` puts the package into the prefix's site-packages, where it imports and
renders (the issue's done criterion) with nothing of the build tree on the path."""
import glob
import os
import subprocess
import sys
import tempfile

import pytest

DONE = ("import fsw, numpy as np; a = np.zeros((64, 64, 64), np.uint8); "
        "a[16:48, 16:48, 16:48] = 200; "
        "img = fsw.Renderer(fsw.volume(a), method='fourier').render("
        "fsw.TransferFunction.preset('ct-bone')); print(img.shape, img[..., 3].max()); "
        "print(fsw.__file__)")


@pytest.mark.skipif(not os.environ.get("FSW_BUILD_DIR"), reason="FSW_BUILD_DIR not set")
def test_installed_package_renders():
    with tempfile.TemporaryDirectory() as prefix:
        subprocess.run(["cmake", "--install", os.environ["FSW_BUILD_DIR"], "--prefix", prefix],
                       check=True, stdout=subprocess.DEVNULL)
        inits = glob.glob(os.path.join(prefix, "lib*", "python3*", "*-packages", "fsw",
                                       "__init__.py"))
        assert len(inits) == 1, inits
        site = os.path.dirname(os.path.dirname(inits[0]))
        env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "LD_LIBRARY_PATH")}
        env["PYTHONPATH"] = site
        out = subprocess.run([sys.executable, "-c", DONE], env=env, check=True,
                             capture_output=True, text=True, cwd=prefix).stdout.split("\n")
        shape, alpha = out[0].rsplit(" ", 1)
        assert shape == "(512, 512, 4)" and float(alpha) > 0
        assert out[1].startswith(site)
