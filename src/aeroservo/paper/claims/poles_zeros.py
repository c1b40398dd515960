"""The checks of the poles and channel zeros: the aircraft's at a_e = -0.4 (Fig. 4) and of its
modified structure (Fig. 12), the airfoil's before and after tailoring (Fig. 8).
"""
from __future__ import annotations

import math

import numpy as np
import pandas as pd

from .records import ClaimCheck, Reading, discrepancy
from .tables import BODY_FREEDOM_MAX, ELASTIC_MAX, OSCILLATORY_MIN, fmt, plunge_frequency, rows_nearest


def _elastic_pole(poles: pd.DataFrame, omega_h: float):
    """Upper-half-plane elastic pole with the largest real part (the bending-torsion flutter mode)."""
    imag = poles["imag [1/s]"].to_numpy()
    band = poles[(imag > BODY_FREEDOM_MAX * omega_h) & (imag < ELASTIC_MAX * omega_h)]
    row = band.loc[band["real [1/s]"].idxmax()]
    return complex(row["real [1/s]"], row["imag [1/s]"])


def _body_freedom_pole(poles: pd.DataFrame, omega_h: float):
    imag = poles["imag [1/s]"].to_numpy()
    band = poles[(imag > 1e-9) & (imag < BODY_FREEDOM_MAX * omega_h)]
    if band.empty:
        return None
    row = band.loc[band["real [1/s]"].idxmax()]
    return complex(row["real [1/s]"], row["imag [1/s]"])


def _nearest_zero(zeros: pd.DataFrame, channel: str, target: complex):
    rows = zeros[zeros["channel"] == channel]
    if rows.empty:
        return None, math.inf
    values = rows["real [1/s]"].to_numpy() + 1j * rows["imag [1/s]"].to_numpy()
    i = int(np.argmin(np.abs(values - target)))
    return values[i], float(abs(values[i] - target))


# --------------------------------------------------------------------------------------------
# Fig. 4: aircraft poles and zeros at a_e = -0.4
# --------------------------------------------------------------------------------------------


def zeros_at_elastic_pole(claim, data, context) -> Reading:
    """At the grid speed nearest ``claim.paper["U"]``, the distance from the elastic pole
    (upper half plane, 0.8-3 omega_h, largest real part) to the nearest zero of each channel of
    ``claim.where["channels"]`` present, in omega_h."""
    d = data["fig04_poles_zeros"]
    omega_h = plunge_frequency(context)
    at = rows_nearest(d, "U [-]", claim.paper["U"])
    U = float(at["U [-]"].iloc[0])
    pole = _elastic_pole(at[at["kind"] == "pole"], omega_h)
    zeros = at[at["kind"] == "zero"]
    channels = [c for c in claim.where["channels"] if c in set(zeros["channel"])]
    distances = {c: _nearest_zero(zeros, c, pole)[1] / omega_h for c in channels}
    return Reading(distances, (f"at U = {U:g}, elastic pole {pole.real:.2f}{pole.imag:+.2f}j 1/s; nearest zero / "
                               "omega_h: " + ", ".join(f"{c} {distances[c]:.3f}" for c in channels)),
                   "distance from the elastic flutter pole to each channel's nearest zero")


def every_channel_near(claim, reading) -> ClaimCheck:
    """Reproduced if every channel of ``claim.where["channels"]`` has a zero within
    ``claim.reproduced`` of the pole; qualitatively if the farthest of those present is within
    ``claim.qualitative``; the ratio is the farthest over the tolerance (inf if a channel has no
    zero)."""
    distances = reading.value
    complete = len(distances) == len(claim.where["channels"])
    worst = max(distances.values()) if distances else math.inf
    verdict = ("reproduced" if complete and worst < claim.reproduced else
               "qualitatively" if worst < claim.qualitative else "not")
    ratio = worst / claim.reproduced if complete else math.inf
    return ClaimCheck(reading.text, verdict, reading.evidence, discrepancy(verdict, ratio))


def zeros_at_body_freedom_pole(claim, data, context) -> Reading:
    """Over the speeds where the body-freedom pole is unstable, the smallest distance from it to
    each channel's nearest zero (channels ``claim.where["channels"]``), relative to the pole's
    magnitude, and the speed where it is reached."""
    d = data["fig04_poles_zeros"]
    omega_h = plunge_frequency(context)
    best = {c: (math.inf, math.nan) for c in claim.where["channels"]}
    for U, rows in d.groupby("U [-]"):
        pole = _body_freedom_pole(rows[rows["kind"] == "pole"], omega_h)
        if pole is None or pole.real <= 0:
            continue
        zeros = rows[rows["kind"] == "zero"]
        for c in best:
            rel = _nearest_zero(zeros, c, pole)[1] / abs(pole)
            if rel < best[c][0]:
                best[c] = (rel, float(U))
    if all(math.isinf(v[0]) for v in best.values()):
        return Reading(None, "body-freedom pole never unstable in the speed range", "no unstable pitch pole")
    return Reading({c: r for c, (r, _) in best.items()}, "closest approach / |pole|: " + ", ".join(
        f"{c} {100 * r:.0f} % at U = {u:g}" for c, (r, u) in best.items()),
        "over speeds where the body-freedom pole has positive real part")


def channels_near(claim, reading) -> ClaimCheck:
    """Reproduced if every channel comes within ``claim.reproduced``; qualitatively if at least
    ``claim.qualitative`` channels do; the ratio is the farthest over the tolerance."""
    if reading.value is None:
        return ClaimCheck(reading.text, "not", reading.evidence)
    near_ = [c for c, r in reading.value.items() if r < claim.reproduced]
    verdict = ("reproduced" if len(near_) == len(reading.value) else
               "qualitatively" if len(near_) >= claim.qualitative else "not")
    return ClaimCheck(reading.text, verdict, reading.evidence,
                      discrepancy(verdict, max(reading.value.values()) / claim.reproduced))


# --------------------------------------------------------------------------------------------
# Fig. 8: airfoil poles and zeros, a_e = -0.4 and -0.2
# --------------------------------------------------------------------------------------------


def _airfoil_pz(data, a_e: float, U: float, omega_h: float):
    """Elastic pole, nearest alpha_e zero and their distance for the structure whose a_e is
    nearest ``a_e`` (the pipeline's panel b is the final tailored design, near -0.2), at the
    grid speed nearest ``U``; also the structure's actual a_e."""
    d = data["fig08_poles_zeros"]
    structure = rows_nearest(d, "a_e [-]", a_e)
    rows = rows_nearest(structure, "U [-]", U)
    pole = _elastic_pole(rows[rows["kind"] == "pole"], omega_h)
    zero, dist = _nearest_zero(rows[rows["kind"] == "zero"], "alpha_e", pole)
    return pole, zero, dist, float(structure["a_e [-]"].iloc[0])


def elastic_pole_real_parts(claim, data, context) -> Reading:
    """The elastic pole's real part at ``claim.where["U"]`` for the structures nearest
    ``claim.where["from a_e"]`` (before) and ``claim.paper["a_e"]`` (after)."""
    omega_h, U = plunge_frequency(context), claim.where["U"]
    (p4, _, _, a4), (p2, _, _, a2) = (_airfoil_pz(data, a_e, U, omega_h)
                                      for a_e in (claim.where["from a_e"], claim.paper["a_e"]))
    return Reading((p4.real, p2.real), f"elastic pole real part at U = {U:g}: {p4.real:+.2f} 1/s (a_e = {a4:.3g}), "
                                       f"{p2.real:+.2f} 1/s (a_e = {a2:.3g})",
                   "upper-half-plane elastic pole with the largest real part")


def stabilised(claim, reading) -> ClaimCheck:
    """Reproduced if the mode is unstable before and stable after; qualitatively if its real
    part decreased at all."""
    before, after = reading.value
    verdict = "reproduced" if before > 0 > after else "qualitatively" if after < before else "not"
    return ClaimCheck(reading.text, verdict, reading.evidence)


def alpha_zero_moved(claim, data, context) -> Reading:
    """At ``claim.where["U"]``, the alpha_e zero nearest the elastic pole for the structures
    nearest ``claim.where["from a_e"]`` and ``claim.paper["a_e"]``; parts: at least
    ``claim.reproduced["x farther"]`` times farther from the pole after, and at least
    ``claim.reproduced["left"]`` omega_h further left."""
    omega_h, U = plunge_frequency(context), claim.where["U"]
    (_, z4, d4, a4), (_, z2, d2, a2) = (_airfoil_pz(data, a_e, U, omega_h)
                                        for a_e in (claim.where["from a_e"], claim.paper["a_e"]))
    farther = d2 >= claim.reproduced["x farther"] * d4
    left = (z4.real - z2.real) >= claim.reproduced["left"] * omega_h
    text = (f"at U = {U:g}, alpha_e zero nearest the flutter pole: {z4.real:.2f}{z4.imag:+.2f}j (distance "
            f"{d4 / omega_h:.3f} omega_h) at a_e = {a4:.3g}; {z2.real:.2f}{z2.imag:+.2f}j ({d2 / omega_h:.3f} omega_h) "
            f"at {a2:.3g}")
    return Reading((farther, left), text, "alpha_e channel zeros vs the elastic pole")


# --------------------------------------------------------------------------------------------
# Fig. 12: the aircraft's modified structure against its initial one
# --------------------------------------------------------------------------------------------


def _first_oscillatory_onset(poles: pd.DataFrame, omega_h: float) -> float:
    """Lowest airspeed at which an oscillatory open-loop pole (any mode above
    ``OSCILLATORY_MIN`` omega_h) crosses into the right half plane, interpolated linearly
    between the grid speeds (inf if none in the range)."""
    oscillatory = poles[poles["imag [1/s]"] > OSCILLATORY_MIN * omega_h]
    sigma = oscillatory.groupby("U [-]")["real [1/s]"].max().sort_index()
    U, s = sigma.index.to_numpy(dtype=float), sigma.to_numpy(dtype=float)
    above = np.flatnonzero(s > 0)
    if above.size == 0:
        return math.inf
    i = int(above[0])
    if i == 0:
        return float(U[0])
    return float(U[i - 1] + (U[i] - U[i - 1]) * (-s[i - 1]) / (s[i] - s[i - 1]))


def open_loop_flutter_change(claim, data, context) -> Reading:
    """First oscillatory open-loop pole crossing of the modified structure (second source)
    against the initial one (first source), on the poles' speed grid; ``value`` the change."""
    omega_h = plunge_frequency(context)
    before, after = (_first_oscillatory_onset(data[name][data[name]["kind"] == "pole"], omega_h)
                     for name in claim.sources)
    return Reading(after - before, f"open-loop flutter U: initial {fmt(before)}, modified {fmt(after)}",
                   "first speed where an oscillatory open-loop pole has positive real part, interpolated on the grid")


def lowered(claim, reading) -> ClaimCheck:
    """Reproduced if lowered by more than ``claim.reproduced``; qualitatively if unchanged
    within ``claim.qualitative``; not if raised."""
    change = reading.value
    verdict = ("reproduced" if change < -claim.reproduced else
               "qualitatively" if abs(change) <= claim.qualitative else "not")
    return ClaimCheck(reading.text, verdict, reading.evidence)


def zeros_separated(claim, data, context) -> Reading:
    """At the grid speed nearest ``claim.where["U"]``, the distance from the elastic flutter
    pole to each channel's nearest zero (``claim.where["channels"]``), initial (first source)
    against modified (second); one part per channel: it grew."""
    omega_h = plunge_frequency(context)
    distances = []
    for name in claim.sources:
        at = rows_nearest(data[name], "U [-]", claim.where["U"])
        pole = _elastic_pole(at[at["kind"] == "pole"], omega_h)
        zeros = at[at["kind"] == "zero"]
        distances.append({c: _nearest_zero(zeros, c, pole)[1] / omega_h for c in claim.where["channels"]})
    before, after = distances
    return Reading(tuple(after[c] > before[c] for c in before),
                   f"nearest zero to the elastic pole at U = {claim.where['U']:g} / omega_h, initial -> modified: "
                   + ", ".join(f"{c} {before[c]:.3f} -> {after[c]:.3f}" for c in before),
                   "distance from the elastic flutter pole to each channel's nearest zero")
