"""vsdm.census against independent evidence: numpy determinants on a hand
case with known signs, and exact rational determinants (fractions.Fraction,
the Python standard library) on near-degenerate tets where float
determinants lie."""
from fractions import Fraction

import numpy as np
import pytest

import vsdm


def numpy_signs(points, tets):
    p = np.asarray(points, float)[np.asarray(tets)]
    return np.sign(np.linalg.det(np.stack([p[:, 1] - p[:, 0], p[:, 2] - p[:, 0], p[:, 3] - p[:, 0]], axis=1)))


def exact_sign(a, b, c, d):
    """sign of det(b - a, c - a, d - a), exactly, from the doubles' rational values."""
    a, b, c, d = ([Fraction(float(x)) for x in v] for v in (a, b, c, d))
    u = [b[i] - a[i] for i in range(3)]
    v = [c[i] - a[i] for i in range(3)]
    w = [d[i] - a[i] for i in range(3)]
    det = (u[0] * (v[1] * w[2] - v[2] * w[1]) - u[1] * (v[0] * w[2] - v[2] * w[0]) + u[2] * (v[0] * w[1] - v[1] * w[0]))
    return (det > 0) - (det < 0)


def test_hand_case_with_known_signs():
    points = np.array([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, 1], [1, 1, 0], [0.25, 0.25, 0]], float)
    tets = np.array([[0, 1, 2, 3],    # the unit tet: det = 1 > 0
                     [1, 0, 2, 3],    # two vertices swapped: negative
                     [0, 1, 2, 4],    # four points in the plane z = 0: zero
                     [0, 2, 1, 3],    # negative
                     [1, 4, 2, 3],    # det(p4 - p1, p2 - p1, p3 - p1) = +1 by hand
                     [0, 1, 5, 2]],   # flat again
                    dtype=np.int32)
    assert numpy_signs(points, tets).tolist() == [1, -1, 0, -1, 1, 0]
    c = vsdm.census(points, tets)
    assert (c["positive"], c["zero"], c["negative"]) == (2, 2, 2)
    assert c["negative_ids"].tolist() == [1, 3] and c["zero_ids"].tolist() == [2, 5]
    assert c["negative_ids"].dtype == np.int32
    assert not c["all_positive"] and not c["mirrored"]
    m = vsdm.census(points, tets[[1, 3]])
    assert m["mirrored"] and m["negative"] == 2
    assert vsdm.census(points, tets[[0, 4]])["all_positive"]
    # lists and other integer dtypes work the same
    assert vsdm.census(points.tolist(), tets.astype(np.int64).tolist())["negative_ids"].tolist() == [1, 3]
    assert vsdm.census(points, tets.astype(np.uint16))["zero"] == 2


def near_degenerate_tets(count, seed):
    """Tets whose fourth vertex is rounded from a point of the plane of the
    other three: the exact sign is decided by the last bits."""
    rng = np.random.default_rng(seed)
    pts, tets = [], []
    for k in range(count):
        a, b, c = rng.uniform(-1, 1, (3, 3)) * rng.choice([1, 1e3, 1e-3])
        s, t = rng.uniform(0.1, 0.9, 2)
        d = a + s * (b - a) + t * (c - a)
        pts += [a, b, c, d]
        tets.append([4 * k, 4 * k + 1, 4 * k + 2, 4 * k + 3])
    return np.array(pts), np.array(tets, dtype=np.int32)


def test_exact_census_where_float_determinants_lie():
    points, tets = near_degenerate_tets(400, seed=11)
    exact = np.array([exact_sign(*points[t]) for t in tets])
    approx = numpy_signs(points, tets)
    # the case is what it claims: float determinants get signs wrong here
    assert np.count_nonzero(approx != exact) >= 10
    assert np.count_nonzero(exact == 0) < len(tets)  # not all flat either
    c = vsdm.census(points, tets)
    assert c["positive"] == np.count_nonzero(exact > 0)
    assert c["negative_ids"].tolist() == np.flatnonzero(exact < 0).tolist()
    assert c["zero_ids"].tolist() == np.flatnonzero(exact == 0).tolist()


def test_exactly_flat_tets_are_zero_whatever_their_size():
    # points on the plane x + y + z = 1 with dyadic coordinates: exactly flat
    points = np.array([[1, 0, 0], [0, 1, 0], [0, 0, 1], [0.25, 0.5, 0.25], [2 ** -40, 1 - 2 ** -40, 0]])
    tets = np.array([[0, 1, 2, 3], [0, 1, 2, 4], [3, 4, 2, 0]], dtype=np.int32)
    assert [exact_sign(*points[t]) for t in tets] == [0, 0, 0]
    assert vsdm.census(points, tets)["zero_ids"].tolist() == [0, 1, 2]


@pytest.mark.parametrize("points,tets,message", [
    (np.zeros((4, 3)), [[0, 1, 2, 4]], "tets: tet 0 names vertex 4, outside \\[0, 4\\)"),
    (np.zeros((4, 3)), [[0, 1, 2, -1]], "tets: tet 0 names vertex -1"),
    ([[0, 0, 0], [1, 0, 0], [0, 1, 0], [0, 0, np.inf]], [[0, 1, 2, 3]], "points: vertex 3 has a non-finite coordinate"),
    (np.zeros((4, 3)), [[0, 1, 2, 3.5]], "tets: .* dtype float64"),
])
def test_bad_input_raises_input_error(points, tets, message):
    with pytest.raises(vsdm.InputError, match=message):
        vsdm.census(points, tets)
