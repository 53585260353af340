"""A 512^3 uint8 array renders without a copy of it: the peak resident set of a fresh
interpreter rises, from the array's creation to the first frame, by less than what the renderer
says it holds (its own representation of the volume, caches, the frame) plus 10% of the array."""
import json
import os
import subprocess
import sys
import textwrap

import pytest

PROBE = textwrap.dedent(
    """
    import json, numpy as np, fsw

    def peak():
        for line in open('/proc/self/status'):
            if line.startswith('VmHWM:'):
                return int(line.split()[1]) * 1024
        return 0

    n = 512
    z, y, x = np.ogrid[:n, :n, :n]
    a = np.empty((n, n, n), np.uint8)
    for k in range(n):  # slab by slab: no temporary the size of the array
        r = np.sqrt((x - n / 2) ** 2 + (y - n / 2) ** 2 + (k - n / 2) ** 2)
        a[k] = (127.5 + 127.5 * np.cos(r * 12.0 / n)).astype(np.uint8)
    before = peak()
    r = fsw.Renderer(fsw.volume(a), method='classic')
    img = r.render(fsw.TransferFunction.preset('grey-ramp'), azimuth=30, elevation=20)
    after = peak()
    print(json.dumps({'array': a.nbytes, 'rise': after - before,
                      'held': r.memory_bytes + img.nbytes, 'alpha': float(img[..., 3].max())}))
    """
)


@pytest.mark.skipif(not os.path.exists("/proc/self/status"), reason="needs /proc (Linux)")
def test_a_512_cubed_array_renders_without_a_copy():
    out = subprocess.run([sys.executable, "-c", PROBE], capture_output=True, text=True,
                         timeout=600, env=os.environ.copy())
    assert out.returncode == 0, out.stderr
    fig = json.loads(out.stdout.strip().splitlines()[-1])
    assert fig["alpha"] > 0
    bound = fig["held"] + fig["array"] // 10
    assert fig["rise"] <= bound, fig
    print(f"512^3 uint8: peak rise {fig['rise'] / 2**20:.0f} MiB, renderer holds "
          f"{fig['held'] / 2**20:.0f} MiB, bound {bound / 2**20:.0f} MiB")
