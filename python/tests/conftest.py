"""Shared fixtures of the fsw Python tests (run by CTest as the test `python`, label python)."""
import numpy as np
import pytest

import fsw


def cube(n=32, dtype=np.uint8, value=200):
    """A cube of `value` in the middle of an n^3 zero volume, plus a gradient so that every
    dtype has a non-trivial range; indexed a[z, y, x]."""
    a = np.zeros((n, n + 2, n + 4), dtype)
    q = n // 4
    a[q:n - q, q:n - q + 2, q:n - q + 4] = value
    a[0, 0, :] = np.arange(n + 4) % 7  # something asymmetric along x
    return a


@pytest.fixture
def cube_u8():
    return cube()


@pytest.fixture(scope="session")
def ml41():
    return fsw.marschner_lobb(41)
