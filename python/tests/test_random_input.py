"""Random arrays of every shape and dtype into the module: it answers or
raises its own exceptions (never crashes, never returns nonsense), and on
every mesh it accepts the census is the exact rational one."""
from fractions import Fraction

import numpy as np
import pytest

import vsdm


def exact_signs(points, tets):
    out = []
    for t in tets:
        a, b, c, d = ([Fraction(float(x)) for x in points[i]] for i in t)
        u, v, w = ([q[k] - a[k] for k in range(3)] for q in (b, c, d))
        det = u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) + u[2] * (v[0] * w[1] - v[1] * w[0])
        out.append((det > 0) - (det < 0))
    return np.array(out, dtype=int)


def random_array(rng, shape_hint):
    kind = rng.integers(0, 9)
    shape = shape_hint if rng.random() < 0.7 else tuple(int(x) for x in rng.integers(0, 5, rng.integers(0, 4)))
    if kind == 0:
        return rng.normal(size=shape)
    if kind == 1:
        return rng.normal(size=shape).astype(np.float32)
    if kind == 2:
        return rng.integers(-3, 12, size=shape, dtype=np.int64)
    if kind == 3:
        return rng.integers(0, 12, size=shape).astype(np.uint8)
    if kind == 4:
        a = rng.normal(size=shape)
        a.flat[:: max(1, a.size // 3 or 1)] = rng.choice([np.nan, np.inf, -np.inf])
        return a
    if kind == 5:
        return rng.integers(0, 2 ** 62, size=shape, dtype=np.int64)
    if kind == 6:
        return np.full(shape, "x")
    if kind == 7:
        return rng.integers(0, 12, size=shape).astype(np.uint64)
    return rng.integers(0, 12, size=shape).tolist()


def plausible_mesh(rng, n, m):
    """Arrays a user could pass: points on a coarse grid (many flat and
    mirrored tets), ids in range, in one of the integer dtypes."""
    points = rng.integers(-2, 3, size=(n, 3)) * rng.choice([1.0, 0.1, 1e-8])
    dtype = rng.choice([np.int32, np.int64, np.uint16, np.int8])
    tets = rng.integers(0, n, size=(m, 4)).astype(dtype)
    labels = rng.integers(0, 3, size=m).astype(dtype)
    return points, tets, labels


@pytest.mark.parametrize("seed", range(300))
def test_random_arrays_are_answered_or_refused(seed, tmp_path):
    rng = np.random.default_rng(seed)
    n, m = int(rng.integers(1, 12)), int(rng.integers(0, 8))
    if seed % 2:
        points, tets, labels = plausible_mesh(rng, n, m)
    else:
        points, tets, labels = random_array(rng, (n, 3)), random_array(rng, (m, 4)), random_array(rng, (m,))
    try:
        c = vsdm.census(points, tets)
    except vsdm.InputError:
        pass
    else:
        p = np.asarray(points, dtype=float).reshape(-1, 3)
        t = np.asarray(tets).reshape(-1, 4)
        signs = exact_signs(p, t)
        assert c["positive"] == np.count_nonzero(signs > 0)
        assert c["negative_ids"].tolist() == np.flatnonzero(signs < 0).tolist()
        assert c["zero_ids"].tolist() == np.flatnonzero(signs == 0).tolist()
    try:
        r = vsdm.check(points, tets, labels)
    except vsdm.InputError:
        pass
    else:
        assert r["exit_code"] in (0, 1, 3) and isinstance(r["verdict"], str)
    path = tmp_path / "m.mesh"
    try:
        vsdm.write_mesh(str(path), points, tets, labels)
    except vsdm.InputError:
        assert not path.exists()
    else:
        p, t, l = vsdm.read_mesh(str(path))
        assert p.tobytes() == np.asarray(points, dtype=float).reshape(-1, 3).tobytes()
        assert t.tolist() == np.asarray(tets).reshape(-1, 4).tolist()
