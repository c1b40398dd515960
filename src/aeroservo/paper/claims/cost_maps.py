"""The checks of the LQR cost maps J(a_e, U_des): the aircraft's (Fig. 3) and the airfoil's (Fig. 5).
"""
from __future__ import annotations

import math

import numpy as np
import pandas as pd

from ...design.ridges import ridge_speed
from .records import ClaimCheck, Reading, discrepancy
from .tables import fmt


def _nearest_value(values, target: float) -> float:
    values = np.asarray(values, dtype=float)
    return float(values[np.argmin(np.abs(values - target))])


def _cost_pivot(cost: pd.DataFrame) -> pd.DataFrame:
    return cost.pivot(index="U_des [-]", columns="a_e [-]", values="J [-]").sort_index()


def cost_peak(claim, data, context) -> Reading:
    """The largest J in the window ``claim.where`` (``"a_e"``, ``"U_des"``: closed ranges) of
    the claim's one cost map, and the map's median."""
    (name,) = claim.sources
    p = _cost_pivot(data[name])
    (a_lo, a_hi), (U_lo, U_hi) = claim.where["a_e"], claim.where["U_des"]
    window = p.loc[U_lo:U_hi, [a for a in p.columns if a_lo <= a <= a_hi]]
    U_peak, a_peak = np.unravel_index(np.nanargmax(window.to_numpy()), window.shape)
    J = float(window.to_numpy()[U_peak, a_peak])
    a, U, median = float(window.columns[a_peak]), float(window.index[U_peak]), float(np.nanmedian(p.to_numpy()))
    tolerance, paper = claim.reproduced, claim.paper
    return Reading({"a_e": a, "U_des": U, "J": J, "median": median},
                   f"peak J = {J:.2f} at (a_e, U_des) = ({a:.2f}, {U:.2f}); {J / median:.1f} x the map's median",
                   f"largest J for a_e in [{a_lo:g}, {a_hi:g}], U_des in [{U_lo:g}, {U_hi:g}]; reproduced if "
                   f"within {tolerance['a_e']:g} in a_e and {tolerance['U_des']:g} in U_des of ({paper['a_e']}, "
                   f"{paper['U_des']}) and at least {tolerance['x median']:g} x the median")


def peak_near(claim, reading) -> ClaimCheck:
    """Reproduced if the peak is within ``claim.reproduced`` of ``claim.paper`` in a_e and U_des
    and at least ``claim.reproduced["x median"]`` times the median; qualitatively if at least
    ``claim.qualitative["x median"]`` times; the ratio is the largest of the three distances
    over their tolerances."""
    v, paper, tolerance = reading.value, claim.paper, claim.reproduced
    a, U, J, median = v["a_e"], v["U_des"], v["J"], v["median"]
    close = abs(a - paper["a_e"]) <= tolerance["a_e"] and abs(U - paper["U_des"]) <= tolerance["U_des"]
    verdict = ("reproduced" if close and J >= tolerance["x median"] * median else
               "qualitatively" if J >= claim.qualitative["x median"] * median else "not")
    ratio = max(abs(a - paper["a_e"]) / tolerance["a_e"], abs(U - paper["U_des"]) / tolerance["U_des"],
                tolerance["x median"] * median / J if J > 0 else math.inf)
    return ClaimCheck(reading.text, verdict, reading.evidence, discrepancy(verdict, ratio))


def ridge_speeds(claim, data, context) -> Reading:
    """For every grid a_e in ``claim.paper["a_e"]``, the ridge of J(U_des) within
    ``claim.where["U_des"]`` (:func:`ridge_speed`), and whether each stands at least
    ``claim.reproduced`` times above the lowest J between the window's start and the ridge."""
    (U_lo, U_hi), (a_lo, a_hi) = claim.where["U_des"], claim.paper["a_e"]
    p = _cost_pivot(data["fig03_cost"]).loc[U_lo:U_hi]
    U = p.index.to_numpy(dtype=float)
    speeds, prominent = {}, True
    for a in [a for a in p.columns if a_lo - 1e-9 <= a <= a_hi + 1e-9]:
        J = p[a].to_numpy(dtype=float)
        r = ridge_speed(J, U)
        speeds[a] = r
        if math.isnan(r):
            prominent = False
            continue
        i = int(np.flatnonzero(U == r)[0])
        prominent &= bool(J[i] >= claim.reproduced * np.min(J[: i + 1]))
    values = np.array(list(speeds.values()))
    finite = values[np.isfinite(values)]
    show = ", ".join(f"{a:g}: {fmt(speeds[a])}" for a in list(speeds)[:: max(1, len(speeds) // 5)])
    low, high = (fmt(finite.min()), fmt(finite.max())) if finite.size else ("none", "none")
    text = f"ridge U_des {low} .. {high} over a_e {a_lo:g} .. {a_hi:g} ({show})"
    band = claim.paper["U_des"]
    return Reading({"speeds": values, "prominent": prominent}, text,
                   f"highest interior local maximum of J along U_des in [{U_lo:g}, {U_hi:g}] per a_e; "
                   f"band [{band[0]:g}, {band[1]:g}]")


def ridge_in_band(claim, reading) -> ClaimCheck:
    """Reproduced if every a_e has a ridge, all within the paper's U_des band and prominent;
    qualitatively if any a_e has one; the ratio is 1 plus the largest distance outside the band
    over its half-width."""
    values, (lo, hi) = reading.value["speeds"], claim.paper["U_des"]
    finite = values[np.isfinite(values)]
    in_band = finite.size == values.size and bool(np.all((finite >= lo - 1e-9) & (finite <= hi + 1e-9)))
    verdict = "reproduced" if in_band and reading.value["prominent"] else "qualitatively" if finite.size else "not"
    middle, half = (lo + hi) / 2, (hi - lo) / 2
    outside = float(np.max(np.abs(finite - middle) - half, initial=0.0)) if finite.size == values.size else math.inf
    return ClaimCheck(reading.text, verdict, reading.evidence, discrepancy(verdict, 1 + outside / half))


def second_region(claim, data, context) -> Reading:
    """The largest J with U_des at or above ``claim.where["U_des"]`` and the open-loop
    divergence speed at its a_e."""
    U_from = claim.where["U_des"]
    p = _cost_pivot(data["fig05_cost"]).loc[U_from:]
    i, j = np.unravel_index(np.nanargmax(p.to_numpy()), p.shape)
    a, U, J = float(p.columns[j]), float(p.index[i]), float(p.to_numpy()[i, j])
    U_div = float(data["fig05_open_loop_boundaries"].set_index("a_e [-]").loc[a, "U_divergence [-]"])
    return Reading({"a_e": a, "U_des": U, "U_divergence": U_div},
                   f"highest J above U_des {U_from:g}: {J:.3g} at (a_e, U_des) = ({a:.2f}, {U:.2f}); open-loop "
                   f"divergence there {fmt(U_div)}",
                   f"location of the largest J with U_des >= {U_from:g} vs the open-loop divergence speed")


def beyond_divergence(claim, reading) -> ClaimCheck:
    """Reproduced if the region lies beyond the open-loop divergence speed and aft of
    ``claim.reproduced["a_e above"]`` (the aircraft's ridge spans -0.6 .. 0); qualitatively if
    only beyond the divergence speed."""
    v = reading.value
    beyond = v["U_des"] > v["U_divergence"]
    verdict = ("reproduced" if beyond and v["a_e"] > claim.reproduced["a_e above"] else
               "qualitatively" if beyond else "not")
    return ClaimCheck(reading.text, verdict, reading.evidence)


def cost_at(claim, data, context) -> Reading:
    """J at the grid point nearest ``claim.paper`` (a_e, U_des), and the map's median."""
    p = _cost_pivot(data["fig05_cost"])
    U = _nearest_value(p.index, claim.paper["U_des"])
    a = _nearest_value(p.columns, claim.paper["a_e"])
    J, median = float(p.loc[U, a]), float(np.nanmedian(p.to_numpy()))
    return Reading({"J": J, "median": median}, f"J({a:g}, {U:.2f}) = {J:.3f}; map median {median:.3f}",
                   f"J at the grid point nearest ({claim.paper['a_e']:g}, {claim.paper['U_des']:g}) vs the median")


def row_maximum(claim, data, context) -> Reading:
    """The largest J over a_e at the grid U_des nearest ``claim.paper["U_des"]``, the map's
    median and its percentile ``claim.qualitative["percentile"]``."""
    p = _cost_pivot(data["fig05_cost"])
    U = _nearest_value(p.index, claim.paper["U_des"])
    row, values, percentile = p.loc[U], p.to_numpy(), claim.qualitative["percentile"]
    median, upper = float(np.nanmedian(values)), float(np.nanpercentile(values, percentile))
    J = float(row.max())
    return Reading({"J": J, "median": median, "percentile": upper},
                   f"max J at U_des = {U:.2f}: {J:.3f} (a_e = {row.idxmax():g}); map median {median:.3f}, "
                   f"{percentile:g}th percentile {upper:.3f}",
                   f"largest J over a_e at U_des = {claim.paper['U_des']:g} vs the whole map")


def low_cost(claim, reading) -> ClaimCheck:
    """Reproduced if J is below ``claim.reproduced`` times the map's median; qualitatively if
    below the percentile of ``claim.qualitative`` (when given); the ratio is J over that
    multiple of the median."""
    v = reading.value
    bound = claim.reproduced * v["median"]
    verdict = ("reproduced" if v["J"] < bound else
               "qualitatively" if claim.qualitative is not None and v["J"] < v["percentile"] else "not")
    return ClaimCheck(reading.text, verdict, reading.evidence, discrepancy(verdict, v["J"] / bound))
