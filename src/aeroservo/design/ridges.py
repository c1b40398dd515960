"""Where a cost map has its ridge: one definition for the claims and the sweeps.

Pure and light (numpy only), so that :mod:`aeroservo.paper.claims` and :mod:`aeroservo.pipeline.sweeps` share it
without one depending on the other (a change to a claim check must not rerun the sweeps).
"""
from __future__ import annotations

import math

import numpy as np

__all__ = ["ridge_speed"]


def ridge_speed(J, U) -> float:
    """Design speed of a cost ridge: the highest interior local maximum of J along U.

    The paper (Fig. 3) names *regions of high cost*, so among several bumps of J(U_des) the
    ridge is the highest one, not the first.

    Parameters
    ----------
    J : 1-D array_like
        LQR cost along the design-speed grid [-].
    U : 1-D array_like
        The design speeds, increasing [-].

    Returns
    -------
    float
        The U of the ridge [-]; NaN when J has no interior local maximum.
    """
    J = np.asarray(J, dtype=float)
    inner = np.flatnonzero((J[1:-1] > J[:-2]) & (J[1:-1] > J[2:])) + 1
    return float(np.asarray(U, dtype=float)[inner[np.argmax(J[inner])]]) if inner.size else math.nan
