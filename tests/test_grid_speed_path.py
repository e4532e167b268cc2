"""The blocked fast path of ``tensor.evaluate_grid`` against the general contraction.

``evaluate_grid`` computes a large output as one batched matrix product over blocks of
``GRID_BLOCK // (m_v * dim)`` rows plus one product for the remaining rows
(``tensor._grid_rows``), both factors handed to BLAS in Fortran order. Oracles:

* exact integer arithmetic: basis matrices and nets with small integer entries make every
  product and sum exact in float64, so the fast path must equal an int64 ``einsum``
  bit for bit, for grid sizes that are and are not multiples of the block (a misplaced or
  skipped row cannot hide);
* the general path (one ``np.einsum`` over both bases) for real data, within a rounding
  bound stated in units of roundoff;
* exact rational evaluation (``fractions``) of a bicubic Bezier patch on the benchmark's
  1000 x 1000 grid, at rows in the first block, the middle and the remainder, and of a
  rational patch (integer weights);
* scipy: B-spline surfaces (dense banded and sparse bases) through the public
  ``evaluate_grid`` against ``BSpline.design_matrix`` contractions and ``NdBSpline``, and a
  NURBS surface against the design matrices applied in homogeneous coordinates;
* the public method hands back the kernel's output array itself (no copy afterwards), and
  the basis rows it uses are the exact Bernstein values.

Every test runs twice, with the compiled kernels (numba, where installed) and with numpy only.
"""

from __future__ import annotations

from fractions import Fraction
from math import comb

import numpy as np
import pytest
import scipy.sparse
from scipy.interpolate import BSpline, NdBSpline

from casteljau import _jit
from casteljau.algorithms import bernstein, tensor
from casteljau.errors import ParameterError
from casteljau.surfaces import BezierSurface, BSplineSurface, NURBSSurface

EPS = np.finfo(float).eps


@pytest.fixture(autouse=True, params=["compiled", "numpy"])
def path(request: pytest.FixtureRequest, monkeypatch: pytest.MonkeyPatch) -> str:
    """Every test twice: with the compiled kernels (where numba is installed) and with
    numpy only (BLAS), the two paths of ``evaluate_grid``."""
    if request.param == "compiled" and not _jit.enabled():
        pytest.skip("numba is not installed, or CASTELJAU_JIT=0")
    monkeypatch.setattr(_jit, "MODE", "on" if request.param == "compiled" else "off")
    return str(request.param)


def integer_case(
    seed: int, mu: int, mv: int, n_u: int, n_v: int, dim: int, batch: tuple[int, ...] = ()
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Integer-valued float inputs and the exact int64 result."""
    rng = np.random.default_rng(seed)
    Bu = rng.integers(-3, 4, (mu, n_u))
    Bv = rng.integers(-3, 4, (mv, n_v))
    P = rng.integers(-100, 101, batch + (n_u, n_v, dim))
    exact = np.einsum("ai,bj,...ijd->...abd", Bu, Bv, P, optimize=True)
    return P.astype(float), Bu.astype(float), Bv.astype(float), exact


def rows_per_block(mv: int, dim: int) -> int:
    return max(1, tensor.GRID_BLOCK // (mv * dim))


def takes_blocked_path(mu: int, mv: int, dim: int) -> bool:
    return mu * mv * dim > 2 * tensor.GRID_BLOCK and rows_per_block(mv, dim) < mu


# (m_u, m_v, n_u, n_v, dim): the benchmark grid, sizes that leave a remainder block, a
# grid wider than a block (one row per block), and the sizes around the threshold
SIZES = [
    (1000, 1000, 4, 4, 3),
    (997, 1001, 4, 4, 3),
    (1003, 7, 3, 5, 2),
    (6, 20000, 4, 2, 3),
    (2 * tensor.GRID_BLOCK // 300, 100, 4, 4, 3),
    (2 * tensor.GRID_BLOCK // 300 + 1, 100, 4, 4, 3),
    (129, 333, 6, 3, 4),
]


@pytest.mark.parametrize(("mu", "mv", "n_u", "n_v", "dim"), SIZES)
def test_fast_path_is_exact_on_integers(mu: int, mv: int, n_u: int, n_v: int, dim: int) -> None:
    P, Bu, Bv, exact = integer_case(mu * 7 + mv, mu, mv, n_u, n_v, dim)
    got = tensor.evaluate_grid(P, Bu, Bv)
    assert got.shape == (mu, mv, dim) and got.flags.c_contiguous
    np.testing.assert_array_equal(got, exact)


def test_the_sizes_cover_both_paths_and_remainders() -> None:
    """The parametrization above really exercises what it claims."""
    blocked = [s for s in SIZES if takes_blocked_path(s[0], s[1], s[4])]
    assert len(blocked) >= 4
    assert any(s[0] % rows_per_block(s[1], s[4]) for s in blocked)  # a remainder block
    assert any(s[0] % rows_per_block(s[1], s[4]) == 0 for s in blocked)  # none
    assert any(rows_per_block(s[1], s[4]) == 1 for s in blocked)  # one row per block
    assert any(not takes_blocked_path(s[0], s[1], s[4]) for s in SIZES)
    m = 2 * tensor.GRID_BLOCK // 300
    assert not takes_blocked_path(m, 100, 3) and takes_blocked_path(m + 1, 100, 3)


@pytest.mark.parametrize(
    ("batch", "mu", "mv"), [((3,), 301, 257), ((2, 2), 250, 100), ((1,), 99, 400)]
)
def test_fast_path_on_batches_of_nets(batch: tuple[int, ...], mu: int, mv: int) -> None:
    P, Bu, Bv, exact = integer_case(sum(batch) + mu, mu, mv, 4, 3, 3, batch)
    assert takes_blocked_path(mu, mv, 3) and mu % rows_per_block(mv, 3)
    got = tensor.evaluate_grid(P, Bu, Bv)
    assert got.shape == batch + (mu, mv, 3)
    np.testing.assert_array_equal(got, exact)


@pytest.mark.parametrize("sparse", ["u", "v", "both"])
def test_fast_path_with_sparse_bases(sparse: str) -> None:
    P, Bu, Bv, exact = integer_case(5, 611, 480, 9, 8, 3)
    Bu_ = scipy.sparse.csr_array(Bu) if sparse in ("u", "both") else Bu
    Bv_ = scipy.sparse.csr_array(Bv) if sparse in ("v", "both") else Bv
    np.testing.assert_array_equal(tensor.evaluate_grid(P, Bu_, Bv_), exact)


@pytest.mark.parametrize(("mu", "mv", "n_u", "n_v", "dim"), SIZES[:4])
def test_fast_path_agrees_with_general_einsum(
    mu: int, mv: int, n_u: int, n_v: int, dim: int
) -> None:
    """Real data: the general contraction, within the rounding bound of two dot products
    (:math:`|\\delta| \\le 2 (n_u + n_v) \\epsilon \\sum |B_u| |B_v| |P|`)."""
    rng = np.random.default_rng(mu + mv)
    Bu, Bv = rng.uniform(-1, 1, (mu, n_u)), rng.uniform(-1, 1, (mv, n_v))
    P = rng.normal(size=(n_u, n_v, dim))
    reference = np.einsum("ai,bj,ijd->abd", Bu, Bv, P, optimize=True)
    scale = np.einsum("ai,bj,ijd->abd", abs(Bu), abs(Bv), abs(P), optimize=True)
    got = tensor.evaluate_grid(P, Bu, Bv)
    assert np.all(np.abs(got - reference) <= 2 * (n_u + n_v) * EPS * scale)


def bernstein_exact(degree: int, t: float) -> list[Fraction]:
    x = Fraction(t)
    return [comb(degree, i) * x**i * (1 - x) ** (degree - i) for i in range(degree + 1)]


def test_bicubic_patch_on_the_benchmark_grid_against_fractions() -> None:
    rng = np.random.default_rng(0)
    net = rng.normal(size=(4, 4, 3))
    u = np.linspace(0.0, 1.0, 1000)
    v = np.linspace(0.0, 1.0, 1000) ** 2
    G = BezierSurface(net).evaluate_grid(u, v)
    rows = rows_per_block(1000, 3)
    assert 1000 % rows == 0  # the benchmark grid: whole blocks; the next test has a remainder
    exact_net = [[[Fraction(float(x)) for x in net[i, j]] for j in range(4)] for i in range(4)]
    for a in (0, 1, rows - 1, rows, 500, 999):
        for b in (0, 3, 501, 998, 999):
            Bu, Bv = bernstein_exact(3, float(u[a])), bernstein_exact(3, float(v[b]))
            for d in range(3):
                terms = [Bu[i] * Bv[j] * exact_net[i][j][d] for i in range(4) for j in range(4)]
                size = float(sum(abs(x) for x in terms))
                assert abs(G[a, b, d] - float(sum(terms))) <= 32 * EPS * size


def test_bicubic_patch_remainder_rows_against_fractions() -> None:
    rng = np.random.default_rng(1)
    net = rng.normal(size=(4, 4, 3))
    u, v = np.linspace(0.0, 1.0, 1001), np.linspace(0.25, 0.75, 999)
    rows = rows_per_block(999, 3)
    assert takes_blocked_path(1001, 999, 3) and 1001 % rows
    G = BezierSurface(net).evaluate_grid(u, v)
    exact_net = [[[Fraction(float(x)) for x in net[i, j]] for j in range(4)] for i in range(4)]
    last_block = (1001 // rows) * rows
    for a in (last_block - 1, last_block, 1000):
        for b in (0, 998):
            Bu, Bv = bernstein_exact(3, float(u[a])), bernstein_exact(3, float(v[b]))
            for d in range(3):
                terms = [Bu[i] * Bv[j] * exact_net[i][j][d] for i in range(4) for j in range(4)]
                size = float(sum(abs(x) for x in terms))
                assert abs(G[a, b, d] - float(sum(terms))) <= 32 * EPS * size


# ---------------------------------------------------------------------- out=
def test_out_is_written_and_returned() -> None:
    P, Bu, Bv, exact = integer_case(3, 997, 1001, 4, 4, 3)
    out = np.full((997, 1001, 3), np.nan)
    result = tensor.evaluate_grid(P, Bu, Bv, out=out)
    assert result is out
    np.testing.assert_array_equal(out, exact)


def test_out_for_a_batch() -> None:
    P, Bu, Bv, exact = integer_case(4, 301, 257, 4, 3, 3, (2,))
    out = np.empty((2, 301, 257, 3))
    assert tensor.evaluate_grid(P, Bu, Bv, out=out) is out
    np.testing.assert_array_equal(out, exact)


@pytest.mark.parametrize(
    ("out", "words"),
    [
        (np.empty((5, 6, 2)), "shape (5, 7, 2)"),
        (np.empty((1, 5, 7, 2)), "shape (5, 7, 2)"),
        (np.empty((5, 7, 2), dtype=np.float32), "float64"),
        ([[0.0]], "float64 ndarray"),
        (np.empty((5, 7, 2), order="F"), "C-contiguous"),
        (np.empty((5, 14, 2))[:, ::2], "C-contiguous"),
    ],
)
def test_bad_out(out: object, words: str) -> None:
    P, Bu, Bv, _ = integer_case(0, 5, 7, 3, 3, 2)
    with pytest.raises(ParameterError, match="out") as info:
        tensor.evaluate_grid(P, Bu, Bv, out=out)  # type: ignore[arg-type]
    assert words in str(info.value)


def test_read_only_out() -> None:
    P, Bu, Bv, _ = integer_case(0, 5, 7, 3, 3, 2)
    out = np.empty((5, 7, 2))
    out.setflags(write=False)
    with pytest.raises(ParameterError, match="out must be a writeable"):
        tensor.evaluate_grid(P, Bu, Bv, out=out)


# ---------------------------------------------------------------------- the public method
def test_surface_method_returns_the_kernel_output_itself(monkeypatch: pytest.MonkeyPatch) -> None:
    """No copy after the kernel: the array the kernel wrote is the result (with numba,
    ``tensor.bezier_grid_compiled``; with numpy only, ``tensor.evaluate_grid``)."""
    made: list[np.ndarray] = []
    name = "bezier_grid_compiled" if _jit.enabled() else "evaluate_grid"
    kernel = getattr(tensor, name)

    def spy(*args: object, **kwargs: object) -> np.ndarray:
        made.append(kernel(*args, **kwargs))
        return made[-1]

    monkeypatch.setattr(tensor, name, spy)
    rng = np.random.default_rng(7)
    surface = BezierSurface(rng.normal(size=(4, 4, 3)))
    G = surface.evaluate_grid(np.linspace(0, 1, 301), np.linspace(0, 1, 200))
    assert len(made) == 1 and G is made[0]
    assert G.shape == (301, 200, 3) and G.flags.c_contiguous and G.flags.writeable


def exact_bernstein_derivative(degree: int, t: Fraction, nu: int) -> list[Fraction]:
    """:math:`B^{(\nu)}_{i,n}(t)` from the difference formula, in exact arithmetic."""
    if nu == 0:
        return [comb(degree, i) * t**i * (1 - t) ** (degree - i) for i in range(degree + 1)]
    lower = exact_bernstein_derivative(degree - 1, t, nu - 1)
    padded = [Fraction(0), *lower, Fraction(0)]
    return [degree * (padded[i] - padded[i + 1]) for i in range(degree + 1)]


@pytest.mark.parametrize(("degree", "nu"), [(0, 0), (1, 0), (2, 1), (3, 0), (3, 1), (3, 2), (3, 4)])
def test_bernstein_rows_are_exact_at_dyadic_parameters(degree: int, nu: int) -> None:
    """At t = k/64 every product of the degree <= 3 basis is exact in float64."""
    t = np.arange(65) / 64
    exact = [
        [float(x) for x in exact_bernstein_derivative(degree, Fraction(k, 64), min(nu, degree + 1))]
        for k in range(65)
    ]
    expected = np.zeros((65, degree + 1)) if nu > degree else np.array(exact)
    np.testing.assert_array_equal(tensor.bernstein_rows(degree, t, nu), expected)


@pytest.mark.parametrize("size", [257, bernstein.CHUNK + 1001])
def test_bernstein_rows_high_degree_agree_with_the_validated_basis(size: int) -> None:
    """The fast path runs the kernel of ``bernstein_basis`` (one chunk and several)."""
    t = np.random.default_rng(size).uniform(-0.5, 1.5, size)
    np.testing.assert_array_equal(tensor.bernstein_rows(7, t), bernstein.bernstein_basis(7, t))
    # and against exact values at a few points (the accurate pow path: a few ulps)
    for k in (0, size // 2, size - 1):
        exact = exact_bernstein_derivative(7, Fraction(float(t[k])), 0)
        got = tensor.bernstein_rows(7, t[k : k + 1])[0]
        for g, e in zip(got, exact, strict=True):
            assert abs(Fraction(float(g)) - e) <= 8 * EPS * abs(e)


def test_bernstein_rows_still_refuse_bad_input() -> None:
    with pytest.raises(ParameterError, match="t must be finite"):
        tensor.bernstein_rows(3, np.array([0.5, np.nan]))
    with pytest.raises(ValueError, match="degree must be >= 0"):
        tensor.bernstein_rows(-1, np.array([0.5]))
    with pytest.raises(ValueError, match="degree must be an integer"):
        tensor.bernstein_rows(2.5, np.array([0.5]))  # type: ignore[arg-type]
    # integral numpy and float degrees are accepted, as by bernstein_basis
    np.testing.assert_array_equal(
        tensor.bernstein_rows(np.int64(3), np.array([0.25])),  # type: ignore[arg-type]
        tensor.bernstein_rows(3, np.array([0.25])),
    )


def clamped_knots(rng: np.random.Generator, n: int, degree: int) -> np.ndarray:
    interior = np.sort(rng.uniform(0.0, 1.0, n - degree - 1))
    return np.r_[np.zeros(degree + 1), interior, np.ones(degree + 1)]


# (n_u, n_v): bases dense (banded rows scattered) and sparse (over DENSE_LIMIT columns)
@pytest.mark.parametrize(("n_u", "n_v"), [(7, 6), (tensor.DENSE_LIMIT + 26, 9), (8, 70)])
def test_bspline_surface_grid_against_scipy(n_u: int, n_v: int) -> None:
    rng = np.random.default_rng(n_u * 100 + n_v)
    p, q = 3, 2
    ku, kv = clamped_knots(rng, n_u, p), clamped_knots(rng, n_v, q)
    net = rng.normal(size=(n_u, n_v, 3))
    u, v = np.linspace(0.0, 1.0, 1001), np.linspace(0.0, 1.0, 487)
    assert takes_blocked_path(1001, 487, 3) and 1001 % rows_per_block(487, 3)
    G = BSplineSurface(net, ku, kv, p, q).evaluate_grid(u, v)
    assert G.shape == (1001, 487, 3) and G.flags.c_contiguous
    Du = BSpline.design_matrix(u, ku, p).toarray()
    Dv = BSpline.design_matrix(v, kv, q).toarray()
    reference = np.einsum("ai,bj,ijd->abd", Du, Dv, net, optimize=True)
    scale = np.einsum("ai,bj,ijd->abd", abs(Du), abs(Dv), abs(net), optimize=True)
    assert np.all(np.abs(G - reference) <= 4 * (p + q + 2) * EPS * scale)
    # NdBSpline (de Boor in scipy's C code) on whole rows of the grid
    rows = np.array([0, 1, 500, 999, 1000])
    xi = np.stack(np.meshgrid(u[rows], v, indexing="ij"), axis=-1).reshape(-1, 2)
    nd = NdBSpline((ku, kv), net, (p, q))(xi).reshape(rows.size, v.size, 3)
    np.testing.assert_allclose(G[rows], nd, rtol=0, atol=64 * EPS * float(np.abs(net).max()))


def test_nurbs_surface_grid_against_homogeneous_design_matrices() -> None:
    rng = np.random.default_rng(11)
    n_u, n_v, p, q = 9, 7, 3, 3
    ku, kv = clamped_knots(rng, n_u, p), clamped_knots(rng, n_v, q)
    net = rng.normal(size=(n_u, n_v, 3))
    w = rng.uniform(0.5, 2.0, (n_u, n_v))
    u, v = np.linspace(0.0, 1.0, 640), np.linspace(0.0, 1.0, 333)
    G = NURBSSurface(net, ku, kv, p, q, w).evaluate_grid(u, v)
    Du = BSpline.design_matrix(u, ku, p).toarray()
    Dv = BSpline.design_matrix(v, kv, q).toarray()
    num = np.einsum("ai,bj,ijd->abd", Du, Dv, net * w[..., None], optimize=True)
    den = np.einsum("ai,bj,ij->ab", Du, Dv, w, optimize=True)[..., None]
    num_abs = np.einsum("ai,bj,ijd->abd", Du, Dv, abs(net) * w[..., None], optimize=True)
    # positive basis values and weights: both sums are accurate to a few ulps relative to
    # the sums of absolute terms
    assert np.all(np.abs(G - num / den) <= 32 * EPS * (num_abs / den + np.abs(num / den)))


def test_rational_bezier_patch_grid_against_fractions() -> None:
    rng = np.random.default_rng(12)
    net = rng.integers(-50, 51, (4, 3, 3)).astype(float)
    w = rng.integers(1, 6, (4, 3)).astype(float)
    u, v = np.linspace(0.0, 1.0, 777), np.linspace(0.0, 1.0, 129)
    assert takes_blocked_path(777, 129, 4)  # the homogeneous grid has dim + 1 = 4
    G = BezierSurface(net, w).evaluate_grid(u, v)
    for a in (0, 1, 400, 775, 776):
        for b in (0, 64, 128):
            Bu = bernstein_exact(3, float(u[a]))
            Bv = bernstein_exact(2, float(v[b]))
            den = sum(Bu[i] * Bv[j] * Fraction(w[i, j]) for i in range(4) for j in range(3))
            for d in range(3):
                terms = [
                    Bu[i] * Bv[j] * Fraction(w[i, j]) * Fraction(net[i, j, d])
                    for i in range(4)
                    for j in range(3)
                ]
                exact = sum(terms) / den
                size = float(sum(abs(x) for x in terms) / den) + abs(float(exact))
                assert abs(G[a, b, d] - float(exact)) <= 32 * EPS * size
