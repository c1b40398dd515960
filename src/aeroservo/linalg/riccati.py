"""Checked steady-state LQR Riccati solves, their diagnosis, and the PBH test.

Derivation: paper/model.md §9 (the paper's Eqs. 7-10).

The functions here know nothing about wings: they take the state-space matrices of
``x' = A x + B u`` (time in seconds) and return small result objects.

* :func:`solve_riccati` -- one Riccati solve with checks, fallback solvers (ordered Schur
  form of the Hamiltonian, Newton-Kleinman refinement) and a diagnosis when no
  stabilising solution exists.
* :func:`pbh_uncontrollable_modes` -- Popov-Belevitch-Hautus test.

Numerical trouble never raises: it is reported through a status string
(:data:`aeroservo.linalg.lqr_status.LQR_STATUSES`) and NaN-filled arrays, so that grids can
store it. Invalid input raises :class:`ValueError` naming the offending argument
(:mod:`aeroservo.linalg.matrix_checks`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import scipy.linalg as sla

from .lqr_status import is_usable_lqr_status
from .matrix_checks import input_matrix, lqr_weights, square_matrix, state_vector

__all__ = ["RiccatiSolution", "solve_riccati", "spectral_abscissa", "pbh_uncontrollable_modes"]

_EPS = np.finfo(float).eps


@dataclass(frozen=True)
class RiccatiSolution:
    """Outcome of one checked steady-state LQR Riccati solve (:func:`solve_riccati`).

    Attributes
    ----------
    G : ndarray, shape (m, n)
        State-feedback gain of ``u = G x`` [input units per state unit].
        NaN-filled when the solve failed.
    P : ndarray, shape (n, n)
        Stabilising solution of ``P A + A'P + C'QC - P B R^-1 B' P = 0``
        [cost units * s / state units**2].  NaN-filled on failure.
    status : str
        One of :data:`aeroservo.linalg.lqr_status.LQR_STATUSES`.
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
        """True when ``G`` and ``P`` are usable (:func:`aeroservo.linalg.lqr_status.is_usable_lqr_status`)."""
        return is_usable_lqr_status(self.status)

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
        x0 = state_vector(X0, self.P.shape[0])
        if not self.ok:
            return float("nan")
        return float(x0 @ self.P @ x0)


def _stability_tolerance(A: np.ndarray, stab_rtol: float) -> float:
    # Eigenvalues are only known to about eps*||A||; demand a margin above that.
    return stab_rtol * np.linalg.norm(A, "fro")


def spectral_abscissa(M: np.ndarray) -> float:
    """``max Re eig(M)`` [1/s for a state matrix in seconds]; NaN when the eigen-solver fails.

    Parameters
    ----------
    M : ndarray, shape (n, n)
        A (closed-loop) state matrix [1/s].
    """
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
    abscissa = spectral_abscissa(A + B @ G)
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


def _failed_result(n, m, status, methods, best: _Candidate | None, message) -> RiccatiSolution:
    return RiccatiSolution(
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


def _solve_validated(A, B, C, Q, R, rtol, pbh_tol, stab_rtol) -> RiccatiSolution:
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
        return RiccatiSolution(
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


def solve_riccati(A, B, C, Q, R, *, rtol=1e-8, pbh_tol=1e-8, stab_rtol=1e-10) -> RiccatiSolution:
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
        Symmetric positive semi-definite output weight [1/output unit**2].
    R : float or array_like, shape (m, m)
        Positive (definite) input weight [1/input unit**2].
    rtol : float, optional
        Accepted normalised Riccati residual [-].
    pbh_tol : float, optional
        Relative tolerance of the PBH test used in the diagnosis [-].
    stab_rtol : float, optional
        Required closed-loop stability margin relative to ``||A||_F`` [-].

    Returns
    -------
    RiccatiSolution
        Gain, Riccati solution, status and diagnostics.  Never raises for
        numerical trouble.

    Raises
    ------
    ValueError
        For non-finite entries, wrong shapes, ``R <= 0`` or ``Q`` not
        symmetric positive semi-definite.
    """
    A = square_matrix(A, "A")
    B = input_matrix(B, A.shape[0])
    C, Q, R = lqr_weights(C, Q, R, A.shape[0], B.shape[1])
    return _solve_validated(A, B, C, Q, R, rtol, pbh_tol, stab_rtol)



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
        Input matrix [state units per time unit per input unit].
    tol : float, optional
        Relative tolerance [-].

    Returns
    -------
    eigenvalues : ndarray of complex, shape (k,)
        Uncontrollable eigenvalues [1/s] (Rayleigh quotients of ``w``).
    left_eigenvectors : ndarray of complex, shape (n, k)
        Unit left eigenvectors ``w``, one column per eigenvalue.
    """
    A = square_matrix(A, "A")
    B = input_matrix(B, A.shape[0])
    if not tol > 0:
        raise ValueError(f"tol must be positive, got {tol}")
    return _pbh_modes(A, B, tol)
