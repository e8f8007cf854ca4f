"""Tone mapping through the module equals the CLI byte for byte; its report, errors and
GIL release."""
import threading

import numpy as np
import pytest

import chiaro
from conftest import hdr_ramp


@pytest.mark.parametrize(
    "op, params, cli_args",
    [
        ("reinhard", {}, []),
        ("reinhard", {"key": 0.3, "white": "max"}, ["--key", "0.3", "--white", "max"]),
        ("drago", {"bias": 0.7}, ["--bias", "0.7"]),
        ("reinhard-local", {"phi": 6}, ["--phi", "6"]),
        ("durand02", {"sigma_s": 4}, ["--sigma-s", "4"]),
        ("ward-histogram", {"human": True}, ["--human"]),
    ],
)
def test_numpy_round_trip_equals_the_cli(tmp, cli, op, params, cli_args):
    chiaro.write_image(tmp / "in.exr", hdr_ramp(200, 120))
    cli("tonemap", tmp / "in.exr", tmp / "cli.png", "--op", op, *cli_args)
    codes, report = chiaro.tonemap(chiaro.read_image(tmp / "in.exr"), op, **params)
    assert codes.dtype == np.uint8 and codes.shape == (120, 200, 3)
    chiaro.write_image(tmp / "py.png", codes)
    assert (tmp / "py.png").read_bytes() == (tmp / "cli.png").read_bytes()
    assert report["operator"] == op


def test_float_output_equals_the_cli(tmp, cli):
    chiaro.write_image(tmp / "in.pfm", hdr_ramp())
    cli("tonemap", tmp / "in.pfm", tmp / "cli.pfm", "--op", "aces")
    display, _ = chiaro.tonemap(chiaro.read_image(tmp / "in.pfm"), "aces", encode=False)
    assert display.dtype == np.float32
    np.testing.assert_array_equal(display, chiaro.read_image(tmp / "cli.pfm"))
    sixteen, _ = chiaro.tonemap(chiaro.read_image(tmp / "in.pfm"), "aces", bits=16)
    assert sixteen.dtype == np.uint16


def test_hdr_display_signals_are_16_bits():
    codes, _ = chiaro.tonemap(hdr_ramp(), display="pq", peak_nits=1000)
    assert codes.dtype == np.uint16  # as the CLI: 16 bits for PQ unless bits= says otherwise
    assert 0 < codes.max() < 65535 * 0.76  # PQ of 1000 cd/m² is 0.7518 of the range
    eight, _ = chiaro.tonemap(hdr_ramp(), display="hlg", bits=8)
    assert eight.dtype == np.uint8


def test_pq_codes_are_written_tagged_as_the_cli_writes_them(tmp, cli):
    chiaro.write_image(tmp / "in.exr", hdr_ramp())
    cli("tonemap", tmp / "in.exr", tmp / "cli.png", "--display", "pq", "--peak-nits", "1000")
    codes, _ = chiaro.tonemap(chiaro.read_image(tmp / "in.exr"), display="pq", peak_nits=1000)
    chiaro.write_image(tmp / "py.png", codes, display="pq", peak_nits=1000)
    assert (tmp / "py.png").read_bytes() == (tmp / "cli.png").read_bytes()


def test_odd_arrays_are_read_or_refused(tmp):
    img = hdr_ramp()
    # Misaligned and strided float32 are read (a copy), never written.
    raw = np.frombuffer(b"\0" + img.tobytes(), np.uint8)[1:].view(np.float32)
    odd = raw.reshape(img.shape)
    codes, _ = chiaro.tonemap(odd)
    np.testing.assert_array_equal(codes, chiaro.tonemap(img)[0])
    np.testing.assert_array_equal(chiaro.tonemap(img[:, ::2])[0],
                                  chiaro.tonemap(np.ascontiguousarray(img[:, ::2]))[0])
    with pytest.raises(ValueError, match="uint8 or uint16"):
        chiaro.write_image(tmp / "x.png", np.zeros((4, 4, 3), np.int32))
    with pytest.raises(ValueError, match="uint8 or uint16"):
        chiaro.write_image(tmp / "x.png", np.zeros((4, 4, 3), ">u2"))


def test_report_is_the_statistics_and_the_parameters():
    img = hdr_ramp()
    _, report = chiaro.tonemap(img, "reinhard")
    stats = chiaro.luminance_stats(img)
    assert report["log_average"] == pytest.approx(stats["log_average"], rel=1e-12)
    assert report["pixels"] == 96 * 64
    assert 0 < report["parameters"]["key"] < 1
    assert len(report["curve"]) > 10
    # A black image is mapped, with a warning.
    _, black = chiaro.tonemap(np.zeros((8, 8, 3), np.float32))
    assert black["warnings"]


def test_bad_arguments_raise_value_error_with_the_library_message():
    img = hdr_ramp()
    with pytest.raises(ValueError, match="key must be within"):
        chiaro.tonemap(img, key=2.0)
    with pytest.raises(ValueError, match="unknown tone-mapping option 'sigma'"):
        chiaro.tonemap(img, "durand02", sigma=3)
    with pytest.raises(ValueError, match="reinhard"):  # the message lists the operators
        chiaro.tonemap(img, "no-such-operator")
    with pytest.raises(ValueError, match="human takes true or false"):
        chiaro.tonemap(img, "ward-histogram", human=1)
    with pytest.raises(ValueError, match="display"):
        chiaro.tonemap(img, display="oled")


def test_docstrings_come_from_the_registry():
    doc = chiaro.tonemap.__doc__
    for op in chiaro.operators():
        assert op["name"] in doc
        for p in op["parameters"]:
            assert p["name"].replace(" ", "_") in doc


def test_the_gil_is_released_while_mapping():
    img = hdr_ramp(2048, 1024)
    done = threading.Event()

    def work():
        for _ in range(3):
            chiaro.tonemap(img, "reinhard-local")
        done.set()

    t = threading.Thread(target=work)
    t.start()
    spins = 0
    while not done.is_set():  # runs only while the other thread has let go of the GIL
        spins += 1
    t.join()
    assert spins > 10000, spins
