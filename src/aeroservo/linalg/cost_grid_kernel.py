"""The LQR cost over a (design x airspeed) grid: a batched Riccati kernel and its process pool.

Derivation: paper/model.md §9 (the paper's Eq. 10; Figs. 3 and 5).

* :func:`solve_riccati_batch` -- the checked Riccati solve for a stack of ``A`` matrices,
  vectorised over the stack through the Hamiltonian eigen-decomposition; points that fail
  its checks are re-solved one by one with :func:`aeroservo.linalg.riccati.solve_riccati`, so its
  fallback solvers and diagnosis apply.
* :func:`cost_grid_from_coefficients` -- the cost ``J = X0' P X0`` over a (design x
  airspeed) grid for ``A(U) = A0 + U A1 + U**2 A2``, split over worker processes.

Each point's arithmetic is independent of the others, so any chunking of a grid (workers,
or chunks run as separate jobs) gives bitwise identical results.
"""

from __future__ import annotations

import contextlib
import multiprocessing
import os
import sys
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass

import numpy as np

from .lqr_status import LQR_STATUS_DTYPE, is_usable_lqr_status
from .matrix_checks import input_matrix, lqr_weights, real_array, state_vector
from .riccati import solve_riccati, spectral_abscissa

__all__ = ["RiccatiBatchSolution", "solve_riccati_batch", "cost_grid_from_coefficients"]

# numpy string dtype wide enough for every method name, so that arrays built in different
# processes have identical dtypes.
_METHOD_DTYPE = "<U48"

_EPS = np.finfo(float).eps


@dataclass(frozen=True)
class RiccatiBatchSolution:
    """Outcome of :func:`solve_riccati_batch` over a stack of ``N`` systems.

    Attributes
    ----------
    G : ndarray, shape (N, m, n)
        Gains of ``u = G x`` [rad per state unit]; NaN rows where the solve failed.
    P : ndarray, shape (N, n, n)
        Riccati solutions [cost per state unit squared]; NaN where the solve failed.
    status : ndarray of str, shape (N,)
        Entries of :data:`aeroservo.linalg.lqr_status.LQR_STATUSES`.  Points solved by the batched fast
        path report ``"ok"``; the others report the status of their
        individual :func:`aeroservo.linalg.riccati.solve_riccati`.
    residual : ndarray, shape (N,)
        Normalised Riccati residuals [-] (see :class:`aeroservo.linalg.riccati.RiccatiSolution`).
    method : ndarray of str, shape (N,)
        ``"hamiltonian_eig_batch"`` for the fast path, else the
        :attr:`aeroservo.linalg.riccati.RiccatiSolution.method` of the individual solve.
    closed_loop_abscissa : ndarray, shape (N,)
        ``max Re eig(A + B G)`` [1/s].
    """

    G: np.ndarray
    P: np.ndarray
    status: np.ndarray
    residual: np.ndarray
    method: np.ndarray
    closed_loop_abscissa: np.ndarray

    @property
    def ok(self) -> np.ndarray:
        """Boolean mask of points whose ``G`` and ``P`` are usable."""
        return is_usable_lqr_status(self.status)

    def cost(self, X0) -> np.ndarray:
        """Optimal costs ``J = X0' P X0`` [cost units * s], NaN where failed.

        Parameters
        ----------
        X0 : array_like, shape (n,)
            Initial state [state units], the same for every point.
        """
        x0 = state_vector(X0, self.P.shape[-1])
        return _quadratic_form_stack(self.P, x0)


def _quadratic_form_stack(P: np.ndarray, x0: np.ndarray) -> np.ndarray:
    # matmul rather than einsum: per-matrix BLAS calls keep each point's
    # arithmetic independent of how the stack was chunked.
    return ((P @ x0) @ x0).astype(float)


def _batch_hamiltonian_eig(A, B, S, Qc, R, rtol, stab_rtol):
    """Vectorised Riccati solve over a stack; returns (P, G, passed, residual, abscissa).

    Failing points get ``passed = False``; their other entries are meaningless.
    """
    N, n, _ = A.shape
    H = np.empty((N, 2 * n, 2 * n))
    H[:, :n, :n] = A
    H[:, :n, n:] = -S
    H[:, n:, :n] = -Qc
    H[:, n:, n:] = -np.swapaxes(A, 1, 2)
    with np.errstate(all="ignore"):
        w, V = np.linalg.eig(H)  # LAPACK geev balances each matrix itself
        w = w.astype(complex)
        V = V.astype(complex)
        n_stable = np.count_nonzero(w.real < 0.0, axis=1)
        # Stable sort: ties between conjugates keep a reproducible order.
        idx = np.argsort(w.real, axis=1, kind="stable")[:, :n]
        X = np.take_along_axis(V, idx[:, None, :], axis=2)
        X1t = np.swapaxes(X[:, :n, :], 1, 2)
        X2t = np.swapaxes(X[:, n:, :], 1, 2)
        try:
            Pc = np.swapaxes(np.linalg.solve(X1t, X2t), 1, 2)  # P X1 = X2
        except np.linalg.LinAlgError:  # some X1 exactly singular: isolate them
            Pc = np.full((N, n, n), np.nan, dtype=complex)
            for k in range(N):
                with contextlib.suppress(np.linalg.LinAlgError):
                    Pc[k] = np.linalg.solve(X1t[k], X2t[k]).T
        P = Pc.real
        p_norm = np.maximum(np.linalg.norm(P, axis=(1, 2)), np.finfo(float).tiny)
        imag_rel = np.linalg.norm(Pc.imag, axis=(1, 2)) / p_norm
        asym_rel = np.linalg.norm(P - np.swapaxes(P, 1, 2), axis=(1, 2)) / p_norm
        P = 0.5 * (P + np.swapaxes(P, 1, 2))
        PA = P @ A
        PSP = P @ S @ P
        res = PA + np.swapaxes(PA, 1, 2) + Qc - PSP
        scale = 2.0 * np.linalg.norm(PA, axis=(1, 2)) + np.linalg.norm(Qc) + np.linalg.norm(PSP, axis=(1, 2))
        residual = np.linalg.norm(res, axis=(1, 2)) / scale
        RinvBt = np.linalg.solve(R, np.swapaxes(B, -1, -2))
        G = -(RinvBt @ P)
        finite = np.all(np.isfinite(P), axis=(1, 2)) & np.isfinite(residual)
        P_safe = np.where(finite[:, None, None], P, 0.0)
        abscissa = np.full(N, np.nan)
        Acl = A - S @ P_safe
        try:
            abscissa = np.max(np.linalg.eigvals(Acl).real, axis=1)
        except np.linalg.LinAlgError:
            for k in range(N):
                abscissa[k] = spectral_abscissa(Acl[k])
        stab_tol = stab_rtol * np.linalg.norm(A, axis=(1, 2))
        tol_sym = max(rtol, 1e3 * _EPS)
        passed = (
            finite
            & (n_stable == n)
            & (imag_rel <= tol_sym)
            & (asym_rel <= tol_sym)
            & (residual <= rtol)
            & (abscissa < -stab_tol)
        )
    abscissa = np.where(finite, abscissa, np.nan)
    return P, G, passed, residual, abscissa


def _solve_batch_validated(A, B, C, Q, R, rtol, pbh_tol, stab_rtol) -> RiccatiBatchSolution:
    N, n, _ = A.shape
    m = B.shape[-1]
    Bs = np.broadcast_to(B, (N, n, m)) if B.ndim == 3 else B
    RinvBt = np.linalg.solve(R, np.swapaxes(B, -1, -2))
    S = B @ RinvBt
    Qc = C.T @ Q @ C
    try:
        P, G, passed, residual, abscissa = _batch_hamiltonian_eig(A, B, S, Qc, R, rtol, stab_rtol)
    except np.linalg.LinAlgError:  # e.g. geev did not converge somewhere in the stack
        P = np.full((N, n, n), np.nan)
        G = np.full((N, m, n), np.nan)
        passed = np.zeros(N, dtype=bool)
        residual = np.full(N, np.nan)
        abscissa = np.full(N, np.nan)
    status = np.full(N, "ok", dtype=LQR_STATUS_DTYPE)
    method = np.full(N, "hamiltonian_eig_batch", dtype=_METHOD_DTYPE)
    P = np.where(passed[:, None, None], P, np.nan)
    G = np.where(passed[:, None, None], G, np.nan)
    for k in np.flatnonzero(~passed):
        # Re-checking the already checked matrices changes no bit (Q and R stay exactly symmetric).
        single = solve_riccati(A[k], Bs[k] if B.ndim == 3 else B, C, Q, R, rtol=rtol, pbh_tol=pbh_tol,
                               stab_rtol=stab_rtol)
        P[k], G[k] = single.P, single.G
        status[k], method[k] = single.status, single.method
        residual[k], abscissa[k] = single.residual, single.closed_loop_abscissa
    return RiccatiBatchSolution(G=G, P=P, status=status, residual=residual, method=method, closed_loop_abscissa=abscissa)


def solve_riccati_batch(A_stack, B, C, Q, R, *, rtol=1e-8, pbh_tol=1e-8, stab_rtol=1e-10) -> RiccatiBatchSolution:
    """Steady-state LQR for a stack of state matrices, vectorised.

    Fast path, over the whole stack at once: eigen-decomposition of the
    Hamiltonians ``H = [[A, -B R^-1 B'], [-C'QC, -A']]``, the ``n``
    eigenvectors with ``Re < 0`` give ``[X1; X2]`` and ``P = Re(X2 X1^-1)``.
    A point passes if exactly ``n`` Hamiltonian eigenvalues are stable,
    ``P`` is finite, real and symmetric to ``rtol``, its normalised residual
    is ``<= rtol`` and ``A + B G`` is stable (batched ``eigvals``).  Every
    other point is re-solved by :func:`aeroservo.linalg.riccati.solve_riccati`, so its fallback and
    diagnosis apply.  Each point's arithmetic does not depend on the other
    points in the stack, so any chunking of a grid gives identical results.

    Parameters
    ----------
    A_stack : array_like, shape (N, n, n)
        State matrices [1/s].
    B : array_like, shape (n, m), (n,) or (N, n, m)
        Input matrix, shared or one per point [state units per time unit per rad].
    C, Q, R
        As in :func:`aeroservo.linalg.riccati.solve_riccati`, shared by all points.
    rtol, pbh_tol, stab_rtol : float, optional
        Relative tolerances [-], as in :func:`aeroservo.linalg.riccati.solve_riccati`.

    Returns
    -------
    RiccatiBatchSolution
        ``G`` (N, m, n), ``P`` (N, n, n), ``status`` (N,), ``residual`` (N,),
        ``method`` (N,) and ``closed_loop_abscissa`` (N,).

    Raises
    ------
    ValueError
        For bad input, as in :func:`aeroservo.linalg.riccati.solve_riccati`.
    """
    A = real_array(A_stack, "A_stack")
    if A.ndim != 3 or A.shape[1] != A.shape[2] or A.shape[1] == 0:
        raise ValueError(f"A_stack must have shape (N, n, n), got shape {A.shape}")
    N, n, _ = A.shape
    B = input_matrix(B, n, allow_stack=True)
    if B.ndim == 3 and B.shape[0] != N:
        raise ValueError(f"B has a leading axis of {B.shape[0]} systems but A_stack has {N}")
    C, Q, R = lqr_weights(C, Q, R, n, B.shape[-1])
    return _solve_batch_validated(A, B, C, Q, R, rtol, pbh_tol, stab_rtol)


# --------------------------------------------------------------------------
# Design x airspeed cost grid and its process pool
# --------------------------------------------------------------------------


def _cost_grid_rows(A0, A1, A2, B, C, Q, R, U, X0, rtol, pbh_tol, stab_rtol, max_batch_points):
    """J and status for a contiguous block of designs (runs in-process or in a worker)."""
    M, n, _ = A0.shape
    K = U.size
    J = np.empty((M, K))
    status = np.empty((M, K), dtype=LQR_STATUS_DTYPE)
    # One design row per batch, its speeds in fixed blocks anchored at the first speed: a
    # point's arithmetic then never depends on how the design axis is chunked (workers,
    # or grid chunks run as separate jobs). Mixed-size stacks are not bitwise reproducible
    # (numpy's stacked kernels round differently), which is why rows are never pooled.
    block = max(1, int(max_batch_points))
    for i in range(M):
        for k0 in range(0, K, block):
            cols = slice(k0, min(k0 + block, K))
            Uc = U[cols, None, None]
            # Elementwise in a fixed order: every point gets the same rounding.
            A = A0[i] + Uc * A1[i] + (Uc * Uc) * A2[i]
            Bk = np.broadcast_to(B[i], (A.shape[0],) + B.shape[1:])
            res = _solve_batch_validated(A, Bk, C, Q, R, rtol, pbh_tol, stab_rtol)
            J[i, cols] = res.cost(X0)
            status[i, cols] = res.status
    return J, status


_BLAS_THREAD_VARIABLES = (
    "OMP_NUM_THREADS",
    "OPENBLAS_NUM_THREADS",
    "MKL_NUM_THREADS",
    "BLIS_NUM_THREADS",
    "VECLIB_MAXIMUM_THREADS",
    "NUMEXPR_NUM_THREADS",
)


@contextlib.contextmanager
def _single_threaded_blas_environment():
    """Temporarily set the BLAS thread variables to 1 for spawned children.

    A spawned worker imports numpy (and loads OpenBLAS, which reads these
    variables once) before any pool initializer runs, so the variables must
    already be in the environment the child inherits.
    """
    saved = {k: os.environ.get(k) for k in _BLAS_THREAD_VARIABLES}
    os.environ.update({k: "1" for k in _BLAS_THREAD_VARIABLES})
    try:
        yield
    finally:
        for k, v in saved.items():
            if v is None:
                os.environ.pop(k, None)
            else:
                os.environ[k] = v


def _limit_blas_threads_in_worker():
    # threadpoolctl is optional: when present it also covers BLAS libraries
    # loaded before the environment variables could take effect.
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:
        return
    threadpool_limits(limits=1)


def cost_grid_from_coefficients(
    A0_stack,
    A1_stack,
    A2_stack,
    B_stack,
    C,
    Q,
    R,
    U_values,
    X0,
    *,
    workers=1,
    rtol=1e-8,
    pbh_tol=1e-8,
    stab_rtol=1e-10,
    max_batch_points=2048,
):
    """LQR cost ``J = X0' P X0`` over a grid of designs and airspeeds.

    For design ``i`` and airspeed ``U_values[k]`` the state matrix is
    ``A = A0_stack[i] + U A1_stack[i] + U**2 A2_stack[i]``; the Riccati
    equations of the whole grid are solved with :func:`solve_riccati_batch`.

    Parameters
    ----------
    A0_stack, A1_stack, A2_stack : array_like, shape (M, n, n)
        Polynomial coefficients of ``A(U)`` per design [1/time unit; the caller's time].
    B_stack : array_like, shape (M, n, m) or (n, m)
        Input matrix per design (or shared) [state units per time unit per rad].
    C, Q, R
        As in :func:`aeroservo.linalg.riccati.solve_riccati`, shared by all points.
    U_values : array_like, shape (K,)
        Airspeeds at which ``A(U)`` is evaluated (the models' ``U/(b omega_h)`` [-]).
    X0 : array_like, shape (n,)
        Initial state of the cost [state units].
    workers : int, optional
        Number of processes over which the design axis is split.  On Linux
        workers are forked (no ``if __name__ == "__main__":`` guard needed in
        the caller; run the parent with one BLAS thread, as the pipeline does);
        elsewhere they are spawned (the caller then needs the guard) with
        ``OMP_NUM_THREADS``, ``OPENBLAS_NUM_THREADS`` etc. set to 1 in
        ``os.environ`` while the pool runs, which the children inherit before
        they import numpy.  The results are bitwise identical for any ``workers``.
    rtol, pbh_tol, stab_rtol : float, optional
        Relative tolerances [-], as in :func:`aeroservo.linalg.riccati.solve_riccati`.
    max_batch_points : int, optional
        Speeds of one design handed to one batched solve (bounds the memory:
        about 20 kB per point for ``n = 12``). Each design row is solved on
        its own, so results are bitwise identical however the design axis is
        split (workers, or chunks run as separate jobs); changing this value
        may change the last bit.

    Returns
    -------
    J : ndarray, shape (M, K)
        Optimal costs [cost units * s]; NaN where the solve failed.
    status : ndarray of str, shape (M, K)
        Entries of :data:`aeroservo.linalg.lqr_status.LQR_STATUSES`.
    """
    A0 = real_array(A0_stack, "A0_stack")
    if A0.ndim != 3 or A0.shape[1] != A0.shape[2] or A0.shape[0] == 0 or A0.shape[1] == 0:
        raise ValueError(f"A0_stack must have shape (M, n, n), got shape {A0.shape}")
    A1 = real_array(A1_stack, "A1_stack")
    A2 = real_array(A2_stack, "A2_stack")
    for name, arr in (("A1_stack", A1), ("A2_stack", A2)):
        if arr.shape != A0.shape:
            raise ValueError(f"{name} must have the shape of A0_stack {A0.shape}, got {arr.shape}")
    M, n, _ = A0.shape
    B = input_matrix(B_stack, n, name="B_stack", allow_stack=True)
    if B.ndim == 2:
        B = np.broadcast_to(B, (M,) + B.shape)
    elif B.shape[0] != M:
        raise ValueError(f"B_stack must have {M} designs on its leading axis, got shape {B.shape}")
    C, Q, R = lqr_weights(C, Q, R, n, B.shape[-1])
    U = real_array(U_values, "U_values")
    if U.ndim != 1 or U.size == 0:
        raise ValueError(f"U_values must be a non-empty 1-D array, got shape {U.shape}")
    x0 = state_vector(X0, n)
    if int(workers) != workers or workers < 1:
        raise ValueError(f"workers must be a positive integer, got {workers!r}")
    if int(max_batch_points) != max_batch_points or max_batch_points < 1:
        raise ValueError(f"max_batch_points must be a positive integer, got {max_batch_points!r}")
    workers = min(int(workers), M)
    args = (C, Q, R, U, x0, rtol, pbh_tol, stab_rtol, int(max_batch_points))

    if workers == 1:
        return _cost_grid_rows(A0, A1, A2, B, *args)

    # More chunks than workers balances the load; the split cannot change the
    # results because every point is computed independently.
    chunks = np.array_split(np.arange(M), min(M, 4 * workers))
    J = np.empty((M, U.size))
    status = np.empty((M, U.size), dtype=LQR_STATUS_DTYPE)
    # fork where the platform has it: spawned workers re-import the caller's __main__, which
    # re-runs an unguarded script (a Snakemake `script:` adapter, say); forked workers inherit
    # the parent's single-threaded BLAS set-up. Elsewhere spawn, with the thread variables set.
    context = multiprocessing.get_context("fork" if sys.platform.startswith("linux") else "spawn")
    with _single_threaded_blas_environment(), ProcessPoolExecutor(
        max_workers=workers, mp_context=context, initializer=_limit_blas_threads_in_worker
    ) as pool:
        futures = [
            (idx, pool.submit(_cost_grid_rows, A0[idx], A1[idx], A2[idx], np.ascontiguousarray(B[idx]), *args))
            for idx in chunks
        ]
        for idx, future in futures:
            J[idx], status[idx] = future.result()
    return J, status
