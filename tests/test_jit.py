"""The optional compiled kernels (numba) against the numpy reference and independent oracles.

Where numba is installed the suite runs with ``CASTELJAU_JIT=1`` (``conftest.py``): every call
takes the compiled kernels, so the rest of the suite (mpmath lengths, closed forms, scipy and
peers) already checks them. This file checks that the two paths agree on inputs chosen to
stress the decisions the planar arc-length rule takes (cusps, turn-backs, coincident points,
degree drops, sub-intervals and reversed ones, every tolerance regime), reruns the mpmath
tests of ``test_arclength`` with numpy only, checks the grid kernels against ``einsum`` and
scipy for every shape they accept, and checks when the kernels are loaded.
"""

from __future__ import annotations

import os
import subprocess
import sys

import numpy as np
import pytest

import test_arclength
from casteljau import BezierPatches, BezierSurface, _jit
from casteljau.algorithms import tensor
from casteljau.errors import ParameterError
from casteljau.geometry import bezier_lengths

#: the tests of the compiled kernels themselves: skipped where numba is not installed or the
#: run asked for numpy only (``CASTELJAU_JIT=0``)
needs_numba = pytest.mark.skipif(
    not _jit.enabled(), reason="numba is not installed, or CASTELJAU_JIT=0"
)


def both(fn, *args, **kwargs):
    """``fn(*args, **kwargs)`` with the compiled kernels, then with numpy only."""
    saved = _jit.MODE
    try:
        _jit.MODE = "on"
        compiled = fn(*args, **kwargs)
        _jit.MODE = "off"
        reference = fn(*args, **kwargs)
    finally:
        _jit.MODE = saved
    return compiled, reference


# ---------------------------------------------------------------------- switches
def _run(code: str, **env: str) -> str:
    environ = {k: v for k, v in os.environ.items() if k != "CASTELJAU_JIT"}
    environ.update(env)
    out = subprocess.run([sys.executable, "-c", code], env=environ, capture_output=True,
                         text=True, check=True)
    return out.stdout.strip()


def test_mode_from_environment() -> None:
    code = "from casteljau import _jit; print(_jit.MODE, _jit.enabled() == _jit.available())"
    # with MODE off, enabled() is False: equal to available() only where numba is absent
    assert _run(code, CASTELJAU_JIT="0") == f"off {not _jit.available()}"
    assert _run(code, CASTELJAU_JIT="off") == f"off {not _jit.available()}"
    assert _run(code, CASTELJAU_JIT="1") == "on True"
    assert _run(code) == "auto True"


@needs_numba
def test_auto_mode_loads_only_when_worth_it() -> None:
    # small calls stay on numpy and never import numba; a call over the threshold loads
    # the kernel; load_compiled_kernels() loads them all
    code = """
import sys
import numpy as np
import casteljau as cj
from casteljau.geometry import arclength
P = np.random.default_rng(0).random((50, 4, 2))
cj.geometry.bezier_lengths(P)
cj.BezierSurface(np.ones((4, 4, 3))).evaluate_grid(np.linspace(0, 1, 99), np.linspace(0, 1, 99))
print("numba" in sys.modules)
arclength._JIT_THRESHOLD = 50
cj.geometry.bezier_lengths(P)
print(sorted(cj._jit._LOADED))
print(cj.load_compiled_kernels(), sorted(cj._jit._LOADED) == sorted(cj._jit.MODULES))
"""
    lines = _run(code).splitlines()
    assert lines == ["False", "['casteljau.geometry._arclength_jit']", "True True"]


def test_without_numba(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(_jit, "_AVAILABLE", False)
    monkeypatch.setattr(_jit, "_LOADED", {})
    monkeypatch.setattr(_jit, "MODE", "on")
    assert not _jit.enabled()
    assert _jit.kernels("casteljau.geometry._arclength_jit", 1e9, 0) is None
    assert not _jit.load_compiled_kernels()

    def f(x: float) -> float:
        return x

    assert _jit.njit(f) is f and _jit.njit(cache=False)(f) is f
    # the library still works, on numpy: this cubic's speed is 3 (t^2 + (1 - t)^2), so
    # its length is exactly 2
    P = np.array([[[0.0, 0.0], [1.0, 0.0], [1.0, 1.0], [0.0, 1.0]]])
    assert abs(bezier_lengths(P)[0] - 2.0) <= 4 * np.finfo(float).eps


# ---------------------------------------------------------------------- arc length
def _stress_curves(rng: np.random.Generator, order: int, dim: int) -> np.ndarray:
    """Random segments plus the cases the rule decides on: cusps and near-cusps,
    collinear turn-backs, repeated and coincident control points, huge and tiny scales."""
    random = rng.normal(size=(300, order, dim))
    special = []
    if order == 4 and dim == 2:
        for eps in (0.0, 1e-12, 1e-9, 1e-6, 1e-3):
            special.append([[0.0, 0.0], [1.0, 1.0], [0.0, 1.0 - eps], [1.0, 0.0]])
        special.append([[0.0, 0.0], [2.0, 0.0], [-1.0, 0.0], [1.0, 0.0]])  # two turn-backs
        special.append([[0.0, 0.0], [0.0, 0.0], [1.0, 0.0], [1.0, 1.0]])  # zero-speed end
        special.append([[0.0, 0.0], [1.0, 0.0], [2.0, 0.0], [3.0, 0.0]])  # degree drop
    if dim == 2:
        special.append(np.zeros((order, 2)))  # a point
        special.append(np.tile([3.0, -1.0], (order, 1)) + 1e-300)
    special.append(rng.normal(size=(order, dim)) * 1e150)
    special.append(rng.normal(size=(order, dim)) * 1e-150)
    if not special:
        return random
    return np.concatenate([random, np.asarray(special, dtype=float).reshape(-1, order, dim)])


@needs_numba
@pytest.mark.parametrize("order", [2, 3, 4])
@pytest.mark.parametrize("dim", [1, 2])
def test_planar_lengths_match_numpy(order: int, dim: int) -> None:
    rng = np.random.default_rng(100 * order + dim)
    P = _stress_curves(rng, order, dim)
    n = len(P)
    a = rng.uniform(-1.0, 2.0, n)
    b = rng.uniform(-1.0, 2.0, n)
    b[:10] = a[:10]  # empty intervals
    for tol in (1e-12, 1e-10, 1e-6):
        compiled, reference = both(bezier_lengths, P, tol=tol)
        scale = np.abs(reference) + 1e-300
        assert np.all(np.abs(compiled - reference) <= 1e-13 * scale)
        compiled, reference = both(bezier_lengths, P, a, b, tol=tol)
        assert np.all(np.abs(compiled - reference) <= 1e-13 * (np.abs(reference) + 1e-300))
        assert np.all(np.sign(compiled) == np.sign(reference))
        assert np.all(compiled[:10] == 0.0)


@needs_numba
def test_planar_lengths_of_curves_match_numpy() -> None:
    # the curve classes go through the same rule (segment by segment, with the inverse)
    from casteljau import BSplineCurve
    from casteljau.geometry import length, parameter_at_length

    rng = np.random.default_rng(7)
    curve = BSplineCurve(rng.normal(size=(12, 2)), test_arclength.random_knots(rng, 12, 3), 3)
    t = np.sort(rng.random(40))
    compiled, reference = both(length, curve, 0.0, t)
    assert np.all(np.abs(compiled - reference) <= 1e-13 * reference[-1])
    s = np.linspace(0.0, reference[-1], 25)
    compiled, reference = both(parameter_at_length, curve, s)
    assert np.all(np.abs(compiled - reference) <= 1e-12)


@pytest.mark.parametrize(
    "test",
    [
        test_arclength.test_near_cusps_against_mpmath,
        test_arclength.test_sample_of_random_cubics_against_mpmath,
        test_arclength.test_exact_cusp,
        test_arclength.test_bezier_lengths_batch,
    ],
    ids=lambda f: f.__name__,
)
def test_numpy_path_against_mpmath(test, monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(_jit, "MODE", "off")
    test()


# ---------------------------------------------------------------------- the grid
def _einsum_grid(net: np.ndarray, Bu: np.ndarray, Bv: np.ndarray) -> np.ndarray:
    return np.einsum("ai,bj,...ijd->...abd", Bu, Bv, net)


@needs_numba
@pytest.mark.parametrize("n_u", [1, 2, 3, 4])
@pytest.mark.parametrize("batch", [(), (3,)])
def test_grid_kernel_against_einsum(n_u: int, batch: tuple[int, ...]) -> None:
    rng = np.random.default_rng(n_u)
    for m_u, m_v, n_v, dim in [(1, 1, 1, 1), (7, 5, 2, 3), (8, 3, 4, 2), (9, 1, 6, 4),
                               (33, 17, 4, 3), (64, 64, 3, 1)]:
        net = rng.normal(size=batch + (n_u, n_v, dim))
        Bu = rng.random((m_u, n_u))
        Bv = rng.random((m_v, n_v))
        ref = _einsum_grid(net, Bu, Bv)
        compiled, reference = both(tensor.evaluate_grid, net, Bu, Bv)
        scale = np.einsum("ai,bj,...ijd->...abd", Bu, Bv, np.abs(net))
        assert compiled.shape == ref.shape and compiled.flags.c_contiguous
        assert np.all(np.abs(compiled - ref) <= 8 * np.finfo(float).eps * scale)
        assert np.all(np.abs(compiled - reference) <= 8 * np.finfo(float).eps * scale)
        out = np.full(ref.shape, np.nan)
        assert tensor.evaluate_grid(net, Bu, Bv, out=out) is out
        assert np.array_equal(out, compiled)


@needs_numba
def test_grid_public_methods_match_numpy() -> None:
    rng = np.random.default_rng(5)
    u = np.linspace(0.0, 1.0, 101)
    v = rng.random(37)
    surface = BezierSurface(rng.normal(size=(4, 4, 3)))
    compiled, reference = both(surface.evaluate_grid, u, v)
    assert np.allclose(compiled, reference, rtol=0, atol=1e-14)
    assert np.allclose(compiled, surface.evaluate(u[:, None], v[None, :]), rtol=0, atol=1e-14)
    rational = BezierSurface(rng.normal(size=(3, 4, 2)), weights=rng.uniform(0.5, 2, (3, 4)))
    compiled, reference = both(rational.evaluate_grid, u, v)
    assert np.allclose(compiled, reference, rtol=0, atol=1e-13)
    patches = BezierPatches(rng.normal(size=(5, 4, 4, 3)))
    compiled, reference = both(patches.evaluate_grid, u, v, (1, 0))
    assert np.allclose(compiled, reference, rtol=0, atol=1e-13)


@needs_numba
@pytest.mark.parametrize("n_u", [1, 2, 3, 4])
@pytest.mark.parametrize("n_v", [1, 2, 3, 4])
def test_bezier_grid_kernel(n_u: int, n_v: int) -> None:
    # the fused kernel (bases, contraction, product) against the numpy path and einsum
    # over scipy's Bernstein basis (BSpline.design_matrix on the Bezier knot vector)
    from scipy.interpolate import BSpline

    rng = np.random.default_rng(10 * n_u + n_v)
    u = np.concatenate([[0.0, 1.0], rng.uniform(-0.5, 1.5, 19)])
    v = np.concatenate([[1.0], rng.random(12)])
    for dim, batch in ((3, ()), (1, (2,)), (4, (3,))):
        net = rng.normal(size=batch + (n_u, n_v, dim))
        compiled = tensor.bezier_grid_compiled(net, u, v)
        assert compiled is not None and compiled.shape == batch + (u.size, v.size, dim)
        reference = tensor.evaluate_grid(
            net, tensor.bernstein_rows(n_u - 1, u), tensor.bernstein_rows(n_v - 1, v)
        )
        inside = (u >= 0) & (u <= 1)

        def design(n: int, t: np.ndarray) -> np.ndarray:
            knots = np.r_[np.zeros(n), np.ones(n)]
            return BSpline.design_matrix(t, knots, n - 1).toarray()

        oracle = _einsum_grid(net, design(n_u, u[inside]), design(n_v, v))
        scale = np.einsum("ai,bj,...ijd->...abd", np.abs(tensor.bernstein_rows(n_u - 1, u)),
                          np.abs(tensor.bernstein_rows(n_v - 1, v)), np.abs(net))
        tol = 8 * np.finfo(float).eps * scale
        assert np.all(np.abs(compiled - reference) <= tol)
        assert np.all(np.abs(compiled[..., inside, :, :] - oracle) <= tol[..., inside, :, :])
    assert tensor.bezier_grid_compiled(rng.normal(size=(5, 4, 3)), u, v) is None
    assert tensor.bezier_grid_compiled(rng.normal(size=(4, 5, 3)), u, v) is None


@needs_numba
@pytest.mark.parametrize("cls", [BezierSurface, BezierPatches])
def test_compiled_grid_checks_its_parameters(cls) -> None:
    # the compiled grid validates its parameters itself (and their finiteness in the
    # kernel); every invalid input still gets the error of the numpy path, naming the
    # argument, and every valid spelling gives the same grid
    rng = np.random.default_rng(11)
    net = rng.normal(size=(4, 4, 3)) if cls is BezierSurface else rng.normal(size=(2, 4, 3, 3))
    surface = cls(net)
    u = np.linspace(0.0, 1.0, 9)
    v = rng.random(5)
    saved = _jit.MODE
    try:
        _jit.MODE = "on"
        expected = surface.evaluate_grid(u, v)
        for bad in (np.nan, np.inf, -np.inf):
            for name in ("u", "v"):
                args = {"u": u.copy(), "v": v.copy()}
                args[name][3] = bad
                with pytest.raises(ParameterError, match=f"{name} must be finite"):
                    surface.evaluate_grid(args["u"], args["v"])
        with pytest.raises(ParameterError, match="u must be 1-D for a grid"):
            surface.evaluate_grid(u[None, :], v)
        with pytest.raises(ParameterError, match="v must be an array of real numbers"):
            surface.evaluate_grid(u, ["a", "b"])
        readonly = u.copy()
        readonly.setflags(write=False)
        strided = np.repeat(u, 2)[::2]
        for spelling in (list(u), readonly, strided, u.astype(np.float32).astype(np.float64)):
            assert np.array_equal(surface.evaluate_grid(spelling, v), expected)
        assert surface.evaluate_grid([], v).shape[-3:] == (0, 5, 3)
        _jit.MODE = "off"
        reference = surface.evaluate_grid(u, v)
    finally:
        _jit.MODE = saved
    scale = np.abs(net).max()
    assert np.allclose(expected, reference, rtol=0, atol=8 * np.finfo(float).eps * scale)


@needs_numba
def test_bezier_grid_kernel_refuses_non_finite_parameters() -> None:
    kernels = _jit.kernels("casteljau.algorithms._tensor_jit")
    assert kernels is not None
    P = np.ones((1, 4, 4, 3))
    out = np.full((1, 3, 6), 7.0)
    assert kernels.bezier_grid(P, np.array([0.0, 0.5, 1.0]), np.array([0.0, 1.0]), out)
    assert np.array_equal(out, np.ones((1, 3, 6)))  # partition of unity: exactly 1
    out[:] = 7.0
    assert not kernels.bezier_grid(P, np.array([0.0, np.nan, 1.0]), np.array([0.0, 1.0]), out)
    assert not kernels.bezier_grid(P, np.array([0.0, 0.5, 1.0]), np.array([np.inf, 1.0]), out)
    assert np.all(out == 7.0)  # nothing written
