"""Steady-state LQR, controllability and SISO zeros at matrix level.

Derivation: paper/model.md §9-§10 (the paper's Eqs. 7-12).

The functions here know nothing about wings: they take state-space matrices
of ``x' = A x + B u`` (time in seconds) and return small result objects.

* :func:`lqr_solve` -- one Riccati solve with checks, a fallback solver and a
  diagnosis when no stabilising solution exists.
* :func:`lqr_solve_batch` -- the same for a stack of ``A`` matrices, vectorised
  over the stack through the Hamiltonian eigen-decomposition; points that fail
  its checks are re-solved one by one with :func:`lqr_solve`.
* :func:`cost_grid_from_coefficients` -- the LQR cost ``J = X0' P X0`` over a
  (design x airspeed) grid for ``A(U) = A0 + U A1 + U**2 A2``.
* :func:`pbh_uncontrollable_modes` -- Popov-Belevitch-Hautus test.
* :func:`siso_zeros` -- verified transmission zeros of one channel.

Numerical trouble never raises: it is reported through a status string (see
:data:`LQR_STATUSES`) and NaN-filled arrays, so that grids can store it.
Invalid input raises :class:`ValueError` naming the offending argument.
"""

from __future__ import annotations

import contextlib
import multiprocessing
import os
import sys
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

__all__ = [
    "LQR_STATUSES",
    "LQR_OK_STATUSES",
    "LQRResult",
    "LQRBatchResult",
    "ChannelZeros",
    "lqr_solve",
    "lqr_solve_batch",
    "cost_grid_from_coefficients",
    "pbh_uncontrollable_modes",
    "siso_zeros",
]

#: Every status an LQR solve can report.
#:
#: ``"ok"``
#:     The first method (``scipy.linalg.solve_continuous_are``, or the batched
#:     Hamiltonian eigen-solver in :func:`lqr_solve_batch`) passed all checks.
#: ``"ok_fallback"``
#:     The first method failed its checks; a second, independent one (ordered
#:     Schur form of the Hamiltonian, possibly refined by Newton-Kleinman
#:     iterations) passed them.
#: ``"uncontrollable_unstable_mode"``
#:     ``A`` has an eigenvalue with ``Re >= -tol`` that ``B`` cannot reach
#:     (PBH test); no stabilising Riccati solution exists.
#: ``"no_stabilising_solution"``
#:     Every method failed for another reason, e.g. an unobservable mode of
#:     ``(C, A)`` on the imaginary axis (the Hamiltonian then has imaginary
#:     eigenvalues).  The message says which.
#: ``"ill_conditioned"``
#:     No PBH defect was found and a stabilising candidate exists, but no
#:     method reached the residual tolerance: the problem is solvable but too
#:     badly conditioned to trust the result.  Kept apart from
#:     ``"no_stabilising_solution"`` because it is a numerical, not a
#:     structural, failure (typically a nearly uncontrollable mode).
LQR_STATUSES = (
    "ok",
    "ok_fallback",
    "uncontrollable_unstable_mode",
    "no_stabilising_solution",
    "ill_conditioned",
)

#: Statuses for which the gain and the Riccati solution are usable.
LQR_OK_STATUSES = ("ok", "ok_fallback")

# numpy string dtypes wide enough for every status / method name, so that
# arrays built in different processes have identical dtypes.
_STATUS_DTYPE = f"<U{max(len(s) for s in LQR_STATUSES)}"
_METHOD_DTYPE = "<U48"

_EPS = np.finfo(float).eps


# --------------------------------------------------------------------------
# Result containers
# --------------------------------------------------------------------------


@dataclass(frozen=True)
class LQRResult:
    """Outcome of one steady-state LQR solve.

    Attributes
    ----------
    G : ndarray, shape (m, n)
        State-feedback gain of ``u = G x`` [input units per state unit].
        NaN-filled when the solve failed.
    P : ndarray, shape (n, n)
        Stabilising solution of ``P A + A'P + C'QC - P B R^-1 B' P = 0``
        [cost units * s / state units**2].  NaN-filled on failure.
    status : str
        One of :data:`LQR_STATUSES`.
    method : str
        Solver that produced ``P`` (or, on failure, the methods tried).
    residual : float
        Normalised Riccati residual ``||Res||_F / (||PA||_F + ||A'P||_F +
        ||C'QC||_F + ||P B R^-1 B' P||_F)`` [-].  On failure: that of the best
        rejected candidate, NaN if there was none.
    closed_loop_abscissa : float
        ``max Re eig(A + B G)`` [1/s].  On failure: that of the best rejected
        candidate, NaN if there was none.
    message : str
        Human-readable account of what happened.
    """

    G: np.ndarray
    P: np.ndarray
    status: str
    method: str
    residual: float
    closed_loop_abscissa: float
    message: str

    @property
    def ok(self) -> bool:
        """True when ``G`` and ``P`` are usable (status in :data:`LQR_OK_STATUSES`)."""
        return self.status in LQR_OK_STATUSES

    def cost(self, X0) -> float:
        """Optimal cost ``J = X0' P X0`` from initial state ``X0``.

        Parameters
        ----------
        X0 : array_like, shape (n,)
            Initial state [state units].

        Returns
        -------
        float
            ``J`` [cost units * s]; NaN when the solve failed.
        """
        x0 = _as_initial_state(X0, self.P.shape[0])
        if not self.ok:
            return float("nan")
        return float(x0 @ self.P @ x0)


@dataclass(frozen=True)
class LQRBatchResult:
    """Outcome of :func:`lqr_solve_batch` over a stack of ``N`` systems.

    Attributes
    ----------
    G : ndarray, shape (N, m, n)
        Gains of ``u = G x``; NaN rows where the solve failed.
    P : ndarray, shape (N, n, n)
        Riccati solutions; NaN where the solve failed.
    status : ndarray of str, shape (N,)
        Entries of :data:`LQR_STATUSES`.  Points solved by the batched fast
        path report ``"ok"``; the others report the status of their
        individual :func:`lqr_solve`.
    residual : ndarray, shape (N,)
        Normalised Riccati residuals [-] (see :class:`LQRResult`).
    method : ndarray of str, shape (N,)
        ``"hamiltonian_eig_batch"`` for the fast path, else the
        :attr:`LQRResult.method` of the individual solve.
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
        return np.isin(self.status, LQR_OK_STATUSES)

    def cost(self, X0) -> np.ndarray:
        """Optimal costs ``J = X0' P X0`` [cost units * s], NaN where failed.

        Parameters
        ----------
        X0 : array_like, shape (n,)
            Initial state [state units], the same for every point.
        """
        x0 = _as_initial_state(X0, self.P.shape[-1])
        return _quadratic_form_stack(self.P, x0)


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
        The rejected values, for inspection.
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


# --------------------------------------------------------------------------
# Input validation
# --------------------------------------------------------------------------


def _as_real_array(x, name: str) -> np.ndarray:
    arr = np.asarray(x)
    if arr.dtype == object or not (np.issubdtype(arr.dtype, np.number) or arr.dtype == bool):
        raise ValueError(f"{name} must be a numeric array, got dtype {arr.dtype}")
    if np.iscomplexobj(arr):
        raise ValueError(f"{name} must be real, got a complex array")
    arr = arr.astype(float)
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} contains non-finite entries (NaN or inf)")
    return arr


def _validate_square(x, name: str) -> np.ndarray:
    arr = _as_real_array(x, name)
    if arr.ndim != 2 or arr.shape[0] != arr.shape[1] or arr.shape[0] == 0:
        raise ValueError(f"{name} must be a non-empty square 2-D array, got shape {arr.shape}")
    return arr


def _validate_input_matrix(B, n: int, name: str = "B", allow_stack: bool = False) -> np.ndarray:
    arr = _as_real_array(B, name)
    if arr.ndim == 1:  # a single input column given as a vector
        arr = arr[:, None]
    ok_ndim = (2, 3) if allow_stack else (2,)
    if arr.ndim not in ok_ndim or arr.shape[-2] != n or arr.shape[-1] == 0:
        raise ValueError(
            f"{name} must have shape (n, m){' or (N, n, m)' if allow_stack else ''} "
            f"with n = {n}, got shape {arr.shape}"
        )
    return arr


def _validate_weights(C, Q, R, n: int, m: int):
    C = _as_real_array(C, "C")
    if C.ndim != 2 or C.shape[1] != n or C.shape[0] == 0:
        raise ValueError(f"C must have shape (ny, n) with n = {n}, got shape {C.shape}")
    ny = C.shape[0]
    Q = _as_real_array(Q, "Q")
    if Q.ndim == 0 and ny == 1:
        Q = Q.reshape(1, 1)
    if Q.shape != (ny, ny):
        raise ValueError(f"Q must have shape (ny, ny) = ({ny}, {ny}), got shape {Q.shape}")
    q_scale = max(np.linalg.norm(Q, "fro"), np.finfo(float).tiny)
    if np.linalg.norm(Q - Q.T, "fro") > 1e-10 * q_scale:
        raise ValueError("Q must be symmetric")
    Q = 0.5 * (Q + Q.T)
    if np.linalg.eigvalsh(Q).min() < -1e-10 * q_scale:
        raise ValueError("Q must be positive semi-definite")
    R = _as_real_array(R, "R")
    if R.ndim == 0 or (R.size == 1 and m == 1):
        r = float(R.reshape(()))
        if r <= 0.0:
            raise ValueError(f"R must be positive, got {r}")
        R = np.full((m, m), 0.0)
        np.fill_diagonal(R, r)
    else:
        if R.shape != (m, m):
            raise ValueError(f"R must be a positive scalar or an (m, m) = ({m}, {m}) array, got shape {R.shape}")
        if np.linalg.norm(R - R.T, "fro") > 1e-10 * np.linalg.norm(R, "fro"):
            raise ValueError("R must be symmetric")
        R = 0.5 * (R + R.T)
        try:
            np.linalg.cholesky(R)
        except np.linalg.LinAlgError:
            raise ValueError("R must be positive definite") from None
    return C, Q, R


def _as_initial_state(X0, n: int) -> np.ndarray:
    x0 = _as_real_array(X0, "X0")
    if x0.shape != (n,):
        raise ValueError(f"X0 must have shape (n,) = ({n},), got shape {x0.shape}")
    return x0


def _quadratic_form_stack(P: np.ndarray, x0: np.ndarray) -> np.ndarray:
    # matmul rather than einsum: per-matrix BLAS calls keep each point's
    # arithmetic independent of how the stack was chunked.
    return ((P @ x0) @ x0).astype(float)


# --------------------------------------------------------------------------
# Riccati helpers (single system)
# --------------------------------------------------------------------------


def _stability_tolerance(A: np.ndarray, stab_rtol: float) -> float:
    # Eigenvalues are only known to about eps*||A||; demand a margin above that.
    return stab_rtol * np.linalg.norm(A, "fro")


def _abscissa(M: np.ndarray) -> float:
    try:
        return float(np.max(np.linalg.eigvals(M).real))
    except np.linalg.LinAlgError:
        return float("nan")


def _normalised_residual(A, S, Qc, P) -> float:
    PA = P @ A
    PSP = P @ S @ P
    res = PA + PA.T + Qc - PSP
    scale = 2.0 * np.linalg.norm(PA, "fro") + np.linalg.norm(Qc, "fro") + np.linalg.norm(PSP, "fro")
    if scale == 0.0:
        return 0.0 if np.linalg.norm(res, "fro") == 0.0 else float("inf")
    return float(np.linalg.norm(res, "fro") / scale)


@dataclass(frozen=True)
class _Candidate:
    """A Riccati solution proposed by one method, with its check results."""

    method: str
    P: np.ndarray | None
    G: np.ndarray | None
    residual: float
    abscissa: float
    passed: bool
    stabilising: bool
    reason: str


def _evaluate_candidate(method, P, A, B, S, Qc, R, rtol, stab_tol) -> _Candidate:
    if P is None or not np.all(np.isfinite(P)):
        return _Candidate(method, None, None, np.nan, np.nan, False, False, "non-finite solution")
    asym = np.linalg.norm(P - P.T, "fro")
    p_norm = np.linalg.norm(P, "fro")
    P = 0.5 * (P + P.T)
    G = -np.linalg.solve(R, B.T @ P)
    residual = _normalised_residual(A, S, Qc, P)
    abscissa = _abscissa(A + B @ G)
    stabilising = bool(abscissa < -stab_tol)
    if asym > max(rtol, 1e3 * _EPS) * max(p_norm, np.finfo(float).tiny):
        reason = f"P not symmetric (relative asymmetry {asym / p_norm:.1e})"
    elif not residual <= rtol:
        reason = f"Riccati residual {residual:.1e} > {rtol:.1e}"
    elif not stabilising:
        reason = f"closed loop not stable (abscissa {abscissa:.3e} 1/s)"
    else:
        reason = ""
    return _Candidate(method, P, G, residual, abscissa, reason == "", stabilising, reason)


def _solve_scipy_care(A, B, Qc, R):
    try:
        with np.errstate(all="ignore"):
            return sla.solve_continuous_are(A, B, Qc, R)
    except (np.linalg.LinAlgError, ValueError):
        return None


def _hamiltonian(A, S, Qc):
    return np.block([[A, -S], [-Qc, -A.T]])


def _solve_hamiltonian_schur(A, S, Qc):
    """Stable invariant subspace of the Hamiltonian from an ordered real Schur form."""
    n = A.shape[0]
    try:
        with np.errstate(all="ignore"):
            # Diagonal balancing (no permutation) keeps the subspace computable
            # when A and the weights differ by orders of magnitude.
            Hb, (scale, _) = sla.matrix_balance(_hamiltonian(A, S, Qc), permute=False, separate=True)
            _, Z, sdim = sla.schur(Hb, output="real", sort="lhp")
            if sdim != n:
                return None
            U = scale[:, None] * Z[:, :n]  # undo the similarity H = D Hb D^-1
            return np.linalg.solve(U[:n].T, U[n:].T).T
    except (np.linalg.LinAlgError, ValueError):
        return None


def _newton_kleinman(A, B, S, Qc, R, start: _Candidate, rtol, stab_tol, max_iter=25) -> _Candidate:
    """Refine a stabilising candidate by Newton-Kleinman iterations.

    Each step solves ``Ac' P + P Ac = -(C'QC + G'RG)`` with ``Ac = A + B G``;
    the iterates stay stabilising and converge quadratically.
    """
    method = f"newton_kleinman({start.method})"
    best, stalled = None, 0
    G = start.G
    for _ in range(max_iter):
        Ac = A + B @ G
        try:
            with np.errstate(all="ignore"):
                P = sla.solve_continuous_lyapunov(Ac.T, -(Qc + G.T @ R @ G))
        except (np.linalg.LinAlgError, ValueError):
            break
        cand = _evaluate_candidate(method, P, A, B, S, Qc, R, rtol, stab_tol)
        if cand.P is None or not cand.stabilising:
            break
        if best is None or cand.residual < best.residual:
            best, stalled = cand, 0
        else:
            stalled += 1
        # The residual need not fall monotonically from a poor start, so
        # stop only after it has failed to improve a few times.
        if cand.passed or stalled >= 3:
            break
        G = cand.G
    if best is None:
        return _Candidate(method, None, None, np.nan, np.nan, False, False, "no stabilising iterate")
    return best


def _failed_result(n, m, status, methods, best: _Candidate | None, message) -> LQRResult:
    return LQRResult(
        G=np.full((m, n), np.nan),
        P=np.full((n, n), np.nan),
        status=status,
        method="+".join(methods),
        residual=float(best.residual) if best is not None else float("nan"),
        closed_loop_abscissa=float(best.abscissa) if best is not None else float("nan"),
        message=message,
    )


def _format_eigs(values) -> str:
    return ", ".join(f"{complex(v):.4g}" for v in values)


def _diagnose(A, B, C, Q, candidates, pbh_tol, stab_tol) -> tuple[str, str]:
    tried = "; ".join(f"{c.method}: {c.reason}" for c in candidates)
    eig_unc, _ = _pbh_modes(A, B, pbh_tol)
    # Looser than the closed-loop margin so that roundoff in the eigenvalues
    # cannot hide the mode that made the closed loop fail.
    unstable = eig_unc[eig_unc.real >= -10.0 * stab_tol]
    if unstable.size:
        return (
            "uncontrollable_unstable_mode",
            f"B cannot reach eigenvalue(s) {_format_eigs(unstable)} 1/s of A (PBH test, "
            f"tol {pbh_tol:.0e}); no stabilising Riccati solution exists. Tried {tried}.",
        )
    # Modes of A that the cost cannot see and that sit on the imaginary axis
    # put eigenvalues of the Hamiltonian on the axis.
    q_eig, q_vec = np.linalg.eigh(Q)
    Cw = (np.sqrt(np.clip(q_eig, 0.0, None))[:, None] * q_vec.T) @ C
    eig_unobs, _ = _pbh_modes(A.T, Cw.T, pbh_tol)
    on_axis = eig_unobs[np.abs(eig_unobs.real) <= 10.0 * stab_tol]
    if on_axis.size:
        return (
            "no_stabilising_solution",
            f"eigenvalue(s) {_format_eigs(on_axis)} 1/s of A lie on the imaginary axis and are "
            f"unobservable in the cost (Q^1/2 C, A); no stabilising solution. Tried {tried}.",
        )
    if any(c.stabilising for c in candidates):
        return (
            "ill_conditioned",
            f"a stabilising candidate exists but no method met the residual tolerance. Tried {tried}.",
        )
    return "no_stabilising_solution", f"no method produced a stabilising solution. Tried {tried}."


def _lqr_solve_validated(A, B, C, Q, R, rtol, pbh_tol, stab_rtol) -> LQRResult:
    n, m = B.shape
    S = B @ np.linalg.solve(R, B.T)
    Qc = C.T @ Q @ C
    stab_tol = _stability_tolerance(A, stab_rtol)

    first = _evaluate_candidate("scipy_care", _solve_scipy_care(A, B, Qc, R), A, B, S, Qc, R, rtol, stab_tol)
    candidates = [first]
    if not first.passed:
        second = _evaluate_candidate(
            "hamiltonian_schur", _solve_hamiltonian_schur(A, S, Qc), A, B, S, Qc, R, rtol, stab_tol
        )
        candidates.append(second)
        if not second.passed:
            # A stabilising but inaccurate candidate is a good Newton start.
            starts = sorted((c for c in candidates if c.stabilising), key=lambda c: c.residual)
            if starts:
                candidates.append(_newton_kleinman(A, B, S, Qc, R, starts[0], rtol, stab_tol))

    winner = next((c for c in candidates if c.passed), None)
    if winner is not None:
        fallback = winner is not first
        return LQRResult(
            G=winner.G,
            P=winner.P,
            status="ok_fallback" if fallback else "ok",
            method=winner.method,
            residual=winner.residual,
            closed_loop_abscissa=winner.abscissa,
            message=(f"scipy_care rejected ({first.reason}); {winner.method} passed" if fallback else "converged"),
        )
    status, message = _diagnose(A, B, C, Q, candidates, pbh_tol, stab_tol)
    finite = [c for c in candidates if c.P is not None]
    best = min(finite, key=lambda c: c.residual) if finite else None
    return _failed_result(n, m, status, [c.method for c in candidates], best, message)


def lqr_solve(A, B, C, Q, R, *, rtol=1e-8, pbh_tol=1e-8, stab_rtol=1e-10) -> LQRResult:
    """Steady-state LQR with output weighting, checked and with a fallback.

    Minimises ``J = integral (y'Qy + u'Ru) dt`` with ``y = C x`` subject to
    ``x' = A x + B u``.  The stabilising solution ``P`` of

    ``P A + A'P + C'QC - P B R^-1 B' P = 0``

    gives ``u = G x`` with ``G = -R^-1 B' P`` and ``J = X0' P X0``.

    Method 1 is :func:`scipy.linalg.solve_continuous_are`.  Its output is
    checked (finite, symmetric, normalised residual ``<= rtol``, ``A + B G``
    stable with margin ``stab_rtol * ||A||_F``) because near uncontrollable
    modes it can raise or silently return a wrong ``P``.  If it fails,
    method 2 takes the stable invariant subspace of the balanced Hamiltonian
    from an ordered real Schur form; a stabilising but inaccurate candidate is
    then refined by Newton-Kleinman iterations.  If all fail, the PBH test
    says why.

    Parameters
    ----------
    A : array_like, shape (n, n)
        State matrix [1/s].
    B : array_like, shape (n, m) or (n,)
        Input matrix [state units / (input units * s)].
    C : array_like, shape (ny, n)
        Weighted-output matrix [output units / state units].
    Q : array_like, shape (ny, ny)
        Symmetric positive semi-definite output weight.
    R : float or array_like, shape (m, m)
        Positive (definite) input weight.
    rtol : float, optional
        Accepted normalised Riccati residual [-].
    pbh_tol : float, optional
        Relative tolerance of the PBH test used in the diagnosis [-].
    stab_rtol : float, optional
        Required closed-loop stability margin relative to ``||A||_F`` [-].

    Returns
    -------
    LQRResult
        Gain, Riccati solution, status and diagnostics.  Never raises for
        numerical trouble.

    Raises
    ------
    ValueError
        For non-finite entries, wrong shapes, ``R <= 0`` or ``Q`` not
        symmetric positive semi-definite.
    """
    A = _validate_square(A, "A")
    B = _validate_input_matrix(B, A.shape[0])
    C, Q, R = _validate_weights(C, Q, R, A.shape[0], B.shape[1])
    return _lqr_solve_validated(A, B, C, Q, R, rtol, pbh_tol, stab_rtol)


# --------------------------------------------------------------------------
# Batched kernel
# --------------------------------------------------------------------------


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
                abscissa[k] = _abscissa(Acl[k])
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


def _lqr_solve_batch_validated(A, B, C, Q, R, rtol, pbh_tol, stab_rtol) -> LQRBatchResult:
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
    status = np.full(N, "ok", dtype=_STATUS_DTYPE)
    method = np.full(N, "hamiltonian_eig_batch", dtype=_METHOD_DTYPE)
    P = np.where(passed[:, None, None], P, np.nan)
    G = np.where(passed[:, None, None], G, np.nan)
    for k in np.flatnonzero(~passed):
        single = _lqr_solve_validated(A[k], Bs[k] if B.ndim == 3 else B, C, Q, R, rtol, pbh_tol, stab_rtol)
        P[k], G[k] = single.P, single.G
        status[k], method[k] = single.status, single.method
        residual[k], abscissa[k] = single.residual, single.closed_loop_abscissa
    return LQRBatchResult(G=G, P=P, status=status, residual=residual, method=method, closed_loop_abscissa=abscissa)


def lqr_solve_batch(A_stack, B, C, Q, R, *, rtol=1e-8, pbh_tol=1e-8, stab_rtol=1e-10) -> LQRBatchResult:
    """Steady-state LQR for a stack of state matrices, vectorised.

    Fast path, over the whole stack at once: eigen-decomposition of the
    Hamiltonians ``H = [[A, -B R^-1 B'], [-C'QC, -A']]``, the ``n``
    eigenvectors with ``Re < 0`` give ``[X1; X2]`` and ``P = Re(X2 X1^-1)``.
    A point passes if exactly ``n`` Hamiltonian eigenvalues are stable,
    ``P`` is finite, real and symmetric to ``rtol``, its normalised residual
    is ``<= rtol`` and ``A + B G`` is stable (batched ``eigvals``).  Every
    other point is re-solved by :func:`lqr_solve`, so its fallback and
    diagnosis apply.  Each point's arithmetic does not depend on the other
    points in the stack, so any chunking of a grid gives identical results.

    Parameters
    ----------
    A_stack : array_like, shape (N, n, n)
        State matrices [1/s].
    B : array_like, shape (n, m), (n,) or (N, n, m)
        Input matrix, shared or one per point.
    C, Q, R
        As in :func:`lqr_solve`, shared by all points.
    rtol, pbh_tol, stab_rtol : float, optional
        As in :func:`lqr_solve`.

    Returns
    -------
    LQRBatchResult
        ``G`` (N, m, n), ``P`` (N, n, n), ``status`` (N,), ``residual`` (N,),
        ``method`` (N,) and ``closed_loop_abscissa`` (N,).

    Raises
    ------
    ValueError
        For bad input, as in :func:`lqr_solve`.
    """
    A = _as_real_array(A_stack, "A_stack")
    if A.ndim != 3 or A.shape[1] != A.shape[2] or A.shape[1] == 0:
        raise ValueError(f"A_stack must have shape (N, n, n), got shape {A.shape}")
    N, n, _ = A.shape
    B = _validate_input_matrix(B, n, allow_stack=True)
    if B.ndim == 3 and B.shape[0] != N:
        raise ValueError(f"B has a leading axis of {B.shape[0]} systems but A_stack has {N}")
    C, Q, R = _validate_weights(C, Q, R, n, B.shape[-1])
    return _lqr_solve_batch_validated(A, B, C, Q, R, rtol, pbh_tol, stab_rtol)


# --------------------------------------------------------------------------
# Design x airspeed cost grid
# --------------------------------------------------------------------------


def _cost_grid_rows(A0, A1, A2, B, C, Q, R, U, X0, rtol, pbh_tol, stab_rtol, max_batch_points):
    """J and status for a contiguous block of designs (runs in-process or in a worker)."""
    M, n, _ = A0.shape
    K = U.size
    J = np.empty((M, K))
    status = np.empty((M, K), dtype=_STATUS_DTYPE)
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
            res = _lqr_solve_batch_validated(A, Bk, C, Q, R, rtol, pbh_tol, stab_rtol)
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
    equations of the whole grid are solved with :func:`lqr_solve_batch`.

    Parameters
    ----------
    A0_stack, A1_stack, A2_stack : array_like, shape (M, n, n)
        Polynomial coefficients of ``A(U)`` per design [1/time unit; the caller's time].
    B_stack : array_like, shape (M, n, m) or (n, m)
        Input matrix per design (or shared).
    C, Q, R
        As in :func:`lqr_solve`, shared by all points.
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
        As in :func:`lqr_solve`.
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
        Entries of :data:`LQR_STATUSES`.
    """
    A0 = _as_real_array(A0_stack, "A0_stack")
    if A0.ndim != 3 or A0.shape[1] != A0.shape[2] or A0.shape[0] == 0 or A0.shape[1] == 0:
        raise ValueError(f"A0_stack must have shape (M, n, n), got shape {A0.shape}")
    A1 = _as_real_array(A1_stack, "A1_stack")
    A2 = _as_real_array(A2_stack, "A2_stack")
    for name, arr in (("A1_stack", A1), ("A2_stack", A2)):
        if arr.shape != A0.shape:
            raise ValueError(f"{name} must have the shape of A0_stack {A0.shape}, got {arr.shape}")
    M, n, _ = A0.shape
    B = _validate_input_matrix(B_stack, n, name="B_stack", allow_stack=True)
    if B.ndim == 2:
        B = np.broadcast_to(B, (M,) + B.shape)
    elif B.shape[0] != M:
        raise ValueError(f"B_stack must have {M} designs on its leading axis, got shape {B.shape}")
    C, Q, R = _validate_weights(C, Q, R, n, B.shape[-1])
    U = _as_real_array(U_values, "U_values")
    if U.ndim != 1 or U.size == 0:
        raise ValueError(f"U_values must be a non-empty 1-D array, got shape {U.shape}")
    x0 = _as_initial_state(X0, n)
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
    status = np.empty((M, U.size), dtype=_STATUS_DTYPE)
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


# --------------------------------------------------------------------------
# PBH test
# --------------------------------------------------------------------------


def _pbh_modes(A, B, tol):
    n = A.shape[0]
    b_norm = np.linalg.norm(B, "fro")
    lam_all, W_all = sla.eig(A, left=True, right=False)
    if b_norm == 0.0:
        return lam_all, W_all / np.linalg.norm(W_all, axis=0)
    a_norm = np.linalg.norm(A, "fro")
    scale = a_norm if a_norm > 0.0 else b_norm
    # Scale B to the size of A so that one singular value measures both
    # ||w'(A - lam I)|| / ||A|| and |w'B| / ||B||.
    Bs = B * (scale / b_norm)
    found_vecs = []
    found_eigs = []
    for lam in lam_all:
        U, s, _ = np.linalg.svd(np.hstack([A - lam * np.eye(n), Bs]))
        small = s[:n] <= tol * scale
        for w in U[:, :n][:, small].T:
            found_vecs.append(w)
            found_eigs.append(lam)
    if not found_vecs:
        return np.empty(0, dtype=complex), np.empty((n, 0), dtype=complex)
    # A repeated eigenvalue is visited once per copy: keep an orthonormal basis
    # of the vectors found near each eigenvalue, no more than its multiplicity.
    found_eigs = np.asarray(found_eigs)
    W = np.array(found_vecs).T
    cluster_tol = 1e-6 * scale
    used = np.zeros(found_eigs.size, dtype=bool)
    out_eigs, out_vecs = [], []
    for i in range(found_eigs.size):
        if used[i]:
            continue
        group = (~used) & (np.abs(found_eigs - found_eigs[i]) <= cluster_tol)
        used |= group
        multiplicity = int(np.count_nonzero(np.abs(lam_all - found_eigs[i]) <= cluster_tol))
        Ug, sg, _ = np.linalg.svd(W[:, group], full_matrices=False)
        rank = min(int(np.count_nonzero(sg > 1e-4 * sg[0])), multiplicity)
        for w in Ug[:, :rank].T:
            out_vecs.append(w)
            out_eigs.append(np.vdot(w, A @ w))  # Rayleigh quotient: the mode B misses
    return np.asarray(out_eigs, dtype=complex), np.array(out_vecs, dtype=complex).T


def pbh_uncontrollable_modes(A, B, tol=1e-8):
    """Eigenvalues of ``A`` that ``B`` cannot reach (Popov-Belevitch-Hautus test).

    An eigenvalue ``lam`` is uncontrollable when a unit left eigenvector
    ``w`` (``w^H A = lam w^H``) satisfies ``|w^H B| <= tol ||B||``.  It is
    evaluated as a rank test on ``[A - lam I, B ||A||/||B||]``, whose small
    singular values (``<= tol ||A||_F``) give exactly such ``w``; this also
    handles repeated eigenvalues, where a single input always misses part of
    the eigenspace.

    Parameters
    ----------
    A : array_like, shape (n, n)
        State matrix [1/s].
    B : array_like, shape (n, m) or (n,)
        Input matrix.
    tol : float, optional
        Relative tolerance [-].

    Returns
    -------
    eigenvalues : ndarray of complex, shape (k,)
        Uncontrollable eigenvalues [1/s] (Rayleigh quotients of ``w``).
    left_eigenvectors : ndarray of complex, shape (n, k)
        Unit left eigenvectors ``w``, one column per eigenvalue.
    """
    A = _validate_square(A, "A")
    B = _validate_input_matrix(B, A.shape[0])
    if not tol > 0:
        raise ValueError(f"tol must be positive, got {tol}")
    return _pbh_modes(A, B, tol)


# --------------------------------------------------------------------------
# SISO zeros
# --------------------------------------------------------------------------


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


def _minimal_siso(A, b, c):
    tol = A.shape[0] ** 2 * _EPS
    V = _krylov_basis(A, b, tol)
    A, b, c = V.T @ A @ V, V.T @ b, c @ V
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


def _balance_siso(A, b, c):
    """Diagonal similarity (powers of 2, exact) evening out row and column norms."""
    _, (scale, _) = sla.matrix_balance(A, permute=False, separate=True)
    return A * (scale[None, :] / scale[:, None]), b / scale, c * scale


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


def _transfer_function(A, b, c, d, s):
    """``G(s)`` and the rounding-error level of the final dot product ``c x + d``."""
    n = A.shape[0]
    try:
        x = np.linalg.solve(s * np.eye(n) - A, b.astype(complex))
    except np.linalg.LinAlgError:  # s is exactly a pole
        return complex(np.inf), 0.0
    noise = 10 * (n + 1) * _EPS * (np.abs(c) @ np.abs(x) + abs(d))
    return complex(c @ x + d), float(noise)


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
        Input vector.
    c : array_like, shape (n,) or (1, n)
        Output vector.
    d : float, optional
        Feedthrough.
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
    A = _validate_square(A, "A")
    n_full = A.shape[0]
    b = _as_real_array(b, "b")
    if b.shape not in ((n_full,), (n_full, 1)):
        raise ValueError(f"b must have shape (n,) or (n, 1) with n = {n_full}, got shape {b.shape}")
    c = _as_real_array(c, "c")
    if c.shape not in ((n_full,), (1, n_full)):
        raise ValueError(f"c must have shape (n,) or (1, n) with n = {n_full}, got shape {c.shape}")
    d = _as_real_array(d, "d")
    if d.size != 1:
        raise ValueError(f"d must be a scalar, got shape {d.shape}")
    b, c, d = b.reshape(n_full), c.reshape(n_full), float(d.reshape(()))

    # Balancing is exact (powers of 2) and changes no zero, but keeps the rank
    # and Markov decisions and the QZ step well scaled.  The relative degree is
    # decided here, before the orthogonal reduction adds rounding errors that
    # the reduced matrices' norms no longer reflect.
    A, b, c = _balance_siso(A, b, c)
    r, _ = _markov_relative_degree(A, b, c, d)
    if minimal:
        A, b, c = _minimal_siso(A, b, c)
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
    for i, zi in enumerate(z):
        size = max(abs(zi), s_floor)
        h = 1e-3 * size
        g0, noise0 = _transfer_function(A, b, c, d, zi)
        ring, ring_noise = max(
            (abs(g), noise) for g, noise in (_transfer_function(A, b, c, d, zi + h * e) for e in (1, 1j, -1, -1j))
        )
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
