"""The statuses an LQR solve reports, and which of them give a usable law.

Derivation: paper/model.md §9 (the checked Riccati solve).

Numerical trouble in a Riccati solve never raises: it is reported as one of
:data:`LQR_STATUSES`, so that grids and tables can store it. This module is the one
definition of those strings and of "usable" (:func:`is_usable_lqr_status`); it imports
numpy only, so that plotting and claim code can read statuses without scipy.
"""

from __future__ import annotations

import numpy as np

__all__ = ["LQR_STATUSES", "LQR_USABLE_STATUSES", "LQR_STATUS_DTYPE", "is_usable_lqr_status"]

#: Every status an LQR solve can report.
#:
#: ``"ok"``
#:     The first method (``scipy.linalg.solve_continuous_are``, or the batched
#:     Hamiltonian eigen-solver of :func:`aeroservo.linalg.cost_grid_kernel.solve_riccati_batch`)
#:     passed all checks.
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
LQR_USABLE_STATUSES = ("ok", "ok_fallback")

#: numpy string dtype wide enough for every status, so that status arrays built in
#: different processes have identical dtypes.
LQR_STATUS_DTYPE = f"<U{max(len(s) for s in LQR_STATUSES)}"


def is_usable_lqr_status(status):
    """Whether an LQR status gives a usable gain and Riccati solution.

    Parameters
    ----------
    status : str or array_like of str
        Entries of :data:`LQR_STATUSES` (a table column, say); any other string counts
        as not usable.

    Returns
    -------
    bool or ndarray of bool
        A bool for a single string, else a mask of the shape of ``status``.
    """
    if isinstance(status, str):
        return status in LQR_USABLE_STATUSES
    return np.isin(np.asarray(status, dtype=str), LQR_USABLE_STATUSES)
