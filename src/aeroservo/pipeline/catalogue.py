"""The catalogue of the pipeline's data tables: one record per table, every list derived from it.

A :class:`Table` names its id (the file ``<root>/data/<id>.csv`` the workflow writes), the figure
that plots it, the job (rule family) that writes it, the model and the grid
(:data:`aeroservo.pipeline.cases.GRID_PATHS`) it is computed on, the builder that also makes it in-process
for the claims (:data:`aeroservo.pipeline.evaluation.BUILDERS`, from the fidelity given) and the tables it
is computed from. From :data:`TABLES` come :data:`TABLE_IDS` (what ``workflow/rules/targets.smk``
builds and ``verify`` compares, and the only sources a claim may name: :func:`check_table_id`),
:func:`study_tables` (a study's data files), :func:`builder_groups` (what
:func:`aeroservo.pipeline.evaluation.claim_tables` makes at a fidelity) and the named sets
:data:`HISTORY_TABLES`, :data:`FINAL_DESIGN_TABLES` and :data:`COST_GRID_FIGURES`.

A new table is one record here (then a rule that writes it, and an accepted reference: README,
"Verify a rebuild"). Pure: no I/O.
"""
from __future__ import annotations

import re
from dataclasses import dataclass
from decimal import Decimal

__all__ = ["FIDELITIES", "Table", "TABLES", "TABLE_IDS", "CLOSED_LOOP_TABLES", "HISTORY_TABLES",
           "FINAL_DESIGN_TABLES", "COST_GRID_FIGURES", "udes_label", "closed_loop_table_id", "check_table_id",
           "study_tables", "check_fidelity", "builder_groups"]

#: Fidelities of the in-process tables, cheapest first (:func:`aeroservo.pipeline.evaluation.claim_tables`).
FIDELITIES = ("screen", "full")


@dataclass(frozen=True)
class Table:
    """One data table.

    Attributes
    ----------
    id : str
        The table's id; ``{udes}`` stands for a design speed's label (:func:`udes_label`), one
        table per configured closed-loop design speed.
    figure : str or None
        The figure that plots it (its id's prefix); None for the paper tree's own studies.
    job : str
        The job that writes it: its rule (family; the paper's and each study's
        ``airfoil_boundaries_<study>`` are ``airfoil_boundaries``), with the wildcard after a
        colon where one rule's jobs write different tables (``cost_grid:fig03``).
    model : {"airfoil", "aircraft"} or None
        The model it is computed for.
    grid : str or None
        Config path of its grid (:data:`aeroservo.pipeline.cases.GRID_PATHS`).
    builder : str or None
        The in-process builder that makes it for the claims (a key of
        :data:`aeroservo.pipeline.evaluation.BUILDERS`); None: made by its job only.
    fidelity : str or None
        The lowest of :data:`FIDELITIES` at which the builder makes it.
    reads : tuple of str
        Ids of the tables it is computed from.
    """

    id: str
    figure: str | None
    job: str
    model: str | None = None
    grid: str | None = None
    builder: str | None = None
    fidelity: str | None = None
    reads: tuple = ()

    @property
    def per_design_speed(self) -> bool:
        """One table per closed-loop design speed (``{udes}`` in the id)."""
        return "{udes}" in self.id


def _open(fig, job, model, grid, builder="open_loop", names=("crossings", "boundaries")):
    return tuple(Table(f"{fig}_{name}", fig, job, model, grid, builder, "screen") for name in names)


def _cost(fig, model):
    return tuple(Table(f"{fig}_{name}", fig, f"cost_grid:{fig}", model, f"cost_grid.{model}", "cost_grid", "screen")
                 for name in ("cost", "open_loop_boundaries"))


#: Tables made once per closed-loop design speed, by their last word.
CLOSED_LOOP_TABLES: tuple[str, ...] = ("crossings", "boundaries")
_CLOSED_LOOP_ID = "fig06_closed_loop_udes{udes}_{table}"

#: Every data table the workflow writes, in the order of :data:`TABLE_IDS`.
TABLES: tuple[Table, ...] = (
    Table("fig01_geometry", "fig01", "fig01", "aircraft"),
    *_open("fig02", "aircraft_open_loop_boundaries", "aircraft", "open_loop.aircraft"),
    *_cost("fig03", "aircraft"),
    Table("fig04_poles_zeros", "fig04", "aircraft_pole_zero", "aircraft", "pole_zero.aircraft", "pole_zero", "screen"),
    *_cost("fig05", "airfoil"),
    *_open("fig06", "airfoil_boundaries", "airfoil", "open_loop.airfoil",
           names=("open_loop_crossings", "open_loop_boundaries")),
    Table("fig06_exact_flutter", "fig06", "airfoil_boundaries", "airfoil", "open_loop.airfoil",
          reads=("fig06_open_loop_boundaries",)),
    Table("fig07_airfoil_history", "fig07", "airfoil_tailoring", "airfoil", None, "history", "screen"),
    Table("fig08_poles_zeros", "fig08", "airfoil_pole_zero", "airfoil", "pole_zero.airfoil", "pole_zero", "full",
          reads=("fig07_airfoil_history",)),
    Table("fig09_root_locus", "fig09", "airfoil_tailoring", "airfoil", reads=("fig07_airfoil_history",)),
    Table("fig10_aircraft_history", "fig10", "aircraft_tailoring", "aircraft", None, "history", "screen"),
    Table("fig12_poles_zeros", "fig12", "aircraft_tailoring", "aircraft", "tailoring.pole_zero_aircraft",
          "final_pole_zero", "full", reads=("fig10_aircraft_history",)),
    Table("fig13_root_locus", "fig13", "aircraft_tailoring", "aircraft", reads=("fig10_aircraft_history",)),
    Table("lqr_weighting_study", None, "lqr_weighting_study"),
    Table("assumption_sweep", None, "assumption_sweep"),
    *(Table(_CLOSED_LOOP_ID.format(udes="{udes}", table=t), "fig06", "airfoil_boundaries", "airfoil", "closed_loop",
            "closed_loop", "screen") for t in CLOSED_LOOP_TABLES),
)
#: Every table id; ``{udes}`` stands for a design speed's label (:func:`udes_label`).
TABLE_IDS: tuple[str, ...] = tuple(t.id for t in TABLES)
_BY_ID = {t.id: t for t in TABLES}
#: Tailoring histories by run (``tailoring.<run>`` in the config).
HISTORY_TABLES = {t.model: t.id for t in TABLES if t.builder == "history"}
#: Tables made from the final design of a tailoring run (made in-process at the full fidelity only).
FINAL_DESIGN_TABLES = tuple(t.id for t in TABLES if t.fidelity == "full")
#: Which model each cost grid is of (``cost_grid.<model>``), by figure.
COST_GRID_FIGURES = {t.figure: t.model for t in TABLES if t.builder == "cost_grid"}


def udes_label(U_des: float) -> str:
    """Label of a design speed in table ids and figure names: the shortest decimal that reads
    back as the same float, with at least one decimal (6 -> ``"6.0"`` as in fig06_udes6.0.png,
    6.25 -> ``"6.25"``), so distinct speeds get distinct tables.

    Parameters
    ----------
    U_des : float
        Design airspeed ``U/(b omega_h)`` [-].

    Returns
    -------
    str
        E.g. ``"6.0"``.
    """
    text = format(Decimal(repr(float(U_des))), "f")
    return text if "." in text else text + ".0"


def closed_loop_table_id(U_des: float, table: str) -> str:
    """Id of a closed-loop table of Fig. 6 made for the law designed at ``U_des``.

    Parameters
    ----------
    U_des : float
        Design airspeed ``U/(b omega_h)`` [-], labelled with :func:`udes_label`.
    table : {"crossings", "boundaries"}
        One of :data:`CLOSED_LOOP_TABLES`.

    Returns
    -------
    str
        E.g. ``"fig06_closed_loop_udes6.0_crossings"``.
    """
    if table not in CLOSED_LOOP_TABLES:
        raise ValueError(f"invalid closed-loop table = {table!r}: must be one of {list(CLOSED_LOOP_TABLES)}")
    return _CLOSED_LOOP_ID.format(udes=udes_label(U_des), table=table)


def check_table_id(name: str) -> str:
    """``name`` if it is one of :data:`TABLE_IDS` (any design-speed label for ``{udes}``).

    Parameters
    ----------
    name : str
        A table id, e.g. ``"fig06_closed_loop_udes6.0_crossings"``.

    Returns
    -------
    str
        ``name`` unchanged.

    Raises
    ------
    ValueError
        If the workflow makes no table of that id.
    """
    patterns = [re.escape(t).replace(re.escape("{udes}"), r"[0-9]+\.[0-9]+") for t in TABLE_IDS]
    if not any(re.fullmatch(p, str(name)) for p in patterns):
        raise ValueError(f"invalid table id = {name!r}: must be one of {list(TABLE_IDS)}")
    return name


def study_tables(figures, *, every: bool = False) -> tuple[str, ...]:
    """Ids of the tables a study that draws ``figures`` writes: those the figures plot, the
    tables they are computed from, and the others their jobs write (every table a job writes is
    a target, so that a deleted one is rebuilt); in :data:`TABLE_IDS` order.

    Parameters
    ----------
    figures : iterable of str
        Figure names, e.g. ``{"fig07", "fig08"}``.
    every : bool
        Every table (the paper's tree, which also holds the weighting study and the sweep).

    Returns
    -------
    tuple of str
    """
    if every:
        return TABLE_IDS
    chosen = {t.id for t in TABLES if t.figure in set(figures)}
    while True:
        more = {r for i in chosen for r in _BY_ID[i].reads}
        more |= {t.id for t in TABLES if t.job in {_BY_ID[i].job for i in chosen | more}}
        if more <= chosen:
            return tuple(i for i in TABLE_IDS if i in chosen)
        chosen |= more


def check_fidelity(fidelity: str) -> str:
    """``fidelity`` if it is one of :data:`FIDELITIES`.

    Parameters
    ----------
    fidelity : str

    Returns
    -------
    str

    Raises
    ------
    ValueError
        Naming the value and the valid ones.
    """
    if fidelity not in FIDELITIES:
        raise ValueError(f"invalid fidelity = {fidelity!r}: must be one of {FIDELITIES}")
    return fidelity


def builder_groups(fidelity: str) -> list[tuple[Table, tuple[str, ...]]]:
    """What :func:`aeroservo.pipeline.evaluation.claim_tables` makes at ``fidelity``: one entry per call
    of a builder, its first table's record and the ids of the tables the call makes (those
    sharing its builder, model and grid, in :data:`TABLE_IDS` order, which puts a table after
    the ones it reads).

    Parameters
    ----------
    fidelity : {"screen", "full"}

    Returns
    -------
    list of (Table, tuple of str)
    """
    allowed = FIDELITIES[:FIDELITIES.index(check_fidelity(fidelity)) + 1]
    groups: dict = {}
    for t in TABLES:
        if t.builder is not None and t.fidelity in allowed:
            groups.setdefault((t.builder, t.model, t.grid), []).append(t)
    return [(tables[0], tuple(t.id for t in tables)) for tables in groups.values()]
