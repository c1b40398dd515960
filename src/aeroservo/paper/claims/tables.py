"""What the checks share in reading the pipeline's tables: the ids of the tables several checks
read, the frequency thresholds that tell the modes apart, and small reading helpers.
"""
from __future__ import annotations

import math
from collections.abc import Mapping

import numpy as np
import pandas as pd


AIRFOIL_OPEN = "fig06_open_loop_boundaries"
AIRFOIL_OPEN_CROSSINGS = "fig06_open_loop_crossings"
AIRFOIL_HISTORY = "fig07_airfoil_history"
AIRCRAFT_HISTORY = "fig10_aircraft_history"
#: Frequencies below this multiple of omega_h are body-freedom (pitch) modes; the elastic
#: (bending-torsion) flutter of the section is near 1.4 omega_h, the body-freedom flutter
#: between 0.2 and 0.7 omega_h (Fig. 2 data).
BODY_FREEDOM_MAX = 0.8
#: Upper frequency of the elastic modes (the actuator pair is near 4.3 omega_h).
ELASTIC_MAX = 3.0
#: Frequencies above this multiple of omega_h make a pole oscillatory (Fig. 12's open-loop flutter).
OSCILLATORY_MIN = 0.05


def fmt(x: float, digits: int = 2) -> str:
    """A number as the checks write it: fixed-point, or ``nan``, ``inf``, ``-inf``.

    Parameters
    ----------
    x : float or None
        The number [its unit]; None reads ``nan``.
    digits : int
        Digits after the point.

    Returns
    -------
    str
    """
    if x is None or (isinstance(x, float) and math.isnan(x)):
        return "nan"
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    return f"{x:.{digits}f}"


def plunge_frequency(context: Mapping) -> float:
    """The airfoil's plunge frequency ``omega_h`` [rad/s] of a claims context, the unit of the
    checks' frequency thresholds.

    Parameters
    ----------
    context : mapping
        :func:`aeroservo.paper.claims.claim_context`.

    Returns
    -------
    float

    Raises
    ------
    ValueError
        If the context lacks ``omega_h``.
    """
    try:
        return float(context["omega_h"])
    except KeyError:
        raise ValueError("claims context lacks 'omega_h' (airfoil.omega_h of the config) [rad/s]") from None


def rows_nearest(frame: pd.DataFrame, column: str, value: float) -> pd.DataFrame:
    """Rows whose ``column`` is the grid value nearest to ``value``.

    Parameters
    ----------
    frame : DataFrame
        A table.
    column : str
        One of its columns, on a grid.
    value : float
        The wanted value [the column's unit].

    Returns
    -------
    DataFrame
        The rows at that grid value.
    """
    values = frame[column].to_numpy(dtype=float)
    nearest = values[np.argmin(np.abs(values - value))]
    return frame[frame[column] == nearest]
