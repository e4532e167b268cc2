"""Adaptive flattening: the guaranteed bound proved by dense sampling, the segment count
against a greedy optimum, and the chord bound against sampled maxima and closed forms."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.spatial import cKDTree

from casteljau import (
    BezierCurve,
    BSplineCurve,
    NURBSCurve,
    PiecewiseBezierCurve,
    arc,
    circle,
    conic,
    ellipse,
)
from casteljau.errors import ParameterError
from casteljau.tessellate import Polyline, flatten, flatten_curves
from casteljau.tessellate.flatten import chord_bound

RNG = np.random.default_rng(20240601)


def _segment_distance(X: np.ndarray, A: np.ndarray, B: np.ndarray) -> np.ndarray:
    """Distance of points ``X (m, d)`` to the segments ``A (m, d)``-``B (m, d)``."""
    c = B - A
    L2 = np.einsum("md,md->m", c, c)
    s = np.einsum("md,md->m", X - A, c) / np.where(L2 > 0, L2, 1.0)
    s = np.clip(np.where(L2 > 0, s, 0.0), 0.0, 1.0)
    return np.linalg.norm(X - (A + s[:, None] * c), axis=1)


def _curves() -> dict[str, object]:
    rng = np.random.default_rng(7)
    uniform = np.r_[[0.0] * 4, np.linspace(0, 1, 6)[1:-1], [1.0] * 4]
    line = BezierCurve([[0.0, 0.0], [1.0, 0.5]])
    quarter = conic([1.0, 0.5], [1.0, 1.5], [0.0, 1.5], math.sqrt(0.5))
    cubic = BezierCurve([[0.0, 1.5], [-1.0, 1.5], [-1.0, 0.0], [0.0, -0.5]])
    return {
        "parabola": BezierCurve([[0.0, 0.0], [1.0, 2.0], [2.0, 0.0]]),
        "parabola-skew": BezierCurve([[0.0, 0.0], [3.0, 1.0], [2.0, 0.0]]),
        "cubic-arc": BezierCurve([[0, 0], [0, 1], [1, 1], [1, 0]]),
        "cubic-inflection": BezierCurve([[0, 0], [1, 2], [2, -2], [3, 0]]),
        "cubic-cusp": BezierCurve([[0, 0], [1, 1], [0, 1], [1, 0]]),
        "cubic-loop": BezierCurve([[0, 0], [2, 1], [-1, 1], [1, 0]]),
        "straight-uneven": BezierCurve([[0, 0], [0.9, 0], [0.95, 0], [1, 0]]),
        "quintic": BezierCurve(rng.normal(size=(6, 2))),
        "rational-quartic": BezierCurve(rng.normal(size=(5, 2)), rng.uniform(0.2, 5.0, 5)),
        "circle": circle([0.0, 0.0], 1.0),
        "ellipse": ellipse([0.0, 0.0], [3.0, 0.0], [0.0, 1.0]),
        "hyperbola": conic([0, 0], [1, 1], [2, 0], 3.0),
        "arc-3d": arc([0.0, 0.0, 1.0], 2.0, 0.3, 4.0, normal=[1.0, 1.0, 1.0]),
        "bspline": BSplineCurve(rng.normal(size=(8, 2)), uniform, 3),
        "nurbs": NURBSCurve(rng.normal(size=(8, 2)), uniform, 3, rng.uniform(0.3, 3.0, 8)),
        "helix": BSplineCurve(
            np.c_[np.cos(np.arange(8)), np.sin(np.arange(8)), 0.3 * np.arange(8)], uniform, 3
        ),
        "periodic": BSplineCurve.periodic_curve(
            [[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0], [0.0, -1.0]], 3, domain=(0, 4)
        ),
        "svg-like": PiecewiseBezierCurve.from_segments([line, quarter, cubic]),
        "gap": PiecewiseBezierCurve([[[0, 0], [1, 1], [2, 0]], [[3, 0], [4, -1], [5, 0]]]),
        "one-d": BezierCurve([[0.0], [3.0], [-2.0], [1.0]]),
    }


CURVES = _curves()


def _size(curve) -> float:
    lo, hi = curve.bounding_box()
    return float(np.max(hi - lo))


# ----------------------------------------------------------------------------- guarantee
@pytest.mark.parametrize("name", sorted(CURVES))
@pytest.mark.parametrize("relative", [1e-2, 1e-4])
def test_every_curve_point_is_within_tol_of_its_chord(name, relative):
    """1e5 samples per Bezier segment: every sample C(t) is within tol of the polyline edge
    whose parameter interval holds t (stronger than: within tol of the polyline)."""
    curve = CURVES[name]
    tol = relative * _size(curve)
    line = flatten(curve, tol)
    T = line.parameters
    P = line.points
    pw = PiecewiseBezierCurve.from_curve(curve)
    brk = pw.breaks
    t = np.concatenate(
        [np.linspace(brk[k], brk[k + 1], 100_000) for k in range(pw.num_segments)]
    )
    X = curve(t)
    # the edge holding t: the last vertex with parameter <= t (at a gap the two ends share
    # a parameter and t = b belongs to the later segment, as in evaluation)
    edge = np.clip(np.searchsorted(T, t, side="right") - 1, 0, len(T) - 2)
    d = _segment_distance(X, P[edge], P[edge + 1])
    assert d.max() <= tol, (name, d.max() / tol)


@pytest.mark.parametrize("name", sorted(set(CURVES) - {"gap"}))
def test_every_polyline_point_is_within_tol_of_the_curve(name):
    """The converse direction (Hausdorff): points along every edge are within tol of the
    curve, measured against 1e5 curve samples per segment (plus half their spacing)."""
    curve = CURVES[name]
    tol = 1e-2 * _size(curve)
    line = flatten(curve, tol)
    pw = PiecewiseBezierCurve.from_curve(curve)
    brk = pw.breaks
    t = np.concatenate(
        [np.linspace(brk[k], brk[k + 1], 100_000) for k in range(pw.num_segments)]
    )
    X = curve(t)
    spacing = float(np.max(np.linalg.norm(np.diff(X, axis=0), axis=1)))
    s = np.linspace(0.0, 1.0, 33)
    E = line.points[:-1, None, :] + s[None, :, None] * np.diff(line.points, axis=0)[:, None]
    dist, _ = cKDTree(X).query(E.reshape(-1, curve.dim))
    assert dist.max() <= tol + 0.5 * spacing


def test_gap_edges_join_both_ends():
    line = flatten(CURVES["gap"], 1e-2)
    T = line.parameters
    (at,) = np.flatnonzero(T[:-1] == T[1:])
    assert T[at] == 1.0
    np.testing.assert_array_equal(line.points[at], [2.0, 0.0])
    np.testing.assert_array_equal(line.points[at + 1], [3.0, 0.0])


@pytest.mark.parametrize("name", sorted(CURVES))
def test_vertices_are_curve_points_in_order(name):
    curve = CURVES[name]
    line = flatten(curve, 1e-3 * _size(curve))
    assert isinstance(line, Polyline) and not line.closed
    T = line.parameters
    lo, hi = curve.domain
    assert T[0] == lo and T[-1] == hi
    assert np.all(np.diff(T) >= 0)
    if name != "gap":
        assert np.all(np.diff(T) > 0)
        scale = float(np.max(np.abs(curve.control_points)))
        np.testing.assert_allclose(line.points, curve(T), rtol=0, atol=64 * 2.2e-16 * scale)
    # every segment end is a vertex
    brk = PiecewiseBezierCurve.from_curve(curve).breaks
    assert set(brk.tolist()) <= set(T.tolist())


def test_lines_and_straight_curves_give_one_edge_per_segment():
    poly = PiecewiseBezierCurve([[[0, 0], [1, 0]], [[1, 0], [1, 2]], [[1, 2], [0, 0]]])
    assert len(flatten(poly, 1e-12)) == 4
    # a straight cubic whose parameterization is far from uniform: geometric, not
    # parametric, distance
    assert len(flatten(CURVES["straight-uneven"], 1e-12)) == 2
    # a 1-D curve that stays inside its chord, and one that overshoots it
    inside = BezierCurve([[0.0], [2.0], [-1.0], [1.0]])
    assert len(flatten(inside, 1e-9)) == 2
    assert len(flatten(CURVES["one-d"], 1e-3)) > 2


def test_circle_vertices_and_chords():
    """The exact NURBS circle: vertices at radius 1, every chord's sagitta within tol."""
    tol = 1e-4
    line = flatten(circle([0.0, 0.0], 1.0), tol)
    r = np.linalg.norm(line.points, axis=1)
    np.testing.assert_allclose(r, 1.0, rtol=0, atol=4e-16)
    mid = 0.5 * (line.points[1:] + line.points[:-1])
    sagitta = 1.0 - np.linalg.norm(mid, axis=1)
    assert sagitta.max() <= tol
    # the count is the exact optimum for four quarter arcs: a chord of angle theta has
    # sagitta 1 - cos(theta / 2), so each quarter needs ceil((pi / 2) / (2 acos(1 - tol)))
    assert len(line) - 1 == 4 * math.ceil(math.pi / (4 * math.acos(1.0 - tol)))


def test_scaling_by_a_power_of_two_gives_the_same_parameters():
    curve = CURVES["nurbs"]
    a = flatten(curve, 1e-3)
    scaled = NURBSCurve(8.0 * curve.control_points, curve.knots, 3, curve.weights)
    b = flatten(scaled, 8e-3)
    np.testing.assert_array_equal(a.parameters, b.parameters)
    np.testing.assert_array_equal(8.0 * a.points, b.points)


# ----------------------------------------------------------------------------- count
def _greedy_count(segment: BezierCurve, tol: float) -> int:
    """The fewest chords by the greedy rule: from each start, the farthest end parameter
    whose chord stays within tol of the curve, by bisection on 256 dense samples."""
    s0, count = 0.0, 0

    def fits(a: float, b: float) -> bool:
        X = segment(np.linspace(a, b, 256))
        A = np.broadcast_to(X[0], X.shape)
        B = np.broadcast_to(X[-1], X.shape)
        return bool(_segment_distance(X, A, B).max() <= tol)

    while True:
        count += 1
        if fits(s0, 1.0):
            return count
        lo, hi = s0, 1.0
        for _ in range(30):
            mid = 0.5 * (lo + hi)
            lo, hi = (mid, hi) if fits(s0, mid) else (lo, mid)
        s0 = lo if lo > s0 else hi


COUNTED = [
    "parabola", "parabola-skew", "cubic-arc", "cubic-inflection", "cubic-cusp", "cubic-loop",
    "straight-uneven", "quintic", "rational-quartic", "circle", "ellipse", "hyperbola",
    "bspline", "nurbs", "helix",
]


@pytest.mark.parametrize("relative", [1e-2, 1e-3])
def test_segment_count_is_within_1_5_of_the_greedy_optimum(relative):
    ratios = {}
    for name in COUNTED:
        curve = CURVES[name]
        tol = relative * _size(curve)
        ours = len(flatten(curve, tol)) - 1
        segments = PiecewiseBezierCurve.from_curve(curve).segments
        best = sum(_greedy_count(s, tol) for s in segments)
        ratios[name] = ours / best
    assert max(ratios.values()) <= 1.5, ratios
    assert float(np.mean(list(ratios.values()))) <= 1.1, ratios


# ----------------------------------------------------------------------------- the bound
def _sampled_deviation(P: np.ndarray, w: np.ndarray | None, samples: int = 20_001) -> float:
    curve = BezierCurve(P, w)
    X = curve(np.linspace(0.0, 1.0, samples))
    A = np.broadcast_to(P[0], X.shape)
    B = np.broadcast_to(P[-1], X.shape)
    return float(_segment_distance(X, A, B).max())


@settings(max_examples=80, deadline=None)
@given(
    degree=st.integers(1, 6),
    dim=st.integers(1, 3),
    rational=st.booleans(),
    seed=st.integers(0, 2**32 - 1),
)
def test_chord_bound_is_an_upper_bound(degree, dim, rational, seed):
    rng = np.random.default_rng(seed)
    P = rng.normal(size=(degree + 1, dim))
    w = np.exp(rng.uniform(-2.0, 2.0, degree + 1)) if rational else None
    bound = float(chord_bound(P, w))
    sampled = _sampled_deviation(P, w)
    # up to the rounding of the evaluation (the margin flatten subtracts from tol)
    assert bound >= sampled * (1 - 1e-12) - 64 * 2.2e-16 * float(np.max(np.abs(P)))


@settings(max_examples=50, deadline=None)
@given(seed=st.integers(0, 2**32 - 1), rational=st.booleans())
def test_chord_bound_is_exact_for_degree_two(seed, rational):
    rng = np.random.default_rng(seed)
    P = rng.normal(size=(3, 2))
    w = np.exp(rng.uniform(-1.5, 1.5, 3)) if rational else None
    # exact when the curve stays over its chord; sampling then finds the maximum to
    # O(spacing^2)
    c = P[2] - P[0]
    along = (P[1] - P[0]) @ c / (c @ c)
    if not 0.0 <= along <= 1.0:
        return
    bound = float(chord_bound(P, w))
    np.testing.assert_allclose(bound, _sampled_deviation(P, w, 200_001), rtol=1e-8)


def test_chord_bound_closed_forms():
    # circular arcs of angle theta: the sagitta 1 - cos(theta / 2)
    for theta in (0.1, 1.0, math.pi / 2, 2.5):
        p0 = [1.0, 0.0]
        p2 = [math.cos(theta), math.sin(theta)]
        p1 = [1.0, math.tan(theta / 2)]
        got = float(chord_bound([p0, p1, p2], [1.0, math.cos(theta / 2), 1.0]))
        # rounding relative to the unit size of the arc, not to the small sagitta
        np.testing.assert_allclose(got, 2.0 * math.sin(theta / 4) ** 2, rtol=1e-14, atol=1e-16)
    # the same arc with its weights reparameterized (w -> w_i rho^i): the same point set
    got = float(chord_bound([[1.0, 0.0], [1.0, 1.0], [0.0, 1.0]], [1.0, 3 * 2**-0.5, 9.0]))
    np.testing.assert_allclose(got, 1.0 - 2**-0.5, rtol=1e-14)
    # the symmetric cubic arc with inner points at height h: the curve peaks at 3 h / 4
    assert float(chord_bound([[0, 0], [0, 1], [1, 1], [1, 0]])) == 0.75
    # a batch keeps its shape
    batch = np.zeros((2, 3, 4, 2))
    batch[..., 1:, 0] = 1.0
    assert chord_bound(batch).shape == (2, 3)


def test_chord_bound_validation():
    with pytest.raises(ParameterError, match="control_points"):
        chord_bound([[0.0, 0.0]])
    with pytest.raises(ParameterError, match="control_points"):
        chord_bound([[0.0, np.nan], [1.0, 0.0]])
    with pytest.raises(ValueError, match="weights"):
        chord_bound([[0.0, 0.0], [1.0, 0.0]], [1.0, -1.0])
    with pytest.raises(ValueError, match="weights"):
        chord_bound([[0.0, 0.0], [1.0, 0.0]], [1.0, 1.0, 1.0])


# ----------------------------------------------------------------------------- input
@pytest.mark.parametrize("tol", [0.0, -1.0, float("nan"), float("inf"), "a", True, None])
def test_bad_tol(tol):
    with pytest.raises(ParameterError, match="tol"):
        flatten(CURVES["parabola"], tol)


def test_tol_below_resolution():
    with pytest.raises(ParameterError, match="tol must exceed the floating-point resolution"):
        flatten(CURVES["parabola"], 1e-17)


def test_not_a_curve():
    with pytest.raises(ParameterError, match="curve must be a casteljau Curve"):
        flatten(np.zeros((3, 2)), 0.1)


def test_benchmark_quick_run(capsys: pytest.CaptureFixture[str]) -> None:
    """benchmarks/flatten.py --quick runs and prints its table (it must not rot)."""
    import importlib.util
    from pathlib import Path

    script = Path(__file__).resolve().parent.parent / "benchmarks" / "flatten.py"
    spec = importlib.util.spec_from_file_location("benchmark_flatten", script)
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    spec.loader.exec_module(module)
    assert module.main(["--quick", "--synthetic"]) == 0
    out = capsys.readouterr().out
    assert "12 synthetic piecewise Bezier paths" in out
    rows = [line.split() for line in out.splitlines() if line.strip().startswith("1e-0")]
    assert [r[0] for r in rows] == ["1e-03", "1e-06"]
    counts = [int(r[1].replace(",", "")) for r in rows]
    assert counts[1] > 10 * counts[0] > 0  # a thousand times finer: about 30x the vertices


# ---------------------------------------------------------------------- many curves at once
def _same_polyline(got: Polyline, want: Polyline) -> bool:
    return (
        np.array_equal(got.points, want.points)
        and np.array_equal(got.parameters, want.parameters)
        and got.closed == want.closed
    )


@pytest.mark.parametrize("relative", [1e-2, 1e-5, 1e-9])
def test_flatten_curves_is_flatten_of_each_curve(relative):
    """Every segment is flattened on its own, so the batch gives exactly the polylines of
    one call per curve: every kind of curve of the suite, mixed degrees, dimensions and
    rational ones, some of them twice."""
    curves = list(CURVES.values())
    curves = curves + curves[::3]
    tol = relative * max(_size(c) for c in curves)
    lines = flatten_curves(curves, tol)
    assert len(lines) == len(curves)
    for curve, line in zip(curves, lines, strict=True):
        assert _same_polyline(line, flatten(curve, tol))


def test_flatten_curves_of_the_shared_svg_paths():
    """All paths of the shared SVG files (where ../shared is present) at 1e-6 of the
    largest: the batch against one call per path."""
    from pathlib import Path

    from casteljau.errors import SVGPathError
    from casteljau.io.svg import read_svg

    folder = Path(__file__).resolve().parents[2] / "shared" / "data" / "svg"
    if not folder.is_dir():
        pytest.skip("../shared/data/svg is absent")
    curves = []
    for path in sorted(folder.rglob("*.svg")):
        try:
            curves.extend(read_svg(path))
        except SVGPathError:
            continue
    assert len(curves) > 300
    tol = 1e-6 * max(_size(c) for c in curves)
    for curve, line in zip(curves, flatten_curves(curves, tol), strict=True):
        assert _same_polyline(line, flatten(curve, tol))


def test_flatten_curves_validation():
    curve = CURVES["parabola"]
    assert flatten_curves([], 0.1) == []
    with pytest.raises(ParameterError, match=r"curves\[1\] must be a casteljau Curve"):
        flatten_curves([curve, np.zeros((3, 2))], 0.1)
    with pytest.raises(ParameterError, match="curves must be a sequence"):
        flatten_curves(curve, 0.1)
    with pytest.raises(ParameterError, match="tol must be positive"):
        flatten_curves([curve], 0.0)
    huge = BezierCurve([[0.0, 0.0], [1e12, 1e12], [2e12, 0.0]])
    with pytest.raises(ParameterError, match=r"resolution of the coordinates of curves\[1\]"):
        flatten_curves([curve, huge], 1e-6)


def test_segment_cumsum_restarts_and_is_position_independent():
    import importlib

    # the module (the package's name "flatten" is the function)
    impl = importlib.import_module("casteljau.tessellate.flatten")
    rng = np.random.default_rng(3)
    counts = np.array([1, 2, 3, 7, 8, 9, 4095, 4096, 4097, 10000, 1, 5])
    values = rng.random(counts.sum())
    first = np.zeros(values.size, dtype=bool)
    starts = np.concatenate(([0], np.cumsum(counts)[:-1]))
    first[starts] = True
    got = impl._segment_cumsum(values, first)
    for s, c in zip(starts, counts, strict=True):
        # the bits of a cumsum of the segment alone
        assert np.array_equal(got[s : s + c], np.cumsum(values[s : s + c]))
