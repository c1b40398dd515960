"""Data contracts: the names and text formats that one module writes and another reads back.

Everything here is a pure builder paired with its parser, so that a column name or a text
format is spelled once:

- the per-speed columns of a tailoring history (:func:`aeroservo.tailoring.tailor`):
  ``F_s(U=<u>) [-]``, ``sigma_max(U=<u>) [1/s]``, ``critical_imag(U=<u>) [1/s]``,
  ``critical_kind(U=<u>)``, ``state(U=<u>)`` and
  ``dF_s(U=<u>)/d<parameter>`` (:func:`speed_column`, :func:`speed_columns`,
  :func:`find_speed_column`), the speed written with ``{u:g}``;
- the ``crossings`` text column of a history row, ``"flutter onset 7.0400; divergence onset
  8.1000"`` (:func:`format_crossings`, :func:`parse_crossings`);
- what a crossing's ``kind`` and ``direction`` mean for the count of unstable eigenvalues
  (:func:`unstable_step`), read by :mod:`aeroservo.stability` and the claims;
The ids of the data tables are defined with the tables' records, in :mod:`aeroservo.catalogue`.
"""
from __future__ import annotations

import math
import re
from collections.abc import Iterable, Mapping

__all__ = ["SPEED_QUANTITIES", "speed_column", "speed_columns", "find_speed_column", "format_crossings",
           "parse_crossings", "unstable_step"]

#: Per-speed quantities of a tailoring history and the unit suffix of their column
#: (``dF_s`` is per design parameter and carries ``/d<parameter>`` instead).
#: ``critical_imag`` and ``critical_kind`` describe the least-damped eigenvalue, whose real part
#: is ``sigma_max`` (:func:`aeroservo.sensitivity.critical_eigenvalue`).
SPEED_QUANTITIES: Mapping[str, str] = {"F_s": " [-]", "sigma_max": " [1/s]", "critical_imag": " [1/s]",
                                       "critical_kind": "", "state": "", "dF_s": ""}

#: Eigenvalues a crossing of each kind moves across the imaginary axis: a complex pair for
#: flutter, one real eigenvalue for divergence.
_CROSSING_SIZE: Mapping[str, int] = {"flutter": 2, "divergence": 1}
_CROSSING_SIGN: Mapping[str, int] = {"onset": 1, "recovery": -1}

_SPEED_COLUMN = re.compile(r"(?P<quantity>\w+)\(U=(?P<U>[^)]+)\)(?P<rest>.*)")


def _check_quantity(quantity: str, parameter: str | None) -> None:
    if quantity not in SPEED_QUANTITIES:
        raise ValueError(f"invalid quantity = {quantity!r}: must be one of {list(SPEED_QUANTITIES)}")
    if (quantity == "dF_s") != (parameter is not None):
        raise ValueError(f"parameter = {parameter!r}: a design parameter name is needed for 'dF_s' "
                         "and only for it")


def _suffix(quantity: str, parameter: str | None) -> str:
    return f"/d{parameter}" if quantity == "dF_s" else SPEED_QUANTITIES[quantity]


def speed_column(quantity: str, U: float, parameter: str | None = None) -> str:
    """Name of a tailoring history's column of ``quantity`` at airspeed ``U``.

    Parameters
    ----------
    quantity : {"F_s", "sigma_max", "critical_imag", "critical_kind", "state", "dF_s"}
        Stability index [-], largest real part [1/s], the imaginary part of that least-damped
        eigenvalue [1/s] and whether it is ``"real"`` or ``"complex"``, speed classification, or
        the index's sensitivity to ``parameter``.
    U : float
        Nondimensional airspeed ``U/(b omega_h)`` [-], written with ``{U:g}``.
    parameter : str, optional
        Design parameter name; required for ``"dF_s"`` and only for it.

    Returns
    -------
    str
        E.g. ``"F_s(U=7) [-]"``, ``"dF_s(U=7)/da_e"``.
    """
    _check_quantity(quantity, parameter)
    return f"{quantity}(U={U:g}){_suffix(quantity, parameter)}"


def speed_columns(columns: Iterable, quantity: str, parameter: str | None = None) -> dict[float, str]:
    """The columns of ``quantity`` among ``columns``, by airspeed.

    Parameters
    ----------
    columns : iterable of str
        Column names, e.g. ``history.columns``.
    quantity, parameter
        As in :func:`speed_column`.

    Returns
    -------
    dict of float to str
        ``{U [-]: column name}``, sorted by speed.
    """
    _check_quantity(quantity, parameter)
    found = {}
    for column in columns:
        m = _SPEED_COLUMN.fullmatch(str(column))
        if m and m["quantity"] == quantity and m["rest"] == _suffix(quantity, parameter):
            found[float(m["U"])] = column
    return dict(sorted(found.items()))


def find_speed_column(columns: Iterable, quantity: str, U: float, parameter: str | None = None) -> str:
    """The column of ``quantity`` at airspeed ``U`` (to within 1e-9) among ``columns``.

    Parameters
    ----------
    columns : iterable of str
        Column names, e.g. ``history.columns``.
    quantity, U, parameter
        As in :func:`speed_column`.

    Returns
    -------
    str
        The column name.

    Raises
    ------
    KeyError
        If no such column exists.
    """
    for speed, column in speed_columns(columns, quantity, parameter).items():
        if math.isclose(speed, U, rel_tol=0, abs_tol=1e-9):
            return column
    raise KeyError(f"history has no {speed_column(quantity, U, parameter)} column")


def format_crossings(crossings: Iterable) -> str:
    """The ``crossings`` text of a tailoring-history row.

    Parameters
    ----------
    crossings : iterable of Crossing
        Objects with ``kind``, ``direction`` and ``U`` [-] (:class:`aeroservo.stability.Crossing`).

    Returns
    -------
    str
        ``"<kind> <direction> <U:.4f>"`` items joined by ``"; "`` (empty without crossings).
    """
    return "; ".join(f"{c.kind} {c.direction} {c.U:.4f}" for c in crossings)


def parse_crossings(text) -> list[tuple[str, str, float]]:
    """Read back :func:`format_crossings`.

    Parameters
    ----------
    text : str or None
        The ``crossings`` cell; a missing cell (NaN, None, blank) means no crossings.

    Returns
    -------
    list of (str, str, float)
        ``(kind, direction, U [-])`` per crossing, in the text's order.

    Raises
    ------
    ValueError
        If an item is not ``"<kind> <direction> <U>"``.
    """
    if not isinstance(text, str) or not text.strip():
        return []
    out = []
    for item in text.split(";"):
        parts = item.split()
        if len(parts) != 3:
            raise ValueError(f"invalid crossings item {item!r}: must be '<kind> <direction> <U>'")
        out.append((parts[0], parts[1], float(parts[2])))
    return out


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
