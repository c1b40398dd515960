"""Exact-Theodorsen flutter of the typical section: a k-method (V-g) oracle.

The state-space models (:mod:`aeroservo.physics.models`) replace Theodorsen's C(k) by R. T. Jones'
two-lag Wagner approximation. This module is the independent check: it writes the harmonic
(frequency-domain) equations of motion of the section directly from Theodorsen's formulas
(paper/model.md §4, NACA Rep. 496) with the exact C(k) from Hankel functions, and
solves them with the k-method. It deliberately does *not* call
:func:`aeroservo.physics.theodorsen.section_loads` or the models' assembly, so an error there shows up
as a disagreement with this oracle. Only :func:`~aeroservo.physics.theodorsen.t_functions` and
:func:`~aeroservo.physics.theodorsen.theodorsen_function` are reused (both are tested against
tabulated values on their own).

Equations
---------
Coordinates ``q = [h/b, alpha, beta]`` (plunge of the design shear centre ``a_e``, positive
down; pitch about ``a_e``, nose up; flap relative to the airfoil, trailing edge down); harmonic
motion ``q = q_hat exp(i omega t)``. With ``k = omega b / U`` and the loads divided by
``rho b**4 (U/b)**2``, the generalised aerodynamic forces ``[-L b, M_alpha, M_beta]`` are
``A(k) q_hat`` (written out in :func:`aerodynamic_matrix`). Dividing the structural equations
by ``m b**2 = pi mu rho b**4``::

    -omega**2 M_s q + K_s q = (U/b)**2 / (pi mu) A(k) q = omega**2 / (pi mu k**2) A(k) q

The k-method adds artificial structural damping ``K_s -> (1 + i g) K_s`` and solves, at each
``k``, the eigenproblem ``[M_s + A(k)/(pi mu k**2)] q = Z K_s q`` for
``Z = (1 + i g) / omega**2``; each eigenvalue gives ``omega = 1/sqrt(Re Z)`` [rad/s],
``g = Im Z / Re Z`` [-] and ``U/(b omega_h) = omega / (k omega_h)`` [-]. ``g = 0`` is neutral
(exact) flutter; ``g > 0`` means the motion needs added damping to be neutral, i.e. it is
unstable, so onset is ``g`` rising through zero as the airspeed rises.

The k-method's ``g`` away from zero is not the physical damping; only its zeros are exact.
Each ``g = 0`` crossing is refined by ``brentq`` in ``log k`` and then checked (and, if it
helps, polished) on the complex flutter determinant: ``sigma_min / sigma_max`` of
``K_s - omega**2 [M_s + A(k)/(pi mu k**2)]`` must not exceed ``tol`` (1e-8).

Optionally ``lift_deficiency`` replaces C(k) (e.g. by Jones' ``C(ik)``): the oracle then is
the exact frequency-domain twin of the lag-state model, whose crossing must agree with the
state-space eigenvalues to round-off, a much sharper check of the models' assembly than the
comparison with exact Theodorsen (which differs by the approximation, about 1 %).

Low reduced frequency
---------------------
As ``k -> 0`` the aerodynamic term grows like ``1/k**2`` and a branch may approach the static
divergence speed with ``omega -> 0``; its ``g`` there can change sign at a speed that is a
divergence (static) boundary, not a flutter point, and ``Re Z`` may become negative (no real
frequency). Points with ``Re Z <= 0`` are marked non-physical (``g``, ``U`` = NaN) and never
bracket a crossing. A crossing whose frequency lies below ``min_frequency_ratio * omega_h``
(default 0.05) or whose bracket touches the first sweep point is reported with
``kind = "divergence-like"`` and excluded from :attr:`ExactFlutterResult.speed`.
Static divergence itself has ``omega = 0`` and is not a k-method crossing: the branch that
tends to it keeps ``g < 0`` while its ``U`` approaches the divergence speed as ``k -> 0``
(use :attr:`aeroservo.Airfoil.divergence_speed` for that boundary).

If an oscillatory branch (frequency not falling with ``k``) has not reached ``U_max`` at
``k_min``, the sweep is redone once from a lower ``k`` (same points per decade, not below
1e-4), so a flutter point at a low reduced frequency is not missed.
"""
from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np
import pandas as pd
from scipy import optimize

from .theodorsen import t_functions, theodorsen_function

__all__ = [
    "FLAP_CONDITIONS",
    "ExactFlutterResult",
    "aerodynamic_matrix",
    "aerodynamic_matrices",
    "structural_matrices",
    "flutter_matrix",
    "kmethod_sweep",
    "exact_flutter_speeds",
    "exact_flutter",
    "EXACT_FLUTTER_STATUSES",
    "exact_flutter_table",
]

#: ``"held"``: beta = 0 (two DOF; the open loop of the irreversible, actuated flap);
#: ``"free"``: reversible flap on a hinge spring of frequency ``omega_beta`` (three DOF).
FLAP_CONDITIONS = ("held", "free")

_CROSSING_COLUMNS = ["U", "frequency", "reduced_frequency", "direction", "kind", "branch", "g_slope"]


def _check_flap(flap) -> None:
    if flap not in FLAP_CONDITIONS:
        raise ValueError(f"invalid flap = {flap!r}: must be one of {', '.join(map(repr, FLAP_CONDITIONS))}")


def _n_dof(flap: str) -> int:
    return 2 if flap == "held" else 3


@dataclass(frozen=True)
class ExactFlutterResult:
    """Lowest exact-Theodorsen flutter onset of a section.

    Attributes
    ----------
    speed : float
        Flutter speed ``U / (b omega_h)`` [-]; ``inf`` if no onset below ``U_max``.
    frequency : float
        Flutter frequency ``omega`` [rad/s]; NaN without flutter.
    reduced_frequency : float
        ``k = omega b / U`` at flutter [-]; NaN without flutter.
    method : str
        How the point was found (``"k-method + determinant check"``, with ``" (custom C)"``
        appended when ``lift_deficiency`` replaced the exact C(k)).
    branches : pandas.DataFrame
        The k-method sweep, one row per (k, branch): columns ``k`` [-], ``branch`` (int),
        ``g`` [-], ``U`` (= U/(b omega_h)) [-], ``frequency`` [rad/s], ``Z_real``, ``Z_imag``
        [s**2]. Non-physical points (``Re Z <= 0``) have NaN ``g``, ``U``, ``frequency``.
    residual : float
        ``sigma_min / sigma_max`` of the complex flutter matrix at the reported point [-]
        (NaN without flutter); <= 1e-8 by construction.
    flap : str
        The flap condition analysed.
    crossings : pandas.DataFrame
        Every ``g = 0`` crossing of the sweep (see :func:`exact_flutter_speeds`).
    """

    speed: float
    frequency: float
    reduced_frequency: float
    method: str
    branches: pd.DataFrame
    residual: float = float("nan")
    flap: str = "held"
    crossings: pd.DataFrame | None = None


# --------------------------------------------------------------------------------------------
# Frequency-domain matrices, written out from paper/model.md §4 (independent of section_loads)
# --------------------------------------------------------------------------------------------


def aerodynamic_matrix(k: float, a: float, c: float, lift_deficiency=None) -> np.ndarray:
    """Theodorsen's harmonic generalised forces on a flapped section.

    Parameters
    ----------
    k : float
        Reduced frequency ``omega b / U`` [-], > 0.
    a : float
        Elastic axis / moment reference [semichords from mid-chord, aft positive].
    c : float
        Flap hinge [semichords].
    lift_deficiency : callable, optional
        ``k -> C`` [-] (called with an array of ``k``); default the exact
        :func:`~aeroservo.physics.theodorsen.theodorsen_function`. (A rational approximation, e.g.
        ``lambda k: JONES_WAGNER.lift_deficiency(1j * k)``, turns the oracle into an exact
        frequency-domain twin of a lag-state model.)

    Returns
    -------
    ndarray of complex, shape (3, 3)
        ``A`` with ``[-L b, M_alpha, M_beta] / (rho b**4 (U/b)**2) = A @ [h/b, alpha, beta]``
        for motion ``exp(i omega t)`` [-].

    Notes
    -----
    With ``d/dt = i omega`` and ``omega = k U / b``, paper/model.md §4 gives (``D = i k``,
    ``D**2 = -k**2``; ``q3`` the 3/4-chord upwash ``Q / U``)::

        q3      = alpha + D h + (1/2 - a) D alpha + T10/pi beta + T11/(2 pi) D beta
        -L b    = -[pi D^2 h + pi D alpha - pi a D^2 alpha - T4 D beta - T1 D^2 beta] - 2 pi C q3
        M_alpha = -[pi (1/2 - a) D alpha + pi (1/8 + a^2) D^2 alpha + (T4 + T10) beta
                    + (T1 - T8 - (c - a) T4 + T11/2) D beta - (T7 + (c - a) T1) D^2 beta
                    - a pi D^2 h] + 2 pi (a + 1/2) C q3
        M_beta  = -[(-2 T9 - T1 + T4 (a - 1/2)) D alpha + 2 T13 D^2 alpha
                    + (T5 - T4 T10)/pi beta - T4 T11/(2 pi) D beta - T3/pi D^2 beta
                    - T1 D^2 h] - T12 C q3

    :func:`aerodynamic_matrices` is the same for an array of ``k``; this is its one-``k`` case.
    """
    if np.ndim(k) != 0:
        raise ValueError(f"invalid k = {k!r}: must be a scalar (aerodynamic_matrices takes an array)")
    return aerodynamic_matrices(np.array([k], dtype=float), a, c, lift_deficiency)[0]


def aerodynamic_matrices(k, a: float, c: float, lift_deficiency=None) -> np.ndarray:
    """:func:`aerodynamic_matrix` at every reduced frequency of an array, in one pass.

    Parameters
    ----------
    k : array_like, shape (n_k,)
        Reduced frequencies ``omega b / U`` [-], each finite and > 0.
    a, c : float
        Elastic axis and flap hinge [semichords from mid-chord].
    lift_deficiency : callable, optional
        ``k -> C`` [-] applied to the whole array (it must accept one); default the exact
        :func:`~aeroservo.physics.theodorsen.theodorsen_function`. A constant return is broadcast.

    Returns
    -------
    ndarray of complex, shape (n_k, 3, 3)
        ``A(k[j])`` of :func:`aerodynamic_matrix` at each ``k[j]`` [-].
    """
    k = np.asarray(k, dtype=float)
    if k.ndim != 1 or not np.all(np.isfinite(k) & (k > 0)):
        raise ValueError(f"invalid k = {k!r}: need a 1-D array of finite reduced frequencies > 0")
    return _aerodynamic_rows(k, _lift_deficiency_at(k, lift_deficiency), t_functions(c, a), a, c)


def _lift_deficiency_at(k: np.ndarray, lift_deficiency) -> np.ndarray:
    """``C(k)`` (n_k,) [-]: exact Theodorsen, or ``lift_deficiency(k)`` (a constant is broadcast)."""
    if lift_deficiency is None:
        return np.asarray(theodorsen_function(k), dtype=complex)
    C = np.asarray(lift_deficiency(k), dtype=complex)
    try:
        return np.broadcast_to(C, k.shape)
    except ValueError:
        raise ValueError(f"invalid lift_deficiency: returned shape {C.shape} for k of shape {k.shape}; "
                         "it must accept an array of k and return one C per k") from None


def _aerodynamic_rows(k: np.ndarray, C: np.ndarray, t, a: float, c: float) -> np.ndarray:
    """``A(k)`` (n_k, 3, 3) [-] from ``k`` (n_k,), ``C(k)`` (n_k,) and the T-functions ``t``."""
    pi = np.pi
    D = 1j * k
    D2 = -k * k
    one = np.ones_like(k)
    # upwash row (h, alpha, beta), shape (3, n_k)
    q3 = np.array([D, 1.0 + (0.5 - a) * D, t.T10 / pi + t.T11 / (2 * pi) * D])
    lift_b = -np.array([
        pi * D2,
        pi * D - pi * a * D2,
        -t.T4 * D - t.T1 * D2,
    ]) - 2 * pi * C * q3
    m_alpha = -np.array([
        -a * pi * D2,
        pi * (0.5 - a) * D + pi * (0.125 + a * a) * D2,
        (t.T4 + t.T10) * one + (t.T1 - t.T8 - (c - a) * t.T4 + 0.5 * t.T11) * D - (t.T7 + (c - a) * t.T1) * D2,
    ]) + 2 * pi * (a + 0.5) * C * q3
    m_beta = -np.array([
        -t.T1 * D2,
        (-2 * t.T9 - t.T1 + t.T4 * (a - 0.5)) * D + 2 * t.T13 * D2,
        (t.T5 - t.T4 * t.T10) / pi * one - t.T4 * t.T11 / (2 * pi) * D - t.T3 / pi * D2,
    ]) - t.T12 * C * q3
    # (row, column, k) -> (k, row, column)
    return np.ascontiguousarray(np.array([lift_b, m_alpha, m_beta], dtype=complex).transpose(2, 0, 1))


def structural_matrices(airfoil, flap: str = "held") -> tuple[np.ndarray, np.ndarray]:
    """Mass and stiffness about the design shear centre, divided by ``m b**2``.

    Parameters
    ----------
    airfoil : aeroservo.Airfoil
        The section; its ``a_e``, ``x_alpha_e``, ``r_alpha_sq_e`` and ``pitch_stiffness`` are used.
    flap : {"held", "free"}
        ``"held"`` keeps ``[h/b, alpha]``; ``"free"`` adds ``beta`` with the hinge spring
        ``r_beta_sq omega_beta**2``.

    Returns
    -------
    M : ndarray, shape (n, n)
        Mass matrix [-].
    K : ndarray, shape (n, n)
        Stiffness matrix [1/s**2].
    """
    _check_flap(flap)
    af = airfoil
    xa, ra2 = float(af.x_alpha_e), float(af.r_alpha_sq_e)
    xb, rb2 = float(af.x_beta), float(af.r_beta_sq)
    coupling = rb2 + (float(af.c) - float(af.a_e)) * xb
    M = np.array([[1.0, xa, xb], [xa, ra2, coupling], [xb, coupling, rb2]])
    K = np.diag([float(af.omega_h) ** 2, float(af.pitch_stiffness), rb2 * float(af.omega_beta) ** 2])
    n = _n_dof(flap)
    return M[:n, :n], K[:n, :n]


class _Section:
    """The harmonic problem of one section and flap condition (internal).

    The T-functions depend on the section alone, so they are computed once here, not per ``k``.
    """

    def __init__(self, airfoil, flap, lift_deficiency):
        _check_flap(flap)
        self.flap = flap
        self.M, self.K = structural_matrices(airfoil, flap)
        self.Kinv = np.linalg.inv(self.K)
        self.n = self.M.shape[0]
        self.mu = float(airfoil.mu)
        self.a = float(airfoil.a_e)
        self.c = float(airfoil.c)
        self.t = t_functions(self.c, self.a)
        self.omega_h = float(airfoil.omega_h)
        self.lift_deficiency = lift_deficiency

    def inertias(self, k):
        """``M_s + A(k) / (pi mu k**2)`` (n_k, n, n) [-] at each ``k`` (n_k,) [-]."""
        C = _lift_deficiency_at(k, self.lift_deficiency)
        A = _aerodynamic_rows(k, C, self.t, self.a, self.c)[:, : self.n, : self.n]
        return self.M + A / (np.pi * self.mu * k * k)[:, None, None]

    def inertia(self, k):
        """``M_s + A(k) / (pi mu k**2)`` [-] at one ``k`` [-]."""
        return self.inertias(np.array([k], dtype=float))[0]

    def zs(self, k):
        """The k-method eigenvalues ``Z = (1 + i g) / omega**2`` (n_k, n) [s**2] at each ``k`` (n_k,)."""
        return np.linalg.eigvals(self.Kinv @ self.inertias(k))

    def z(self, k):
        """The k-method eigenvalues ``Z`` (n,) [s**2] at one ``k`` [-]."""
        return self.zs(np.array([k], dtype=float))[0]

    def matrix(self, U, omega):
        """Flutter matrix at ``U/(b omega_h)`` [-], ``omega`` [rad/s], g = 0 [1/s**2]."""
        k = omega / (U * self.omega_h)
        return self.K - omega**2 * self.inertia(k)

    def residual(self, U, omega):
        s = np.linalg.svd(self.matrix(U, omega), compute_uv=False)
        return float(s[-1] / s[0])


def flutter_matrix(airfoil, U: float, omega: float, flap: str = "held", lift_deficiency=None) -> np.ndarray:
    """The complex flutter matrix ``K_s - omega**2 [M_s + A(k)/(pi mu k**2)]`` (g = 0).

    Parameters
    ----------
    airfoil : aeroservo.Airfoil
    U : float
        Airspeed ``U / (b omega_h)`` [-], > 0.
    omega : float
        Circular frequency [rad/s], > 0.
    flap : {"held", "free"}
    lift_deficiency : callable, optional
        ``k -> C`` [-], called with an array of ``k``; default exact Theodorsen.

    Returns
    -------
    ndarray of complex, shape (n, n)
        Singular exactly at a flutter point [1/s**2].
    """
    return _Section(airfoil, flap, lift_deficiency).matrix(U, omega)


def _track(Z: np.ndarray) -> np.ndarray:
    """Reorder the columns of ``Z`` (n_k, n) so that each column follows one branch.

    At each step the branches are matched to the new eigenvalues by the least total relative
    distance to a linear prediction. With two or three branches the assignment is found by
    trying every permutation on Python scalars (faster than array calls for so few); ties keep
    the first permutation in lexicographic order (the identity first).
    """
    n = Z.shape[1]
    perms = list(itertools.permutations(range(n)))
    rows = Z.tolist()
    out = [rows[0]]
    for j in range(1, len(rows)):
        prev, new = out[j - 1], rows[j]
        # predictor: linear extrapolation once two points exist
        pred = prev if j < 2 else [2 * p - q for p, q in zip(prev, out[j - 2])]
        size = [abs(z) for z in new]
        cost = [[abs(pred[i] - new[m]) / (abs(prev[i]) + size[m]) for m in range(n)] for i in range(n)]
        if n == 2:  # the same choice as the general rule below, without its calls
            best = (1, 0) if cost[0][1] + cost[1][0] < cost[0][0] + cost[1][1] else (0, 1)
        else:
            best = min(perms, key=lambda perm: sum(cost[i][m] for i, m in enumerate(perm)))
        out.append([new[m] for m in best])
    return np.array(out, dtype=complex).reshape(Z.shape)


def _to_gU(Z, k, omega_h):
    """``g`` [-], ``U/(b omega_h)`` [-], ``omega`` [rad/s] of tracked ``Z`` (n_k, n); NaN where Re Z <= 0."""
    Z = np.asarray(Z)
    physical = Z.real > 0
    re = np.where(physical, Z.real, 1.0)
    omega = np.where(physical, 1.0 / np.sqrt(re), np.nan)
    g = np.where(physical, Z.imag / re, np.nan)
    U = omega / (np.asarray(k, dtype=float)[:, None] * omega_h)
    return g, U, omega


def _sweep(sec: _Section, k_min, k_max, n_k):
    if not 0 < k_min < k_max:
        raise ValueError(f"invalid k range ({k_min!r}, {k_max!r}): need 0 < k_min < k_max")
    if int(n_k) < 3:
        raise ValueError(f"invalid n_k = {n_k!r}: need at least 3 points")
    k = np.geomspace(k_min, k_max, int(n_k))
    # track from high k (low speed, branches near the structural modes) to low k
    Z = sec.zs(k[::-1])
    return k, _track(Z)[::-1]


def kmethod_sweep(airfoil, flap: str = "held", k_min: float = 0.02, k_max: float = 3.0, n_k: int = 400,
                  lift_deficiency=None):
    """The k-method (V-g) sweep with branches tracked by assignment.

    Parameters
    ----------
    airfoil : aeroservo.Airfoil
    flap : {"held", "free"}
    k_min, k_max : float
        Reduced-frequency range [-], log-spaced.
    n_k : int
        Number of sweep points.
    lift_deficiency : callable, optional
        ``k -> C`` [-], called with an array of ``k``; default exact Theodorsen.

    Returns
    -------
    k : ndarray, shape (n_k,)
        Reduced frequencies [-], increasing.
    Z : ndarray of complex, shape (n_k, n)
        Tracked eigenvalues ``(1 + i g)/omega**2`` [s**2], one column per branch.
    """
    return _sweep(_Section(airfoil, flap, lift_deficiency), k_min, k_max, n_k)


def _branches_frame(k, Z, omega_h) -> pd.DataFrame:
    g, U, omega = _to_gU(Z, k, omega_h)
    n_k, n = Z.shape
    return pd.DataFrame({
        "k": np.repeat(k, n),
        "branch": np.tile(np.arange(n), n_k),
        "g": g.ravel(),
        "U": U.ravel(),
        "frequency": omega.ravel(),
        "Z_real": Z.real.ravel(),
        "Z_imag": Z.imag.ravel(),
    })


def _refine(sec: _Section, k_lo, k_hi, Z_lo, Z_hi):
    """brentq in log k on the branch's g between two bracketing sweep points."""
    l_lo, l_hi = np.log(k_lo), np.log(k_hi)

    def pick(lk):
        t = (lk - l_lo) / (l_hi - l_lo)
        pred = (1 - t) * Z_lo + t * Z_hi
        z = sec.z(np.exp(lk))
        return z[np.argmin(np.abs(z - pred))]

    def g_of(lk):
        z = pick(lk)
        return z.imag / z.real

    lk = optimize.brentq(g_of, l_lo, l_hi, xtol=1e-14, rtol=1e-13, maxiter=200)
    return float(np.exp(lk)), pick(lk)


def _polish(sec: _Section, U, omega):
    """p-k/determinant polish: Newton-type solve of det F(U, omega) = 0 (two real unknowns)."""
    scale = np.linalg.norm(sec.K)

    def resid(x):
        d = np.linalg.det(sec.matrix(x[0], x[1]) / scale)
        return [d.real, d.imag]

    x0 = np.array([U, omega])
    x, _, ier, _ = optimize.fsolve(resid, x0, full_output=True, xtol=1e-14)
    if ier == 1 and np.all(np.isfinite(x)) and np.all(np.abs(x - x0) <= 1e-6 * np.abs(x0)):
        if sec.residual(x[0], x[1]) <= sec.residual(U, omega):
            return float(x[0]), float(x[1])
    return U, omega


def _sign_changes(g: np.ndarray) -> list[tuple[int, int]]:
    """``(branch, j)`` of every sweep interval ``[j, j + 1]`` where ``g`` (n_k, n) [-] changes sign.

    Both ends must be finite and not both zero; an interval ending on an exact zero is left to
    the next one (unless it is the last). Ordered by branch, then ``j``.
    """
    g0, g1 = g[:-1], g[1:]
    with np.errstate(invalid="ignore"):
        change = np.isfinite(g0) & np.isfinite(g1) & ~(g0 * g1 > 0) & ~((g0 == 0) & (g1 == 0))
    not_last = np.arange(len(g) - 1)[:, None] + 2 < len(g)
    change &= ~((g1 == 0) & not_last)
    branch, j = np.nonzero(change.T)
    return list(zip(branch.tolist(), j.tolist()))


def _crossings(sec: _Section, U_max, k_min, k_max, n_k, min_frequency_ratio):
    if not (U_max > 0):
        raise ValueError(f"invalid U_max = {U_max!r}: must be > 0")
    omega_h = sec.omega_h
    k, Z = _sweep(sec, k_min, k_max, n_k)
    g, U, omega = _to_gU(Z, k, omega_h)
    # Extend the sweep to lower k once if an oscillatory branch has not yet reached U_max at
    # k_min (a low flutter frequency); the point density per decade is kept. A branch whose
    # frequency falls with k (d ln omega / d ln k > 1/2) tends to static divergence, where U
    # stays bounded as k -> 0, so it does not ask for an extension.
    with np.errstate(invalid="ignore", divide="ignore"):
        slope = np.log(omega[1] / omega[0]) / np.log(k[1] / k[0])
    oscillatory = (omega[0] >= min_frequency_ratio * omega_h) & (slope < 0.5)
    low_U = U[0][oscillatory & np.isfinite(U[0])]
    if low_U.size and np.isfinite(U_max) and low_U.min() < U_max:
        k_new = max(k_min * 0.8 * low_U.min() / U_max, 1e-4)
        if k_new < k_min:
            n_new = int(np.ceil(n_k * np.log(k_max / k_new) / np.log(k_max / k_min)))
            k, Z = _sweep(sec, k_new, k_max, n_new)
            g, U, omega = _to_gU(Z, k, omega_h)
    rows = []
    for br, j in _sign_changes(g):
        g0, g1 = g[j, br], g[j + 1, br]
        try:
            kf, zf = _refine(sec, k[j], k[j + 1], Z[j, br], Z[j + 1, br])
        except ValueError:
            continue  # branch switched inside the bracket; not a clean crossing
        if zf.real <= 0:
            continue
        wf = 1.0 / np.sqrt(zf.real)
        Uf = wf / (kf * omega_h)
        # direction with respect to airspeed: dg/dU = (dg/dk) / (dU/dk)
        dU = U[j + 1, br] - U[j, br]
        slope = (g1 - g0) / dU if dU != 0 else np.nan
        direction = "onset" if slope > 0 else "offset"
        low = wf < min_frequency_ratio * omega_h or j == 0
        rows.append({
            "U": Uf, "frequency": wf, "reduced_frequency": kf, "direction": direction,
            "kind": "divergence-like" if low else "flutter", "branch": br, "g_slope": slope,
        })
    cross = pd.DataFrame(rows, columns=_CROSSING_COLUMNS)
    cross = cross[cross["U"] <= U_max].sort_values("U", ignore_index=True)
    return k, Z, cross


def exact_flutter_speeds(airfoil, U_max: float = 20.0, flap: str = "held", *, k_min: float = 0.02,
                         k_max: float = 3.0, n_k: int = 400, min_frequency_ratio: float = 0.05,
                         lift_deficiency=None) -> pd.DataFrame:
    """Every ``g = 0`` crossing of the k-method sweep below ``U_max``.

    Parameters
    ----------
    airfoil : aeroservo.Airfoil
    U_max : float
        Largest airspeed ``U/(b omega_h)`` of interest [-].
    flap : {"held", "free"}
    k_min, k_max, n_k :
        Sweep range [-] and number of log-spaced points.
    min_frequency_ratio : float
        Crossings with ``omega < min_frequency_ratio * omega_h`` are divergence-like [-].
    lift_deficiency : callable, optional
        ``k -> C`` [-], called with an array of ``k``; default exact Theodorsen.

    Returns
    -------
    pandas.DataFrame
        Columns ``U`` [-], ``frequency`` [rad/s], ``reduced_frequency`` [-], ``direction``
        (``"onset"``: g rises through 0 as U rises; ``"offset"``: it falls), ``kind``
        (``"flutter"`` or ``"divergence-like"``), ``branch``, ``g_slope`` (dg/dU from the sweep);
        sorted by ``U``.
    """
    sec = _Section(airfoil, flap, lift_deficiency)
    return _crossings(sec, U_max, k_min, k_max, n_k, min_frequency_ratio)[2]


def exact_flutter(airfoil, U_max: float = 20.0, flap: str = "held", *, k_min: float = 0.02,
                  k_max: float = 3.0, n_k: int = 400, min_frequency_ratio: float = 0.05,
                  tol: float = 1e-8, lift_deficiency=None) -> ExactFlutterResult:
    """Lowest flutter onset with exact Theodorsen aerodynamics (k-method, determinant check).

    Parameters
    ----------
    airfoil : aeroservo.Airfoil
        The section; loads are taken about its design shear centre ``a_e``.
    U_max : float
        Largest airspeed ``U/(b omega_h)`` searched [-].
    flap : {"held", "free"}
        ``"held"``: beta = 0, two DOF (the irreversible-flap open loop); ``"free"``:
        reversible flap on its hinge spring (three DOF).
    k_min, k_max, n_k :
        Sweep range of the reduced frequency [-] and number of log-spaced points.
    min_frequency_ratio : float
        Onsets below this fraction of ``omega_h`` are treated as divergence-like [-].
    tol : float
        Largest acceptable ``sigma_min / sigma_max`` of the flutter matrix at the result [-].
    lift_deficiency : callable, optional
        ``k -> C`` [-] (called with an array of ``k``) replacing the exact Theodorsen
        function (for checking a rational approximation's model against its own
        frequency-domain twin).

    Returns
    -------
    ExactFlutterResult

    Raises
    ------
    ValueError
        For an invalid ``flap`` (or ``U_max``, or sweep range).
    RuntimeError
        If the flutter matrix is not singular (to ``tol``) at the point found.
    """
    sec = _Section(airfoil, flap, lift_deficiency)
    k, Z, cross = _crossings(sec, U_max, k_min, k_max, n_k, min_frequency_ratio)
    branches = _branches_frame(k, Z, sec.omega_h)
    method = "k-method + determinant check" + ("" if lift_deficiency is None else " (custom C)")
    onsets = cross[(cross["direction"] == "onset") & (cross["kind"] == "flutter")]
    if onsets.empty:
        return ExactFlutterResult(np.inf, np.nan, np.nan, method, branches, np.nan, flap, cross)
    first = onsets.iloc[0]
    U, w = _polish(sec, float(first["U"]), float(first["frequency"]))
    res = sec.residual(U, w)
    if not res <= tol:
        raise RuntimeError(
            f"flutter matrix not singular at U = {U:.6g}, omega = {w:.6g} rad/s: sigma_min/sigma_max = {res:.3g}"
        )
    kf = w / (U * sec.omega_h)
    return ExactFlutterResult(U, w, kf, method, branches, res, flap, cross)


#: Status of a row of :func:`exact_flutter_table`: ``"ok"`` (both models flutter below U_max),
#: ``"no_exact_flutter"`` / ``"no_jones_flutter"`` (only the other one does), ``"no_flutter"``
#: (neither does), ``"oracle_not_singular"`` (the oracle's point failed its determinant check).
EXACT_FLUTTER_STATUSES = ("ok", "no_exact_flutter", "no_jones_flutter", "no_flutter", "oracle_not_singular")

_JONES_COLUMNS = ("a_e [-]", "U_flutter [-]")


def _exact_flutter_row(airfoil, U_jones: float, U_max: float, flap: str) -> dict:
    """One row of :func:`exact_flutter_table` for a section whose Jones-model onset is ``U_jones``."""
    try:
        exact = exact_flutter(airfoil, U_max, flap)
    except RuntimeError:
        U_exact, omega, status = np.nan, np.nan, "oracle_not_singular"
    else:
        U_exact, omega = exact.speed, exact.frequency / float(airfoil.omega_h)
        has_exact, has_jones = np.isfinite(U_exact), np.isfinite(U_jones)
        status = {(True, True): "ok", (False, True): "no_exact_flutter",
                  (True, False): "no_jones_flutter", (False, False): "no_flutter"}[(has_exact, has_jones)]
    return {
        "a_e [-]": float(airfoil.a_e),
        "U_flutter_exact [-]": U_exact,
        "omega_flutter_exact/omega_h [-]": omega,
        "U_flutter_jones [-]": U_jones,
        "difference [-]": U_jones - U_exact if status == "ok" else np.nan,
        "status": status,
    }


def exact_flutter_table(airfoil, jones: pd.DataFrame, U_max: float, flap: str = "held") -> pd.DataFrame:
    """Exact-Theodorsen flutter speed beside the Jones-lag model's, at every a_e of a table.

    The state-space models replace C(k) by R. T. Jones' two-lag approximation; this table
    shows how much that alone moves the open-loop flutter speed (paper/model.md, section 7).
    The irreversible flap of the models is not moved by the air, so the flap-held oracle is
    the model's exact-aerodynamics counterpart.

    Parameters
    ----------
    airfoil : aeroservo.Airfoil
        The section; its ``a_e`` is replaced by each row's.
    jones : pandas.DataFrame
        ``a_e [-]`` and ``U_flutter [-]``, the Jones model's first flutter onset ``U/(b omega_h)``
        (inf when none below ``U_max``), e.g. the summary of
        :func:`aeroservo.physics.stability.boundaries_table`.
    U_max : float
        Largest airspeed ``U/(b omega_h)`` searched by the oracle [-]; the same as the Jones table's.
    flap : {"held", "free"}
        Flap condition of the oracle.

    Returns
    -------
    pandas.DataFrame
        One row per row of ``jones``: ``a_e [-]``, ``U_flutter_exact [-]``,
        ``omega_flutter_exact/omega_h [-]`` (inf / NaN without flutter), ``U_flutter_jones [-]``,
        ``difference [-]`` (Jones minus exact; NaN unless both flutter) and ``status`` (one of
        :data:`EXACT_FLUTTER_STATUSES`).
    """
    missing = [c for c in _JONES_COLUMNS if c not in jones.columns]
    if missing:
        raise ValueError(f"invalid jones table: missing columns {missing}; needs {list(_JONES_COLUMNS)}")
    _check_flap(flap)
    rows = [_exact_flutter_row(airfoil.with_(a_e=float(a_e)), float(U), U_max, flap)
            for a_e, U in zip(jones["a_e [-]"], jones["U_flutter [-]"])]
    return pd.DataFrame(rows, columns=["a_e [-]", "U_flutter_exact [-]", "omega_flutter_exact/omega_h [-]",
                                       "U_flutter_jones [-]", "difference [-]", "status"])
