"""Arc lengths of random cubic Bezier curves, CSS easing evaluations and constant-speed
motion along a 3-D spline, against peers.

    uv run python benchmarks/geometry.py            # 100,000 cubics, 1,000,000 easings
    uv run python benchmarks/geometry.py --quick    # a smoke run (seconds)

Lengths: ``casteljau.geometry.bezier_lengths`` (the public batch entry point: one vectorized
call for all curves; planar cubics take its exact-branch-point fast path; with numba
installed, the compiled kernels are loaded first by ``casteljau.load_compiled_kernels()``,
its time reported, and the numpy-only path is timed too) against
``bezier`` (``bezier.Curve(nodes, degree=3).length``: QUADPACK per curve, compiled) and
``splines`` (``splines.UnitSpeedAdapter`` over a ``splines.Monomial`` cubic: scipy's
``quad`` per curve with a Python speed callback). The peers run on a subset of the curves
and their time is scaled to the full count (said in the output). Accuracy: every method's
largest relative error on a sample of curves against mpmath (tanh-sinh at 30 digits, split
at the speed minima); "at the same accuracy" compares the peers with the loosest of our
tolerances whose error on that sample is no larger than the peer's, and the ratio at our
default tolerance 1e-12 is printed beside it.

Easing: ``cubic-bezier`` (``ease-in-out``) at 1,000,000 random inputs against a
straightforward browser-style solver (WebKit/Chromium ``UnitBezier``: up to 8 Newton steps
to 1e-7, then bisection; one input at a time in Python, timed on a subset and scaled) and
the same algorithm vectorized with numpy (8 Newton steps on the whole array, no bisection).

BLAS is pinned to one thread (set before numpy is imported) so that every number is
single-core, like the compiled peers; override with OPENBLAS_NUM_THREADS. Times are process
CPU times (best of a few runs for ours), robust to other load on a shared machine.
"""

from __future__ import annotations

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import platform  # noqa: E402
import time  # noqa: E402
from collections.abc import Callable  # noqa: E402

import numpy as np  # noqa: E402

import casteljau  # noqa: E402
from casteljau import _jit  # noqa: E402
from casteljau.geometry import PRESETS, bezier_lengths  # noqa: E402


def best_of(f: Callable[[], object], repeat: int) -> float:
    """The smallest process CPU time of ``repeat`` runs (every method here runs on one
    core, so CPU time is wall time without the other processes of a shared machine)."""
    times = []
    for _ in range(repeat):
        start = time.process_time()
        f()
        times.append(time.process_time() - start)
    return min(times)


# ---------------------------------------------------------------------- references
def mp_lengths(P: np.ndarray) -> np.ndarray:
    """mpmath lengths of cubic Bezier curves (30 digits), split at the speed minima."""
    import mpmath as mp

    mp.mp.dps = 30
    out = []
    for pts in P:
        D = [[mp.mpf(float(v)) * 3 for v in row] for row in np.diff(pts, axis=0)]

        def speed(t, D=D):
            s = 1 - t
            b = (s * s, 2 * s * t, t * t)
            return mp.sqrt(sum(sum(b[j] * D[j][c] for j in range(3)) ** 2
                               for c in range(len(D[0]))))

        t = np.linspace(0.0, 1.0, 2001)
        s = 1 - t
        v = np.linalg.norm(
            3 * (np.outer(s * s, pts[1] - pts[0]) + np.outer(2 * s * t, pts[2] - pts[1])
                 + np.outer(t * t, pts[3] - pts[2])), axis=1)
        j = np.flatnonzero((v[1:-1] <= v[:-2]) & (v[1:-1] <= v[2:])) + 1
        splits = {0.0, 1.0}
        for i in j:
            tm = float(t[i])
            splits.update(x for k in range(3, 15) for x in (tm - 10.0**-k, tm, tm + 10.0**-k)
                          if 0.0 < x < 1.0)
        out.append(float(mp.quad(speed, sorted(splits))))
    return np.array(out)


def bezier_peer(P: np.ndarray) -> np.ndarray:
    import bezier

    return np.array([
        bezier.Curve(np.asfortranarray(p.T), degree=3, copy=False, verify=False).length
        for p in P
    ])


def splines_peer(P: np.ndarray) -> np.ndarray:
    import splines

    out = []
    for p in P:
        a3 = -p[0] + 3 * p[1] - 3 * p[2] + p[3]
        a2 = 3 * p[0] - 6 * p[1] + 3 * p[2]
        a1 = -3 * p[0] + 3 * p[1]
        curve = splines.Monomial([[a3, a2, a1, p[0]]], grid=[0.0, 1.0])
        out.append(splines.UnitSpeedAdapter(curve).grid[-1])
    return np.array(out)


# ---------------------------------------------------------------------- browser easing
def unit_bezier_python(x1: float, y1: float, x2: float, y2: float) -> Callable[[float], float]:
    """The browsers' UnitBezier, one input at a time: Newton (8 steps, 1e-7), then bisection."""
    cx = 3.0 * x1
    bx = 3.0 * (x2 - x1) - cx
    ax = 1.0 - cx - bx
    cy = 3.0 * y1
    by = 3.0 * (y2 - y1) - cy
    ay = 1.0 - cy - by
    eps = 1e-7

    def solve(x: float) -> float:
        t = x
        for _ in range(8):
            err = ((ax * t + bx) * t + cx) * t - x
            if abs(err) < eps:
                return ((ay * t + by) * t + cy) * t
            d = (3.0 * ax * t + 2.0 * bx) * t + cx
            if abs(d) < 1e-6:
                break
            t -= err / d
        lo, hi, t = 0.0, 1.0, x
        while lo < hi:
            value = ((ax * t + bx) * t + cx) * t
            if abs(value - x) < eps:
                break
            if x > value:
                lo = t
            else:
                hi = t
            t = (hi - lo) * 0.5 + lo
        return ((ay * t + by) * t + cy) * t

    return solve


def unit_bezier_numpy(
    x1: float, y1: float, x2: float, y2: float
) -> Callable[[np.ndarray], np.ndarray]:
    """The same Newton iteration on a whole array (8 steps, no bracketing)."""
    cx = 3.0 * x1
    bx = 3.0 * (x2 - x1) - cx
    ax = 1.0 - cx - bx
    cy = 3.0 * y1
    by = 3.0 * (y2 - y1) - cy
    ay = 1.0 - cy - by

    def solve(x: np.ndarray) -> np.ndarray:
        t = x.copy()
        for _ in range(8):
            err = ((ax * t + bx) * t + cx) * t - x
            d = (3.0 * ax * t + 2.0 * bx) * t + cx
            t -= np.where(np.abs(d) > 1e-6, err / np.where(d == 0, 1.0, d), 0.0)
        return ((ay * t + by) * t + cy) * t

    return solve


# ---------------------------------------------------------------------- runs
def lengths(args: argparse.Namespace) -> None:
    rng = np.random.default_rng(args.seed)
    N = args.curves
    P = rng.random((N, 4, 2))
    sample = P[: args.sample]
    ref = mp_lengths(sample)

    def error(values: np.ndarray) -> float:
        return float(np.max(np.abs(values - ref) / ref))

    print(f"arc length of {N:,} random cubic Bezier curves in [0, 1]^2")
    print(f"accuracy: largest relative error on {len(sample)} curves against mpmath\n")
    start = time.perf_counter()
    compiled = casteljau.load_compiled_kernels()  # out of the timings, but reported
    if compiled:
        print(f"compiled kernels (numba): loaded by casteljau.load_compiled_kernels() in "
              f"{time.perf_counter() - start:.2f} s (importing numba, then compiling or "
              "loading the cached machine code)")
    else:
        print("compiled kernels (numba): off (not installed, or CASTELJAU_JIT=0): numpy only")
    rows = []
    for tol in args.tolerances:
        seconds = best_of(lambda tol=tol: bezier_lengths(P, tol=tol), args.repeat)
        rows.append((f"casteljau bezier_lengths(tol={tol:g})", seconds, N,
                     error(bezier_lengths(sample, tol=tol)), tol))
    numpy_only = []
    if compiled:
        saved, _jit.MODE = _jit.MODE, "off"
        try:
            seconds = best_of(lambda: bezier_lengths(P, tol=1e-12), args.repeat)
            numpy_only.append(("  the same, numpy only (tol=1e-12)", seconds, N,
                               error(bezier_lengths(sample, tol=1e-12)), 1e-12))
        finally:
            _jit.MODE = saved
    peers = []
    bezier_peer(P[:5])  # imports and first-call costs out of the timings
    splines_peer(P[:2])
    nb = min(args.bezier_subset, N)
    seconds = best_of(lambda: bezier_peer(P[:nb]), 3) * N / nb
    peers.append(("bezier Curve.length (QUADPACK)", seconds, nb, error(bezier_peer(sample))))
    ns = min(args.splines_subset, N)
    seconds = best_of(lambda: splines_peer(P[:ns]), 1) * N / ns
    peers.append(("splines UnitSpeedAdapter (quad)", seconds, ns, error(splines_peer(sample))))
    print(f"{'method':44s} {'CPU for all':>12s} {'timed on':>9s} {'max rel err':>11s}")
    for name, seconds, timed, err, *_ in rows + numpy_only + peers:
        note = "" if timed == N else " (scaled)"
        print(f"{name:44s} {seconds:10.3f} s {timed:9,d} {err:11.1e}{note}")
    print()
    for name, seconds, _, err in peers:
        # our loosest tolerance whose error on the sample is no larger than the peer's
        fit = [r for r in rows if r[3] <= max(err, 1e-15)]
        if not fit:
            print(f"ratio vs {name}: no tolerance of ours matched its accuracy {err:.1e}")
            continue
        ours = max(fit, key=lambda r: r[4])
        print(f"ratio vs {name}: {seconds / ours[1]:8.1f}x faster "
              f"(ours at tol={ours[4]:g}, error {ours[3]:.1e} <= {err:.1e})")
        default = [r for r in rows if r[4] == 1e-12]
        if default:
            print(f"{'':>{len('ratio vs ' + name)}}  {seconds / default[0][1]:8.1f}x faster "
                  f"at our default tol=1e-12 (error {default[0][3]:.1e})")
        if numpy_only:
            print(f"{'':>{len('ratio vs ' + name)}}  {seconds / numpy_only[0][1]:8.1f}x faster "
                  f"at tol=1e-12 with numpy only (error {numpy_only[0][3]:.1e})")
    print()


def easing(args: argparse.Namespace) -> None:
    rng = np.random.default_rng(args.seed + 1)
    n = args.easings
    x = rng.random(n)
    ours = PRESETS["ease-in-out"]
    params = ours.control_points
    python = unit_bezier_python(*params)
    vector = unit_bezier_numpy(*params)
    t_ours = best_of(lambda: ours(x), args.repeat)
    t_vec = best_of(lambda: vector(x), args.repeat)
    m = min(args.python_subset, n)
    t_py = best_of(lambda: [python(v) for v in x[:m]], 1) * n / m
    y = ours(x)
    dev_py = float(np.max(np.abs(np.array([python(v) for v in x[:m]]) - y[:m])))
    dev_vec = float(np.max(np.abs(vector(x) - y)))
    # our accuracy: the residual of x(u) = x in ulps of x (Bernstein form)
    u = ours.solve(x[: min(n, 100_000)])
    resid = float(np.max(np.abs(ours._x(u) - x[: u.size]))) / np.finfo(float).eps
    print(f"cubic-bezier easing (ease-in-out) at {n:,} random inputs")
    print(f"{'method':44s} {'CPU':>10s}  {'max |y - ours|':>14s}")
    print(f"{'casteljau CubicBezierEasing (vectorized)':44s} {t_ours:8.3f} s  "
          f"{'-':>14s}   (|x(u) - x| <= {resid:.1f} ulp)")
    print(f"{'browser-style UnitBezier, numpy, 8 Newton':44s} {t_vec:8.3f} s  {dev_vec:14.1e}")
    print(f"{'browser-style UnitBezier, Python per input':44s} {t_py:8.3f} s  {dev_py:14.1e}"
          f"{'' if m == n else ' (scaled from ' + format(m, ',') + ')'}")
    print(f"ratio vs Python per input: {t_py / t_ours:8.1f}x faster")
    print(f"ratio vs numpy 8 Newton:   {t_vec / t_ours:8.2f}x (its time / ours)")
    # accuracy where x'(u) vanishes (cubic-bezier(1, 0, 0, 1) at x = 1/2): mpmath reference
    hard = (1.0, 0.0, 0.0, 1.0)
    xs = np.concatenate([0.5 + np.linspace(-1e-3, 1e-3, args.hard // 2),
                         rng.random(args.hard - args.hard // 2)])
    ref = np.array([_mp_easing(hard, v) for v in xs])
    from casteljau.geometry import CubicBezierEasing

    errors = {
        "casteljau": np.abs(CubicBezierEasing(*hard)(xs) - ref).max(),
        "numpy 8 Newton": np.abs(unit_bezier_numpy(*hard)(xs) - ref).max(),
        "Python UnitBezier": np.abs(np.array([unit_bezier_python(*hard)(v) for v in xs])
                                    - ref).max(),
    }
    print(f"accuracy on cubic-bezier(1, 0, 0, 1), {xs.size} inputs near and away from its "
          "vertical-inverse point x = 1/2, max |y - mpmath|:")
    print("  " + ", ".join(f"{k} {v:.1e}" for k, v in errors.items()))
    print()


def motion(args: argparse.Namespace) -> None:
    """Constant-speed motion along a 3-D curve: the cubic B-spline interpolating 20 random
    points (17 Bezier segments), its arc-length parameterization (built once, tol 1e-10)
    and ``parameter_at_length`` at many lengths, against ``splines.UnitSpeedAdapter`` over
    the same segments (scipy ``quad`` and a root finder per length, in Python). Accuracy:
    the length from 0 to each returned parameter, by scipy ``quad`` on the speed, against
    the asked length."""
    from scipy.integrate import quad

    from casteljau.geometry import ArcLengthParameterization, parameter_at_length
    from casteljau.interpolate import interpolate

    rng = np.random.default_rng(args.seed + 2)
    curve = interpolate(rng.random((20, 3)), degree=3)
    total = curve.length()
    s = np.linspace(0.0, total, args.motion_points)
    t_build = best_of(lambda: ArcLengthParameterization(curve), args.repeat)
    table = ArcLengthParameterization(curve)
    t_eval = best_of(lambda: table.evaluate(s), args.repeat)
    t_solve = best_of(lambda: parameter_at_length(curve, s), args.repeat)
    segments = np.stack([b.control_points for b in curve.to_bezier_segments()])
    print(f"constant-speed motion along a 3-D cubic B-spline through 20 points "
          f"({segments.shape[0]} Bezier segments), {s.size:,} arc lengths")

    def speed(t: float) -> float:
        return float(np.linalg.norm(curve.evaluate(t, nu=1)))

    breaks = np.unique(curve.knots)
    check = rng.choice(s.size, size=min(args.motion_check, s.size), replace=False)

    def arc(t: float) -> float:  # quad per knot span, so no integrand has a kink inside
        ends = np.concatenate([breaks[breaks < t], [t]])
        return sum(quad(speed, a, b, epsabs=0, epsrel=1e-13, limit=200)[0]
                   for a, b in zip(ends[:-1], ends[1:], strict=True))

    err_table = max(abs(arc(float(table.parameter(s[i]))) - s[i]) for i in check) / total
    err_solve = max(abs(arc(float(parameter_at_length(curve, s[i]))) - s[i])
                    for i in check) / total
    print(f"{'method':52s} {'CPU':>10s}  {'max |L(t(s)) - s| / L':>22s}")
    print(f"{'casteljau ArcLengthParameterization(curve), build':52s} {t_build * 1e3:8.1f} ms")
    print(f"{'  .evaluate(s), every length':52s} {t_eval * 1e3:8.2f} ms  {err_table:22.1e}")
    print(f"{'casteljau parameter_at_length(curve, s)':52s} {t_solve * 1e3:8.2f} ms  "
          f"{err_solve:22.1e}")
    try:
        import splines
    except ImportError:
        print("splines: not installed")
        print()
        return
    monomial = []  # each segment in the power basis of its own [0, 1]
    for p in segments:
        monomial.append([-p[0] + 3 * p[1] - 3 * p[2] + p[3], 3 * p[0] - 6 * p[1] + 3 * p[2],
                         -3 * p[0] + 3 * p[1], p[0]])
    peer_curve = splines.Monomial(monomial, grid=np.arange(segments.shape[0] + 1.0))
    m = min(args.motion_peer, s.size)
    start = time.process_time()
    adapter = splines.UnitSpeedAdapter(peer_curve)
    # (the last length itself makes its bisection fail: both ends of the same sign)
    adapter.evaluate(np.linspace(0.0, adapter.grid[-1], m, endpoint=False))
    t_peer = (time.process_time() - start) * s.size / m
    print(f"{'splines UnitSpeedAdapter, build + evaluate':52s} {t_peer * 1e3:8.1f} ms  "
          f"{'-':>22s}{'' if m == s.size else ' (scaled from ' + format(m, ',') + ')'}")
    print(f"ratio (splines / casteljau build + evaluate): {t_peer / (t_build + t_eval):.1f}x")
    print()


def _mp_easing(points: tuple[float, float, float, float], x: float) -> float:
    import mpmath as mp

    mp.mp.dps = 40
    x1, y1, x2, y2 = (mp.mpf(v) for v in points)
    lo, hi, xx = mp.mpf(0), mp.mpf(1), mp.mpf(float(x))
    for _ in range(140):
        mid = (lo + hi) / 2
        u = mid
        if 3 * x1 * u * (1 - u) ** 2 + 3 * x2 * u**2 * (1 - u) + u**3 < xx:
            lo = mid
        else:
            hi = mid
    u = (lo + hi) / 2
    return float(3 * y1 * u * (1 - u) ** 2 + 3 * y2 * u**2 * (1 - u) + u**3)


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="a small smoke run")
    parser.add_argument("--seed", type=int, default=2024)
    args = parser.parse_args(argv)
    if args.quick:
        args.curves, args.sample, args.bezier_subset, args.splines_subset = 500, 2, 50, 2
        args.easings, args.python_subset, args.repeat, args.hard = 10_000, 500, 1, 10
        args.tolerances = [1e-10, 1e-12]
        args.motion_points, args.motion_check, args.motion_peer = 50, 3, 5
    else:
        args.curves, args.sample, args.bezier_subset, args.splines_subset = (
            100_000, 100, 10_000, 300
        )
        args.easings, args.python_subset, args.repeat, args.hard = 1_000_000, 100_000, 7, 400
        args.tolerances = [1e-8, 1e-10, 1e-12]
        args.motion_points, args.motion_check, args.motion_peer = 1000, 20, 100
    print(f"python {platform.python_version()}, numpy {np.__version__}, "
          f"{platform.processor() or platform.machine()}, "
          f"OPENBLAS_NUM_THREADS={os.environ.get('OPENBLAS_NUM_THREADS')}\n")
    lengths(args)
    easing(args)
    motion(args)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
