"""Running the checks: one claim (:func:`check_claim`), the claims table with the project's side
(:func:`evaluate_claims`) and the claims as a score (:func:`score_claims`), with what the checks read
besides the tables (:func:`claim_context`).
"""
from __future__ import annotations

from collections.abc import Mapping
from pathlib import PurePosixPath

import pandas as pd

from .catalogue import CLAIMS
from .records import CLAIM_TABLE_COLUMNS, RECORDED_COLUMNS, RESULT_COLUMNS, SCORE_COLUMNS, VERDICTS, ClaimCheck


def claim_context(case) -> dict:
    """What the checks read besides the tables: ``omega_h`` [rad/s] (frequency thresholds) and
    the assumptions whose field is ``claims.<name>`` (``envelope_from`` [-], the Fig. 6
    envelope's lower speed, paper/model.md §16.20).

    Parameters
    ----------
    case : Case
        A whole configuration's case (:meth:`aeroservo.pipeline.cases.Case.from_config`).
    """
    return {"omega_h": case.airfoil.model.omega_h, **case.claims}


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
        raise ValueError(f"claims table names id(s) without a record in aeroservo.paper.claims: {unknown}")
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
        Tables by table id (as :func:`aeroservo.pipeline.evaluation.claim_tables` makes them); a missing
        one makes its claims ``pending``.
    context : mapping
        See :func:`check_claim`.
    ids : iterable of str, optional
        Claims to score, in that order; default every claim (:data:`CLAIMS`).

    Returns
    -------
    DataFrame
        Columns :data:`SCORE_COLUMNS`, one row per claim; ``discrepancy [-]`` as in
        :mod:`aeroservo.paper.claims` (0 exactly when reproduced, NaN exactly when pending).

    Raises
    ------
    KeyError
        For an id without a check.
    """
    ids = list(CLAIMS) if ids is None else list(ids)
    unknown = [i for i in ids if i not in CLAIMS]
    if unknown:
        raise KeyError(f"claim id(s) without a check in aeroservo.paper.claims: {unknown}")
    rows = []
    for claim_id in ids:
        result = check_claim(claim_id, tables, context)
        rows.append((claim_id, CLAIMS[claim_id].figure, result.verdict, float(result.discrepancy),
                     result.project_value, result.evidence))
    return pd.DataFrame(rows, columns=list(SCORE_COLUMNS))
