"""The paper's quantitative statements about its results, checked against the pipeline's data.

``paper/claims.csv`` lists every statement the paper makes about its results, in the project's
own words, with the paper's value and a hand-written explanation of any gap. This module
computes the project's side of each row: one small function per claim id reads the relevant
tables (DataFrames keyed by their table id, :data:`aeroservo.contracts.TABLE_IDS`; the
workflow writes each as a file under ``results/data/``) and returns the project's
value, a verdict and a line of evidence saying how both were obtained.

Verdicts (:data:`VERDICTS`):

``reproduced``
    the statement holds in the project's data within the tolerance stated in the check's
    docstring;
``qualitatively``
    the feature or trend is there, but its location or size is outside that tolerance;
``not``
    the feature is absent or contradicted;
``pending``
    a table the check needs is not produced by the pipeline (e.g. a configuration that drops
    a product). This is the only verdict a missing table gives.

Each check also gives a *discrepancy* [-], the claim as a score (:func:`score_claims`), on one
scale for every check:

- 0 exactly when the verdict is ``reproduced``;
- where the paper states a number, a location or a cycle: ``2 - 1/r`` with ``r`` the distance
  from the paper's value divided by the check's own tolerance for ``reproduced`` (the one in
  its docstring), floored at 1. So 1 is a miss at the edge of the tolerance, and the value
  grows with the distance towards 2;
- a miss without a number: 1 for a ``qualitatively`` verdict, 2 for ``not`` (feature absent
  or contradicted), which stays the largest value any check gives;
- NaN only for ``pending``.

All functions are pure: no file is read or written here (the adapter
``workflow/scripts/evaluate_claims.py`` does that), and a check never looks at any table other
than the ones it declares.

Tailoring histories (tables ``fig07_airfoil_history``, ``fig10_aircraft_history``) are read
with the columns of :func:`aeroservo.tailoring.tailor`: ``cycle``, one column per design
parameter (``a_e``, ``U_des``, ``x_bar``, ``Q_theta``, with or without a unit suffix such as
``" [-]"``), ``objective_U [-]``, ``F_s(U=<u>) [-]``, ``sigma_max(U=<u>) [1/s]``,
``critical_imag(U=<u>) [1/s]``, ``critical_kind(U=<u>)``,
``dF_s(U=<u>)/d<name>`` and ``crossings`` (``"flutter onset 7.0400; ..."``), found and read with
:mod:`aeroservo.contracts`. Row ``cycle = c`` holds the design after ``c`` cycles. Every source a
claim names must be one of :data:`aeroservo.contracts.TABLE_IDS`.
"""
from __future__ import annotations

import math
import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from pathlib import PurePosixPath
from typing import NamedTuple

import numpy as np
import pandas as pd

from .contracts import check_table_id, closed_loop_table_id, find_speed_column, parse_crossings, unstable_step
from .lqr_status import is_usable_lqr_status
from .ridges import ridge_speed
from .stability import stable_up_to_from

__all__ = [
    "VERDICTS",
    "CLAIM_TABLE_COLUMNS",
    "RESULT_COLUMNS",
    "QUALITATIVE_MISS",
    "ABSENT",
    "SCORE_COLUMNS",
    "discrepancy",
    "ClaimCheck",
    "Claim",
    "CLAIMS",
    "source_tables",
    "claims_at",
    "named_tables",
    "check_claim",
    "evaluate_claims",
    "score_claims",
    "scored_claims",
]

VERDICTS = ("reproduced", "qualitatively", "not", "pending")
#: Columns of the hand-written table ``paper/claims.csv``.
CLAIM_TABLE_COLUMNS = ("id", "figure", "statement", "paper_value", "project_value", "verdict", "explanation",
                       "source_file")
#: Columns of the computed table ``results/claims.csv``.
RESULT_COLUMNS = ("id", "figure", "statement", "paper_value", "project_value", "verdict", "explanation",
                  "source_file", "evidence", "recorded_project_value", "recorded_verdict", "verdict_changed",
                  "no_evidence")


#: Discrepancy of a miss without a number: a ``qualitatively`` verdict, and a ``not`` one.
QUALITATIVE_MISS = 1.0
ABSENT = 2.0
#: Columns of :func:`score_claims`.
SCORE_COLUMNS = ("id", "figure", "verdict", "discrepancy [-]", "project_value", "evidence")


def discrepancy(verdict: str, ratio: float | None = None) -> float:
    """The discrepancy [-] of a verdict (module docstring).

    Parameters
    ----------
    verdict : str
        One of :data:`VERDICTS`.
    ratio : float, optional
        Distance from the paper's value over the check's tolerance [-] (inf: the feature is
        absent); None for a check without a number.

    Returns
    -------
    float
        0 for ``reproduced``, NaN for ``pending``, else ``2 - 1/max(ratio, 1)`` or, without a
        ratio, :data:`QUALITATIVE_MISS` / :data:`ABSENT`.
    """
    if verdict == "reproduced":
        return 0.0
    if verdict == "pending":
        return math.nan
    if ratio is None or math.isnan(ratio):
        return QUALITATIVE_MISS if verdict == "qualitatively" else ABSENT
    return ABSENT - 1.0 / max(float(ratio), 1.0)


@dataclass(frozen=True)
class ClaimCheck:
    """The project's side of one claim.

    Attributes
    ----------
    project_value : str
        What the project's data give for the quantity the paper states.
    verdict : str
        One of :data:`VERDICTS`.
    evidence : str
        How the value was computed and which threshold decided the verdict.
    discrepancy : float, optional
        Distance from the paper's statement [-] (module docstring); omitted, it is
        :func:`discrepancy` of the verdict alone. 0 exactly when reproduced, NaN exactly when
        pending.
    """

    project_value: str
    verdict: str
    evidence: str
    discrepancy: float | None = None

    def __post_init__(self):
        if self.verdict not in VERDICTS:
            raise ValueError(f"invalid verdict {self.verdict!r}: must be one of {VERDICTS}")
        if self.discrepancy is None:
            object.__setattr__(self, "discrepancy", discrepancy(self.verdict))
        d = float(self.discrepancy)
        if (d == 0) != (self.verdict == "reproduced") or math.isnan(d) != (self.verdict == "pending") or d < 0:
            raise ValueError(f"invalid discrepancy {d!r} for verdict {self.verdict!r}: 0 exactly when reproduced, "
                             "NaN exactly when pending, positive otherwise")


@dataclass(frozen=True)
class Claim:
    """A registered check.

    Attributes
    ----------
    id : str
        Row id in ``paper/claims.csv``.
    figure : str
        The paper's figure the statement is about (``"fig03"``).
    sources : tuple of str
        Ids of the tables the check reads.
    check : callable
        ``check(data, context) -> ClaimCheck``; ``data`` maps each source id to its table.
    initial_cycle_only : bool
        True when the check reads only cycle 0 of the tailoring histories among its sources
        (the initial design), so a history of one row decides it.
    no_evidence : str
        Why the claim cannot tell one reconstruction from another (true by construction, or
        the same for every candidate); empty when it can. Such a claim is checked and
        reported, but left out of every score (:func:`scored_claims`).
    """

    id: str
    figure: str
    sources: tuple[str, ...]
    check: Callable[[Mapping[str, pd.DataFrame], Mapping], ClaimCheck]
    initial_cycle_only: bool = False
    no_evidence: str = ""


#: Every check, by claim id, in the order of ``paper/claims.csv``.
CLAIMS: dict[str, Claim] = {}


def _claim(claim_id: str, figure: str, *sources: str, initial_cycle_only: bool = False, no_evidence: str = ""):
    def register(function):
        if claim_id in CLAIMS:
            raise ValueError(f"claim id {claim_id!r} registered twice")
        CLAIMS[claim_id] = Claim(claim_id, figure, tuple(map(check_table_id, sources)), function,
                                 initial_cycle_only, no_evidence)
        return function

    return register


def scored_claims(ids=None) -> tuple[str, ...]:
    """The claims that carry evidence (:attr:`Claim.no_evidence` empty), in registry order.

    Parameters
    ----------
    ids : iterable of str, optional
        Restrict to these claim ids; default every registered claim.
    """
    wanted = set(CLAIMS) if ids is None else set(ids)
    return tuple(c.id for c in CLAIMS.values() if c.id in wanted and not c.no_evidence)


def source_tables() -> list[str]:
    """Every table id any check reads, sorted.

    Returns
    -------
    list of str
        Table ids (e.g. ``"fig03_cost"``).
    """
    return sorted({name for claim in CLAIMS.values() for name in claim.sources})


def claims_at(fidelity: str) -> tuple[str, ...]:
    """Ids of the claims the tables of ``fidelity`` decide (:func:`aeroservo.evaluation.claim_tables`).

    Derived from what each check reads: at ``"screen"`` no table made from a tailoring run's
    final design, and of the tailoring histories cycle 0 only (:attr:`Claim.initial_cycle_only`).

    Parameters
    ----------
    fidelity : {"screen", "full"}

    Returns
    -------
    tuple of str
        In registry order (that of ``paper/claims.csv``).
    """
    from .evaluation import FIDELITIES, FINAL_DESIGN_TABLES, HISTORY_TABLES

    if fidelity not in FIDELITIES:
        raise ValueError(f"invalid fidelity = {fidelity!r}: must be one of {FIDELITIES}")
    if fidelity == "full":
        return tuple(CLAIMS)
    histories = set(HISTORY_TABLES.values())

    def screenable(claim: Claim) -> bool:
        return (not set(claim.sources) & set(FINAL_DESIGN_TABLES)
                and (claim.initial_cycle_only or not set(claim.sources) & histories))

    return tuple(claim.id for claim in CLAIMS.values() if screenable(claim))


# --------------------------------------------------------------------------------------------
# Small helpers
# --------------------------------------------------------------------------------------------

AIRFOIL_OPEN = "fig06_open_loop_boundaries"
AIRFOIL_OPEN_CROSSINGS = "fig06_open_loop_crossings"
AIRFOIL_HISTORY = "fig07_airfoil_history"
AIRCRAFT_HISTORY = "fig10_aircraft_history"
#: Frequencies below this multiple of omega_h are body-freedom (pitch) modes; the elastic
#: (bending-torsion) flutter of the section is near 1.4 omega_h, the body-freedom flutter
#: between 0.2 and 0.7 omega_h (Fig. 2 data).
BODY_FREEDOM_MAX = 0.8
#: Upper frequency of the elastic modes (the actuator pair is near 4.3 omega_h).
ELASTIC_MAX = 3.0


def _f(x: float, digits: int = 2) -> str:
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "nan"
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    return f"{x:.{digits}f}"


def claim_context(config: Mapping) -> dict:
    """What the checks read besides the tables: ``omega_h`` [rad/s] (frequency thresholds) and
    the assumptions whose field is ``claims.<name>`` (``envelope_from`` [-], the Fig. 6
    envelope's lower speed, paper/model.md §16.20).

    Parameters
    ----------
    config : mapping
        A full configuration (structure of ``workflow/config/config.yaml``).
    """
    from .cases import assumption_values

    return {"omega_h": config["airfoil"]["omega_h"], **assumption_values(config["assumptions"], "claims")}


def _envelope_from(context: Mapping) -> float:
    try:
        return float(context["envelope_from"])
    except KeyError:
        raise ValueError("claims context lacks 'envelope_from' (assumptions.envelope_from of the config) [-]") from None


def _omega_h(context: Mapping) -> float:
    try:
        return float(context["omega_h"])
    except KeyError:
        raise ValueError("claims context lacks 'omega_h' (airfoil.omega_h of the config) [rad/s]") from None


def _column(frame: pd.DataFrame, name: str) -> str:
    """The column called ``name`` or ``name [unit]``."""
    if name in frame.columns:
        return name
    matches = [c for c in frame.columns if re.fullmatch(re.escape(name) + r"\s*\[.*\]", str(c))]
    if not matches:
        raise KeyError(f"table has no column {name!r} (columns: {list(frame.columns)})")
    return matches[0]


def _at(frame: pd.DataFrame, column: str, value: float) -> pd.DataFrame:
    """Rows whose ``column`` is the grid value nearest to ``value``."""
    values = frame[column].to_numpy(dtype=float)
    nearest = values[np.argmin(np.abs(values - value))]
    return frame[frame[column] == nearest]


def _nearest_value(values, target: float) -> float:
    values = np.asarray(values, dtype=float)
    return float(values[np.argmin(np.abs(values - target))])


def _history(data: Mapping, name: str) -> pd.DataFrame:
    frame = data[name]
    if frame.empty:
        raise ValueError(f"{name} has no rows")
    return frame.sort_values("cycle", kind="stable").reset_index(drop=True)


def _first_cycle(history: pd.DataFrame, mask) -> int | None:
    mask = np.asarray(mask, dtype=bool)
    return int(history["cycle"].to_numpy()[mask][0]) if mask.any() else None


def _reached(history: pd.DataFrame, U: float) -> tuple[int | None, str]:
    """First cycle whose objective is above ``U`` (stable through U) and, if stability through U
    is lost again later, the cycles where that happens."""
    above = history["objective_U [-]"].to_numpy(dtype=float) > U
    first = _first_cycle(history, above)
    if first is None:
        return None, f"never stable through {U:g}"
    cycles = history["cycle"].to_numpy()
    lost = [int(c) for c, ok in zip(cycles, above) if c > first and not ok]
    text = f"stable through {U:g} from cycle {first}"
    if lost:
        text += f"; lost again at cycle(s) {', '.join(map(str, lost))}"
    return first, text


def _by_cycle_check(cycle: int | None, paper_cycle: int, text: str, evidence: str) -> ClaimCheck:
    """"Stable through U by cycle N": reproduced at the exact cycle, qualitatively at another
    cycle > 0, not at cycle 0 or never (``cycle`` None); the discrepancy counts the cycles
    between (one cycle the tolerance), never reaching it is absent."""
    verdict = "not" if cycle is None else "reproduced" if cycle == paper_cycle else "qualitatively" if cycle > 0 else "not"
    return ClaimCheck(text, verdict, evidence,
                      discrepancy(verdict, math.inf if cycle is None else abs(cycle - paper_cycle)))


def _speed_steps(U: float, paper_U: float) -> float:
    """Distance between two of the run's integer speeds in steps of 1 (inf when ``U`` is not
    finite, i.e. no objective: stable at every speed)."""
    return abs(U - paper_U) if math.isfinite(U) else math.inf


def _unstable_count(U: float, unstable_at_start: int, crossings: pd.DataFrame) -> int:
    """Eigenvalues with positive real part just below ``U`` from the crossing bookkeeping
    (a flutter crossing moves a complex pair, a divergence crossing one real eigenvalue)."""
    count = int(unstable_at_start)
    for row in crossings.to_dict("records"):
        if row["U [-]"] < U:
            count += unstable_step(row["kind"], row["direction"])
    return count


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


def _cost_pivot(cost: pd.DataFrame) -> pd.DataFrame:
    return cost.pivot(index="U_des [-]", columns="a_e [-]", values="J [-]").sort_index()


# --------------------------------------------------------------------------------------------
# Fig. 2: aircraft open-loop boundaries against tail size
# --------------------------------------------------------------------------------------------


@_claim("fig02_bff_suppressed", "fig02", "fig02_crossings")
def fig02_bff_suppressed(data, context) -> ClaimCheck:
    """Body-freedom flutter (onsets below 0.8 omega_h) is present without a tail and vanishes
    as the tail grows. Reproduced if it occurs at every a_e without a tail, the count of a_e
    with it never rises with b_t/b, and none is left at the largest b_t/b; qualitatively if
    the count falls but some remains."""
    crossings = data["fig02_crossings"]
    omega_h = _omega_h(context)
    flutter = crossings[(crossings["kind"] == "flutter") & (crossings["direction"] == "onset")]
    low = flutter[flutter["frequency [rad/s]"] < BODY_FREEDOM_MAX * omega_h]
    ratios = sorted(crossings["tail_ratio [-]"].unique())
    total = int(crossings["a_e [-]"].nunique())
    counts = [int(low[low["tail_ratio [-]"] == r]["a_e [-]"].nunique()) for r in ratios]
    value = ", ".join(f"{r:g}: {c}" for r, c in zip(ratios, counts)) + f" (of {total} a_e)"
    monotone = all(b <= a for a, b in zip(counts, counts[1:]))
    if counts[0] == total and monotone and counts[-1] == 0:
        verdict = "reproduced"
    elif counts[0] > counts[-1]:
        verdict = "qualitatively"
    else:
        verdict = "not"
    return ClaimCheck(f"a_e with body-freedom flutter per b_t/b: {value}", verdict,
                      f"flutter onsets below {BODY_FREEDOM_MAX} omega_h in (0, U_max], counted per tail ratio")


@_claim("fig02_isolated_airfoil_limit", "fig02", "fig02_boundaries", "fig02_crossings", AIRFOIL_OPEN)
def fig02_isolated_airfoil_limit(data, context) -> ClaimCheck:
    """With the largest tail the aircraft's boundaries approach the isolated airfoil's.
    Compared where the airfoil is flutter-critical (its flutter below its divergence): the
    aircraft's first elastic flutter onset against the airfoil's flutter speed. Reproduced if
    every such a_e agrees within 2 % and no body-freedom flutter is left; qualitatively if at
    least half do. The divergence speeds (raised by the tail's restoring moment) are reported."""
    crossings = data["fig02_crossings"]
    boundaries = data["fig02_boundaries"]
    airfoil = data[AIRFOIL_OPEN].set_index("a_e [-]")
    omega_h = _omega_h(context)
    largest = crossings["tail_ratio [-]"].max()
    big = crossings[(crossings["tail_ratio [-]"] == largest) & (crossings["kind"] == "flutter")
                    & (crossings["direction"] == "onset")]
    elastic = big[big["frequency [rad/s]"] >= BODY_FREEDOM_MAX * omega_h].groupby("a_e [-]")["U [-]"].min()
    has_bff = bool((big["frequency [rad/s]"] < BODY_FREEDOM_MAX * omega_h).any())
    critical = airfoil[airfoil["U_flutter [-]"] < airfoil["U_divergence [-]"]]["U_flutter [-]"]
    both = pd.concat([elastic.rename("aircraft"), critical.rename("airfoil")], axis=1, join="inner")
    if both.empty:
        return ClaimCheck("no flutter-critical a_e in common", "not", "no common finite flutter speeds",
                          discrepancy("not", math.inf))
    rel = (both["aircraft"] - both["airfoil"]).abs() / both["airfoil"]
    worst = rel.idxmax()
    div = boundaries[boundaries["tail_ratio [-]"] == largest].set_index("a_e [-]")["U_divergence [-]"]
    ratio = (div / airfoil["U_divergence [-]"]).replace([np.inf, -np.inf], np.nan).dropna()
    close = rel < 0.02
    value = (f"b_t/b = {largest:g}: elastic flutter within 2 % of the airfoil's at {int(close.sum())} of {len(both)} "
             f"flutter-critical a_e (a_e {both.index[close].min():g} .. {both.index[close].max():g}); worst "
             f"{100 * rel.max():.0f} % at {worst:g} ({_f(both.loc[worst, 'aircraft'])} vs "
             f"{_f(both.loc[worst, 'airfoil'])}); body-freedom flutter {'left' if has_bff else 'gone'}; "
             f"divergence {100 * (ratio.min() - 1):.1f} .. {100 * (ratio.max() - 1):.1f} % above the airfoil's")
    verdict = ("reproduced" if bool(close.all()) and not has_bff else
               "qualitatively" if close.mean() >= 0.5 else "not")
    return ClaimCheck(value, verdict, "first elastic flutter onset per a_e at the largest tail vs the open-loop airfoil",
                      discrepancy(verdict, float(rel.max()) / 0.02))


@_claim("fig02_aft_lowers_divergence", "fig02", "fig02_boundaries",
        no_evidence="the same verdict for every reconstruction searched (issue 16): the divergence speed falls as "
                    "the shear centre moves aft whatever the unstated choices")
def fig02_aft_lowers_divergence(data, context) -> ClaimCheck:
    """Moving the shear centre aft acts like wash-in: with a tail (where the aircraft can
    diverge) the divergence speed falls monotonically as a_e increases. Reproduced if it does
    for every tail size with a finite divergence speed."""
    b = data["fig02_boundaries"]
    parts, ok = [], True
    for ratio, rows in b.groupby("tail_ratio [-]"):
        finite = rows[np.isfinite(rows["U_divergence [-]"])].sort_values("a_e [-]")
        if len(finite) < 2:
            continue
        falling = bool(np.all(np.diff(finite["U_divergence [-]"].to_numpy()) < 0))
        ok &= falling
        parts.append(f"{ratio:g}: {_f(finite['U_divergence [-]'].iloc[0])} at {finite['a_e [-]'].iloc[0]:g} -> "
                     f"{_f(finite['U_divergence [-]'].iloc[-1])} at {finite['a_e [-]'].iloc[-1]:g}")
    if not parts:
        return ClaimCheck("no divergence in range", "not", "no tail size with two finite divergence speeds")
    no_tail = b[b["tail_ratio [-]"] == b["tail_ratio [-]"].min()]
    note = "" if np.isfinite(no_tail["U_divergence [-]"]).any() else "; without a tail no divergence at all"
    return ClaimCheck("U_divergence by b_t/b: " + "; ".join(parts) + note, "reproduced" if ok else "qualitatively",
                      "finite divergence speeds strictly decreasing in a_e for every tail size")


# --------------------------------------------------------------------------------------------
# Fig. 3 and Fig. 5: LQR cost maps
# --------------------------------------------------------------------------------------------


def _cost_peak(cost: pd.DataFrame, a_range, U_range):
    p = _cost_pivot(cost)
    window = p.loc[U_range[0]:U_range[1], [a for a in p.columns if a_range[0] <= a <= a_range[1]]]
    U_peak, a_peak = np.unravel_index(np.nanargmax(window.to_numpy()), window.shape)
    J_peak = float(window.to_numpy()[U_peak, a_peak])
    return float(window.columns[a_peak]), float(window.index[U_peak]), J_peak, float(np.nanmedian(p.to_numpy()))


def _peak_check(cost, target=(-0.4, 6.0)) -> ClaimCheck:
    a, U, J, median = _cost_peak(cost, (-0.6, -0.2), (5.0, 6.8))
    value = f"peak J = {J:.2f} at (a_e, U_des) = ({a:.2f}, {U:.2f}); {J / median:.1f} x the map's median"
    close = abs(a - target[0]) <= 0.1 and abs(U - target[1]) <= 0.3
    verdict = ("reproduced" if close and J >= 3 * median else "qualitatively" if J >= 2 * median else "not")
    ratio = max(abs(a - target[0]) / 0.1, abs(U - target[1]) / 0.3, 3 * median / J if J > 0 else math.inf)
    return ClaimCheck(value, verdict, "largest J for a_e in [-0.6, -0.2], U_des in [5, 6.8]; reproduced if "
                      "within 0.1 in a_e and 0.3 in U_des of (-0.4, 6.0) and at least 3 x the median",
                      discrepancy(verdict, ratio))


@_claim("fig03_peak_elastic", "fig03", "fig03_cost")
def fig03_peak_elastic(data, context) -> ClaimCheck:
    """High cost near (a_e, U_des) = (-0.4, 6.0): see :func:`_peak_check` for the thresholds."""
    return _peak_check(data["fig03_cost"])


@_claim("fig03_ridge_7_8", "fig03", "fig03_cost")
def fig03_ridge_7_8(data, context) -> ClaimCheck:
    """High cost over a_e in [-0.45, 0] at U_des between 7 and 8. For every grid a_e in that
    range the ridge of J(U_des) above 6.5 is found (:func:`ridge_speed`); reproduced if all lie in
    [7, 8] and each stands at least 1.5 x above the lowest J between 6.5 and the ridge."""
    p = _cost_pivot(data["fig03_cost"])
    p = p.loc[6.5:9.5]
    U = p.index.to_numpy(dtype=float)
    speeds, prominent = {}, True
    for a in [a for a in p.columns if -0.45 - 1e-9 <= a <= 1e-9]:
        J = p[a].to_numpy(dtype=float)
        r = ridge_speed(J, U)
        speeds[a] = r
        if math.isnan(r):
            prominent = False
            continue
        i = int(np.flatnonzero(U == r)[0])
        prominent &= bool(J[i] >= 1.5 * np.min(J[: i + 1]))
    values = np.array(list(speeds.values()))
    finite = values[np.isfinite(values)]
    show = ", ".join(f"{a:g}: {_f(speeds[a])}" for a in list(speeds)[:: max(1, len(speeds) // 5)])
    value = (f"ridge U_des {_f(finite.min()) if finite.size else 'none'} .. {_f(finite.max()) if finite.size else 'none'} "
             f"over a_e -0.45 .. 0 ({show})")
    in_band = finite.size == values.size and bool(np.all((finite >= 7.0 - 1e-9) & (finite <= 8.0 + 1e-9)))
    verdict = "reproduced" if in_band and prominent else "qualitatively" if finite.size else "not"
    outside = float(np.max(np.abs(finite - 7.5) - 0.5, initial=0.0)) if finite.size == values.size else math.inf
    return ClaimCheck(value, verdict, "highest interior local maximum of J along U_des in [6.5, 9.5] per a_e; band [7, 8]",
                      discrepancy(verdict, 1 + outside / 0.5))


@_claim("fig05_peak_elastic", "fig05", "fig05_cost")
def fig05_peak_elastic(data, context) -> ClaimCheck:
    """Without the body pitch freedom the high cost near the classical flutter crossing
    remains: peak near (-0.4, 6.0) as for Fig. 3 (same thresholds)."""
    return _peak_check(data["fig05_cost"])


@_claim("fig05_second_region_divergence", "fig05", "fig05_cost", "fig05_open_loop_boundaries")
def fig05_second_region_divergence(data, context) -> ClaimCheck:
    """The airfoil's second high-cost region differs from the aircraft's and lies where the
    open-loop airfoil is already divergent (the paper links it to zeros near divergence
    poles). The highest J with U_des >= 6.5 is located; reproduced if it lies beyond the
    open-loop divergence speed at its a_e and aft of a_e = -0.1 (the aircraft's ridge spans
    -0.6 .. 0)."""
    p = _cost_pivot(data["fig05_cost"]).loc[6.5:]
    i, j = np.unravel_index(np.nanargmax(p.to_numpy()), p.shape)
    a, U, J = float(p.columns[j]), float(p.index[i]), float(p.to_numpy()[i, j])
    b = data["fig05_open_loop_boundaries"].set_index("a_e [-]")
    U_div = float(b.loc[a, "U_divergence [-]"])
    value = f"highest J above U_des 6.5: {J:.3g} at (a_e, U_des) = ({a:.2f}, {U:.2f}); open-loop divergence there {_f(U_div)}"
    verdict = "reproduced" if U > U_div and a > -0.1 else "qualitatively" if U > U_div else "not"
    return ClaimCheck(value, verdict, "location of the largest J with U_des >= 6.5 vs the open-loop divergence speed")


@_claim("fig05_low_cost_near_midchord", "fig05", "fig05_cost")
def fig05_low_cost_near_midchord(data, context) -> ClaimCheck:
    """Near a_e = 0 at U_des = 6, J is relatively low. Reproduced if J at the grid point
    nearest (0, 6) is below the map's median."""
    cost = data["fig05_cost"]
    p = _cost_pivot(cost)
    U = _nearest_value(p.index, 6.0)
    a = _nearest_value(p.columns, 0.0)
    J = float(p.loc[U, a])
    median = float(np.nanmedian(p.to_numpy()))
    verdict = "reproduced" if J < median else "not"
    return ClaimCheck(f"J({a:g}, {U:.2f}) = {J:.3f}; map median {median:.3f}", verdict,
                      "J at the grid point nearest (0, 6) vs the median", discrepancy(verdict, J / median))


@_claim("fig05_udes55_low", "fig05", "fig05_cost")
def fig05_udes55_low(data, context) -> ClaimCheck:
    """Every J on the map is low at U_des = 5.5. Reproduced if the largest J over a_e at the
    grid U_des nearest 5.5 is below the map's median; qualitatively below its 75th percentile."""
    p = _cost_pivot(data["fig05_cost"])
    U = _nearest_value(p.index, 5.5)
    row = p.loc[U]
    values = p.to_numpy()
    median, q75 = float(np.nanmedian(values)), float(np.nanpercentile(values, 75))
    worst = float(row.max())
    verdict = "reproduced" if worst < median else "qualitatively" if worst < q75 else "not"
    return ClaimCheck(f"max J at U_des = {U:.2f}: {worst:.3f} (a_e = {row.idxmax():g}); map median {median:.3f}, "
                      f"75th percentile {q75:.3f}", verdict, "largest J over a_e at U_des = 5.5 vs the whole map",
                      discrepancy(verdict, worst / median))


# --------------------------------------------------------------------------------------------
# Fig. 4: aircraft poles and zeros at a_e = -0.4
# --------------------------------------------------------------------------------------------


@_claim("fig04_zeros_cluster_flutter", "fig04", "fig04_poles_zeros")
def fig04_zeros_cluster_flutter(data, context) -> ClaimCheck:
    """The theta, h and alpha_e zeros cluster round the elastic flutter pole near U = 6.
    At the grid speed nearest 6, the distance from the elastic pole (upper half plane,
    0.8-3 omega_h, largest real part) to the nearest zero of each channel, in omega_h:
    reproduced if every channel has one within 0.1 omega_h; qualitatively within 0.2."""
    d = data["fig04_poles_zeros"]
    omega_h = _omega_h(context)
    at = _at(d, "U [-]", 6.0)
    U = float(at["U [-]"].iloc[0])
    pole = _elastic_pole(at[at["kind"] == "pole"], omega_h)
    zeros = at[at["kind"] == "zero"]
    channels = [c for c in ("theta", "h", "alpha_e") if c in set(zeros["channel"])]
    distances = {c: _nearest_zero(zeros, c, pole)[1] / omega_h for c in channels}
    value = (f"at U = {U:g}, elastic pole {pole.real:.2f}{pole.imag:+.2f}j 1/s; nearest zero / omega_h: "
             + ", ".join(f"{c} {distances[c]:.3f}" for c in channels))
    worst = max(distances.values()) if distances else math.inf
    verdict = ("reproduced" if len(channels) == 3 and worst < 0.1 else "qualitatively" if worst < 0.2 else "not")
    ratio = worst / 0.1 if len(channels) == 3 else math.inf
    return ClaimCheck(value, verdict, "distance from the elastic flutter pole to each channel's nearest zero",
                      discrepancy(verdict, ratio))


@_claim("fig04_zeros_near_body_freedom", "fig04", "fig04_poles_zeros")
def fig04_zeros_near_body_freedom(data, context) -> ClaimCheck:
    """The h and alpha_e zeros also lie close to the body-freedom (pitch) flutter pole. Over
    the speeds where that pole is unstable, the smallest distance from it to each channel's
    nearest zero, relative to the pole's magnitude: reproduced if both channels come within
    20 %; qualitatively if one does."""
    d = data["fig04_poles_zeros"]
    omega_h = _omega_h(context)
    best = {"h": (math.inf, math.nan), "alpha_e": (math.inf, math.nan)}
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
        return ClaimCheck("body-freedom pole never unstable in the speed range", "not", "no unstable pitch pole")
    value = "closest approach / |pole|: " + ", ".join(
        f"{c} {100 * r:.0f} % at U = {u:g}" for c, (r, u) in best.items())
    near = [c for c, (r, _) in best.items() if r < 0.2]
    verdict = "reproduced" if len(near) == 2 else "qualitatively" if near else "not"
    return ClaimCheck(value, verdict, "over speeds where the body-freedom pole has positive real part",
                      discrepancy(verdict, max(r for r, _ in best.values()) / 0.2))


# --------------------------------------------------------------------------------------------
# Fig. 6: airfoil closed loop with the law designed at U_des = 6
# --------------------------------------------------------------------------------------------


def _airfoil_closed(U_des: float) -> str:
    """Id of the airfoil's closed-loop boundaries with the law designed at ``U_des`` [-]."""
    return closed_loop_table_id(U_des, "boundaries")


def _open_and_closed(data, U_des: float) -> pd.DataFrame:
    o = data[AIRFOIL_OPEN]
    c = data[_airfoil_closed(U_des)]
    return c.merge(o, on="a_e [-]", suffixes=("_cl", "_ol"))


class _CrossingRow(NamedTuple):
    """A crossings table's row as :func:`aeroservo.stability.stable_up_to_from` reads it."""

    U: float
    kind: str
    direction: str


def _stable_from(boundaries: pd.DataFrame, crossings: pd.DataFrame, U_low: float) -> pd.Series:
    """Per a_e, the speed up to which the section is stable without interruption from ``U_low``
    (:func:`aeroservo.stability.stable_up_to_from`; ``U_low`` itself if unstable there)."""
    # one pass over plain columns: per-group itertuples builds a namedtuple class per a_e (slow)
    by_a_e: dict[float, list[_CrossingRow]] = {}
    for a, U, kind, direction in zip(crossings["a_e [-]"].to_numpy(), crossings["U [-]"].to_numpy(),
                                     crossings["kind"], crossings["direction"]):
        by_a_e.setdefault(a, []).append(_CrossingRow(U, kind, direction))
    return pd.Series([stable_up_to_from(U_low, start, by_a_e.get(a, ()))
                      for a, start in zip(boundaries["a_e [-]"], boundaries["unstable_at_start"])],
                     index=boundaries.index)


def _envelope_gain(data, context) -> pd.DataFrame:
    """Open- and closed-loop (U_des = 6) stable speeds counted from ``envelope_from`` and their
    gain, per a_e: the Fig. 6 checks' one reading of "stable up to" (paper/model.md §16.20)."""
    U_low = _envelope_from(context)
    o, c = data[AIRFOIL_OPEN], data[_airfoil_closed(6.0)]
    out = pd.DataFrame({"a_e [-]": c["a_e [-]"].to_numpy(),
                        "closed": _stable_from(c, data[closed_loop_table_id(6.0, "crossings")], U_low).to_numpy()})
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


ENVELOPE_SOURCES = (AIRFOIL_OPEN, AIRFOIL_OPEN_CROSSINGS, _airfoil_closed(6.0), closed_loop_table_id(6.0, "crossings"))


@_claim("fig06_envelope_extended", "fig06", *ENVELOPE_SOURCES)
def fig06_envelope_extended(data, context) -> ClaimCheck:
    """Over a range of a_e the law designed at 6 raises the speed up to which the airfoil is
    stable, counted from envelope_from (by more than 0.05, as in the weighting study).
    Reproduced if there is a contiguous range of at least 5 grid points; qualitatively if only
    isolated points."""
    m = _envelope_gain(data, context)
    gain = m["gain"]
    ext = m.loc[gain > 0.05, "a_e [-]"].to_numpy()
    basis = f"stable from U = {_envelope_from(context):g}, closed - open > 0.05"
    if not ext.size:
        return ClaimCheck("no a_e with a higher closed-loop stable speed", "not", basis)
    grid = np.sort(m["a_e [-]"].to_numpy())
    runs = _runs(ext, grid)
    best = int(np.argmax(gain.to_numpy()))
    value = ("a_e " + ", ".join(f"{lo:.2f} .. {hi:.2f}" for lo, hi, _ in runs)
             + f" ({ext.size} of {grid.size} points); largest gain {gain.iloc[best]:.2f} at a_e = "
             f"{m['a_e [-]'].iloc[best]:g} ({_f(m['open'].iloc[best])} -> {_f(m['closed'].iloc[best])})")
    longest = max(n for _, _, n in runs)
    verdict = "reproduced" if longest >= 5 else "qualitatively"
    return ClaimCheck(value, verdict, basis, discrepancy(verdict, 5 / longest))


def _divergence_near_midchord(data, U_des: float):
    m = _open_and_closed(data, U_des)
    near = m[(m["a_e [-]"] >= -0.1 - 1e-9) & (m["a_e [-]"] <= 0.1 + 1e-9)]
    zero = _at(m, "a_e [-]", 0.0).iloc[0]
    below_near = near[near["U_divergence [-]_cl"] < near["U_divergence [-]_ol"]]["a_e [-]"].to_numpy()
    below_all = m[m["U_divergence [-]_cl"] < m["U_divergence [-]_ol"]]["a_e [-]"].to_numpy()
    return zero, below_near, below_all


@_claim("fig06_cl_divergence_below_ol", "fig06", AIRFOIL_OPEN, _airfoil_closed(6.0))
def fig06_cl_divergence_below_ol(data, context) -> ClaimCheck:
    """Near a_e = 0 the closed loop diverges below the open-loop divergence speed.
    Reproduced if it does at a_e = 0; qualitatively if only elsewhere in [-0.1, 0.1]; not if
    nowhere in [-0.1, 0.1] (where else it happens is reported)."""
    zero, below_near, below_all = _divergence_near_midchord(data, 6.0)
    cl, ol = float(zero["U_divergence [-]_cl"]), float(zero["U_divergence [-]_ol"])
    where = (f"closed-loop divergence below open loop only at a_e {below_all.min():.2f} .. {below_all.max():.2f}"
             if below_all.size else "closed-loop divergence never below open loop")
    value = f"at a_e = 0: closed loop {_f(cl)}, open loop {_f(ol)}; {where}"
    verdict = "reproduced" if cl < ol else "qualitatively" if below_near.size else "not"
    return ClaimCheck(value, verdict, "first divergence onsets, fig06 closed loop (U_des = 6) vs open loop")


@_claim("fig06_stable_at_design_speed", "fig06", _airfoil_closed(6.0),
        closed_loop_table_id(6.0, "crossings"))
def fig06_stable_at_design_speed(data, context) -> ClaimCheck:
    """As LQR theory guarantees, every law stabilises the airfoil at U = U_des = 6.
    Unstable eigenvalues at 6 are counted from the crossings; reproduced if none anywhere
    (a_e where the synthesis failed are reported separately)."""
    b = data[_airfoil_closed(6.0)]
    c = data[closed_loop_table_id(6.0, "crossings")]
    unstable, failed = [], []
    for row in b.to_dict("records"):
        a = row["a_e [-]"]
        if not is_usable_lqr_status(str(row.get("lqr_status", "ok"))):
            failed.append(a)
            continue
        if _unstable_count(6.0, row["unstable_at_start"], c[c["a_e [-]"] == a]):
            unstable.append(a)
    value = f"unstable at U = 6 for {len(unstable)} of {len(b) - len(failed)} a_e" + (
        f" ({', '.join(f'{a:g}' for a in unstable[:6])})" if unstable else "") + (
        f"; synthesis failed at {len(failed)}" if failed else "")
    return ClaimCheck(value, "reproduced" if not unstable else "not",
                      "unstable eigenvalues just below U = 6 from unstable_at_start and the crossings")


@_claim("fig06_other_design_speeds", "fig06", AIRFOIL_OPEN, _airfoil_closed(5.5),
        _airfoil_closed(6.5))
def fig06_other_design_speeds(data, context) -> ClaimCheck:
    """Laws designed at 5.5 and 6.5 misbehave off-design in the same way (closed-loop
    divergence below open loop near a_e = 0). Reproduced if both do at a_e = 0; qualitatively
    if either does anywhere in [-0.1, 0.1], or both do at some other a_e."""
    parts, at_zero, near = [], [], []
    for udes in (5.5, 6.5):
        zero, below_near, below_all = _divergence_near_midchord(data, udes)
        cl, ol = float(zero["U_divergence [-]_cl"]), float(zero["U_divergence [-]_ol"])
        at_zero.append(cl < ol)
        near.append(bool(below_near.size))
        parts.append(f"U_des {udes}: at a_e = 0 closed {_f(cl)} vs open {_f(ol)}"
                     + (f", below open loop at a_e {below_all.min():.2f} .. {below_all.max():.2f}" if below_all.size
                        else ", never below open loop"))
    anywhere = all("below open loop at" in part for part in parts)
    verdict = "reproduced" if all(at_zero) else "qualitatively" if any(near) or anywhere else "not"
    return ClaimCheck("; ".join(parts), verdict, "first divergence onsets, closed loop vs open loop")


@_claim("fig06_forward_little_benefit", "fig06", *ENVELOPE_SOURCES)
def fig06_forward_little_benefit(data, context) -> ClaimCheck:
    """As printed, forward of mid-chord (a_e < 0) control adds little to the stable speed
    (counted from envelope_from). Reproduced if no a_e < 0 gains more than 0.1; qualitatively
    if that holds for the most forward positions (a_e <= -0.45) only; not otherwise. Positions
    where the law leaves the section unstable at envelope_from are counted."""
    m = _envelope_gain(data, context)
    gain = m["gain"].to_numpy()
    forward = (m["a_e [-]"] < 0).to_numpy()
    most = (m["a_e [-]"] <= -0.45 + 1e-9).to_numpy()
    U_low = _envelope_from(context)
    low = int((m["unstable_at_low"].to_numpy() & forward).sum())
    value = (f"largest gain of the stable speed from U = {U_low:g} for a_e < 0: {gain[forward].max():+.2f}; "
             f"for a_e <= -0.45: {gain[most].max():+.2f}; {low} of {int(forward.sum())} forward positions "
             f"unstable at U = {U_low:g} with the law")
    verdict = ("reproduced" if gain[forward].max() < 0.1 else "qualitatively" if gain[most].max() < 0.1 else "not")
    return ClaimCheck(value, verdict, f"closed-loop minus open-loop stable speed from U = {U_low:g}",
                      discrepancy(verdict, float(gain[forward].max()) / 0.1))


# --------------------------------------------------------------------------------------------
# Fig. 8: airfoil poles and zeros, a_e = -0.4 and -0.2
# --------------------------------------------------------------------------------------------


def _airfoil_pz(data, a_e: float, U: float, omega_h: float):
    """Elastic pole, nearest alpha_e zero and their distance for the structure whose a_e is
    nearest ``a_e`` (the pipeline's panel b is the final tailored design, near -0.2), at the
    grid speed nearest ``U``; also the structure's actual a_e."""
    d = data["fig08_poles_zeros"]
    structure = _at(d, "a_e [-]", a_e)
    rows = _at(structure, "U [-]", U)
    pole = _elastic_pole(rows[rows["kind"] == "pole"], omega_h)
    zero, dist = _nearest_zero(rows[rows["kind"] == "zero"], "alpha_e", pole)
    return pole, zero, dist, float(structure["a_e [-]"].iloc[0])


@_claim("fig08_mode_stabilised", "fig08", "fig08_poles_zeros")
def fig08_mode_stabilised(data, context) -> ClaimCheck:
    """With the shear centre near -0.2 (the pipeline plots its final tailored design) the
    troublesome flutter mode is stable at U = 7 (the first objective speed), while at -0.4 it
    is not. Reproduced if the elastic pole's real
    part is positive at -0.4 and negative at -0.2."""
    omega_h = _omega_h(context)
    p4, _, _, a4 = _airfoil_pz(data, -0.4, 7.0, omega_h)
    p2, _, _, a2 = _airfoil_pz(data, -0.2, 7.0, omega_h)
    verdict = "reproduced" if p4.real > 0 > p2.real else "qualitatively" if p2.real < p4.real else "not"
    return ClaimCheck(f"elastic pole real part at U = 7: {p4.real:+.2f} 1/s (a_e = {a4:.3g}), "
                      f"{p2.real:+.2f} 1/s (a_e = {a2:.3g})",
                      verdict, "upper-half-plane elastic pole with the largest real part")


@_claim("fig08_alpha_zero_moves_left", "fig08", "fig08_poles_zeros")
def fig08_alpha_zero_moves_left(data, context) -> ClaimCheck:
    """Near -0.2 (the final tailored design) the alpha_e zero has moved far into the left half
    plane, away from the flutter pole. At U = 6, reproduced if the alpha_e zero nearest the elastic pole is at least 5 x
    farther from it than at -0.4 and at least 0.1 omega_h further left; qualitatively if either."""
    omega_h = _omega_h(context)
    _, z4, d4, a4 = _airfoil_pz(data, -0.4, 6.0, omega_h)
    _, z2, d2, a2 = _airfoil_pz(data, -0.2, 6.0, omega_h)
    farther = d2 >= 5 * d4
    left = (z4.real - z2.real) >= 0.1 * omega_h
    value = (f"at U = 6, alpha_e zero nearest the flutter pole: {z4.real:.2f}{z4.imag:+.2f}j (distance "
             f"{d4 / omega_h:.3f} omega_h) at a_e = {a4:.3g}; {z2.real:.2f}{z2.imag:+.2f}j ({d2 / omega_h:.3f} omega_h) "
             f"at {a2:.3g}")
    verdict = "reproduced" if farther and left else "qualitatively" if farther or left else "not"
    return ClaimCheck(value, verdict, "alpha_e channel zeros vs the elastic pole")


# --------------------------------------------------------------------------------------------
# Fig. 7 and Fig. 9: airfoil tailoring history
# --------------------------------------------------------------------------------------------


@_claim("fig07_initial_objective", "fig07", AIRFOIL_HISTORY, initial_cycle_only=True)
def fig07_initial_objective(data, context) -> ClaimCheck:
    """From (-0.4, 6.0) the first objective speed is 7. Reproduced if cycle 0's objective is 7."""
    h = _history(data, AIRFOIL_HISTORY)
    U0 = float(h["objective_U [-]"].iloc[0])
    verdict = "reproduced" if U0 == 7 else "not"
    return ClaimCheck(f"first objective U = {_f(U0, 0)}", verdict, "objective_U [-] of cycle 0",
                      discrepancy(verdict, _speed_steps(U0, 7.0)))


@_claim("fig07_first_step", "fig07", AIRFOIL_HISTORY)
def fig07_first_step(data, context) -> ClaimCheck:
    """The first cycle moves the shear centre aft and lowers U_des. Reproduced if both;
    qualitatively if one."""
    h = _history(data, AIRFOIL_HISTORY)
    a, u = _column(h, "a_e"), _column(h, "U_des")
    if len(h) < 2:
        return ClaimCheck("no step taken", "not", "history has one row")
    da, du = float(h[a].iloc[1] - h[a].iloc[0]), float(h[u].iloc[1] - h[u].iloc[0])
    n = (da > 0) + (du < 0)
    return ClaimCheck(f"cycle 1: delta a_e = {da:+.3f}, delta U_des = {du:+.3f}",
                      "reproduced" if n == 2 else "qualitatively" if n == 1 else "not", "rows cycle 0 and 1")


@_claim("fig07_second_flutter_mode", "fig07", AIRFOIL_HISTORY)
def fig07_second_flutter_mode(data, context) -> ClaimCheck:
    """At cycle 5 a second flutter mode costs the stability at 7, which is regained by moving
    the shear centre forward. Looked for: a cycle after which the objective falls back to 7
    from above and a_e decreases. Reproduced at cycle 5 (+-0), qualitatively at another cycle."""
    h = _history(data, AIRFOIL_HISTORY)
    a = _column(h, "a_e")
    obj = h["objective_U [-]"].to_numpy(dtype=float)
    cycles = h["cycle"].to_numpy()
    events = [int(cycles[i]) for i in range(1, len(h))
              if obj[i] <= 7 < obj[i - 1] and (i + 1 >= len(h) or h[a].iloc[i + 1] < h[a].iloc[i])]
    if not events:
        return ClaimCheck("stability at 7 never lost after being reached", "not", "objective_U falling back to 7")
    verdict = "reproduced" if events[0] == 5 else "qualitatively"
    return ClaimCheck(f"stability at 7 lost at cycle {events[0]}" + (f" (also {events[1:]})" if len(events) > 1 else ""),
                      verdict, "objective_U falling back to 7, then a_e decreasing",
                      discrepancy(verdict, abs(events[0] - 5)))


@_claim("fig07_stable_7_8_by_cycle_7", "fig07", AIRFOIL_HISTORY)
def fig07_stable_7_8_by_cycle_7(data, context) -> ClaimCheck:
    """Stable at 7 and 8 by cycle 7 (objective moves to 9). Reproduced if the first cycle
    with an objective above 8 is 7; qualitatively if the run reached it at another cycle; not
    if never, or if the initial design already was (then the run had nothing to do)."""
    c, text = _reached(_history(data, AIRFOIL_HISTORY), 8)
    return _by_cycle_check(c, 7, text, "first cycle with objective_U > 8")


@_claim("fig07_9_unreachable", "fig07", AIRFOIL_HISTORY)
def fig07_9_unreachable(data, context) -> ClaimCheck:
    """Stability at 9 is never reached. Reproduced if F_s(U=9) >= 0 at every cycle."""
    h = _history(data, AIRFOIL_HISTORY)
    F9 = h[find_speed_column(h.columns, "F_s", 9.0)].to_numpy(dtype=float)
    c = _first_cycle(h, F9 < 0)
    return ClaimCheck(f"min F_s(9) = {np.nanmin(F9):.3f}" + ("" if c is None else f"; negative from cycle {c}"),
                      "reproduced" if c is None else "not", "F_s(U=9) over all cycles")


@_claim("fig07_stopped_cycle_11", "fig07", AIRFOIL_HISTORY,
        no_evidence="true by construction: max_cycles = 11 (tailoring.airfoil.settings) is the paper's own "
                    "count, so a run misses it only by stopping early, which the other history claims see")
def fig07_stopped_cycle_11(data, context) -> ClaimCheck:
    """The procedure stops after cycle 11. Reproduced if the last cycle is 11 (the project's
    max_cycles setting may decide this; see the explanation)."""
    h = _history(data, AIRFOIL_HISTORY)
    last = int(h["cycle"].iloc[-1])
    verdict = "reproduced" if last == 11 else "qualitatively"
    return ClaimCheck(f"last cycle {last}", verdict, "largest cycle number", discrepancy(verdict, abs(last - 11)))


@_claim("fig07_final_a_e", "fig07", AIRFOIL_HISTORY)
def fig07_final_a_e(data, context) -> ClaimCheck:
    """The final shear centre is a_e = -0.189. Reproduced within 0.02; qualitatively if it
    moved aft of -0.4 at all."""
    h = _history(data, AIRFOIL_HISTORY)
    a = float(h[_column(h, "a_e")].iloc[-1])
    verdict = "reproduced" if abs(a + 0.189) <= 0.02 else "qualitatively" if a > -0.4 else "not"
    return ClaimCheck(f"final a_e = {a:.3f}", verdict, "a_e of the last row", discrepancy(verdict, abs(a + 0.189) / 0.02))


@_claim("fig07_final_udes", "fig07", AIRFOIL_HISTORY)
def fig07_final_udes(data, context) -> ClaimCheck:
    """The final U_des is virtually its initial value. Reproduced within 0.1; qualitatively
    within 0.5."""
    h = _history(data, AIRFOIL_HISTORY)
    u = _column(h, "U_des")
    d = float(h[u].iloc[-1] - h[u].iloc[0])
    verdict = "reproduced" if abs(d) <= 0.1 else "qualitatively" if abs(d) <= 0.5 else "not"
    return ClaimCheck(f"final U_des = {h[u].iloc[-1]:.3f} (initial {h[u].iloc[0]:.3f})", verdict,
                      "U_des first and last rows", discrepancy(verdict, abs(d) / 0.1))


@_claim("fig09_final_two_flutter_modes", "fig09", AIRFOIL_HISTORY)
def fig09_final_two_flutter_modes(data, context) -> ClaimCheck:
    """The final airfoil design is limited by flutter in two different modes. From the last
    row's closed-loop crossings: reproduced if its first instability is flutter and there are
    at least two flutter onsets; qualitatively if limited by flutter alone; not if divergence."""
    h = _history(data, AIRFOIL_HISTORY)
    cross = parse_crossings(h["crossings"].iloc[-1]) if "crossings" in h else []
    onsets = [c for c in cross if c[1] == "onset"]
    if not onsets:
        return ClaimCheck("no closed-loop instability in range", "not", "crossings of the last row")
    first = min(onsets, key=lambda c: c[2])
    n_flutter = sum(1 for c in onsets if c[0] == "flutter")
    value = f"first instability {first[0]} at {first[2]:.2f}; {n_flutter} flutter onset(s)"
    verdict = ("reproduced" if first[0] == "flutter" and n_flutter >= 2 else
               "qualitatively" if first[0] == "flutter" else "not")
    return ClaimCheck(value, verdict, "crossings of the last row")


# --------------------------------------------------------------------------------------------
# Figs. 10-13: aircraft tailoring history
# --------------------------------------------------------------------------------------------


@_claim("fig10_initial_objective", "fig10", AIRCRAFT_HISTORY, initial_cycle_only=True)
def fig10_initial_objective(data, context) -> ClaimCheck:
    """The initial design is unstable at 4 and 5 (first objective 4). Reproduced if cycle 0's
    objective is 4 and F_s(5) > 0."""
    h = _history(data, AIRCRAFT_HISTORY)
    U0 = float(h["objective_U [-]"].iloc[0])
    F5 = float(h[find_speed_column(h.columns, "F_s", 5.0)].iloc[0])
    verdict = "reproduced" if U0 == 4 and F5 > 0 else "qualitatively" if U0 <= 5 else "not"
    return ClaimCheck(f"first objective U = {_f(U0, 0)}; F_s(5) = {F5:.3f}", verdict, "cycle 0",
                      discrepancy(verdict, _speed_steps(U0, 4.0)))


@_claim("fig10_stable_6_by_cycle_12", "fig10", AIRCRAFT_HISTORY)
def fig10_stable_6_by_cycle_12(data, context) -> ClaimCheck:
    """Stable up to 6 at cycle 12. Reproduced if the first cycle with an objective above 6 is
    12; qualitatively if the run reached it at another cycle; not if never or already at
    cycle 0."""
    c, text = _reached(_history(data, AIRCRAFT_HISTORY), 6)
    return _by_cycle_check(c, 12, text, "first cycle with objective_U > 6")


@_claim("fig10_stable_7_by_cycle_16", "fig10", AIRCRAFT_HISTORY)
def fig10_stable_7_by_cycle_16(data, context) -> ClaimCheck:
    """Stable up to 7 by cycle 16. As above with 7 and 16."""
    c, text = _reached(_history(data, AIRCRAFT_HISTORY), 7)
    return _by_cycle_check(c, 16, text, "first cycle with objective_U > 7")


@_claim("fig10_stopped_cycle_19", "fig10", AIRCRAFT_HISTORY,
        no_evidence="true by construction: max_cycles = 19 (tailoring.aircraft.settings) is the paper's own "
                    "count, so a run misses it only by stopping early, which the other history claims see")
def fig10_stopped_cycle_19(data, context) -> ClaimCheck:
    """No further progress; stopped at cycle 19. Reproduced if the last cycle is 19."""
    h = _history(data, AIRCRAFT_HISTORY)
    last = int(h["cycle"].iloc[-1])
    verdict = "reproduced" if last == 19 else "qualitatively"
    return ClaimCheck(f"last cycle {last}", verdict, "largest cycle number", discrepancy(verdict, abs(last - 19)))


@_claim("fig11_q_theta_more_effective", "fig11", AIRCRAFT_HISTORY)
def fig11_q_theta_more_effective(data, context) -> ClaimCheck:
    """The structure-only cycles 8-9 raise |dF_s4/dQ_theta| and |dF_s5/dQ_theta|. Compared:
    rows 7 (before) and 9 (after); reproduced if both grow, qualitatively if one does."""
    h = _history(data, AIRCRAFT_HISTORY).set_index("cycle")
    if not {7, 9} <= set(h.index):
        return ClaimCheck("history shorter than 9 cycles", "not", "rows 7 and 9")
    grew, parts = 0, []
    for U in (4.0, 5.0):
        col = find_speed_column(h.columns, "dF_s", U, "Q_theta")
        before, after = abs(float(h.loc[7, col])), abs(float(h.loc[9, col]))
        grew += after > before
        parts.append(f"|dF_s({U:g})/dQ_theta| {before:.3g} -> {after:.3g}")
    return ClaimCheck("; ".join(parts), "reproduced" if grew == 2 else "qualitatively" if grew else "not",
                      "rows cycle 7 and 9")


@_claim("fig12_modified_structure", "fig12", AIRCRAFT_HISTORY)
def fig12_modified_structure(data, context) -> ClaimCheck:
    """The modified structure has x_bar near 4.5 and a_e near -0.5. Reproduced within 0.1 in
    x_bar and 0.03 in a_e; qualitatively if both moved that way from (5.0, -0.4)."""
    h = _history(data, AIRCRAFT_HISTORY)
    x = float(h[_column(h, "x_bar")].iloc[-1])
    a = float(h[_column(h, "a_e")].iloc[-1])
    x0 = float(h[_column(h, "x_bar")].iloc[0])
    a0 = float(h[_column(h, "a_e")].iloc[0])
    verdict = ("reproduced" if abs(x - 4.5) <= 0.1 and abs(a + 0.5) <= 0.03 else
               "qualitatively" if x < x0 and a < a0 else "not")
    return ClaimCheck(f"final x_bar = {x:.3f}, a_e = {a:.3f}", verdict, "last row",
                      discrepancy(verdict, max(abs(x - 4.5) / 0.1, abs(a + 0.5) / 0.03)))


def _first_oscillatory_onset(poles: pd.DataFrame, omega_h: float) -> float:
    """Lowest airspeed at which an oscillatory open-loop pole (any mode above 0.05 omega_h)
    crosses into the right half plane, interpolated linearly between the grid speeds (inf if
    none in the range)."""
    oscillatory = poles[poles["imag [1/s]"] > 0.05 * omega_h]
    sigma = oscillatory.groupby("U [-]")["real [1/s]"].max().sort_index()
    U, s = sigma.index.to_numpy(dtype=float), sigma.to_numpy(dtype=float)
    above = np.flatnonzero(s > 0)
    if above.size == 0:
        return math.inf
    i = int(above[0])
    if i == 0:
        return float(U[0])
    return float(U[i - 1] + (U[i] - U[i - 1]) * (-s[i - 1]) / (s[i] - s[i - 1]))


@_claim("fig12_open_loop_flutter_lowered", "fig12", "fig04_poles_zeros", "fig12_poles_zeros")
def fig12_open_loop_flutter_lowered(data, context) -> ClaimCheck:
    """The structural changes lower the aircraft's open-loop flutter speed. First oscillatory
    pole crossing of the modified structure (Fig. 12 data) against the initial one (Fig. 4
    data), on the poles' speed grid: reproduced if lower by more than 0.05; qualitatively if
    within 0.05 (unchanged); not if higher."""
    omega_h = _omega_h(context)
    poles = {name: data[name][data[name]["kind"] == "pole"] for name in ("fig04_poles_zeros", "fig12_poles_zeros")}
    before = _first_oscillatory_onset(poles["fig04_poles_zeros"], omega_h)
    after = _first_oscillatory_onset(poles["fig12_poles_zeros"], omega_h)
    change = after - before
    verdict = "reproduced" if change < -0.05 else "qualitatively" if abs(change) <= 0.05 else "not"
    return ClaimCheck(f"open-loop flutter U: initial {_f(before)}, modified {_f(after)}", verdict,
                      "first speed where an oscillatory open-loop pole has positive real part, interpolated on the grid")


@_claim("fig12_zeros_separated", "fig12", "fig04_poles_zeros", "fig12_poles_zeros")
def fig12_zeros_separated(data, context) -> ClaimCheck:
    """The structural changes move the zeros away from the flutter poles (better
    controllability). At the grid speed nearest 6, the distance from the elastic flutter pole to
    each channel's nearest zero, initial (Fig. 4) against modified (Fig. 12): reproduced if it
    grows for every channel; qualitatively if for some."""
    omega_h = _omega_h(context)
    distances = {}
    for name in ("fig04_poles_zeros", "fig12_poles_zeros"):
        at = _at(data[name], "U [-]", 6.0)
        pole = _elastic_pole(at[at["kind"] == "pole"], omega_h)
        zeros = at[at["kind"] == "zero"]
        distances[name] = {c: _nearest_zero(zeros, c, pole)[1] / omega_h for c in ("theta", "h", "alpha_e")}
    before, after = distances["fig04_poles_zeros"], distances["fig12_poles_zeros"]
    grew = [c for c in before if after[c] > before[c]]
    verdict = "reproduced" if len(grew) == len(before) else "qualitatively" if grew else "not"
    value = "nearest zero to the elastic pole at U = 6 / omega_h, initial -> modified: " + ", ".join(
        f"{c} {before[c]:.3f} -> {after[c]:.3f}" for c in before)
    return ClaimCheck(value, verdict, "distance from the elastic flutter pole to each channel's nearest zero")


@_claim("fig13_final_flutter_7_04", "fig13", AIRCRAFT_HISTORY)
def fig13_final_flutter_7_04(data, context) -> ClaimCheck:
    """The final aircraft design flutters at U = 7.04. The last row's first flutter onset
    that is not followed by a recovery: reproduced within 0.1; qualitatively within 0.5."""
    h = _history(data, AIRCRAFT_HISTORY)
    cross = parse_crossings(h["crossings"].iloc[-1]) if "crossings" in h else []
    flutter = [c for c in cross if c[0] == "flutter"]
    lasting = [c[2] for i, c in enumerate(flutter) if c[1] == "onset"
               and not any(d[1] == "recovery" and d[2] > c[2] for d in flutter[i + 1:])]
    if not lasting:
        return ClaimCheck("no lasting flutter onset in range", "not", "crossings of the last row")
    U = min(lasting)
    verdict = "reproduced" if abs(U - 7.04) <= 0.1 else "qualitatively" if abs(U - 7.04) <= 0.5 else "not"
    return ClaimCheck(f"final flutter onset U = {U:.2f}", verdict, "crossings of the last row",
                      discrepancy(verdict, abs(U - 7.04) / 0.1))


@_claim("fig13_hump_near_5", "fig13", AIRCRAFT_HISTORY)
def fig13_hump_near_5(data, context) -> ClaimCheck:
    """The final design also nearly flutters in a hump mode near U = 5. Reproduced if the last
    row has a flutter onset-recovery pair with onset in [4.5, 5.5], or its sigma_max(U=5) is
    within 1 1/s of zero (a nearly critical mode); not otherwise."""
    h = _history(data, AIRCRAFT_HISTORY)
    cross = parse_crossings(h["crossings"].iloc[-1]) if "crossings" in h else []
    humps = [c[2] for i, c in enumerate(cross) if c[0] == "flutter" and c[1] == "onset" and 4.5 <= c[2] <= 5.5
             and any(d[0] == "flutter" and d[1] == "recovery" for d in cross[i + 1:])]
    sigma5 = float(h[find_speed_column(h.columns, "sigma_max", 5.0)].iloc[-1])
    value = (f"hump onset at {humps[0]:.2f}; " if humps else "no hump crossing in [4.5, 5.5]; ") + \
        f"sigma_max(5) = {sigma5:.3f} 1/s"
    return ClaimCheck(value, "reproduced" if humps or -1.0 <= sigma5 <= 0 else "not", "last row")


@_claim("fig13_initial_divergence_4_5", "fig13", AIRCRAFT_HISTORY, initial_cycle_only=True)
def fig13_initial_divergence_4_5(data, context) -> ClaimCheck:
    """The initial design's instabilities at 4 and 5 are divergences introduced by the law.
    From cycle 0's least-damped eigenvalue at U = 4 and 5 (critical_kind, sigma_max): reproduced
    if it is an unstable real root at both speeds; qualitatively at one; not otherwise. A real
    root unstable from low speed counts as much as a divergence onset below 4: the paper
    speaks of the instabilities at those speeds, not of where they begin."""
    h = _history(data, AIRCRAFT_HISTORY)
    diverging, parts = [], []
    for U in (4.0, 5.0):
        sigma = float(h[find_speed_column(h.columns, "sigma_max", U)].iloc[0])
        kind = str(h[find_speed_column(h.columns, "critical_kind", U)].iloc[0])
        kind = kind if kind in ("real", "complex") else "no"   # "" (a failed LQR) reads back as NaN
        diverging.append(kind == "real" and sigma > 0)
        parts.append(f"U = {U:g}: {kind} root, sigma_max {sigma:+.3f} 1/s")
    verdict = "reproduced" if all(diverging) else "qualitatively" if any(diverging) else "not"
    return ClaimCheck("cycle 0: " + "; ".join(parts), verdict, "critical eigenvalue of cycle 0")


# --------------------------------------------------------------------------------------------
# Evaluation
# --------------------------------------------------------------------------------------------


def check_claim(claim_id: str, data: Mapping[str, pd.DataFrame | None], context: Mapping) -> ClaimCheck:
    """Run one registered check.

    Parameters
    ----------
    claim_id : str
        Key of :data:`CLAIMS`.
    data : mapping of str to DataFrame or None
        Tables by table id; a missing or ``None`` entry means the pipeline has not
        produced that table.
    context : mapping
        ``omega_h`` [rad/s] (the airfoil's plunge frequency, for frequency thresholds).

    Returns
    -------
    ClaimCheck
        Verdict ``pending`` (with the missing tables named) if any source is missing.

    Raises
    ------
    KeyError
        For an unknown ``claim_id``.
    ValueError
        If a check cannot read a table it declares (the message names the claim).
    """
    claim = CLAIMS[claim_id]
    missing = [name for name in claim.sources if data.get(name) is None]
    if missing:
        return ClaimCheck("", "pending", "not produced by the pipeline yet: " + ", ".join(missing))
    try:
        return claim.check({name: data[name] for name in claim.sources}, context)
    except (KeyError, IndexError, ValueError, TypeError) as error:
        raise ValueError(f"claim {claim_id}: cannot evaluate from {', '.join(claim.sources)}: {error}") from error


def named_tables(source_file) -> list[str]:
    """The table ids a ``source_file`` cell of ``paper/claims.csv`` names.

    The hand-written table names each source by its file, for the reader; a file's stem (its
    name without the directory and the suffix) is its table id.

    Parameters
    ----------
    source_file : str
        File names separated by ``";"``, e.g. ``"fig03_cost.csv; fig05_cost.csv"``.

    Returns
    -------
    list of str
        The stems, in the cell's order.
    """
    return [PurePosixPath(name.strip()).stem for name in str(source_file).split(";")]


def evaluate_claims(table: pd.DataFrame, data: Mapping[str, pd.DataFrame | None], context: Mapping) -> pd.DataFrame:
    """Fill the project's columns of the claims table.

    Parameters
    ----------
    table : DataFrame
        ``paper/claims.csv``: columns :data:`CLAIM_TABLE_COLUMNS`. Its ``project_value`` and
        ``verdict`` are what was recorded by hand when the explanation was written.
    data : mapping of str to DataFrame or None
        Tables by table id (missing ones give ``pending``).
    context : mapping
        See :func:`check_claim`.

    Returns
    -------
    DataFrame
        Columns :data:`RESULT_COLUMNS`, one row per claim in the table's order:
        ``project_value``, ``verdict`` and ``evidence`` computed now; ``recorded_project_value``
        and ``recorded_verdict`` as written in the table; ``verdict_changed`` True where the
        computed verdict differs from the recorded one (the explanation then needs a look);
        ``no_evidence`` why the claim is left out of scores (:attr:`Claim.no_evidence`), or empty.

    Raises
    ------
    ValueError
        If the table lacks a column, repeats an id, names an unregistered id, or its
        ``source_file`` (the files, ``"; "``-separated, whose stems are the tables the check
        reads, :func:`named_tables`) or ``figure`` disagree with the registered check.
    """
    absent = [c for c in CLAIM_TABLE_COLUMNS if c not in table.columns]
    if absent:
        raise ValueError(f"claims table lacks column(s) {absent}; expected {list(CLAIM_TABLE_COLUMNS)}")
    ids = table["id"].astype(str)
    if ids.duplicated().any():
        raise ValueError(f"claims table repeats id(s) {sorted(set(ids[ids.duplicated()]))}")
    unknown = sorted(set(ids) - set(CLAIMS))
    if unknown:
        raise ValueError(f"claims table names id(s) without a check in aeroservo.claims: {unknown}")
    rows = []
    for record in table.to_dict("records"):
        claim = CLAIMS[str(record["id"])]
        if named_tables(record["source_file"]) != list(claim.sources):
            raise ValueError(f"claim {claim.id}: source_file {record['source_file']!r} but the check reads "
                             f"{'; '.join(claim.sources)!r}")
        if str(record["figure"]) != claim.figure:
            raise ValueError(f"claim {claim.id}: figure {record['figure']!r} but the check is registered for {claim.figure!r}")
        result = check_claim(claim.id, data, context)
        recorded = "" if pd.isna(record["verdict"]) else str(record["verdict"])
        rows.append({
            **{c: record[c] for c in ("id", "figure", "statement", "paper_value", "explanation", "source_file")},
            "project_value": result.project_value,
            "verdict": result.verdict,
            "evidence": result.evidence,
            "recorded_project_value": "" if pd.isna(record["project_value"]) else str(record["project_value"]),
            "recorded_verdict": recorded,
            "verdict_changed": result.verdict != recorded,
            "no_evidence": claim.no_evidence,
        })
    return pd.DataFrame(rows, columns=list(RESULT_COLUMNS))


def score_claims(tables: Mapping[str, pd.DataFrame | None], context: Mapping, ids=None) -> pd.DataFrame:
    """The claims as a score: each check's verdict and discrepancy, from in-memory tables.

    Parameters
    ----------
    tables : mapping of str to DataFrame or None
        Tables by table id (as :func:`aeroservo.evaluation.claim_tables` makes them); a missing
        one makes its claims ``pending``.
    context : mapping
        See :func:`check_claim`.
    ids : iterable of str, optional
        Claims to score, in that order; default every registered claim.

    Returns
    -------
    DataFrame
        Columns :data:`SCORE_COLUMNS`, one row per claim; ``discrepancy [-]`` as in the module
        docstring (0 exactly when reproduced, NaN exactly when pending).

    Raises
    ------
    KeyError
        For an id without a check.
    """
    ids = list(CLAIMS) if ids is None else list(ids)
    unknown = [i for i in ids if i not in CLAIMS]
    if unknown:
        raise KeyError(f"claim id(s) without a check in aeroservo.claims: {unknown}")
    rows = []
    for claim_id in ids:
        result = check_claim(claim_id, tables, context)
        rows.append((claim_id, CLAIMS[claim_id].figure, result.verdict, float(result.discrepancy),
                     result.project_value, result.evidence))
    return pd.DataFrame(rows, columns=list(SCORE_COLUMNS))
