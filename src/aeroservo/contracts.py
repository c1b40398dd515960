"""Data contracts: the names and text formats that one module writes and another reads back.

Everything here is spelled once:

- what a crossing's ``kind`` and ``direction`` mean for the count of unstable eigenvalues
  (:func:`unstable_step`), read by :mod:`aeroservo.stability` and the claims.

The ids of the data tables are defined with the tables' records, in :mod:`aeroservo.catalogue`.
A tailoring history's columns (the per-speed ``F_s(U=<u>) [-]``, ..., the ``crossings`` text) are
its own: :mod:`aeroservo.tailoring_history` builds and reads them.
"""
from __future__ import annotations

from collections.abc import Mapping

__all__ = ["unstable_step"]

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
