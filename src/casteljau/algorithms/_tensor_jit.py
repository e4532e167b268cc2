r"""The large product of :func:`casteljau.algorithms.tensor.evaluate_grid`, compiled.

``out[b] = A @ W[b]`` with ``A (m, 4)`` and ``W (nb, 4, w)``: the last step of a surface of
degree at most 3 in :math:`u` on a grid, where the output (``nb * m * w`` values) is large and
the inner dimension is tiny. BLAS is not built for an inner dimension of 4: it packs its
operands and, with only 4 multiply-adds per output value, spends on that about as long as
on the arithmetic (``benchmarks/surfaces.py``: 1.7-2x the time of writing the output).
This kernel writes each output value once, from registers: eight rows of ``A`` at a time,
so that every value of ``W`` loaded from cache serves eight outputs, and the loop over a row
vectorizes (AVX-512 or AVX2, whatever the machine has: numba compiles for the host).

Rounding: each value is ``a0 w0 + a1 w1 + a2 w2 + a3 w3`` evaluated left to right, fused
multiply-adds allowed (as BLAS does). :func:`bezier_grid` puts the Bernstein bases and the
small contraction in the same call. Imported only where numba is installed and enabled
(:mod:`casteljau._jit`).
"""

from __future__ import annotations

import numpy as np
from numpy.typing import NDArray

from .._jit import njit

FloatArray = NDArray[np.float64]


@njit(fastmath={"contract"})
def grid_rows4(A: FloatArray, W: FloatArray, out: FloatArray) -> None:
    """``out[b] = A @ W[b]`` for ``A (m, 4)``, ``W (nb, 4, w)``, ``out (nb, m, w)``, all
    C-contiguous float64."""
    nb, m, w = out.shape
    for b in range(nb):
        W0 = W[b, 0]
        W1 = W[b, 1]
        W2 = W[b, 2]
        W3 = W[b, 3]
        ob = out[b]
        # eight rows at a time, one from each eighth of the output: eight write streams
        # megabytes apart rather than adjacent rows (24 KB apart on a 1000 x 1000 x 3
        # grid), which measured 10-25 % faster
        S = m // 8
        for i in range(S):
            o0 = ob[i]
            o1 = ob[i + S]
            o2 = ob[i + 2 * S]
            o3 = ob[i + 3 * S]
            o4 = ob[i + 4 * S]
            o5 = ob[i + 5 * S]
            o6 = ob[i + 6 * S]
            o7 = ob[i + 7 * S]
            a00, a01, a02, a03 = A[i, 0], A[i, 1], A[i, 2], A[i, 3]
            k = i + S
            a10, a11, a12, a13 = A[k, 0], A[k, 1], A[k, 2], A[k, 3]
            k += S
            a20, a21, a22, a23 = A[k, 0], A[k, 1], A[k, 2], A[k, 3]
            k += S
            a30, a31, a32, a33 = A[k, 0], A[k, 1], A[k, 2], A[k, 3]
            k += S
            a40, a41, a42, a43 = A[k, 0], A[k, 1], A[k, 2], A[k, 3]
            k += S
            a50, a51, a52, a53 = A[k, 0], A[k, 1], A[k, 2], A[k, 3]
            k += S
            a60, a61, a62, a63 = A[k, 0], A[k, 1], A[k, 2], A[k, 3]
            k += S
            a70, a71, a72, a73 = A[k, 0], A[k, 1], A[k, 2], A[k, 3]
            for j in range(w):
                x0 = W0[j]
                x1 = W1[j]
                x2 = W2[j]
                x3 = W3[j]
                o0[j] = a00 * x0 + a01 * x1 + a02 * x2 + a03 * x3
                o1[j] = a10 * x0 + a11 * x1 + a12 * x2 + a13 * x3
                o2[j] = a20 * x0 + a21 * x1 + a22 * x2 + a23 * x3
                o3[j] = a30 * x0 + a31 * x1 + a32 * x2 + a33 * x3
                o4[j] = a40 * x0 + a41 * x1 + a42 * x2 + a43 * x3
                o5[j] = a50 * x0 + a51 * x1 + a52 * x2 + a53 * x3
                o6[j] = a60 * x0 + a61 * x1 + a62 * x2 + a63 * x3
                o7[j] = a70 * x0 + a71 * x1 + a72 * x2 + a73 * x3
        i = 8 * S
        while i < m:
            o0 = ob[i]
            a00, a01, a02, a03 = A[i, 0], A[i, 1], A[i, 2], A[i, 3]
            for j in range(w):
                o0[j] = a00 * W0[j] + a01 * W1[j] + a02 * W2[j] + a03 * W3[j]
            i += 1


@njit
def _bernstein3(t: FloatArray, n: int, out: FloatArray) -> bool:
    """``out[:, :n]`` = the Bernstein basis of degree ``n - 1 <= 3`` at ``t``, the rest of
    the 4 columns zero: the products of :func:`casteljau.algorithms.bernstein._basis_block`
    for degrees <= 3, in the same order (the same values, bit for bit). Returns whether
    every ``t`` is finite."""
    finite = True
    for i in range(t.shape[0]):
        x = t[i]
        finite = finite and np.isfinite(x)
        s = 1.0 - x
        for k in range(4):
            out[i, k] = 0.0
        if n == 1:
            out[i, 0] = 1.0
        elif n == 2:
            out[i, 0] = s
            out[i, 1] = x
        elif n == 3:
            out[i, 0] = s * s
            out[i, 1] = (s * x) * 2.0
            out[i, 2] = x * x
        else:
            ss = s * s
            tt = x * x
            out[i, 0] = ss * s
            out[i, 1] = (ss * x) * 3.0
            out[i, 2] = (s * tt) * 3.0
            out[i, 3] = tt * x
    return finite


@njit(fastmath={"contract"})
def _contract_v(P: FloatArray, Bv: FloatArray, W: FloatArray) -> None:
    """``W[b, i, c * dim + d] = sum_j Bv[c, j] P[b, i, j, d]`` for ``P (nb, n_u, n_v, dim)``
    with ``n_u, n_v <= 4``, into ``W (nb, 4, m_v * dim)``, the rows ``i >= n_u`` zero: the
    small contraction over :math:`v`, each value one sum of four products (the missing
    control points zero), left to right. Three coordinates, the common case, get a loop
    whose coordinates are known when compiling."""
    nb, n_u, n_v, dim = P.shape
    mv = Bv.shape[0]
    Q = np.zeros((4, dim))
    for b in range(nb):
        for i in range(4):
            Q[:] = 0.0
            if i < n_u:
                for j in range(n_v):
                    for d in range(dim):
                        Q[j, d] = P[b, i, j, d]
            Wi = W[b, i]
            if dim == 3:
                q00, q01, q02 = Q[0, 0], Q[0, 1], Q[0, 2]
                q10, q11, q12 = Q[1, 0], Q[1, 1], Q[1, 2]
                q20, q21, q22 = Q[2, 0], Q[2, 1], Q[2, 2]
                q30, q31, q32 = Q[3, 0], Q[3, 1], Q[3, 2]
                for c in range(mv):
                    b0, b1, b2, b3 = Bv[c, 0], Bv[c, 1], Bv[c, 2], Bv[c, 3]
                    Wi[3 * c] = b0 * q00 + b1 * q10 + b2 * q20 + b3 * q30
                    Wi[3 * c + 1] = b0 * q01 + b1 * q11 + b2 * q21 + b3 * q31
                    Wi[3 * c + 2] = b0 * q02 + b1 * q12 + b2 * q22 + b3 * q32
            else:
                for c in range(mv):
                    b0, b1, b2, b3 = Bv[c, 0], Bv[c, 1], Bv[c, 2], Bv[c, 3]
                    k = c * dim
                    for d in range(dim):
                        Wi[k + d] = b0 * Q[0, d] + b1 * Q[1, d] + b2 * Q[2, d] + b3 * Q[3, d]


@njit(fastmath={"contract"})
def bezier_grid(P: FloatArray, u: FloatArray, v: FloatArray, out: FloatArray) -> bool:
    """Bezier patches ``P (nb, n_u, n_v, dim)`` of degrees ``<= 3`` on the grid ``u x v``,
    into ``out (nb, m_u, m_v * dim)``, in one call: the two Bernstein bases, the small
    contraction over :math:`v` (:func:`_contract_v`) and the large product
    :func:`grid_rows4`. Returns ``False``, writing nothing to ``out``, where a parameter
    is not finite (the caller raises the error)."""
    nb, n_u, n_v, dim = P.shape
    Bu = np.empty((u.shape[0], 4))
    Bv = np.empty((v.shape[0], 4))
    if not (_bernstein3(u, n_u, Bu) and _bernstein3(v, n_v, Bv)):
        return False
    W = np.empty((nb, 4, v.shape[0] * dim))
    _contract_v(P, Bv, W)
    grid_rows4(Bu, W, out)
    return True


def warm() -> None:
    """Compile (or load from numba's cache) the kernels for the argument types the library
    passes (C-contiguous float64 arrays), by one small call each."""
    A = np.zeros((9, 4))
    W = np.zeros((1, 4, 6))
    grid_rows4(A, W, np.empty((1, 9, 6)))
    P = np.zeros((1, 4, 4, 3))
    bezier_grid(P, np.zeros(9), np.zeros(2), np.empty((1, 9, 6)))
    P.setflags(write=False)  # the nets the surfaces store are read-only: another signature
    bezier_grid(P, np.zeros(9), np.zeros(2), np.empty((1, 9, 6)))
