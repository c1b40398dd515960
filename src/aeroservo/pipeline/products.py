"""The pipeline's data tables, computed in-process from a typed case.

One builder per table family; each takes the :class:`aeroservo.pipeline.cases.ModelCase` of the model it
tables and the :class:`aeroservo.pipeline.cases.Grid` it is computed on, so that a rule script calls it
with the case its job reads (:func:`aeroservo.pipeline.cases.case_config`) and
:func:`aeroservo.pipeline.evaluation.claim_tables` with those of a whole :class:`aeroservo.pipeline.cases.Case`:
one definition of each table, whether it is written to ``results/data/`` or scored in memory by
:func:`aeroservo.paper.claims.score_claims`. The tailoring histories (which need the design cycle) are
built in :mod:`aeroservo.pipeline.evaluation`, so that the tables here do not depend on the tailoring code.

Pure: a case in, DataFrames out, no file I/O. Tables are named by their ids
(:data:`aeroservo.pipeline.catalogue.TABLE_IDS`), which :mod:`aeroservo.paper.claims` reads them by.
"""
from __future__ import annotations

import numpy as np
import pandas as pd

from .cases import Grid, ModelCase, final_design
from ..design.control import closed_loop_boundaries, closed_loop_root_locus, cost_grid, design_law, pole_zero_migration
from ..physics.stability import boundaries_table

__all__ = ["open_loop_tables", "cost_grid_table", "open_loop_summary",
           "closed_loop_tables", "pole_zero_table", "root_locus_table"]

def open_loop_tables(case: ModelCase, grid: Grid):
    """Open-loop crossings and boundaries over ``grid.a_e`` (Figs. 2 and 6).

    Parameters
    ----------
    case : ModelCase
        The model's case, with its stability part (the cross-checking sweep).
    grid : Grid
        ``a_e`` [-], ``U_max`` [-], and for the aircraft ``tail_ratio`` (b_t/b values [-]).

    Returns
    -------
    crossings, boundaries : DataFrame
        As :func:`aeroservo.physics.stability.boundaries_table`.
    """
    a_e = grid.values("a_e")
    if case.kind == "aircraft":
        labels = [{"tail_ratio [-]": float(r), "a_e [-]": float(x)} for r in grid.tail_ratio for x in a_e]
        models = [case.at(a_e=c["a_e [-]"], tail_ratio=c["tail_ratio [-]"]) for c in labels]
    else:
        labels = [{"a_e [-]": float(x)} for x in a_e]
        models = [case.at(a_e=c["a_e [-]"]) for c in labels]
    return boundaries_table(models, labels, grid.U_max, sweep_points=case.need("stability"))


def cost_grid_table(case: ModelCase, grid: Grid, *, rows=None, workers: int = 1) -> pd.DataFrame:
    """LQR cost J over ``grid.a_e`` x ``grid.U_des`` (Figs. 3 and 5).

    Parameters
    ----------
    case : ModelCase
        The model's case, with its LQR part.
    grid : Grid
        ``a_e`` and ``U_des`` [-], ``tail_ratio`` [-] for the aircraft.
    rows : sequence of int, optional
        Indices of the a_e rows to solve (one chunk of the grid); default all. Each row is
        solved on its own, so chunks concatenate to the whole grid bit for bit.
    workers : int
        Processes over the rows (results identical for any number).

    Returns
    -------
    DataFrame
        :meth:`aeroservo.design.control.CostGrid.frame`.
    """
    a_e = grid.values("a_e")
    if rows is not None:
        a_e = a_e[np.asarray(rows, dtype=int)]
    return cost_grid(case.at(tail_ratio=grid.tail_ratio), a_e, grid.values("U_des"), **case.need("lqr").kwargs(),
                     workers=workers).frame()


def open_loop_summary(case: ModelCase, grid: Grid) -> pd.DataFrame:
    """Open-loop boundaries of a cost grid's model over its a_e rows, up to its largest U_des
    (drawn over Figs. 3 and 5).

    Parameters
    ----------
    case : ModelCase
        The model's case, with its stability part.
    grid : Grid
        As for :func:`cost_grid_table`.

    Returns
    -------
    DataFrame
        The summary table of :func:`aeroservo.physics.stability.boundaries_table`.
    """
    base = case.at(tail_ratio=grid.tail_ratio)
    a_e = grid.values("a_e")
    _, boundaries = boundaries_table([base.with_(a_e=float(x)) for x in a_e], [{"a_e [-]": float(x)} for x in a_e],
                                     float(grid.values("U_des").max()), sweep_points=case.need("stability"))
    return boundaries


def closed_loop_tables(case: ModelCase, grid: Grid, U_des: float):
    """Airfoil closed-loop crossings and boundaries over ``grid.a_e``, the law designed at
    ``U_des`` held fixed (Fig. 6).

    Parameters
    ----------
    case : ModelCase
        The airfoil's case, with its LQR and stability parts.
    grid : Grid
        The ``closed_loop`` grid: ``a_e`` [-], ``U_max`` [-].
    U_des : float
        Design airspeed of every law [-].

    Returns
    -------
    crossings, boundaries : DataFrame
        As :func:`aeroservo.design.control.closed_loop_boundaries`.
    """
    a_e = grid.values("a_e")
    models = [case.at(a_e=float(x)) for x in a_e]
    labels = [{"a_e [-]": float(x)} for x in a_e]
    return closed_loop_boundaries(models, labels, float(U_des), grid.U_max, **case.need("lqr").kwargs(),
                                  sweep_points=case.need("stability"))


def _pole_zero_structures(grid, design0, history):
    """(label, structure) pairs: Fig. 12 the run's final structure (``design0`` its run's initial
    design); Figs. 4, 8 the grid's a_e values, ``"final"`` standing for the history's final a_e."""
    if design0 is not None:
        design = final_design(history, list(design0))
        return [(f"final design: a_e = {design['a_e']:.4g}, x_bar = {design['x_bar']:.4g}",
                 {"a_e": design["a_e"], "x_bar": design["x_bar"]})]
    structures = []
    for a_e in grid.a_e:
        if a_e == "final":
            a_e = final_design(history, ["a_e"])["a_e"]
            structures.append((f"final design: a_e = {a_e:.4g}", {"a_e": a_e}))
        else:
            structures.append((f"a_e = {a_e:g}", {"a_e": a_e}))
    return structures


def pole_zero_table(case: ModelCase, grid: Grid, history: pd.DataFrame | None = None, *,
                    final_structure: bool = False) -> pd.DataFrame:
    """Open-loop poles and channel zeros against airspeed (Figs. 4, 8, 12).

    Parameters
    ----------
    case : ModelCase
        The model's case (with its tailoring part for ``final_structure``).
    grid : Grid
        ``U`` [-], ``outputs`` (channel names); without ``final_structure``, ``a_e`` ([-] or
        ``"final"``) and ``tail_ratio`` [-].
    history : DataFrame, optional
        The run's history, needed for ``final_structure`` or an ``a_e`` of ``"final"``.
    final_structure : bool
        The table is of the case's tailoring run's final structure (Fig. 12).

    Returns
    -------
    DataFrame
        :func:`aeroservo.design.control.pole_zero_migration` with ``structure`` and ``a_e [-]`` first.
    """
    run = case.need("tailoring") if final_structure else None
    tail_ratio = grid.tail_ratio if run is None else (0.0 if run.tail_ratio is None else run.tail_ratio)
    frames = []
    for label, structure in _pole_zero_structures(grid, None if run is None else run.design0, history):
        frame = pole_zero_migration(case.at(tail_ratio=tail_ratio, **structure), grid.values("U"), list(grid.outputs))
        frame.insert(0, "a_e [-]", float(structure["a_e"]))
        frame.insert(0, "structure", label)
        frames.append(frame)
    return pd.concat(frames, ignore_index=True)


def root_locus_table(case: ModelCase, U, history: pd.DataFrame):
    """Closed-loop velocity root loci of a tailoring run's initial and final designs (Figs. 9, 13).

    Parameters
    ----------
    case : ModelCase
        The model's case, with its tailoring part (``design0``, ``tail_ratio``).
    U : array_like
        Airspeeds [-].
    history : DataFrame
        The run's history (its last row is the final design).

    Returns
    -------
    frame : DataFrame
        :func:`aeroservo.design.control.closed_loop_root_locus` with ``design`` first, for each
        design whose law is usable.
    laws : dict of str to LQRLaw
        The law of each design (``"initial"``, ``"final"``), usable or not.
    """
    run, lqr = case.need("tailoring"), case.need("lqr")
    model = case.at(tail_ratio=run.tail_ratio)
    designs = {"initial": dict(run.design0), "final": final_design(history, list(run.design0))}
    frames, laws = [], {}
    for label, design in designs.items():
        designed, laws[label] = design_law(model, design, lqr.Q, lqr.R, weighting=lqr.weighting)
        if laws[label].ok:
            frame = closed_loop_root_locus(designed, laws[label].G, np.asarray(U, dtype=float))
            frame.insert(0, "design", f"{label}: " + ", ".join(f"{k} = {v:.4g}" for k, v in design.items()))
            frames.append(frame)
    return pd.concat(frames, ignore_index=True), laws
