"""Optional compiled kernels: numba, where it is installed (``pip install casteljau[fast]``).

A few loops are bound by the work numpy does *per element per operation* (a temporary
array for every step of a formula) rather than by the arithmetic: the planar arc-length
rule (:mod:`casteljau.geometry._arclength_jit`) and the large grid product of a surface
(:mod:`casteljau.algorithms._tensor_jit`). For those, casteljau carries a numba version
beside the numpy one. The numpy version is the reference and the fallback: it is what
runs without numba, and the tests check that both give the same results (and check both
against independent oracles).

Set the environment variable ``CASTELJAU_JIT=0`` to use numpy only (read at import).
The kernels are compiled on first use and cached on disk by numba (``cache=True``), so
the cost of compiling (a second or two per kernel) is paid once per installation.
"""

from __future__ import annotations

import importlib
import importlib.util
import os
from collections.abc import Callable
from types import ModuleType
from typing import Any, TypeVar

__all__ = ["available", "enabled", "load", "njit"]

F = TypeVar("F", bound=Callable[..., Any])

#: False where ``CASTELJAU_JIT`` is ``0``, ``false``, ``no`` or ``off``; tests switch it
ENABLED = os.environ.get("CASTELJAU_JIT", "1").strip().lower() not in ("0", "false", "no", "off")

_AVAILABLE: bool | None = None


def available() -> bool:
    """Whether numba can be imported (checked once, without importing it)."""
    global _AVAILABLE
    if _AVAILABLE is None:
        _AVAILABLE = importlib.util.find_spec("numba") is not None
    return _AVAILABLE


def enabled() -> bool:
    """Whether the compiled kernels are used: numba is installed and not switched off."""
    return ENABLED and available()


def load(module: str) -> ModuleType | None:
    """The kernel module ``module`` (absolute name), imported on first use, or ``None``
    where the compiled kernels are not :func:`enabled`."""
    if not enabled():
        return None
    return importlib.import_module(module)


def njit(fn: F | None = None, **options: Any) -> Any:
    """``numba.njit`` with casteljau's defaults: cached on disk, and IEEE arithmetic
    (``error_model="numpy"``: a division by zero gives inf or NaN as in numpy, instead
    of raising). Where numba is not installed, the function is returned as it is (plain
    Python, never called by the library, since :func:`load` then returns ``None``): the
    kernel modules stay importable, for doctest collection and for reading."""
    if not available():
        return (lambda f: f) if fn is None else fn
    import numba

    settings: dict[str, Any] = {"cache": True, "error_model": "numpy", "nogil": True}
    settings.update(options)
    if fn is None:
        return numba.njit(**settings)
    return numba.njit(**settings)(fn)
