"""Data contracts: the names and text formats that one module writes and another reads back.

Everything here is spelled once, a builder beside its parser where a name is read back:

- what a crossing's ``kind`` and ``direction`` mean for the count of unstable eigenvalues
  (:func:`unstable_step`), read by :mod:`aeroservo.stability` and the claims;
- the ids of the data tables the workflow writes and the claims read (:data:`TABLE_IDS`,
  :func:`closed_loop_table_id`, the design-speed label :func:`udes_label`);
  ``workflow/rules/targets.smk`` takes its list of data files from there and the claims
  registry refuses a source not in it (:func:`check_table_id`). Which file holds a table is the
  workflow's business (``aeroservo.workflow.adapter.data_path``), not this package's.

A tailoring history's columns (the per-speed ``F_s(U=<u>) [-]``, ..., the ``crossings`` text) are
its own: :mod:`aeroservo.tailoring_history` builds and reads them.
"""
from __future__ import annotations

import re
from collections.abc import Mapping
from decimal import Decimal

__all__ = ["DATA_TABLES", "CLOSED_LOOP_TABLES", "unstable_step", "udes_label", "closed_loop_table_id", "TABLE_IDS",
           "check_table_id"]

#: Ids of every fixed-name data table, named after the figure that plots it; the paper's tree
#: also holds the weighting study and the assumption sweep.
DATA_TABLES: tuple[str, ...] = (
    "fig01_geometry", "fig02_crossings", "fig02_boundaries", "fig03_cost", "fig03_open_loop_boundaries",
    "fig04_poles_zeros", "fig05_cost", "fig05_open_loop_boundaries", "fig06_open_loop_crossings",
    "fig06_open_loop_boundaries", "fig06_exact_flutter", "fig07_airfoil_history", "fig08_poles_zeros",
    "fig09_root_locus", "fig10_aircraft_history", "fig12_poles_zeros", "fig13_root_locus",
    "lqr_weighting_study", "assumption_sweep",
)
#: Tables made once per closed-loop design speed (:func:`closed_loop_table_id`).
CLOSED_LOOP_TABLES: tuple[str, ...] = ("crossings", "boundaries")
_CLOSED_LOOP_ID = "fig06_closed_loop_udes{udes}_{table}"
#: Every table id; ``{udes}`` stands for a design speed's label (:func:`udes_label`).
TABLE_IDS: tuple[str, ...] = DATA_TABLES + tuple(_CLOSED_LOOP_ID.format(udes="{udes}", table=t)
                                                 for t in CLOSED_LOOP_TABLES)

#: Eigenvalues a crossing of each kind moves across the imaginary axis: a complex pair for
#: flutter, one real eigenvalue for divergence.
_CROSSING_SIZE: Mapping[str, int] = {"flutter": 2, "divergence": 1}
_CROSSING_SIGN: Mapping[str, int] = {"onset": 1, "recovery": -1}


def unstable_step(kind: str, direction: str) -> int:
    """Change of the number of unstable eigenvalues as the airspeed rises through a crossing.

    Parameters
    ----------
    kind : {"flutter", "divergence"}
        A flutter crossing moves a complex pair, a divergence crossing one real eigenvalue.
    direction : {"onset", "recovery"}
        Onset adds them to the unstable count, recovery removes them.

    Returns
    -------
    int
        +2, +1, -1 or -2.
    """
    if kind not in _CROSSING_SIZE:
        raise ValueError(f"invalid crossing kind = {kind!r}: must be one of {list(_CROSSING_SIZE)}")
    if direction not in _CROSSING_SIGN:
        raise ValueError(f"invalid crossing direction = {direction!r}: must be one of {list(_CROSSING_SIGN)}")
    return _CROSSING_SIGN[direction] * _CROSSING_SIZE[kind]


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
