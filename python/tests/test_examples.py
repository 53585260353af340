"""python/examples/turntable.py and python/bench.py run (small settings)."""
import json
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
PY = os.path.dirname(HERE)


def test_turntable_writes_png_and_gif():
    with tempfile.TemporaryDirectory() as d:
        out = os.path.join(d, "tt")
        subprocess.run([sys.executable, os.path.join(PY, "examples", "turntable.py"),
                        "--method", "classic", "--size", "32", "--frames", "6", "--out", out],
                       check=True, capture_output=True)
        for ext in (".png", ".gif"):
            with open(out + ext, "rb") as f:
                head = f.read(6)
            assert head[:4] == b"\x89PNG" if ext == ".png" else head[:3] == b"GIF"


def test_bench_prints_json():
    out = subprocess.run([sys.executable, os.path.join(PY, "bench.py"), "--frames", "2",
                          "--size", "64", "--threads", "1"],
                         check=True, capture_output=True, text=True).stdout
    res = json.loads(out)
    assert res["python_ms_median"] > 0 and res["cpp_total_ms_median"] > 0
    assert "overhead_ms_median" in res
