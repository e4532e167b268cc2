"""Optional compiled kernels: numba, where it is installed (``pip install casteljau[fast]``).

A few loops are bound by the work numpy does *per element per operation* (a temporary
array for every step of a formula) rather than by the arithmetic: the planar arc-length
rule (:mod:`casteljau.geometry._arclength_jit`) and the large grid product of a surface
(:mod:`casteljau.algorithms._tensor_jit`). For those, casteljau carries a numba version
beside the numpy one. The numpy version is the reference and the fallback: it is what
runs without numba, and the tests check that both give the same results (and check both
against independent oracles).

Compiled code has a start-up cost: importing numba takes about 0.4 s, and loading a
kernel from numba's on-disk cache about 0.3 s more (compiling it, the first time after an
install or upgrade, a few seconds). So a process does not pay it unasked:

* :func:`load_compiled_kernels` (``casteljau.load_compiled_kernels()``) loads them all;
  from then on every call that has a compiled kernel uses it, whatever its size;
* until then a call takes its compiled kernel only where it is already loaded, or where
  the call is big enough that numpy would take longer than loading the kernel (the
  ``threshold`` a call site passes to :func:`kernels`; the grid kernel has none: a grid
  is milliseconds, so it waits for :func:`load_compiled_kernels`);
* the environment variable ``CASTELJAU_JIT`` (read at import) overrides: ``0`` (or
  ``off``) never uses them, ``1`` (or ``on``) uses them for every call, loading on
  first use; the default is ``auto``, the rules above.
"""

from __future__ import annotations

import importlib
import importlib.util
import os
from collections.abc import Callable
from types import ModuleType
from typing import Any, TypeVar

__all__ = ["MODULES", "available", "enabled", "kernels", "load_compiled_kernels", "njit"]

F = TypeVar("F", bound=Callable[..., Any])

#: every kernel module, by absolute name; each has a ``warm()`` that compiles (or loads)
#: its kernels for the argument types the library passes
MODULES = ("casteljau.geometry._arclength_jit", "casteljau.algorithms._tensor_jit")


def _mode(value: str) -> str:
    value = value.strip().lower()
    if value in ("0", "false", "no", "off"):
        return "off"
    if value in ("1", "true", "yes", "on"):
        return "on"
    return "auto"


#: "off", "on" or "auto" (see the module docstring); tests switch it
MODE = _mode(os.environ.get("CASTELJAU_JIT", "auto"))

_AVAILABLE: bool | None = None
_LOADED: dict[str, ModuleType] = {}


def available() -> bool:
    """Whether numba can be imported (checked once, without importing it)."""
    global _AVAILABLE
    if _AVAILABLE is None:
        _AVAILABLE = importlib.util.find_spec("numba") is not None
    return _AVAILABLE


def enabled() -> bool:
    """Whether compiled kernels may be used: numba is installed and ``MODE`` is not off."""
    return MODE != "off" and available()


def _load(module: str) -> ModuleType:
    found = _LOADED.get(module)
    if found is None:
        found = importlib.import_module(module)
        found.warm()
        _LOADED[module] = found
    return found


def kernels(module: str, work: float = 0.0, threshold: float | None = None) -> ModuleType | None:
    """The kernel module ``module`` for a call of size ``work``, or ``None`` for numpy.

    Loaded modules are used for every call; an unloaded one is loaded (compiled on first
    use, then from numba's cache) where ``MODE`` is ``"on"``, or where ``MODE`` is
    ``"auto"`` and ``work >= threshold`` (``threshold=None``: never on its own)."""
    if not enabled():
        return None
    found = _LOADED.get(module)
    if found is not None:
        return found
    if MODE == "on" or (threshold is not None and work >= threshold):
        return _load(module)
    return None


def load_compiled_kernels() -> bool:
    """Load (and, the first time after an install, compile) every compiled kernel, so
    that every later call uses them. Returns whether they are in use: ``False`` where
    numba is not installed or ``CASTELJAU_JIT=0``.

    Costs about 0.7 s with numba's cache warm (most of it importing numba), a few seconds
    the first time. Worth it for a process that computes many arc lengths or large
    surface grids; see ``benchmarks/geometry.py`` and ``benchmarks/surfaces.py``.
    """
    if not enabled():
        return False
    for module in MODULES:
        _load(module)
    return True


def njit(fn: F | None = None, **options: Any) -> Any:
    """``numba.njit`` with casteljau's defaults: cached on disk, IEEE arithmetic
    (``error_model="numpy"``: a division by zero gives inf or NaN as in numpy, instead
    of raising), and the GIL released. Where numba is not installed, the function is
    returned as it is (plain Python, never called by the library, since :func:`kernels`
    then returns ``None``): the kernel modules stay importable, for doctest collection
    and for reading."""
    if not available():
        return (lambda f: f) if fn is None else fn
    import numba

    settings: dict[str, Any] = {"cache": True, "error_model": "numpy", "nogil": True}
    settings.update(options)
    if fn is None:
        return numba.njit(**settings)
    return numba.njit(**settings)(fn)
