"""Flutter and divergence boundaries, and the stability index of Eq. 15.

Derivation: paper/model.md §11-§12 (the paper's Eqs. 15-16).

Crossings are found algebraically, not by sampling: ``A(U) = A0 + U A1 + U**2 A2`` has a
real eigenvalue at zero where ``det A(U) = 0`` (divergence) and a pair ``±i omega`` where
its bialternate sum ``2A(U) ⊙ I`` (eigenvalues ``lambda_i + lambda_j``, i < j) is singular
(flutter). Both are quadratic eigenvalue problems in ``U`` whose real roots are every
candidate in the range, so a hump (a mode that goes unstable and recovers) cannot slip
between sample points. Each candidate is then confirmed and polished by a bracketed
root-find on the real part of the eigenvalue itself, and the whole result is
cross-checked against the count of unstable eigenvalues on a sweep.
"""
from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache

import numpy as np
import pandas as pd
from scipy import linalg, optimize

from .models import check_model

__all__ = [
    "Crossing",
    "StabilityBoundaries",
    "stability_boundaries",
    "stable_up_to_from",
    "bialternate_sum",
    "KS_SETS",
    "unstable_step",
    "TIME_UNITS",
    "ks_members",
    "stability_index",
    "boundaries_table",
]

#: Eigenvalues a crossing of each kind moves across the imaginary axis: a complex pair for
#: flutter, one real eigenvalue for divergence.
_CROSSING_SIZE: Mapping[str, int] = {"flutter": 2, "divergence": 1}
_CROSSING_SIGN: Mapping[str, int] = {"onset": 1, "recovery": -1}


def unstable_step(kind: str, direction: str) -> int:
    """Change of the number of unstable eigenvalues as the airspeed rises through a crossing.

    Parameters
    ----------
    kind : {"flutter", "divergence"}
        A flutter crossing moves a complex pair, a divergence crossing one real eigenvalue.
    direction : {"onset", "recovery"}
        Onset adds them to the unstable count, recovery removes them.

    Returns
    -------
    int
        +2, +1, -1 or -2.
    """
    if kind not in _CROSSING_SIZE:
        raise ValueError(f"invalid crossing kind = {kind!r}: must be one of {list(_CROSSING_SIZE)}")
    if direction not in _CROSSING_SIGN:
        raise ValueError(f"invalid crossing direction = {direction!r}: must be one of {list(_CROSSING_SIGN)}")
    return _CROSSING_SIGN[direction] * _CROSSING_SIZE[kind]


#: Crossings are sought in (U_FLOOR * min(U_max, FLOOR_SCALE), U_max]; U = 0 itself is a
#: degenerate point. The floor stops growing beyond FLOOR_SCALE so that a wide range does not
#: swallow a low-speed crossing.
U_FLOOR = 1e-6
#: Points of the unstable-count sweep that cross-checks the crossings (config ``stability.sweep_points``).
SWEEP_POINTS = 400
FLOOR_SCALE = 100.0
#: Low-speed points added geometrically below the linear sweep of the cross-check, so that a
#: crossing missed below its first point cannot hide in the starting count: one for every
#: LOW_SWEEP_RATIO linear points (40 for the default 400), at least LOW_SWEEP_MIN.
LOW_SWEEP_RATIO = 10
LOW_SWEEP_MIN = 10
#: Largest ``||V^T A W|| / ||A||`` (Frobenius) with which the states ``W`` that nothing sees count as
#: decoupled from the rest ``V``; an LQR gain leaves ~1e-16. The candidates move by about this
#: much relative, far inside the polishing's 1e-7 bracket.
DECOUPLING_RTOL = 1e-10


@dataclass(frozen=True)
class Crossing:
    """One eigenvalue crossing of the imaginary axis.

    Attributes
    ----------
    U : float
        Nondimensional airspeed ``U/(b omega_h)`` of the crossing [-].
    kind : {"flutter", "divergence"}
    direction : {"onset", "recovery"}
        Onset: the mode becomes unstable as U increases; recovery: it becomes stable again.
    frequency : float
        ``|Im lambda|`` at the crossing [rad/s] (0 for divergence).
    """

    U: float
    kind: str
    direction: str
    frequency: float


@dataclass(frozen=True)
class StabilityBoundaries:
    """Every crossing in ``(0, U_max]`` with the bookkeeping that explains it.

    Attributes
    ----------
    crossings : tuple of Crossing
        Sorted by airspeed.
    U_max : float
        Upper end of the airspeed range ``U/(b omega_h)`` [-].
    unstable_at_start : int
        Number of eigenvalues with positive real part just above U = 0 (non-zero when a
        fixed feedback gain destabilises the slow end of the range).
    consistent : bool
        Whether the crossings explain the unstable-eigenvalue count on an independent sweep.
    message : str
    """

    crossings: tuple[Crossing, ...]
    U_max: float
    unstable_at_start: int
    consistent: bool
    message: str = ""

    def first(self, kind: str, direction: str = "onset") -> float:
        """Lowest airspeed of a crossing of this kind and direction (inf if none)."""
        speeds = [c.U for c in self.crossings if c.kind == kind and c.direction == direction]
        return min(speeds) if speeds else np.inf

    @property
    def stable_up_to(self) -> float:
        """Highest speed up to which the system is stable without interruption from U = 0 [-]."""
        return stable_up_to_from(0.0, self.unstable_at_start, self.crossings)

    def frame(self) -> pd.DataFrame:
        """Crossings as a table with columns ``U [-], kind, direction, frequency [rad/s]``."""
        return pd.DataFrame(
            {
                "U [-]": [c.U for c in self.crossings],
                "kind": [c.kind for c in self.crossings],
                "direction": [c.direction for c in self.crossings],
                "frequency [rad/s]": [c.frequency for c in self.crossings],
            }
        )


def stable_up_to_from(U_low: float, unstable_at_start: int, crossings) -> float:
    """Highest speed up to which the system is stable without interruption from ``U_low`` [-].

    ``U_low`` itself when the system is unstable there (the envelope is empty); ``inf`` when no
    onset follows. The one definition behind :attr:`StabilityBoundaries.stable_up_to`
    (``U_low = 0``) and the Fig. 6 checks' envelope reading (paper/model.md §16).

    Parameters
    ----------
    U_low : float
        Lower end of the speed range ``U/(b omega_h)`` [-].
    unstable_at_start : int
        Unstable eigenvalues just above U = 0.
    crossings : iterable
        Objects with ``U``, ``kind`` and ``direction`` (:class:`Crossing`, or a crossings
        table's rows as namedtuples with those names).
    """
    crossings = list(crossings)
    count = int(unstable_at_start) + sum(unstable_step(c.kind, c.direction) for c in crossings if c.U <= U_low)
    if count > 0:
        return float(U_low)
    onsets = [c.U for c in crossings if c.direction == "onset" and c.U > U_low]
    return float(min(onsets)) if onsets else np.inf


def bialternate_sum(A: np.ndarray) -> np.ndarray:
    """The bialternate sum ``2A ⊙ I`` of a square matrix.

    Its eigenvalues are ``lambda_i + lambda_j`` for ``i < j`` (Stéphanos/Fuller), so it is
    singular exactly when two eigenvalues of ``A`` sum to zero, e.g. a pair ``±i omega``.
    Returned for the index pairs ``(p, q)``, ``p > q``, in ``numpy.tril_indices(n, -1)`` order.

    Parameters
    ----------
    A : ndarray, shape (n, n)
        Square matrix (e.g. a state matrix [1/s]).
    """
    A = np.asarray(A)
    n = A.shape[-1]
    PR, QS, PS, QR, eye_QS, eye_PR, eye_QR, eye_PS = _bialternate_terms(n)
    flat = A.reshape(*A.shape[:-2], n * n)
    return (flat[..., PR] * eye_QS + eye_PR * flat[..., QS]
            - flat[..., PS] * eye_QR - eye_PS * flat[..., QR])


@lru_cache(maxsize=None)
def _bialternate_terms(n):
    """Flat indices of the entries ``(P, R), (Q, S), (P, S), (Q, R)`` of an n x n matrix that
    :func:`bialternate_sum` combines, and the identity's entries there (read-only; the same
    for every matrix of that size, so built once)."""
    p, q = np.tril_indices(n, -1)
    P, Q, R, S = p[:, None], q[:, None], p[None, :], q[None, :]
    eye = np.eye(n)
    terms = (P * n + R, Q * n + S, P * n + S, Q * n + R, eye[Q, S], eye[P, R], eye[Q, R], eye[P, S])
    for t in terms:
        t.setflags(write=False)
    return terms


def _quadratic_real_roots(M0, M1, M2, U_max, imag_tol=1e-6):
    """Real roots in (U_floor, U_max] of ``det(M0 + U M1 + U^2 M2) = 0`` by a linearisation of
    the size of ``M0`` plus the nonzero rows (or columns) of ``M2`` (paper/model.md §11).

    Roots below :func:`_floor` are dropped: at U = 0 the lag states (and the aircraft's
    unsprung body pitch) have zero eigenvalues, which show up as roots of order 1e-20.
    """
    lam = linalg.eigvals(*_linear_pencil(M0, M1, M2))
    lam = lam[np.isfinite(lam)]
    scale = np.maximum(1.0, np.abs(lam))
    real = lam[np.abs(lam.imag) <= imag_tol * scale].real
    return np.sort(real[(real > _floor(U_max)) & (real <= U_max * (1 + 1e-9))])


def _linear_pencil(M0, M1, M2):
    """A pencil ``(L, R)`` whose finite eigenvalues are the roots of ``det(M0 + U M1 + U^2 M2)``.

    ``M2`` has few nonzero rows (only some states' equations carry U**2 terms, and their
    bialternate sums keep that sparsity), so with ``y = U M2[r] x`` for those rows ``r``,
    ``(M0 + U M1) x + U E y = 0`` and ``U M2[r] x = y`` (``E`` the identity's columns ``r``)
    is linear in U and of size ``m + len(r)``, against the companion form's ``2m`` (for the
    Roger aircraft's flutter pencil 201 against 306: about a third of the QZ's flops). Columns
    are used instead when fewer are nonzero (the determinant of the transpose).
    """
    rows = np.flatnonzero(np.any(M2 != 0, axis=1))
    cols = np.flatnonzero(np.any(M2 != 0, axis=0))
    if cols.size < rows.size:
        M0, M1, M2, rows = M0.T, M1.T, M2.T, cols
    m, k = M0.shape[0], rows.size
    # L z = U R z with z = (x, y): L = [[M0, 0], [0, -I]], R = -[[M1, E], [M2[r], 0]]
    L, R = np.zeros((m + k, m + k)), np.zeros((m + k, m + k))
    L[:m, :m], L[m:, m:] = M0, -np.eye(k)
    R[:m, :m], R[m:, :m] = -M1, -M2[rows]
    R[rows, m + np.arange(k)] = -1.0
    return L, R


def _decoupled_blocks(A0, A1, A2, unobservable):
    """Coefficient triples whose crossings together are those of ``A(U)`` (paper/model.md §11).

    The whole system, or, when the states spanned by the orthonormal ``unobservable`` stay among
    themselves for the three matrices (the closed loop's too: within :data:`DECOUPLING_RTOL`),
    the system on those states and on their complement ``V``. In the basis ``[V, W]`` ``A(U)``
    is then block triangular, so its eigenvalues are the two blocks' and every crossing is one
    block's: the Roger aircraft's flutter pencil shrinks from 201 to 96 (the minimal form's) and
    15. Each candidate is still confirmed and polished on ``A(U)`` itself, so the tolerance
    bounds only how far a candidate can move.
    """
    if unobservable is None:
        return [(A0, A1, A2)]
    W = unobservable
    # V: the identity's columns off W's rows (so M2 keeps its few nonzero rows), then W's
    # complement on those rows
    touched = np.any(W != 0, axis=1)
    complement = np.zeros((W.shape[0], touched.sum() - W.shape[1]))
    complement[touched] = np.linalg.svd(W[touched].T)[2][W.shape[1]:].T
    V = np.hstack([np.eye(W.shape[0])[:, ~touched], complement])
    if any(np.linalg.norm(V.T @ A @ W) > DECOUPLING_RTOL * np.linalg.norm(A) for A in (A0, A1, A2)):
        return [(A0, A1, A2)]  # e.g. a gain that feeds those states back
    return [tuple(V.T @ A @ V for A in (A0, A1, A2)), tuple(W.T @ A @ W for A in (A0, A1, A2))]


def _floor(U_max):
    """Lowest airspeed at which crossings are sought [-]."""
    return U_FLOOR * min(U_max, FLOOR_SCALE)


def _matrix_scale(A0, A1, A2):
    """The bound ``U -> max(||A0|| + U ||A1|| + U**2 ||A2||, 1)`` on ``||A(U)||_2`` [1/s], U scalar or array.

    The scale of the eigenvalues' rounding error; it grows like U**2, so tolerances taken at
    U_max would hide every mode whose real part is small at lower speeds. The three norms are
    taken once, here, by one stacked SVD (the same LAPACK call per matrix as one norm each).
    """
    n0, n1, n2 = np.linalg.norm(np.stack([A0, A1, A2]), 2, axis=(1, 2))

    def scale(U):
        U = np.asarray(U, dtype=float)
        return np.maximum(n0 + U * n1 + U * U * n2, 1.0)
    return scale


def _tracked_real_part(coeffs_A, target):
    """Real part of the eigenvalue of A(U) nearest ``target`` (continuous near a simple crossing).

    Each speed's eigenvalues are computed once: brentq evaluates the bracket's ends again, and
    the polished root is usually its last point.
    """
    seen = {}

    def g(U):
        if U not in seen:
            ev = np.linalg.eigvals(coeffs_A(U))
            seen[U] = ev[np.argmin(np.abs(ev - target))]
        return seen[U]
    return g


def _polish(A_of_U, U_c, lam_c, U_max):
    """Confirm a candidate crossing and locate it to ~1e-12; None if it is not a crossing.

    The bracket stays above :func:`_floor`: a candidate just above it must not be polished
    into a root below it (an eigenvalue that leaves zero at U = 0 is unstable at the start).
    """
    g = _tracked_real_part(A_of_U, lam_c)
    for delta in (1e-7, 1e-6, 1e-5, 1e-4):
        lo, hi = max(U_c - delta * max(1.0, U_c), _floor(U_max)), min(U_c + delta * max(1.0, U_c), U_max)
        glo, ghi = g(lo), g(hi)
        # the bracket must follow the same eigenvalue: both ends near the candidate
        if glo.real * ghi.real < 0:
            root = optimize.brentq(lambda U: g(U).real, lo, hi, xtol=1e-13, rtol=1e-14, maxiter=200)
            direction = "onset" if ghi.real > glo.real else "recovery"
            return root, g(root), direction
    return None  # the real part touches zero without changing sign: not a crossing


def _count_unstable(A0, A1, A2, U, scale):
    """Eigenvalues of ``A(U)`` with ``Re > 1e-12 ||A(U)||`` (accurate to ~1e-15 ||A||), per speed;
    ``scale`` is :func:`_matrix_scale` of the three matrices."""
    ev = np.linalg.eigvals(A0 + U[:, None, None] * A1 + (U**2)[:, None, None] * A2)
    tol = 1e-12 * scale(U)
    return (ev.real > tol[:, None]).sum(axis=-1)


def _cross_check_speeds(U_max, sweep_points):
    """Sweep of the independent count: geometric from the floor, then linear up to ``U_max`` [-].

    The low part has one point for every :data:`LOW_SWEEP_RATIO` linear ones (at least
    :data:`LOW_SWEEP_MIN`), so a coarser sweep (the search's 40 points) checks fewer low speeds too.
    """
    linear = np.linspace(U_max / sweep_points, U_max, sweep_points)
    low_points = max(LOW_SWEEP_MIN, sweep_points // LOW_SWEEP_RATIO)
    low = np.geomspace(10 * _floor(U_max), linear[0], low_points + 1)[:-1]
    return np.concatenate([low[low < linear[0]], linear])


def stability_boundaries(model, U_max: float, gain=None, *, sweep_points: int = SWEEP_POINTS) -> StabilityBoundaries:
    """Every airspeed in ``(0, U_max]`` where an eigenvalue crosses the imaginary axis.

    Parameters
    ----------
    model : Airfoil or Aircraft
        Anything with ``coefficients()`` returning a :class:`~aeroservo.physics.models.PolynomialStateSpace`.
    U_max : float
        Upper end of the airspeed range ``U/(b omega_h)`` [-]. Far beyond the crossings
        (above about 1e3 for the airfoil) a mode whose real part decays towards zero falls
        below the count's rounding tolerance, and ``consistent`` turns False: it is never
        True on crossings the count does not confirm.
    gain : ndarray of shape (1, n), optional
        Fixed state feedback ``u = G x`` [rad per state unit] (closed loop ``A(U) + B G``); open
        loop if None.
    sweep_points : int
        Points of the independent unstable-count sweep used as a cross-check.

    Returns
    -------
    StabilityBoundaries
        Crossings located to about 1e-10 in U, each with kind, direction and frequency.
    """
    U_max = float(U_max)
    if not (np.isfinite(U_max) and U_max > 0):
        raise ValueError(f"invalid U_max = {U_max!r}: must be a finite airspeed > 0")
    cs = check_model(model).coefficients()
    A0 = cs.A0
    if gain is not None:
        G = np.atleast_2d(np.asarray(gain, dtype=float))
        if G.shape != (1, A0.shape[0]):
            raise ValueError(f"invalid gain shape {G.shape}: must be (1, {A0.shape[0]})")
        if not np.all(np.isfinite(G)):
            raise ValueError("invalid gain: contains non-finite entries")
        A0 = A0 + cs.B @ G
    A1, A2 = cs.A1, cs.A2

    def A_of_U(U):
        return A0 + U * A1 + U * U * A2

    divergence, flutter = [], []
    for M0, M1, M2 in _decoupled_blocks(A0, A1, A2, cs.unobservable):
        divergence.extend(_quadratic_real_roots(M0, M1, M2, U_max))
        if M0.shape[0] > 1:
            flutter.extend(_quadratic_real_roots(bialternate_sum(M0), bialternate_sum(M1), bialternate_sum(M2), U_max))
    candidates = [(U, "divergence") for U in sorted(divergence)] + [(U, "flutter") for U in sorted(flutter)]

    scale = _matrix_scale(A0, A1, A2)
    crossings: list[Crossing] = []
    # every candidate's spectrum from one stacked eigvals (the same LAPACK call per matrix)
    spectra = np.linalg.eigvals(np.stack([A_of_U(U_c) for U_c, _ in candidates])) if candidates else ()
    for (U_c, kind), ev in zip(candidates, spectra):
        norm = scale(U_c)
        if kind == "divergence":
            near = ev[np.abs(ev.imag) <= 1e-8 * norm]
        else:
            near = ev[ev.imag > 1e-8 * norm]
        if near.size == 0:
            continue
        lam_c = near[np.argmin(np.abs(near.real))]
        # a pair lambda, -lambda off the axis also makes the bialternate sum singular: reject it
        if abs(lam_c.real) > 1e-5 * norm:
            continue
        polished = _polish(A_of_U, U_c, lam_c, U_max)
        if polished is None:
            continue
        root, lam, direction = polished
        freq = 0.0 if kind == "divergence" else abs(lam.imag)
        if any(abs(c.U - root) < 1e-9 * max(1.0, root) and c.kind == kind for c in crossings):
            continue
        crossings.append(Crossing(float(root), kind, direction, float(freq)))
    crossings.sort(key=lambda c: c.U)

    # Independent cross-check: unstable counts on a sweep must follow from the crossings.
    U_sweep = _cross_check_speeds(U_max, sweep_points)
    counts = _count_unstable(A0, A1, A2, U_sweep, scale)
    steps = [(c.U, unstable_step(c.kind, c.direction)) for c in crossings]
    start = int(counts[0]) - sum(n for U_c, n in steps if U_c < U_sweep[0])
    U_steps, n_steps = np.array([U for U, _ in steps]), np.array([n for _, n in steps], dtype=int)
    expected = start + (n_steps * (U_steps < U_sweep[:, None])).sum(axis=1)
    bad = np.flatnonzero(counts != expected)
    # right next to a crossing the real part is still below the count's tolerance; skip those points
    bad = [i for i in bad if not any(abs(U_sweep[i] - c.U) < 1e-4 * max(1.0, c.U) for c in crossings)]
    consistent = not bad
    message = "" if consistent else (
        f"unstable-eigenvalue count disagrees with the crossings at U = {U_sweep[bad[0]]:.6g} "
        f"(counted {counts[bad[0]]}, expected {expected[bad[0]]})")
    return StabilityBoundaries(tuple(crossings), U_max, max(start, 0), consistent, message)


#: Which eigenvalues the KS index of Eq. 15 sums over (assumption ``ks_set``, paper/model.md §16.17):
#: every eigenvalue, or each conjugate pair once (and each real eigenvalue once).
KS_SETS = ("all_eigenvalues", "pairs_once")
#: Time units of the stability index F_s: eigenvalues in 1/s, or per omega_h t.
TIME_UNITS = ("seconds", "omega_h")


def ks_members(eigenvalues, ks_set: str = "all_eigenvalues") -> np.ndarray:
    """Which eigenvalues enter the KS sum of Eq. 15, as a boolean mask.

    ``"all_eigenvalues"``: every one. ``"pairs_once"``: those with ``Im lambda >= 0``, so a
    conjugate pair counts once and a real eigenvalue once. The eigenvalues of a real matrix
    (LAPACK) come in exact conjugate pairs with real ones exactly real, so the mask picks one
    member of each pair.

    Parameters
    ----------
    eigenvalues : array_like of complex
        A spectrum closed under conjugation [any time unit].
    ks_set : {"all_eigenvalues", "pairs_once"}

    Raises
    ------
    ValueError
        For an unknown ``ks_set``, or (``pairs_once``) a spectrum with unequal numbers of
        eigenvalues above and below the real axis, which cannot be a real matrix's.
    """
    ev = np.asarray(eigenvalues)
    if ks_set == "all_eigenvalues":
        return np.ones(ev.shape, dtype=bool)
    if ks_set != "pairs_once":
        raise ValueError(f"invalid ks_set = {ks_set!r}: must be one of {KS_SETS}")
    imag = np.imag(ev)
    if np.count_nonzero(imag > 0) != np.count_nonzero(imag < 0):
        raise ValueError(f"ks_set = 'pairs_once' needs a spectrum closed under conjugation: {np.count_nonzero(imag > 0)} "
                         f"eigenvalues above the real axis, {np.count_nonzero(imag < 0)} below")
    return imag >= 0


def stability_index(eigenvalues, rho: float = 1.0, ks_set: str = "all_eigenvalues") -> float:
    """Kreisselmeier–Steinhauser stability index of Eq. 15, computed without overflow.

    ``F_s = (1/rho) ln sum_i exp(rho sigma_i)`` with ``sigma_i = Re lambda_i``; bounded by
    ``max sigma <= F_s <= max sigma + ln(N)/rho`` (Eq. 16), so F_s < 0 guarantees stability.
    ``N`` is the number of eigenvalues summed (:func:`ks_members`).

    Parameters
    ----------
    eigenvalues : array_like of complex
        System eigenvalues, in the time unit chosen for the index [1/s].
    rho : float
        Scaling parameter [time unit of the eigenvalues] (> 0); the paper uses 1.
    ks_set : {"all_eigenvalues", "pairs_once"}
        Every eigenvalue, or each conjugate pair once (:data:`KS_SETS`).
    """
    if not rho > 0:
        raise ValueError(f"invalid rho = {rho!r}: must be > 0")
    ev = np.asarray(eigenvalues)
    sigma = np.real(ev)
    if sigma.size == 0 or not np.all(np.isfinite(sigma)):
        raise ValueError("stability_index needs a non-empty set of finite eigenvalues")
    sigma = sigma[ks_members(ev, ks_set)]
    top = sigma.max()
    return float(top + np.log(np.exp(rho * (sigma - top)).sum()) / rho)


def boundaries_table(models, labels, U_max: float, gains=None, *, sweep_points: int = SWEEP_POINTS):
    """Stability boundaries of many models as two tidy tables.

    Parameters
    ----------
    models : sequence of Airfoil or Aircraft
    labels : sequence of dict
        Columns identifying each model (e.g. ``{"a_e [-]": -0.4}``), one dict per model.
    U_max : float
        Upper end of the airspeed range [-].
    gains : sequence of ndarray or None, optional
        Fixed feedback gain per model [rad per state unit] (closed loop); open loop if None.
    sweep_points : int
        Points of each model's cross-checking sweep (:func:`stability_boundaries`).

    Returns
    -------
    crossings : DataFrame
        One row per crossing: the label columns, ``U [-]``, ``kind``, ``direction``,
        ``frequency [rad/s]``.
    summary : DataFrame
        One row per model: the label columns, first divergence and flutter onsets
        (``U_divergence [-]``, ``U_flutter [-]``, inf when none), the flutter frequency
        ``omega_flutter/omega_h [-]``, ``stable_up_to [-]``, ``n_crossings``,
        ``unstable_at_start`` and ``consistent``.
    """
    if len(models) != len(labels):
        raise ValueError("models and labels must have the same length")
    rows, summary = [], []
    for i, (model, label) in enumerate(zip(models, labels)):
        check_model(model, f"models[{i}]")
        gain = None if gains is None else gains[i]
        sb = stability_boundaries(model, U_max, gain=gain, sweep_points=sweep_points)
        for c in sb.crossings:
            rows.append({**label, "U [-]": c.U, "kind": c.kind, "direction": c.direction,
                         "frequency [rad/s]": c.frequency})
        flutter = [c for c in sb.crossings if c.kind == "flutter" and c.direction == "onset"]
        summary.append({
            **label,
            "U_divergence [-]": sb.first("divergence"),
            "U_flutter [-]": flutter[0].U if flutter else np.inf,
            "omega_flutter/omega_h [-]": flutter[0].frequency / model.time_scale if flutter else np.nan,
            "stable_up_to [-]": sb.stable_up_to,
            "n_crossings": len(sb.crossings),
            "unstable_at_start": sb.unstable_at_start,
            "consistent": sb.consistent,
        })
    columns = list(labels[0]) + ["U [-]", "kind", "direction", "frequency [rad/s]"] if labels else []
    return pd.DataFrame(rows, columns=columns), pd.DataFrame(summary)
