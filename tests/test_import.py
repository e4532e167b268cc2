"""What ``import casteljau`` costs: heavy optional modules load only when used."""

from __future__ import annotations

import subprocess
import sys


def _modules_after(code: str) -> set[str]:
    out = subprocess.run(
        [sys.executable, "-c", f"{code}\nimport sys; print(' '.join(sys.modules))"],
        capture_output=True, text=True, check=True,
    )
    return set(out.stdout.split())


def test_import_loads_neither_scipy_sparse_nor_linalg_nor_numba() -> None:
    # scipy.sparse and scipy.linalg cost 0.2-0.4 s to import; numba about 0.5 s
    loaded = _modules_after("import casteljau")
    assert "casteljau" in loaded
    assert not {"scipy.sparse", "scipy.linalg", "numba"} & loaded


def test_sparse_bases_still_work_after_a_lazy_import() -> None:
    # a B-spline surface with more than DENSE_LIMIT = 64 control points a row takes
    # sparse bases (scipy.sparse imported at that call) and checks for them afterwards
    code = (
        "import numpy as np, casteljau as cj\n"
        "from casteljau.algorithms import tensor\n"
        "s = cj.BSplineSurface(np.random.default_rng(0).normal(size=(80, 80, 3)),\n"
        "    cj.knots.clamped(80, 3), cj.knots.clamped(80, 3), 3, 3)\n"
        "u = np.linspace(0, 1, 7)\n"
        "B = s._matrix(0, u, 0)\n"
        "assert tensor.issparse(B), type(B)\n"
        "G = s.evaluate_grid(u, u)\n"
        "P = s.evaluate(u[:, None], u[None, :])\n"
        "assert np.allclose(G, P, rtol=0, atol=1e-12)\n"
        "n = s.normal(u[:, None], u[None, :])\n"
        "assert np.allclose(np.linalg.norm(n, axis=-1), 1.0)\n"
        "fit = cj.interpolate.interpolate(np.random.default_rng(1).random((30, 3)), degree=3)\n"
    )
    assert "scipy.sparse" in _modules_after(code)
