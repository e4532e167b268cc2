"""Test-session setup shared by every test file: environment only.

PyOpenGL chooses its platform (GLX, EGL, ...) when ``OpenGL.GL`` is first imported, and
Mesa's EGL chooses its platform when the first display is opened. The GL tests create a
headless compatibility context through EGL on Mesa's surfaceless platform
(``casteljau.gl._context``), so both variables must be set before any test module imports
PyOpenGL; ``setdefault`` keeps a value the caller set on purpose.

``CASTELJAU_JIT=1``: where numba is installed, every call takes the compiled kernels, so
that the whole suite checks them against its oracles (a library user gets them for large
calls or after ``casteljau.load_compiled_kernels()``; see ``casteljau._jit``). The numpy
path is checked by ``test_jit.py`` and ``test_grid_speed_path.py`` in the same run, and
``CASTELJAU_JIT=0 uv run pytest`` runs the whole suite on numpy only.

Hypothesis runs derandomized by default (profile ``ci``): the same examples every run, so a
red run is reproducible and CI does not fail at random on an example no change caused.
``HYPOTHESIS_PROFILE=explore uv run pytest`` draws new random examples (do that when
changing a property test or the code it covers, and fix what it finds).
"""

from __future__ import annotations

import os

os.environ.setdefault("PYOPENGL_PLATFORM", "egl")
os.environ.setdefault("EGL_PLATFORM", "surfaceless")
os.environ.setdefault("CASTELJAU_JIT", "1")

from hypothesis import settings  # noqa: E402

settings.register_profile("ci", derandomize=True)
settings.register_profile("explore", derandomize=False)
settings.load_profile(os.environ.get("HYPOTHESIS_PROFILE", "ci"))
