"""Optimal sensitivity derivatives of the closed-loop stability index (Eqs. 15-23).

Derivation: paper/model.md §13 (the paper's Eqs. 17-23).

The integrated design of the paper changes parameters ``p`` of the structure (shear
centre ``a_e``, wing position ``x_bar``) and of the control synthesis (design airspeed
``U_des``, pitch weight ``Q_theta``). For every design the steady-state LQR law
``u = G x`` is re-synthesised at ``U_des``; the objective and the constraints of the
design cycle are the Kreisselmeier-Steinhauser stability indices (Eq. 15)

    F_s(U) = (1/rho) ln sum_i exp(rho sigma_i),   sigma_i = Re eig(A(U) + B G),

and their derivatives (Eqs. 17-23)

    dF_s/dp = sum_i exp(rho sigma_i) Re(dlambda_i/dp) / sum_i exp(rho sigma_i),
    dlambda_i/dp = y_i^H (dA_+/dp) x_i / (y_i^H x_i),
    dA_+/dp = dA(U)/dp + (dB/dp) G + B dG/dp,

with ``x_i``, ``y_i`` the right and left eigenvectors of ``A_+ = A(U) + B G``. The gain
derivative comes from differentiating the Riccati equation: ``dP/dp`` solves the Lyapunov
equation (Eq. 23) with the closed-loop matrix of the synthesis, and
``dG/dp = -R^-1 (dB^T/dp P + B^T dP/dp)``.

Differences from the paper, which assumed ``B != B(p)`` (Eqs. 21-23):

* With the plunge measured at the shear centre (``plunge_reference="shear_centre"``, the
  default) ``B`` depends on ``a_e`` and ``x_bar``: the flap's inertia couples into the
  structural rows through the mass matrix, ``B = -M_ss^-1 M_sb omega_beta**2``, and ``h`` is
  measured at a point that moves with ``a_e``. The full ``dA_+/dp`` above is therefore used,
  and ``-P d(B R^-1 B^T)/dp P`` is kept in the right-hand side of Eq. 23. With the plunge at
  mid-chord (``"mid_chord"``) ``B`` is independent of the design, as in the paper, and the
  ``dB`` terms are zero (paper/model.md §13, §16.16).
* The derivatives of the assembled matrices ``A0, A1, A2, B`` with respect to ``a_e`` and
  ``x_bar`` are exact: they are read from a complex-step evaluation of
  ``model.coefficients`` (step ``1e-30 i``), so they carry no truncation error.

Everything is computed in the LQR weighting's coordinates where the Riccati equation is
solved (``A_w = S A S^-1 / w``, ``B_w = S B / w``, see :mod:`aeroservo.design.control`) and mapped
back with ``G = G_w S``. The law depends on the design only, not on the analysed airspeed
``U``: :func:`law_sensitivity` solves the Riccati and Lyapunov equations once per design,
and :func:`evaluate_index` reuses that solution at any number of airspeeds.
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np
import scipy.linalg as sla

from .control import design_weights, weighting_transform
from ..linalg.lqr_status import is_usable_lqr_status
from ..physics.models import check_design
from ..linalg.riccati import solve_riccati
from ..physics.stability import KS_SETS, TIME_UNITS, ks_members, stability_index

__all__ = [
    "check_design",
    "critical_eigenvalue",
    "eigenvalue_kind",
    "REAL_EIGENVALUE_RTOL",
    "TIME_UNITS",
    "INDEX_STATUSES",
    "CONDITION_LIMIT",
    "SEPARATION_RTOL",
    "WEIGHT_FLOOR",
    "NULLITY_RTOL",
    "CONSTANT_RTOL",
    "IndexGradient",
    "LawSensitivity",
    "law_sensitivity",
    "evaluate_index",
    "index_and_gradient",
    "indices_and_gradients",
    "ks_sensitivity",
]

#: Structural design parameters (complex-step derivatives of the model's matrices); the others
#: are control-synthesis ones. Which parameters a model has, and their ranges, the model says
#: (:func:`aeroservo.physics.models.design_ranges`).
_STRUCTURAL = ("a_e", "x_bar")

#: Time units in which eigenvalues, F_s and its derivatives are reported.

#: ``"ok"``: F and gradient valid. ``"defective_eigenvalue"``: F valid, gradient NaN (an eigenvalue
#: carrying weight in the KS sum is repeated or nearly defective, so it is not differentiable).
#: ``"lqr_failed"``: no usable law at ``U_des``; F and gradient NaN.
INDEX_STATUSES = ("ok", "defective_eigenvalue", "lqr_failed")

#: Largest accepted eigenvalue condition number ``1 / |y^H x|`` (unit-norm eigenvectors) [-].
CONDITION_LIMIT = 1e8
#: Two eigenvalues closer than ``SEPARATION_RTOL * ||A_+||_2`` count as coincident [-]
#: (a numerically split Jordan block separates by about ``sqrt(eps) ||A|| = 1.5e-8 ||A||``).
SEPARATION_RTOL = 1e-7
#: A cluster of coincident eigenvalues is semisimple when ``A_+ - lambda I`` has as many singular
#: values below ``NULLITY_RTOL ||A_+||_2`` as the cluster has members [-] (a semisimple cluster
#: computes to about ``eps ||A_+||``, a split Jordan block to ``sqrt(eps) ||A_+||``).
NULLITY_RTOL = 1e-10
#: A semisimple cluster is constant (derivative zero) when its first-order change ``D_p`` is below
#: ``CONSTANT_RTOL ||dA_p||_2 / sigma_min(Y^H X)`` for every parameter [-].
CONSTANT_RTOL = 1e-8
#: Eigenvalues whose normalised KS weight ``exp(rho sigma_i) / sum exp(rho sigma_j)`` is below
#: this do not matter to F_s or its gradient and are not checked [-].
WEIGHT_FLOOR = 1e-8

_CS_STEP = 1e-30


@dataclass(frozen=True)
class IndexGradient:
    """Stability index of Eq. 15 at one airspeed, with its optimal sensitivity derivatives.

    All eigenvalue quantities are in the index's time unit: 1/s for ``time_unit="seconds"``,
    divided by ``omega_h`` (i.e. per unit of ``omega_h t``) for ``time_unit="omega_h"``.

    Attributes
    ----------
    F : float
        ``F_s = (1/rho) ln sum exp(rho sigma_i)`` [time unit^-1]; NaN if the LQR failed.
    gradient : dict of str to float
        ``dF_s/dp`` for every design parameter [time unit^-1 per parameter unit]; NaN
        entries unless ``status == "ok"``.
    status : str
        One of :data:`INDEX_STATUSES`.
    sigma_max : float
        Largest real part of the closed-loop eigenvalues [time unit^-1]; NaN if the LQR failed.
    eigenvalues : ndarray of complex, shape (n,)
        Eigenvalues of ``A(U) + B G`` [time unit^-1] (NaN if the LQR failed).
    message : str
        What went wrong, or ``""``.
    U : float
        Analysed airspeed ``U/(b omega_h)`` [-].
    eigenvalue_gradient : dict of str to ndarray of complex
        ``dlambda_i/dp`` in the order of ``eigenvalues`` (NaN for flagged eigenvalues).
    weights : ndarray, shape (n,)
        Normalised KS weights ``exp(rho sigma_i) / sum_j exp(rho sigma_j)`` [-].
    condition : ndarray, shape (n,)
        Eigenvalue condition numbers ``1 / |y_i^H x_i|`` for unit-norm eigenvectors [-].
    constant_repeated : int
        How many eigenvalues were given derivative zero as members of a semisimple repeated
        eigenvalue that no design parameter moves (Roger's extra lag poles, paper/model.md §13);
        0 when none.
    """

    F: float
    gradient: dict
    status: str
    sigma_max: float
    eigenvalues: np.ndarray
    message: str
    U: float = float("nan")
    eigenvalue_gradient: dict = field(default_factory=dict)
    weights: np.ndarray = field(default_factory=lambda: np.empty(0))
    condition: np.ndarray = field(default_factory=lambda: np.empty(0))
    constant_repeated: int = 0

    @property
    def ok(self) -> bool:
        return self.status == "ok"

    @property
    def critical(self) -> complex:
        """The least-damped eigenvalue (largest real part; of a pair, the member with positive
        imaginary part) [time unit^-1]; NaN if the LQR failed."""
        return critical_eigenvalue(self.eigenvalues)


#: An eigenvalue is real when its imaginary part is within this of zero, relative to its size:
#: LAPACK returns a real matrix's real eigenvalues with an exact zero, so this only guards
#: against a nearly double real root splitting into a pair with a rounding-size imaginary part.
REAL_EIGENVALUE_RTOL = 1e-9


def critical_eigenvalue(eigenvalues) -> complex:
    """The eigenvalue with the largest real part, its imaginary part made non-negative.

    Parameters
    ----------
    eigenvalues : array_like of complex
        A spectrum [any unit]; NaN entries (a failed synthesis) give NaN.

    Returns
    -------
    complex
        ``sigma + j |omega|`` of the least-damped eigenvalue [the unit of ``eigenvalues``].
    """
    ev = np.asarray(eigenvalues, dtype=complex).ravel()
    if ev.size == 0 or not np.all(np.isfinite(ev)):
        return complex(np.nan, np.nan)
    top = ev[np.argmax(ev.real)]
    return complex(top.real, abs(top.imag))


def eigenvalue_kind(eigenvalue: complex) -> str:
    """``"real"`` (a divergence-type root), ``"complex"`` (an oscillatory one) or ``""`` (NaN).

    Parameters
    ----------
    eigenvalue : complex
        One eigenvalue [any unit].
    """
    if not np.isfinite(eigenvalue):
        return ""
    return "real" if abs(eigenvalue.imag) <= REAL_EIGENVALUE_RTOL * max(1.0, abs(eigenvalue)) else "complex"


@dataclass(frozen=True)
class LawSensitivity:
    """The LQR law of one design and its derivatives with respect to every design parameter.

    Attributes
    ----------
    design : dict of str to float
        The design (parameter values) it was synthesised for.
    coefficients : PolynomialStateSpace
        The model's matrices at the design's structure (time in seconds).
    dA0, dA1, dA2, dB : dict of str to ndarray
        Exact derivatives of the polynomial coefficients and of ``B`` (zero for control
        parameters) [per parameter unit].
    G : ndarray, shape (1, n)
        Gain on the model's (seconds) states [rad per state unit]; NaN if the synthesis failed.
    dG : dict of str to ndarray, shape (1, n)
        ``dG/dp`` on the model's states.
    P : ndarray, shape (n, n)
        Riccati solution in the weighting's coordinates [cost per state unit squared].
    dP : dict of str to ndarray
        ``dP/dp`` from the Lyapunov equation (Eq. 23), weighting coordinates.
    lqr_status, lqr_message : str
        From :func:`aeroservo.linalg.riccati.solve_riccati`.
    time_scale : float
        ``omega_h`` [rad/s].
    """

    design: dict
    coefficients: object
    dA0: dict
    dA1: dict
    dA2: dict
    dB: dict
    G: np.ndarray
    dG: dict
    P: np.ndarray
    dP: dict
    lqr_status: str
    lqr_message: str
    time_scale: float

    @property
    def ok(self) -> bool:
        """True when the law is usable (:func:`aeroservo.linalg.lqr_status.is_usable_lqr_status`)."""
        return is_usable_lqr_status(self.lqr_status)

    @property
    def parameters(self) -> tuple[str, ...]:
        return tuple(self.design)


# --------------------------------------------------------------------------------------------
# Validation
# --------------------------------------------------------------------------------------------


def _validate_common(time_unit, rho, ks_set="all_eigenvalues"):
    if ks_set not in KS_SETS:
        raise ValueError(f"invalid ks_set = {ks_set!r}: must be one of {KS_SETS}")
    if time_unit not in TIME_UNITS:
        raise ValueError(f"invalid time_unit = {time_unit!r}: must be one of {TIME_UNITS}")
    if not (isinstance(rho, (int, float, np.floating)) and np.isfinite(rho) and rho > 0):
        raise ValueError(f"invalid rho = {rho!r}: must be a finite number > 0")


def _validate_speed(U) -> float:
    try:
        U = float(U)
    except (TypeError, ValueError):
        raise ValueError(f"invalid U = {U!r}: must be a finite airspeed >= 0") from None
    if not (np.isfinite(U) and U >= 0):
        raise ValueError(f"invalid U = {U!r}: must be a finite airspeed >= 0")
    return U


# --------------------------------------------------------------------------------------------
# The law and its derivatives (Eqs. 21-23)
# --------------------------------------------------------------------------------------------


def _coefficients(model, design, step=0.0, which=None):
    """``model.coefficients`` at the design's structure, optionally complex-stepped in one parameter."""
    kw = {k: design[k] for k in _STRUCTURAL if k in design}
    if which is not None:
        kw[which] = kw[which] + 1j * step
    return model.coefficients(**kw)


def law_sensitivity(model, design: Mapping, *, Q=None, R: float = 1.0, weighting: str = "omega_h") -> LawSensitivity:
    """LQR law of a design at ``design["U_des"]`` and its optimal sensitivity derivatives.

    Parameters
    ----------
    model : Airfoil or Aircraft
        Base model; its ``a_e`` (and ``x_bar``) are replaced by the design's values.
    design : mapping
        ``a_e`` [-], ``U_des`` [-] and, for an Aircraft, ``x_bar`` [-] and optionally
        ``Q_theta`` [-]. Every key gets a derivative.
    Q : see :func:`aeroservo.design.control.output_weights`
        Base output weights (default identity); if the design has ``Q_theta`` it replaces
        the weight on output ``theta``.
    R : float
        Control weight [-], > 0 (independent of the design).
    weighting : {"omega_h", "seconds"} or float
        Units in which Q and R are read, a name or omega_ref [rad/s] (:mod:`aeroservo.design.control`).

    Returns
    -------
    LawSensitivity
        Never raises for numerical trouble: a failed synthesis has its LQR status and NaN
        gains.

    Notes
    -----
    ``dP/dp`` solves (weighting coordinates, ``Acl = A_w - B_w R^-1 B_w^T P``)

        Acl^T dP + dP Acl + P dA_w + dA_w^T P + d(C^T Q C) - P d(B_w R^-1 B_w^T) P = 0,

    with ``dA_w = S (dA0 + U_des dA1 + U_des**2 dA2) S^-1 / w`` for structural parameters,
    ``dA_w = S (A1 + 2 U_des A2) S^-1 / w`` for ``U_des`` and ``d(C^T Q C) = c_theta^T
    c_theta`` for ``Q_theta``. The paper's Eq. 23 drops the ``dB`` terms (``B != B(p)``);
    they are kept, since B depends on ``a_e`` and ``x_bar`` when the plunge is measured at the
    shear centre (they vanish with ``plunge_reference="mid_chord"``).
    """
    d = check_design(model, design)
    if not (np.isfinite(R) and R > 0):
        raise ValueError(f"invalid R = {R!r}: must be > 0")
    cs = _coefficients(model, d)
    t = weighting_transform(model, weighting)
    n = cs.A0.shape[0]
    zero = np.zeros((n, n))
    dA0, dA1, dA2, dB = {}, {}, {}, {}
    for p in d:
        if p in _STRUCTURAL:
            cc = _coefficients(model, d, _CS_STEP, p)
            dA0[p] = np.imag(cc.A0) / _CS_STEP
            dA1[p] = np.imag(cc.A1) / _CS_STEP
            dA2[p] = np.imag(cc.A2) / _CS_STEP
            dB[p] = np.imag(cc.B) / _CS_STEP
        else:
            dA0[p], dA1[p], dA2[p], dB[p] = zero, zero, zero, np.zeros_like(cs.B)
    Qm, dQ = design_weights(model, d, Q)
    U_des = d["U_des"]
    Rm = np.atleast_2d(float(R))
    Rinv = np.linalg.inv(Rm)

    to_w = t.state_matrix
    Aw = to_w(cs.A(U_des))
    Bw = t.input_matrix(cs.B)
    res = solve_riccati(Aw, Bw, cs.C, Qm, Rm)
    nanG = {p: np.full((1, n), np.nan) for p in d}
    if not res.ok:
        return LawSensitivity(d, cs, dA0, dA1, dA2, dB, np.full((1, n), np.nan), nanG, res.P,
                              {p: np.full((n, n), np.nan) for p in d}, res.status, res.message, model.time_scale)
    P = res.P
    Gw = -Rinv @ Bw.T @ P
    Acl = Aw + Bw @ Gw
    C = cs.C
    dG, dP = {}, {}
    for p in d:
        if p == "U_des":
            dAw = to_w(cs.dA_dU(U_des))
        else:
            dAw = to_w(dA0[p] + U_des * dA1[p] + U_des**2 * dA2[p])
        dBw = t.input_matrix(dB[p])
        dQc = C.T @ dQ[p] @ C if p in dQ else 0.0
        dSw = dBw @ Rinv @ Bw.T + Bw @ Rinv @ dBw.T
        rhs = P @ dAw + dAw.T @ P + dQc - P @ dSw @ P
        X = sla.solve_continuous_lyapunov(Acl.T, -rhs)
        X = 0.5 * (X + X.T)
        dP[p] = X
        dGw = -Rinv @ (dBw.T @ P + Bw.T @ X)
        dG[p] = t.gain_in_seconds(dGw)
    G = t.gain_in_seconds(Gw)
    return LawSensitivity(d, cs, dA0, dA1, dA2, dB, G, dG, P, dP, res.status, res.message, model.time_scale)


# --------------------------------------------------------------------------------------------
# KS index and eigenvalue derivatives (Eqs. 15-20)
# --------------------------------------------------------------------------------------------


def _clusters(close) -> list:
    """Index arrays of the groups of two or more eigenvalues linked by ``close`` (a symmetric
    boolean (n, n) matrix), ordered by their first member.

    Reachability by repeated squaring (paths of up to ``2**k`` links after ``k`` products): for
    the few eigenvalues of a state matrix ten times cheaper than a sparse graph's components.
    """
    n = close.shape[0]
    reach = (close | np.eye(n, dtype=bool)).astype(float)
    for _ in range(max(n - 1, 1).bit_length()):
        reach = ((reach @ reach) > 0).astype(float)
    groups = {tuple(np.flatnonzero(row)) for row in reach}
    return [np.array(g) for g in sorted(groups) if len(g) > 1]


def _is_constant_cluster(A_plus, dA_plus, lam, norm, condition_limit) -> bool:
    """Whether the coincident eigenvalues ``lam`` of ``A_plus`` are semisimple and do not move with any parameter.

    Semisimple: ``A_plus - mean(lam) I`` has ``m = lam.size`` singular values below
    :data:`NULLITY_RTOL` ``||A_plus||``, the eigenspace ``X`` (right) and ``Y`` (left) with a
    well-conditioned ``Y^H X``. Constant: the first-order change of the cluster,
    ``D_p = (Y^H X)^-1 Y^H dA_p X`` (whose eigenvalues are the directional derivatives of its
    eigenvalues), is zero to :data:`CONSTANT_RTOL` for every parameter (paper/model.md §13).
    """
    m = lam.size
    left, sv, right_h = sla.svd(A_plus - lam.mean() * np.eye(A_plus.shape[0]))
    if sv[-m] > NULLITY_RTOL * norm:
        return False  # fewer independent eigenvectors than eigenvalues: defective (or not one eigenvalue)
    X, Y = right_h[-m:].conj().T, left[:, -m:]
    YX = Y.conj().T @ X
    smallest = np.linalg.svd(YX, compute_uv=False).min()
    if smallest * condition_limit < 1.0:
        return False
    for dA in dA_plus.values():
        dA = np.asarray(dA, dtype=float)
        change = np.linalg.solve(YX, Y.conj().T @ dA @ X)
        if np.linalg.norm(change, 2) > CONSTANT_RTOL * np.linalg.norm(dA, 2) / smallest:
            return False
    return True


def _constant_members(A_plus, dA_plus, lam, gap, close, norm, condition_limit) -> np.ndarray:
    """The eigenvalues that belong to a semisimple repeated eigenvalue no parameter moves (a mask).

    Each group of coincident eigenvalues (linked by ``close``) is tested whole; when it is not
    constant, so are its exactly repeated subgroups (within :data:`NULLITY_RTOL` ``||A_plus||``),
    since a simple eigenvalue near a constant repeated one (Roger's moving lag pole next to its
    fixed copies) leaves the group non-constant although the repeated part is.
    """
    constant = np.zeros(lam.size, dtype=bool)
    tight = gap <= NULLITY_RTOL * norm
    for group in _clusters(close):
        if _is_constant_cluster(A_plus, dA_plus, lam[group], norm, condition_limit):
            constant[group] = True
            continue
        for sub in _clusters(tight[np.ix_(group, group)]):
            members = group[sub]
            if _is_constant_cluster(A_plus, dA_plus, lam[members], norm, condition_limit):
                constant[members] = True
    return constant


def _flag_eigenvalues(A_plus, dA_plus, lam, cond, condition_limit, separation_rtol):
    """Which eigenvalues have no derivative, and which are repeated but constant (derivative zero).

    An eigenvalue is flagged when it is ill-conditioned or coincident with another one, unless it
    is a member of a constant semisimple repeated eigenvalue (derivative zero); coincidence with
    only such members does not flag a simple eigenvalue, whose derivative formula holds (its own
    condition number is still checked).

    Returns ``(flagged, constant, nearest)``: boolean masks, and each eigenvalue's distance to the
    nearest other one [1/s].
    """
    norm = max(np.linalg.norm(A_plus, 2), np.finfo(float).tiny)
    gap = np.abs(lam[:, None] - lam[None, :])
    np.fill_diagonal(gap, np.inf)
    nearest = gap.min(axis=1) if lam.size > 1 else np.full(lam.size, np.inf)
    close = gap <= separation_rtol * norm
    if not close.any():
        return cond > condition_limit, np.zeros(lam.size, dtype=bool), nearest
    constant = _constant_members(A_plus, dA_plus, lam, gap, close, norm, condition_limit)
    near_moving = (close & ~constant[None, :]).any(axis=1)
    flagged = ((cond > condition_limit) | near_moving) & ~constant
    return flagged, constant, nearest


def ks_sensitivity(A_plus, dA_plus: Mapping, rho: float = 1.0, scale: float = 1.0, U: float = float("nan"),
                   *, condition_limit: float = CONDITION_LIMIT, separation_rtol: float = SEPARATION_RTOL,
                   weight_floor: float = WEIGHT_FLOOR, ks_set: str = "all_eigenvalues") -> IndexGradient:
    """KS index of the eigenvalues of a matrix and its derivatives (matrix level).

    Parameters
    ----------
    A_plus : array_like, shape (n, n)
        Closed-loop matrix [1/s].
    dA_plus : mapping of str to array_like, shape (n, n)
        Its derivatives with respect to each parameter [1/s per parameter unit].
    rho : float
        KS parameter (> 0) [time unit].
    scale : float
        Divide eigenvalues (and derivatives) by this [1/s] before forming the index: 1 for
        1/s, ``omega_h`` for time ``omega_h t``.
    U : float
        Airspeed ``U/(b omega_h)`` [-], recorded in the result only.
    condition_limit, separation_rtol, weight_floor : float
        Dimensionless thresholds [-]; see :data:`CONDITION_LIMIT`, :data:`SEPARATION_RTOL`,
        :data:`WEIGHT_FLOOR`.
    ks_set : {"all_eigenvalues", "pairs_once"}
        Which eigenvalues the index sums (:func:`aeroservo.physics.stability.ks_members`); the others
        get KS weight 0. A conjugate pair has equal real parts and conjugate derivatives, so
        counting it once changes the weights, not the form of Eq. 17.

    Returns
    -------
    IndexGradient
        Status ``"defective_eigenvalue"`` (gradient NaN, F valid) when an eigenvalue with
        weight above ``weight_floor`` is ill-conditioned or (nearly) coincident with another,
        unless it belongs to a semisimple repeated eigenvalue that no parameter moves (Roger's
        lag poles): those get derivative zero and are counted in ``constant_repeated``.
    """
    A_plus = np.asarray(A_plus, dtype=float)
    lam, vl, vr = sla.eig(A_plus, left=True, right=True)
    vl = vl / np.linalg.norm(vl, axis=0)
    vr = vr / np.linalg.norm(vr, axis=0)
    s = np.einsum("ji,ji->i", vl.conj(), vr)
    with np.errstate(divide="ignore"):
        cond = 1.0 / np.abs(s)
    ev = lam / scale
    F = stability_index(ev, rho, ks_set)
    sigma = ev.real
    wts = np.where(ks_members(ev, ks_set), np.exp(rho * (sigma - sigma.max())), 0.0)
    wts = wts / wts.sum()
    flagged, constant, nearest = _flag_eigenvalues(A_plus, dA_plus, lam, cond, condition_limit, separation_rtol)
    relevant = flagged & (wts > weight_floor)
    egrad = {}
    for p, dA in dA_plus.items():
        num = np.einsum("ji,jk,ki->i", vl.conj(), np.asarray(dA, dtype=float), vr)
        with np.errstate(divide="ignore", invalid="ignore"):
            dl = num / s / scale
        dl = np.where(flagged, np.nan + 1j * np.nan, dl)
        egrad[p] = np.where(constant, 0j, dl) if constant.any() else dl
    if relevant.any():
        parts = []
        for i in np.flatnonzero(relevant):
            why = (f"eigenvector condition {cond[i]:.2e} > {condition_limit:.0e}" if cond[i] > condition_limit
                   else f"within {nearest[i] / scale:.2e} of another eigenvalue")
            parts.append(f"lambda = {ev[i]:.6g} (KS weight {wts[i]:.2e}; {why})")
        message = ("repeated or defective eigenvalue carries weight in the KS sum, so F_s is not "
                   "differentiable there: " + "; ".join(parts))
        grad = {p: float("nan") for p in dA_plus}
        status = "defective_eigenvalue"
    else:
        keep = wts > weight_floor
        grad = {p: float(np.sum(wts[keep] * egrad[p][keep].real)) for p in dA_plus}
        message, status = "", "ok"
    return IndexGradient(F=F, gradient=grad, status=status, sigma_max=float(sigma.max()), eigenvalues=ev,
                         message=message, U=float(U), eigenvalue_gradient=egrad, weights=wts, condition=cond,
                         constant_repeated=int(constant.sum()))


def evaluate_index(law: LawSensitivity, U: float, *, rho: float = 1.0, time_unit: str = "seconds",
                   ks_set: str = "all_eigenvalues") -> IndexGradient:
    """F_s and its gradient at airspeed ``U`` for a synthesised law (no Riccati solve).

    Parameters
    ----------
    law : LawSensitivity
        From :func:`law_sensitivity`.
    U : float
        Analysed airspeed ``U/(b omega_h)`` [-], >= 0.
    rho : float
        KS parameter of Eq. 15 [time unit], > 0.
    time_unit : {"seconds", "omega_h"}
        Unit of the eigenvalues in the index: 1/s, or divided by ``omega_h``.
    ks_set : {"all_eigenvalues", "pairs_once"}
        Which eigenvalues the index sums (:data:`aeroservo.physics.stability.KS_SETS`).
    """
    U = _validate_speed(U)
    _validate_common(time_unit, rho, ks_set)
    n = law.coefficients.A0.shape[0]
    if not law.ok:
        nan = float("nan")
        return IndexGradient(F=nan, gradient={p: nan for p in law.design}, status="lqr_failed", sigma_max=nan,
                             eigenvalues=np.full(n, np.nan + 0j), message=f"LQR at U_des = {law.design['U_des']:g} "
                             f"failed ({law.lqr_status}): {law.lqr_message}", U=U,
                             weights=np.full(n, np.nan), condition=np.full(n, np.nan))
    cs = law.coefficients
    A_plus = cs.A(U) + cs.B @ law.G
    dA_plus = {}
    for p in law.design:
        dA = law.dA0[p] + U * law.dA1[p] + U * U * law.dA2[p]
        dA_plus[p] = dA + law.dB[p] @ law.G + cs.B @ law.dG[p]
    scale = law.time_scale if time_unit == "omega_h" else 1.0
    return ks_sensitivity(A_plus, dA_plus, rho, scale, U, ks_set=ks_set)


def index_and_gradient(model, design: Mapping, U: float, *, Q=None, R: float = 1.0, weighting: str = "omega_h",
                       time_unit: str = "seconds", rho: float = 1.0, ks_set: str = "all_eigenvalues") -> IndexGradient:
    """Closed-loop stability index F_s at airspeed ``U`` and its optimal sensitivity derivatives.

    The LQR law is synthesised at ``design["U_des"]`` for the design's structure and held
    fixed; F_s is Eq. 15 over the eigenvalues of ``A(U) + B G``; the gradient is Eqs. 17-23
    extended to a design-dependent B (module docstring).

    Parameters
    ----------
    model : Airfoil or Aircraft
        Base model; ``a_e`` (and ``x_bar``) are replaced by the design's values.
    design : mapping
        ``a_e`` [-] and ``U_des`` [-]; for an Aircraft also ``x_bar`` [-] and ``Q_theta``
        [-] (the weight on output ``theta``; other outputs 1 unless ``Q`` says otherwise).
    U : float
        Analysed airspeed ``U/(b omega_h)`` [-].
    Q : optional
        Base output weights (:func:`aeroservo.design.control.output_weights`).
    R : float
        Control weight [-].
    weighting : {"omega_h", "seconds"} or float
        Units in which Q and R are read: a name or omega_ref [rad/s].
    time_unit : {"seconds", "omega_h"}
        Eigenvalues in 1/s, or divided by ``omega_h``.
    rho : float
        KS parameter of Eq. 15 [time unit], > 0.
    ks_set : {"all_eigenvalues", "pairs_once"}
        Which eigenvalues the index sums (:data:`aeroservo.physics.stability.KS_SETS`).

    Returns
    -------
    IndexGradient
        ``status`` ``"ok"``, ``"defective_eigenvalue"`` (F valid, gradient NaN, message names
        the eigenvalue) or ``"lqr_failed"`` (F NaN, message from the LQR).
    """
    _validate_common(time_unit, rho, ks_set)
    U = _validate_speed(U)
    law = law_sensitivity(model, design, Q=Q, R=R, weighting=weighting)
    return evaluate_index(law, U, rho=rho, time_unit=time_unit, ks_set=ks_set)


def indices_and_gradients(model, design: Mapping, speeds: Sequence[float], *, Q=None, R: float = 1.0,
                          weighting: str = "omega_h", time_unit: str = "seconds",
                          rho: float = 1.0, ks_set: str = "all_eigenvalues") -> list[IndexGradient]:
    """:func:`index_and_gradient` at several airspeeds with one synthesis (one Riccati solve).

    Parameters
    ----------
    model, design, Q, R, weighting, time_unit, rho, ks_set
        As in :func:`index_and_gradient`.
    speeds : sequence of float
        Analysed airspeeds ``U/(b omega_h)`` [-].
    """
    _validate_common(time_unit, rho, ks_set)
    speeds = [_validate_speed(u) for u in speeds]
    law = law_sensitivity(model, design, Q=Q, R=R, weighting=weighting)
    return [evaluate_index(law, u, rho=rho, time_unit=time_unit, ks_set=ks_set) for u in speeds]
