"""Surface evaluation benchmarks: casteljau against numpy's fill, scipy, splipy and geomdl.

Run with ``uv run python benchmarks/surfaces.py`` (``--quick`` for a short smoke run, as the
test suite does). Two cases:

1. one bicubic Bezier patch on an ``m x m`` grid (``m = 1000``), the public method
   ``BezierSurface.evaluate_grid`` against the time numpy takes just to write an output
   array of that shape, measured in the same run (target: within 1.5x), and the peers.
   "The time to write the output array" is ``np.empty(shape)`` followed by
   ``out.fill(1.0)`` (``np.ones`` is listed too), under the same memory conditions as the
   call it is compared with:

   * *steady state*: every call allocates its output and drops it, as a caller would;
     glibc hands the freed block back to the next allocation, so neither side touches
     fresh pages (the page faults per call are printed to show it). Measured twice: as
     repeated calls, where the 24 MB block may still sit in a 32 MB last-level cache from
     the call before, and with the caches flushed before each call (a 64 MB array
     written, untimed);
   * *preallocated*: the kernel ``tensor.evaluate_grid(..., out=buf)`` against
     ``buf.fill(1.0)`` on the same array;
   * *fresh memory*: in a child process whose glibc maps every array over 1 MiB afresh
     and unmaps it when freed (``GLIBC_TUNABLES=glibc.malloc.mmap_threshold=1048576``),
     so each call of both sides pays the first touch of new pages.

2. the 32 bicubic patches of the Utah teapot on a 64 x 64 grid each, points *and* unit
   normals (target: at least 3x faster than splipy).

Where numba is installed (``casteljau[fast]``), the compiled kernels are loaded first
(``casteljau.load_compiled_kernels()``, its time reported) and the grid takes the kernel
of :mod:`casteljau.algorithms._tensor_jit`; the table also times the numpy-only path (BLAS),
as ``CASTELJAU_JIT=0`` would run it. BLAS is pinned to one thread (see below).

Every timing is the best of several repeats, the contenders called in turn so that on a
shared machine they see the same load; both the wall time (``time.perf_counter``) and the
process CPU time (``time.process_time``, which does not count time the scheduler gave to
other processes) are kept. geomdl evaluates point by point in pure Python: it is timed on a
subset and scaled linearly by the number of points, and the table says so. Peers that fail
to import are skipped.
"""

from __future__ import annotations

import os

# BLAS pinned to one thread (before numpy is imported), as in benchmarks/geometry.py: every
# contender here runs on one core, and OpenBLAS's idle worker threads, which spin for a
# while after each multithreaded call, would otherwise take the second core from whichever
# contender runs next. Override with OPENBLAS_NUM_THREADS.
for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import resource  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import time  # noqa: E402
from collections.abc import Callable  # noqa: E402

import numpy as np  # noqa: E402

import casteljau  # noqa: E402
from casteljau import BezierSurface, _jit  # noqa: E402
from casteljau.algorithms import tensor  # noqa: E402
from casteljau.datasets import teapot  # noqa: E402


def best(fn: Callable[[], object], repeat: int) -> float:
    """The best wall time of ``repeat`` calls, in seconds."""
    return race([fn], repeat)[0]


def race(fns: list[Callable[[], object]], repeat: int) -> list[float]:
    """The best wall times of the functions, called in turn ``repeat`` times: on a busy
    machine every contender sees the same conditions."""
    return [wall for wall, _, _ in race_all(fns, repeat)]


def race_all(
    fns: list[Callable[[], object]], repeat: int, flush: np.ndarray | None = None
) -> list[tuple[float, float, float]]:
    """:func:`race` keeping, per function, ``(best wall time, best process CPU time,
    minor page faults per call)``. The result of each call is dropped before the next
    contender runs, so a large output's memory goes back to the allocator in between.
    With ``flush`` (an array larger than the last-level cache), that array is written
    before every call, untimed, so that no call finds its output memory in cache."""
    wall = [float("inf")] * len(fns)
    cpu = [float("inf")] * len(fns)
    faults = [0] * len(fns)
    for _ in range(repeat):
        for k, fn in enumerate(fns):
            if flush is not None:
                flush.fill(0.0)
            f0 = resource.getrusage(resource.RUSAGE_SELF).ru_minflt
            c0 = time.process_time()
            t0 = time.perf_counter()
            fn()
            t1 = time.perf_counter()
            c1 = time.process_time()
            faults[k] += resource.getrusage(resource.RUSAGE_SELF).ru_minflt - f0
            wall[k] = min(wall[k], t1 - t0)
            cpu[k] = min(cpu[k], c1 - c0)
    return [(wall[k], cpu[k], faults[k] / repeat) for k in range(len(fns))]


def race_into(buffer: np.ndarray, fn: Callable[[np.ndarray], object], repeat: int) -> list[float]:
    """:func:`race` of ``fn(buffer)`` against ``buffer.fill(1.0)``: both write the same
    preallocated memory."""
    return race([lambda: fn(buffer), lambda: buffer.fill(1.0)], repeat)


def table(title: str, rows: list[tuple[str, float, str]], reference: float) -> None:
    print(f"\n{title}")
    print(f"  {'method':<52} {'time (ms)':>11} {'ratio':>8}  note")
    for name, seconds, note in rows:
        print(f"  {name:<52} {seconds * 1e3:>11.3f} {seconds / reference:>8.2f}  {note}")
    print("  ratio = time / casteljau's time (> 1: casteljau is faster)")


def bezier_knots() -> np.ndarray:
    return np.r_[np.zeros(4), np.ones(4)]


def grid_setup(m: int) -> tuple[BezierSurface, np.ndarray, tuple[int, int, int]]:
    """The benchmark's bicubic patch, its parameters and the output shape."""
    rng = np.random.default_rng(0)
    surface = BezierSurface(rng.normal(size=(4, 4, 3)))
    return surface, np.linspace(0.0, 1.0, m), (m, m, 3)


def write_array(shape: tuple[int, ...]) -> Callable[[], np.ndarray]:
    """The floor: allocate an array of ``shape`` and write every value once."""

    def fill() -> np.ndarray:
        out = np.empty(shape)
        out.fill(1.0)
        return out

    return fill


def grid_case(m: int, repeat: int, geomdl_points: int) -> None:
    surface, u, shape = grid_setup(m)
    net = np.array(surface.control_points)
    bernstein = tensor.bernstein_rows(3, u)
    P = surface.control_points

    # steady state: every call allocates its output and drops it (numpy's allocator hands
    # back the same memory each time, to the contenders alike); first as repeated calls
    # (the block is still in the last-level cache from the call before: the output is
    # 24 MB, a server's L3 is often 32 MB), then with the caches flushed before each call
    start = time.perf_counter()
    compiled = casteljau.load_compiled_kernels()  # out of the timings, but reported
    if compiled:
        print(f"compiled kernels (numba): loaded by casteljau.load_compiled_kernels() in "
              f"{time.perf_counter() - start:.2f} s")
    else:
        print("compiled kernels (numba): off (not installed, or CASTELJAU_JIT=0): numpy only")
    mode = _jit.MODE

    def numpy_only() -> object:
        _jit.MODE = "off"
        try:
            return surface.evaluate_grid(u, u)
        finally:
            _jit.MODE = mode

    contenders: list[Callable[[], object]] = [
        lambda: surface.evaluate_grid(u, u),
        write_array(shape),
        lambda: np.ones(shape),
        lambda: tensor.evaluate_grid(P, bernstein, bernstein),
        numpy_only,
    ]
    timings = race_all(contenders, repeat)
    (ours, ours_cpu, ours_faults), (write, write_cpu, write_faults) = timings[:2]
    ones, kernel, numpy_path = timings[2][0], timings[3][0], timings[4][0]
    flush = np.zeros(max(FLUSH_BYTES, 3 * m * m * 3 * 8) // 8)
    cold = race_all(contenders, repeat, flush=flush)
    del flush
    # then kernel and fill both writing into one preallocated array (the same memory)
    kernel_out, write_out = race_into(
        np.empty(shape), lambda out: tensor.evaluate_grid(P, bernstein, bernstein, out=out), repeat
    )
    rows = [
        ("casteljau BezierSurface.evaluate_grid", ours, "single-threaded"),
        ("numpy: np.empty + fill(1.0), the output array", write, "the floor"),
        ("numpy: np.ones of that shape", ones, ""),
        ("  casteljau tensor.evaluate_grid, bases given", kernel, "no validation, no basis"),
        ("  the same with out= a preallocated array", kernel_out, "raced with the next row"),
        ("  numpy: fill that same preallocated array", write_out, ""),
    ]
    if compiled:
        rows.append(("  evaluate_grid with numpy only (BLAS)", numpy_path, "CASTELJAU_JIT=0"))
    reference = surface.evaluate_grid(u, u)
    try:
        from scipy.interpolate import BSpline, NdBSpline

        Bu = BSpline.design_matrix(u, bezier_knots(), 3).toarray()

        def scipy_design() -> np.ndarray:
            return np.einsum("ai,bj,ijd->abd", Bu, Bu, net, optimize=True)

        t_view, t_copy = race([scipy_design, lambda: np.ascontiguousarray(scipy_design())], repeat)
        view = scipy_design()
        layout = "C-contiguous" if view.flags.c_contiguous else f"strided view {view.strides}"
        rows.append(("scipy design matrices + einsum", t_view, f"returns a {layout}"))
        rows.append(("  the same, made C-contiguous (as casteljau's)", t_copy, ""))
        assert np.allclose(scipy_design(), reference, atol=1e-12)
        nd = NdBSpline((bezier_knots(), bezier_knots()), net, (3, 3))
        xi = np.stack(np.meshgrid(u, u, indexing="ij"), axis=-1).reshape(-1, 2)
        rows.append(
            ("scipy NdBSpline (all grid points)", best(lambda: nd(xi), max(1, repeat // 5)), "")
        )
    except ImportError:
        pass
    try:
        import splipy

        basis = splipy.BSplineBasis(4)
        sp = splipy.Surface(basis, basis, net.transpose(1, 0, 2).reshape(16, 3))
        assert np.allclose(sp(u, u), reference, atol=1e-12)
        rows.append(("splipy Surface(u, v)", best(lambda: sp(u, u), repeat), ""))
    except ImportError:
        pass
    gd = _geomdl_surface(net)
    if gd is not None:
        k = max(2, int(np.sqrt(geomdl_points)))
        params = [(a, b) for a in np.linspace(0, 1, k) for b in np.linspace(0, 1, k)]
        t = best(lambda: gd.evaluate_list(params), 1)
        rows.append(
            (
                "geomdl evaluate_list (scaled)",
                t * (m * m) / len(params),
                f"timed on {len(params)} points, scaled x{m * m / len(params):.0f}",
            )
        )
    table(f"bicubic patch on a {m} x {m} grid ({m * m * 3 * 8 / 1e6:.0f} MB of output)", rows, ours)
    print("  evaluate_grid / (np.empty + fill), memory reused by the allocator (target <= 1.5):")
    print(
        f"    repeated calls:             {ours / write:.2f} wall, {ours_cpu / write_cpu:.2f} CPU; "
        f"page faults per call {ours_faults:.0f} and {write_faults:.0f}"
    )
    (c_ours, c_ours_cpu, c_faults), (c_write, c_write_cpu, c_write_faults) = cold[:2]
    print(
        f"    caches flushed before each: {c_ours / c_write:.2f} wall, "
        f"{c_ours_cpu / c_write_cpu:.2f} CPU; page faults per call {c_faults:.0f} and "
        f"{c_write_faults:.0f} ({c_ours * 1e3:.3f} ms against {c_write * 1e3:.3f} ms; "
        f"np.ones {cold[2][0] * 1e3:.3f} ms, kernel alone {cold[3][0] * 1e3:.3f} ms)"
    )
    if compiled:
        c_numpy = cold[4]
        print(
            f"    numpy only (BLAS):          {numpy_path / write:.2f} wall repeated, "
            f"{c_numpy[0] / c_write:.2f} wall flushed"
        )
    print(
        f"  kernel alone / fill = {kernel / write:.2f}; "
        f"kernel with out= / fill of the same array = {kernel_out / write_out:.2f}"
    )
    print_load()


def print_load() -> None:
    load = ", ".join(f"{x:.1f}" for x in os.getloadavg())
    print(f"  load average while measuring: {load} (on {os.cpu_count()} CPUs)")


#: Bytes written between calls to push the output out of the caches (twice a 32 MB L3).
FLUSH_BYTES = 64 << 20

#: The child process of the fresh-memory comparison: glibc serves every allocation over
#: 1 MiB by a new mapping and unmaps it when freed (both spellings of the setting).
FRESH_ENV = {
    "GLIBC_TUNABLES": "glibc.malloc.mmap_threshold=1048576",
    "MALLOC_MMAP_THRESHOLD_": "1048576",
}


def grid_fresh_case(m: int, repeat: int) -> None:
    """The grid case again with every output in fresh memory (first touch included):
    run in a child process started with :data:`FRESH_ENV`."""
    if os.environ.get("GLIBC_TUNABLES") != FRESH_ENV["GLIBC_TUNABLES"]:
        env = {**os.environ, **FRESH_ENV}
        argv = [sys.executable, __file__, "--fresh-memory", str(m), str(repeat)]
        subprocess.run(argv, env=env, check=True)
        return
    casteljau.load_compiled_kernels()  # as in the parent: out of the timings
    surface, u, shape = grid_setup(m)
    timings = race_all([lambda: surface.evaluate_grid(u, u), write_array(shape)], repeat)
    (ours, ours_cpu, ours_faults), (write, write_cpu, write_faults) = timings
    print(f"\nbicubic patch on a {m} x {m} grid, every output array in fresh memory")
    print(f"  {'casteljau BezierSurface.evaluate_grid':<52} {ours * 1e3:>11.3f} ms")
    print(f"  {'numpy: np.empty + fill(1.0)':<52} {write * 1e3:>11.3f} ms")
    print(
        f"  fresh memory: evaluate_grid / (np.empty + fill) = {ours / write:.2f} wall, "
        f"{ours_cpu / write_cpu:.2f} CPU; "
        f"page faults per call {ours_faults:.0f} and {write_faults:.0f}"
    )
    if write_faults < 1:
        print("  (no page faults: this allocator reused memory anyway; not a fresh-memory run)")
    print_load()


def _geomdl_surface(net: np.ndarray):  # noqa: ANN202
    try:
        from geomdl import BSpline as GeomdlBSpline
    except ImportError:
        return None
    s = GeomdlBSpline.Surface()
    s.degree_u = s.degree_v = 3
    s.ctrlpts_size_u = s.ctrlpts_size_v = 4
    s.ctrlpts = net.reshape(16, 3).tolist()
    s.knotvector_u = s.knotvector_v = bezier_knots().tolist()
    return s


def teapot_case(m: int, repeat: int, geomdl_patches: int, geomdl_m: int) -> None:
    pot = teapot()
    g = np.linspace(0.0, 1.0, m)
    nets = pot.control_points
    npts = len(pot) * m * m

    def run_ours() -> tuple:
        return pot.evaluate_grid_with_normals(g, g)

    ours = best(run_ours, repeat)
    points, normals = run_ours()
    rows = [("casteljau BezierPatches.evaluate_grid_with_normals", ours, "limit normals at poles")]
    try:
        import splipy

        basis = splipy.BSplineBasis(4)
        surfaces = [
            splipy.Surface(basis, basis, net.transpose(1, 0, 2).reshape(16, 3)) for net in nets
        ]

        def run_splipy() -> list:
            return [(s(g, g), s.normal(g, g)) for s in surfaces]

        with np.errstate(all="ignore"):
            # raced against casteljau: the two see the same load on a shared machine
            ours_again, t = race([run_ours, run_splipy], repeat)
            ours = min(ours, ours_again)
            rows[0] = (rows[0][0], ours, rows[0][2])
            sp_normals = np.array([s.normal(g, g) for s in surfaces])
        bad = ~np.all(np.abs(sp_normals - normals) < 1e-9, axis=-1)
        rows.append(
            (
                "splipy Surface(u, v) + normal(u, v), per patch",
                t,
                f"{int(bad.sum())} normals NaN or wrong (collapsed edges)",
            )
        )
    except ImportError:
        pass
    try:
        from scipy.interpolate import BSpline, NdBSpline

        knots = bezier_knots()
        eye = BSpline(knots, np.eye(4), 3)
        B0, B1 = eye(g), eye(g, nu=1)

        def run_design() -> tuple:
            X = np.einsum("ai,bj,kijd->kabd", B0, B0, nets, optimize=True)
            Su = np.einsum("ai,bj,kijd->kabd", B1, B0, nets, optimize=True)
            Sv = np.einsum("ai,bj,kijd->kabd", B0, B1, nets, optimize=True)
            n = np.cross(Su, Sv)
            return X, n / np.linalg.norm(n, axis=-1, keepdims=True)

        with np.errstate(all="ignore"):
            rows.append(
                (
                    "scipy design matrices + einsum + np.cross",
                    best(run_design, repeat),
                    "NaN at collapsed edges",
                )
            )
        xi = np.stack(np.meshgrid(g, g, indexing="ij"), axis=-1).reshape(-1, 2)
        splines = [NdBSpline((knots, knots), net, (3, 3)) for net in nets]

        def run_nd() -> list:
            out = []
            for s in splines:
                n = np.cross(s(xi, nu=(1, 0)), s(xi, nu=(0, 1)))
                out.append((s(xi), n / np.linalg.norm(n, axis=-1, keepdims=True)))
            return out

        with np.errstate(all="ignore"):
            rows.append(
                (
                    "scipy NdBSpline, 3 calls per patch",
                    best(run_nd, max(1, repeat // 5)),
                    "NaN at collapsed edges",
                )
            )
    except ImportError:
        pass
    try:
        from geomdl import operations

        subset = [_geomdl_surface(nets[k]) for k in range(geomdl_patches)]
        gg = np.linspace(0.0, 1.0, geomdl_m)
        params = [(a, b) for a in gg for b in gg]

        def run_geomdl() -> list:
            return [(s.evaluate_list(params), operations.normal(s, params)) for s in subset]

        done = geomdl_patches * len(params)
        t = best(run_geomdl, 1) * npts / done
        rows.append(
            (
                "geomdl evaluate_list + operations.normal (scaled)",
                t,
                f"timed on {done} points, scaled x{npts / done:.0f}",
            )
        )
    except ImportError:
        pass
    table(
        f"Utah teapot: 32 bicubic patches x {m} x {m} = {npts} points with unit normals", rows, ours
    )


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--quick", action="store_true", help="small sizes, few repeats")
    parser.add_argument(
        "--fresh-memory",
        nargs=2,
        type=int,
        metavar=("M", "REPEAT"),
        help="only the grid in fresh memory (the child process of a full run)",
    )
    args = parser.parse_args(argv)
    if args.fresh_memory:
        grid_fresh_case(*args.fresh_memory)
        return 0
    threads = os.environ.get("OPENBLAS_NUM_THREADS", "default")
    print(f"numpy {np.__version__}, {os.cpu_count()} CPUs, OPENBLAS_NUM_THREADS={threads}")
    if args.quick:
        grid_case(m=100, repeat=2, geomdl_points=100)
        teapot_case(m=8, repeat=2, geomdl_patches=1, geomdl_m=4)
        grid_fresh_case(m=100, repeat=2)
    else:
        grid_case(m=1000, repeat=60, geomdl_points=10_000)
        teapot_case(m=64, repeat=30, geomdl_patches=2, geomdl_m=16)
        grid_fresh_case(m=1000, repeat=30)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
