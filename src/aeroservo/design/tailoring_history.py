"""A tailoring run's history as a typed object that owns its table form.

:class:`TailoringHistory` holds, per design cycle, the design, the stability index and the
least-damped eigenvalue at every speed of the run's speed set, the optimal sensitivities, the
objective speed, the LP record, the closed loop's crossings and the notes.
:func:`aeroservo.design.tailoring.tailor` builds it (:meth:`TailoringHistory.from_cycles`); its table
form (:meth:`TailoringHistory.frame`) is what ``results/data/fig07_airfoil_history.csv`` and
``fig10_aircraft_history.csv`` hold, and :meth:`TailoringHistory.from_frame` reads such a table
back. This module is the one place that knows the table's column names:

- ``cycle``; one column per design key (the LP's parameters first, then the fixed ones);
- per speed ``u`` (written ``{u:g}``), in this order, each quantity at every speed:
  ``F_s(U=<u>) [-]``, ``sigma_max(U=<u>) [1/s]``, ``critical_imag(U=<u>) [1/s]``,
  ``critical_kind(U=<u>)``, ``state(U=<u>)`` (:data:`SPEED_QUANTITIES`), then
  ``dF_s(U=<u>)/d<parameter>`` per speed and parameter;
- the record of the cycle (:data:`RECORD_COLUMNS`): ``objective_U [-]``, ``lp_status``,
  ``active_constraints``, ``predicted_dF_k [-]``, ``achieved_dF_k [-]``, ``free_parameters``,
  ``constrained``, ``step_applied``, the LP step ``d<parameter>`` per parameter, ``lqr_status``,
  ``stable_up_to [-]``, ``crossings`` (``"flutter onset 7.0400; divergence onset 8.1000"``),
  ``note``, ``move_limit_<parameter>`` per parameter (only unless the move limits are fixed) and
  ``stop_reason`` (:func:`aeroservo.pipeline.evaluation.tailoring_history`; the run's reason on the last
  row).

A table may lack any of these but ``cycle`` (a made-up history of a test, say); an accessor of
what it lacks raises, naming it. Each column keeps the values and the dtype it was given, so a
table read back from its CSV round-trips (``from_frame(frame).frame()`` equals ``frame``); an
empty text cell is ``""`` in memory and NaN as pandas reads it back, and the accessors read both
as ``""``.
"""
from __future__ import annotations

import dataclasses
import math
import re
from collections.abc import Iterable, Mapping, Sequence
from dataclasses import dataclass, field
from typing import NamedTuple

import numpy as np
import pandas as pd

__all__ = ["SPEED_QUANTITIES", "RECORD_COLUMNS", "CycleCrossing", "Critical", "TailoringHistory"]

#: Per-speed quantities of a tailoring history and the unit suffix of their column, in table order
#: (``dF_s`` is per design parameter and carries ``/d<parameter>`` instead).
#: ``critical_imag`` and ``critical_kind`` describe the least-damped eigenvalue, whose real part
#: is ``sigma_max`` (:func:`aeroservo.design.sensitivity.critical_eigenvalue`).
SPEED_QUANTITIES: Mapping[str, str] = {"F_s": " [-]", "sigma_max": " [1/s]", "critical_imag": " [1/s]",
                                       "critical_kind": "", "state": "", "dF_s": ""}
_PER_SPEED = tuple(q for q in SPEED_QUANTITIES if q != "dF_s")

#: The record fields of a cycle and their columns, in table order (the LP step ``d<parameter>``
#: follows ``step_applied``, ``crossings`` follows ``stable_up_to``, ``move_limit_<parameter>``
#: follows ``note``).
RECORD_COLUMNS: Mapping[str, str] = {
    "objective_U": "objective_U [-]", "lp_status": "lp_status", "active_constraints": "active_constraints",
    "predicted_dF_k": "predicted_dF_k [-]", "achieved_dF_k": "achieved_dF_k [-]",
    "free_parameters": "free_parameters", "constrained": "constrained", "step_applied": "step_applied",
    "lqr_status": "lqr_status", "stable_up_to": "stable_up_to [-]", "note": "note", "stop_reason": "stop_reason",
}
_BEFORE_STEPS = ("objective_U", "lp_status", "active_constraints", "predicted_dF_k", "achieved_dF_k",
                 "free_parameters", "constrained", "step_applied")
_BEFORE_CROSSINGS = ("lqr_status", "stable_up_to")
_FIELD_OF_COLUMN = {column: name for name, column in RECORD_COLUMNS.items()}
_SPEED_COLUMN = re.compile(r"(?P<quantity>\w+)\(U=(?P<U>[^)]+)\)(?P<rest>.*)")
_CROSSINGS, _STEP, _MOVE_LIMIT = "crossings", "d", "move_limit_"


class CycleCrossing(NamedTuple):
    """A closed-loop stability crossing of a cycle's design, as its history records it.

    Attributes
    ----------
    kind : str
        ``"flutter"`` or ``"divergence"``.
    direction : str
        ``"onset"`` or ``"recovery"``.
    U : float
        Airspeed of the crossing ``U/(b omega_h)`` [-] (to 4 decimals once read back from a table).
    """

    kind: str
    direction: str
    U: float


class Critical(NamedTuple):
    """The least-damped closed-loop eigenvalue at one speed, per cycle.

    Attributes
    ----------
    sigma_max : ndarray
        Its real part [1/s].
    imag : ndarray
        Its imaginary part [1/s].
    kind : tuple of str
        ``"real"`` or ``"complex"`` (``""`` where the law failed).
    """

    sigma_max: np.ndarray
    imag: np.ndarray
    kind: tuple


def _speed_column(quantity: str, U: float, parameter: str | None = None) -> str:
    suffix = f"/d{parameter}" if quantity == "dF_s" else SPEED_QUANTITIES[quantity]
    return f"{quantity}(U={U:g}){suffix}"


def _format_crossings(crossings: Iterable) -> str:
    """``"<kind> <direction> <U:.4f>"`` items joined by ``"; "`` (empty without crossings)."""
    return "; ".join(f"{c.kind} {c.direction} {c.U:.4f}" for c in crossings)


def _parse_crossings(text) -> tuple[CycleCrossing, ...] | None:
    """A ``crossings`` cell read back; None for a missing cell (NaN: an empty cell read from CSV)."""
    if not isinstance(text, str):
        if text is None or (isinstance(text, float) and math.isnan(text)):
            return None
        raise ValueError(f"invalid crossings cell {text!r}: must be text")
    out = []
    for item in text.split(";") if text.strip() else ():
        parts = item.split()
        if len(parts) != 3:
            raise ValueError(f"invalid crossings item {item!r}: must be '<kind> <direction> <U>'")
        out.append(CycleCrossing(parts[0], parts[1], float(parts[2])))
    return tuple(out)


def _text(value) -> str:
    """A text cell as text: a missing one (NaN, None) is ``""``."""
    return value if isinstance(value, str) else ""


def _column(values) -> np.ndarray:
    """A column's values with the dtype pandas gives them in a table."""
    return pd.Series(list(values)).to_numpy()


@dataclass(frozen=True, eq=False)
class TailoringHistory:
    """A tailoring run's history, one entry per evaluated design (module docstring).

    Row ``cycle = c`` holds the design after ``c`` cycles, its evaluation and the LP of cycle
    ``c + 1``. Build it with :meth:`from_cycles` (:func:`aeroservo.design.tailoring.tailor`) or read a
    table with :meth:`from_frame`; :meth:`frame` is its table form.

    Attributes
    ----------
    cycles : ndarray of int
        The cycle number of each row.
    design : mapping of str to ndarray
        Each design key's value per cycle [units of the parameter], in table order.
    speeds : tuple of float
        The run's speed set ``U/(b omega_h)`` [-], ascending.
    per_speed : mapping of str to tuple of ndarray
        Each quantity of :data:`SPEED_QUANTITIES` but ``dF_s`` that the history has, one array
        per speed: ``F_s`` [-] (in the index's time unit), ``sigma_max`` and ``critical_imag``
        [1/s], ``critical_kind`` and ``state`` (text).
    sensitivity : mapping of str to tuple of ndarray
        ``dF_s/d<parameter>`` per design parameter, one array per speed [per unit of the parameter].
    record : mapping of str to ndarray
        The record fields of :data:`RECORD_COLUMNS` the history has, per cycle.
    steps : mapping of str to ndarray
        The LP step of each parameter per cycle [units of the parameter].
    move_limits : mapping of str to ndarray
        The move limit each cycle's LP used per parameter [units of the parameter] (empty: fixed).
    crossing_cells : tuple, optional
        Per cycle, the closed loop's crossings (a tuple of :class:`CycleCrossing`), or None where
        the table's cell is missing; None when the history has no ``crossings``.
    """

    cycles: np.ndarray
    design: Mapping[str, np.ndarray]
    speeds: tuple = ()
    per_speed: Mapping[str, tuple] = field(default_factory=dict)
    sensitivity: Mapping[str, tuple] = field(default_factory=dict)
    record: Mapping[str, np.ndarray] = field(default_factory=dict)
    steps: Mapping[str, np.ndarray] = field(default_factory=dict)
    move_limits: Mapping[str, np.ndarray] = field(default_factory=dict)
    crossing_cells: tuple | None = None

    def __post_init__(self):
        n = len(self.cycles)
        unknown = set(self.record) - set(RECORD_COLUMNS)
        if unknown:
            raise ValueError(f"invalid record fields {sorted(unknown)}: must be among {list(RECORD_COLUMNS)}")
        unknown = set(self.per_speed) - set(_PER_SPEED)
        if unknown:
            raise ValueError(f"invalid per-speed quantities {sorted(unknown)}: must be among {list(_PER_SPEED)}")
        for what, arrays in (("per_speed", self.per_speed), ("sensitivity", self.sensitivity)):
            for name, by_speed in arrays.items():
                if len(by_speed) != len(self.speeds):
                    raise ValueError(f"{what}[{name!r}] has {len(by_speed)} speeds: must have one array per "
                                     f"speed of {list(self.speeds)}")
        columns = [*self.design.values(), *self.record.values(), *self.steps.values(), *self.move_limits.values(),
                   *(a for group in (self.per_speed, self.sensitivity) for by in group.values() for a in by)]
        if any(len(a) != n for a in columns) or (self.crossing_cells is not None and len(self.crossing_cells) != n):
            raise ValueError(f"every column of a history must have one value per cycle ({n})")

    # --- building and the table form ----------------------------------------------------------

    @classmethod
    def from_cycles(cls, speeds: Sequence[float], parameters: Sequence[str], rows: Sequence[Mapping]):
        """The history of a run, from one mapping per evaluated design.

        Parameters
        ----------
        speeds : sequence of float
            The run's speed set ``U/(b omega_h)`` [-], ascending.
        parameters : sequence of str
            The LP's design parameters, in order.
        rows : sequence of mapping
            Per cycle: ``cycle``; ``design`` (every design key, parameters first); ``per_speed``
            (quantity to one value per speed); ``dF_s`` (parameter to one value per speed);
            ``steps`` (parameter to the LP step); ``crossings`` (objects with ``kind``,
            ``direction`` and ``U`` [-]); optionally ``move_limits`` (parameter to limit); and the
            record fields of :data:`RECORD_COLUMNS`, each row with the same ones.

        Returns
        -------
        TailoringHistory
        """
        speeds = tuple(float(u) for u in speeds)
        if not rows:
            raise ValueError("a tailoring history needs at least one cycle")
        first = rows[0]

        def by_speed(part, name):
            return tuple(_column(row[part][name][j] for row in rows) for j in range(len(speeds)))

        return cls(
            cycles=_column(row["cycle"] for row in rows),
            design={k: _column(row["design"][k] for row in rows) for k in first["design"]},
            speeds=speeds,
            per_speed={q: by_speed("per_speed", q) for q in _PER_SPEED if q in first["per_speed"]},
            sensitivity={p: by_speed("dF_s", p) for p in parameters},
            record={f: _column(row[f] for row in rows) for f in RECORD_COLUMNS if f in first},
            steps={p: _column(row["steps"][p] for row in rows) for p in parameters},
            move_limits={p: _column(row["move_limits"][p] for row in rows) for p in first.get("move_limits", {})},
            crossing_cells=tuple(tuple(CycleCrossing(c.kind, c.direction, c.U) for c in row["crossings"])
                                 for row in rows),
        )

    def _columns(self):
        """``(column name, values)`` of the table form, in table order."""
        yield "cycle", self.cycles
        yield from self.design.items()
        for quantity, by_speed in self.per_speed.items():
            yield from ((_speed_column(quantity, u), a) for u, a in zip(self.speeds, by_speed))
        for j, u in enumerate(self.speeds):
            yield from ((_speed_column("dF_s", u, p), by[j]) for p, by in self.sensitivity.items())
        record = {f: self.record[f] for f in RECORD_COLUMNS if f in self.record}
        yield from ((RECORD_COLUMNS[f], a) for f, a in record.items() if f in _BEFORE_STEPS)
        yield from ((f"{_STEP}{p}", a) for p, a in self.steps.items())
        yield from ((RECORD_COLUMNS[f], a) for f, a in record.items() if f in _BEFORE_CROSSINGS)
        if self.crossing_cells is not None:
            yield _CROSSINGS, [float("nan") if c is None else _format_crossings(c) for c in self.crossing_cells]
        if "note" in record:
            yield RECORD_COLUMNS["note"], record["note"]
        yield from ((f"{_MOVE_LIMIT}{p}", a) for p, a in self.move_limits.items())
        if "stop_reason" in record:
            yield RECORD_COLUMNS["stop_reason"], record["stop_reason"]

    def frame(self) -> pd.DataFrame:
        """The table form: one row per cycle, the columns of the module docstring.

        Returns
        -------
        DataFrame
            What ``results/data/fig07_airfoil_history.csv`` holds; every column with the values
            and dtype it was built or read with.
        """
        return pd.DataFrame(dict(self._columns()))

    @classmethod
    def from_frame(cls, frame: pd.DataFrame) -> TailoringHistory:
        """Read back a history's table form (:meth:`frame`, or its CSV read with pandas).

        Parameters
        ----------
        frame : DataFrame
            One row per cycle with a ``cycle`` column and any of the columns of the module
            docstring (a column that is none of them is a design key).

        Returns
        -------
        TailoringHistory
            Its :meth:`frame` equals ``frame`` when the columns are in table order.

        Raises
        ------
        ValueError
            If ``cycle`` is missing, a per-speed column is malformed, or a quantity lacks a speed
            another one has.
        """
        columns = [str(c) for c in frame.columns]
        if "cycle" not in columns:
            raise ValueError(f"a tailoring history needs a 'cycle' column (columns: {columns})")
        speed_cols, rest = _speed_columns(columns)
        speeds = tuple(sorted({u for (_, u, _) in speed_cols.values()}))
        quantities = {}
        for column, (quantity, u, parameter) in speed_cols.items():
            quantities.setdefault((quantity, parameter), {})[u] = frame[column].to_numpy()
        for (quantity, parameter), found in quantities.items():
            if set(found) != set(speeds):
                missing = sorted(set(speeds) - set(found))
                raise ValueError(f"history has {_speed_column(quantity, speeds[0], parameter)!r}-like columns "
                                 f"at speeds {sorted(found)} but not at {missing}")
        names = set(columns)
        steps = [c for c in rest if c.startswith(_STEP) and c[len(_STEP):] in names]
        limits = [c for c in rest if c.startswith(_MOVE_LIMIT) and c[len(_MOVE_LIMIT):] in names]
        design = [c for c in rest if c not in (*steps, *limits, _CROSSINGS, "cycle", *_FIELD_OF_COLUMN)]
        return cls(
            cycles=frame["cycle"].to_numpy(),
            design={c: frame[c].to_numpy() for c in design},
            speeds=speeds,
            per_speed={q: tuple(quantities[q, None][u] for u in speeds) for q in _PER_SPEED if (q, None) in quantities},
            sensitivity={p: tuple(found[u] for u in speeds) for (q, p), found in quantities.items() if q == "dF_s"},
            record={_FIELD_OF_COLUMN[c]: frame[c].to_numpy() for c in rest if c in _FIELD_OF_COLUMN},
            steps={c[len(_STEP):]: frame[c].to_numpy() for c in steps},
            move_limits={c[len(_MOVE_LIMIT):]: frame[c].to_numpy() for c in limits},
            crossing_cells=(tuple(_parse_crossings(t) for t in frame[_CROSSINGS]) if _CROSSINGS in names else None),
        )

    @classmethod
    def of(cls, history) -> TailoringHistory:
        """``history`` itself, or a table form read back with :meth:`from_frame`.

        Parameters
        ----------
        history : TailoringHistory or DataFrame
            A history or its table form.

        Returns
        -------
        TailoringHistory
        """
        return history if isinstance(history, cls) else cls.from_frame(history)

    def with_stop_reason(self, reason: str) -> TailoringHistory:
        """This history with a ``stop_reason``: ``reason`` on the last row, ``""`` on the others.

        Parameters
        ----------
        reason : str
            The run's stop reason (:attr:`aeroservo.design.tailoring.TailoringRun.stop_reason`).

        Returns
        -------
        TailoringHistory
        """
        column = _column([""] * (len(self.cycles) - 1) + [reason])
        return dataclasses.replace(self, record={**self.record, "stop_reason": column})

    def summary_frame(self, fields: Sequence[str]) -> pd.DataFrame:
        """A table of ``cycle``, the design parameters and the record ``fields``, in that order.

        Parameters
        ----------
        fields : sequence of str
            Record fields (keys of :data:`RECORD_COLUMNS`), in the order wanted.

        Returns
        -------
        DataFrame
            The columns as in :meth:`frame`.
        """
        columns = {"cycle": self.cycles, **{p: self.design[p] for p in self.parameters}}
        return pd.DataFrame({**columns, **{RECORD_COLUMNS[f]: self._record(f) for f in fields}})

    # --- accessors -----------------------------------------------------------------------------

    @property
    def parameters(self) -> tuple[str, ...]:
        """The LP's design parameters (those with a sensitivity or a step), in table order."""
        return tuple(k for k in self.design if k in self.sensitivity or k in self.steps)

    def values(self, name: str) -> np.ndarray:
        """A design key's value per cycle [units of the parameter]; KeyError naming the valid keys."""
        if name not in self.design:
            raise KeyError(f"history has no design parameter {name!r}: its design keys are {list(self.design)}")
        return np.asarray(self.design[name], dtype=float)

    @property
    def final_design(self) -> dict[str, float]:
        """Each design key's value on the last row."""
        return {name: float(v[-1]) for name, v in self.design.items()}

    def _speed(self, U: float) -> int:
        for j, u in enumerate(self.speeds):
            if math.isclose(u, U, rel_tol=0, abs_tol=1e-9):
                return j
        raise KeyError(f"history has no speed U = {U:g}: its speeds are {[float(u) for u in self.speeds]}")

    def _quantity(self, quantity: str, U: float) -> np.ndarray:
        if quantity not in self.per_speed:
            raise KeyError(f"history has no {quantity} columns (it has {list(self.per_speed)})")
        return self.per_speed[quantity][self._speed(U)]

    def F_s(self, U: float) -> np.ndarray:
        """Stability index at speed ``U`` [-] per cycle (in the index's time unit); KeyError for a
        speed not in the run, naming its speeds."""
        return np.asarray(self._quantity("F_s", U), dtype=float)

    def sigma_max(self, U: float) -> np.ndarray:
        """Largest real part of the closed-loop eigenvalues at speed ``U`` [1/s] per cycle."""
        return np.asarray(self._quantity("sigma_max", U), dtype=float)

    def critical_kind(self, U: float) -> tuple[str, ...]:
        """Whether the least-damped eigenvalue at speed ``U`` is ``"real"`` or ``"complex"``, per
        cycle (``""`` where the law failed)."""
        return tuple(_text(k) for k in self._quantity("critical_kind", U))

    def critical(self, U: float) -> Critical:
        """The least-damped eigenvalue at speed ``U`` per cycle (:class:`Critical`)."""
        imag = np.asarray(self._quantity("critical_imag", U), dtype=float)
        return Critical(self.sigma_max(U), imag, self.critical_kind(U))

    def state(self, U: float) -> tuple[str, ...]:
        """Classification of speed ``U`` per cycle (:func:`aeroservo.design.tailoring.classify_speed`)."""
        return tuple(_text(s) for s in self._quantity("state", U))

    def dF_s(self, U: float, parameter: str) -> np.ndarray:
        """Sensitivity ``dF_s(U)/d<parameter>`` per cycle [per unit of the parameter]."""
        if parameter not in self.sensitivity:
            raise KeyError(f"history has no sensitivities to {parameter!r} (it has {list(self.sensitivity)})")
        return np.asarray(self.sensitivity[parameter][self._speed(U)], dtype=float)

    def _record(self, name: str) -> np.ndarray:
        if name not in self.record:
            raise KeyError(f"history has no {RECORD_COLUMNS.get(name, name)!r} column (it has {list(self.record)})")
        return self.record[name]

    @property
    def objective_U(self) -> np.ndarray:
        """Objective speed of each cycle's LP [-] (NaN where none)."""
        return np.asarray(self._record("objective_U"), dtype=float)

    @property
    def stable_up_to(self) -> np.ndarray:
        """Highest speed [-] up to which each cycle's closed loop is stable from the lowest speed."""
        return np.asarray(self._record("stable_up_to"), dtype=float)

    def text(self, name: str) -> tuple[str, ...]:
        """A text record field per cycle (``lp_status``, ``note``, ...); a missing cell is ``""``."""
        return tuple(_text(v) for v in self._record(name))

    @property
    def stop_reason(self) -> str:
        """The run's stop reason (the last row's ``stop_reason``)."""
        return _text(self._record("stop_reason")[-1])

    def crossings(self, cycle: int) -> tuple[CycleCrossing, ...]:
        """The closed loop's stability crossings of design ``cycle`` in (0, highest speed]."""
        if self.crossing_cells is None:
            raise KeyError("history has no crossings column")
        rows = np.flatnonzero(np.asarray(self.cycles) == cycle)
        if rows.size == 0:
            raise KeyError(f"history has no cycle {cycle}: its cycles are {list(map(int, self.cycles))}")
        return self.crossing_cells[rows[-1]] or ()


def _speed_columns(columns: Sequence[str]) -> tuple[dict, list]:
    """The per-speed columns as ``{column: (quantity, U [-], parameter)}``, and the other columns."""
    found, rest = {}, []
    for column in columns:
        m = _SPEED_COLUMN.fullmatch(column)
        if not m or m["quantity"] not in SPEED_QUANTITIES:
            rest.append(column)
            continue
        quantity, rest_text = m["quantity"], m["rest"]
        if quantity == "dF_s":
            if not rest_text.startswith("/d") or len(rest_text) <= 2:
                raise ValueError(f"invalid history column {column!r}: must be 'dF_s(U=<u>)/d<parameter>'")
            parameter = rest_text[2:]
        elif rest_text != SPEED_QUANTITIES[quantity]:
            raise ValueError(f"invalid history column {column!r}: must be "
                             f"'{quantity}(U=<u>){SPEED_QUANTITIES[quantity]}'")
        else:
            parameter = None
        U = float(m["U"])
        if _speed_column(quantity, U, parameter) != column:
            raise ValueError(f"invalid history column {column!r}: the speed must be written as {{U:g}}")
        found[column] = (quantity, U, parameter)
    return found, rest
