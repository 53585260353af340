"""fsw.TransferFunction: presets, points as dicts or an (N, 5) array, JSON round trip."""
import json
import os
import tempfile

import numpy as np
import pytest

import fsw

POINTS = [{"x": 0.0, "rgb": [0, 0, 0], "alpha": 0.0},
          {"x": 0.3, "rgb": [1.0, 0.5, 0.2], "alpha": 0.05},
          {"x": 0.65, "rgb": [1, 1, 1], "alpha": 0.9}]


def test_presets():
    names = fsw.TransferFunction.presets()
    assert {"grey-ramp", "ct-bone", "iso-solid"} <= set(names)
    for n in names:
        assert len(fsw.TransferFunction.preset(n)) >= 1
    with pytest.raises(fsw.InputError, match="nope"):
        fsw.TransferFunction.preset("nope")


def test_points_dicts_array_and_json_agree():
    a = fsw.TransferFunction(POINTS)
    arr = np.array([[p["x"], *p["rgb"], p["alpha"]] for p in POINTS])
    b = fsw.TransferFunction(arr)
    assert a == b and len(a) == 3
    assert np.array_equal(a.to_array(), arr)
    c = fsw.TransferFunction.from_json(a.to_json())
    assert c == a
    assert json.loads(a.to_json())["points"][1]["rgb"] == [1.0, 0.5, 0.2]
    assert fsw.TransferFunction({"points": POINTS}) == a
    assert fsw.TransferFunction({"preset": "ct-bone"}) == fsw.TransferFunction.preset("ct-bone")
    r, g, bb, al = a.evaluate(0.3)
    assert (r, g, bb, al) == (1.0, 0.5, 0.2, 0.05)
    assert a.points[2]["x"] == 0.65
    with tempfile.TemporaryDirectory() as d:
        p = os.path.join(d, "tf.json")
        with open(p, "w") as f:
            f.write(a.to_json())
        assert fsw.TransferFunction.from_file(p) == a


def test_data_units():
    tf = fsw.TransferFunction.from_json(
        '{"units": "data", "points": [{"x": 100, "rgb": [1, 1, 1], "alpha": 1}]}',
        value_range=(0, 200))
    assert tf.points[0]["x"] == 0.5


@pytest.mark.parametrize("bad,word", [
    ([{"x": 0.5, "rgb": [1, 1], "alpha": 1}], "rgb"),
    ([{"x": 0.5, "rgb": [1, 1, 1], "alpha": 1, "colour": 1}], "colour"),
    ([{"x": 0.8, "rgb": [1, 1, 1], "alpha": 1}, {"x": 0.2, "rgb": [1, 1, 1], "alpha": 1}], "sort"),
    (np.zeros((3, 4)), "(N, 5)"),
    (np.array([[0, 2, 0, 0, 1]]), ""),
    ("not points", "(N, 5)"),
])
def test_bad_points(bad, word):
    with pytest.raises(fsw.InputError) as e:
        fsw.TransferFunction(bad)
    assert word in str(e.value)


def test_renders_with_custom_points(ml41):
    r = fsw.Renderer(ml41, method="classic", threads=1)
    img = r.render(fsw.TransferFunction(POINTS), size=48)
    assert img[..., 3].max() > 0
