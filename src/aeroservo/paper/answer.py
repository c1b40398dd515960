"""The search's answer shown: today's default beside the best supported reconstruction.

The reconstruction search (:mod:`aeroservo.paper.search`) names a best candidate and a supported set
(:mod:`aeroservo.paper.supported`), scored on coarse grids. Here the default and the best supported
candidate are rebuilt on the paper's own grids (no ``reconstruction_search.grids`` overrides) for
the figures that show the difference: Fig. 6 (open- and closed-loop boundaries against a_e, the
law designed at the first ``closed_loop.U_des``), Figs. 7 and 10 (the two tailoring histories)
and Fig. 13 (the aircraft's closed-loop velocity root loci, initial and final design); and every
supported candidate's two tailoring histories, so that the figures can show how far the
reconstructions the evidence cannot tell apart spread.

Tables (:data:`ANSWER_TABLES`) are the paper's tables with a ``candidate`` column first; the
histories keep the fields the figures draw (:data:`HISTORY_FIELDS`, columns :data:`HISTORY_COLUMNS`).
The per-speed stability indices and sensitivities of the runs with Roger's lag states (``lag_realisation: roger``, whose
lag poles repeat once per degree of freedom, so their eigenvectors are not unique) were measured
to move by up to 80 % between BLAS kernels, a reference no rebuild could meet; the default's
whole history is Figs. 7 and 10's own table. When the
search adopted its best candidate (summary row ``verdict, adopt`` = 1), the configuration's
default *is* that candidate, and the search's default is rebuilt from the values the summary
records for it (``best_value`` rows, "(default ...)"): it is labelled "before the search".

Pure: mappings and DataFrames in and out, no files.
"""
from __future__ import annotations

import copy
import json
import re
from collections.abc import Mapping, Sequence

import pandas as pd

from ..pipeline.cases import Case
from ..pipeline.evaluation import tailoring_history
from ..pipeline.products import closed_loop_tables, open_loop_tables, root_locus_table
from .search import DEFAULT_ID, Dimension, candidate_config
from .supported import adopted
from ..design.tailoring_history import RECORD_COLUMNS, TailoringHistory

__all__ = ["ANSWER_TABLES", "RUN_TABLES", "HISTORY_FIELDS", "HISTORY_COLUMNS", "search_default_row", "answer_configs",
           "airfoil_answer", "aircraft_answer"]

#: Table ids of the answer's data, by the figure of the paper they stand beside.
ANSWER_TABLES: Mapping[str, str] = {"fig06": "answer_fig06_boundaries", "fig07": "answer_fig07_histories",
                                    "fig10": "answer_fig10_histories", "fig13": "answer_fig13_root_locus"}
#: The answer tables each tailoring run's job makes (the airfoil's also Fig. 6's, the aircraft's Fig. 13's).
RUN_TABLES: Mapping[str, tuple[str, str]] = {"airfoil": ("fig06", "fig07"), "aircraft": ("fig10", "fig13")}

#: The record fields of a tailoring history kept in the answer's tables, after ``cycle`` and the
#: design parameters (:meth:`aeroservo.design.tailoring_history.TailoringHistory.summary_frame`).
HISTORY_FIELDS: tuple[str, ...] = ("objective_U", "stable_up_to", "lp_status", "stop_reason")
#: Their columns: ``objective_U [-]``, ``stable_up_to [-]``, ``lp_status``, ``stop_reason``.
HISTORY_COLUMNS: tuple[str, ...] = tuple(RECORD_COLUMNS[f] for f in HISTORY_FIELDS)

_DEFAULT_TEXT = re.compile(r"\(default (?P<value>.*)\)\s*$", re.S)


def search_default_row(summary: pd.DataFrame, dimensions: Sequence[Dimension]) -> dict:
    """The search's default as a candidate row, from the summary's ``best_value`` rows.

    Each row's detail ends in ``(default <value>)``: a number (written with 6 significant
    digits) or a choice's JSON text, the cell forms of :func:`aeroservo.paper.search.candidate_table`.

    Parameters
    ----------
    summary : DataFrame
        The search summary.
    dimensions : sequence of Dimension
        The search dimensions.

    Raises
    ------
    ValueError
        Naming the dimension whose ``best_value`` row is missing or records no default.
    """
    rows = summary[summary["section"] == "best_value"].set_index("item")["detail"]
    row = {"candidate": DEFAULT_ID}
    for d in dimensions:
        found = _DEFAULT_TEXT.search(str(rows.get(d.name, "")))
        if found is None:
            raise ValueError(f"the search summary records no default for dimension {d.name!r} (row best_value,"
                             f"{d.name}, detail '... (default <value>)')")
        text = found["value"]
        row[d.name] = float(text) if d.numeric else json.dumps(json.loads(text), sort_keys=True)
    return row


def answer_configs(config: Mapping, dimensions: Sequence[Dimension], supported: pd.DataFrame,
                   summary: pd.DataFrame) -> dict[str, dict]:
    """Configurations by candidate id: the search's default first, then every supported candidate.

    Parameters
    ----------
    config : mapping
        Today's full configuration (validated).
    dimensions : sequence of Dimension
        The search dimensions (columns of ``supported``).
    supported : DataFrame
        The supported set, best first (cells as in the search's candidate table).
    summary : DataFrame
        The search summary: when it adopted, the default is rebuilt from its recorded values
        (:func:`search_default_row`); otherwise it is ``config`` itself.

    Returns
    -------
    dict of str to dict
        Each candidate's values applied to ``config`` (:func:`aeroservo.paper.search.candidate_config`,
        without grid overrides: the paper's own grids).
    """
    before = (candidate_config(config, dimensions, search_default_row(summary, dimensions), {}) if adopted(summary)
              else copy.deepcopy(dict(config)))
    out = {DEFAULT_ID: before}
    for row in supported.to_dict("records"):
        out.setdefault(str(row["candidate"]), candidate_config(config, dimensions, row, {}))
    return out


def _with_candidate(frames: Mapping[str, pd.DataFrame]) -> pd.DataFrame:
    """The frames stacked, each with its candidate id as a first column ``candidate``."""
    parts = [frame.assign(candidate=cid)[["candidate", *frame.columns]] for cid, frame in frames.items()]
    return pd.concat(parts, ignore_index=True)


def _history(case: Case, run: str) -> pd.DataFrame:
    """One run's whole history (:func:`aeroservo.pipeline.evaluation.tailoring_history`)."""
    return tailoring_history(case.model(run))


def _drawn(history: pd.DataFrame) -> pd.DataFrame:
    """The columns of a history the answer keeps: ``cycle``, the design parameters, :data:`HISTORY_FIELDS`."""
    return TailoringHistory.from_frame(history).summary_frame(HISTORY_FIELDS)


def _envelope(case: Case) -> pd.DataFrame:
    """Fig. 6's open-loop and closed-loop boundaries (the first design speed) of one configuration."""
    _, open_loop = open_loop_tables(case.airfoil, case.grids["open_loop.airfoil"])
    closed_grid = case.grids["closed_loop"]
    _, closed = closed_loop_tables(case.airfoil, closed_grid, float(closed_grid.U_des[0]))
    return pd.concat([open_loop.assign(loop="open"), closed.assign(loop="closed")], ignore_index=True)


def airfoil_answer(cases: Mapping[str, Case], compared: Sequence[str]) -> dict[str, pd.DataFrame]:
    """The airfoil's answer tables: Fig. 6's boundaries of ``compared``, Fig. 7's history of every candidate.

    Parameters
    ----------
    cases : mapping of str to Case
        The case of each full configuration by candidate id (:func:`answer_configs`).
    compared : sequence of str
        The candidates drawn side by side (:func:`compared_ids`).

    Returns
    -------
    dict of str to DataFrame
        By table id (:data:`ANSWER_TABLES`): ``answer_fig06_boundaries`` (``candidate``, ``loop``
        open/closed and the columns of :func:`aeroservo.physics.stability.boundaries_table`, the closed
        loop's with ``U_des [-]``, ``J [-]``, ``lqr_status``) and ``answer_fig07_histories``
        (``candidate``, ``cycle``, the design parameters and :data:`HISTORY_COLUMNS` of
        :func:`aeroservo.pipeline.evaluation.tailoring_history`).
    """
    envelopes = {cid: _envelope(cases[cid]) for cid in compared}
    envelope = _with_candidate(envelopes)
    envelope.insert(1, "loop", envelope.pop("loop"))
    histories = {cid: _drawn(_history(case, "airfoil")) for cid, case in cases.items()}
    return {ANSWER_TABLES["fig06"]: envelope, ANSWER_TABLES["fig07"]: _with_candidate(histories)}


def aircraft_answer(cases: Mapping[str, Case], compared: Sequence[str]) -> dict[str, pd.DataFrame]:
    """The aircraft's answer tables: Fig. 10's history of every candidate, Fig. 13's root loci of ``compared``.

    Parameters
    ----------
    cases : mapping of str to Case
        The case of each full configuration by candidate id (:func:`answer_configs`).
    compared : sequence of str
        The candidates drawn side by side (:func:`compared_ids`).

    Returns
    -------
    dict of str to DataFrame
        By table id: ``answer_fig10_histories`` (``candidate`` and the history's columns kept, as
        :func:`airfoil_answer`'s) and
        ``answer_fig13_root_locus`` (``candidate`` and the columns of
        :func:`aeroservo.pipeline.products.root_locus_table`: ``design``, ``U [-]``, ``real [1/s]``,
        ``imag [1/s]``).
    """
    histories = {cid: _history(case, "aircraft") for cid, case in cases.items()}
    loci = {cid: root_locus_table(cases[cid].aircraft, cases[cid].root_locus["aircraft"], histories[cid])[0]
            for cid in compared}
    drawn = {cid: _drawn(history) for cid, history in histories.items()}
    return {ANSWER_TABLES["fig10"]: _with_candidate(drawn), ANSWER_TABLES["fig13"]: _with_candidate(loci)}
