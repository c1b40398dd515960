"""The pipeline's data tables, computed in-process from configuration mappings.

One builder per table family; each takes the configuration *sections* it needs, named as the
rule's ``params`` (``grid``, ``airfoil``, ``aircraft``, ``assumptions``, ``control``, ``run``),
so that a rule script calls it with its params and :func:`claim_tables` calls it with the
sections of a whole configuration: one definition of each table, whether it is written to
``results/data/`` or scored in memory by :func:`aeroservo.claims.score_claims`.

Pure: mappings in, DataFrames out, no file I/O. Table keys are the file names under
``results/data/`` because :mod:`aeroservo.claims` reads its tables by those names.

Fidelities (:data:`FIDELITIES`):

``"screen"``
    every table that needs no tailoring cycles; the two tailoring histories are still made,
    with ``max_cycles = 0`` (the initial design evaluated, one row), so that claims reading
    cycle 0 only can be decided. Tables made from a run's *final* design
    (:data:`FINAL_DESIGN_TABLES`) are left out.
``"full"``
    every table the claims read, both tailoring runs complete.
"""
from __future__ import annotations

from collections.abc import Mapping
from decimal import Decimal

import numpy as np
import pandas as pd

from .cases import control_settings, final_design, grid_values, model_from_config, tailoring_settings
from .control import closed_loop_boundaries, closed_loop_root_locus, cost_grid, design_law, pole_zero_migration
from .stability import SWEEP_POINTS, boundaries_table
from .tailoring import tailor

__all__ = ["FIDELITIES", "HISTORY_TABLES", "FINAL_DESIGN_TABLES", "COST_GRID_FIGURES", "udes_label",
           "open_loop_tables", "cost_grid_table", "open_loop_summary", "closed_loop_tables",
           "tailoring_history", "pole_zero_table", "root_locus_table", "tables_at", "claim_tables"]

FIDELITIES = ("screen", "full")
#: Tailoring histories by run (``tailoring.<run>`` in the config).
HISTORY_TABLES = {"airfoil": "fig07_airfoil_history.csv", "aircraft": "fig10_aircraft_history.csv"}
#: Tables made from the final design of a tailoring run (not made at the screen fidelity).
FINAL_DESIGN_TABLES = ("fig08_poles_zeros.csv", "fig12_poles_zeros.csv")
#: Which model each cost grid is of (``cost_grid.<model>``), by figure.
COST_GRID_FIGURES = {"fig03": "aircraft", "fig05": "airfoil"}


def udes_label(U_des: float) -> str:
    """File label of a design speed [-]: the shortest decimal that reads back as the same float,
    with at least one decimal (6 -> ``"6.0"`` as in fig06_udes6.0.png, 6.25 -> ``"6.25"``), so
    distinct speeds get distinct files."""
    text = format(Decimal(repr(float(U_des))), "f")
    return text if "." in text else text + ".0"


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


def tailoring_history(run: Mapping, airfoil: Mapping, assumptions: Mapping, control: Mapping,
                      aircraft: Mapping | None = None, *, max_cycles: int | None = None) -> pd.DataFrame:
    """One tailoring run's history (Figs. 7, 10, 11), one row per cycle, the stop reason on
    the last row.

    Parameters
    ----------
    run : mapping
        A ``tailoring.<run>`` config entry (``design0``, ``settings``, ``tail_ratio``).
    airfoil, assumptions, control, aircraft : mapping
        Config sections; ``aircraft`` None for the airfoil's run.
    max_cycles : int, optional
        Overrides ``run["settings"]["max_cycles"]``; 0 evaluates the initial design only.
    """
    model = model_from_config(_kind(aircraft), airfoil, aircraft, assumptions, tail_ratio=run.get("tail_ratio"))
    settings = tailoring_settings(run, control, assumptions, model)
    if max_cycles is not None:
        settings["max_cycles"] = int(max_cycles)
    result = tailor(model, run["design0"], settings)
    history = result.history.copy()
    history["stop_reason"] = ""
    history.loc[history.index[-1], "stop_reason"] = result.stop_reason
    return history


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


def _check_fidelity(fidelity: str) -> None:
    if fidelity not in FIDELITIES:
        raise ValueError(f"invalid fidelity = {fidelity!r}: must be one of {FIDELITIES}")


def _closed_loop_names(config: Mapping) -> list[str]:
    return [f"fig06_closed_loop_udes{udes_label(U)}_{t}.csv" for U in config["closed_loop"]["U_des"]
            for t in ("crossings", "boundaries")]


def tables_at(config: Mapping, fidelity: str = "full") -> tuple[str, ...]:
    """Names of the tables :func:`claim_tables` makes at ``fidelity`` (without computing them).

    Parameters
    ----------
    config : mapping
        A whole configuration (its ``closed_loop.U_des`` names the Fig. 6 tables).
    fidelity : {"screen", "full"}

    Returns
    -------
    tuple of str
        Sorted file names.
    """
    _check_fidelity(fidelity)
    names = ["fig02_crossings.csv", "fig02_boundaries.csv", "fig06_open_loop_crossings.csv",
             "fig06_open_loop_boundaries.csv", "fig04_poles_zeros.csv", *_closed_loop_names(config),
             *HISTORY_TABLES.values()]
    names += [f"{fig}_{t}.csv" for fig in COST_GRID_FIGURES for t in ("cost", "open_loop_boundaries")]
    if fidelity == "full":
        names += list(FINAL_DESIGN_TABLES)
    return tuple(sorted(names))


def claim_tables(config: Mapping, fidelity: str = "full") -> dict[str, pd.DataFrame]:
    """Every table the claims decidable at ``fidelity`` read, computed in-process.

    Parameters
    ----------
    config : mapping
        A whole (validated) configuration, as ``workflow/config/config.yaml``. Grid sizes are
        read from it; coarsen a screen by overriding its grid keys.
    fidelity : {"screen", "full"}
        See the module docstring.

    Returns
    -------
    dict of str to DataFrame
        Keyed by file name, exactly as :mod:`aeroservo.claims` reads them; the keys are
        :func:`tables_at`.
    """
    _check_fidelity(fidelity)
    c = config
    sections = {"airfoil": c["airfoil"], "assumptions": c["assumptions"]}
    sweep = {"sweep_points": c["stability"]["sweep_points"]}
    out = {}
    out["fig02_crossings.csv"], out["fig02_boundaries.csv"] = open_loop_tables(
        c["open_loop"]["aircraft"], aircraft=c["aircraft"], **sections, **sweep)
    out["fig06_open_loop_crossings.csv"], out["fig06_open_loop_boundaries.csv"] = open_loop_tables(
        c["open_loop"]["airfoil"], **sections, **sweep)
    for fig, model in COST_GRID_FIGURES.items():
        grid = c["cost_grid"][model]
        out[f"{fig}_cost.csv"] = cost_grid_table(grid, model, aircraft=c["aircraft"], control=c["control"], **sections)
        out[f"{fig}_open_loop_boundaries.csv"] = open_loop_summary(grid, model, aircraft=c["aircraft"], **sections,
                                                                   **sweep)
    for U_des in c["closed_loop"]["U_des"]:
        crossings, boundaries = closed_loop_tables(c["closed_loop"], control=c["control"], U_des=U_des, **sections,
                                                   **sweep)
        out[f"fig06_closed_loop_udes{udes_label(U_des)}_crossings.csv"] = crossings
        out[f"fig06_closed_loop_udes{udes_label(U_des)}_boundaries.csv"] = boundaries
    out["fig04_poles_zeros.csv"] = pole_zero_table(c["pole_zero"]["aircraft"], aircraft=c["aircraft"], **sections)
    cycles = 0 if fidelity == "screen" else None
    for run, name in HISTORY_TABLES.items():
        out[name] = tailoring_history(c["tailoring"][run], control=c["control"], max_cycles=cycles,
                                      aircraft=c["aircraft"] if run == "aircraft" else None, **sections)
    if fidelity == "full":
        out["fig08_poles_zeros.csv"] = pole_zero_table(c["pole_zero"]["airfoil"], history=out[HISTORY_TABLES["airfoil"]],
                                                       **sections)
        out["fig12_poles_zeros.csv"] = pole_zero_table(c["tailoring"]["pole_zero_aircraft"], aircraft=c["aircraft"],
                                                       run=c["tailoring"]["aircraft"],
                                                       history=out[HISTORY_TABLES["aircraft"]], **sections)
    return out
