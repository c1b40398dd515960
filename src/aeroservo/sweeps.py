"""Studies of what the paper leaves open: how a reconstructed choice moves its key results."""
from __future__ import annotations

import dataclasses
import pickle
from collections.abc import Mapping

import numpy as np
import pandas as pd

from .cases import entries_for
from .ridges import ridge_speed
from .control import closed_loop_boundaries, cost_grid
from .stability import SWEEP_POINTS, stability_boundaries

__all__ = ["weighting_study", "key_results", "sweep_table"]


def weighting_study(airfoil, aircraft, weightings, *, X0, a_e, U_des: float = 6.0, U_max: float = 15.0,
                    ridge_a_e=(-0.6, -0.3, 0.0), ridge_U=(6.5, 9.5, 61),
                    sweep_points: int = SWEEP_POINTS) -> pd.DataFrame:
    """The paper's statements about Figs. 3, 5 and 6 under each LQR weighting convention.

    Parameters
    ----------
    airfoil, aircraft : Airfoil, Aircraft
        Base models (their ``a_e`` is replaced).
    weightings : sequence of str
        Conventions to compare (see :mod:`aeroservo.control`).
    X0 : mapping
        Initial state of the cost, read in each convention's units; shared by both models, each
        takes the entries that name its own states (:func:`aeroservo.cases.entries_for`).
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


def key_results(airfoil, aircraft, *, X0, Q=None, R: float = 1.0, weighting: str | float = "omega_h",
                x0_rates: str = "weighting",
                airfoil_run=None, aircraft_run=None, a_e=None, U_des: float = 6.0,
                U_max: float = 15.0, tail_ratio: float = 1.0, sweep_points: int = SWEEP_POINTS,
                reuse: dict | None = None) -> pd.DataFrame:
    """The results an assumption might move, for one set of models and settings.

    Parameters
    ----------
    airfoil, aircraft : Airfoil, Aircraft
        The paper's models under the assumptions being tested (the aircraft without tail).
    X0, Q, R, weighting, x0_rates
        LQR settings (see :func:`aeroservo.control.lqr_design`), shared by both models: each
        takes the entries of ``X0`` and ``Q`` that name its own states
        (:func:`aeroservo.cases.entries_for`).
    airfoil_run, aircraft_run : (design0, settings) or None
        Tailoring runs (:func:`aeroservo.tailoring.tailor`); skipped when None.
    a_e : 1-D array_like, optional
        Shear-centre positions for the closed-loop envelope [-]; default 41 points from -0.6
        to 0.2.
    U_des, U_max : float
        Design speed of the envelope and the top of the speed range [-].
    tail_ratio : float
        Tail size ``b_t/b`` [-] for the aircraft-with-tail flutter speed (moves with the tail assumptions).
    sweep_points : int
        Points of the unstable-count sweep that cross-checks every set of crossings (config
        ``stability.sweep_points``; the tailoring runs take theirs from their settings).
    reuse : dict, optional
        The rows of earlier calls' parts, by their exact inputs (filled here). One dict passed to
        the calls of an assumptions sweep computes once each part an assumption leaves unchanged
        (a tailoring-only assumption: everything but the tailoring runs; an aircraft-only one:
        the airfoil's rows); the rows are those a fresh call computes.

    Returns
    -------
    DataFrame
        ``metric``, ``value`` (float; inf where the instability does not occur below ``U_max``,
        nan where a result does not exist, e.g. no cost ridge in the searched band).
    """
    def law(model):
        weights = entries_for(model, Q) or None if isinstance(Q, Mapping) else Q  # an array: as it is
        return dict(Q=weights, R=R, X0=entries_for(model, X0), weighting=weighting, x0_rates=x0_rates)

    a_e = np.linspace(-0.6, 0.2, 41) if a_e is None else np.asarray(a_e, dtype=float)
    airfoil_law = law(airfoil)
    parts = [(_airfoil_open_loop_rows, airfoil, U_max, sweep_points),
             (_aircraft_open_loop_rows, aircraft, U_max, tail_ratio, sweep_points),
             (_airfoil_cost_peak_rows, airfoil, airfoil_law),
             (_aircraft_cost_ridge_rows, aircraft, law(aircraft)),
             (_airfoil_envelope_rows, airfoil, airfoil_law, a_e, U_des, U_max, sweep_points)]
    parts += [(_tailoring_rows, label, model, *run)
              for label, model, run in (("airfoil", airfoil, airfoil_run), ("aircraft", aircraft, aircraft_run))
              if run is not None]
    reuse = {} if reuse is None else reuse
    rows = [row for part, *inputs in parts for row in _reused(reuse, part, inputs)]
    return pd.DataFrame(rows, columns=["metric", "value"]).astype({"value": float})


def _reused(reuse: dict, part, inputs) -> list:
    """``part(*inputs)``, computed unless ``reuse`` holds it for these exact inputs.

    The key is the part's name and the pickled inputs, models as their field values
    (``dataclasses.astuple``: a model's cached matrices are not part of it), so equal keys mean
    bit-equal inputs.
    """
    fields = [(type(x).__qualname__, dataclasses.astuple(x)) if dataclasses.is_dataclass(x) else x for x in inputs]
    key = (part.__name__, pickle.dumps(fields))
    if key not in reuse:
        reuse[key] = part(*inputs)
    return list(reuse[key])


def _airfoil_open_loop_rows(airfoil, U_max, sweep_points):
    rows = []
    for x in (-0.4, 0.0):
        sb = stability_boundaries(airfoil.with_(a_e=x), U_max, sweep_points=sweep_points)
        rows += [(f"airfoil open-loop flutter U, a_e = {x:g}", sb.first("flutter")),
                 (f"airfoil open-loop divergence U, a_e = {x:g}", sb.first("divergence"))]
    return rows


def _aircraft_open_loop_rows(aircraft, U_max, tail_ratio, sweep_points):
    def first_flutter(model):
        return stability_boundaries(model, U_max, sweep_points=sweep_points).first("flutter")
    return [("aircraft (no tail) first flutter U, a_e = -0.4", first_flutter(aircraft.with_(a_e=-0.4))),
            (f"aircraft (b_t/b = {tail_ratio:g}) first flutter U, a_e = -0.4",
             first_flutter(aircraft.with_(a_e=-0.4, tail_ratio=tail_ratio)))]


def _airfoil_cost_peak_rows(airfoil, law):
    U_peak = np.linspace(5.0, 7.0, 41)
    peak = cost_grid(airfoil, [-0.4], U_peak, **law)
    return [("airfoil cost peak U_des, a_e = -0.4", ridge_speed(peak.J[0], U_peak))]


def _aircraft_cost_ridge_rows(aircraft, law):
    U_ridge = np.linspace(6.5, 9.5, 61)
    ridge = cost_grid(aircraft, [-0.3], U_ridge, **law)
    return [("aircraft cost ridge U_des, a_e = -0.3", ridge_speed(ridge.J[0], U_ridge))]


def _airfoil_envelope_rows(airfoil, law, a_e, U_des, U_max, sweep_points):
    _, summary = closed_loop_boundaries([airfoil.with_(a_e=float(x)) for x in a_e],
                                        [{"a_e [-]": float(x)} for x in a_e], U_des, U_max, **law,
                                        sweep_points=sweep_points)
    stable = summary["stable_up_to [-]"].to_numpy(dtype=float)
    best = int(np.nanargmax(stable)) if np.isfinite(stable).any() else 0
    return [(f"airfoil closed-loop (U_des = {U_des:g}) highest stable U", stable[best]),
            (f"airfoil closed-loop (U_des = {U_des:g}) a_e of the highest stable U", a_e[best]),
            (f"airfoil closed-loop (U_des = {U_des:g}) stable U at a_e = -0.4",
             float(summary.loc[np.argmin(np.abs(a_e + 0.4)), "stable_up_to [-]"]))]


def _tailoring_rows(label, model, design0, settings):
    from .tailoring import tailor

    final = tailor(model, design0, settings).history.iloc[-1]
    return ([(f"{label} tailoring final {name}", float(final[name])) for name in settings["parameters"]]
            + [(f"{label} tailoring final stable U", float(final["stable_up_to [-]"]))])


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
