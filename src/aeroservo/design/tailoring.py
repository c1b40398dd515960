"""The integrated design cycle of Eqs. 13-14: sequential linear programming on stability indices.

Derivation: paper/model.md §14 (the paper's Eqs. 13-14).

One design cycle, for the current design ``p`` (structure and control-synthesis parameters):

1. synthesise the LQR law at ``U_des`` and evaluate the stability index ``F_sj`` and its
   optimal sensitivity derivatives at every airspeed ``U_j`` of the speed set
   (:mod:`aeroservo.design.sensitivity`; one Riccati solve per design, reused at every speed);
2. classify each speed (below) and choose the objective speed ``U_k``;
3. solve the linear programme of Eq. 14 with :func:`scipy.optimize.linprog` (HiGHS)::

       min  sum_i dF_sk/dp_i dp_i
       s.t. F_sj + sum_i dF_sj/dp_i dp_i <= -margin     for the constrained speeds U_j < U_k
            p_lo <= p + dp <= p_hi                          (side constraints, Eq. 14e)
            |dp_i| <= move_i, dp_i = 0 for frozen p_i     (move limits, Eq. 14f)

   If it is infeasible, the step that minimises the largest linearised constraint
   violation is taken instead (and, among those, the one that best lowers F_sk); the
   history says so;
4. apply ``dp``; the next cycle re-synthesises the law (Eqs. 14c-d hold by construction);
   ``move_limit_policy = "shrink_on_oscillation"`` halves the move limit of a parameter whose
   step reversed its previous move (:func:`next_move_limits`; ``"fixed"``, the default, keeps them).

Speed classification (the paper reads a positive F_sj as instability while warning that the
index can be positive for a stable system). With ``sigma_max`` the largest real part of the
closed-loop eigenvalues at ``U_j``, a speed is

``unstable``          sigma_max >= 0 at U_j;
``unstable_between``  stable at U_j, but the closed loop (law held fixed) goes unstable somewhere
                      in (U_{j-1}, U_j): a flutter "hump" between two speeds of the set, found
                      exactly by :func:`aeroservo.physics.stability.stability_boundaries`;
``stable``            F_sj < 0 (certified: F_s >= sigma_max, Eq. 16) and no instability in
                      (U_{j-1}, U_j);
``indeterminate``     sigma_max < 0 <= F_sj and no instability in (U_{j-1}, U_j): stable, but the
                      KS index cannot certify it (several lightly damped or slow poles crowd near
                      sigma_max, and F_s - sigma_max can be as large as ln(N)/rho). This happens at
                      U = 1 (slow lag poles) and for the aircraft's slow body-pitch poles at low
                      speed. With ``ks_set = "all_eigenvalues"`` (the default) a lone least-damped
                      pair alone adds ln(2)/rho; ``"pairs_once"`` counts it once.

``objective_rule`` chooses the objective speed ``U_k``:

``"interval"`` (default)
    the lowest speed U_j such that the closed loop is not stable on all of (U_{j-1}, U_j]
    (``unstable`` or ``unstable_between``): "stable up to U_k" read as an interval, which is
    the paper's objective (maximum stable airspeed). A stable speed with a spuriously positive
    F_s (U = 1) cannot become the objective, while a hump between speeds can.
``"unstable"``
    the lowest speed with sigma_max >= 0 at the speed itself (humps between speeds ignored).
``"index"``
    the paper's literal rule: the lowest speed with F_sj >= 0.

In every case the LP objective is F_sk at U_k.

``indeterminate`` chooses how an indeterminate speed below ``U_k`` is constrained:

``"auto"`` (default)
    if the speed was certified stable (F_sj < 0) at an earlier cycle of the run, it is
    constrained like a stable speed (F_sj <= -margin: the last step pushed it out of
    certification, push it back); otherwise its *critical eigenvalues* are constrained,
    ``sigma_i + sum dsigma_i/dp dp <= -margin``, for every eigenvalue whose linearised real part
    could reach ``-margin`` within the move limits. This keeps the speed stable without asking
    the index for a certificate it cannot give.
``"eigenvalues"``  always the critical-eigenvalue constraints;
``"index"``        always F_sj <= -margin (the paper's Eq. 14b);
``"ignore"``       not constrained.

Stopping: ``all_stable`` (no speed qualifies as an objective under ``objective_rule``),
``max_cycles``, ``converged`` (every |dp_i| < tol_i in ``N`` consecutive LPs), ``no_progress``
(F_sk not improved for ``N`` consecutive cycles at the same objective speed), ``lqr_failed``
(no usable law at a design) and ``defective_eigenvalue`` (a derivative the LP needs does not
exist). The LP of the last evaluated design is still solved when the stop leaves it meaningful
(``max_cycles``, ``converged``, ``no_progress``) and recorded as an estimate for the next cycle,
not applied (like the next-cycle estimates the paper plots last in Figs. 7 and 8).

Cycle numbering: history row ``cycle = c`` holds the design after ``c`` cycles (row 0 is
``design0``), its evaluation, and the LP of cycle ``c + 1``, which produces design ``c + 1``.
``max_cycles = N`` applies N steps. The ``free`` overrides name the cycles that *change* the
parameters: ``{"8-9": [a_e, x_bar]}`` makes designs 8 and 9 structure-only changes (the LPs
recorded on rows 7 and 8).
"""
from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from functools import cached_property

import numpy as np
import pandas as pd
from scipy.optimize import linprog

from . import sensitivity as sens
from ..physics.stability import stability_boundaries
from .tailoring_history import TailoringHistory
# the settings' parser and its names are aeroservo.design.tailoring's public names too
from .tailoring_settings import (INDETERMINATE_POLICIES, MOVE_LIMIT_POLICIES, OBJECTIVE_RULES, TailoringSettings,
                                 invalid_setting, parse_settings, validate_settings)

__all__ = [
    "OBJECTIVE_RULES",
    "INDETERMINATE_POLICIES",
    "MOVE_LIMIT_POLICIES",
    "TailoringRun",
    "LPResult",
    "TailoringSettings",
    "parse_settings",
    "validate_settings",
    "solve_design_lp",
    "next_move_limits",
    "classify_speed",
    "objective_index",
    "tailor",
]

@dataclass(frozen=True)
class TailoringRun:
    """Outcome of :func:`tailor`.

    Attributes
    ----------
    tailoring_history : TailoringHistory
        One entry per evaluated design (module docstring; :mod:`aeroservo.design.tailoring_history`).
    history : DataFrame
        Its table form (:meth:`~aeroservo.design.tailoring_history.TailoringHistory.frame`; columns listed
        in :func:`tailor`), made once, on first use.
    final_design : dict of str to float
        The last evaluated design (every key of ``design0``).
    stop_reason : str
        ``"all_stable"``, ``"max_cycles"``, ``"converged"``, ``"no_progress: ..."``, or
        ``"lqr_failed: ..."`` / ``"defective_eigenvalue: ..."`` / ``"lp_failed: ..."`` with the
        cause.
    settings : dict
        The validated settings, defaults filled in.
    """

    tailoring_history: TailoringHistory
    final_design: dict
    stop_reason: str
    settings: dict

    @cached_property
    def history(self) -> pd.DataFrame:
        """The history's table form, one row per evaluated design."""
        return self.tailoring_history.frame()


@dataclass(frozen=True)
class LPResult:
    """Solution of one design LP.

    Attributes
    ----------
    dp : ndarray
        Parameter changes [units of each design parameter] (zero for frozen parameters).
    status : str
        ``"optimal"``, ``"infeasible->min_violation"`` (with the violation in ``message``),
        ``"no_free_parameters"`` or ``"failed"``.
    predicted : float
        Linearised change of the objective ``c . dp`` [index units].
    active : tuple of str
        Active bounds, move limits and constraints.
    max_violation : float
        Largest linearised constraint violation after the step [index units] (0 when
        feasible).
    message : str
    """

    dp: np.ndarray
    status: str
    predicted: float
    active: tuple
    max_violation: float
    message: str


def _free_for_cycle(free: Mapping, cycle: int) -> list:
    for lo, hi, names in free["overrides"]:
        if lo <= cycle <= hi:
            return list(names)
    return list(free["default"])


# --------------------------------------------------------------------------------------------
# The LP of Eq. 14
# --------------------------------------------------------------------------------------------


def solve_design_lp(values, gradient_k, constraints, bounds, move_limits, free, *, names=None,
                    constraint_labels=None) -> LPResult:
    """One linearised design step (Eq. 14) with :func:`scipy.optimize.linprog` (HiGHS).

    Parameters
    ----------
    values : array_like, shape (m,)
        Current parameter values p [units of each design parameter].
    gradient_k : array_like, shape (m,)
        Objective gradient dF_sk/dp [index units per parameter unit].
    constraints : sequence of (value, gradient)
        Linearised constraints ``value + gradient . dp <= 0`` (any margin already folded into
        ``value``).
    bounds : sequence of (lo, hi)
        Side constraints on ``p + dp``.
    move_limits : array_like, shape (m,)
        ``|dp_i| <= move_i`` [units of each design parameter].
    free : array_like of bool, shape (m,)
        Frozen parameters get ``dp_i = 0``.
    names, constraint_labels : sequence of str, optional
        For the ``active`` list.

    Returns
    -------
    LPResult
        If the constraints cannot all be met within the bounds and move limits, the step
        minimising the largest violation ``t`` is returned (status
        ``"infeasible->min_violation"``), and among those steps the one with the lowest
        objective.
    """
    p = np.asarray(values, dtype=float)
    c = np.asarray(gradient_k, dtype=float)
    m = p.size
    move = np.asarray(move_limits, dtype=float)
    free = np.asarray(free, dtype=bool)
    names = list(names) if names is not None else [f"p{i}" for i in range(m)]
    labels = list(constraint_labels) if constraint_labels is not None else [f"g{j}" for j in range(len(constraints))]
    lo = np.array([max(b[0] - v, -mv) for b, v, mv in zip(bounds, p, move)])
    hi = np.array([min(b[1] - v, mv) for b, v, mv in zip(bounds, p, move)])
    lo, hi = np.minimum(lo, 0.0), np.maximum(hi, 0.0)  # rounding can put p a hair outside a bound
    lo[~free], hi[~free] = 0.0, 0.0
    if constraints:
        A = np.array([np.asarray(g, dtype=float) for _, g in constraints]).reshape(len(constraints), m)
        b = -np.array([float(v) for v, _ in constraints])
    else:
        A, b = np.zeros((0, m)), np.zeros(0)
    if not np.all(np.isfinite(c)) or not np.all(np.isfinite(A)) or not np.all(np.isfinite(b)):
        return LPResult(np.zeros(m), "failed", float("nan"), (), float("nan"),
                        "non-finite objective or constraint data")
    if not free.any():
        viol = float(np.max(np.maximum(-b, 0.0))) if b.size else 0.0
        return LPResult(np.zeros(m), "no_free_parameters", 0.0, (), viol, "every parameter is frozen")
    # Only free columns enter the LP (frozen ones are fixed at zero anyway).
    idx = np.flatnonzero(free)
    cz = np.where(np.abs(c[idx]) > 0, c[idx], 0.0)
    Af = A[:, idx]
    status, message, t_star = "optimal", "", 0.0
    res = linprog(cz, A_ub=Af if b.size else None, b_ub=b if b.size else None,
                  bounds=list(zip(lo[idx], hi[idx])), method="highs")
    if res.status == 2:  # infeasible: minimise the largest violation, then the objective
        nf = idx.size
        c1 = np.zeros(nf + 1)
        c1[-1] = 1.0
        A1 = np.hstack([Af, -np.ones((Af.shape[0], 1))])
        r1 = linprog(c1, A_ub=A1, b_ub=b, bounds=list(zip(lo[idx], hi[idx])) + [(0, None)], method="highs")
        if r1.status != 0:
            return LPResult(np.zeros(m), "failed", float("nan"), (), float("nan"), f"min-violation LP: {r1.message}")
        t_star = float(r1.x[-1])
        slack = t_star * (1 + 1e-9) + 1e-12 * max(1.0, np.max(np.abs(b)))
        res = linprog(cz, A_ub=Af, b_ub=b + slack, bounds=list(zip(lo[idx], hi[idx])), method="highs")
        if res.status != 0:
            res = r1
            res_x = r1.x[:-1]
        else:
            res_x = res.x
        status = "infeasible->min_violation"
        message = (f"linearised constraints cannot all be met within the bounds and move limits; "
                   f"step minimises the largest violation ({t_star:.4g})")
    elif res.status != 0:
        return LPResult(np.zeros(m), "failed", float("nan"), (), float("nan"), f"linprog: {res.message}")
    else:
        res_x = res.x
    dp = np.zeros(m)
    dp[idx] = res_x
    dp = np.clip(dp, lo, hi)
    active = []
    for i in idx:
        tol_i = 1e-9 * max(1.0, move[i])
        if dp[i] <= lo[i] + tol_i:
            if bounds[i][0] - p[i] >= -move[i]:
                active.append(f"{names[i]} at lower bound {bounds[i][0]:g}")
            else:
                active.append(f"move d{names[i]}=-{move[i]:g}")
        if dp[i] >= hi[i] - tol_i:
            if bounds[i][1] - p[i] <= move[i]:
                active.append(f"{names[i]} at upper bound {bounds[i][1]:g}")
            else:
                active.append(f"move d{names[i]}=+{move[i]:g}")
    g = A @ dp - b if b.size else np.zeros(0)
    for j, gj in enumerate(g):
        if gj >= -1e-9 * max(1.0, abs(b[j])):
            active.append(labels[j] + (" (violated)" if gj > 1e-9 * max(1.0, abs(b[j])) else ""))
    viol = float(max(np.max(g), 0.0)) if g.size else 0.0
    return LPResult(dp, status, float(c @ dp), tuple(active), viol, message)


# --------------------------------------------------------------------------------------------
# The design cycle
# --------------------------------------------------------------------------------------------


def classify_speed(F: float, sigma_max: float, unstable_between: bool = False) -> str:
    """``"unstable"`` (sigma_max >= 0), ``"unstable_between"`` (unstable between the previous speed
    and this one), ``"stable"`` (F < 0) or ``"indeterminate"`` (sigma_max < 0 <= F).

    Parameters
    ----------
    F : float
        KS stability index at the speed [time unit].
    sigma_max : float
        Largest eigenvalue real part at the speed [time unit].
    unstable_between : bool
        Whether the model was unstable between the previous speed and this one.
    """
    if sigma_max >= 0:
        return "unstable"
    if unstable_between:
        return "unstable_between"
    if F < 0:
        return "stable"
    return "indeterminate"


def _between_flags(model, design, G, speeds, sweep_points):
    """For each speed, whether an instability onset lies strictly between it and the previous one."""
    struct = {k: design[k] for k in ("a_e", "x_bar") if k in design}
    sb = stability_boundaries(model.with_(**struct), max(speeds[-1], 1e-6), gain=G, sweep_points=sweep_points)
    onsets = [c.U for c in sb.crossings if c.direction == "onset"]
    flags = [False] + [any(lo < u < hi for u in onsets) for lo, hi in zip(speeds, speeds[1:])]
    return flags, sb


def _stable_up_to(sb, sigma_first, U_first):
    """Highest U with the closed loop stable on all of [U_first, U] (NaN if unstable at U_first)."""
    if sigma_first >= 0:
        return float("nan")
    above = [c.U for c in sb.crossings if c.direction == "onset" and c.U > U_first]
    return min(above) if above else float("inf")


def _fmt(u: float) -> str:
    return f"{u:g}"


def _critical_eigen_constraints(ig, params, free, move, margin, u):
    """Linearised real parts of the eigenvalues that could reach -margin within the move limits."""
    out = []
    ev = ig.eigenvalues
    G = np.array([ig.eigenvalue_gradient[p] for p in params]).T  # (n, m), complex
    dsig = G.real
    reach = np.abs(dsig[:, free]) @ move[free] if free.any() else np.zeros(ev.size)
    for i in range(ev.size):
        if ev[i].imag < 0 and np.any(np.isclose(ev, ev[i].conjugate(), rtol=0, atol=1e-12 * max(1, abs(ev[i])))):
            continue  # its conjugate carries the same constraint
        if ev[i].real + reach[i] < -margin:
            continue
        if not np.all(np.isfinite(dsig[i])):
            raise _Defective(f"critical eigenvalue {ev[i]:.6g} at U = {_fmt(u)} is not differentiable ({ig.message})")
        label = f"sigma[U={_fmt(u)}, lambda={ev[i]:.4g}] <= {_fmt(-margin) if margin else '0'}"
        out.append((ev[i].real + margin, dsig[i], label))
    return out


class _Defective(Exception):
    """A derivative the LP needs does not exist (a repeated or nearly defective eigenvalue)."""


@dataclass(frozen=True)
class _Evaluation:
    """A design's law, its index at every speed, the speeds' states and the stability boundaries."""

    law: object
    results: list
    states: dict
    boundaries: object  # StabilityBoundaries, or None when the law failed


def _evaluate(model, design, st: TailoringSettings) -> _Evaluation:
    """Step 1: synthesise the law at U_des, evaluate F_sj at every speed and classify the speeds."""
    law = sens.law_sensitivity(model, design, Q=st.Q, R=st.R, weighting=st.weighting)
    results = [sens.evaluate_index(law, u, rho=st.rho, time_unit=st.time_unit, ks_set=st.ks_set) for u in st.speeds]
    if not law.ok:
        return _Evaluation(law, results, {u: "lqr_failed" for u in st.speeds}, None)
    between, sb = _between_flags(model, design, law.G, st.speeds, st.sweep_points)
    states = {u: classify_speed(r.F, r.sigma_max, fl) for u, r, fl in zip(st.speeds, results, between)}
    return _Evaluation(law, results, states, sb)


def _history_row(cycle, design, ev: _Evaluation, st: TailoringSettings, to_seconds) -> dict:
    """The history entry of an evaluated design (:meth:`TailoringHistory.from_cycles`), its LP
    record not yet filled."""
    params, speeds, sb, results = st.parameters, st.speeds, ev.boundaries, ev.results
    per_speed = {"F_s": [r.F for r in results], "sigma_max": [r.sigma_max * to_seconds for r in results],
                 "critical_imag": [r.critical.imag * to_seconds for r in results],
                 "critical_kind": [sens.eigenvalue_kind(r.critical) for r in results],
                 "state": [ev.states[u] for u in speeds]}
    row: dict = {"cycle": cycle, "design": {**{p: design[p] for p in params},
                                            **{k: v for k, v in design.items() if k not in params}},
                 "per_speed": per_speed, "dF_s": {p: [r.gradient[p] for r in results] for p in params},
                 "objective_U": np.nan, "lp_status": "not_solved", "active_constraints": "",
                 "predicted_dF_k": np.nan, "achieved_dF_k": np.nan, "free_parameters": "",
                 "constrained": "", "step_applied": False, "steps": {p: 0.0 for p in params},
                 "lqr_status": ev.law.lqr_status,
                 "stable_up_to": (_stable_up_to(sb, results[0].sigma_max, speeds[0]) if sb is not None else np.nan),
                 "crossings": sb.crossings if sb is not None else (), "note": ""}
    if sb is not None and not sb.consistent:
        row["note"] = f"stability boundaries inconsistent: {sb.message}"
    return row


def objective_index(rule: str, F, states):
    """Step 2: the position of the objective speed U_k in the speed set, or None if none qualifies.

    Parameters
    ----------
    rule : str
        One of :data:`OBJECTIVE_RULES` (module docstring): ``"interval"`` takes the first speed
        whose state is ``unstable`` or ``unstable_between``, ``"unstable"`` the first
        ``unstable`` one, ``"index"`` the first with ``F >= 0``.
    F : sequence of float
        Stability index at each speed of the set, in order [time unit].
    states : sequence of str
        :func:`classify_speed` of each speed, in the same order.
    """
    if rule == "interval":
        cand = [i for i, s in enumerate(states) if s in ("unstable", "unstable_between")]
    elif rule == "unstable":
        cand = [i for i, s in enumerate(states) if s == "unstable"]
    elif rule == "index":
        cand = [i for i, f in enumerate(F) if f >= 0]
    else:
        raise invalid_setting("objective_rule", rule, f"one of {OBJECTIVE_RULES}")
    return cand[0] if cand else None


def _objective_index(rule: str, speeds, ev: _Evaluation):
    """Step 2 for an evaluated design (:func:`objective_index`)."""
    return objective_index(rule, [r.F for r in ev.results], [ev.states[u] for u in speeds])


def _constraint_policy(st: TailoringSettings, u, r, certified) -> str:
    """How speed ``u`` below U_k is constrained: ``"index"``, ``"eigenvalues"`` or ``"ignore"``."""
    if r.F < 0:  # stable, or unstable_between with a certified point (rule "unstable")
        return "index"
    # indeterminate at the point (an unstable speed below U_k cannot exist)
    if st.indeterminate == "auto":
        return "index" if u in certified else "eigenvalues"
    return st.indeterminate


def _constraints(st: TailoringSettings, results, k, certified, free, move):
    """Step 3: linearised constraints of the speeds below U_k, their labels and kinds.

    Raises _Defective when a derivative the LP needs does not exist.
    """
    params, margin = st.parameters, st.constraint_margin
    if not results[k].ok:
        raise _Defective(f"objective U = {_fmt(st.speeds[k])}: {results[k].message}")
    cons, labels, kinds = [], [], []
    for u, r in zip(st.speeds[:k], results[:k]):
        policy = _constraint_policy(st, u, r, certified)
        if policy == "index":
            if not r.ok:
                raise _Defective(f"constraint U = {_fmt(u)}: {r.message}")
            cons.append((r.F + margin, np.array([r.gradient[p] for p in params])))
            labels.append(f"F_s(U={_fmt(u)}) <= {_fmt(-margin) if margin else '0'}")
            kinds.append(f"{_fmt(u)}:F")
        elif policy == "eigenvalues":
            for val, g, lab in _critical_eigen_constraints(r, params, free, move, margin, u):
                cons.append((val, g))
                labels.append(lab)
                kinds.append(f"{_fmt(u)}:sigma")
    return cons, labels, kinds


def _cycle_lp(st: TailoringSettings, design, objective, constraints, labels, free, move, row) -> LPResult:
    """Step 4: the LP of Eq. 14 at the current design and move limits, recorded in the history row."""
    params = st.parameters
    lp = solve_design_lp([design[p] for p in params], np.array([objective.gradient[p] for p in params]),
                         constraints, [st.bounds[p] for p in params], move, free, names=params,
                         constraint_labels=labels)
    row["lp_status"] = lp.status
    row["active_constraints"] = "; ".join(lp.active)
    row["predicted_dF_k"] = lp.predicted
    for p, d in zip(params, lp.dp):
        row["steps"][p] = float(d)
    if lp.message:
        row["note"] = lp.message
    return lp


@dataclass
class _StopRules:
    """Step 6: the counters of the ``converged``, ``no_progress`` and ``max_cycles`` stops."""

    small_steps: int = 0  # consecutive LPs with every |dp_i| < tol_i
    stall: int = 0  # consecutive cycles without progress at the same objective speed
    best_F: float = np.inf
    streak_U: float | None = None

    def track_objective(self, Uk, Fk, no_progress) -> None:
        """Bookkeeping of F_sk at the objective speed, before the LP is solved."""
        if Uk != self.streak_U:
            self.streak_U, self.best_F, self.stall = Uk, Fk, 0
        elif Fk < self.best_F - (no_progress["tol"] if no_progress else 0.0):
            self.best_F, self.stall = Fk, 0
        else:
            self.stall += 1
            self.best_F = min(self.best_F, Fk)

    def after_lp(self, dp, st: TailoringSettings, cycle: int) -> str:
        """The stop reason once the LP is solved (the LP is then an estimate), or "" to go on."""
        tol = np.array([st.convergence["tol"][p] for p in st.parameters])
        self.small_steps = self.small_steps + 1 if np.all(np.abs(dp) < tol) else 0
        if self.small_steps >= st.convergence["cycles"]:
            return "converged"
        if st.no_progress and self.stall >= st.no_progress["cycles"]:
            return f"no_progress: F_s(U={_fmt(self.streak_U)}) not improved for {self.stall} cycles"
        if cycle >= st.max_cycles:
            return "max_cycles"
        return ""


def _plan_step(st: TailoringSettings, ev: _Evaluation, design, cycle, row, certified, rules, move) -> tuple:
    """Steps 2-4 and 6 for an evaluated design under move limits ``move``: ``(stop_reason, lp)``,
    stop_reason "" to apply lp."""
    if not ev.law.ok:
        row["note"] = (f"lqr_failed: LQR at U_des = {design['U_des']:g} failed ({ev.law.lqr_status}): "
                       f"{ev.law.lqr_message}")
        return row["note"], None
    certified.update(u for u, r in zip(st.speeds, ev.results) if r.F < 0)
    k = _objective_index(st.objective_rule, st.speeds, ev)
    if k is None:
        return "all_stable", None
    row["objective_U"] = st.speeds[k]
    rules.track_objective(st.speeds[k], ev.results[k].F, st.no_progress)
    free_names = _free_for_cycle(st.free, cycle + 1)
    free = np.array([p in free_names for p in st.parameters])
    row["free_parameters"] = ",".join(free_names)
    try:
        cons, labels, kinds = _constraints(st, ev.results, k, certified, free, move)
    except _Defective as exc:
        row["note"] = f"defective_eigenvalue: {exc}"
        return row["note"], None
    row["constrained"] = ",".join(dict.fromkeys(kinds))
    lp = _cycle_lp(st, design, ev.results[k], cons, labels, free, move, row)
    if lp.status == "failed":
        return f"lp_failed: {lp.message}", None
    return rules.after_lp(lp.dp, st, cycle), lp


def _note_constant_repeated(row, ev: _Evaluation, st: TailoringSettings) -> None:
    """Append to the row's note where repeated eigenvalues that no parameter moves got derivative zero.

    Roger's lag form has exactly repeated lag poles at ``-b_i U/b`` that the design cannot move
    (:func:`aeroservo.design.sensitivity.ks_sensitivity`); nothing is written when there are none.
    """
    counts = [(u, r.constant_repeated) for u, r in zip(st.speeds, ev.results) if r.constant_repeated]
    if not counts:
        return
    text = ("constant_repeated_eigenvalues (derivative zero): "
            + ", ".join(f"{n} at U = {_fmt(u)}" for u, n in counts))
    row["note"] = f"{row['note']}; {text}" if row["note"] else text


def next_move_limits(move_limits, last_moves, step, policy: str = "fixed") -> tuple:
    """Step 5b: the move limits of the next LP (Eq. 14f), and each parameter's last move.

    ``"fixed"`` keeps the limits. ``"shrink_on_oscillation"`` halves a parameter's limit when
    its step reverses the sign of its previous move (the standard sequential-LP damping of a
    design that oscillates between two vertices of the move-limit box); limits never grow
    back. A step of at most ``1e-9`` of its limit is not a move: a frozen parameter's zero step
    leaves its last move as it was, so its next move is compared with the one before the freeze.

    Parameters
    ----------
    move_limits : array_like, shape (m,)
        Limits the LP that made ``step`` used [units of each design parameter].
    last_moves : array_like, shape (m,)
        Each parameter's last move before ``step`` (0: none yet) [units of each parameter].
    step : array_like, shape (m,)
        The step just applied [units of each design parameter].
    policy : str
        One of :data:`MOVE_LIMIT_POLICIES`.

    Returns
    -------
    move : ndarray, shape (m,)
        Limits of the next LP.
    last : ndarray, shape (m,)
        Each parameter's last move, ``step`` included.

    Raises
    ------
    ValueError
        For an unknown ``policy``, naming the key and the valid choices.
    """
    move = np.asarray(move_limits, dtype=float)
    last, step = np.asarray(last_moves, dtype=float), np.asarray(step, dtype=float)
    moved = np.abs(step) > 1e-9 * move
    new_last = np.where(moved, step, last)
    if policy == "fixed":
        return move.copy(), new_last
    if policy != "shrink_on_oscillation":
        raise invalid_setting("move_limit_policy", policy, f"one of {MOVE_LIMIT_POLICIES}")
    return np.where(moved & (step * last < 0), 0.5 * move, move), new_last


def _apply_step(design, st: TailoringSettings, dp) -> dict:
    """Step 5: the next design, ``p + dp`` held inside the side constraints."""
    new = dict(design)
    for p, d in zip(st.parameters, dp):
        lo, hi = st.bounds[p]
        new[p] = float(np.clip(design[p] + d, lo, hi))
    return new


def tailor(model, design0: Mapping, settings: Mapping) -> TailoringRun:
    """Run the integrated aeroservoelastic tailoring procedure (Eqs. 13-14).

    Parameters
    ----------
    model : Airfoil or Aircraft
        Base model (its own ``a_e`` and ``x_bar`` are replaced by the design's).
    design0 : mapping
        Initial design: ``a_e``, ``U_des`` (and ``x_bar``, ``Q_theta`` for an Aircraft), inside
        the model's ranges (:func:`aeroservo.physics.models.design_ranges`). Keys not in
        ``settings["parameters"]`` stay fixed.
    settings : mapping
        ``speeds``
            airspeeds U_j [-] at which F_sj is evaluated (e.g. ``[2, 3, ..., 10]``).
        ``parameters``
            ordered names of the LP variables, e.g. ``[a_e, U_des]``.
        ``bounds``
            ``{name: [lo, hi]}`` side constraints (Eq. 14e), inside the model's range of each.
        ``move_limits``
            ``{name: step}`` absolute move limits (Eq. 14f).
        ``free`` (optional)
            a list of the names free in every cycle, or ``{default: [...], overrides:
            {"lo-hi" or cycle: [...]}}``; default: every parameter.
        ``max_cycles``
            steps to apply, >= 0 (history has up to ``max_cycles + 1`` rows).
        ``convergence`` (optional)
            ``{tol: number or {name: number}, cycles: N}``: stop when every ``|dp_i| < tol_i``
            in N consecutive LPs; default tol = 1e-3 move limit, N = 2.
        ``no_progress`` (optional)
            ``{cycles: N, tol: t}``: stop when F_sk has not fallen below its best value
            minus t at the same objective speed for N consecutive cycles; default off.
        ``rho``, ``weighting``, ``time_unit``, ``Q``, ``R`` (optional)
            as in :func:`aeroservo.design.sensitivity.index_and_gradient` (defaults 1.0, "omega_h",
            "seconds", None, 1.0).
        ``constraint_margin`` (optional)
            linearised F_sj <= -margin for constrained speeds (default 0).
        ``objective_rule``, ``indeterminate`` (optional)
            see the module docstring (defaults "interval", "auto").
        ``sweep_points`` (optional)
            points of the unstable-count sweep that cross-checks each closed loop's crossings
            (default :data:`aeroservo.physics.stability.SWEEP_POINTS`).
        ``ks_set`` (optional)
            the eigenvalues F_sj sums, ``"all_eigenvalues"`` (default) or ``"pairs_once"``
            (:func:`aeroservo.physics.stability.ks_members`).
        ``move_limit_policy`` (optional)
            ``"fixed"`` (default) or ``"shrink_on_oscillation"`` (:func:`next_move_limits`).

    Returns
    -------
    TailoringRun
        ``history`` columns: ``cycle``; each parameter; ``objective_U [-]``;
        ``F_s(U=<u>) [-]`` (in the index's time unit), ``sigma_max(U=<u>) [1/s]``,
        ``critical_imag(U=<u>) [1/s]`` and ``critical_kind(U=<u>)`` (``real`` or ``complex``:
        the least-damped eigenvalue, whose real part is sigma_max), ``state(U=<u>)`` (stable / indeterminate / unstable_between / unstable) per speed;
        ``dF_s(U=<u>)/d<name>`` per speed and parameter; ``lp_status``;
        ``active_constraints``; ``predicted_dF_k [-]``; ``achieved_dF_k [-]`` (from the next
        row at the same U_k); ``free_parameters``; ``constrained``; ``step_applied``;
        ``d<name>`` (the LP step); ``lqr_status``; ``stable_up_to [-]`` (highest U such that the
        closed loop, law held fixed, is stable on all of [lowest speed, U]; inf if stable up to
        the highest speed; NaN if unstable at the lowest speed) and ``crossings`` (every
        closed-loop stability crossing in (0, highest speed]); ``note``; and, unless
        ``move_limit_policy`` is ``"fixed"``, ``move_limit_<name>`` (the move limit the row's
        LP used) per parameter.

    Raises
    ------
    ValueError
        For invalid settings (naming the key) or an invalid design0. Numerical trouble does
        not raise: it stops the run with a ``stop_reason``.
    """
    st = parse_settings(model, design0, settings)
    design = sens.check_design(model, design0)
    to_seconds = model.time_scale if st.time_unit == "omega_h" else 1.0
    rows: list[dict] = []
    certified: set = set()  # speeds certified stable (F_sj < 0) at some cycle of the run
    rules = _StopRules()
    cycle, previous = 0, None  # previous: (row index, objective speed, F_k) of the applied step
    move = np.array([st.move_limits[p] for p in st.parameters])
    last_moves = np.zeros(move.size)
    while True:
        evaluation = _evaluate(model, design, st)
        row = _history_row(cycle, design, evaluation, st, to_seconds)
        if st.move_limit_policy != "fixed":  # the default's columns stay as they were
            row["move_limits"] = {p: float(m) for p, m in zip(st.parameters, move)}
        if previous is not None:  # achieved change of the previous cycle's objective
            i_prev, u_prev, F_prev = previous
            rows[i_prev]["achieved_dF_k"] = evaluation.results[st.speeds.index(u_prev)].F - F_prev
        rows.append(row)
        stop_reason, lp = _plan_step(st, evaluation, design, cycle, row, certified, rules, move)
        _note_constant_repeated(row, evaluation, st)
        if stop_reason:
            break
        Uk = row["objective_U"]
        previous = (len(rows) - 1, Uk, evaluation.results[st.speeds.index(Uk)].F)
        design = _apply_step(design, st, lp.dp)
        move, last_moves = next_move_limits(move, last_moves, lp.dp, st.move_limit_policy)
        row["step_applied"] = True
        cycle += 1
    return TailoringRun(tailoring_history=TailoringHistory.from_cycles(st.speeds, st.parameters, rows),
                        final_design=dict(design), stop_reason=stop_reason, settings=st.as_dict())
