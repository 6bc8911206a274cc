"""Tests of the disk-triangle distance kernels in ``ilss.kernels.triangle``.

Reference of the random tests: the distance from a point X to the solid disk has the closed form
sqrt(h^2 + max(|q| - R, 0)^2), and it is a convex function of X, so dist(disk, triangle) is the
minimum of a convex function over the triangle.  The reference samples the triangle on a barycentric
grid and refines the best sample with scipy's SLSQP (squared distance, analytic gradient, the
barycentric constraints u, v >= 0, u + v <= 1); it is an upper bound of the true distance.  The
point-triangle reference is independent of the Voronoi-region tests of the kernel: the projection on
the plane when inside (edge functions), else the smallest of the three clamped point-segment distances.
"""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import minimize

from ilss.kernels.geometry import PARALLEL_TOL
from ilss.kernels.triangle import (
    EDGE_AB,
    EDGE_BC,
    EDGE_CA,
    FACE,
    INTERSECT,
    VERTEX_A,
    VERTEX_B,
    VERTEX_C,
    disk_triangle,
    point_triangle,
)

# tolerances, relative to the size L = R + |C - centroid| + longest edge
TOL_EXACT = 1e-9  # kernel never worse than the reference by more than this
TOL_SAMPLING = 1e-6  # reference minus kernel: the reference's own error bound
TOL_POINTS = 1e-12  # |P - T| == dist, P on the disk plane, T on the triangle plane / in the triangle
TOL_RADIAL = 1e-12  # P inside the disk radius (1e-9 in the parallel branch, see _check)
TOL_PERP = 1e-8  # optimality directions: (P - T) along w (FACE), perpendicular to the edge (EDGE_*)

N_GRID = 40  # barycentric grid of the reference: (N+1)(N+2)/2 samples

EDGES = {EDGE_AB: (0, 1), EDGE_BC: (1, 2), EDGE_CA: (2, 0)}
VERTICES = {VERTEX_A: 0, VERTEX_B: 1, VERTEX_C: 2}


# ---------------------------------------------------------------------------------------------
# helpers
# ---------------------------------------------------------------------------------------------
def _unit(v):
    v = np.asarray(v, dtype=float)
    return v / np.linalg.norm(v, axis=-1, keepdims=True)


def _tri_normal(tri):
    return _unit(np.cross(tri[1] - tri[0], tri[2] - tri[0]))


def _call(c, n, r, tri, w=None):
    if w is None:
        w = _tri_normal(tri)
    out = disk_triangle(*map(float, c), *map(float, n), float(r), *map(float, tri.ravel()), *map(float, w))
    return out[0], np.array(out[1:4]), np.array(out[4:7]), out[7]


def _point_disk_np(x, c, n, r):
    """Exact distance of points x (M, 3) to the solid disk (c, n, r) and the closest disk points."""
    d = x - c
    h = d @ n
    q = d - h[:, None] * n
    qn = np.linalg.norm(q, axis=1)
    f = np.where(qn > r, r / np.maximum(qn, 1e-300), 1.0)
    k = c + f[:, None] * q
    return np.linalg.norm(x - k, axis=1), k


def _barycentric_grid(n):
    i, j = np.meshgrid(np.arange(n + 1), np.arange(n + 1), indexing="ij")
    keep = i + j <= n
    return i[keep] / n, j[keep] / n


_GU, _GV = _barycentric_grid(N_GRID)


def reference_distance(c, n, r, tri):
    """Upper bound of dist(disk, triangle): grid over the triangle + SLSQP on the convex objective."""
    a, e1, e2 = tri[0], tri[1] - tri[0], tri[2] - tri[0]
    x = a + _GU[:, None] * e1 + _GV[:, None] * e2
    d, _ = _point_disk_np(x, c, n, r)
    best = float(d.min())
    L = r + np.linalg.norm(c - tri.mean(axis=0)) + max(np.linalg.norm(tri - np.roll(tri, 1, axis=0), axis=1))

    def fun(uv):
        u, v = uv
        p = a + u * e1 + v * e2
        dd, k = _point_disk_np(p[None, :], c, n, r)
        g = (p - k[0]) / L
        return float(dd[0] / L) ** 2, np.array([2.0 * g @ e1, 2.0 * g @ e2]) / L

    cons = ({"type": "ineq", "fun": lambda uv: 1.0 - uv[0] - uv[1], "jac": lambda uv: np.array([-1.0, -1.0])},)
    for k in np.argsort(d)[:2]:
        res = minimize(
            fun,
            np.array([_GU[k], _GV[k]]),
            jac=True,
            method="SLSQP",
            bounds=[(0.0, 1.0), (0.0, 1.0)],
            constraints=cons,
            options={"ftol": 1e-20, "maxiter": 200},
        )
        u, v = np.clip(res.x, 0.0, 1.0)
        s = u + v
        if s > 1.0:
            u, v = u / s, v / s
        p = a + u * e1 + v * e2
        best = min(best, float(_point_disk_np(p[None, :], c, n, r)[0][0]))
    return best


def point_triangle_ref(p, tri):
    """Independent point-triangle distance: plane projection if inside, else the nearest of the edges."""
    w = _tri_normal(tri)
    h = float(np.dot(p - tri[0], w))
    f = p - h * w
    inside = all(np.dot(np.cross(w, tri[(i + 1) % 3] - tri[i]), f - tri[i]) >= 0.0 for i in range(3))
    if inside:
        return abs(h), f
    best, bt = np.inf, None
    for i in range(3):
        s, e = tri[i], tri[(i + 1) % 3] - tri[i]
        t = min(max(np.dot(p - s, e) / np.dot(e, e), 0.0), 1.0)
        x = s + t * e
        dd = np.linalg.norm(p - x)
        if dd < best:
            best, bt = dd, x
    return best, bt


def _size(c, r, tri):
    return r + np.linalg.norm(c - tri.mean(axis=0)) + max(np.linalg.norm(tri - np.roll(tri, 1, axis=0), axis=1))


def _bary(x, tri):
    """Barycentric coordinates of x (projected on the triangle plane)."""
    e1, e2 = tri[1] - tri[0], tri[2] - tri[0]
    g = np.array([[e1 @ e1, e1 @ e2], [e1 @ e2, e2 @ e2]])
    u, v = np.linalg.solve(g, np.array([e1 @ (x - tri[0]), e2 @ (x - tri[0])]))
    return np.array([1.0 - u - v, u, v])


def _seg_dist(x, s, e):
    t = min(max(np.dot(x - s, e - s) / np.dot(e - s, e - s), 0.0), 1.0)
    return np.linalg.norm(x - (s + t * (e - s)))


def _check(c, n, r, tri, d, p, t, feat, ref=None, parallel=False):
    """Consistency of one kernel result (and against the reference, when given)."""
    L = _size(c, r, tri)
    w = _tri_normal(tri)
    tol = TOL_POINTS * L
    assert d >= 0.0 and math.isfinite(d)
    if ref is not None:
        assert d <= ref + TOL_EXACT * L, f"dist {d} > reference {ref} (feature {feat})"
        assert ref - d <= TOL_SAMPLING * L, f"dist {d} << reference {ref} (feature {feat})"
    assert abs(np.linalg.norm(p - t) - d) <= tol
    # P in the disk
    h = float(np.dot(p - c, n))
    assert abs(h) <= tol, f"P off the disk plane by {h}"
    rad = np.linalg.norm((p - c) - h * n)
    assert rad <= r + (1e-9 if parallel else TOL_RADIAL) * L, f"P outside the disk: {rad} > {r}"
    # T in the triangle
    assert abs(np.dot(t - tri[0], w)) <= tol, "T off the triangle plane"
    assert _bary(t, tri).min() >= -1e-12 * L / np.linalg.norm(tri[1] - tri[0]), "T outside the triangle"
    # feature consistency
    assert feat in (FACE, EDGE_AB, EDGE_BC, EDGE_CA, VERTEX_A, VERTEX_B, VERTEX_C, INTERSECT)
    if feat == INTERSECT:
        assert d == 0.0
        np.testing.assert_array_equal(p, t)
    elif feat in VERTICES:
        np.testing.assert_array_equal(t, tri[VERTICES[feat]])
    elif feat in EDGES:
        i, j = EDGES[feat]
        assert _seg_dist(t, tri[i], tri[j]) <= tol
    # optimality directions
    if d > 1e-6 * L and feat == FACE:
        assert np.linalg.norm(np.cross(p - t, w)) <= TOL_PERP * d
    if d > 1e-6 * L and feat in EDGES:
        i, j = EDGES[feat]
        e = _unit(tri[j] - tri[i])
        assert abs(np.dot(p - t, e)) <= TOL_PERP * d + tol


# ---------------------------------------------------------------------------------------------
# random configurations
# ---------------------------------------------------------------------------------------------
def _random_triangle(rng):
    while True:
        tri = rng.normal(size=(3, 3))
        area = 0.5 * np.linalg.norm(np.cross(tri[1] - tri[0], tri[2] - tri[0]))
        edges = np.linalg.norm(tri - np.roll(tri, 1, axis=0), axis=1)
        if area > 0.05 * edges.max() ** 2:
            return tri


def _random_unit(rng):
    return _unit(rng.normal(size=3))


def _perp(rng, v):
    t = rng.normal(size=3)
    return _unit(t - np.dot(t, v) * v)


def _support_centre(rng, x0, d, n, r, gap):
    """Centre of the disk (n, r) whose extreme point in the direction -d is x0 + gap d."""
    dp = d - np.dot(d, n) * n
    nd = np.linalg.norm(dp)
    off = r * dp / nd if nd > 1e-12 else r * _perp(rng, n)
    return x0 + gap * d + off


def _cases(seed=20250314):
    rng = np.random.default_rng(seed)
    out = []

    def add(kind, c, n, r, tri):
        s = 10.0 ** rng.uniform(-1.0, 1.5)
        shift = rng.normal(size=3) * 3.0 * s
        out.append((kind, c * s + shift, _unit(n), r * s, tri * s + shift))

    for _ in range(150):  # general
        tri = _random_triangle(rng)
        c = tri.mean(axis=0) + rng.normal(size=3) * rng.uniform(0.2, 3.0)
        add("random", c, _random_unit(rng), rng.uniform(0.05, 2.0), tri)
    for k in range(90):  # near-parallel (tilt 1e-13 .. 1e-3 rad) and exactly parallel
        tri = _random_triangle(rng)
        w = _tri_normal(tri)
        tilt = 0.0 if k < 30 else 10.0 ** rng.uniform(-13, -3)
        n = (math.cos(tilt) * w + math.sin(tilt) * _perp(rng, w)) * rng.choice([-1.0, 1.0])
        u = tri[rng.integers(3)] + rng.normal(size=3) * 0.8
        c = u - np.dot(u - tri[0], w) * w + w * rng.choice([-1.0, 1.0]) * 10.0 ** rng.uniform(-3, 0)
        add("parallel", c, n, rng.uniform(0.05, 2.0), tri)
    for _ in range(70):  # nearly touching an edge from outside
        tri = _random_triangle(rng)
        w = _tri_normal(tri)
        i = rng.integers(3)
        s, e = tri[i], tri[(i + 1) % 3]
        x0 = s + rng.uniform(0.05, 0.95) * (e - s)
        out_dir = -_unit(np.cross(w, e - s))
        phi = rng.uniform(-1.4, 1.4)
        d = math.cos(phi) * out_dir + math.sin(phi) * w
        gap = 10.0 ** rng.uniform(-9, -1) * rng.choice([1.0, 1.0, 1.0, -1.0])
        n = _random_unit(rng)
        r = rng.uniform(0.05, 2.0)
        add("edge", _support_centre(rng, x0, d, n, r, gap), n, r, tri)
    for _ in range(50):  # nearly touching a vertex from beyond it
        tri = _random_triangle(rng)
        w = _tri_normal(tri)
        i = rng.integers(3)
        x0 = tri[i]
        d = _unit(_unit(x0 - tri.mean(axis=0)) + 0.3 * rng.normal(size=3) + w * rng.uniform(-1.0, 1.0))
        gap = 10.0 ** rng.uniform(-9, -1)
        n = _random_unit(rng)
        r = rng.uniform(0.05, 2.0)
        add("vertex", _support_centre(rng, x0, d, n, r, gap), n, r, tri)
    for _ in range(60):  # the disk crosses the triangle plane (intersecting or not)
        tri = _random_triangle(rng)
        w = _tri_normal(tri)
        n = _random_unit(rng)
        r = rng.uniform(0.3, 2.5)
        u = tri.mean(axis=0) + rng.normal(size=3) * 1.5
        sn = np.linalg.norm(np.cross(n, w))
        c = u - np.dot(u - tri[0], w) * w + w * rng.uniform(-1.0, 1.0) * r * sn
        add("crossing", c, n, r, tri)
    for _ in range(30):  # far away
        tri = _random_triangle(rng)
        c = tri.mean(axis=0) + _random_unit(rng) * rng.uniform(10.0, 100.0)
        add("far", c, _random_unit(rng), rng.uniform(0.05, 5.0), tri)
    for _ in range(30):  # points (R = 0)
        tri = _random_triangle(rng)
        c = tri.mean(axis=0) + rng.normal(size=3) * rng.uniform(0.2, 2.0)
        add("point", c, _random_unit(rng), 0.0, tri)
    return out


CASES = _cases()


def test_case_count():
    assert len(CASES) >= 400


@pytest.mark.parametrize("kind", ["random", "parallel", "edge", "vertex", "crossing", "far", "point"])
def test_random_against_reference(kind):
    feats = set()
    for k, c, n, r, tri in CASES:
        if k != kind:
            continue
        d, p, t, feat = _call(c, n, r, tri)
        ref = reference_distance(c, n, r, tri)
        parallel = np.linalg.norm(np.cross(n, _tri_normal(tri))) < PARALLEL_TOL
        _check(c, n, r, tri, d, p, t, feat, ref, parallel)
        feats.add(feat)
        # symmetry: (a, b, c) -> (a, c, b) with w negated gives the same distance
        # (bitwise for non-parallel disks: same face formulas up to exact negations, same oriented edges)
        d2, p2, t2, feat2 = _call(c, n, r, tri[[0, 2, 1]])
        if parallel or r == 0.0:
            assert abs(d2 - d) <= 1e-11 * _size(c, r, tri)
        else:
            assert d2 == d
        if kind == "point":
            dp, tx, ty, tz, fp = point_triangle(*c, *tri.ravel())
            assert dp == d
            np.testing.assert_array_equal(np.array([tx, ty, tz]), t)
    # the families exercise the intended branches
    expected = {
        "random": {FACE},
        "parallel": {FACE},
        "edge": {EDGE_AB, EDGE_BC, EDGE_CA},
        "vertex": {VERTEX_A, VERTEX_B, VERTEX_C},
        "crossing": {INTERSECT},
    }.get(kind, set())
    for f in expected:
        assert f in feats, (kind, f, feats)


def test_point_triangle_against_independent_reference():
    rng = np.random.default_rng(7)
    feats = set()
    for _ in range(500):
        tri = _random_triangle(rng)
        p = tri.mean(axis=0) + rng.normal(size=3) * rng.uniform(0.1, 3.0)
        d, tx, ty, tz, feat = point_triangle(*p, *tri.ravel())
        dr, tr = point_triangle_ref(p, tri)
        L = np.linalg.norm(p - tri.mean(axis=0)) + 3.0
        assert abs(d - dr) <= 1e-12 * L
        assert np.linalg.norm(np.array([tx, ty, tz]) - tr) <= 1e-9 * L
        feats.add(feat)
    assert feats == {FACE, EDGE_AB, EDGE_BC, EDGE_CA, VERTEX_A, VERTEX_B, VERTEX_C}


# ---------------------------------------------------------------------------------------------
# designed cases with analytic answers (triangle a = 0, b = 4 x, c = 4 y, w = +z)
# ---------------------------------------------------------------------------------------------
TRI = np.array([[0.0, 0.0, 0.0], [4.0, 0.0, 0.0], [0.0, 4.0, 0.0]])


def _rotation(seed):
    q, _ = np.linalg.qr(np.random.default_rng(seed).normal(size=(3, 3)))
    return q * np.sign(np.linalg.det(q))


@pytest.mark.parametrize("alpha", [0.1, 0.7, 1.3])
def test_face_hit(alpha):
    c = np.array([1.0, 1.0, 2.0])
    n = np.array([0.0, math.sin(alpha), math.cos(alpha)])
    d, p, t, feat = _call(c, n, 1.0, TRI)
    assert feat == FACE
    assert abs(d - (2.0 - math.sin(alpha))) <= 1e-14
    np.testing.assert_allclose(p, [1.0, 1.0 + math.cos(alpha), 2.0 - math.sin(alpha)], atol=1e-14)
    np.testing.assert_allclose(t, [1.0, 1.0 + math.cos(alpha), 0.0], atol=1e-14)
    _check(c, n, 1.0, TRI, d, p, t, feat)


@pytest.mark.parametrize("seed", [None, 1, 2])
def test_edge_hit(seed):
    # vertical disk (plane x = 1.5) beside edge AB (y < 0), above the plane: the edge pierces the
    # disk plane at (1.5, 0, 0), so dist = |(Y, Z)| - R in that plane
    Y, Z, R = 1.0, 0.8, 0.7
    c = np.array([1.5, -Y, Z])
    n = np.array([1.0, 0.0, 0.0])
    rho = math.hypot(Y, Z)
    p_ex = np.array([1.5, -Y + R * Y / rho, Z - R * Z / rho])
    t_ex = np.array([1.5, 0.0, 0.0])
    tri = TRI
    if seed is not None:  # the same configuration rigidly moved: same distance and feature
        rot = _rotation(seed)
        shift = np.random.default_rng(seed).normal(size=3) * 5.0
        c, n, tri, p_ex, t_ex = (
            c @ rot.T + shift,
            n @ rot.T,
            tri @ rot.T + shift,
            p_ex @ rot.T + shift,
            t_ex @ rot.T + shift,
        )
    d, p, t, feat = _call(c, n, R, tri)
    assert feat == EDGE_AB
    assert abs(d - (rho - R)) <= 1e-13
    np.testing.assert_allclose(p, p_ex, atol=1e-12)
    np.testing.assert_allclose(t, t_ex, atol=1e-12)
    # contact normal perpendicular to the edge
    assert abs(np.dot((p - t) / d, _unit(tri[1] - tri[0]))) <= 1e-12
    _check(c, n, R, tri, d, p, t, feat)
    # the same edge seen as BC / CA after relabelling the vertices
    for perm, f in (([2, 0, 1], EDGE_BC), ([1, 2, 0], EDGE_CA)):
        d2, _, _, f2 = _call(c, n, R, tri[perm])
        assert f2 == f and abs(d2 - d) <= 1e-13


def test_vertex_hit():
    # disk in the plane y = -0.3 (normal y) beyond vertex b = (4, 0, 0): every disk point is in the
    # Voronoi region of b, so dist = point-disk distance of b
    c = np.array([5.2, -0.3, 0.5])
    n = np.array([0.0, 1.0, 0.0])
    R = 0.6
    d, p, t, feat = _call(c, n, R, TRI)
    assert feat == VERTEX_B
    qv = np.array([4.0 - 5.2, 0.0, -0.5])  # in-plane offset of b from C, |q| = 1.3
    assert abs(d - math.sqrt(0.3**2 + (1.3 - R) ** 2)) <= 1e-14
    np.testing.assert_array_equal(t, TRI[1])
    np.testing.assert_allclose(p, c + R * qv / 1.3, atol=1e-14)
    np.testing.assert_allclose((p - t) / d, _unit(c + R * qv / 1.3 - TRI[1]), atol=1e-13)
    _check(c, n, R, TRI, d, p, t, feat)


@pytest.mark.parametrize("sign", [1.0, -1.0])
@pytest.mark.parametrize("R", [0.5, 10.0])
def test_parallel_interior(sign, R):
    c = np.array([1.0, 1.0, 0.5])
    n = np.array([0.0, 0.0, sign])
    d, p, t, feat = _call(c, n, R, TRI)
    assert feat == FACE and d == 0.5
    np.testing.assert_array_equal(p, c)
    np.testing.assert_array_equal(t, [1.0, 1.0, 0.0])


@pytest.mark.parametrize("tilt", [0.0, 1e-11])
def test_parallel_edge_and_vertex_region(tilt):
    n = np.array([0.0, math.sin(tilt), math.cos(tilt)])
    w = np.array([0.0, 0.0, 1.0])
    # foot of C beyond edge AB, projections overlapping: T on the edge, P - T along w
    c = np.array([1.5, -0.3, 0.5])
    d, p, t, feat = _call(c, n, 1.0, TRI)
    assert feat == EDGE_AB
    assert abs(d - 0.5) <= 1e-11
    np.testing.assert_allclose(t, [1.5, 0.0, 0.0], atol=1e-15)
    assert np.linalg.norm(np.cross(p - t, w)) <= 1e-12 * d
    _check(c, n, 1.0, TRI, d, p, t, feat, parallel=True)
    # foot beyond vertex c
    c = np.array([-0.2, 4.3, -0.7])
    d, p, t, feat = _call(c, n, 1.0, TRI)
    assert feat == VERTEX_C and abs(d - 0.7) <= 1e-11
    np.testing.assert_array_equal(t, TRI[2])
    assert np.linalg.norm(np.cross(p - t, w)) <= 1e-12 * d
    # disjoint projections: 2-D circle-triangle distance combined with the height
    c = np.array([1.5, -2.0, 0.5])
    d, p, t, feat = _call(c, n, 1.0, TRI)
    assert feat == EDGE_AB and abs(d - math.hypot(0.5, 1.0)) <= 1e-11


def test_intersecting():
    # vertical disk through the interior
    c = np.array([1.0, 1.0, 0.2])
    for n in (np.array([1.0, 0.0, 0.0]), _unit([1.0, 2.0, 0.5])):
        d, p, t, feat = _call(c, n, 0.5, TRI)
        assert feat == INTERSECT and d == 0.0
        _check(c, n, 0.5, TRI, d, p, t, feat)
        assert _bary(t, TRI).min() >= 0.0
    # an edge piercing a disk centred just outside the triangle
    c = np.array([2.0, -0.1, 0.05])
    n = _unit([1.0, 1.0, 0.3])
    d, p, t, feat = _call(c, n, 0.5, TRI)
    assert feat == INTERSECT and d == 0.0
    _check(c, n, 0.5, TRI, d, p, t, feat)
    # coplanar, overlapping
    d, p, t, feat = _call(np.array([-0.2, 1.0, 0.0]), np.array([0.0, 0.0, 1.0]), 0.5, TRI)
    assert feat == INTERSECT and d == 0.0
    # tangent to the face: touching rim point over the interior
    n = _unit([0.0, 1.0, 1.0])
    c = np.array([1.0, 1.0, 0.5 / math.sqrt(2.0)])
    d, p, t, feat = _call(c, n, 0.5, TRI)
    assert d <= 1e-15 and feat in (FACE, INTERSECT)


@pytest.mark.parametrize(
    "pt, dist, feat",
    [
        ((1.0, 1.0, 0.7), 0.7, FACE),
        ((1.0, 1.0, -0.7), 0.7, FACE),
        ((2.0, -0.6, 0.8), 1.0, EDGE_AB),  # point-edge: sqrt(0.6^2 + 0.8^2)
        ((3.0, 3.0, 0.0), math.sqrt(2.0), EDGE_BC),  # in-plane beyond the hypotenuse
        ((-0.3, 2.0, 0.4), 0.5, EDGE_CA),
        ((-1.0, -2.0, 2.0), 3.0, VERTEX_A),
        ((6.0, -1.0, 2.0), 3.0, VERTEX_B),
        ((-2.0, 5.0, 2.0), 3.0, VERTEX_C),
    ],
)
def test_point_reduces_to_point_triangle(pt, dist, feat):
    c = np.array(pt)
    n = _unit([0.3, -0.2, 1.0])
    d, p, t, f = _call(c, n, 0.0, TRI)
    dp, tx, ty, tz, fp = point_triangle(*c, *TRI.ravel())
    assert f == feat == fp
    assert abs(d - dist) <= 1e-14 and d == dp
    np.testing.assert_array_equal(p, c)
    np.testing.assert_array_equal(t, [tx, ty, tz])


def test_shared_edge_bitwise_identical():
    # two triangles (a, b, c) and (b, a, d) sharing edge ab, a disk nearest to that edge: both see the
    # same edge candidate (edges are oriented canonically), so the caller can de-duplicate exactly
    rng = np.random.default_rng(11)
    hits = 0
    for _ in range(200):
        a, b = rng.normal(size=3), rng.normal(size=3)
        mid, e = 0.5 * (a + b), _unit(b - a)
        s1, s2 = _perp(rng, e), _perp(rng, e)
        t1 = np.array([a, b, mid + s1])
        t2 = np.array([b, a, mid + s2])
        out = _unit(-(s1 + s2)) if np.linalg.norm(s1 + s2) > 0.2 else _perp(rng, e)
        c = mid + rng.uniform(-0.3, 0.3) * (b - a) + out * rng.uniform(0.8, 2.0)
        n = _random_unit(rng)
        r = rng.uniform(0.1, 0.5)
        r1 = _call(c, n, r, t1)
        r2 = _call(c, n, r, t2)
        if r1[3] == EDGE_AB and r2[3] == EDGE_AB:
            hits += 1
            assert r1[0] == r2[0]
            np.testing.assert_array_equal(r1[1], r2[1])
            np.testing.assert_array_equal(r1[2], r2[2])
    assert hits >= 50


# ---------------------------------------------------------------------------------------------
# continuity across the face/edge seam (the distance is 1-Lipschitz in a translation)
# ---------------------------------------------------------------------------------------------
@pytest.mark.parametrize(
    "start, end, n, seen",
    [
        ((1.7, 1.5, 0.6), (1.7, -1.5, 0.9), (0.3, 0.5, 0.8), {FACE, EDGE_AB}),  # across edge AB
        ((1.0, 1.0, 0.55), (3.5, 3.5, 0.55), (0.6, -0.2, 0.8), {FACE, EDGE_BC}),  # across edge BC
        ((3.0, 0.5, 0.7), (5.5, -1.0, 0.7), (0.1, 0.6, 0.8), {EDGE_BC, VERTEX_B}),  # edge BC to vertex B
    ],
)
def test_continuity_across_seams(start, end, n, seen):
    start, end, n = np.array(start), np.array(end), _unit(n)
    R = 0.8
    steps = 1000
    step = np.linalg.norm(end - start) / steps
    ds, feats = [], set()
    for k in range(steps + 1):
        c = start + (end - start) * (k / steps)
        d, p, t, feat = _call(c, n, R, TRI)
        ds.append(d)
        feats.add(feat)
        if k % 50 == 0:
            _check(c, n, R, TRI, d, p, t, feat)
    jumps = np.abs(np.diff(ds))
    assert jumps.max() <= step * (1.0 + 1e-9), jumps.max() / step
    assert seen <= feats, feats
