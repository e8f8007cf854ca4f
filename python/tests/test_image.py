"""Image I/O through the module: exact round trips, results that own the library's buffer,
and one-line errors."""
import numpy as np
import pytest

import chiaro
from conftest import hdr_ramp


def test_float_formats_round_trip_exactly(tmp):
    img = hdr_ramp()
    for ext in ("exr", "pfm"):
        chiaro.write_image(tmp / f"a.{ext}", img)
        back = chiaro.read_image(tmp / f"a.{ext}")
        assert back.dtype == np.float32 and back.shape == img.shape
        np.testing.assert_array_equal(back, img)
    info = chiaro.read_image_info(tmp / "a.exr")
    assert (info["width"], info["height"], info["channels"]) == (96, 64, 3)
    assert info["format"] == "openexr"
    assert info["white_luminance_cd_m2"] is None  # as `chiaro info --json` names it


def test_results_own_the_library_buffer(tmp):
    chiaro.write_image(tmp / "a.pfm", hdr_ramp())
    a = chiaro.read_image(tmp / "a.pfm")
    assert not a.flags.owndata and a.base is not None  # the capsule holding the Image
    a[0, 0, 0] = 5.0  # writable, and ours
    assert a[0, 0, 0] == 5.0


def test_grey_and_double_arrays_are_taken(tmp):
    grey = hdr_ramp()[:, :, 0].astype(np.float64)
    chiaro.write_image(tmp / "g.pfm", grey)
    back = chiaro.read_image(tmp / "g.pfm")
    assert back.shape == (64, 96, 3)  # grey files are read as RGB, as the CLI reads them
    for c in range(3):
        np.testing.assert_array_equal(back[:, :, c], grey.astype(np.float32))


def test_bad_input_is_one_line(tmp):
    (tmp / "bad.exr").write_bytes(b"not an image")
    with pytest.raises(OSError, match="bad.exr"):
        chiaro.read_image(tmp / "bad.exr")
    with pytest.raises(OSError, match="missing.hdr"):
        chiaro.read_image(tmp / "missing.hdr")
    with pytest.raises(ValueError, match="channels"):
        chiaro.write_image(tmp / "x.exr", np.zeros((4, 4, 7), np.float32))
    with pytest.raises(ValueError, match="dimensions"):
        chiaro.write_image(tmp / "x.exr", np.zeros(16, np.float32))
    with pytest.raises(ValueError, match="bits"):
        chiaro.write_image(tmp / "x.png", hdr_ramp(), bits=12)
    assert sorted(p.name for p in tmp.iterdir()) == ["bad.exr"]  # nothing half-written
