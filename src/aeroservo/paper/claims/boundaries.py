"""The checks of the stability boundaries: the aircraft's open loop against tail size (Fig. 2) and
the airfoil's closed loop with the law designed at U_des = 6 (Fig. 6), read from the boundaries and
crossings tables.
"""
from __future__ import annotations

from collections.abc import Mapping
from typing import NamedTuple

import numpy as np
import pandas as pd

from ...pipeline.catalogue import closed_loop_table_id
from ...linalg.lqr_status import is_usable_lqr_status
from ...physics.stability import stable_up_to_from, unstable_step
from .records import ClaimCheck, Reading, discrepancy
from .tables import AIRFOIL_OPEN, AIRFOIL_OPEN_CROSSINGS, BODY_FREEDOM_MAX, fmt, plunge_frequency, rows_nearest


# --------------------------------------------------------------------------------------------
# Fig. 2: aircraft open-loop boundaries against tail size
# --------------------------------------------------------------------------------------------


def body_freedom_counts(claim, data, context) -> Reading:
    """Per tail ratio, the a_e with a body-freedom flutter onset (below ``BODY_FREEDOM_MAX``
    omega_h in (0, U_max]); ``value`` the counts, smallest tail first, and the number of a_e."""
    crossings = data["fig02_crossings"]
    omega_h = plunge_frequency(context)
    flutter = crossings[(crossings["kind"] == "flutter") & (crossings["direction"] == "onset")]
    low = flutter[flutter["frequency [rad/s]"] < BODY_FREEDOM_MAX * omega_h]
    ratios = sorted(crossings["tail_ratio [-]"].unique())
    total = int(crossings["a_e [-]"].nunique())
    counts = [int(low[low["tail_ratio [-]"] == r]["a_e [-]"].nunique()) for r in ratios]
    value = ", ".join(f"{r:g}: {c}" for r, c in zip(ratios, counts)) + f" (of {total} a_e)"
    return Reading({"counts": counts, "total": total}, f"a_e with body-freedom flutter per b_t/b: {value}",
                   f"flutter onsets below {BODY_FREEDOM_MAX} omega_h in (0, U_max], counted per tail ratio")


def suppressed(claim, reading) -> ClaimCheck:
    """Reproduced if the feature is at every a_e with the smallest tail, its count never rises
    with the tail and none is left with the largest; qualitatively if the count falls."""
    counts, total = reading.value["counts"], reading.value["total"]
    monotone = all(b <= a for a, b in zip(counts, counts[1:]))
    if counts[0] == total and monotone and counts[-1] == 0:
        verdict = "reproduced"
    elif counts[0] > counts[-1]:
        verdict = "qualitatively"
    else:
        verdict = "not"
    return ClaimCheck(reading.text, verdict, reading.evidence)


def largest_tail_vs_airfoil(claim, data, context) -> Reading:
    """At the largest tail, the first elastic flutter onset per a_e against the open-loop
    airfoil's flutter speed, where the airfoil is flutter-critical (its flutter below its
    divergence); ``value`` the relative differences and whether body-freedom flutter is left.
    The divergence speeds (raised by the tail's restoring moment) are reported."""
    crossings, boundaries = data["fig02_crossings"], data["fig02_boundaries"]
    airfoil = data[AIRFOIL_OPEN].set_index("a_e [-]")
    omega_h, tolerance = plunge_frequency(context), claim.reproduced
    largest = crossings["tail_ratio [-]"].max()
    big = crossings[(crossings["tail_ratio [-]"] == largest) & (crossings["kind"] == "flutter")
                    & (crossings["direction"] == "onset")]
    elastic = big[big["frequency [rad/s]"] >= BODY_FREEDOM_MAX * omega_h].groupby("a_e [-]")["U [-]"].min()
    has_bff = bool((big["frequency [rad/s]"] < BODY_FREEDOM_MAX * omega_h).any())
    critical = airfoil[airfoil["U_flutter [-]"] < airfoil["U_divergence [-]"]]["U_flutter [-]"]
    both = pd.concat([elastic.rename("aircraft"), critical.rename("airfoil")], axis=1, join="inner")
    if both.empty:
        return Reading(None, "no flutter-critical a_e in common", "no common finite flutter speeds")
    rel = (both["aircraft"] - both["airfoil"]).abs() / both["airfoil"]
    worst = rel.idxmax()
    div = boundaries[boundaries["tail_ratio [-]"] == largest].set_index("a_e [-]")["U_divergence [-]"]
    ratio = (div / airfoil["U_divergence [-]"]).replace([np.inf, -np.inf], np.nan).dropna()
    close = rel < tolerance
    text = (f"b_t/b = {largest:g}: elastic flutter within {100 * tolerance:g} % of the airfoil's at "
            f"{int(close.sum())} of {len(both)} flutter-critical a_e (a_e {both.index[close].min():g} .. "
            f"{both.index[close].max():g}); worst {100 * rel.max():.0f} % at {worst:g} "
            f"({fmt(both.loc[worst, 'aircraft'])} vs {fmt(both.loc[worst, 'airfoil'])}); body-freedom flutter "
            f"{'left' if has_bff else 'gone'}; divergence {100 * (ratio.min() - 1):.1f} .. "
            f"{100 * (ratio.max() - 1):.1f} % above the airfoil's")
    return Reading({"relative": rel, "body_freedom_left": has_bff}, text,
                   "first elastic flutter onset per a_e at the largest tail vs the open-loop airfoil")


def all_close(claim, reading) -> ClaimCheck:
    """Reproduced if every relative difference is within ``claim.reproduced`` and no
    body-freedom flutter is left; qualitatively if at least the fraction ``claim.qualitative``
    of them is; the ratio is the largest difference over the tolerance."""
    if reading.value is None:
        return ClaimCheck(reading.text, "not", reading.evidence)
    rel = reading.value["relative"]
    close = rel < claim.reproduced
    verdict = ("reproduced" if bool(close.all()) and not reading.value["body_freedom_left"] else
               "qualitatively" if close.mean() >= claim.qualitative else "not")
    ratio = float(rel.max()) / claim.reproduced
    return ClaimCheck(reading.text, verdict, reading.evidence, discrepancy(verdict, ratio))


def divergence_falls_aft(claim, data, context) -> Reading:
    """Per tail size with at least two finite divergence speeds, whether the divergence speed
    falls strictly as a_e increases (one part each)."""
    b = data["fig02_boundaries"]
    text, falling = [], []
    for ratio, rows in b.groupby("tail_ratio [-]"):
        finite = rows[np.isfinite(rows["U_divergence [-]"])].sort_values("a_e [-]")
        if len(finite) < 2:
            continue
        falling.append(bool(np.all(np.diff(finite["U_divergence [-]"].to_numpy()) < 0)))
        text.append(f"{ratio:g}: {fmt(finite['U_divergence [-]'].iloc[0])} at {finite['a_e [-]'].iloc[0]:g} -> "
                    f"{fmt(finite['U_divergence [-]'].iloc[-1])} at {finite['a_e [-]'].iloc[-1]:g}")
    if not text:
        return Reading(None, "no divergence in range", "no tail size with two finite divergence speeds")
    no_tail = b[b["tail_ratio [-]"] == b["tail_ratio [-]"].min()]
    note = "" if np.isfinite(no_tail["U_divergence [-]"]).any() else "; without a tail no divergence at all"
    return Reading(tuple(falling), "U_divergence by b_t/b: " + "; ".join(text) + note,
                   "finite divergence speeds strictly decreasing in a_e for every tail size")


# --------------------------------------------------------------------------------------------
# Fig. 6: airfoil closed loop with the law designed at U_des = 6
# --------------------------------------------------------------------------------------------

#: The design speed of the laws of Fig. 6 [-], and those of the laws the paper discusses beside it.
FIG06_U_DES = 6.0
FIG06_OTHER_U_DES = (5.5, 6.5)


def _envelope_from(context: Mapping) -> float:
    try:
        return float(context["envelope_from"])
    except KeyError:
        raise ValueError("claims context lacks 'envelope_from' (assumptions.envelope_from of the config) [-]") from None


def _unstable_count(U: float, unstable_at_start: int, crossings: pd.DataFrame) -> int:
    """Eigenvalues with positive real part just below ``U`` from the crossing bookkeeping
    (a flutter crossing moves a complex pair, a divergence crossing one real eigenvalue)."""
    count = int(unstable_at_start)
    for row in crossings.to_dict("records"):
        if row["U [-]"] < U:
            count += unstable_step(row["kind"], row["direction"])
    return count


def airfoil_closed(U_des: float) -> str:
    """Id of the airfoil's closed-loop boundaries with the law designed at ``U_des``.

    Parameters
    ----------
    U_des : float
        The law's design speed [-].

    Returns
    -------
    str
        A table id (:func:`aeroservo.pipeline.catalogue.closed_loop_table_id`).
    """
    return closed_loop_table_id(U_des, "boundaries")


def _open_and_closed(data, U_des: float) -> pd.DataFrame:
    o = data[AIRFOIL_OPEN]
    c = data[airfoil_closed(U_des)]
    return c.merge(o, on="a_e [-]", suffixes=("_cl", "_ol"))


class _CrossingRow(NamedTuple):
    """A crossings table's row as :func:`aeroservo.physics.stability.stable_up_to_from` reads it."""

    U: float
    kind: str
    direction: str


def _stable_from(boundaries: pd.DataFrame, crossings: pd.DataFrame, U_low: float) -> pd.Series:
    """Per a_e, the speed up to which the section is stable without interruption from ``U_low``
    (:func:`aeroservo.physics.stability.stable_up_to_from`; ``U_low`` itself if unstable there)."""
    # one pass over plain columns: per-group itertuples builds a namedtuple class per a_e (slow)
    by_a_e: dict[float, list[_CrossingRow]] = {}
    for a, U, kind, direction in zip(crossings["a_e [-]"].to_numpy(), crossings["U [-]"].to_numpy(),
                                     crossings["kind"], crossings["direction"]):
        by_a_e.setdefault(a, []).append(_CrossingRow(U, kind, direction))
    return pd.Series([stable_up_to_from(U_low, start, by_a_e.get(a, ()))
                      for a, start in zip(boundaries["a_e [-]"], boundaries["unstable_at_start"])],
                     index=boundaries.index)


def _envelope_gain(data, context) -> pd.DataFrame:
    """Open- and closed-loop (``FIG06_U_DES``) stable speeds counted from ``envelope_from`` and
    their gain, per a_e: the Fig. 6 checks' one reading of "stable up to" (paper/model.md §16.20)."""
    U_low = _envelope_from(context)
    o, c = data[AIRFOIL_OPEN], data[airfoil_closed(FIG06_U_DES)]
    crossings = data[closed_loop_table_id(FIG06_U_DES, "crossings")]
    out = pd.DataFrame({"a_e [-]": c["a_e [-]"].to_numpy(), "closed": _stable_from(c, crossings, U_low).to_numpy()})
    open_ = pd.DataFrame({"a_e [-]": o["a_e [-]"].to_numpy(),
                          "open": _stable_from(o, data[AIRFOIL_OPEN_CROSSINGS], U_low).to_numpy()})
    out = out.merge(open_, on="a_e [-]")
    out["gain"] = out["closed"] - out["open"]
    out["unstable_at_low"] = out["closed"] == U_low
    return out


def _runs(values: np.ndarray, grid: np.ndarray) -> list[tuple[float, float, int]]:
    """Contiguous runs of ``values`` along the sorted ``grid``: (first, last, count)."""
    idx = np.searchsorted(grid, np.sort(values))
    runs, begin = [], 0
    for k in range(1, len(idx) + 1):
        if k == len(idx) or idx[k] != idx[k - 1] + 1:
            runs.append((float(grid[idx[begin]]), float(grid[idx[k - 1]]), k - begin))
            begin = k
    return runs


ENVELOPE_SOURCES = (AIRFOIL_OPEN, AIRFOIL_OPEN_CROSSINGS, airfoil_closed(FIG06_U_DES),
                    closed_loop_table_id(FIG06_U_DES, "crossings"))


def envelope_runs(claim, data, context) -> Reading:
    """The a_e where the law raises the stable speed (from envelope_from) by more than
    ``claim.where["gain above"]``, as contiguous runs on the grid; ``value`` the longest run's
    length in grid points (None if no a_e)."""
    m = _envelope_gain(data, context)
    gain = m["gain"]
    ext = m.loc[gain > claim.where["gain above"], "a_e [-]"].to_numpy()
    basis = f"stable from U = {_envelope_from(context):g}, closed - open > {claim.where['gain above']:g}"
    if not ext.size:
        return Reading(None, "no a_e with a higher closed-loop stable speed", basis)
    grid = np.sort(m["a_e [-]"].to_numpy())
    runs = _runs(ext, grid)
    best = int(np.argmax(gain.to_numpy()))
    text = ("a_e " + ", ".join(f"{lo:.2f} .. {hi:.2f}" for lo, hi, _ in runs)
            + f" ({ext.size} of {grid.size} points); largest gain {gain.iloc[best]:.2f} at a_e = "
            f"{m['a_e [-]'].iloc[best]:g} ({fmt(m['open'].iloc[best])} -> {fmt(m['closed'].iloc[best])})")
    return Reading(max(n for _, _, n in runs), text, basis)


def long_enough(claim, reading) -> ClaimCheck:
    """Reproduced if the longest run has at least ``claim.reproduced`` grid points; otherwise
    qualitatively (isolated points); not without any. The ratio is the required length over
    the longest."""
    if reading.value is None:
        return ClaimCheck(reading.text, "not", reading.evidence)
    verdict = "reproduced" if reading.value >= claim.reproduced else "qualitatively"
    return ClaimCheck(reading.text, verdict, reading.evidence, discrepancy(verdict, claim.reproduced / reading.value))


def _divergence_near_midchord(data, U_des: float, a_e: float, half_width: float):
    m = _open_and_closed(data, U_des)
    near_ = m[(m["a_e [-]"] >= a_e - half_width - 1e-9) & (m["a_e [-]"] <= a_e + half_width + 1e-9)]
    zero = rows_nearest(m, "a_e [-]", a_e).iloc[0]
    below_near = near_[near_["U_divergence [-]_cl"] < near_["U_divergence [-]_ol"]]["a_e [-]"].to_numpy()
    below_all = m[m["U_divergence [-]_cl"] < m["U_divergence [-]_ol"]]["a_e [-]"].to_numpy()
    return zero, below_near, below_all


def divergence_below_open_loop(claim, data, context) -> Reading:
    """Per design speed ``"U_des"``: closed- and open-loop divergence at the grid a_e nearest
    ``"a_e"`` (each the paper's if it states it, else the record's ``where``), whether the closed
    loop diverges below the open loop there and anywhere within ``claim.qualitative`` of it,
    and where it does at all."""
    at = {**claim.where, **claim.paper}
    texts, value = [], []
    for U_des in at["U_des"]:
        zero, below_near, below_all = _divergence_near_midchord(data, U_des, at["a_e"], claim.qualitative)
        cl, ol = float(zero["U_divergence [-]_cl"]), float(zero["U_divergence [-]_ol"])
        value.append({"at": cl < ol, "near": bool(below_near.size), "anywhere": bool(below_all.size)})
        texts.append((cl, ol, below_all))
    if len(texts) == 1:
        (cl, ol, below_all), = texts
        where = (f"closed-loop divergence below open loop only at a_e {below_all.min():.2f} .. {below_all.max():.2f}"
                 if below_all.size else "closed-loop divergence never below open loop")
        return Reading(value, f"at a_e = {at['a_e']:g}: closed loop {fmt(cl)}, open loop {fmt(ol)}; {where}",
                       f"first divergence onsets, fig06 closed loop (U_des = {at['U_des'][0]:g}) vs open loop")
    text = "; ".join(f"U_des {U_des}: at a_e = {at['a_e']:g} closed {fmt(cl)} vs open {fmt(ol)}"
                     + (f", below open loop at a_e {below.min():.2f} .. {below.max():.2f}" if below.size
                        else ", never below open loop") for U_des, (cl, ol, below) in zip(at["U_des"], texts))
    return Reading(value, text, "first divergence onsets, closed loop vs open loop")


def below_open_loop(claim, reading) -> ClaimCheck:
    """Reproduced if the closed loop diverges below the open loop at the paper's a_e for every
    design speed; qualitatively if it does within ``claim.qualitative`` of it for any, or (with
    several design speeds) somewhere for all of them; not otherwise."""
    laws = reading.value
    anywhere = len(laws) > 1 and all(law["anywhere"] for law in laws)
    verdict = ("reproduced" if all(law["at"] for law in laws) else
               "qualitatively" if any(law["near"] for law in laws) or anywhere else "not")
    return ClaimCheck(reading.text, verdict, reading.evidence)


def unstable_at_design_speed(claim, data, context) -> Reading:
    """Unstable eigenvalues just below ``claim.paper["U"]`` per a_e, counted from
    unstable_at_start and the crossings (a_e where the synthesis failed are reported apart);
    one part: none unstable."""
    U = claim.paper["U"]
    b = data[airfoil_closed(U)]
    c = data[closed_loop_table_id(U, "crossings")]
    unstable, failed = [], []
    for row in b.to_dict("records"):
        a = row["a_e [-]"]
        if not is_usable_lqr_status(str(row.get("lqr_status", "ok"))):
            failed.append(a)
            continue
        if _unstable_count(U, row["unstable_at_start"], c[c["a_e [-]"] == a]):
            unstable.append(a)
    text = f"unstable at U = {U:g} for {len(unstable)} of {len(b) - len(failed)} a_e" + (
        f" ({', '.join(f'{a:g}' for a in unstable[:6])})" if unstable else "") + (
        f"; synthesis failed at {len(failed)}" if failed else "")
    return Reading((not unstable,), text,
                   f"unstable eigenvalues just below U = {U:g} from unstable_at_start and the crossings")


def forward_gain(claim, data, context) -> Reading:
    """The largest gain of the stable speed (from envelope_from) forward of
    ``claim.where["forward of"]`` (mid-chord) and at or forward of ``claim.where["most
    forward"]``, and how many forward positions the law leaves unstable at envelope_from."""
    m = _envelope_gain(data, context)
    gain = m["gain"].to_numpy()
    forward_of, most_forward = claim.where["forward of"], claim.where["most forward"]
    forward = (m["a_e [-]"] < forward_of).to_numpy()
    most = (m["a_e [-]"] <= most_forward + 1e-9).to_numpy()
    U_low = _envelope_from(context)
    low = int((m["unstable_at_low"].to_numpy() & forward).sum())
    text = (f"largest gain of the stable speed from U = {U_low:g} for a_e < {forward_of:g}: "
            f"{gain[forward].max():+.2f}; "
            f"for a_e <= {most_forward:g}: {gain[most].max():+.2f}; {low} of {int(forward.sum())} forward positions "
            f"unstable at U = {U_low:g} with the law")
    return Reading({"forward": float(gain[forward].max()), "most forward": float(gain[most].max())}, text,
                   f"closed-loop minus open-loop stable speed from U = {U_low:g}")


def little_gain(claim, reading) -> ClaimCheck:
    """Reproduced if no forward position gains ``claim.reproduced`` or more; qualitatively if
    that holds for the most forward positions only; the ratio is the largest forward gain over
    that bound."""
    v, bound = reading.value, claim.reproduced
    verdict = "reproduced" if v["forward"] < bound else "qualitatively" if v["most forward"] < bound else "not"
    return ClaimCheck(reading.text, verdict, reading.evidence, discrepancy(verdict, v["forward"] / bound))
