"""The supported set: the reconstructions the paper's statements cannot tell apart from the best.

The reconstruction search (:mod:`aeroservo.paper.search`) scores every candidate by the paper's claims
and names one best candidate; the evidence rarely pins every assumption, so several candidates
score nearly as well. The *supported set* is every candidate of the first sample (stage
``full``, today's default included) whose score is within ``tie_tolerance`` [-] of the best,
ordered by score then candidate id, at most ``max_rows`` of them (``reconstruction_search.
validation.tie_tolerance`` and ``supported_max``; paper/model.md §20). Its first row is the
best candidate.

Pure: DataFrames in and out, no files.
"""
from __future__ import annotations

from collections.abc import Mapping, Sequence

import pandas as pd

__all__ = ["SUPPORTED_STAGE", "SCORE_COLUMN", "DEFAULT_ID", "supported_columns", "supported_set", "check_supported",
           "check_against_summary", "adopted", "compared_ids", "answer_labels"]

#: The stage whose candidates form the supported set (the default and the first Sobol sample).
SUPPORTED_STAGE = "full"
#: The score column of a candidate table [-] (lower is better).
SCORE_COLUMN = "score [-]"
#: Candidate id of the configuration the search started from (:data:`aeroservo.paper.search.DEFAULT_ID`,
#: spelled here so that the figure job need not import the search and its numerics).
DEFAULT_ID = "default"


def supported_columns(dimension_names: Sequence[str]) -> list[str]:
    """Columns of a supported-set table: ``candidate``, ``score [-]``, then one per dimension.

    Parameters
    ----------
    dimension_names : sequence of str
        The search dimensions' names, in candidate-table order.
    """
    return ["candidate", SCORE_COLUMN, *dimension_names]


def supported_set(candidates: pd.DataFrame, dimension_names: Sequence[str], tolerance: float,
                  max_rows: int) -> pd.DataFrame:
    """The first sample's candidates whose score is within ``tolerance`` of its best.

    Parameters
    ----------
    candidates : DataFrame
        The search's candidate table (one row per candidate and stage: ``candidate``, ``stage``,
        the dimension cells, ``score [-]``, ...; :func:`aeroservo.paper.search.candidates_wide`).
    dimension_names : sequence of str
        The search dimensions' names, in the order of the output's columns.
    tolerance : float
        Largest score distance from the best that is still supported [-].
    max_rows : int
        Largest number of rows kept (the best ones).

    Returns
    -------
    DataFrame
        :func:`supported_columns`, the cells as in ``candidates``, best first (ties in score by
        candidate id); the best candidate is the first row.

    Raises
    ------
    ValueError
        When ``candidates`` lacks a column, has no row of stage ``full``, or ``max_rows < 1``.
    """
    columns = supported_columns(dimension_names)
    missing = [c for c in ["stage", *columns] if c not in candidates.columns]
    if missing:
        raise ValueError(f"the candidate table has no column(s) {missing}")
    if max_rows < 1:
        raise ValueError(f"max_rows = {max_rows}: at least one row is kept (the best)")
    pool = candidates[candidates["stage"] == SUPPORTED_STAGE]
    if pool.empty:
        raise ValueError(f"the candidate table has no candidate of stage {SUPPORTED_STAGE!r}")
    scores = pool[SCORE_COLUMN].astype(float)
    near = pool[scores <= scores.min() + tolerance]
    ordered = near.sort_values([SCORE_COLUMN, "candidate"], kind="stable")
    return ordered.loc[:, columns].head(int(max_rows)).reset_index(drop=True)


def check_supported(table: pd.DataFrame, dimension_names: Sequence[str], where: str = "the supported set") -> None:
    """Refuse a supported-set table that does not fit today's search dimensions.

    Parameters
    ----------
    table : DataFrame
        A supported-set table as read back (:func:`supported_set`).
    dimension_names : sequence of str
        Today's search dimensions (``reconstruction_search.dimensions``).
    where : str
        How the messages name the table (e.g. its file).

    Raises
    ------
    ValueError
        One line naming ``where``: no rows, or columns other than :func:`supported_columns`
        (a dimension added to or removed from the search since the table was made).
    """
    expected = supported_columns(dimension_names)
    if list(table.columns) != expected:
        absent = [c for c in expected if c not in table.columns]
        extra = [c for c in table.columns if c not in expected]
        raise ValueError(f"{where}: its columns do not match today's search dimensions (missing {absent}, "
                         f"unknown {extra}); rerun `snakemake -j2 reconstruction_search` and commit its supported set")
    if table.empty:
        raise ValueError(f"{where}: no rows (the best candidate is always supported)")


def check_against_summary(table: pd.DataFrame, summary: pd.DataFrame) -> None:
    """Refuse a supported set whose best candidate is not the summary's best candidate.

    Parameters
    ----------
    table : DataFrame
        A supported-set table (:func:`supported_set`).
    summary : DataFrame
        The search summary (``section, item, value, detail``; :func:`aeroservo.paper.search.search_summary`).

    Raises
    ------
    ValueError
        When the summary has no ``verdict, best_candidate`` row or names another candidate.
    """
    verdict = _verdict(summary)
    if "best_candidate" not in verdict:
        raise ValueError("the search summary has no row verdict,best_candidate")
    best = str(verdict["best_candidate"]["detail"])
    if str(table["candidate"].iloc[0]) != best:
        raise ValueError(f"the supported set's best candidate {table['candidate'].iloc[0]!r} is not the summary's "
                         f"best candidate {best!r}: the two files come from different search runs")


def _verdict(summary: pd.DataFrame) -> Mapping[str, Mapping]:
    rows = summary[summary["section"] == "verdict"]
    return {r["item"]: r for r in rows.to_dict("records")}


def _verdict_value(summary: pd.DataFrame, item: str) -> float:
    rows = summary[(summary["section"] == "verdict") & (summary["item"] == item)]
    if rows.empty:
        raise ValueError(f"the search summary has no row verdict,{item}")
    return float(rows["value"].iloc[0])


def adopted(summary: pd.DataFrame) -> bool:
    """Whether the search adopted its best candidate (summary row ``verdict, adopt`` = 1).

    Parameters
    ----------
    summary : DataFrame
        The search summary (``section, item, value, detail``).
    """
    return _verdict_value(summary, "adopt") == 1.0


def compared_ids(supported: pd.DataFrame) -> list[str]:
    """The candidates drawn side by side: the search's default and the best supported (once if the same).

    Parameters
    ----------
    supported : DataFrame
        The supported set (:func:`aeroservo.paper.supported.supported_set`), best first.
    """
    return list(dict.fromkeys([DEFAULT_ID, str(supported["candidate"].iloc[0])]))


def answer_labels(summary: pd.DataFrame, supported: pd.DataFrame) -> dict[str, str]:
    """Legend labels of the compared candidates (:func:`compared_ids`), from the summary's verdict.

    Parameters
    ----------
    summary : DataFrame
        The search summary (its ``verdict, adopt`` row).
    supported : DataFrame
        The supported set, best first.

    Returns
    -------
    dict of str to str
        By candidate id: the default is "default" while the search kept it and "before the search"
        once it adopted its best; the best is "best supported (<id>)", or "adopted (<id>)".
    """
    best = str(supported["candidate"].iloc[0])
    if best == DEFAULT_ID:
        return {DEFAULT_ID: "default (also the best supported)"}
    if adopted(summary):
        return {DEFAULT_ID: "before the search", best: f"adopted ({best}, the default now)"}
    return {DEFAULT_ID: "default", best: f"best supported ({best})"}
