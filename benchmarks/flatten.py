"""Adaptive flattening benchmark: :func:`casteljau.tessellate.flatten` on many drawings.

Run with ``uv run python benchmarks/flatten.py`` (``--quick`` for a short smoke run, as the
test suite does). The curves are every path of the shared SVG test files
(``../shared/data/svg``, read with :func:`casteljau.io.svg.read_svg`) where that folder
exists, else a seeded synthetic set of piecewise cubic and quadratic paths of the same
kind (``--synthetic`` forces it). Each path is flattened at tolerances relative to its own
extent (the largest coordinate range of its control points), and the table reports the
total time, the vertex count and the time per vertex.

There is no peer that flattens to a guaranteed tolerance in Python, so the reference row is
the floor of any flattening: evaluating the curve at the parameters of the vertices that
flatten returns (``curve.evaluate(line.parameters)``), timed on the same paths. The ratio
is what the guarantee and the placement cost on top of computing the output points. The
last columns time :func:`casteljau.tessellate.flatten_curves`, all paths in one call (one
tolerance for all: the relative one times the largest extent), against one ``flatten``
call per path at that tolerance; the polylines are checked to be the same.
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import numpy as np

from casteljau import PiecewiseBezierCurve
from casteljau.curves.base import Curve
from casteljau.tessellate import flatten, flatten_curves

ROOT = Path(__file__).resolve().parent.parent
SVG_DIR = ROOT.parent / "shared" / "data" / "svg"


def shared_paths() -> list[Curve]:
    """Every path of the shared SVG files (empty where the folder is absent)."""
    from casteljau.errors import SVGPathError
    from casteljau.io import svg

    curves: list[Curve] = []
    for path in sorted(SVG_DIR.rglob("*.svg")):
        try:
            curves.extend(svg.read_svg(path))
        except SVGPathError:  # the W3C files that test error handling (skipped whole)
            continue
    return curves


def synthetic_paths(count: int, seed: int = 0) -> list[Curve]:
    """Random-walk piecewise Bezier paths, C0 joined, cubic or quadratic, 20-150
    segments, on a 1000-unit canvas like an icon set's."""
    rng = np.random.default_rng(seed)
    curves: list[Curve] = []
    for k in range(count):
        degree = 3 if k % 3 else 2
        nseg = int(rng.integers(20, 150))
        steps = rng.normal(scale=30.0, size=(nseg * degree, 2))
        points = np.cumsum(np.vstack([rng.uniform(0, 1000, (1, 2)), steps]), axis=0)
        # segment s runs over points[s * degree : s * degree + degree + 1]
        index = np.arange(nseg)[:, None] * degree + np.arange(degree + 1)
        curves.append(PiecewiseBezierCurve(points[index]))
    return curves


def extent(curve: Curve) -> float:
    P = np.asarray(curve.control_points)
    P = P.reshape(-1, P.shape[-1])
    value = float(np.max(np.ptp(P, axis=0)))
    return value if value > 0 else 1.0


def run(curves: list[Curve], tolerances: list[float], repeat: int) -> None:
    sizes = [extent(c) for c in curves]
    size = max(sizes)
    print(f"  {'tol / extent':>12} {'vertices':>10} {'flatten (s)':>12} {'us/vertex':>10} "
          f"{'evaluate (s)':>13} {'ratio':>7} {'batch (s)':>10} {'speed-up':>9}")
    for rel in tolerances:
        best_flat = best_eval = best_batch = float("inf")
        count = 0
        for _ in range(repeat):
            # one call per curve, each at rel times its own extent
            start = time.perf_counter()
            lines = [flatten(c, rel * s) for c, s in zip(curves, sizes, strict=True)]
            best_flat = min(best_flat, time.perf_counter() - start)
            start = time.perf_counter()
            for c, line in zip(curves, lines, strict=True):
                c.evaluate(line.parameters)
            best_eval = min(best_eval, time.perf_counter() - start)
            count = sum(len(line.points) for line in lines)
            # all curves in one call, at rel times the largest extent, against one call
            # per curve at that same tolerance
            start = time.perf_counter()
            batch = flatten_curves(curves, rel * size)
            best_batch = min(best_batch, time.perf_counter() - start)
        start = time.perf_counter()
        single = [flatten(c, rel * size) for c in curves]
        one_by_one = time.perf_counter() - start
        assert all(np.array_equal(x.points, y.points) for x, y in zip(batch, single, strict=True))
        print(f"  {rel:>12.0e} {count:>10,} {best_flat:>12.3f} {best_flat / count * 1e6:>10.2f} "
              f"{best_eval:>13.3f} {best_flat / best_eval:>7.1f} {best_batch:>10.3f} "
              f"{one_by_one / best_batch:>9.1f}")
    print("  ratio = flatten time / time to evaluate the curve at the returned vertices")
    print("  batch = flatten_curves(all curves, tol / largest extent), speed-up against one")
    print("  flatten call per curve at that tolerance (the same polylines, checked)")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--quick", action="store_true", help="few paths, loose tolerances")
    parser.add_argument("--synthetic", action="store_true", help="ignore the shared SVGs")
    args = parser.parse_args(argv)
    curves = [] if args.synthetic else shared_paths()
    source = f"{len(curves)} paths of the shared SVG files ({SVG_DIR})"
    if not curves:
        curves = synthetic_paths(12 if args.quick else 300)
        source = f"{len(curves)} synthetic piecewise Bezier paths (seed 0)"
    if args.quick:
        curves = curves[:12]
        source += ", the first 12 (--quick)"
    segments = sum(int(np.asarray(c.control_points).shape[0]) for c in curves)
    print(f"flatten: {source}; {segments:,} control points in all")
    run(curves, [1e-3, 1e-6] if args.quick else [1e-3, 1e-6, 1e-9], 1 if args.quick else 3)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
