"""Shared fixtures: a fresh folder per test under the build tree's test-tmp, and the CLI."""
import os
import pathlib
import shutil
import subprocess

import numpy as np
import pytest


@pytest.fixture
def tmp(request):
    root = pathlib.Path(os.environ.get("CHIARO_TEST_TMP", "/tmp/chiaro-python-tests"))
    d = root / request.node.name
    shutil.rmtree(d, ignore_errors=True)
    d.mkdir(parents=True)
    return d


@pytest.fixture
def cli():
    exe = os.environ.get("CHIARO_EXE")
    if not exe:
        pytest.skip("CHIARO_EXE is not set (run through ctest)")

    def run(*args, check=True):
        r = subprocess.run([exe, *map(str, args)], capture_output=True, text=True)
        if check and r.returncode != 0:
            raise AssertionError(f"chiaro {' '.join(map(str, args))}: {r.stderr}")
        return r

    return run


def hdr_ramp(width=96, height=64, base=1e-3, stops=14, seed=0):
    """A float32 RGB image spanning `stops` stops left to right, with coloured noise."""
    rng = np.random.default_rng(seed)
    x = np.linspace(0.0, 1.0, width, dtype=np.float32)
    lum = base * np.exp2(stops * x)[None, :, None] * np.ones((height, 1, 1), np.float32)
    tint = 0.6 + 0.8 * rng.random((height, width, 3), dtype=np.float32)
    return (lum * tint).astype(np.float32)
