"""The checks of the tailoring histories (Figs. 7 and 9-13), read from the tables
``fig07_airfoil_history`` and ``fig10_aircraft_history`` (:mod:`aeroservo.paper.claims`), each read
back as a :class:`~aeroservo.design.tailoring_history.TailoringHistory` in one place (:func:`_history`)
and read through its accessors.
"""
from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np

from ...design.tailoring_history import TailoringHistory
from .records import ClaimCheck, Reading, discrepancy
from .tables import fmt


def _history(data: Mapping, name: str) -> TailoringHistory:
    """The history table ``name`` of ``data``, its rows in cycle order, as a typed history."""
    frame = data[name]
    if frame.empty:
        raise ValueError(f"{name} has no rows")
    return TailoringHistory.from_frame(frame.sort_values("cycle", kind="stable").reset_index(drop=True))


def _first_cycle(history: TailoringHistory, mask) -> int | None:
    mask = np.asarray(mask, dtype=bool)
    return int(np.asarray(history.cycles)[mask][0]) if mask.any() else None


def _row(history: TailoringHistory, cycle: int) -> int | None:
    """The row of ``cycle`` (the first, as a table indexed by cycle gives), or None."""
    rows = np.flatnonzero(np.asarray(history.cycles) == cycle)
    return int(rows[0]) if rows.size else None


def _reached(history: TailoringHistory, U: float) -> tuple[int | None, str]:
    """First cycle whose objective is above ``U`` (stable through U) and, if stability through U
    is lost again later, the cycles where that happens."""
    above = history.objective_U > U
    first = _first_cycle(history, above)
    if first is None:
        return None, f"never stable through {U:g}"
    cycles = np.asarray(history.cycles)
    lost = [int(c) for c, ok in zip(cycles, above) if c > first and not ok]
    text = f"stable through {U:g} from cycle {first}"
    if lost:
        text += f"; lost again at cycle(s) {', '.join(map(str, lost))}"
    return first, text


def initial_objective(claim, data, context) -> Reading:
    """Cycle 0's objective speed of the claim's history."""
    h = _history(data, claim.sources[0])
    U0 = float(h.objective_U[0])
    return Reading(U0, f"first objective U = {fmt(U0, 0)}", "objective_U [-] of cycle 0")


def initial_objective_and_index(claim, data, context) -> Reading:
    """Cycle 0's objective speed and its stability index at ``claim.where["F_s at"]``."""
    h = _history(data, claim.sources[0])
    U0, U = float(h.objective_U[0]), claim.where["F_s at"]
    F = float(h.F_s(U)[0])
    return Reading({"objective": U0, "F_s": F}, f"first objective U = {fmt(U0, 0)}; F_s({U:g}) = {F:.3f}", "cycle 0")


def unstable_first(claim, reading) -> ClaimCheck:
    """Reproduced if the first objective is the paper's and the index there is positive
    (unstable); qualitatively if the first objective is at most ``claim.qualitative``; the
    ratio counts the run's speed steps to the paper's."""
    U0, F = reading.value["objective"], reading.value["F_s"]
    verdict = ("reproduced" if U0 == claim.paper and F > 0 else
               "qualitatively" if U0 <= claim.qualitative else "not")
    steps = abs(U0 - claim.paper) / claim.step if math.isfinite(U0) else math.inf
    return ClaimCheck(reading.text, verdict, reading.evidence, discrepancy(verdict, steps))


def first_step(claim, data, context) -> Reading:
    """The change of each design parameter of ``claim.paper`` in the first cycle; one part per
    parameter: it moves in the paper's direction (``"up"`` or ``"down"``)."""
    h = _history(data, claim.sources[0])
    values = {name: h.values(name) for name in claim.paper}
    if len(h.cycles) < 2:
        return Reading(None, "no step taken", "history has one row")
    changes = {name: float(v[1] - v[0]) for name, v in values.items()}
    return Reading(tuple(change > 0 if claim.paper[name] == "up" else change < 0 for name, change in changes.items()),
                   "cycle 1: " + ", ".join(f"delta {name} = {change:+.3f}" for name, change in changes.items()),
                   "rows cycle 0 and 1")


def stability_lost_again(claim, data, context) -> Reading:
    """The first cycle after which the objective falls back to ``claim.where["U"]`` from above
    and a_e then decreases (a second flutter mode regained by moving the shear centre forward)."""
    h = _history(data, claim.sources[0])
    a, U = h.values("a_e"), claim.where["U"]
    obj, cycles = h.objective_U, np.asarray(h.cycles)
    events = [int(cycles[i]) for i in range(1, len(cycles))
              if obj[i] <= U < obj[i - 1] and (i + 1 >= len(cycles) or a[i + 1] < a[i])]
    if not events:
        return Reading(None, f"stability at {U:g} never lost after being reached",
                       f"objective_U falling back to {U:g}")
    return Reading(events[0], f"stability at {U:g} lost at cycle {events[0]}"
                   + (f" (also {events[1:]})" if len(events) > 1 else ""),
                   f"objective_U falling back to {U:g}, then a_e decreasing")


def first_stable_through(claim, data, context) -> Reading:
    """The first cycle stable through ``claim.where["U"]`` (objective above it), and the cycles
    where that is lost again (:func:`_reached`)."""
    U = claim.where["U"]
    cycle, text = _reached(_history(data, claim.sources[0]), U)
    return Reading(cycle, text, f"first cycle with objective_U > {U:g}")


def never_stable_at(claim, data, context) -> Reading:
    """The stability index at ``claim.where["U"]`` over all cycles; one part: never negative."""
    h = _history(data, claim.sources[0])
    U = claim.where["U"]
    F = h.F_s(U)
    c = _first_cycle(h, F < 0)
    text = f"min F_s({U:g}) = {np.nanmin(F):.3f}" + ("" if c is None else f"; negative from cycle {c}")
    return Reading((c is None,), text, f"F_s(U={U:g}) over all cycles")


def last_cycle(claim, data, context) -> Reading:
    """The largest cycle number of the claim's history."""
    last = int(_history(data, claim.sources[0]).cycles[-1])
    return Reading(last, f"last cycle {last}", "largest cycle number")


def final_value(claim, data, context) -> Reading:
    """The last row's value of the design parameter ``claim.where["parameter"]``."""
    h = _history(data, claim.sources[0])
    name = claim.where["parameter"]
    value = float(h.values(name)[-1])
    return Reading(value, f"final {name} = {value:.3f}", f"{name} of the last row")


def final_change(claim, data, context) -> Reading:
    """The change of ``claim.where["parameter"]`` from the first row to the last."""
    h = _history(data, claim.sources[0])
    name = claim.where["parameter"]
    first, last = h.values(name)[[0, -1]]
    return Reading(float(last - first), f"final {name} = {last:.3f} (initial {first:.3f})",
                   f"{name} first and last rows")


def _last_crossings(h: TailoringHistory) -> tuple:
    """The last row's crossings ``(kind, direction, U [-])``; none if the history records none."""
    return h.crossings(int(h.cycles[-1])) if h.crossing_cells is not None else ()


def final_instabilities(claim, data, context) -> Reading:
    """The last row's closed-loop onsets: the kind of the first and the number of flutter onsets."""
    onsets = [c for c in _last_crossings(_history(data, claim.sources[0])) if c[1] == "onset"]
    if not onsets:
        return Reading(None, "no closed-loop instability in range", "crossings of the last row")
    first = min(onsets, key=lambda c: c[2])
    n_flutter = sum(1 for c in onsets if c[0] == "flutter")
    return Reading({"first": first[0], "flutter onsets": n_flutter},
                   f"first instability {first[0]} at {first[2]:.2f}; {n_flutter} flutter onset(s)",
                   "crossings of the last row")


def flutter_modes(claim, reading) -> ClaimCheck:
    """Reproduced if the first instability is flutter and there are at least
    ``claim.reproduced`` flutter onsets; qualitatively if limited by flutter alone; not if by
    divergence or without any instability."""
    v = reading.value
    if v is None:
        return ClaimCheck(reading.text, "not", reading.evidence)
    verdict = ("reproduced" if v["first"] == "flutter" and v["flutter onsets"] >= claim.reproduced else
               "qualitatively" if v["first"] == "flutter" else "not")
    return ClaimCheck(reading.text, verdict, reading.evidence)


def sensitivity_grew(claim, data, context) -> Reading:
    """|dF_s(U)/dQ_theta| before and after the cycles ``claim.where["cycles"]`` at each speed of
    ``claim.where["U"]``; one part per speed: it grew."""
    before_cycle, after_cycle = claim.where["cycles"]
    h = _history(data, claim.sources[0])
    before_row, after_row = _row(h, before_cycle), _row(h, after_cycle)
    if before_row is None or after_row is None:
        return Reading(None, f"history shorter than {after_cycle} cycles", f"rows {before_cycle} and {after_cycle}")
    grew, text = [], []
    for U in claim.where["U"]:
        dF = h.dF_s(U, "Q_theta")
        before, after = abs(float(dF[before_row])), abs(float(dF[after_row]))
        grew.append(after > before)
        text.append(f"|dF_s({U:g})/dQ_theta| {before:.3g} -> {after:.3g}")
    return Reading(tuple(grew), "; ".join(text), f"rows cycle {before_cycle} and {after_cycle}")


def final_structure(claim, data, context) -> Reading:
    """The first and last rows' values of the parameters of ``claim.paper``."""
    h = _history(data, claim.sources[0])
    first = {name: float(h.values(name)[0]) for name in claim.paper}
    last = {name: float(h.values(name)[-1]) for name in claim.paper}
    return Reading({"first": first, "last": last},
                   "final " + ", ".join(f"{name} = {value:.3f}" for name, value in last.items()), "last row")


def moved_to(claim, reading) -> ClaimCheck:
    """Reproduced if every parameter is within its tolerance of the paper's; qualitatively if
    every one moved from its initial value in the direction of ``claim.qualitative`` (``"up"``
    or ``"down"``); the ratio is the largest distance over its tolerance."""
    first, last, paper, tolerance = reading.value["first"], reading.value["last"], claim.paper, claim.reproduced
    moved = [last[n] > first[n] if way == "up" else last[n] < first[n] for n, way in claim.qualitative.items()]
    verdict = ("reproduced" if all(abs(last[n] - paper[n]) <= tolerance[n] for n in paper) else
               "qualitatively" if all(moved) else "not")
    return ClaimCheck(reading.text, verdict, reading.evidence,
                      discrepancy(verdict, max(abs(last[n] - paper[n]) / tolerance[n] for n in paper)))


def final_flutter(claim, data, context) -> Reading:
    """The last row's lowest flutter onset that no later flutter recovery follows."""
    flutter = [c for c in _last_crossings(_history(data, claim.sources[0])) if c[0] == "flutter"]
    lasting = [c[2] for i, c in enumerate(flutter) if c[1] == "onset"
               and not any(d[1] == "recovery" and d[2] > c[2] for d in flutter[i + 1:])]
    if not lasting:
        return Reading(None, "no lasting flutter onset in range", "crossings of the last row")
    return Reading(min(lasting), f"final flutter onset U = {min(lasting):.2f}", "crossings of the last row")


def hump(claim, data, context) -> Reading:
    """The last row's flutter onsets within ``claim.reproduced["onset"]`` of ``claim.paper["U"]``
    followed by a recovery (a hump), and its sigma_max at the paper's speed; one part: a hump,
    or sigma_max within ``claim.reproduced["sigma_max"]`` [1/s] below zero (a nearly critical
    mode)."""
    h = _history(data, claim.sources[0])
    U, width = claim.paper["U"], claim.reproduced["onset"]
    cross = _last_crossings(h)
    humps = [c[2] for i, c in enumerate(cross)
             if c[0] == "flutter" and c[1] == "onset" and U - width <= c[2] <= U + width
             and any(d[0] == "flutter" and d[1] == "recovery" for d in cross[i + 1:])]
    sigma = float(h.sigma_max(U)[-1])
    text = (f"hump onset at {humps[0]:.2f}; " if humps else f"no hump crossing in [{U - width:g}, {U + width:g}]; ") + \
        f"sigma_max({U:g}) = {sigma:.3f} 1/s"
    return Reading((bool(humps) or -claim.reproduced["sigma_max"] <= sigma <= 0,), text, "last row")


def initial_divergence(claim, data, context) -> Reading:
    """Cycle 0's least-damped eigenvalue (critical_kind, sigma_max) at each speed of
    ``claim.paper["U"]``; one part per speed: an unstable real root. A real root unstable from
    low speed counts as much as a divergence onset below them: the paper speaks of the
    instabilities at those speeds, not of where they begin."""
    h = _history(data, claim.sources[0])
    diverging, text = [], []
    for U in claim.paper["U"]:
        sigma, kind = float(h.sigma_max(U)[0]), h.critical_kind(U)[0]
        kind = kind if kind in ("real", "complex") else "no"   # "" where the LQR failed
        diverging.append(kind == "real" and sigma > 0)
        text.append(f"U = {U:g}: {kind} root, sigma_max {sigma:+.3f} 1/s")
    return Reading(tuple(diverging), "cycle 0: " + "; ".join(text), "critical eigenvalue of cycle 0")
