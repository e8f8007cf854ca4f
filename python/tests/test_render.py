"""The GPU renderer through the module (headless EGL; llvmpipe here), and a camera path's
frames rendered in ranges on a Dask cluster."""
import subprocess
import sys

import numpy as np
import pytest

import chiaro


def test_a_frame_of_the_builtin_scene():
    r = chiaro.Renderer("builtin", width=160, height=90)
    first = r.render(0.0)
    assert first.dtype == np.uint8 and first.shape == (90, 160, 3)
    assert 20 < first.mean() < 235, first.mean()
    hdr = r.read_hdr()
    assert hdr.dtype == np.float32 and hdr.shape == (90, 160, 3)
    assert hdr.max() > 1.0  # cd/m², not display values
    a = r.adaptation()
    assert a["adapted_cd_m2"] > 0 and "ev100" in a
    # The same frame from a fresh renderer is the same image.
    np.testing.assert_array_equal(chiaro.Renderer("builtin", width=160, height=90).render(0.0),
                                  first)
    frames = chiaro.render("builtin", frames=3, width=64, height=36)
    assert len(frames) == 3 and frames[2].shape == (36, 64, 3)


def test_bad_options_raise_value_error():
    with pytest.raises(ValueError, match="CPU only"):
        chiaro.Renderer("builtin", width=64, height=36, op="mantiuk08")
    r = chiaro.Renderer("builtin", width=64, height=36)
    with pytest.raises(ValueError, match="t must be within"):
        r.render(1.5)
    with pytest.raises(OSError, match="nope.glb"):
        chiaro.Renderer("nope.glb")


def test_frame_ranges_on_the_cluster_equal_one_renderer(tmp):
    pytest.importorskip("distributed")
    run = subprocess.run(
        [sys.executable, "-m", "chiaro.batch", "render", "builtin", str(tmp / "out"),
         "--frames", "6", "--chunk", "2", "--no-adaptation", "--width", "96", "--height", "54",
         "--workers", "2"], capture_output=True, text=True, timeout=300)
    assert run.returncode == 0, run.stderr
    assert "6 frames in 3 ranges" in run.stderr
    r = chiaro.Renderer("builtin", width=96, height=54, adaptation=False)
    for f in range(6):
        chiaro.write_image(tmp / "one.png", r.render(f / 5, cut=f == 0))
        assert (tmp / "out" / f"frame_{f:04d}.png").read_bytes() == (tmp / "one.png").read_bytes(), f
    assert sorted(p.name for p in (tmp / "out").iterdir()) == [f"frame_{f:04d}.png" for f in range(6)]
