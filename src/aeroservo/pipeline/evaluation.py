"""The pipeline in one process: every table the paper's claims read, from one configuration.

:func:`claim_tables` builds, from a whole configuration's case (:class:`aeroservo.pipeline.cases.Case`),
the tables the rules would write under ``results/data/``, by table id: those of the catalogue
(:mod:`aeroservo.pipeline.catalogue`) with a builder, each made by its builder (:data:`BUILDERS`, calling
:mod:`aeroservo.pipeline.products` and :func:`tailoring_history`), so that a candidate reconstruction can
be scored in memory (:func:`aeroservo.paper.claims.score_claims`, :mod:`aeroservo.paper.search`).

Fidelities (:data:`FIDELITIES`):

``"screen"``
    every table that needs no tailoring cycles; the two tailoring histories are still made,
    with ``max_cycles = 0`` (the initial design evaluated, one row), so that claims reading
    cycle 0 only can be decided. Tables made from a run's *final* design
    (:data:`FINAL_DESIGN_TABLES`) are left out.
``"full"``
    every table the claims read, both tailoring runs complete.

Pure: a case in, DataFrames out, no file I/O.
"""
from __future__ import annotations

import pandas as pd

from .cases import Case, ModelCase
from .catalogue import FIDELITIES, FINAL_DESIGN_TABLES, HISTORY_TABLES, builder_groups, udes_label
from .products import closed_loop_tables, cost_grid_table, open_loop_summary, open_loop_tables, pole_zero_table
from ..design.tailoring import tailor

__all__ = ["FIDELITIES", "HISTORY_TABLES", "FINAL_DESIGN_TABLES", "BUILDERS", "tailoring_history", "tables_at",
           "claim_tables"]


def tailoring_history(case: ModelCase, *, max_cycles: int | None = None) -> pd.DataFrame:
    """One tailoring run's history (Figs. 7, 10, 11) in its table form, one row per cycle, the
    stop reason on the last row: the table the claims read
    (:meth:`aeroservo.design.tailoring_history.TailoringHistory.from_frame` reads it back).

    Parameters
    ----------
    case : ModelCase
        The model's case, with its tailoring part (``design0``, ``settings``, ``tail_ratio``).
    max_cycles : int, optional
        Overrides the run's ``max_cycles``; 0 evaluates the initial design only.
    """
    run = case.need("tailoring")
    settings = dict(run.settings)
    if max_cycles is not None:
        settings["max_cycles"] = int(max_cycles)
    result = tailor(case.at(tail_ratio=run.tail_ratio), run.design0, settings)
    return result.tailoring_history.with_stop_reason(result.stop_reason).frame()


def _open_loop(case, table, made, fidelity, U_des):
    return open_loop_tables(case.model(table.model), case.grids[table.grid])


def _cost_grid(case, table, made, fidelity, U_des):
    model, grid = case.model(table.model), case.grids[table.grid]
    return cost_grid_table(model, grid), open_loop_summary(model, grid)


def _closed_loop(case, table, made, fidelity, U_des):
    return closed_loop_tables(case.model(table.model), case.grids[table.grid], U_des)


def _pole_zero(case, table, made, fidelity, U_des, final_structure=False):
    history = made[table.reads[0]] if table.reads else None
    return (pole_zero_table(case.model(table.model), case.grids[table.grid], history,
                            final_structure=final_structure),)


def _final_pole_zero(case, table, made, fidelity, U_des):
    return _pole_zero(case, table, made, fidelity, U_des, final_structure=True)


def _history(case, table, made, fidelity, U_des):
    return (tailoring_history(case.model(table.model), max_cycles=0 if fidelity == "screen" else None),)


#: The in-process builders of the catalogue's tables (:attr:`aeroservo.pipeline.catalogue.Table.builder`):
#: ``builder(case, table, made, fidelity, U_des)`` gives the tables of one call, in the order of
#: :func:`aeroservo.pipeline.catalogue.builder_groups` (``made``: the tables made so far, by id).
BUILDERS = {"open_loop": _open_loop, "cost_grid": _cost_grid, "closed_loop": _closed_loop, "pole_zero": _pole_zero,
            "final_pole_zero": _final_pole_zero, "history": _history}


def _ids(case: Case, table, ids) -> list[tuple[float | None, tuple[str, ...]]]:
    """(U_des, the ids made for it) of one builder call: each closed-loop design speed's, or one."""
    if not table.per_design_speed:
        return [(None, ids)]
    return [(U, tuple(i.format(udes=udes_label(U)) for i in ids)) for U in case.grids[table.grid].U_des]


def tables_at(case: Case, fidelity: str = "full") -> tuple[str, ...]:
    """Ids of the tables :func:`claim_tables` makes at ``fidelity`` (without computing them).

    Parameters
    ----------
    case : Case
        A whole configuration's case (its ``closed_loop`` grid's U_des names the Fig. 6 tables).
    fidelity : {"screen", "full"}

    Returns
    -------
    tuple of str
        Sorted table ids.
    """
    return tuple(sorted(i for table, ids in builder_groups(fidelity) for _, made in _ids(case, table, ids)
                        for i in made))


def claim_tables(case: Case, fidelity: str = "full") -> dict[str, pd.DataFrame]:
    """Every table the claims decidable at ``fidelity`` read, computed in-process.

    Parameters
    ----------
    case : Case
        A whole configuration's case (:meth:`aeroservo.pipeline.cases.Case.from_config`). Grid sizes
        are its grids'; coarsen a screen by overriding the configuration's grid keys.
    fidelity : {"screen", "full"}
        See the module docstring.

    Returns
    -------
    dict of str to DataFrame
        Keyed by table id, exactly as :mod:`aeroservo.paper.claims` reads them; the keys are
        :func:`tables_at`.
    """
    out = {}
    for table, ids in builder_groups(fidelity):
        for U_des, made in _ids(case, table, ids):
            frames = BUILDERS[table.builder](case, table, out, fidelity, U_des)
            out.update(zip(made, frames, strict=True))
    return out
