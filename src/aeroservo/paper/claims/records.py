"""The claims as data: a :class:`Claim` record, what its check reads (:class:`Reading`) and gives
(:class:`ClaimCheck`), the verdicts and the discrepancy scale (:mod:`aeroservo.paper.claims`), and the two
generic verdict functions, :func:`near` and :func:`parts`.
"""
from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import pandas as pd

from ...pipeline.catalogue import check_table_id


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
    """The discrepancy [-] of a verdict (:mod:`aeroservo.paper.claims`).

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
        Distance from the paper's statement [-] (:mod:`aeroservo.paper.claims`); omitted, it is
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
        Ids of the tables the check reads (each one of :data:`aeroservo.pipeline.catalogue.TABLE_IDS`).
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
