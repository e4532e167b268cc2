"""BSplineCurve and NURBSCurve: evaluation, calculus, knot operations, closed curves, errors.

Oracles: scipy.interpolate.BSpline (values, derivatives, extrapolation and periodic
extrapolation of non-rational curves; homogeneous coordinates then division for NURBS);
mpmath (high-precision numerical derivatives of the exact rational function, for the
rational derivatives of The NURBS Book A4.2); closed forms (a rational quadratic quarter
circle, the unit circle's C . C' = 0, end derivatives of clamped curves); finite differences;
hypothesis properties (convex hull, endpoint interpolation, affine and projective
invariance, the knot operations leave the curve unchanged, remove_knot undoes insert_knot).
"""

from __future__ import annotations

import mpmath
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st
from scipy.interpolate import BSpline
from scipy.spatial import ConvexHull

from casteljau import BezierCurve, BSplineCurve, NURBSCurve, circle, from_dict, knots
from casteljau.errors import (
    ControlPointsError,
    DegreeError,
    DomainError,
    KnotVectorError,
    ParameterError,
    WeightsError,
)

EPS = np.finfo(np.float64).eps
GRID = 64
SETTINGS = settings(max_examples=50, deadline=None)


# ---------------------------------------------------------------------- data
def make_knots(rng: np.random.Generator, p: int, count: int, clamped: bool) -> np.ndarray:
    """Knots on the 1/64 grid, interior multiplicities 1..p, domain [0, 1]."""
    vals = np.sort(rng.choice(np.arange(1, GRID), size=count, replace=False))
    interior = np.repeat(vals, rng.integers(1, p + 1, size=count)) / GRID
    if clamped:
        left, right = np.zeros(p + 1), np.ones(p + 1)
    else:
        left = np.concatenate((np.sort(rng.integers(-GRID, 1, size=p)) / GRID, [0.0]))
        right = np.concatenate(([1.0], np.sort(rng.integers(GRID, 2 * GRID + 1, size=p)) / GRID))
    return np.concatenate((left, interior, right))


def make_curve(
    seed: int,
    p: int | None = None,
    clamped: bool | None = None,
    rational: bool = False,
    dim: int = 2,
    max_mult: int | None = None,
):
    rng = np.random.default_rng(seed)
    p = int(rng.integers(1, 6)) if p is None else p
    clamped = bool(rng.integers(0, 2)) if clamped is None else clamped
    U = make_knots(rng, p, int(rng.integers(0, 6)), clamped)
    if max_mult is not None:  # cap interior multiplicities
        vals, counts = np.unique(U[p + 1 : -p - 1], return_counts=True)
        U = np.concatenate((U[: p + 1], np.repeat(vals, np.minimum(counts, max_mult)), U[-p - 1 :]))
    n = U.size - p - 1
    P = rng.uniform(-10, 10, (n, dim))
    if rational:
        return NURBSCurve(P, U, p, rng.uniform(0.25, 4.0, n))
    return BSplineCurve(P, U, p)


@st.composite
def curves(draw, rational: bool | None = None, clamped: bool | None = None, max_degree=5):
    seed = draw(st.integers(0, 2**32 - 1))
    p = draw(st.integers(1, max_degree))
    is_rational = draw(st.booleans()) if rational is None else rational
    return make_curve(seed, p, clamped, is_rational)


def scipy_at(U, C, p: int, t: np.ndarray, nu: int = 0, extrapolate=True) -> np.ndarray:
    """scipy's values; at the right end of the domain through the reflected spline when the
    end knot is repeated in an unclamped vector (scipy then picks the empty last interval
    and returns 0). The test knots are dyadic, so the reflection is exact."""
    n = len(C)
    lo, hi = U[p], U[n]
    out = np.array(BSpline(U, C, p, extrapolate=extrapolate)(t, nu=nu))
    at_end = t == hi
    if np.any(at_end) and U[n - 1] == U[n]:
        mirror = BSpline(lo + hi - U[::-1], C[::-1], p)(np.array([lo]), nu=nu)[0]
        out[at_end] = (-1) ** nu * mirror
    return out


def oracle(curve: BSplineCurve, t: np.ndarray, nu: int = 0, extrapolate=True) -> np.ndarray:
    """scipy's values of a non-rational curve."""
    return scipy_at(curve.knots, curve.control_points, curve.degree, t, nu, extrapolate)


def rational_oracle(curve: BSplineCurve, t: np.ndarray) -> np.ndarray:
    """A NURBS point through scipy on homogeneous coordinates, then the division."""
    H = scipy_at(curve.knots, curve.homogeneous_control_points, curve.degree, t)
    return H[..., :-1] / H[..., -1:]


def points_of(curve: BSplineCurve, t: np.ndarray) -> np.ndarray:
    return rational_oracle(curve, t) if curve.is_rational else oracle(curve, t)


def dense(curve: BSplineCurve, per_span: int = 30) -> np.ndarray:
    lo, hi = curve.domain
    U = curve.knots
    inner = U[(U >= lo) & (U <= hi)]
    n = len(curve.control_points)
    return np.unique(np.r_[np.linspace(lo, hi, per_span * (n - curve.degree) + 1), inner])


def scale_of(curve: BSplineCurve) -> float:
    return float(np.abs(curve.control_points).max())


def assert_same_curve(a: BSplineCurve, b: BSplineCurve, ulps: float = 64) -> None:
    """Both curves agree on a's domain to within `ulps` of the data's scale (oracle: scipy)."""
    t = dense(a)
    err = np.abs(points_of(a, t) - points_of(b, t)).max()
    assert err <= ulps * EPS * scale_of(a), err


# ---------------------------------------------------------------------- evaluation
@pytest.mark.parametrize("p", [1, 2, 3, 4, 5])
@pytest.mark.parametrize("seed", range(6))
def test_evaluate_values_and_derivatives_match_scipy(p: int, seed: int) -> None:
    curve = make_curve(1000 * p + seed, p, dim=3)
    rng = np.random.default_rng(seed)
    t = np.r_[rng.uniform(0, 1, 200), dense(curve, 3)]
    scale = scale_of(curve)
    for nu in range(p + 2):
        got = curve.evaluate(t, nu)
        ref = oracle(curve, t, nu)
        # the natural scale of the nu-th derivative: |P| p!/(p-nu)! / h_min^nu, h >= 1/64
        factor = float(np.prod([(p - j) * GRID for j in range(nu)])) if nu <= p else 0.0
        assert np.abs(got - ref).max() <= 64 * EPS * scale * max(factor, 1.0), nu
        if nu > p:
            assert np.all(got == 0)
    stacked = curve.derivatives(t, p)
    assert stacked.shape == (p + 1, t.size, 3)
    for nu in range(p + 1):
        np.testing.assert_array_equal(stacked[nu], curve.evaluate(t, nu))


def test_output_shapes() -> None:
    curve = make_curve(3, 3, dim=3)
    assert curve(0.5).shape == (3,)
    assert curve(np.zeros((2, 5))).shape == (2, 5, 3)
    assert curve.evaluate([[0.1, 0.2]], nu=2).shape == (1, 2, 3)
    assert curve.derivatives(np.zeros(4), 2).shape == (3, 4, 3)


def test_outside_the_domain_raises_unless_extrapolating() -> None:
    curve = make_curve(5, 3, clamped=False)
    lo, hi = curve.domain
    for bad in (lo - 1e-9, hi + 0.5, -3.0):
        with pytest.raises(DomainError) as info:
            curve.evaluate([0.5, bad])
        message = str(info.value)
        assert "t must lie in the domain" in message and "extrapolate=True" in message
        assert isinstance(info.value, ValueError)
    # the end points themselves are in the domain
    curve.evaluate([lo, hi])
    # extrapolate=True extends the end pieces: scipy's extrapolate=True
    t = np.linspace(lo - 0.7, hi + 0.7, 301)
    for nu in range(3):
        got = curve.evaluate(t, nu, extrapolate=True)
        ref = BSpline(curve.knots, curve.control_points, 3, extrapolate=True)(t, nu=nu)
        np.testing.assert_allclose(got, ref, rtol=1e-12, atol=1e-9 * scale_of(curve))


def test_periodic_curve_matches_scipy_periodic() -> None:
    rng = np.random.default_rng(7)
    for p in (1, 2, 3, 4):
        pts = rng.uniform(-1, 1, (6, 2))
        loop = BSplineCurve.periodic_curve(pts, p, domain=(0.5, 2.5))
        assert loop.periodic and loop.is_closed
        assert loop.domain == (0.5, 2.5)
        assert len(loop.control_points) == 6 + p
        np.testing.assert_array_equal(loop.control_points[6:], pts[:p])
        np.testing.assert_array_equal(loop.knots, knots.periodic(6, p, domain=(0.5, 2.5)))
        t = np.linspace(-5, 9, 1401)
        ref = BSpline(loop.knots, loop.control_points, p, extrapolate="periodic")
        for nu in range(p):
            np.testing.assert_allclose(loop.evaluate(t, nu), ref(t, nu=nu), rtol=0,
                                       atol=1e-12 * 3.0**nu)
        # C^(p-1) at the seam
        for nu in range(p):
            np.testing.assert_allclose(loop.evaluate(0.5, nu), loop.evaluate(2.5, nu),
                                       rtol=0, atol=1e-12 * 3.0**nu)


def test_periodic_curve_rational_and_errors() -> None:
    pts = [[1.0, 0.0], [0.0, 1.0], [-1.0, 0.0], [0.0, -1.0]]
    loop = NURBSCurve.periodic_curve(pts, 2, weights=[1, 2, 1, 2])
    assert isinstance(loop, NURBSCurve) and loop.periodic
    np.testing.assert_array_equal(loop.weights, [1, 2, 1, 2, 1, 2])
    np.testing.assert_allclose(loop(0.0), loop(1.0), rtol=0, atol=1e-15)
    with pytest.raises(ControlPointsError, match="control_points needs at least 2 points"):
        BSplineCurve.periodic_curve([[0.0, 0.0]], 2)
    with pytest.raises(WeightsError, match=r"weights must have shape \(4,\)"):
        BSplineCurve.periodic_curve(pts, 2, weights=[1, 1])
    with pytest.raises(DegreeError, match="degree"):
        BSplineCurve.periodic_curve(pts, 0)
    with pytest.raises(ParameterError, match="domain"):
        BSplineCurve.periodic_curve(pts, 2, domain=(1, 0))


def test_is_closed() -> None:
    P = [[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 0.0]]
    assert BSplineCurve(P, knots.clamped(4, 2), 2).is_closed
    assert not BSplineCurve(P[:3], knots.clamped(3, 2), 2).is_closed
    assert circle([0.0, 0.0], 2.0).is_closed


# ---------------------------------------------------------------------- properties
@SETTINGS
@given(curves(clamped=True))
def test_endpoint_interpolation_of_clamped_curves(curve) -> None:
    lo, hi = curve.domain
    P = curve.control_points
    ends = curve([lo, hi])
    if curve.is_rational:  # (w P) / w: within an ulp or two
        np.testing.assert_allclose(ends, P[[0, -1]], rtol=0, atol=2 * EPS * scale_of(curve))
    else:  # the Bezier end points are copied exactly
        np.testing.assert_array_equal(ends[0], P[0])
        np.testing.assert_allclose(ends[1], P[-1], rtol=0, atol=2 * EPS * scale_of(curve))
    if not curve.is_rational:
        # end tangents: p / (u_{p+1} - u_1) (P_1 - P_0), and the mirror at the right end
        U, p, n = curve.knots, curve.degree, len(P)
        d0 = p / (U[p + 1] - U[1]) * (P[1] - P[0])
        d1 = p / (U[n + p - 1] - U[n - 1]) * (P[-1] - P[-2])
        got = curve.evaluate([lo, hi], nu=1)
        tol = 64 * EPS * scale_of(curve) * p * GRID
        np.testing.assert_allclose(got, [d0, d1], rtol=0, atol=tol)


@SETTINGS
@given(curves(), st.lists(st.floats(0, 1), min_size=1, max_size=40))
def test_convex_hull(curve, ts) -> None:
    # every point is a convex combination of the control points (positive weights)
    pts = curve(np.array(ts))
    try:
        hull = ConvexHull(curve.control_points)
    except Exception:  # degenerate (collinear) control polygon: nothing to check
        return
    inside = pts @ hull.equations[:, :-1].T + hull.equations[:, -1]
    assert np.all(inside <= 64 * EPS * scale_of(curve))


@SETTINGS
@given(curves(), st.integers(0, 2**31))
def test_affine_invariance(curve, seed) -> None:
    rng = np.random.default_rng(seed)
    M = np.eye(3)
    M[:2, :2] = rng.normal(size=(2, 2))
    M[:2, 2] = rng.normal(size=2) * 5
    image = curve.transform(M)
    assert type(image) is type(curve) and image.periodic == curve.periodic
    np.testing.assert_array_equal(image.knots, curve.knots)
    t = dense(curve, 5)
    want = curve(t) @ M[:2, :2].T + M[:2, 2]
    scale = np.abs(want).max() + 1
    tol = 256 * EPS * scale * (1 + np.abs(M).max())
    np.testing.assert_allclose(image(t), want, rtol=0, atol=tol)


@SETTINGS
@given(curves(), st.integers(0, 2**31))
def test_projective_invariance(curve, seed) -> None:
    rng = np.random.default_rng(seed)
    M = np.eye(3) + 0.3 * rng.normal(size=(3, 3))
    M[2] = [0.01 * rng.normal(), 0.01 * rng.normal(), 1.0]  # keeps the weights positive
    image = curve.transform(M)
    assert image.is_rational
    t = dense(curve, 5)
    h = np.c_[curve(t), np.ones(t.size)] @ M.T
    want = h[:, :2] / h[:, 2:]
    np.testing.assert_allclose(image(t), want, rtol=0, atol=1e-12 * (np.abs(want).max() + 1))


@SETTINGS
@given(curves(max_degree=4), st.integers(0, 2**31))
def test_derivatives_against_finite_differences(curve, seed) -> None:
    # fourth-order central differences at parameters at least 4h from any knot
    rng = np.random.default_rng(seed)
    h = 1e-4
    U = curve.knots
    t = rng.uniform(0.01, 0.99, 30)
    t = t[np.min(np.abs(t[:, None] - U[None, :]), axis=1) > 4 * h]
    if t.size == 0:
        return
    f = curve.evaluate

    def five_point(nu: int, step: float) -> np.ndarray:
        return (-f(t + 2 * step, nu - 1) + 8 * f(t + step, nu - 1) - 8 * f(t - step, nu - 1)
                + f(t - 2 * step, nu - 1)) / (12 * step)

    for nu in range(1, min(curve.degree, 3) + 1):
        fd = five_point(nu, h)
        got = curve.evaluate(t, nu)
        # the 5-point formula is exact for polynomials of degree <= 4, so for a polynomial
        # curve only rounding remains: (18/12) / h times the rounding of C^(nu-1), a few ulp
        # of its Bezier coefficients; a rational curve adds the truncation
        # h^4/30 |C^(nu+4)|, of order (h * 64 p)^4 |C^(nu)| for moderate weights, and
        # estimated here from the same formula at h/2 (the error goes like h^4, so that of
        # the h formula is 16/15 of the difference): hypothesis found weights for which
        # C^(nu+4) is large enough to exceed the a-priori order. The exact values of
        # rational derivatives are checked against mpmath in
        # test_rational_derivatives_a4_2_against_mpmath.
        if curve.is_rational:
            truncation = 16.0 / 15.0 * np.abs(fd - five_point(nu, h / 2))
            tol = 1e-6 * (np.abs(got).max() + scale_of(curve)) * GRID + 2.0 * truncation
            assert np.all(np.abs(got - fd) <= tol), (nu, np.max(np.abs(got - fd) - tol))
            continue
        breaks = np.unique(U[(U >= 0) & (U <= 1)])
        coeff = max(
            np.abs(seg.derivative(nu - 1).control_points).max() / width ** (nu - 1)
            for seg, width in zip(curve.to_bezier_segments(), np.diff(breaks), strict=True)
        )
        tol = 16 * (curve.degree + 1) * EPS * coeff / h
        np.testing.assert_allclose(got, fd, rtol=0, atol=tol)


# ---------------------------------------------------------------------- rational derivatives
def mp_nurbs(curve: BSplineCurve, span: int):
    """The exact rational piece on `span` as an mpmath function (Cox-de Boor, A2.2)."""
    U = [mpmath.mpf(float(u)) for u in curve.knots]
    P = curve.control_points
    w = curve.weights if curve.weights is not None else np.ones(len(P))
    p = curve.degree

    def value(x, coordinate):
        N = [mpmath.mpf(1)] + [mpmath.mpf(0)] * p
        left = [0] + [x - U[span + 1 - j] for j in range(1, p + 1)]
        right = [0] + [U[span + j] - x for j in range(1, p + 1)]
        for j in range(1, p + 1):
            saved = mpmath.mpf(0)
            for r in range(j):
                temp = N[r] / (right[r + 1] + left[j - r])
                N[r] = saved + right[r + 1] * temp
                saved = left[j - r] * temp
            N[j] = saved
        idx = range(span - p, span + 1)
        num = sum(N[j] * float(w[i]) * float(P[i, coordinate]) for j, i in enumerate(idx))
        den = sum(N[j] * float(w[i]) for j, i in enumerate(idx))
        return num / den

    return value


@pytest.mark.parametrize("seed", range(6))
def test_rational_derivatives_a4_2_against_mpmath(seed: int) -> None:
    curve = make_curve(seed + 300, p=int(2 + seed % 3), clamped=True, rational=True, max_mult=1)
    rng = np.random.default_rng(seed)
    U = curve.knots
    t = rng.uniform(0.02, 0.98, 8)
    t = t[np.min(np.abs(t[:, None] - U[None, :]), axis=1) > 1e-3]
    spans = np.searchsorted(U, t, side="right") - 1
    with mpmath.workdps(40):
        for nu in range(0, 4):
            got = curve.evaluate(t, nu)
            want = np.array([
                [float(mpmath.diff(lambda x, c=c, k=k: mp_nurbs(curve, k)(x, c), mpmath.mpf(s), nu))
                 for c in range(2)]
                for s, k in zip(t, spans, strict=True)
            ])
            scale = np.abs(want).max() + scale_of(curve)
            np.testing.assert_allclose(got, want, rtol=0, atol=1e-11 * scale, err_msg=str(nu))
            if 1 <= nu < curve.degree:
                # the exact derivative curve (degree (nu + 1) p) gives the same values
                d = curve.derivative(nu)
                assert isinstance(d, NURBSCurve) and d.degree == (nu + 1) * curve.degree
                assert np.all(d.weights > 0)
                np.testing.assert_allclose(d(t), want, rtol=0, atol=1e-11 * scale)


def test_quarter_circle_closed_form_derivatives() -> None:
    # (1 - t^2, 2t) / (1 + t^2): P = (1, 0), (1, 1), (0, 1), w = (1, 1, 2)
    arc = NURBSCurve([[1.0, 0.0], [1.0, 1.0], [0.0, 1.0]], [0, 0, 0, 1, 1, 1], 2, [1, 1, 2])
    t = np.linspace(0, 1, 101)
    s = 1 + t**2
    want = [
        np.c_[(1 - t**2) / s, 2 * t / s],
        np.c_[-4 * t / s**2, 2 * (1 - t**2) / s**2],
        np.c_[(12 * t**2 - 4) / s**3, (4 * t**3 - 12 * t) / s**3],
    ]
    for nu in range(3):
        np.testing.assert_allclose(arc.evaluate(t, nu), want[nu], rtol=0, atol=32 * EPS * 4)
        if nu:
            np.testing.assert_allclose(arc.derivative(nu)(t), want[nu], rtol=0, atol=64 * EPS * 8)


def test_circle_derivative_is_exact_and_tangent() -> None:
    # the exact circle's double knots keep it C1: derivative() exists and C . C' = 0
    c = circle([0.0, 0.0], 1.0)
    d = c.derivative()
    assert isinstance(d, NURBSCurve) and d.degree == 4
    t = np.linspace(0, 1, 10001)
    C, D = c(t), d(t)
    np.testing.assert_allclose(D, c.evaluate(t, 1), rtol=0, atol=1e-13)
    speed = np.linalg.norm(D, axis=1)
    assert np.abs(np.sum(C * D, axis=1)).max() <= 64 * EPS * speed.max()
    # second derivative: the double knots break C2, so it must be refused
    with pytest.raises(ParameterError, match="nu = 2: the derivative jumps"):
        c.derivative(2)


# ---------------------------------------------------------------------- derivative()
@pytest.mark.parametrize("seed", range(10))
def test_polynomial_derivative_curve(seed: int) -> None:
    p = int(2 + seed % 4)
    curve = make_curve(seed + 500, p, dim=3, max_mult=1)
    t = dense(curve, 7)
    for nu in range(1, p):
        d = curve.derivative(nu)
        assert type(d) is BSplineCurve and d.degree == p - nu
        np.testing.assert_array_equal(d.knots, curve.knots[nu:-nu])
        assert d.domain == curve.domain
        factor = float(np.prod([(p - j) * GRID for j in range(nu)]))
        assert np.abs(d(t) - oracle(curve, t, nu)).max() <= 64 * EPS * scale_of(curve) * factor
    assert curve.derivative(0) is curve
    with pytest.raises(ParameterError, match=f"nu = {p} is too high"):
        curve.derivative(p)


def test_derivative_across_a_removable_high_multiplicity_knot() -> None:
    # inserting a knot p times keeps the curve C^(p-1) there: the derivative exists although
    # the knot's multiplicity exceeds degree - nu
    curve = make_curve(11, 3, clamped=True, max_mult=1).insert_knot(0.5 + 1 / 256, 3)
    d = curve.derivative()
    assert d.degree == 2
    t = dense(curve, 11)
    np.testing.assert_allclose(d(t), oracle(curve, t, 1), rtol=0, atol=1e-11 * scale_of(curve))
    # a real kink (double knot of a quadratic with a corner) is refused, naming nu
    kinked = BSplineCurve([[0, 0], [1, 0], [2, 0], [2, 1], [2, 2.0]], [0, 0, 0, .5, .5, 1, 1, 1], 2)
    with pytest.raises(ParameterError, match="nu = 1: the derivative jumps at the knot 0.5"):
        kinked.derivative()


def test_nurbs_with_equal_weights_differentiates_as_polynomial() -> None:
    P = [[0.0, 0.0], [1.0, 2.0], [3.0, 2.0], [4.0, 0.0]]
    c = NURBSCurve(P, knots.clamped(4, 2), 2, weights=[2.0, 2.0, 2.0, 2.0])
    d = c.derivative()
    assert isinstance(d, NURBSCurve) and d.degree == 1
    ref = BSplineCurve(P, knots.clamped(4, 2), 2).derivative()
    np.testing.assert_allclose(d.control_points, ref.control_points, rtol=0, atol=1e-15)


# ---------------------------------------------------------------------- knot operations
@SETTINGS
@given(curves(), st.integers(0, 2**31))
def test_insert_refine_elevate_split_leave_the_curve_unchanged(curve, seed) -> None:
    rng = np.random.default_rng(seed)
    p = curve.degree
    u = float(rng.integers(1, GRID)) / GRID + 1 / 512
    times = int(rng.integers(1, p + 1))
    inserted = curve.insert_knot(u, times)
    assert type(inserted) is type(curve)
    assert knots.multiplicity(inserted.knots, u) == times
    assert_same_curve(curve, inserted, 16)
    refined = curve.refine_knots(rng.uniform(0, 1, 5))
    assert len(refined.control_points) == len(curve.control_points) + 5
    assert_same_curve(curve, refined, 16)
    elevated = curve.elevate_degree(int(rng.integers(1, 3)))
    assert elevated.degree > p and type(elevated) is type(curve)
    assert_same_curve(curve, elevated, 64)
    left, right = curve.split(u)
    assert left.domain == (0.0, u) and right.domain == (u, 1.0)
    assert not left.periodic and not right.periodic
    t = dense(curve)
    tl, tr = t[t <= u], t[t >= u]
    s = scale_of(curve)
    assert np.abs(left(tl) - points_of(curve, tl)).max() <= 64 * EPS * s
    assert np.abs(right(tr) - points_of(curve, tr)).max() <= 64 * EPS * s
    if curve.is_rational:
        for piece in (inserted, refined, elevated, left, right):
            assert np.all(piece.weights > 0)


@SETTINGS
@given(curves(), st.integers(0, 2**31))
def test_remove_knot_undoes_insert_knot(curve, seed) -> None:
    rng = np.random.default_rng(seed)
    p = curve.degree
    lo, hi = curve.domain
    interior = np.unique(curve.knots[(curve.knots > lo) & (curve.knots < hi)])
    choices = [float(x) for x in interior] + [float(rng.integers(1, GRID)) / GRID + 1 / 512]
    u = choices[int(rng.integers(0, len(choices)))]
    s = knots.multiplicity(curve.knots, u)
    if s == p:
        return
    times = int(rng.integers(1, p - s + 1))
    back, removed = curve.insert_knot(u, times).remove_knot(u, times)
    assert removed == times and type(back) is type(curve)
    np.testing.assert_array_equal(back.knots, curve.knots)
    np.testing.assert_allclose(back.control_points, curve.control_points, rtol=0,
                               atol=64 * EPS * scale_of(curve))
    if curve.is_rational:
        np.testing.assert_allclose(back.weights, curve.weights, rtol=64 * EPS)


def test_remove_knot_reports_refusal_and_keeps_the_curve() -> None:
    corner = BSplineCurve([[0, 0], [1, 0], [2, 0], [2, 1], [2, 2.0]], [0, 0, 0, .5, .5, 1, 1, 1], 2)
    same, removed = corner.remove_knot(0.5, 2, tol=1e-6)
    assert removed == 0 and same is corner
    # with a tolerance the size of the corner it goes, and the curve stays within it
    moved, removed = corner.remove_knot(0.5, 1, tol=1.0)
    assert removed == 1
    t = np.linspace(0, 1, 2001)
    assert np.abs(moved(t) - corner(t)).max() <= 1.0


def test_to_bezier_segments() -> None:
    for seed in range(8):
        curve = make_curve(seed + 700, rational=bool(seed % 2))
        segments = curve.to_bezier_segments()
        breaks = np.unique(curve.knots[(curve.knots >= 0) & (curve.knots <= 1)])
        assert len(segments) == breaks.size - 1
        x = np.linspace(0, 1, 21)
        for k, seg in enumerate(segments):
            assert isinstance(seg, BezierCurve) and seg.degree == curve.degree
            assert seg.is_rational == curve.is_rational
            tt = breaks[k] + x * (breaks[k + 1] - breaks[k])
            np.testing.assert_allclose(seg(x), points_of(curve, tt), rtol=0,
                                       atol=64 * EPS * scale_of(curve))


def test_reversed() -> None:
    for seed in range(8):
        curve = make_curve(seed + 800, rational=bool(seed % 2))
        r = curve.reversed()
        assert r.domain == curve.domain and type(r) is type(curve)
        t = dense(curve, 7)
        np.testing.assert_allclose(r(t), curve(1.0 - t), rtol=0, atol=64 * EPS * scale_of(curve))
        np.testing.assert_allclose(r.reversed().knots, curve.knots, rtol=0, atol=2 * EPS)


def test_clamp_method() -> None:
    curve = make_curve(9, 3, clamped=False, rational=True)
    c = curve.clamp()
    assert np.all(c.knots[:4] == 0) and np.all(c.knots[-4:] == 1)
    assert_same_curve(curve, c, 32)


def test_knot_operations_keep_documents_valid() -> None:
    # every result is a valid, constructible curve: the document round trip re-validates
    curve = make_curve(21, 3, rational=True, max_mult=1)
    results = [
        curve.insert_knot(0.3, 2), curve.refine_knots([0.1, 0.2]), curve.elevate_degree(),
        *curve.split(0.4), curve.reversed(), curve.clamp(), curve.derivative(),
        curve.insert_knot(0.3, 2).remove_knot(0.3, 2)[0],
    ]
    for r in results:
        again = from_dict(r.to_dict())
        assert again == r


# ---------------------------------------------------------------------- periodic rule
def test_periodic_knot_operations_keep_the_closed_curve() -> None:
    rng = np.random.default_rng(4)
    loop = NURBSCurve.periodic_curve(rng.uniform(-1, 1, (7, 2)), 3, rng.uniform(0.5, 2, 7))
    t = np.linspace(-2.3, 3.7, 601)  # several periods: the wrap is part of the curve
    ref = loop(t)
    scale = 64 * EPS * scale_of(loop)
    for op in (
        lambda c: c.insert_knot(0.3, 2),
        lambda c: c.insert_knot(-0.75, 1),  # reduced modulo the period: 0.25
        lambda c: c.refine_knots([0.1, 1.25, -0.5]),  # 1.25 -> 0.25, -0.5 -> 0.5
        lambda c: c.elevate_degree(),
        lambda c: c.insert_knot(0.3, 2).remove_knot(1.3, 2)[0],  # 1.3 mod 1 snaps to 0.3
        lambda c: c.clamp(),
    ):
        out = op(loop)
        assert out.periodic and out.is_closed and out.domain == loop.domain
        np.testing.assert_allclose(out(t), ref, rtol=0, atol=scale)
    assert knots.multiplicity(loop.insert_knot(-0.75).knots, 0.25) == 1
    assert loop.insert_knot(0.3, 2).remove_knot(1.3, 2)[1] == 2
    back, removed = loop.insert_knot(0.3, 2).remove_knot(0.3, 2)
    assert removed == 2
    np.testing.assert_allclose(back.control_points, loop.control_points, rtol=0, atol=scale)
    np.testing.assert_array_equal(back.knots, loop.knots)
    # derivative and reversal stay periodic; split opens the loop
    d = BSplineCurve.periodic_curve(rng.uniform(-1, 1, (5, 2)), 3)
    dd = d.derivative()
    assert dd.periodic
    np.testing.assert_allclose(dd(t), d.evaluate(t, 1), rtol=0, atol=1e-12)
    r = loop.reversed()
    assert r.periodic
    np.testing.assert_allclose(r(t), loop(1.0 - t), rtol=0, atol=scale)
    left, right = loop.split(1.25)
    assert not left.periodic and not right.periodic
    assert left.domain == (0.0, 0.25) and right.domain == (0.25, 1.0)
    np.testing.assert_allclose(left(0.1), loop(0.1), rtol=0, atol=scale)


# ---------------------------------------------------------------------- errors
GOOD_P = [[0.0, 0.0], [1.0, 1.0], [2.0, 0.0], [3.0, 1.0]]
GOOD_U = [0, 0, 0, 0.5, 1, 1, 1]


@pytest.mark.parametrize(
    "args, kwargs, error, fragments",
    [
        (([0.0, 1.0, 2.0, 3.0], GOOD_U, 2), {}, ControlPointsError, ["control_points", "(n, dim)"]),
        (([[0, 0], [1, np.nan], [2, 0], [3, 1]], GOOD_U, 2), {}, ControlPointsError,
         ["control_points", "finite"]),
        ((GOOD_P[:2], [0, 0, 0, 1, 1], 2), {}, ControlPointsError,
         ["control_points", "at least 3 points"]),
        ((GOOD_P, [0, 0, 0, 0.6, 0.5, 1, 1], 2), {}, KnotVectorError,
         ["knots", "non-decreasing", "knots[3] = 0.6 > knots[4] = 0.5"]),
        ((GOOD_P, [0, 0, 0, 1, 1, 1], 2), {}, KnotVectorError,
         ["knots", "n + degree + 1 = 4 + 2 + 1 = 7 values", "got 6"]),
        ((GOOD_P, [0, 0, 0, 0.5, 0.5, 0.5, 1, 1], 2), {}, KnotVectorError,
         ["knots", "= 7 values", "got 8"]),
        ((GOOD_P, [0, 0, 0, np.inf, 1, 1, 1], 2), {}, KnotVectorError, ["knots", "finite"]),
        ((GOOD_P, [0, 0, 0, np.nan, 1, 1, 1], 2), {}, KnotVectorError, ["knots", "finite"]),
        (([[0, 0]] * 6, [0, 0, 0, 0.5, 0.5, 0.5, 1, 1, 1], 2), {}, KnotVectorError,
         ["knots", "interior knot 0.5 of multiplicity 3", "degree = 2"]),
        ((GOOD_P, GOOD_U, 0), {}, DegreeError, ["degree", ">= 1", "got 0"]),
        ((GOOD_P, GOOD_U, -2), {}, DegreeError, ["degree", "got -2"]),
        ((GOOD_P, GOOD_U, 2.5), {}, DegreeError, ["degree", "integer"]),
        ((GOOD_P, GOOD_U, 2, [1, 1, 0, 1]), {}, WeightsError, ["weights", "positive", "0.0"]),
        ((GOOD_P, GOOD_U, 2, [1, -1, 1, 1]), {}, WeightsError, ["weights", "positive"]),
        ((GOOD_P, GOOD_U, 2, [1, np.nan, 1, 1]), {}, WeightsError, ["weights", "finite"]),
        ((GOOD_P, GOOD_U, 2, [1, 1, 1]), {}, WeightsError, ["weights", "shape (4,)"]),
    ],
)
@pytest.mark.parametrize("cls", [BSplineCurve, NURBSCurve])
def test_constructor_errors_name_the_argument(cls, args, kwargs, error, fragments) -> None:
    with pytest.raises(error) as info:
        cls(*args, **kwargs)
    assert isinstance(info.value, ValueError)
    for fragment in fragments:
        assert fragment in str(info.value), (fragment, str(info.value))


@pytest.mark.parametrize(
    "call, error, fragments",
    [
        (lambda c: c.evaluate(0.5, nu=-1), ParameterError, ["nu", ">= 0", "got -1"]),
        (lambda c: c.evaluate(0.5, nu=1.5), ParameterError, ["nu", "integer"]),
        (lambda c: c.evaluate([0.5, np.nan]), ParameterError, ["t", "finite"]),
        (lambda c: c.derivatives(0.5, -2), ParameterError, ["nu", ">= 0"]),
        (lambda c: c.derivative(-1), ParameterError, ["nu", ">= 0"]),
        (lambda c: c.derivative(2), ParameterError, ["nu = 2 is too high", "degree = 2"]),
        (lambda c: c.insert_knot(0.25, 0), ParameterError, ["times", ">= 1"]),
        (lambda c: c.insert_knot(0.5, 2), ParameterError,
         ["times must be between 0 and degree - multiplicity = 2 - 1 = 1", "got 2"]),
        (lambda c: c.insert_knot(1.5), DomainError, ["t must lie in the domain", "1.5"]),
        (lambda c: c.insert_knot("x"), ParameterError, ["t", "real number"]),
        (lambda c: c.refine_knots([0.2, np.nan]), ParameterError, ["values", "finite"]),
        (lambda c: c.refine_knots([0.2, 2.0]), DomainError, ["values", "domain"]),
        (lambda c: c.refine_knots([0.5, 0.5]), ParameterError, ["values", "multiplicity"]),
        (lambda c: c.remove_knot(0.5, tol=-1e-3), ParameterError, ["tol", ">= 0"]),
        (lambda c: c.remove_knot(0.5, tol=np.nan), ParameterError, ["tol", "finite"]),
        (lambda c: c.remove_knot(0.25), ParameterError, ["t = 0.25 is not a knot"]),
        (lambda c: c.remove_knot(0.0), DomainError, ["t must be an interior knot"]),
        (lambda c: c.remove_knot(0.5, 2), ParameterError, ["times", "multiplicity 1"]),
        (lambda c: c.remove_knot(0.5, 0), ParameterError, ["times", ">= 1"]),
        (lambda c: c.elevate_degree(0), ParameterError, ["times", ">= 1"]),
        (lambda c: c.split(1.0), DomainError, ["t must lie strictly inside the domain"]),
        (lambda c: c.split(np.inf), ParameterError, ["t", "finite"]),
        (lambda c: c.transform(np.eye(2)), ParameterError, ["matrix", "(3, 3)"]),
    ],
)
def test_method_errors_name_the_argument(call, error, fragments) -> None:
    curve = BSplineCurve(GOOD_P, GOOD_U, 2)
    with pytest.raises(error) as info:
        call(curve)
    for fragment in fragments:
        assert fragment in str(info.value), (fragment, str(info.value))
