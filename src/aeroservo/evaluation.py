"""The pipeline in one process: every table the paper's claims read, from one configuration.

:func:`claim_tables` builds, from a whole configuration's case (:class:`aeroservo.cases.Case`),
the tables the rules would write under ``results/data/``, by table id
(:data:`aeroservo.contracts.TABLE_IDS`; with the builders of :mod:`aeroservo.products` and the
tailoring histories of :func:`tailoring_history`), so that a candidate reconstruction can be scored in memory
(:func:`aeroservo.claims.score_claims`, :mod:`aeroservo.search`).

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
from .contracts import CLOSED_LOOP_TABLES, closed_loop_table_id
from .products import (COST_GRID_FIGURES, closed_loop_tables, cost_grid_table, open_loop_summary, open_loop_tables,
                       pole_zero_table)
from .tailoring import tailor

__all__ = ["FIDELITIES", "HISTORY_TABLES", "FINAL_DESIGN_TABLES", "tailoring_history", "tables_at", "claim_tables"]

FIDELITIES = ("screen", "full")
#: Tailoring histories by run (``tailoring.<run>`` in the config).
HISTORY_TABLES = {"airfoil": "fig07_airfoil_history", "aircraft": "fig10_aircraft_history"}
#: Tables made from the final design of a tailoring run (not made at the screen fidelity).
FINAL_DESIGN_TABLES = ("fig08_poles_zeros", "fig12_poles_zeros")


def tailoring_history(case: ModelCase, *, max_cycles: int | None = None) -> pd.DataFrame:
    """One tailoring run's history (Figs. 7, 10, 11) in its table form, one row per cycle, the
    stop reason on the last row: the table the claims read
    (:meth:`aeroservo.tailoring_history.TailoringHistory.from_frame` reads it back).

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


def _check_fidelity(fidelity: str) -> None:
    if fidelity not in FIDELITIES:
        raise ValueError(f"invalid fidelity = {fidelity!r}: must be one of {FIDELITIES}")


def _closed_loop_ids(case: Case) -> list[str]:
    return [closed_loop_table_id(U, t) for U in case.grids["closed_loop"].U_des for t in CLOSED_LOOP_TABLES]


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
    _check_fidelity(fidelity)
    names = ["fig02_crossings", "fig02_boundaries", "fig06_open_loop_crossings",
             "fig06_open_loop_boundaries", "fig04_poles_zeros", *_closed_loop_ids(case),
             *HISTORY_TABLES.values()]
    names += [f"{fig}_{t}" for fig in COST_GRID_FIGURES for t in ("cost", "open_loop_boundaries")]
    if fidelity == "full":
        names += list(FINAL_DESIGN_TABLES)
    return tuple(sorted(names))


def claim_tables(case: Case, fidelity: str = "full") -> dict[str, pd.DataFrame]:
    """Every table the claims decidable at ``fidelity`` read, computed in-process.

    Parameters
    ----------
    case : Case
        A whole configuration's case (:meth:`aeroservo.cases.Case.from_config`). Grid sizes
        are its grids'; coarsen a screen by overriding the configuration's grid keys.
    fidelity : {"screen", "full"}
        See the module docstring.

    Returns
    -------
    dict of str to DataFrame
        Keyed by table id, exactly as :mod:`aeroservo.claims` reads them; the keys are
        :func:`tables_at`.
    """
    _check_fidelity(fidelity)
    grids, out = case.grids, {}
    out["fig02_crossings"], out["fig02_boundaries"] = open_loop_tables(case.aircraft, grids["open_loop.aircraft"])
    out["fig06_open_loop_crossings"], out["fig06_open_loop_boundaries"] = open_loop_tables(
        case.airfoil, grids["open_loop.airfoil"])
    for fig, model in COST_GRID_FIGURES.items():
        grid = grids[f"cost_grid.{model}"]
        out[f"{fig}_cost"] = cost_grid_table(case.model(model), grid)
        out[f"{fig}_open_loop_boundaries"] = open_loop_summary(case.model(model), grid)
    for U_des in grids["closed_loop"].U_des:
        crossings, boundaries = closed_loop_tables(case.airfoil, grids["closed_loop"], U_des)
        out[closed_loop_table_id(U_des, "crossings")] = crossings
        out[closed_loop_table_id(U_des, "boundaries")] = boundaries
    out["fig04_poles_zeros"] = pole_zero_table(case.aircraft, grids["pole_zero.aircraft"])
    cycles = 0 if fidelity == "screen" else None
    for run, name in HISTORY_TABLES.items():
        out[name] = tailoring_history(case.model(run), max_cycles=cycles)
    if fidelity == "full":
        out["fig08_poles_zeros"] = pole_zero_table(case.airfoil, grids["pole_zero.airfoil"],
                                                   out[HISTORY_TABLES["airfoil"]])
        out["fig12_poles_zeros"] = pole_zero_table(case.aircraft, grids["tailoring.pole_zero_aircraft"],
                                                   out[HISTORY_TABLES["aircraft"]], final_structure=True)
    return out
