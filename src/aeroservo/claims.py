"""The paper's quantitative statements about its results, checked against the pipeline's data.

Every statement is one declarative record, a :class:`Claim` in :data:`CLAIMS`, and each number
the check uses is written once, in that record:

- ``paper/claims.csv`` holds the paper's side only: ``id, figure, statement, paper_value``, the
  statement and the paper's value in the project's words (:data:`CLAIM_TABLE_COLUMNS`);
- the record holds the check: the tables it reads (``sources``, ids of
  :data:`aeroservo.contracts.TABLE_IDS`; the workflow writes each as a file under
  ``results/data/``), the paper's value as a number, a location or a cycle (``paper``), where on
  the tables the project reads it (``where``), the band within which it counts as
  ``reproduced`` and the one for ``qualitatively`` (``reproduced``, ``qualitative``), the
  function that extracts the project's value from the tables (``extract``, giving a
  :class:`Reading`) and the verdict function that compares it with the bands (``judge``);
- ``paper/claims_recorded.csv`` holds what was written by hand when each gap was explained, in
  prose (:data:`RECORDED_COLUMNS`): the files the check reads, for the reader (their stems must
  be the record's sources), the project's value and verdict then, and the explanation.
  :func:`evaluate_claims` reports a rebuilt verdict that differs from the recorded one.

Most verdicts come from two generic functions, :func:`near` (a number, a location or a cycle
within a tolerance of the paper's) and :func:`parts` (how many parts of a statement hold); the
checks with multi-part evidence have a small verdict function of their own, reading its
numbers from the record as well. A test (``tests/test_scores.py``) ties each record's numbers
to the paper's words in ``paper/claims.csv``.

Verdicts (:data:`VERDICTS`):

``reproduced``
    the statement holds in the project's data within the record's ``reproduced`` band;
``qualitatively``
    the feature or trend is there, but its location or size is outside that band (within the
    ``qualitative`` one);
``not``
    the feature is absent or contradicted;
``pending``
    a table the check needs is not produced by the pipeline (e.g. a configuration that drops
    a product). This is the only verdict a missing table gives.

Each check also gives a *discrepancy* [-], the claim as a score (:func:`score_claims`), on one
scale for every check:

- 0 exactly when the verdict is ``reproduced``;
- where the paper states a number, a location or a cycle: ``2 - 1/r`` with ``r`` the distance
  from the paper's value divided by the record's tolerance for ``reproduced`` (for a cycle or one
  of the run's speeds, by one step), floored at 1. So 1 is a miss at the edge of the tolerance,
  and the value grows with the distance towards 2;
- a miss without a number: 1 for a ``qualitatively`` verdict, 2 for ``not`` (feature absent
  or contradicted), which stays the largest value any check gives;
- NaN only for ``pending``.

All functions are pure: no file is read or written here (the adapter
``workflow/scripts/evaluate_claims.py`` does that), and a check never looks at any table other
than the ones its record declares.

Tailoring histories (tables ``fig07_airfoil_history``, ``fig10_aircraft_history``) are read
with the columns of :func:`aeroservo.tailoring.tailor`: ``cycle``, one column per design
parameter (``a_e``, ``U_des``, ``x_bar``, ``Q_theta``, with or without a unit suffix such as
``" [-]"``), ``objective_U [-]``, ``F_s(U=<u>) [-]``, ``sigma_max(U=<u>) [1/s]``,
``critical_imag(U=<u>) [1/s]``, ``critical_kind(U=<u>)``,
``dF_s(U=<u>)/d<name>`` and ``crossings`` (``"flutter onset 7.0400; ..."``), found and read with
:mod:`aeroservo.contracts`. Row ``cycle = c`` holds the design after ``c`` cycles.
"""
from __future__ import annotations

import math
import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import PurePosixPath
from typing import Any, NamedTuple

import numpy as np
import pandas as pd

from .contracts import check_table_id, closed_loop_table_id, find_speed_column, parse_crossings, unstable_step
from .lqr_status import is_usable_lqr_status
from .ridges import ridge_speed
from .stability import stable_up_to_from

__all__ = [
    "VERDICTS",
    "CLAIM_TABLE_COLUMNS",
    "RECORDED_COLUMNS",
    "RESULT_COLUMNS",
    "QUALITATIVE_MISS",
    "ABSENT",
    "SCORE_COLUMNS",
    "discrepancy",
    "ClaimCheck",
    "Reading",
    "Band",
    "Claim",
    "near",
    "parts",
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
#: Columns of the hand-written table ``paper/claims.csv``: the paper's words and the ids.
CLAIM_TABLE_COLUMNS = ("id", "figure", "statement", "paper_value")
#: Columns of the hand-written table ``paper/claims_recorded.csv``: the project's words, as recorded
#: when each gap was explained (the files the check reads, its value and verdict then, the explanation).
RECORDED_COLUMNS = ("id", "source_file", "project_value", "verdict", "explanation")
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
class Reading:
    """What a record's ``extract`` function read from the tables.

    Attributes
    ----------
    value : object
        What the record's ``judge`` compares with its bands: a number (:func:`near`), a tuple of
        booleans (:func:`parts`) or a mapping for a bespoke verdict; None when the feature is
        not in the data at all (verdict ``not``).
    text : str
        The project's value as reported (``project_value``).
    evidence : str
        How the value was read (``evidence``).
    """

    value: Any
    text: str
    evidence: str


@dataclass(frozen=True)
class Band:
    """An open interval of the project's value, ``lo < value < hi``.

    Attributes
    ----------
    lo, hi : float
        The bounds [the value's unit] (infinite for a one-sided band).
    """

    lo: float = -math.inf
    hi: float = math.inf

    def __contains__(self, value) -> bool:
        return self.lo < value < self.hi


@dataclass(frozen=True)
class Claim:
    """One claim as data: the paper's value, the bands and how the project's value is read.

    Attributes
    ----------
    id : str
        Row id in ``paper/claims.csv``.
    figure : str
        The paper's figure the statement is about (``"fig03"``).
    sources : tuple of str
        Ids of the tables the check reads (each one of :data:`aeroservo.contracts.TABLE_IDS`).
    extract : callable
        ``extract(claim, data, context) -> Reading``: the project's value from the tables;
        ``data`` maps each source id to its table, ``context`` is :func:`claim_context`.
    judge : callable
        ``judge(claim, reading) -> ClaimCheck``: the verdict and the discrepancy from the
        reading and the record's bands (:func:`near`, :func:`parts` or a bespoke one).
    paper : object
        The paper's value, as the paper states it: a number, a cycle, a location (mapping of
        coordinate to value) or directions (mapping of parameter to ``"up"``/``"down"``); None
        for a feature the paper states without a number. Every number here is in the paper's
        words (``paper/claims.csv``; a test checks).
    reproduced : object
        The band for ``reproduced``: a tolerance [the value's unit] around ``paper`` (a mapping
        of them for a location), or the bespoke threshold(s) its ``judge`` documents.
    qualitative : object
        The band for ``qualitatively``: a tolerance, a :class:`Band` of the value, a count of
        parts (:func:`parts`), or None (never qualitatively).
    step : float, optional
        For a discrete value (a cycle, one of the tailoring run's speeds): ``reproduced`` only
        exactly at ``paper``, and the discrepancy counts steps of this size [the value's unit].
    where : mapping
        Where on the tables the project reads the statement, beyond what the paper states: its
        windows, speeds and channels (e.g. ``{"U": 7.0}``, the first objective speed).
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
    extract: Callable[..., Reading]
    judge: Callable[..., ClaimCheck]
    paper: Any = None
    reproduced: Any = None
    qualitative: Any = None
    step: float | None = None
    where: Mapping = field(default_factory=dict)
    initial_cycle_only: bool = False
    no_evidence: str = ""

    def __post_init__(self):
        object.__setattr__(self, "sources", tuple(map(check_table_id, self.sources)))

    def check(self, data: Mapping[str, pd.DataFrame], context: Mapping) -> ClaimCheck:
        """The project's side of the claim: :attr:`judge` of :attr:`extract`.

        Parameters
        ----------
        data : mapping of str to DataFrame
            The tables of :attr:`sources`, by table id.
        context : mapping
            :func:`claim_context`.

        Returns
        -------
        ClaimCheck
        """
        return self.judge(self, self.extract(self, data, context))


def _qualitatively(band, value, distance) -> bool:
    if band is None:
        return False
    if isinstance(band, Band):
        return value in band
    return distance <= band


def near(claim: Claim, reading: Reading) -> ClaimCheck:
    """Verdict of a number, or a cycle, against the paper's (``claim.paper``).

    ``reproduced`` when the distance from the paper's value is within ``claim.reproduced`` (for
    a discrete value, ``claim.step`` set: exactly the paper's); ``qualitatively`` when the
    distance is within ``claim.qualitative`` (a tolerance) or the value lies in it (a
    :class:`Band`); ``not`` otherwise, and when there is no value (``reading.value`` None).
    The discrepancy's ratio is the distance over the tolerance (or the step).

    Parameters
    ----------
    claim : Claim
        The record.
    reading : Reading
        ``value`` a number in the unit of ``claim.paper``, or None.

    Returns
    -------
    ClaimCheck
    """
    value = reading.value
    if value is None:
        return ClaimCheck(reading.text, "not", reading.evidence)
    distance = abs(value - claim.paper)
    if claim.step is not None:
        verdict, ratio = ("reproduced" if value == claim.paper else None), distance / claim.step
    else:
        verdict, ratio = ("reproduced" if distance <= claim.reproduced else None), distance / claim.reproduced
    verdict = verdict or ("qualitatively" if _qualitatively(claim.qualitative, value, distance) else "not")
    return ClaimCheck(reading.text, verdict, reading.evidence, discrepancy(verdict, ratio))


def parts(claim: Claim, reading: Reading) -> ClaimCheck:
    """Verdict of a statement in parts: which of them hold in the data.

    ``reproduced`` when every part holds; ``qualitatively`` when at least ``claim.qualitative``
    of them do (None: never); ``not`` otherwise, and when there is nothing to compare
    (``reading.value`` None). The discrepancy is that of the verdict alone.

    Parameters
    ----------
    claim : Claim
        The record.
    reading : Reading
        ``value`` a tuple of booleans, one per part (the extractor decides each from the
        record's numbers), or None.

    Returns
    -------
    ClaimCheck
    """
    if reading.value is None:
        return ClaimCheck(reading.text, "not", reading.evidence)
    held = sum(bool(part) for part in reading.value)
    verdict = ("reproduced" if held == len(reading.value) else
               "qualitatively" if claim.qualitative is not None and held >= claim.qualitative else "not")
    return ClaimCheck(reading.text, verdict, reading.evidence)


def _catalogue(*claims: Claim) -> dict[str, Claim]:
    catalogue = {}
    for claim in claims:
        if claim.id in catalogue:
            raise ValueError(f"claim id {claim.id!r} appears twice")
        catalogue[claim.id] = claim
    return catalogue


def scored_claims(ids=None) -> tuple[str, ...]:
    """The claims that carry evidence (:attr:`Claim.no_evidence` empty), in catalogue order.

    Parameters
    ----------
    ids : iterable of str, optional
        Restrict to these claim ids; default every claim.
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
        In catalogue order (:data:`CLAIMS`).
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
#: Frequencies above this multiple of omega_h make a pole oscillatory (Fig. 12's open-loop flutter).
OSCILLATORY_MIN = 0.05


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


def _body_freedom_counts(claim, data, context) -> Reading:
    """Per tail ratio, the a_e with a body-freedom flutter onset (below ``BODY_FREEDOM_MAX``
    omega_h in (0, U_max]); ``value`` the counts, smallest tail first, and the number of a_e."""
    crossings = data["fig02_crossings"]
    omega_h = _omega_h(context)
    flutter = crossings[(crossings["kind"] == "flutter") & (crossings["direction"] == "onset")]
    low = flutter[flutter["frequency [rad/s]"] < BODY_FREEDOM_MAX * omega_h]
    ratios = sorted(crossings["tail_ratio [-]"].unique())
    total = int(crossings["a_e [-]"].nunique())
    counts = [int(low[low["tail_ratio [-]"] == r]["a_e [-]"].nunique()) for r in ratios]
    value = ", ".join(f"{r:g}: {c}" for r, c in zip(ratios, counts)) + f" (of {total} a_e)"
    return Reading({"counts": counts, "total": total}, f"a_e with body-freedom flutter per b_t/b: {value}",
                   f"flutter onsets below {BODY_FREEDOM_MAX} omega_h in (0, U_max], counted per tail ratio")


def _suppressed(claim, reading) -> ClaimCheck:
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


def _largest_tail_vs_airfoil(claim, data, context) -> Reading:
    """At the largest tail, the first elastic flutter onset per a_e against the open-loop
    airfoil's flutter speed, where the airfoil is flutter-critical (its flutter below its
    divergence); ``value`` the relative differences and whether body-freedom flutter is left.
    The divergence speeds (raised by the tail's restoring moment) are reported."""
    crossings, boundaries = data["fig02_crossings"], data["fig02_boundaries"]
    airfoil = data[AIRFOIL_OPEN].set_index("a_e [-]")
    omega_h, tolerance = _omega_h(context), claim.reproduced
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
            f"({_f(both.loc[worst, 'aircraft'])} vs {_f(both.loc[worst, 'airfoil'])}); body-freedom flutter "
            f"{'left' if has_bff else 'gone'}; divergence {100 * (ratio.min() - 1):.1f} .. "
            f"{100 * (ratio.max() - 1):.1f} % above the airfoil's")
    return Reading({"relative": rel, "body_freedom_left": has_bff}, text,
                   "first elastic flutter onset per a_e at the largest tail vs the open-loop airfoil")


def _all_close(claim, reading) -> ClaimCheck:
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


def _divergence_falls_aft(claim, data, context) -> Reading:
    """Per tail size with at least two finite divergence speeds, whether the divergence speed
    falls strictly as a_e increases (one part each)."""
    b = data["fig02_boundaries"]
    text, falling = [], []
    for ratio, rows in b.groupby("tail_ratio [-]"):
        finite = rows[np.isfinite(rows["U_divergence [-]"])].sort_values("a_e [-]")
        if len(finite) < 2:
            continue
        falling.append(bool(np.all(np.diff(finite["U_divergence [-]"].to_numpy()) < 0)))
        text.append(f"{ratio:g}: {_f(finite['U_divergence [-]'].iloc[0])} at {finite['a_e [-]'].iloc[0]:g} -> "
                    f"{_f(finite['U_divergence [-]'].iloc[-1])} at {finite['a_e [-]'].iloc[-1]:g}")
    if not text:
        return Reading(None, "no divergence in range", "no tail size with two finite divergence speeds")
    no_tail = b[b["tail_ratio [-]"] == b["tail_ratio [-]"].min()]
    note = "" if np.isfinite(no_tail["U_divergence [-]"]).any() else "; without a tail no divergence at all"
    return Reading(tuple(falling), "U_divergence by b_t/b: " + "; ".join(text) + note,
                   "finite divergence speeds strictly decreasing in a_e for every tail size")


# --------------------------------------------------------------------------------------------
# Fig. 3 and Fig. 5: LQR cost maps
# --------------------------------------------------------------------------------------------


def _cost_peak(claim, data, context) -> Reading:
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


def _peak_near(claim, reading) -> ClaimCheck:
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


def _ridge_speeds(claim, data, context) -> Reading:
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
    show = ", ".join(f"{a:g}: {_f(speeds[a])}" for a in list(speeds)[:: max(1, len(speeds) // 5)])
    low, high = (_f(finite.min()), _f(finite.max())) if finite.size else ("none", "none")
    text = f"ridge U_des {low} .. {high} over a_e {a_lo:g} .. {a_hi:g} ({show})"
    band = claim.paper["U_des"]
    return Reading({"speeds": values, "prominent": prominent}, text,
                   f"highest interior local maximum of J along U_des in [{U_lo:g}, {U_hi:g}] per a_e; "
                   f"band [{band[0]:g}, {band[1]:g}]")


def _ridge_in_band(claim, reading) -> ClaimCheck:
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


def _second_region(claim, data, context) -> Reading:
    """The largest J with U_des at or above ``claim.where["U_des"]`` and the open-loop
    divergence speed at its a_e."""
    U_from = claim.where["U_des"]
    p = _cost_pivot(data["fig05_cost"]).loc[U_from:]
    i, j = np.unravel_index(np.nanargmax(p.to_numpy()), p.shape)
    a, U, J = float(p.columns[j]), float(p.index[i]), float(p.to_numpy()[i, j])
    U_div = float(data["fig05_open_loop_boundaries"].set_index("a_e [-]").loc[a, "U_divergence [-]"])
    return Reading({"a_e": a, "U_des": U, "U_divergence": U_div},
                   f"highest J above U_des {U_from:g}: {J:.3g} at (a_e, U_des) = ({a:.2f}, {U:.2f}); open-loop "
                   f"divergence there {_f(U_div)}",
                   f"location of the largest J with U_des >= {U_from:g} vs the open-loop divergence speed")


def _beyond_divergence(claim, reading) -> ClaimCheck:
    """Reproduced if the region lies beyond the open-loop divergence speed and aft of
    ``claim.reproduced["a_e above"]`` (the aircraft's ridge spans -0.6 .. 0); qualitatively if
    only beyond the divergence speed."""
    v = reading.value
    beyond = v["U_des"] > v["U_divergence"]
    verdict = ("reproduced" if beyond and v["a_e"] > claim.reproduced["a_e above"] else
               "qualitatively" if beyond else "not")
    return ClaimCheck(reading.text, verdict, reading.evidence)


def _cost_at(claim, data, context) -> Reading:
    """J at the grid point nearest ``claim.paper`` (a_e, U_des), and the map's median."""
    p = _cost_pivot(data["fig05_cost"])
    U = _nearest_value(p.index, claim.paper["U_des"])
    a = _nearest_value(p.columns, claim.paper["a_e"])
    J, median = float(p.loc[U, a]), float(np.nanmedian(p.to_numpy()))
    return Reading({"J": J, "median": median}, f"J({a:g}, {U:.2f}) = {J:.3f}; map median {median:.3f}",
                   f"J at the grid point nearest ({claim.paper['a_e']:g}, {claim.paper['U_des']:g}) vs the median")


def _row_maximum(claim, data, context) -> Reading:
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


def _low_cost(claim, reading) -> ClaimCheck:
    """Reproduced if J is below ``claim.reproduced`` times the map's median; qualitatively if
    below the percentile of ``claim.qualitative`` (when given); the ratio is J over that
    multiple of the median."""
    v = reading.value
    bound = claim.reproduced * v["median"]
    verdict = ("reproduced" if v["J"] < bound else
               "qualitatively" if claim.qualitative is not None and v["J"] < v["percentile"] else "not")
    return ClaimCheck(reading.text, verdict, reading.evidence, discrepancy(verdict, v["J"] / bound))


# --------------------------------------------------------------------------------------------
# Fig. 4: aircraft poles and zeros at a_e = -0.4
# --------------------------------------------------------------------------------------------


def _zeros_at_elastic_pole(claim, data, context) -> Reading:
    """At the grid speed nearest ``claim.paper["U"]``, the distance from the elastic pole
    (upper half plane, 0.8-3 omega_h, largest real part) to the nearest zero of each channel of
    ``claim.where["channels"]`` present, in omega_h."""
    d = data["fig04_poles_zeros"]
    omega_h = _omega_h(context)
    at = _at(d, "U [-]", claim.paper["U"])
    U = float(at["U [-]"].iloc[0])
    pole = _elastic_pole(at[at["kind"] == "pole"], omega_h)
    zeros = at[at["kind"] == "zero"]
    channels = [c for c in claim.where["channels"] if c in set(zeros["channel"])]
    distances = {c: _nearest_zero(zeros, c, pole)[1] / omega_h for c in channels}
    return Reading(distances, (f"at U = {U:g}, elastic pole {pole.real:.2f}{pole.imag:+.2f}j 1/s; nearest zero / "
                               "omega_h: " + ", ".join(f"{c} {distances[c]:.3f}" for c in channels)),
                   "distance from the elastic flutter pole to each channel's nearest zero")


def _every_channel_near(claim, reading) -> ClaimCheck:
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


def _zeros_at_body_freedom_pole(claim, data, context) -> Reading:
    """Over the speeds where the body-freedom pole is unstable, the smallest distance from it to
    each channel's nearest zero (channels ``claim.where["channels"]``), relative to the pole's
    magnitude, and the speed where it is reached."""
    d = data["fig04_poles_zeros"]
    omega_h = _omega_h(context)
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


def _channels_near(claim, reading) -> ClaimCheck:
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
# Fig. 6: airfoil closed loop with the law designed at U_des = 6
# --------------------------------------------------------------------------------------------

#: The design speed of the laws of Fig. 6 [-], and those of the laws the paper discusses beside it.
FIG06_U_DES = 6.0
FIG06_OTHER_U_DES = (5.5, 6.5)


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
    """Open- and closed-loop (``FIG06_U_DES``) stable speeds counted from ``envelope_from`` and
    their gain, per a_e: the Fig. 6 checks' one reading of "stable up to" (paper/model.md §16.20)."""
    U_low = _envelope_from(context)
    o, c = data[AIRFOIL_OPEN], data[_airfoil_closed(FIG06_U_DES)]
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


ENVELOPE_SOURCES = (AIRFOIL_OPEN, AIRFOIL_OPEN_CROSSINGS, _airfoil_closed(FIG06_U_DES),
                    closed_loop_table_id(FIG06_U_DES, "crossings"))


def _envelope_runs(claim, data, context) -> Reading:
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
            f"{m['a_e [-]'].iloc[best]:g} ({_f(m['open'].iloc[best])} -> {_f(m['closed'].iloc[best])})")
    return Reading(max(n for _, _, n in runs), text, basis)


def _long_enough(claim, reading) -> ClaimCheck:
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
    zero = _at(m, "a_e [-]", a_e).iloc[0]
    below_near = near_[near_["U_divergence [-]_cl"] < near_["U_divergence [-]_ol"]]["a_e [-]"].to_numpy()
    below_all = m[m["U_divergence [-]_cl"] < m["U_divergence [-]_ol"]]["a_e [-]"].to_numpy()
    return zero, below_near, below_all


def _divergence_below_open_loop(claim, data, context) -> Reading:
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
        return Reading(value, f"at a_e = {at['a_e']:g}: closed loop {_f(cl)}, open loop {_f(ol)}; {where}",
                       f"first divergence onsets, fig06 closed loop (U_des = {at['U_des'][0]:g}) vs open loop")
    text = "; ".join(f"U_des {U_des}: at a_e = {at['a_e']:g} closed {_f(cl)} vs open {_f(ol)}"
                     + (f", below open loop at a_e {below.min():.2f} .. {below.max():.2f}" if below.size
                        else ", never below open loop") for U_des, (cl, ol, below) in zip(at["U_des"], texts))
    return Reading(value, text, "first divergence onsets, closed loop vs open loop")


def _below_open_loop(claim, reading) -> ClaimCheck:
    """Reproduced if the closed loop diverges below the open loop at the paper's a_e for every
    design speed; qualitatively if it does within ``claim.qualitative`` of it for any, or (with
    several design speeds) somewhere for all of them; not otherwise."""
    laws = reading.value
    anywhere = len(laws) > 1 and all(law["anywhere"] for law in laws)
    verdict = ("reproduced" if all(law["at"] for law in laws) else
               "qualitatively" if any(law["near"] for law in laws) or anywhere else "not")
    return ClaimCheck(reading.text, verdict, reading.evidence)


def _unstable_at_design_speed(claim, data, context) -> Reading:
    """Unstable eigenvalues just below ``claim.paper["U"]`` per a_e, counted from
    unstable_at_start and the crossings (a_e where the synthesis failed are reported apart);
    one part: none unstable."""
    U = claim.paper["U"]
    b = data[_airfoil_closed(U)]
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


def _forward_gain(claim, data, context) -> Reading:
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


def _little_gain(claim, reading) -> ClaimCheck:
    """Reproduced if no forward position gains ``claim.reproduced`` or more; qualitatively if
    that holds for the most forward positions only; the ratio is the largest forward gain over
    that bound."""
    v, bound = reading.value, claim.reproduced
    verdict = "reproduced" if v["forward"] < bound else "qualitatively" if v["most forward"] < bound else "not"
    return ClaimCheck(reading.text, verdict, reading.evidence, discrepancy(verdict, v["forward"] / bound))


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


def _elastic_pole_real_parts(claim, data, context) -> Reading:
    """The elastic pole's real part at ``claim.where["U"]`` for the structures nearest
    ``claim.where["from a_e"]`` (before) and ``claim.paper["a_e"]`` (after)."""
    omega_h, U = _omega_h(context), claim.where["U"]
    (p4, _, _, a4), (p2, _, _, a2) = (_airfoil_pz(data, a_e, U, omega_h)
                                      for a_e in (claim.where["from a_e"], claim.paper["a_e"]))
    return Reading((p4.real, p2.real), f"elastic pole real part at U = {U:g}: {p4.real:+.2f} 1/s (a_e = {a4:.3g}), "
                                       f"{p2.real:+.2f} 1/s (a_e = {a2:.3g})",
                   "upper-half-plane elastic pole with the largest real part")


def _stabilised(claim, reading) -> ClaimCheck:
    """Reproduced if the mode is unstable before and stable after; qualitatively if its real
    part decreased at all."""
    before, after = reading.value
    verdict = "reproduced" if before > 0 > after else "qualitatively" if after < before else "not"
    return ClaimCheck(reading.text, verdict, reading.evidence)


def _alpha_zero_moved(claim, data, context) -> Reading:
    """At ``claim.where["U"]``, the alpha_e zero nearest the elastic pole for the structures
    nearest ``claim.where["from a_e"]`` and ``claim.paper["a_e"]``; parts: at least
    ``claim.reproduced["x farther"]`` times farther from the pole after, and at least
    ``claim.reproduced["left"]`` omega_h further left."""
    omega_h, U = _omega_h(context), claim.where["U"]
    (_, z4, d4, a4), (_, z2, d2, a2) = (_airfoil_pz(data, a_e, U, omega_h)
                                        for a_e in (claim.where["from a_e"], claim.paper["a_e"]))
    farther = d2 >= claim.reproduced["x farther"] * d4
    left = (z4.real - z2.real) >= claim.reproduced["left"] * omega_h
    text = (f"at U = {U:g}, alpha_e zero nearest the flutter pole: {z4.real:.2f}{z4.imag:+.2f}j (distance "
            f"{d4 / omega_h:.3f} omega_h) at a_e = {a4:.3g}; {z2.real:.2f}{z2.imag:+.2f}j ({d2 / omega_h:.3f} omega_h) "
            f"at {a2:.3g}")
    return Reading((farther, left), text, "alpha_e channel zeros vs the elastic pole")


# --------------------------------------------------------------------------------------------
# Figs. 7 and 9-13: the tailoring histories
# --------------------------------------------------------------------------------------------


def _initial_objective(claim, data, context) -> Reading:
    """Cycle 0's objective speed of the claim's history."""
    h = _history(data, claim.sources[0])
    U0 = float(h["objective_U [-]"].iloc[0])
    return Reading(U0, f"first objective U = {_f(U0, 0)}", "objective_U [-] of cycle 0")


def _initial_objective_and_index(claim, data, context) -> Reading:
    """Cycle 0's objective speed and its stability index at ``claim.where["F_s at"]``."""
    h = _history(data, claim.sources[0])
    U0, U = float(h["objective_U [-]"].iloc[0]), claim.where["F_s at"]
    F = float(h[find_speed_column(h.columns, "F_s", U)].iloc[0])
    return Reading({"objective": U0, "F_s": F}, f"first objective U = {_f(U0, 0)}; F_s({U:g}) = {F:.3f}", "cycle 0")


def _unstable_first(claim, reading) -> ClaimCheck:
    """Reproduced if the first objective is the paper's and the index there is positive
    (unstable); qualitatively if the first objective is at most ``claim.qualitative``; the
    ratio counts the run's speed steps to the paper's."""
    U0, F = reading.value["objective"], reading.value["F_s"]
    verdict = ("reproduced" if U0 == claim.paper and F > 0 else
               "qualitatively" if U0 <= claim.qualitative else "not")
    steps = abs(U0 - claim.paper) / claim.step if math.isfinite(U0) else math.inf
    return ClaimCheck(reading.text, verdict, reading.evidence, discrepancy(verdict, steps))


def _first_step(claim, data, context) -> Reading:
    """The change of each design parameter of ``claim.paper`` in the first cycle; one part per
    parameter: it moves in the paper's direction (``"up"`` or ``"down"``)."""
    h = _history(data, claim.sources[0])
    columns = {name: _column(h, name) for name in claim.paper}
    if len(h) < 2:
        return Reading(None, "no step taken", "history has one row")
    changes = {name: float(h[column].iloc[1] - h[column].iloc[0]) for name, column in columns.items()}
    return Reading(tuple(change > 0 if claim.paper[name] == "up" else change < 0 for name, change in changes.items()),
                   "cycle 1: " + ", ".join(f"delta {name} = {change:+.3f}" for name, change in changes.items()),
                   "rows cycle 0 and 1")


def _stability_lost_again(claim, data, context) -> Reading:
    """The first cycle after which the objective falls back to ``claim.where["U"]`` from above
    and a_e then decreases (a second flutter mode regained by moving the shear centre forward)."""
    h = _history(data, claim.sources[0])
    a, U = _column(h, "a_e"), claim.where["U"]
    obj = h["objective_U [-]"].to_numpy(dtype=float)
    cycles = h["cycle"].to_numpy()
    events = [int(cycles[i]) for i in range(1, len(h))
              if obj[i] <= U < obj[i - 1] and (i + 1 >= len(h) or h[a].iloc[i + 1] < h[a].iloc[i])]
    if not events:
        return Reading(None, f"stability at {U:g} never lost after being reached",
                       f"objective_U falling back to {U:g}")
    return Reading(events[0], f"stability at {U:g} lost at cycle {events[0]}"
                   + (f" (also {events[1:]})" if len(events) > 1 else ""),
                   f"objective_U falling back to {U:g}, then a_e decreasing")


def _first_stable_through(claim, data, context) -> Reading:
    """The first cycle stable through ``claim.where["U"]`` (objective above it), and the cycles
    where that is lost again (:func:`_reached`)."""
    U = claim.where["U"]
    cycle, text = _reached(_history(data, claim.sources[0]), U)
    return Reading(cycle, text, f"first cycle with objective_U > {U:g}")


def _never_stable_at(claim, data, context) -> Reading:
    """The stability index at ``claim.where["U"]`` over all cycles; one part: never negative."""
    h = _history(data, claim.sources[0])
    U = claim.where["U"]
    F = h[find_speed_column(h.columns, "F_s", U)].to_numpy(dtype=float)
    c = _first_cycle(h, F < 0)
    text = f"min F_s({U:g}) = {np.nanmin(F):.3f}" + ("" if c is None else f"; negative from cycle {c}")
    return Reading((c is None,), text, f"F_s(U={U:g}) over all cycles")


def _last_cycle(claim, data, context) -> Reading:
    """The largest cycle number of the claim's history."""
    last = int(_history(data, claim.sources[0])["cycle"].iloc[-1])
    return Reading(last, f"last cycle {last}", "largest cycle number")


def _final_value(claim, data, context) -> Reading:
    """The last row's value of the design parameter ``claim.where["parameter"]``."""
    h = _history(data, claim.sources[0])
    name = claim.where["parameter"]
    value = float(h[_column(h, name)].iloc[-1])
    return Reading(value, f"final {name} = {value:.3f}", f"{name} of the last row")


def _final_change(claim, data, context) -> Reading:
    """The change of ``claim.where["parameter"]`` from the first row to the last."""
    h = _history(data, claim.sources[0])
    name = claim.where["parameter"]
    column = _column(h, name)
    first, last = h[column].iloc[0], h[column].iloc[-1]
    return Reading(float(last - first), f"final {name} = {last:.3f} (initial {first:.3f})",
                   f"{name} first and last rows")


def _last_crossings(h: pd.DataFrame) -> list[tuple[str, str, float]]:
    return parse_crossings(h["crossings"].iloc[-1]) if "crossings" in h else []


def _final_instabilities(claim, data, context) -> Reading:
    """The last row's closed-loop onsets: the kind of the first and the number of flutter onsets."""
    onsets = [c for c in _last_crossings(_history(data, claim.sources[0])) if c[1] == "onset"]
    if not onsets:
        return Reading(None, "no closed-loop instability in range", "crossings of the last row")
    first = min(onsets, key=lambda c: c[2])
    n_flutter = sum(1 for c in onsets if c[0] == "flutter")
    return Reading({"first": first[0], "flutter onsets": n_flutter},
                   f"first instability {first[0]} at {first[2]:.2f}; {n_flutter} flutter onset(s)",
                   "crossings of the last row")


def _flutter_modes(claim, reading) -> ClaimCheck:
    """Reproduced if the first instability is flutter and there are at least
    ``claim.reproduced`` flutter onsets; qualitatively if limited by flutter alone; not if by
    divergence or without any instability."""
    v = reading.value
    if v is None:
        return ClaimCheck(reading.text, "not", reading.evidence)
    verdict = ("reproduced" if v["first"] == "flutter" and v["flutter onsets"] >= claim.reproduced else
               "qualitatively" if v["first"] == "flutter" else "not")
    return ClaimCheck(reading.text, verdict, reading.evidence)


def _sensitivity_grew(claim, data, context) -> Reading:
    """|dF_s(U)/dQ_theta| before and after the cycles ``claim.where["cycles"]`` at each speed of
    ``claim.where["U"]``; one part per speed: it grew."""
    before_cycle, after_cycle = claim.where["cycles"]
    h = _history(data, claim.sources[0]).set_index("cycle")
    if not {before_cycle, after_cycle} <= set(h.index):
        return Reading(None, f"history shorter than {after_cycle} cycles", f"rows {before_cycle} and {after_cycle}")
    grew, text = [], []
    for U in claim.where["U"]:
        col = find_speed_column(h.columns, "dF_s", U, "Q_theta")
        before, after = abs(float(h.loc[before_cycle, col])), abs(float(h.loc[after_cycle, col]))
        grew.append(after > before)
        text.append(f"|dF_s({U:g})/dQ_theta| {before:.3g} -> {after:.3g}")
    return Reading(tuple(grew), "; ".join(text), f"rows cycle {before_cycle} and {after_cycle}")


def _final_structure(claim, data, context) -> Reading:
    """The first and last rows' values of the parameters of ``claim.paper``."""
    h = _history(data, claim.sources[0])
    first = {name: float(h[_column(h, name)].iloc[0]) for name in claim.paper}
    last = {name: float(h[_column(h, name)].iloc[-1]) for name in claim.paper}
    return Reading({"first": first, "last": last},
                   "final " + ", ".join(f"{name} = {value:.3f}" for name, value in last.items()), "last row")


def _moved_to(claim, reading) -> ClaimCheck:
    """Reproduced if every parameter is within its tolerance of the paper's; qualitatively if
    every one moved from its initial value in the direction of ``claim.qualitative`` (``"up"``
    or ``"down"``); the ratio is the largest distance over its tolerance."""
    first, last, paper, tolerance = reading.value["first"], reading.value["last"], claim.paper, claim.reproduced
    moved = [last[n] > first[n] if way == "up" else last[n] < first[n] for n, way in claim.qualitative.items()]
    verdict = ("reproduced" if all(abs(last[n] - paper[n]) <= tolerance[n] for n in paper) else
               "qualitatively" if all(moved) else "not")
    return ClaimCheck(reading.text, verdict, reading.evidence,
                      discrepancy(verdict, max(abs(last[n] - paper[n]) / tolerance[n] for n in paper)))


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


def _open_loop_flutter_change(claim, data, context) -> Reading:
    """First oscillatory open-loop pole crossing of the modified structure (second source)
    against the initial one (first source), on the poles' speed grid; ``value`` the change."""
    omega_h = _omega_h(context)
    before, after = (_first_oscillatory_onset(data[name][data[name]["kind"] == "pole"], omega_h)
                     for name in claim.sources)
    return Reading(after - before, f"open-loop flutter U: initial {_f(before)}, modified {_f(after)}",
                   "first speed where an oscillatory open-loop pole has positive real part, interpolated on the grid")


def _lowered(claim, reading) -> ClaimCheck:
    """Reproduced if lowered by more than ``claim.reproduced``; qualitatively if unchanged
    within ``claim.qualitative``; not if raised."""
    change = reading.value
    verdict = ("reproduced" if change < -claim.reproduced else
               "qualitatively" if abs(change) <= claim.qualitative else "not")
    return ClaimCheck(reading.text, verdict, reading.evidence)


def _zeros_separated(claim, data, context) -> Reading:
    """At the grid speed nearest ``claim.where["U"]``, the distance from the elastic flutter
    pole to each channel's nearest zero (``claim.where["channels"]``), initial (first source)
    against modified (second); one part per channel: it grew."""
    omega_h = _omega_h(context)
    distances = []
    for name in claim.sources:
        at = _at(data[name], "U [-]", claim.where["U"])
        pole = _elastic_pole(at[at["kind"] == "pole"], omega_h)
        zeros = at[at["kind"] == "zero"]
        distances.append({c: _nearest_zero(zeros, c, pole)[1] / omega_h for c in claim.where["channels"]})
    before, after = distances
    return Reading(tuple(after[c] > before[c] for c in before),
                   f"nearest zero to the elastic pole at U = {claim.where['U']:g} / omega_h, initial -> modified: "
                   + ", ".join(f"{c} {before[c]:.3f} -> {after[c]:.3f}" for c in before),
                   "distance from the elastic flutter pole to each channel's nearest zero")


def _final_flutter(claim, data, context) -> Reading:
    """The last row's lowest flutter onset that no later flutter recovery follows."""
    flutter = [c for c in _last_crossings(_history(data, claim.sources[0])) if c[0] == "flutter"]
    lasting = [c[2] for i, c in enumerate(flutter) if c[1] == "onset"
               and not any(d[1] == "recovery" and d[2] > c[2] for d in flutter[i + 1:])]
    if not lasting:
        return Reading(None, "no lasting flutter onset in range", "crossings of the last row")
    return Reading(min(lasting), f"final flutter onset U = {min(lasting):.2f}", "crossings of the last row")


def _hump(claim, data, context) -> Reading:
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
    sigma = float(h[find_speed_column(h.columns, "sigma_max", U)].iloc[-1])
    text = (f"hump onset at {humps[0]:.2f}; " if humps else f"no hump crossing in [{U - width:g}, {U + width:g}]; ") + \
        f"sigma_max({U:g}) = {sigma:.3f} 1/s"
    return Reading((bool(humps) or -claim.reproduced["sigma_max"] <= sigma <= 0,), text, "last row")


def _initial_divergence(claim, data, context) -> Reading:
    """Cycle 0's least-damped eigenvalue (critical_kind, sigma_max) at each speed of
    ``claim.paper["U"]``; one part per speed: an unstable real root. A real root unstable from
    low speed counts as much as a divergence onset below them: the paper speaks of the
    instabilities at those speeds, not of where they begin."""
    h = _history(data, claim.sources[0])
    diverging, text = [], []
    for U in claim.paper["U"]:
        sigma = float(h[find_speed_column(h.columns, "sigma_max", U)].iloc[0])
        kind = str(h[find_speed_column(h.columns, "critical_kind", U)].iloc[0])
        kind = kind if kind in ("real", "complex") else "no"   # "" (a failed LQR) reads back as NaN
        diverging.append(kind == "real" and sigma > 0)
        text.append(f"U = {U:g}: {kind} root, sigma_max {sigma:+.3f} 1/s")
    return Reading(tuple(diverging), "cycle 0: " + "; ".join(text), "critical eigenvalue of cycle 0")


# --------------------------------------------------------------------------------------------
# The catalogue: one record per claim, in the order the search and the scores list them
# --------------------------------------------------------------------------------------------

_AIRCRAFT_ZEROS = ("fig04_poles_zeros", "fig12_poles_zeros")
_CHANNELS = ("theta", "h", "alpha_e")
_PEAK_WINDOW = {"a_e": (-0.6, -0.2), "U_des": (5.0, 6.8)}
_BY_CONSTRUCTION = ("true by construction: max_cycles = {cycles} (tailoring.{run}.settings) is the paper's own "
                    "count, so a run misses it only by stopping early, which the other history claims see")

#: Every claim, by id.
CLAIMS: dict[str, Claim] = _catalogue(
    Claim("fig02_bff_suppressed", "fig02", ("fig02_crossings",), _body_freedom_counts, _suppressed),
    Claim("fig02_isolated_airfoil_limit", "fig02", ("fig02_boundaries", "fig02_crossings", AIRFOIL_OPEN),
          _largest_tail_vs_airfoil, _all_close, reproduced=0.02, qualitative=0.5),
    Claim("fig02_aft_lowers_divergence", "fig02", ("fig02_boundaries",), _divergence_falls_aft, parts,
          qualitative=0,
          no_evidence="the same verdict for every reconstruction searched (issue 16): the divergence speed falls "
                      "as the shear centre moves aft whatever the unstated choices"),
    Claim("fig03_peak_elastic", "fig03", ("fig03_cost",), _cost_peak, _peak_near,
          paper={"a_e": -0.4, "U_des": 6.0}, reproduced={"a_e": 0.1, "U_des": 0.3, "x median": 3},
          qualitative={"x median": 2}, where=_PEAK_WINDOW),
    Claim("fig03_ridge_7_8", "fig03", ("fig03_cost",), _ridge_speeds, _ridge_in_band,
          paper={"U_des": (7.0, 8.0), "a_e": (-0.45, 0.0)}, reproduced=1.5, where={"U_des": (6.5, 9.5)}),
    Claim("fig05_peak_elastic", "fig05", ("fig05_cost",), _cost_peak, _peak_near,
          paper={"a_e": -0.4, "U_des": 6.0}, reproduced={"a_e": 0.1, "U_des": 0.3, "x median": 3},
          qualitative={"x median": 2}, where=_PEAK_WINDOW),
    Claim("fig05_second_region_divergence", "fig05", ("fig05_cost", "fig05_open_loop_boundaries"),
          _second_region, _beyond_divergence, reproduced={"a_e above": -0.1}, where={"U_des": 6.5}),
    Claim("fig05_low_cost_near_midchord", "fig05", ("fig05_cost",), _cost_at, _low_cost,
          paper={"a_e": 0.0, "U_des": 6.0}, reproduced=1),
    Claim("fig05_udes55_low", "fig05", ("fig05_cost",), _row_maximum, _low_cost,
          paper={"U_des": 5.5}, reproduced=1, qualitative={"percentile": 75}),
    Claim("fig04_zeros_cluster_flutter", "fig04", ("fig04_poles_zeros",), _zeros_at_elastic_pole,
          _every_channel_near, paper={"U": 6.0}, reproduced=0.1, qualitative=0.2, where={"channels": _CHANNELS}),
    Claim("fig04_zeros_near_body_freedom", "fig04", ("fig04_poles_zeros",), _zeros_at_body_freedom_pole,
          _channels_near, reproduced=0.2, qualitative=1, where={"channels": ("h", "alpha_e")}),
    Claim("fig06_envelope_extended", "fig06", ENVELOPE_SOURCES, _envelope_runs, _long_enough,
          reproduced=5, where={"gain above": 0.05}),
    Claim("fig06_cl_divergence_below_ol", "fig06", (AIRFOIL_OPEN, _airfoil_closed(FIG06_U_DES)),
          _divergence_below_open_loop, _below_open_loop,
          paper={"a_e": 0.0}, qualitative=0.1, where={"U_des": (FIG06_U_DES,)}),
    Claim("fig06_stable_at_design_speed", "fig06",
          (_airfoil_closed(FIG06_U_DES), closed_loop_table_id(FIG06_U_DES, "crossings")),
          _unstable_at_design_speed, parts, paper={"U": FIG06_U_DES}),
    Claim("fig06_other_design_speeds", "fig06", (AIRFOIL_OPEN, *map(_airfoil_closed, FIG06_OTHER_U_DES)),
          _divergence_below_open_loop, _below_open_loop,
          paper={"U_des": FIG06_OTHER_U_DES}, qualitative=0.1, where={"a_e": 0.0}),
    Claim("fig06_forward_little_benefit", "fig06", ENVELOPE_SOURCES, _forward_gain, _little_gain,
          reproduced=0.1, where={"forward of": 0.0, "most forward": -0.45}),
    Claim("fig08_mode_stabilised", "fig08", ("fig08_poles_zeros",), _elastic_pole_real_parts, _stabilised,
          paper={"a_e": -0.2}, where={"from a_e": -0.4, "U": 7.0}),
    Claim("fig08_alpha_zero_moves_left", "fig08", ("fig08_poles_zeros",), _alpha_zero_moved, parts,
          paper={"a_e": -0.2}, reproduced={"x farther": 5, "left": 0.1}, qualitative=1,
          where={"from a_e": -0.4, "U": 6.0}),
    Claim("fig07_initial_objective", "fig07", (AIRFOIL_HISTORY,), _initial_objective, near,
          paper=7.0, step=1.0, initial_cycle_only=True),
    Claim("fig07_first_step", "fig07", (AIRFOIL_HISTORY,), _first_step, parts,
          paper={"a_e": "up", "U_des": "down"}, qualitative=1),
    Claim("fig07_second_flutter_mode", "fig07", (AIRFOIL_HISTORY,), _stability_lost_again, near,
          paper=5, step=1, qualitative=Band(), where={"U": 7.0}),
    Claim("fig07_stable_7_8_by_cycle_7", "fig07", (AIRFOIL_HISTORY,), _first_stable_through, near,
          paper=7, step=1, qualitative=Band(0), where={"U": 8.0}),
    Claim("fig07_9_unreachable", "fig07", (AIRFOIL_HISTORY,), _never_stable_at, parts,
          where={"U": 9.0}),
    Claim("fig07_stopped_cycle_11", "fig07", (AIRFOIL_HISTORY,), _last_cycle, near,
          paper=11, step=1, qualitative=Band(), no_evidence=_BY_CONSTRUCTION.format(cycles=11, run="airfoil")),
    Claim("fig07_final_a_e", "fig07", (AIRFOIL_HISTORY,), _final_value, near,
          paper=-0.189, reproduced=0.02, qualitative=Band(-0.4), where={"parameter": "a_e"}),
    Claim("fig07_final_udes", "fig07", (AIRFOIL_HISTORY,), _final_change, near,
          paper=0.0, reproduced=0.1, qualitative=0.5, where={"parameter": "U_des"}),
    Claim("fig09_final_two_flutter_modes", "fig09", (AIRFOIL_HISTORY,), _final_instabilities, _flutter_modes,
          reproduced=2),
    Claim("fig10_initial_objective", "fig10", (AIRCRAFT_HISTORY,), _initial_objective_and_index, _unstable_first,
          paper=4.0, step=1.0, qualitative=5.0, where={"F_s at": 5.0}, initial_cycle_only=True),
    Claim("fig10_stable_6_by_cycle_12", "fig10", (AIRCRAFT_HISTORY,), _first_stable_through, near,
          paper=12, step=1, qualitative=Band(0), where={"U": 6.0}),
    Claim("fig10_stable_7_by_cycle_16", "fig10", (AIRCRAFT_HISTORY,), _first_stable_through, near,
          paper=16, step=1, qualitative=Band(0), where={"U": 7.0}),
    Claim("fig10_stopped_cycle_19", "fig10", (AIRCRAFT_HISTORY,), _last_cycle, near,
          paper=19, step=1, qualitative=Band(), no_evidence=_BY_CONSTRUCTION.format(cycles=19, run="aircraft")),
    Claim("fig11_q_theta_more_effective", "fig11", (AIRCRAFT_HISTORY,), _sensitivity_grew, parts,
          qualitative=1, where={"cycles": (7, 9), "U": (4.0, 5.0)}),
    Claim("fig12_modified_structure", "fig12", (AIRCRAFT_HISTORY,), _final_structure, _moved_to,
          paper={"x_bar": 4.5, "a_e": -0.5}, reproduced={"x_bar": 0.1, "a_e": 0.03},
          qualitative={"x_bar": "down", "a_e": "down"}),
    Claim("fig12_open_loop_flutter_lowered", "fig12", _AIRCRAFT_ZEROS, _open_loop_flutter_change, _lowered,
          reproduced=0.05, qualitative=0.05),
    Claim("fig12_zeros_separated", "fig12", _AIRCRAFT_ZEROS, _zeros_separated, parts,
          qualitative=1, where={"U": 6.0, "channels": _CHANNELS}),
    Claim("fig13_final_flutter_7_04", "fig13", (AIRCRAFT_HISTORY,), _final_flutter, near,
          paper=7.04, reproduced=0.1, qualitative=0.5),
    Claim("fig13_hump_near_5", "fig13", (AIRCRAFT_HISTORY,), _hump, parts,
          paper={"U": 5.0}, reproduced={"onset": 0.5, "sigma_max": 1.0}),
    Claim("fig13_initial_divergence_4_5", "fig13", (AIRCRAFT_HISTORY,), _initial_divergence, parts,
          paper={"U": (4.0, 5.0)}, qualitative=1, initial_cycle_only=True),
)


# --------------------------------------------------------------------------------------------
# Evaluation
# --------------------------------------------------------------------------------------------


def check_claim(claim_id: str, data: Mapping[str, pd.DataFrame | None], context: Mapping) -> ClaimCheck:
    """Run one claim's check (:meth:`Claim.check`).

    Parameters
    ----------
    claim_id : str
        Key of :data:`CLAIMS`.
    data : mapping of str to DataFrame or None
        Tables by table id; a missing or ``None`` entry means the pipeline has not
        produced that table.
    context : mapping
        :func:`claim_context`: ``omega_h`` [rad/s] (the airfoil's plunge frequency, for
        frequency thresholds) and ``envelope_from`` [-].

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
    """The table ids a ``source_file`` cell of ``results/claims.csv`` names.

    The cell names each source by its file, for the reader; a file's stem (its name without the
    directory and the suffix) is its table id.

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


def _checked_recorded(recorded: pd.DataFrame, ids: pd.Series) -> dict[str, dict]:
    """The rows of ``paper/claims_recorded.csv`` by id, checked against the records and ``ids``."""
    absent = [c for c in RECORDED_COLUMNS if c not in recorded.columns]
    if absent:
        raise ValueError(f"recorded claims table lacks column(s) {absent}; expected {list(RECORDED_COLUMNS)}")
    rows = {str(row["id"]): row for row in recorded.to_dict("records")}
    if len(rows) != len(recorded) or set(rows) != set(ids):
        raise ValueError("the recorded claims table must have one row per id of the claims table: "
                         f"missing {sorted(set(ids) - set(rows))}, extra {sorted(set(rows) - set(ids))}")
    for claim_id, row in rows.items():
        sources = CLAIMS[claim_id].sources
        if named_tables(row["source_file"]) != list(sources):
            raise ValueError(f"claim {claim_id}: source_file {row['source_file']!r} but the record reads "
                             f"{'; '.join(sources)!r}")
        if row["verdict"] not in VERDICTS:
            raise ValueError(f"claim {claim_id}: recorded verdict {row['verdict']!r} is not one of {VERDICTS}")
    return rows


def evaluate_claims(table: pd.DataFrame, data: Mapping[str, pd.DataFrame | None], context: Mapping,
                    recorded: pd.DataFrame) -> pd.DataFrame:
    """The claims table with the project's side: values, verdicts, and what was recorded.

    Parameters
    ----------
    table : DataFrame
        ``paper/claims.csv``: columns :data:`CLAIM_TABLE_COLUMNS`, the paper's words.
    data : mapping of str to DataFrame or None
        Tables by table id (missing ones give ``pending``).
    context : mapping
        See :func:`check_claim`.
    recorded : DataFrame
        ``paper/claims_recorded.csv``: columns :data:`RECORDED_COLUMNS`, one row per id of
        ``table``: what was written by hand when the gap was explained.

    Returns
    -------
    DataFrame
        Columns :data:`RESULT_COLUMNS`, one row per claim in the table's order:
        ``project_value``, ``verdict`` and ``evidence`` computed now; ``source_file`` and
        ``explanation`` as recorded, and the recorded ``project_value`` and ``verdict`` as
        ``recorded_project_value`` and ``recorded_verdict``; ``verdict_changed`` True where the
        computed verdict differs from the recorded one (the explanation then needs a look);
        ``no_evidence`` why the claim is left out of scores (:attr:`Claim.no_evidence`), or empty.

    Raises
    ------
    ValueError
        If a table lacks a column, the claims table repeats an id or names an id without a
        record, the recorded table has not one row per id, or a row's ``figure`` or
        ``source_file`` (the files, ``"; "``-separated, whose stems are the tables the check
        reads, :func:`named_tables`) disagrees with the record.
    """
    absent = [c for c in CLAIM_TABLE_COLUMNS if c not in table.columns]
    if absent:
        raise ValueError(f"claims table lacks column(s) {absent}; expected {list(CLAIM_TABLE_COLUMNS)}")
    ids = table["id"].astype(str)
    if ids.duplicated().any():
        raise ValueError(f"claims table repeats id(s) {sorted(set(ids[ids.duplicated()]))}")
    unknown = sorted(set(ids) - set(CLAIMS))
    if unknown:
        raise ValueError(f"claims table names id(s) without a record in aeroservo.claims: {unknown}")
    notes = _checked_recorded(recorded, ids)
    rows = []
    for row in table.to_dict("records"):
        claim, note = CLAIMS[str(row["id"])], notes[str(row["id"])]
        if str(row["figure"]) != claim.figure:
            raise ValueError(f"claim {claim.id}: figure {row['figure']!r} but the record says {claim.figure!r}")
        result = check_claim(claim.id, data, context)
        rows.append({
            **{c: row[c] for c in ("id", "figure", "statement", "paper_value")},
            "project_value": result.project_value,
            "verdict": result.verdict,
            "explanation": note["explanation"],
            "source_file": note["source_file"],
            "evidence": result.evidence,
            "recorded_project_value": "" if pd.isna(note["project_value"]) else str(note["project_value"]),
            "recorded_verdict": note["verdict"],
            "verdict_changed": result.verdict != note["verdict"],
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
        Claims to score, in that order; default every claim (:data:`CLAIMS`).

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
