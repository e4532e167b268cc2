r"""The planar arc-length rule of :class:`casteljau.geometry.arclength._Planar`, compiled.

One curve at a time, in one pass and without temporaries: the closed-form roots of the
complex hodograph, the graded pieces, the Gauss-Kronrod (7, 15) rule on the factored
speed, and the same acceptance test, with the rejected pieces halved depth first. The
numpy class is the reference: this kernel takes the same decisions (the pieces, the
estimates and the acceptance are computed by the same formulas in the same order), so
the two agree to rounding; ``tests/test_jit.py`` checks that, and both are checked
against mpmath. Imported only where numba is installed and enabled
(:mod:`casteljau._jit`).
"""

from __future__ import annotations

import cmath
import math
import sys

import numpy as np
from numpy.typing import NDArray

from .._jit import njit

FloatArray = NDArray[np.float64]

#: piece records in the depth-first refinement (its depth is at most MAX_DEPTH + 1)
_STACK = 256


@njit
def _rho(a: float, b: float, c: float, hh: float) -> float:
    """Bernstein-ellipse parameter of ``a + i b`` for ``[c - hh, c + hh]`` (scalar
    twin of ``arclength._rho``)."""
    b2 = b * b
    far = a - c
    near = far - hh
    far = far + hh
    far = math.sqrt(far * far + b2)
    near = math.sqrt(near * near + b2)
    s = (far + near) / (2.0 * hh)
    q = s * s - 1.0
    if q < 0.0:
        q = 0.0
    r = s + math.sqrt(q)
    if math.isnan(r):
        return math.inf
    return r


@njit(fastmath={"contract", "reassoc", "nsz", "arcp"})
def _rule(
    x: float,
    h: float,
    fa0: float,
    fb0: float,
    fs0: float,
    fa1: float,
    fb1: float,
    fs1: float,
    lead: float,
    y: FloatArray,
    wk: FloatArray,
    wg: FloatArray,
    res: FloatArray,
) -> None:
    """Kronrod integral and Gauss-Kronrod difference of the factored speed on
    ``[x - h, x + h]``, into ``res[0]``, ``res[1]``: one piece, for the refinement
    (:func:`_rules` is the same rule on all the first pieces of a curve, written to
    vectorize; calling it for single pieces measured 10-20 % slower overall)."""
    k = 0.0
    g = 0.0
    h0 = h * fs0
    c0 = (x - fa0) * fs0
    h1 = h * fs1
    c1 = (x - fa1) * fs1
    for i in range(y.shape[0]):
        t0 = y[i] * h0 + c0
        t1 = y[i] * h1 + c1
        v = math.sqrt((t0 * t0 + fb0) * (t1 * t1 + fb1))
        k += wk[i] * v
        g += wg[i] * v
    width = 2.0 * h * lead
    res[0] = k * width
    res[1] = abs(k - g) * width


@njit(fastmath={"contract", "reassoc", "nsz", "arcp"})
def _rules(
    count: int,
    pc: FloatArray,
    ph: FloatArray,
    fa0: float,
    fb0: float,
    fs0: float,
    fa1: float,
    fb1: float,
    fs1: float,
    lead: float,
    y: FloatArray,
    wk: FloatArray,
    wg: FloatArray,
    vals: FloatArray,
    pk: FloatArray,
    pd: FloatArray,
) -> float:
    """:func:`_rule` on the ``count`` pieces ``pc, ph`` at once (one loop over all their
    nodes, which vectorizes); the Kronrod integrals into ``pk``, the differences into
    ``pd``; returns their sum."""
    nodes = y.shape[0]
    for q in range(count):
        h0 = ph[q] * fs0
        c0 = (pc[q] - fa0) * fs0
        h1 = ph[q] * fs1
        c1 = (pc[q] - fa1) * fs1
        base = q * nodes
        for i in range(nodes):
            t0 = y[i] * h0 + c0
            t1 = y[i] * h1 + c1
            vals[base + i] = (t0 * t0 + fb0) * (t1 * t1 + fb1)
    total_nodes = count * nodes
    for i in range(total_nodes):
        vals[i] = math.sqrt(vals[i])
    total = 0.0
    for q in range(count):
        base = q * nodes
        k = 0.0
        g = 0.0
        for i in range(nodes):
            k += wk[i] * vals[base + i]
            g += wg[i] * vals[base + i]
        width = 2.0 * ph[q] * lead
        pk[q] = k * width
        pd[q] = abs(k - g) * width
        total += pk[q]
    return total


@njit
def planar_lengths(
    S: FloatArray,
    A: FloatArray,
    B: FloatArray,
    tol: float,
    y: FloatArray,
    wk: FloatArray,
    wg: FloatArray,
    grades: FloatArray,
    ratio: float,
    levels_max: int,
    near_rho: float,
    safety: float,
    far_root: float,
    max_depth: int,
    out: FloatArray,
) -> None:
    """``out[i]`` = the integral of the speed of planar segment ``S[i]`` (shape
    ``(N, p + 1, dim)``, ``p <= 3``, ``dim <= 2``) over ``[A[i], B[i]]``, ``A <= B``."""
    N = S.shape[0]
    p = S.shape[1] - 1
    dim = S.shape[2]
    res = np.empty(2)
    # initial pieces: four groups of at most levels_max + 1
    cap = 4 * (levels_max + 1)
    pc = np.empty(cap)
    ph = np.empty(cap)
    pk = np.empty(cap)
    pd = np.empty(cap)
    sx = np.empty(_STACK)
    sh = np.empty(_STACK)
    sg = np.empty(_STACK, dtype=np.int64)
    log_ratio = math.log(ratio)
    ra = np.empty(2)
    vals = np.empty(cap * y.shape[0])
    rb = np.empty(2)
    for n in range(N):
        # ---- the hodograph as a complex polynomial A0 + A1 x + A2 x^2
        z0 = 0j
        z1 = 0j
        z2 = 0j
        for j in range(p):
            re = p * (S[n, j + 1, 0] - S[n, j, 0])
            im = 0.0
            if dim > 1:
                im = p * (S[n, j + 1, 1] - S[n, j, 1])
            if j == 0:
                z0 = complex(re, im)
            elif j == 1:
                z1 = complex(re, im)
            else:
                z2 = complex(re, im)
        if p == 3:
            A0 = z0
            A1 = 2.0 * (z1 - z0)
            A2 = z0 - 2.0 * z1 + z2
        elif p == 2:
            A0 = z0
            A1 = z1 - z0
            A2 = 0j
        else:
            A0 = z0
            A1 = 0j
            A2 = 0j
        disc = cmath.sqrt(A1 * A1 - 4.0 * A2 * A0)
        if not (A1.conjugate() * disc).real >= 0.0:
            disc = -disc
        half = -0.5 * (A1 + disc)
        if A2 != 0:
            r1 = half / A2
        else:
            r1 = complex(math.inf, math.inf)
        if half != 0:
            r2 = A0 / half
        else:
            r2 = r1
        # ---- the factored speed |lead| prod_k sqrt((x - fa_k)^2 s_k + fb_k)
        quadratic = A2 != 0 and cmath.isfinite(half / A2)
        linear = (not quadratic) and A1 != 0
        if quadratic:
            lead = abs(A2)
            root1 = r1
            root2 = r2
        elif linear:
            lead = abs(A1)
            root1 = -A0 / A1
            root2 = 0j
        else:
            lead = abs(A0)
            root1 = 0j
            root2 = 0j
        if quadratic or linear:
            fa0 = root1.real
            fb0 = root1.imag * root1.imag
            fs0 = 1.0
        else:
            fa0 = 0.0
            fb0 = 1.0
            fs0 = 0.0
        if quadratic:
            fa1 = root2.real
            fb1 = root2.imag * root2.imag
            fs1 = 1.0
        else:
            fa1 = 0.0
            fb1 = 1.0
            fs1 = 0.0
        # ---- the branch points, by real part
        if not cmath.isfinite(r1):
            r1 = complex(far_root, 0.0)
        if not cmath.isfinite(r2):
            r2 = complex(far_root, 0.0)
        if r1.real <= r2.real:
            ra[0], rb[0], ra[1], rb[1] = r1.real, abs(r1.imag), r2.real, abs(r2.imag)
        else:
            ra[0], rb[0], ra[1], rb[1] = r2.real, abs(r2.imag), r1.real, abs(r1.imag)
        # ---- the graded pieces of [lo, hi]
        lo = A[n]
        hi = B[n]
        c = 0.5 * (lo + hi)
        hh = 0.5 * (hi - lo)
        near0 = _rho(ra[0], rb[0], c, hh) < near_rho
        near1 = _rho(ra[1], rb[1], c, hh) < near_rho
        if near0 and near1:
            m = min(max(0.5 * (ra[0] + ra[1]), lo), hi)
        elif near0 or not near1:
            m = hi
        else:
            m = lo
        count = 0
        for k in range(2):
            rlo = lo if k == 0 else m
            rhi = m if k == 0 else hi
            near = near0 if k == 0 else near1
            if near:
                ak = min(max(ra[k], rlo), rhi)
                bk = max(rb[k], 1e-12 * (hi - lo))
            else:
                ak = rlo
                bk = math.inf
            for side in range(2):
                sign = 1.0 if side == 1 else -1.0
                dmax = rhi - ak if side == 1 else ak - rlo
                if not dmax > 0.0:
                    continue
                levels = 0
                if dmax > bk:
                    lv = math.ceil(math.log(dmax / bk) * (1.0 / log_ratio))
                    levels = int(min(lv, levels_max))
                for j in range(levels + 1):
                    d0 = 0.0 if j == 0 else bk * grades[j]
                    d1 = min(bk * grades[j + 1], dmax)
                    pc[count] = ak + (0.5 * sign) * (d0 + d1)
                    ph[count] = 0.5 * (d1 - d0)
                    count += 1
        # ---- the rule on every piece, then the acceptance test
        total = _rules(count, pc, ph, fa0, fb0, fs0, fa1, fb1, fs1, lead, y, wk, wg, vals, pk, pd)
        H = hi - lo
        share = tol * abs(total) / H if H > 0 else 0.0
        total = 0.0
        for q in range(count):
            top = 1
            sx[0] = pc[q]
            sh[0] = ph[q]
            sg[0] = 0
            kq = pk[q]
            dq = pd[q]
            while top > 0:
                top -= 1
                x = sx[top]
                h = sh[top]
                g = sg[top]
                if g > 0:
                    _rule(x, h, fa0, fb0, fs0, fa1, fb1, fs1, lead, y, wk, wg, res)
                    kq = res[0]
                    dq = res[1]
                allowed = share * (2.0 * h)
                bad = safety * dq > allowed
                if bad:
                    rho = min(_rho(ra[0], rb[0], x, h), _rho(ra[1], rb[1], x, h))
                    rho = min(rho, 1e3)
                    rho2 = rho * rho
                    rho4 = rho2 * rho2
                    bad = safety * dq / (rho4 * rho4) > allowed
                if not bad or g == max_depth or top + 2 > _STACK:
                    total += kq
                    continue
                h2 = 0.5 * h
                sx[top] = x + h2
                sh[top] = h2
                sg[top] = g + 1
                sx[top + 1] = x - h2
                sh[top + 1] = h2
                sg[top + 1] = g + 1
                top += 2
        out[n] = total


def warm() -> None:
    """Compile (or load from numba's cache) :func:`planar_lengths` for the argument types
    the library passes, by one call through its own call site."""
    from . import arclength

    S = np.array([[[0.0, 0.0], [1.0, 1.0], [0.0, 1.0], [1.0, 0.0]]])
    arclength._planar_compiled(sys.modules[__name__], S, np.zeros(1), np.ones(1), 1e-12,
                               np.empty(1))
