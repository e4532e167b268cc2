"""Closest points on curves and surfaces (geometry/queries.py): the global minimum.

Oracles: closed forms (circle, line segment, parabola vertex, sphere, torus, flat patch),
brute-force dense sampling followed by a local refinement around the best sample (scipy's
bounded ``minimize_scalar`` for curves, zooming grids for surfaces), and hypothesis properties
(the distance never exceeds that of any sampled curve point). Every bad input: the error
type and the argument's name in the message.
"""

from __future__ import annotations

import math
import zlib
from typing import Any

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.optimize import minimize_scalar

from casteljau import (
    BezierCurve,
    BezierSurface,
    BSplineCurve,
    BSplineSurface,
    NURBSCurve,
    NURBSSurface,
    circle,
    datasets,
    sphere,
    torus,
)
from casteljau.errors import ParameterError
from casteljau.geometry import closest_point, closest_point_surface


def _brute_curve(curve: Any, q: np.ndarray, n: int = 20001) -> tuple[np.ndarray, np.ndarray]:
    """Dense sampling, then a bounded 1-D minimization around every local minimum of the
    sampled distance (not only the best sample: two minima whose sampled values differ by
    less than the sampling error would otherwise leave the oracle in the wrong basin)."""
    lo, hi = curve.domain
    ts = np.linspace(lo, hi, n)
    P = curve.evaluate(ts)
    d2 = np.sum((P[None] - q[:, None]) ** 2, axis=-1)
    h = (hi - lo) / (n - 1)
    padded = np.pad(d2, ((0, 0), (1, 1)), constant_values=np.inf)
    local = (d2 <= padded[:, :-2]) & (d2 <= padded[:, 2:])
    out_t, out_d = [], []
    for k in range(len(q)):
        cand = []
        for i in np.flatnonzero(local[k]):
            a, b = max(lo, ts[i] - h), min(hi, ts[i] + h)
            res = minimize_scalar(
                lambda t, k=k: float(np.sum((curve.evaluate(t) - q[k]) ** 2)),
                bounds=(a, b),
                method="bounded",
                options={"xatol": 1e-13},
            )
            cand += [(res.fun, res.x), (d2[k, i], ts[i])]
        f, t = min(cand)
        out_t.append(t)
        out_d.append(math.sqrt(f))
    return np.array(out_t), np.array(out_d)


# ---------------------------------------------------------------------- curves
def test_circle_closed_form() -> None:
    rng = np.random.default_rng(0)
    q = rng.normal(size=(500, 2)) * 2
    unit = circle([1.0, -1.0], 1.5)
    t, p, d = closest_point(unit, q)
    r = q - [1.0, -1.0]
    rho = np.linalg.norm(r, axis=1)
    np.testing.assert_allclose(d, np.abs(rho - 1.5), rtol=0, atol=2e-15)
    np.testing.assert_allclose(p, [1.0, -1.0] + 1.5 * r / rho[:, None], rtol=0, atol=2e-15)
    np.testing.assert_allclose(unit.evaluate(t), p, atol=1e-15)


def test_segment_projection_closed_form() -> None:
    seg = BezierCurve([[1.0, 2.0, 0.0], [4.0, -2.0, 1.0]])
    rng = np.random.default_rng(1)
    q = rng.uniform(-3, 6, size=(300, 3))
    a, b = seg.control_points
    u = np.clip(((q - a) @ (b - a)) / np.dot(b - a, b - a), 0, 1)
    t, p, d = closest_point(seg, q)
    np.testing.assert_allclose(t, u, rtol=0, atol=1e-15)
    np.testing.assert_allclose(d, np.linalg.norm(q - (a + u[:, None] * (b - a)), axis=1),
                               rtol=1e-14, atol=1e-15)


def test_parabola_global_not_local() -> None:
    # y = x^2: from (0, y0) with y0 < 1/2 the vertex is nearest; for y0 > 1/2 the two
    # points x = +-sqrt(y0 - 1/2) are, and the vertex is only a local maximum of the
    # distance
    parabola = BezierCurve([[-2.0, 4.0], [0.0, -4.0], [2.0, 4.0]])
    q = np.array([[0.0, 0.3], [0.0, 2.5], [0.1, 2.5], [-0.1, 2.5]])
    t, p, d = closest_point(parabola, q)
    assert d[0] == pytest.approx(0.3, abs=1e-15)
    np.testing.assert_allclose(np.abs(p[1, 0]), math.sqrt(2.0), rtol=1e-14)
    np.testing.assert_allclose(d[1], math.sqrt(2.0 + 0.25), rtol=1e-14)
    # from (+-0.1, 2.5): the root of 4 x^3 - 8 x -+ 0.2 = 0 on the query's side
    roots = np.roots([4.0, 0.0, -8.0, -0.2]).real
    x = roots.max()
    np.testing.assert_allclose(p[2], [x, x * x], rtol=1e-14)
    np.testing.assert_allclose(p[3], [-x, x * x], rtol=1e-14)


@pytest.mark.parametrize("kind", ["bezier", "bspline", "nurbs", "periodic"])
@pytest.mark.parametrize("dim", [2, 3])
def test_random_curves_against_brute_force(kind: str, dim: int) -> None:
    # a seed fixed across runs (Python's hash() of a string changes with PYTHONHASHSEED)
    rng = np.random.default_rng(zlib.crc32(f"{kind}-{dim}".encode()))
    if kind == "bezier":
        curve: Any = BezierCurve(rng.normal(size=(6, dim)))
    elif kind == "bspline":
        knots = np.r_[0, 0, 0, 0, np.sort(rng.random(6)), 1, 1, 1, 1]
        curve = BSplineCurve(rng.normal(size=(10, dim)), knots, 3)
    elif kind == "nurbs":
        knots = np.r_[0, 0, 0, np.sort(rng.random(5)), 1, 1, 1]
        curve = NURBSCurve(rng.normal(size=(8, dim)), knots, 2, rng.uniform(0.3, 3.0, 8))
    else:
        curve = BSplineCurve.periodic_curve(rng.normal(size=(7, dim)), 3)
    q = rng.normal(size=(60, dim)) * 1.5
    t, p, d = closest_point(curve, q)
    tb, db = _brute_curve(curve, q)
    # never worse than the refined brute force; equal up to its accuracy
    assert np.all(d <= db + 1e-12)
    np.testing.assert_allclose(d, db, rtol=0, atol=1e-9)
    np.testing.assert_allclose(np.linalg.norm(curve.evaluate(t) - q, axis=1), d, atol=1e-14)
    np.testing.assert_allclose(curve.evaluate(t), p, atol=1e-14)


def test_shapes() -> None:
    curve = BezierCurve([[0.0, 0.0], [1.0, 2.0], [2.0, 0.0]])
    t, p, d = closest_point(curve, [1.0, 3.0])
    assert t.shape == () and p.shape == (2,) and d.shape == ()
    assert float(t) == pytest.approx(0.5, abs=1e-15)
    q = np.random.default_rng(2).normal(size=(2, 3, 2))
    t, p, d = closest_point(curve, q)
    assert t.shape == (2, 3) and p.shape == (2, 3, 2) and d.shape == (2, 3)
    t2, _, _ = closest_point(curve, q.reshape(-1, 2))
    np.testing.assert_array_equal(t.ravel(), t2)
    t, p, d = closest_point(curve, np.zeros((0, 2)))
    assert t.shape == (0,) and p.shape == (0, 2)


@settings(max_examples=60, deadline=None)
@given(st.integers(0, 2**32 - 1))
def test_never_farther_than_any_sample(seed: int) -> None:
    rng = np.random.default_rng(seed)
    curve = BezierCurve(rng.uniform(-1, 1, size=(rng.integers(2, 7), 2)))
    q = rng.uniform(-2, 2, size=(20, 2))
    _, _, d = closest_point(curve, q)
    P = curve.evaluate(np.linspace(0, 1, 2001))
    dmin = np.sqrt(np.min(np.sum((P[None] - q[:, None]) ** 2, axis=-1), axis=1))
    assert np.all(d <= dmin + 1e-13)


# ---------------------------------------------------------------------- surfaces
def test_sphere_closed_form() -> None:
    ball = sphere([1.0, 2.0, -1.0], 2.0)
    rng = np.random.default_rng(3)
    q = [1.0, 2.0, -1.0] + rng.normal(size=(300, 3)) * 2
    res = closest_point_surface(ball, q)
    r = q - [1.0, 2.0, -1.0]
    rho = np.linalg.norm(r, axis=1)
    np.testing.assert_allclose(res.distances, np.abs(rho - 2.0), rtol=0, atol=1e-14)
    np.testing.assert_allclose(res.points, [1.0, 2.0, -1.0] + 2 * r / rho[:, None], atol=1e-14)
    np.testing.assert_allclose(ball.evaluate(res.parameters[:, 0], res.parameters[:, 1]),
                               res.points, atol=1e-14)


def test_torus_closed_form() -> None:
    ring = torus([0.0, 0.0, 0.0], 3.0, 1.0)
    rng = np.random.default_rng(4)
    q = rng.uniform(-5, 5, size=(300, 3))
    q = q[np.hypot(q[:, 0], q[:, 1]) > 0.5]  # off the axis (every point of a circle is nearest)
    res = closest_point_surface(ring, q)
    rho = np.hypot(q[:, 0], q[:, 1])
    want = np.abs(np.hypot(rho - 3.0, q[:, 2]) - 1.0)
    np.testing.assert_allclose(res.distances, want, rtol=0, atol=1e-13)


def test_flat_patch_projection() -> None:
    flat = BezierSurface([[[0, 0, 0], [0, 1, 0]], [[1, 0, 0], [1, 1, 0]]])
    q = np.random.default_rng(5).uniform(-1, 2, size=(200, 3))
    res = closest_point_surface(flat, q)
    want = np.stack([np.clip(q[:, 0], 0, 1), np.clip(q[:, 1], 0, 1), np.zeros(len(q))], 1)
    np.testing.assert_allclose(res.points, want, atol=1e-15)
    np.testing.assert_allclose(res.parameters, want[:, :2], atol=1e-15)


def _brute_patches(patches: Any, q: np.ndarray, n: int = 81) -> np.ndarray:
    """Dense grid sampling of every patch, then three zooms (a 21 x 21 grid over the
    neighbourhood of the best point, shrinking tenfold each time) on the best patch."""
    g = np.linspace(0, 1, n)
    G = patches.evaluate_grid(g, g)  # (P, n, n, 3)
    d2 = np.sum((G[None] - q[:, None, None, None]) ** 2, axis=-1)
    flat = d2.reshape(len(q), -1)
    best = np.argmin(flat, axis=1)
    out = []
    for k, b in enumerate(best):
        pk, i, j = np.unravel_index(b, G.shape[:3])
        patch = patches[int(pk)]
        u, v, h, f = g[i], g[j], 1.0 / (n - 1), flat[k, b]
        for _ in range(3):
            gu = np.clip(u + np.linspace(-h, h, 21), 0, 1)
            gv = np.clip(v + np.linspace(-h, h, 21), 0, 1)
            L = np.sum((patch.evaluate_grid(gu, gv) - q[k]) ** 2, axis=-1)
            a, c = np.unravel_index(np.argmin(L), L.shape)
            u, v, f, h = gu[a], gv[c], min(f, L[a, c]), h / 10
        out.append(math.sqrt(f))
    return np.array(out)


def test_teapot_against_brute_force() -> None:
    pot = datasets.teapot()
    rng = np.random.default_rng(6)
    q = rng.uniform([-3.5, -2.5, -0.5], [4.0, 2.5, 3.5], size=(50, 3))
    res = closest_point_surface(pot, q)
    want = _brute_patches(pot, q, 61)
    assert np.all(res.distances <= want + 1e-12)
    np.testing.assert_allclose(res.distances, want, rtol=0, atol=1e-7)
    # patch-local parameters and the patch index reproduce the point
    pts = np.stack([pot[int(k)].evaluate(u, v) for k, (u, v) in zip(res.patch, res.parameters,
                                                                       strict=True)])
    np.testing.assert_allclose(pts, res.points, atol=1e-14)


def test_rational_bspline_surface_against_brute_force() -> None:
    rng = np.random.default_rng(7)
    net = np.zeros((5, 4, 3))
    net[..., 0], net[..., 1] = np.meshgrid(np.linspace(0, 2, 5), np.linspace(0, 1.5, 4),
                                           indexing="ij")
    net[..., 2] = rng.normal(size=(5, 4)) * 0.5
    ku = [0, 0, 0, 0.4, 0.7, 1, 1, 1]
    kv = [0, 0, 0, 0.5, 1, 1, 1]
    for surface in (
        BSplineSurface(net, ku, kv, 2, 2),
        NURBSSurface(net, ku, kv, 2, 2, rng.uniform(0.4, 2.5, size=(5, 4))),
    ):
        q = rng.uniform([-0.5, -0.5, -1.5], [2.5, 2.0, 1.5], size=(25, 3))
        res = closest_point_surface(surface, q)
        want = _brute_patches(surface.to_bezier_patches(), q)
        np.testing.assert_allclose(res.distances, want, rtol=0, atol=1e-7)
        u, v = res.parameters.T
        np.testing.assert_allclose(surface.evaluate(u, v), res.points, atol=1e-14)


def test_surface_shapes() -> None:
    ball = sphere([0.0, 0.0, 0.0], 1.0)
    res = closest_point_surface(ball, [0.0, 0.0, 3.0])
    assert res.parameters.shape == (2,) and res.points.shape == (3,) and res.distances.shape == ()
    np.testing.assert_allclose(res.points, [0, 0, 1], atol=1e-15)
    res = closest_point_surface(ball, np.ones((2, 2, 3)))
    assert res.parameters.shape == (2, 2, 2) and res.patch.shape == (2, 2)


# ---------------------------------------------------------------------- bad input
def test_bad_inputs_name_the_argument() -> None:
    curve = BezierCurve([[0.0, 0.0], [1.0, 1.0]])
    with pytest.raises(ParameterError, match="curve"):
        closest_point([[0, 0], [1, 1]], [0, 0])
    with pytest.raises(ParameterError, match="points"):
        closest_point(curve, [0.0, 0.0, 0.0])
    with pytest.raises(ParameterError, match="points"):
        closest_point(curve, [[0.0, np.nan]])
    with pytest.raises(ParameterError, match="points"):
        closest_point(curve, "here")
    with pytest.raises(ParameterError, match="points"):
        closest_point(curve, 1.0)
    with pytest.raises(ParameterError, match="surface"):
        closest_point_surface(curve, [0, 0, 0])
    ball = sphere([0.0, 0.0, 0.0], 1.0)
    with pytest.raises(ParameterError, match="points"):
        closest_point_surface(ball, [[0.0, 1.0]])
    with pytest.raises(ParameterError, match="points"):
        closest_point_surface(ball, [np.inf, 0.0, 0.0])
