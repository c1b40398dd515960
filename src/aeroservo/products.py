"""The pipeline's data tables, computed in-process from configuration mappings.

One builder per table family; each takes the configuration *sections* it needs, named as the
rule's ``params`` (``grid``, ``airfoil``, ``aircraft``, ``assumptions``, ``control``, ``run``),
so that a rule script calls it with its params and :func:`aeroservo.evaluation.claim_tables`
calls it with the sections of a whole configuration: one definition of each table, whether it is
written to ``results/data/`` or scored in memory by :func:`aeroservo.claims.score_claims`.
The tailoring histories (which need the design cycle) are built in :mod:`aeroservo.evaluation`,
so that the tables here do not depend on the tailoring code.

Pure: mappings in, DataFrames out, no file I/O. Tables are named by their ids
(:data:`aeroservo.contracts.TABLE_IDS`), which :mod:`aeroservo.claims` reads them by.
"""
from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd

from .cases import control_settings, final_design, grid_values, model_from_config
from .control import closed_loop_boundaries, closed_loop_root_locus, cost_grid, design_law, pole_zero_migration
from .stability import SWEEP_POINTS, boundaries_table

__all__ = ["COST_GRID_FIGURES", "open_loop_tables", "cost_grid_table", "open_loop_summary",
           "closed_loop_tables", "pole_zero_table", "root_locus_table"]

#: Which model each cost grid is of (``cost_grid.<model>``), by figure.
COST_GRID_FIGURES = {"fig03": "aircraft", "fig05": "airfoil"}


def _kind(aircraft) -> str:
    return "airfoil" if aircraft is None else "aircraft"


def open_loop_tables(grid: Mapping, airfoil: Mapping, assumptions: Mapping, aircraft: Mapping | None = None, *,
                     sweep_points: int = SWEEP_POINTS):
    """Open-loop crossings and boundaries over ``grid["a_e"]`` (Figs. 2 and 6).

    Parameters
    ----------
    grid : mapping
        ``a_e`` grid spec [-], ``U_max`` [-], and for the aircraft ``tail_ratio`` (list of b_t/b [-]).
    airfoil, assumptions, aircraft : mapping
        Config sections; ``aircraft`` None means the airfoil alone.
    sweep_points : int
        Points of the cross-checking sweep of each model (config ``stability.sweep_points``).

    Returns
    -------
    crossings, boundaries : DataFrame
        As :func:`aeroservo.stability.boundaries_table`.
    """
    a_e = grid_values(grid["a_e"])
    if aircraft is not None:
        cases = [{"tail_ratio [-]": float(r), "a_e [-]": float(x)} for r in grid["tail_ratio"] for x in a_e]
        models = [model_from_config("aircraft", airfoil, aircraft, assumptions, a_e=c["a_e [-]"],
                                    tail_ratio=c["tail_ratio [-]"]) for c in cases]
    else:
        cases = [{"a_e [-]": float(x)} for x in a_e]
        models = [model_from_config("airfoil", airfoil, None, assumptions, a_e=c["a_e [-]"]) for c in cases]
    return boundaries_table(models, cases, grid["U_max"], sweep_points=sweep_points)


def cost_grid_table(grid: Mapping, model: str, airfoil: Mapping, aircraft: Mapping | None, assumptions: Mapping,
                    control: Mapping, *, rows=None, workers: int = 1) -> pd.DataFrame:
    """LQR cost J over ``grid["a_e"]`` x ``grid["U_des"]`` (Figs. 3 and 5).

    Parameters
    ----------
    grid : mapping
        ``a_e`` and ``U_des`` grid specs [-], ``tail_ratio`` [-] for the aircraft.
    model : {"airfoil", "aircraft"}
    airfoil, aircraft, assumptions, control : mapping
        Config sections (``aircraft`` is not used for the airfoil's grid and may be None).
    rows : sequence of int, optional
        Indices of the a_e rows to solve (one chunk of the grid); default all. Each row is
        solved on its own, so chunks concatenate to the whole grid bit for bit.
    workers : int
        Processes over the rows (results identical for any number).

    Returns
    -------
    DataFrame
        :meth:`aeroservo.control.CostGrid.frame`.
    """
    base = model_from_config(model, airfoil, aircraft, assumptions, tail_ratio=grid.get("tail_ratio"))
    a_e = grid_values(grid["a_e"])
    if rows is not None:
        a_e = a_e[np.asarray(rows, dtype=int)]
    return cost_grid(base, a_e, grid_values(grid["U_des"]), **control_settings(control, assumptions, base),
                     workers=workers).frame()


def open_loop_summary(grid: Mapping, model: str, airfoil: Mapping, aircraft: Mapping | None,
                      assumptions: Mapping, *, sweep_points: int = SWEEP_POINTS) -> pd.DataFrame:
    """Open-loop boundaries of a cost grid's model over its a_e rows, up to its largest U_des
    (drawn over Figs. 3 and 5).

    Parameters
    ----------
    grid, model, airfoil, aircraft, assumptions
        As for :func:`cost_grid_table`.
    sweep_points : int
        As for :func:`open_loop_tables`.

    Returns
    -------
    DataFrame
        The summary table of :func:`aeroservo.stability.boundaries_table`.
    """
    base = model_from_config(model, airfoil, aircraft, assumptions, tail_ratio=grid.get("tail_ratio"))
    a_e = grid_values(grid["a_e"])
    _, boundaries = boundaries_table([base.with_(a_e=float(x)) for x in a_e], [{"a_e [-]": float(x)} for x in a_e],
                                     float(grid_values(grid["U_des"]).max()), sweep_points=sweep_points)
    return boundaries


def closed_loop_tables(grid: Mapping, airfoil: Mapping, assumptions: Mapping, control: Mapping, U_des: float, *,
                       sweep_points: int = SWEEP_POINTS):
    """Airfoil closed-loop crossings and boundaries over ``grid["a_e"]``, the law designed at
    ``U_des`` held fixed (Fig. 6).

    Parameters
    ----------
    grid : mapping
        The ``closed_loop`` config section: ``a_e`` grid spec [-], ``U_max`` [-].
    airfoil, assumptions, control : mapping
        Config sections.
    U_des : float
        Design airspeed of every law [-].
    sweep_points : int
        As for :func:`open_loop_tables`.

    Returns
    -------
    crossings, boundaries : DataFrame
        As :func:`aeroservo.control.closed_loop_boundaries`.
    """
    a_e = grid_values(grid["a_e"])
    models = [model_from_config("airfoil", airfoil, None, assumptions, a_e=float(x)) for x in a_e]
    labels = [{"a_e [-]": float(x)} for x in a_e]
    return closed_loop_boundaries(models, labels, float(U_des), grid["U_max"], **control_settings(control, assumptions, models[0]),
                                  sweep_points=sweep_points)


def _pole_zero_structures(grid, run, history):
    """(label, structure) pairs: Fig. 12 the run's final structure; Figs. 4, 8 the grid's
    a_e values, ``"final"`` standing for the history's final a_e."""
    if run is not None:
        design = final_design(history, list(run["design0"]))
        return [(f"final design: a_e = {design['a_e']:.4g}, x_bar = {design['x_bar']:.4g}",
                 {"a_e": design["a_e"], "x_bar": design["x_bar"]})]
    structures = []
    for a_e in grid["a_e"]:
        if a_e == "final":
            a_e = final_design(history, ["a_e"])["a_e"]
            structures.append((f"final design: a_e = {a_e:.4g}", {"a_e": a_e}))
        else:
            structures.append((f"a_e = {a_e:g}", {"a_e": a_e}))
    return structures


def pole_zero_table(grid: Mapping, airfoil: Mapping, assumptions: Mapping, aircraft: Mapping | None = None,
                    run: Mapping | None = None, history: pd.DataFrame | None = None) -> pd.DataFrame:
    """Open-loop poles and channel zeros against airspeed (Figs. 4, 8, 12).

    Parameters
    ----------
    grid : mapping
        ``U`` grid spec [-], ``outputs`` (channel names); without ``run``, ``a_e`` (list of
        [-] or ``"final"``) and ``tail_ratio`` [-].
    airfoil, assumptions, aircraft : mapping
        Config sections; ``aircraft`` None for the airfoil.
    run : mapping, optional
        A ``tailoring.<run>`` entry: the table is of that run's final structure (Fig. 12).
    history : DataFrame, optional
        The run's history, needed for ``run`` or an ``a_e`` of ``"final"``.

    Returns
    -------
    DataFrame
        :func:`aeroservo.control.pole_zero_migration` with ``structure`` and ``a_e [-]`` first.
    """
    tail_ratio = run.get("tail_ratio", 0.0) if run is not None else grid.get("tail_ratio")
    frames = []
    for label, structure in _pole_zero_structures(grid, run, history):
        model = model_from_config(_kind(aircraft), airfoil, aircraft, assumptions, tail_ratio=tail_ratio, **structure)
        frame = pole_zero_migration(model, grid_values(grid["U"]), grid["outputs"])
        frame.insert(0, "a_e [-]", float(structure["a_e"]))
        frame.insert(0, "structure", label)
        frames.append(frame)
    return pd.concat(frames, ignore_index=True)


def root_locus_table(run: Mapping, U: Mapping, airfoil: Mapping, assumptions: Mapping, control: Mapping,
                     history: pd.DataFrame, aircraft: Mapping | None = None):
    """Closed-loop velocity root loci of a tailoring run's initial and final designs (Figs. 9, 13).

    Parameters
    ----------
    run : mapping
        A ``tailoring.<run>`` entry (``design0``, ``tail_ratio``).
    U : mapping
        Airspeed grid spec [-].
    airfoil, assumptions, control, aircraft : mapping
        Config sections; ``aircraft`` None for the airfoil's run.
    history : DataFrame
        The run's history (its last row is the final design).

    Returns
    -------
    frame : DataFrame
        :func:`aeroservo.control.closed_loop_root_locus` with ``design`` first, for each
        design whose law is usable.
    laws : dict of str to LQRLaw
        The law of each design (``"initial"``, ``"final"``), usable or not.
    """
    model = model_from_config(_kind(aircraft), airfoil, aircraft, assumptions, tail_ratio=run.get("tail_ratio"))
    settings = control_settings(control, assumptions, model)
    designs = {"initial": dict(run["design0"]), "final": final_design(history, list(run["design0"]))}
    frames, laws = [], {}
    for label, design in designs.items():
        designed, laws[label] = design_law(model, design, settings["Q"], settings["R"], weighting=settings["weighting"])
        if laws[label].ok:
            frame = closed_loop_root_locus(designed, laws[label].G, grid_values(U))
            frame.insert(0, "design", f"{label}: " + ", ".join(f"{k} = {v:.4g}" for k, v in design.items()))
            frames.append(frame)
    return pd.concat(frames, ignore_index=True), laws
