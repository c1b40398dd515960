"""Verified transmission zeros of one SISO channel of a state-space model.

Derivation: paper/model.md §10 (the paper's Eqs. 11-12; Figs. 4, 8 and 12).

:func:`siso_zeros` takes ``A, b, c, d`` of ``G(s) = c (sI - A)^-1 b + d`` (time in seconds)
and returns :class:`ChannelZeros`: the finite zeros of the Rosenbrock pencil, each checked
by two independent tests, with spurious pencil eigenvalues dropped and counted.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from .matrix_checks import real_array, square_matrix

__all__ = ["ChannelZeros", "siso_zeros", "output_zeros"]

_EPS = np.finfo(float).eps


@dataclass(frozen=True)
class ChannelZeros:
    """Transmission zeros of a SISO channel and how well they were verified.

    Attributes
    ----------
    zeros : ndarray of complex, shape (k,)
        Finite zeros [1/s] from the Rosenbrock pencil, sorted by real then
        imaginary part, spurious ones already dropped.
    verified : ndarray of bool, shape (k,)
        True where the zero passed both independent checks: the transfer
        function vanishes there (``residual <= verify_tol``) and the
        zero-dynamics eigenvalues contain it (``cross_check_error <=
        match_rtol``).
    residual : ndarray, shape (k,)
        ``(|G(z)| + e(z)) / (max |G(z + h e^{i theta})| - e)`` over four points
        on a small circle of radius ``h = 1e-3 max(|z|, s_floor)``, with ``e``
        the rounding level of each evaluation of ``G`` [-]: about ``1e3``
        times the relative error of ``z`` at a true simple zero, about 1 or
        more (inf when ``G`` is pure rounding noise there) at a spurious one.
        ``s_floor = 1e-3 ||A||_F / sqrt(n)`` [1/s].
    cross_check_error : ndarray, shape (k,)
        Distance to the nearest zero-dynamics eigenvalue relative to
        ``max(|z|, s_floor)`` [-].
    relative_degree : int or None
        Relative degree ``r`` of the (reduced) channel; ``None`` when its
        transfer function is identically zero.
    n_dropped : int
        Number of pencil eigenvalues rejected as spurious (unverified and
        either absurdly large or in excess of the ``n - r`` finite zeros a
        SISO system of relative degree ``r`` has).
    dropped : ndarray of complex
        The rejected values [1/s], for inspection.
    n_removed_states : int
        States removed by the reduction to the controllable and observable
        part (0 when ``minimal=False``).
    """

    zeros: np.ndarray
    verified: np.ndarray
    residual: np.ndarray
    cross_check_error: np.ndarray
    relative_degree: int | None
    n_dropped: int
    dropped: np.ndarray
    n_removed_states: int


def _krylov_basis(A, v, tol):
    """Orthonormal basis of span{v, A v, A^2 v, ...} (Arnoldi, reorthogonalised).

    The Krylov space stops growing when the new direction is below
    ``tol * ||A||_F``, which is the single-input controllability staircase.
    """
    n = A.shape[0]
    v_norm = np.linalg.norm(v)
    if v_norm == 0.0:
        return np.zeros((n, 0))
    Qb = np.zeros((n, n))
    Qb[:, 0] = v / v_norm
    a_norm = np.linalg.norm(A, "fro")
    k = 1
    while k < n:
        w = A @ Qb[:, k - 1]
        for _ in range(2):  # twice is enough (Kahan-Parlett)
            w -= Qb[:, :k] @ (Qb[:, :k].T @ w)
        h = np.linalg.norm(w)
        if h <= tol * a_norm:
            break
        Qb[:, k] = w / h
        k += 1
    return Qb[:, :k]


def _controllable_part(A, b):
    """``(V, V^T A V, V^T b)``: the input's Krylov basis ``V`` and the controllable part."""
    V = _krylov_basis(A, b, A.shape[0] ** 2 * _EPS)
    return V, V.T @ A @ V, V.T @ b


def _minimal_siso(controllable, c, n_full):
    """The controllable and observable part ``(A, b, c)``: the observable part of ``controllable``
    (:func:`_controllable_part` of a system of ``n_full`` states) seen through ``c``."""
    tol = n_full ** 2 * _EPS
    V, A, b = controllable
    c = c @ V
    if A.shape[0]:
        W = _krylov_basis(A.T, c, tol)
        A, b, c = W.T @ A @ W, W.T @ b, c @ W
    return A, b, c


def _markov_relative_degree(A, b, c, d):
    """Relative degree and ``c A^(r-1) b`` (``d`` when ``r = 0``); r is None if G = 0.

    ``c A^k b`` counts as zero below ``100 (n+1) eps ||c|| ||A||_F ||A^(k-1) b||``
    (``||c|| ||b||`` for ``k = 0``), the rounding level of the last product.
    Meant for a balanced ``A``; ``||c|| ||A||^k ||b||`` would be far too
    pessimistic for companion-like realisations.
    """
    if d != 0.0:
        return 0, d
    n = A.shape[0]
    tol = 100 * (n + 1) * _EPS
    a_norm, c_norm = np.linalg.norm(A, "fro"), np.linalg.norm(c)
    v = b.copy()
    yardstick = c_norm * np.linalg.norm(b)
    for k in range(n):
        markov = c @ v
        if abs(markov) > tol * yardstick:
            return k + 1, markov
        yardstick = c_norm * a_norm * np.linalg.norm(v)
        v = A @ v
    return None, 0.0


def _balance_input(A, b):
    """Diagonal similarity (powers of 2, exact) evening out row and column norms: ``(A, b, scale)``
    balanced (an output ``c`` becomes ``c * scale``)."""
    _, (scale, _) = sla.matrix_balance(A, permute=False, separate=True)
    return A * (scale[None, :] / scale[:, None]), b / scale, scale


def _zero_dynamics(A, b, c, d, r, markov):
    """Zeros as eigenvalues of the zero dynamics (independent of the pencil).

    For ``r = 0`` they are ``eig(A - b c / d)``.  For ``r >= 1``, ``Abar = A -
    b (c A^r) / (c A^(r-1) b)`` leaves ``ker [c; cA; ...; cA^(r-1)]``
    invariant and its restriction there has exactly the ``n - r`` zeros as
    eigenvalues (the quotient carries ``r`` eigenvalues at 0, discarded here).
    """
    n = A.shape[0]
    if r == 0:
        return np.linalg.eigvals(A - np.outer(b, c) / d)
    rows = np.empty((r, n))
    row = c.copy()
    for k in range(r):
        rows[k] = row / np.linalg.norm(row)
        row = row @ A
    # row is now c A^r
    A_bar = A - np.outer(b, row) / markov
    _, _, Vh = np.linalg.svd(rows)
    Z = Vh[r:].T
    if Z.shape[1] == 0:
        return np.empty(0, dtype=complex)
    return np.linalg.eigvals(Z.T @ A_bar @ Z).astype(complex)


def _output_and_noise(c, d, x, abs_c, abs_x):
    """``c x + d`` and the rounding-error level of that dot product, for ``x = (sI - A)^-1 b``
    (``abs_c``, ``abs_x``: their moduli)."""
    noise = 10 * (x.shape[0] + 1) * _EPS * (abs_c @ abs_x + abs(d))
    return complex(c @ x + d), float(noise)


def _transfer_function(A, b, c, d, s):
    """``G(s)`` and the rounding-error level of the final dot product ``c x + d``."""
    n = A.shape[0]
    try:
        x = np.linalg.solve(s * np.eye(n) - A, b.astype(complex))
    except np.linalg.LinAlgError:  # s is exactly a pole
        return complex(np.inf), 0.0
    return _output_and_noise(c, d, x, np.abs(c), np.abs(x))


def _transfer_functions(A, b, c, d, points):
    """:func:`_transfer_function` at each of ``points``, with one stacked solve.

    A stacked ``numpy.linalg.solve`` calls the same LAPACK routine on each matrix as a single
    one does, and the stack ``s I - A`` and the moduli are elementwise (``s`` times 0 or 1 is
    exact), so the values are bit for bit those of the point-by-point loop, without its
    per-call overhead; the dot products stay one per point, as BLAS sums them. When one ``s``
    is exactly a pole the stack is singular: then point by point.
    """
    if not points:
        return []
    try:
        X = np.linalg.solve(np.asarray(points)[:, None, None] * np.eye(A.shape[0]) - A, b.astype(complex))
    except np.linalg.LinAlgError:
        return [_transfer_function(A, b, c, d, s) for s in points]
    abs_c, abs_X = np.abs(c), np.abs(X)
    return [_output_and_noise(c, d, x, abs_c, abs_x) for x, abs_x in zip(X, abs_X)]


def siso_zeros(A, b, c, d=0.0, *, minimal=True, verify_tol=1e-2, match_rtol=1e-4, absurd_factor=1e6):
    """Transmission zeros of ``G(s) = c (sI - A)^-1 b + d``, each verified.

    The zeros are the finite generalised eigenvalues of the Rosenbrock
    pencil ``[[A, b], [c, d]] - s [[I, 0], [0, 0]]`` (QZ).  Eigenvalues with
    ``|beta| <= (n+1) eps ||M||_F^-1 |alpha|`` are infinite.  A relative degree
    ``r >= 2`` makes the infinite eigenvalue defective, and QZ can return some
    of its copies as huge finite "zeros"; every zero is therefore checked
    independently:

    1. ``G`` must vanish at it relative to ``G`` on a small circle around it
       (``residual``), and
    2. it must be an eigenvalue of the zero dynamics, computed without the
       pencil (``cross_check_error``).

    Unverified values are dropped when larger than ``absurd_factor ||A||_F``
    or in excess of the ``n - r`` finite zeros the channel must have (largest
    first); the count is reported.

    Parameters
    ----------
    A : array_like, shape (n, n)
        State matrix [1/s].
    b : array_like, shape (n,) or (n, 1)
        Input vector [state units per second per input unit].
    c : array_like, shape (n,) or (1, n)
        Output vector [output units per state unit].
    d : float, optional
        Feedthrough [output units per input unit].
    minimal : bool, optional
        First reduce to the controllable and observable part, so that
        decoupling zeros (uncontrollable or unobservable modes, which the
        transfer function does not have) are not reported.
    verify_tol : float, optional
        Largest accepted ``residual`` [-].
    match_rtol : float, optional
        Largest accepted ``cross_check_error`` [-].
    absurd_factor : float, optional
        Unverified zeros above ``absurd_factor * ||A||_F`` are dropped [-].

    Returns
    -------
    ChannelZeros
        Zeros, verification mask and residuals, relative degree and the
        number of dropped values.

    Raises
    ------
    ValueError
        For wrong shapes or non-finite entries.
    """
    A, b = _checked_input(A, b)
    c, d = _checked_output(c, d, A.shape[0])
    return _channel_zeros(_input_part(A, b, minimal), c, d, verify_tol, match_rtol, absurd_factor)


def output_zeros(A, b, C, d=0.0, *, minimal=True, verify_tol=1e-2, match_rtol=1e-4,
                 absurd_factor=1e6) -> list[ChannelZeros]:
    """:func:`siso_zeros` of each output ``C[k]`` of one input ``b``, the work on ``A, b`` shared.

    The balancing depends on ``A`` only and the controllable part on ``A, b``, so they are
    done once for all outputs; every channel's result is bit for bit that of its own
    :func:`siso_zeros` call.

    Parameters
    ----------
    A : array_like, shape (n, n)
        State matrix [1/s].
    b : array_like, shape (n,) or (n, 1)
        Input vector [state units per second per input unit].
    C : array_like, shape (k, n)
        One output row per channel [output units per state unit].
    d : float, optional
        Feedthrough, shared by the channels [output units per input unit].
    minimal, verify_tol, match_rtol, absurd_factor
        As in :func:`siso_zeros`.

    Returns
    -------
    list of ChannelZeros
        One per row of ``C``, in order.
    """
    A, b = _checked_input(A, b)
    C = real_array(C, "C")
    if C.ndim != 2 or C.shape[1] != A.shape[0]:
        raise ValueError(f"C must have shape (k, n) with n = {A.shape[0]}, got shape {C.shape}")
    part = _input_part(A, b, minimal)
    return [_channel_zeros(part, *_checked_output(c, d, A.shape[0]), verify_tol, match_rtol, absurd_factor)
            for c in C]


def _checked_input(A, b):
    """``A`` (n, n) and ``b`` as shape (n,), validated."""
    A = square_matrix(A, "A")
    n_full = A.shape[0]
    b = real_array(b, "b")
    if b.shape not in ((n_full,), (n_full, 1)):
        raise ValueError(f"b must have shape (n,) or (n, 1) with n = {n_full}, got shape {b.shape}")
    return A, b.reshape(n_full)


def _checked_output(c, d, n_full):
    """``c`` as shape (n,) and ``d`` as a float, validated."""
    c = real_array(c, "c")
    if c.shape not in ((n_full,), (1, n_full)):
        raise ValueError(f"c must have shape (n,) or (1, n) with n = {n_full}, got shape {c.shape}")
    d = real_array(d, "d")
    if d.size != 1:
        raise ValueError(f"d must be a scalar, got shape {d.shape}")
    return c.reshape(n_full), float(d.reshape(()))


def _input_part(A, b, minimal):
    """What every output channel of ``(A, b)`` shares: ``(A, b, scale)`` balanced and the
    controllable part (:func:`_controllable_part`; None when ``minimal`` is False)."""
    # Balancing is exact (powers of 2) and changes no zero, but keeps the rank
    # and Markov decisions and the QZ step well scaled.
    A, b, scale = _balance_input(A, b)
    return A, b, scale, (_controllable_part(A, b) if minimal else None)


def _channel_zeros(part, c, d, verify_tol, match_rtol, absurd_factor) -> ChannelZeros:
    """:func:`siso_zeros` of the output ``c, d`` of the shared :func:`_input_part` ``part``."""
    A, b, scale, controllable = part
    n_full, minimal = A.shape[0], controllable is not None
    c = c * scale
    # The relative degree is decided here, before the orthogonal reduction adds
    # rounding errors that the reduced matrices' norms no longer reflect.
    r, _ = _markov_relative_degree(A, b, c, d)
    if minimal:
        A, b, c = _minimal_siso(controllable, c, n_full)
    n = A.shape[0]
    empty_c, empty_f = np.empty(0, dtype=complex), np.empty(0)

    def result(zeros, verified, residual, cross, r, dropped):
        return ChannelZeros(zeros, verified, residual, cross, r, int(dropped.size), dropped, n_full - n)

    if n == 0 or (r is None and not minimal):
        return result(empty_c, np.empty(0, dtype=bool), empty_f, empty_f, None, empty_c)

    M = np.block([[A, b[:, None]], [c[None, :], np.array([[d]])]])
    N = np.eye(n + 1)
    N[n, n] = 0.0
    alpha, beta = sla.eig(M, N, homogeneous_eigvals=True, right=False)
    finite = np.abs(beta) * np.linalg.norm(M, "fro") > (n + 1) * _EPS * np.abs(alpha)
    z = alpha[finite] / beta[finite]
    if r is None:
        # Every Markov parameter drowned in rounding noise although a minimal
        # part with states is left: the realisation is too badly scaled for the
        # Markov test, so fall back to the pencil's count of finite zeros.
        r = max(n - z.size, 1)
    r = min(r, n)  # r > n cannot happen for a minimal system
    markov = d if r == 0 else float(c @ np.linalg.matrix_power(A, r - 1) @ b)

    a_norm = np.linalg.norm(A, "fro")
    s_floor = 1e-3 * a_norm / np.sqrt(n) if a_norm > 0 else 1.0
    z_dyn = _zero_dynamics(A, b, c, d, r, markov)
    residual = np.empty(z.size)
    cross = np.empty(z.size)
    sizes = [max(abs(zi), s_floor) for zi in z]
    # each zero and four points on a small circle around it, solved as one stack
    points = [p for zi, size in zip(z, sizes) for p in (zi, *(zi + 1e-3 * size * e for e in (1, 1j, -1, -1j)))]
    values = _transfer_functions(A, b, c, d, points)
    for i, (zi, size) in enumerate(zip(z, sizes)):
        (g0, noise0), *ring_values = values[5 * i:5 * i + 5]
        ring, ring_noise = max((abs(g), noise) for g, noise in ring_values)
        # Pessimistic: |G(z)| counted up, the ring counted down by rounding
        # noise, so a huge spurious zero where G is pure noise fails.
        margin = ring - ring_noise
        residual[i] = (abs(g0) + noise0) / margin if margin > 0 else np.inf
        cross[i] = np.min(np.abs(z_dyn - zi)) / size if z_dyn.size else np.inf
    verified = (residual <= verify_tol) & (cross <= match_rtol)

    drop = ~verified & (np.abs(z) > absurd_factor * a_norm)
    excess = (z.size - np.count_nonzero(drop)) - (n - r)
    if excess > 0:
        # A SISO channel of relative degree r has exactly n - r finite zeros.
        candidates = np.flatnonzero(~verified & ~drop)
        drop[candidates[np.argsort(-np.abs(z[candidates]), kind="stable")][:excess]] = True
    keep = ~drop
    order = np.lexsort((z[keep].imag, z[keep].real))
    return result(
        z[keep][order], verified[keep][order], residual[keep][order], cross[keep][order], r, z[drop]
    )

