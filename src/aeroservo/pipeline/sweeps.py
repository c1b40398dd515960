"""Studies of what the paper leaves open: how a reconstructed choice moves its key results."""
from __future__ import annotations

import dataclasses

import numpy as np
import pandas as pd

from .cases import entries_for
from ..design.ridges import ridge_speed
from ..design.control import closed_loop_boundaries, cost_grid
from ..physics.stability import SWEEP_POINTS, stability_boundaries

__all__ = ["weighting_study", "KEY_RESULT_PARTS", "KeyResultSettings", "key_result_rows", "key_results",
           "sweep_key_results", "sweep_table"]


def weighting_study(airfoil, aircraft, weightings, *, X0, a_e, U_des: float = 6.0, U_max: float = 15.0,
                    ridge_a_e=(-0.6, -0.3, 0.0), ridge_U=(6.5, 9.5, 61),
                    sweep_points: int = SWEEP_POINTS) -> pd.DataFrame:
    """The paper's statements about Figs. 3, 5 and 6 under each LQR weighting convention.

    Parameters
    ----------
    airfoil, aircraft : Airfoil, Aircraft
        Base models (their ``a_e`` is replaced).
    weightings : sequence of str
        Conventions to compare (see :mod:`aeroservo.design.control`).
    X0 : mapping
        Initial state of the cost, read in each convention's units; shared by both models, each
        takes the entries that name its own states (:func:`aeroservo.pipeline.cases.entries_for`).
    a_e : 1-D array_like
        Shear-centre positions for the closed-loop envelope (Fig. 6) [-].
    U_des, U_max : float
        Design speed of Fig. 6 and the upper end of its speed range [-].
    ridge_a_e, ridge_U
        Where to look for the aircraft's second cost ridge (Fig. 3): shear-centre positions,
        and the design-speed grid (start, stop, num) searched for a local maximum of J.
    sweep_points : int
        Points of the unstable-count sweep that cross-checks every set of crossings (config
        ``stability.sweep_points``).

    Returns
    -------
    DataFrame
        One row per convention and metric: ``weighting``, ``metric``, ``value``, ``paper``
        (what the paper says), ``agrees`` (bool).
    """
    a_e = np.asarray(a_e, dtype=float)
    U_ridge = np.linspace(*ridge_U[:2], int(ridge_U[2]))
    rows = []
    sweep = {"sweep_points": sweep_points}
    open_div_0 = stability_boundaries(airfoil.with_(a_e=0.0), U_max, **sweep).first("divergence")
    models = [airfoil.with_(a_e=float(x)) for x in a_e]
    open_ = np.array([stability_boundaries(m, U_max, **sweep).stable_up_to for m in models])
    for w in weightings:
        _, summary = closed_loop_boundaries(models, [{"a_e [-]": float(x)} for x in a_e], U_des, U_max,
                                            X0=entries_for(airfoil, X0), weighting=w, **sweep)
        gain = summary["stable_up_to [-]"].to_numpy() - open_
        best = int(np.nanargmax(summary["stable_up_to [-]"].to_numpy()))
        i0 = int(np.argmin(np.abs(a_e)))
        closed_div_0 = summary["U_divergence [-]"].iloc[i0]
        extended = a_e[gain > 0.05]
        rows += [
            (w, "airfoil: a_e range where the law designed at 6 raises the stable speed",
             f"{extended.min():.2f} .. {extended.max():.2f}" if extended.size else "none",
             "control extends the envelope over a range of a_e", bool(extended.size)),
            (w, "airfoil: highest closed-loop stable speed (its a_e)",
             f"{summary['stable_up_to [-]'].iloc[best]:.2f} (a_e = {a_e[best]:.2f})",
             "tailoring reaches stability at 7 and 8, not 9, near a_e = -0.19",
             bool(8.0 <= summary["stable_up_to [-]"].iloc[best] < 9.5)),
            (w, "airfoil: closed-loop divergence at a_e = 0 (open loop)",
             f"{closed_div_0:.2f} ({open_div_0:.2f})", "below the open-loop divergence speed",
             bool(closed_div_0 < open_div_0)),
        ]
        grid = cost_grid(aircraft, list(ridge_a_e), U_ridge, X0=entries_for(aircraft, X0), weighting=w)
        ridges = [ridge_speed(grid.J[i], U_ridge) for i in range(len(ridge_a_e))]
        in_band = [7.0 <= r <= 8.0 for r in ridges]
        rows.append((w, "aircraft: cost ridge speed at a_e = " + ", ".join(f"{x:g}" for x in ridge_a_e),
                     ", ".join("none" if np.isnan(r) else f"{r:.2f}" for r in ridges),
                     "high cost over a_e -0.45 .. 0 at U_des 7 .. 8", bool(all(in_band))))
    return pd.DataFrame(rows, columns=["weighting", "metric", "value", "paper", "agrees"])


def _airfoil_open_loop_rows(case, s):
    rows = []
    for x in (-0.4, 0.0):
        sb = stability_boundaries(case.model.with_(a_e=x), s.U_max, sweep_points=case.need("stability"))
        rows += [(f"airfoil open-loop flutter U, a_e = {x:g}", sb.first("flutter")),
                 (f"airfoil open-loop divergence U, a_e = {x:g}", sb.first("divergence"))]
    return rows


def _aircraft_open_loop_rows(case, s):
    def first_flutter(model):
        return stability_boundaries(model, s.U_max, sweep_points=case.need("stability")).first("flutter")
    aircraft = case.model
    return [("aircraft (no tail) first flutter U, a_e = -0.4", first_flutter(aircraft.with_(a_e=-0.4))),
            (f"aircraft (b_t/b = {s.tail_ratio:g}) first flutter U, a_e = -0.4",
             first_flutter(aircraft.with_(a_e=-0.4, tail_ratio=s.tail_ratio)))]


def _airfoil_cost_peak_rows(case, s):
    U_peak = np.linspace(5.0, 7.0, 41)
    peak = cost_grid(case.model, [-0.4], U_peak, **case.need("lqr").kwargs())
    return [("airfoil cost peak U_des, a_e = -0.4", ridge_speed(peak.J[0], U_peak))]


def _aircraft_cost_ridge_rows(case, s):
    U_ridge = np.linspace(6.5, 9.5, 61)
    ridge = cost_grid(case.model, [-0.3], U_ridge, **case.need("lqr").kwargs())
    return [("aircraft cost ridge U_des, a_e = -0.3", ridge_speed(ridge.J[0], U_ridge))]


def _airfoil_envelope_rows(case, s):
    a_e = np.asarray(s.a_e, dtype=float)
    _, summary = closed_loop_boundaries([case.model.with_(a_e=float(x)) for x in a_e],
                                        [{"a_e [-]": float(x)} for x in a_e], s.U_des, s.U_max,
                                        **case.need("lqr").kwargs(), sweep_points=case.need("stability"))
    stable = summary["stable_up_to [-]"].to_numpy(dtype=float)
    best = int(np.nanargmax(stable)) if np.isfinite(stable).any() else 0
    return [(f"airfoil closed-loop (U_des = {s.U_des:g}) highest stable U", stable[best]),
            (f"airfoil closed-loop (U_des = {s.U_des:g}) a_e of the highest stable U", a_e[best]),
            (f"airfoil closed-loop (U_des = {s.U_des:g}) stable U at a_e = -0.4",
             float(summary.loc[np.argmin(np.abs(a_e + 0.4)), "stable_up_to [-]"]))]


def _tailoring_rows(case, s):
    from ..design.tailoring import tailor

    run = case.need("tailoring")
    history = tailor(case.at(tail_ratio=run.tail_ratio), run.design0, run.settings).tailoring_history
    return ([(f"{case.kind} tailoring final {name}", float(history.values(name)[-1]))
             for name in run.settings["parameters"]]
            + [(f"{case.kind} tailoring final stable U", float(history.stable_up_to[-1]))])


#: The parts of the key results: each reads one model's case with the listed parts only
#: (:data:`aeroservo.pipeline.cases.CASE_PARTS`), so variants whose restricted cases are equal
#: share it (:func:`sweep_key_results`): ``{part: (model kind, case parts, its rows)}``.
KEY_RESULT_PARTS = {
    "airfoil open loop": ("airfoil", ("stability",), _airfoil_open_loop_rows),
    "aircraft open loop": ("aircraft", ("stability",), _aircraft_open_loop_rows),
    "airfoil cost peak": ("airfoil", ("lqr",), _airfoil_cost_peak_rows),
    "aircraft cost ridge": ("aircraft", ("lqr",), _aircraft_cost_ridge_rows),
    "airfoil envelope": ("airfoil", ("lqr", "stability"), _airfoil_envelope_rows),
    "airfoil tailoring": ("airfoil", ("tailoring",), _tailoring_rows),
    "aircraft tailoring": ("aircraft", ("tailoring",), _tailoring_rows),
}


@dataclasses.dataclass(frozen=True)
class KeyResultSettings:
    """What the key results read besides the models' cases (config ``weighting_study``).

    Attributes
    ----------
    a_e : tuple of float
        Shear-centre positions of the closed-loop envelope [-].
    U_des, U_max : float
        Design speed of the envelope and the top of the speed range [-].
    tail_ratio : float
        Tail size ``b_t/b`` [-] of the aircraft-with-tail flutter speed.
    """

    a_e: tuple = tuple(np.linspace(-0.6, 0.2, 41).tolist())
    U_des: float = 6.0
    U_max: float = 15.0
    tail_ratio: float = 1.0


def key_result_rows(part: str, case, settings: KeyResultSettings = KeyResultSettings()) -> list:
    """The rows ``(metric, value)`` of one part of the key results (:data:`KEY_RESULT_PARTS`).

    Parameters
    ----------
    part : str
        A key of :data:`KEY_RESULT_PARTS`.
    case : ModelCase
        The case of the part's model, with (at least) the part's case parts.
    settings : KeyResultSettings

    Returns
    -------
    list of (str, float)
        inf where the instability does not occur below ``U_max``, nan where a result does not
        exist (e.g. no cost ridge in the searched band).
    """
    if part not in KEY_RESULT_PARTS:
        raise ValueError(f"invalid key-result part {part!r}: must be one of {list(KEY_RESULT_PARTS)}")
    return KEY_RESULT_PARTS[part][2](case, settings)


def _frame(rows) -> pd.DataFrame:
    return pd.DataFrame(rows, columns=["metric", "value"]).astype({"value": float})


def key_results(airfoil, aircraft, settings: KeyResultSettings = KeyResultSettings(), *,
                parts=tuple(KEY_RESULT_PARTS)) -> pd.DataFrame:
    """The results an assumption might move, for one pair of model cases.

    Parameters
    ----------
    airfoil, aircraft : ModelCase
        The paper's models' cases under the assumptions being tested, with every part
        (:meth:`aeroservo.pipeline.cases.ModelCase.from_config`).
    settings : KeyResultSettings
    parts : sequence of str
        Which of :data:`KEY_RESULT_PARTS` to compute (default all; e.g. leave out the
        tailoring runs).

    Returns
    -------
    DataFrame
        ``metric``, ``value`` (float; :func:`key_result_rows`).
    """
    cases = {"airfoil": airfoil, "aircraft": aircraft}
    return _frame([row for part in parts for row in key_result_rows(part, cases[KEY_RESULT_PARTS[part][0]], settings)])


def sweep_key_results(variants, settings: KeyResultSettings = KeyResultSettings(), *, parts=tuple(KEY_RESULT_PARTS)):
    """:func:`key_results` of each of ``variants``, each part computed once per distinct input.

    A part reads its model's case restricted to the part's case parts
    (:meth:`aeroservo.pipeline.cases.ModelCase.only`), so a variant whose restricted case equals an
    earlier one's (an aircraft-only assumption, for the airfoil's parts) takes that variant's
    rows: the rows a fresh call computes.

    Parameters
    ----------
    variants : iterable of (ModelCase, ModelCase)
        The airfoil's and the aircraft's case of each variant.
    settings : KeyResultSettings
    parts : sequence of str
        As for :func:`key_results`.

    Yields
    ------
    DataFrame
        Each variant's key results, in order (as soon as each is done).
    """
    done = []  # (part, restricted case, rows): a few dozen, compared by value
    for airfoil, aircraft in variants:
        cases, rows = {"airfoil": airfoil, "aircraft": aircraft}, []
        for part in parts:
            kind, case_parts, _ = KEY_RESULT_PARTS[part]
            case = cases[kind].only(case_parts)
            found = next((r for p, c, r in done if p == part and c == case), None)
            if found is None:
                found = key_result_rows(part, case, settings)
                done.append((part, case, found))
            rows += found
        yield _frame(rows)


def sweep_table(results) -> pd.DataFrame:
    """Gather key results of every variant into one table with the change from the baseline.

    Parameters
    ----------
    results : sequence of (assumption, value, DataFrame)
        The baseline has assumption ``"baseline"``; each DataFrame as from :func:`key_results`.

    Returns
    -------
    DataFrame
        ``assumption``, ``value``, ``metric``, ``result``, ``baseline``, ``change`` (result −
        baseline; nan unless both are finite) and ``appears`` (+1 / −1 when the result is finite
        only in the variant / only in the baseline, e.g. an instability that appears or vanishes).
    """
    base = next(frame for name, _, frame in results if name == "baseline").set_index("metric")["value"]
    rows = []
    for name, value, frame in results:
        for metric, result in zip(frame["metric"], frame["value"]):
            b = base.get(metric, np.nan)
            finite_r, finite_b = bool(np.isfinite(result)), bool(np.isfinite(b))
            appears = 0 if finite_r == finite_b else (1 if finite_r else -1)
            change = result - b if finite_r and finite_b else np.nan
            rows.append((name, str(value), metric, result, b, change, appears))
    return pd.DataFrame(rows, columns=["assumption", "value", "metric", "result", "baseline", "change", "appears"])
