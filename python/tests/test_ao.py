"""Ray-traced AO through the module: closed forms, and the CLI's bake of the same mesh."""
import numpy as np
import pytest

import chiaro


def quad(size=10.0, y=0.0):
    v = np.array([[-size, y, -size], [size, y, -size], [size, y, size], [-size, y, size]],
                 np.float32)
    return v, np.array([[0, 2, 1], [0, 3, 2]], np.int64)


def test_open_plane_is_fully_accessible():
    v, t = quad()
    ao, bent = chiaro.ao_bake(v, t, samples=64)
    assert ao.shape == (4,) and bent.shape == (4, 3)
    np.testing.assert_array_equal(ao, np.ones(4, np.float32))
    np.testing.assert_allclose(bent, np.tile([0, 1, 0], (4, 1)), atol=2e-2)


def test_point_under_a_sphere_sees_one_minus_r_over_h_squared():
    # A tiny triangle at the origin, facing up, under a sphere of radius r at height h:
    # the sphere covers A = 1 - (r/h)^2 of the cosine-weighted hemisphere's complement.
    r, h = 1.0, 2.5
    lat, lon = 48, 96
    th = np.linspace(0, np.pi, lat + 1)
    ph = np.linspace(0, 2 * np.pi, lon, endpoint=False)
    sv = np.array([[r * np.sin(a) * np.cos(b), h + r * np.cos(a), r * np.sin(a) * np.sin(b)]
                   for a in th for b in ph], np.float32)
    tris = []
    for i in range(lat):
        for j in range(lon):
            a, b = i * lon + j, i * lon + (j + 1) % lon
            c, d = a + lon, b + lon
            tris += [[a, c, b], [b, c, d]]
    eps = 1e-3
    probe = np.array([[-eps, 0, -eps], [eps, 0, -eps], [0, 0, eps]], np.float32)
    v = np.vstack([probe, sv])
    t = np.vstack([np.array([[0, 2, 1]]), np.array(tris) + 3])
    n = np.vstack([np.tile([0, 1, 0], (3, 1)), np.zeros_like(sv)]).astype(np.float32)
    n[3:] = (sv - [0, h, 0]) / r
    ao, _ = chiaro.ao_bake(v, t, normals=n, samples=4096)
    expected = 1 - (r / h) ** 2
    sigma = np.sqrt(expected * (1 - expected) / 4096)
    assert abs(ao[:3].mean() - expected) < 3 * sigma + 2e-3, (ao[:3], expected)


def test_same_bake_as_the_cli(tmp, cli):
    cli("ao", "bake", "builtin:bumpy-sphere", "-o", tmp / "cli.ply", "--ascii",
        "--samples", "16", "--seed", "7", "-q")
    lines = (tmp / "cli.ply").read_text().splitlines()
    end = lines.index("end_header")
    nv = int(next(l for l in lines if l.startswith("element vertex")).split()[2])
    nf = int(next(l for l in lines if l.startswith("element face")).split()[2])
    verts = np.array([l.split() for l in lines[end + 1:end + 1 + nv]], np.float32)
    faces = np.array([l.split()[1:4] for l in lines[end + 1 + nv:end + 1 + nv + nf]], np.int64)
    ao, bent = chiaro.ao_bake(verts[:, 0:3], faces, normals=verts[:, 3:6], samples=16, seed=7)
    np.testing.assert_allclose(ao, verts[:, 6], atol=1e-6)
    np.testing.assert_allclose(bent, verts[:, 7:10], atol=1e-5)


def test_bad_meshes_raise_value_error():
    v, t = quad()
    with pytest.raises(ValueError, match="is not a vertex"):
        chiaro.ao_bake(v, t + 10)
    with pytest.raises(ValueError, match=r"\(N, 3\)"):
        chiaro.ao_bake(v[:, :2], t)
    with pytest.raises(ValueError, match="samples"):
        chiaro.ao_bake(v, t, samples=0)
    with pytest.raises(ValueError, match="falloff"):
        chiaro.ao_bake(v, t, falloff="cubic")
    with pytest.raises(ValueError, match="degenerate|no triangles"):
        chiaro.ao_bake(np.zeros((3, 3), np.float32), np.array([[0, 1, 2]]))
