"""Checks of the matrix-level arguments of the Riccati, cost-grid and zero solvers.

Every function returns a clean float array or raises :class:`ValueError` naming the
offending argument and what it must be, so that the numerical code behind them can
assume finite, real, correctly shaped input.
"""

from __future__ import annotations

import numpy as np

__all__ = ["real_array", "square_matrix", "input_matrix", "lqr_weights", "state_vector"]


def real_array(x, name: str) -> np.ndarray:
    """``x`` as a finite real float array, or a ValueError naming ``name``.

    Parameters
    ----------
    x : array_like
        Numeric (or boolean) values, any shape [caller's units].
    name : str
        Argument name used in the error message.

    Returns
    -------
    ndarray of float
        A copy of ``x``.
    """
    arr = np.asarray(x)
    if arr.dtype == object or not (np.issubdtype(arr.dtype, np.number) or arr.dtype == bool):
        raise ValueError(f"{name} must be a numeric array, got dtype {arr.dtype}")
    if np.iscomplexobj(arr):
        raise ValueError(f"{name} must be real, got a complex array")
    arr = arr.astype(float)
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} contains non-finite entries (NaN or inf)")
    return arr


def square_matrix(x, name: str) -> np.ndarray:
    """``x`` as a non-empty, finite, real square matrix (see :func:`real_array`).

    Parameters
    ----------
    x : array_like, shape (n, n)
        A state matrix, say [1/s].
    name : str
        Argument name used in the error message.
    """
    arr = real_array(x, name)
    if arr.ndim != 2 or arr.shape[0] != arr.shape[1] or arr.shape[0] == 0:
        raise ValueError(f"{name} must be a non-empty square 2-D array, got shape {arr.shape}")
    return arr


def input_matrix(B, n: int, name: str = "B", allow_stack: bool = False) -> np.ndarray:
    """An input matrix with ``n`` rows (a vector is one input column).

    Parameters
    ----------
    B : array_like, shape (n, m), (n,) or, with ``allow_stack``, (N, n, m)
        Input matrix [state units / (input units * s)].
    n : int
        Number of states.
    name : str, optional
        Argument name used in the error message.
    allow_stack : bool, optional
        Accept a stack of ``N`` input matrices.
    """
    arr = real_array(B, name)
    if arr.ndim == 1:  # a single input column given as a vector
        arr = arr[:, None]
    ok_ndim = (2, 3) if allow_stack else (2,)
    if arr.ndim not in ok_ndim or arr.shape[-2] != n or arr.shape[-1] == 0:
        raise ValueError(
            f"{name} must have shape (n, m){' or (N, n, m)' if allow_stack else ''} "
            f"with n = {n}, got shape {arr.shape}"
        )
    return arr


def lqr_weights(C, Q, R, n: int, m: int):
    """The weighted-output matrix and the weights of an LQR cost, checked and symmetrised.

    Parameters
    ----------
    C : array_like, shape (ny, n)
        Weighted-output matrix [output units / state units].
    Q : array_like, shape (ny, ny), or a scalar when ``ny == 1``
        Symmetric positive semi-definite output weight [-].
    R : float or array_like, shape (m, m)
        Positive (definite) input weight [-]; a scalar means ``R * I``.
    n, m : int
        Numbers of states and inputs.

    Returns
    -------
    C, Q, R : ndarray
        Float arrays; ``Q`` and ``R`` exactly symmetric, ``R`` of shape (m, m).
    """
    C = real_array(C, "C")
    if C.ndim != 2 or C.shape[1] != n or C.shape[0] == 0:
        raise ValueError(f"C must have shape (ny, n) with n = {n}, got shape {C.shape}")
    ny = C.shape[0]
    Q = real_array(Q, "Q")
    if Q.ndim == 0 and ny == 1:
        Q = Q.reshape(1, 1)
    if Q.shape != (ny, ny):
        raise ValueError(f"Q must have shape (ny, ny) = ({ny}, {ny}), got shape {Q.shape}")
    q_scale = max(np.linalg.norm(Q, "fro"), np.finfo(float).tiny)
    if np.linalg.norm(Q - Q.T, "fro") > 1e-10 * q_scale:
        raise ValueError("Q must be symmetric")
    Q = 0.5 * (Q + Q.T)
    if np.linalg.eigvalsh(Q).min() < -1e-10 * q_scale:
        raise ValueError("Q must be positive semi-definite")
    R = real_array(R, "R")
    if R.ndim == 0 or (R.size == 1 and m == 1):
        r = float(R.reshape(()))
        if r <= 0.0:
            raise ValueError(f"R must be positive, got {r}")
        R = np.full((m, m), 0.0)
        np.fill_diagonal(R, r)
    else:
        if R.shape != (m, m):
            raise ValueError(f"R must be a positive scalar or an (m, m) = ({m}, {m}) array, got shape {R.shape}")
        if np.linalg.norm(R - R.T, "fro") > 1e-10 * np.linalg.norm(R, "fro"):
            raise ValueError("R must be symmetric")
        R = 0.5 * (R + R.T)
        try:
            np.linalg.cholesky(R)
        except np.linalg.LinAlgError:
            raise ValueError("R must be positive definite") from None
    return C, Q, R


def state_vector(X0, n: int) -> np.ndarray:
    """An initial state of ``n`` finite real entries.

    Parameters
    ----------
    X0 : array_like, shape (n,)
        Initial state [state units].
    n : int
        Number of states.
    """
    x0 = real_array(X0, "X0")
    if x0.shape != (n,):
        raise ValueError(f"X0 must have shape (n,) = ({n},), got shape {x0.shape}")
    return x0
