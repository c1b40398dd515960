"""Incompressible unsteady aerodynamics of a typical section with a trailing-edge flap.

Derivation: paper/model.md §4 (the loads) and §5 (the paper's Eqs. 2-3).

Everything here is aerodynamics alone, in semichord units: Theodorsen's geometric
T-functions, the exact lift-deficiency function C(k), R. T. Jones' two-term Wagner
approximation and the load coefficient matrices that the structural models assemble.

Conventions (Theodorsen, NACA Rep. 496, 1935; Theodorsen & Garrick, NACA Rep. 685, 1940):
lengths in semichords b from mid-chord, positive aft; plunge h positive down, pitch
alpha nose up, flap beta trailing edge down; lift positive up; each moment positive in
the sense of the coordinate it is conjugate to (pitch moment nose up, hinge moment
trailing edge down).
"""
from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import special

__all__ = [
    "TFunctions",
    "t_functions",
    "theodorsen_function",
    "WagnerApproximation",
    "JONES_WAGNER",
    "SectionLoads",
    "section_loads",
]


@dataclass(frozen=True)
class TFunctions:
    """Theodorsen's T-functions for hinge position ``c`` and elastic axis ``a`` [semichords].

    Attributes
    ----------
    c, a : float
        Hinge position and elastic axis [semichords from mid-chord].
    T1, T2, T3, T4, T5, T7, T8, T9, T10, T11, T12, T13, T14 : float
        Theodorsen's T-functions of ``c`` and ``a`` (NACA Rep. 496; paper/model.md §4) [-].
    """

    c: float
    a: float
    T1: float
    T2: float
    T3: float
    T4: float
    T5: float
    T7: float
    T8: float
    T9: float
    T10: float
    T11: float
    T12: float
    T13: float
    T14: float


def t_functions(c: float, a: float) -> TFunctions:
    """Theodorsen's geometric flap coefficients.

    Parameters
    ----------
    c : float
        Flap hinge position [semichords from mid-chord, aft positive], ``-1 < c < 1``.
    a : float
        Elastic axis (moment reference) position [semichords], ``-1 < a < 1``.

    Notes
    -----
    T9 carries ``sqrt(1 - c**2)**3 / 3``; a widely copied homework code has the
    first power there, which is wrong (Theodorsen 1935, Eq. list).
    """
    if not -1.0 < c < 1.0:
        raise ValueError(f"flap hinge c = {c!r} must satisfy -1 < c < 1")
    if not -1.0 < np.real(a) < 1.0:
        raise ValueError(f"elastic axis a = {a!r} must satisfy -1 < a < 1")
    s = np.sqrt(1.0 - c * c)
    A = np.arccos(c)
    T1 = -s * (2.0 + c * c) / 3.0 + c * A
    T2 = c * s * s - s * (1.0 + c * c) * A + c * A * A
    T3 = -(0.125 + c * c) * A * A + 0.25 * c * s * A * (7.0 + 2.0 * c * c) - 0.125 * s * s * (5.0 * c * c + 4.0)
    T4 = -A + c * s
    T5 = -s * s - A * A + 2.0 * c * s * A
    T7 = -(0.125 + c * c) * A + 0.125 * c * s * (7.0 + 2.0 * c * c)
    T8 = -s * (2.0 * c * c + 1.0) / 3.0 + c * A
    T9 = 0.5 * (s**3 / 3.0 + a * T4)
    T10 = s + A
    T11 = A * (1.0 - 2.0 * c) + s * (2.0 - c)
    T12 = s * (2.0 + c) - A * (2.0 * c + 1.0)
    T13 = 0.5 * (-T7 - (c - a) * T1)
    T14 = 1.0 / 16.0 + 0.5 * a * c
    return TFunctions(c, a, T1, T2, T3, T4, T5, T7, T8, T9, T10, T11, T12, T13, T14)


def theodorsen_function(k):
    """Theodorsen's lift-deficiency function C(k), exact, from Hankel functions.

    Parameters
    ----------
    k : float or array_like
        Reduced frequency ω b / U [-], ``k > 0``.

    Returns
    -------
    complex or ndarray of complex
        ``C(k) = H1(k) / (H1(k) + i H0(k))`` with H the Hankel functions of the second kind.
    """
    k = np.asarray(k, dtype=float)
    if np.any(k <= 0):
        raise ValueError("reduced frequency k must be > 0 (C(0) = 1 is the limit, not a value)")
    h0 = special.hankel2(0, k)
    h1 = special.hankel2(1, k)
    out = h1 / (h1 + 1j * h0)
    return out[()] if out.ndim == 0 else out


@dataclass(frozen=True)
class WagnerApproximation:
    """Exponential Wagner approximation ``phi(t) = 1 - sum A_i exp(-b_i t)``, t = U t / b.

    In the Laplace domain ``C(s) = 1 - sum A_i s / (s + b_i)`` (s nondimensional), so the
    lags of the paper's Eq. 4 are ``b_i``.

    Attributes
    ----------
    amplitudes : tuple of float
        ``A_i`` [-].
    lags : tuple of float
        ``b_i`` [-] (per unit of ``U t / b``), > 0.
    """

    amplitudes: tuple[float, ...]
    lags: tuple[float, ...]

    def __post_init__(self):
        if len(self.amplitudes) != len(self.lags) or not self.lags:
            raise ValueError("Wagner approximation needs as many amplitudes as lags (at least one)")
        if any(b <= 0 for b in self.lags):
            raise ValueError(f"Wagner lags must be > 0, got {self.lags}")
        if not 0.0 < sum(self.amplitudes) < 1.0:
            raise ValueError(f"Wagner amplitudes must sum to a value in (0, 1), got {sum(self.amplitudes)}")

    @property
    def steady_fraction(self) -> float:
        """``phi(0) = 1 - sum A_i``, the circulatory fraction present instantly [-]."""
        return 1.0 - float(sum(self.amplitudes))

    def wagner(self, t):
        """Wagner function φ at nondimensional time ``t`` [semichords travelled]."""
        t = np.asarray(t, dtype=float)
        return 1.0 - sum(A * np.exp(-b * t) for A, b in zip(self.amplitudes, self.lags))

    def lift_deficiency(self, s):
        """The approximation's C(s̄) at nondimensional Laplace variable ``s`` (``s = i k`` harmonic)."""
        s = np.asarray(s, dtype=complex)
        return 1.0 - sum(A * s / (s + b) for A, b in zip(self.amplitudes, self.lags))


#: R. T. Jones' two-term approximation (NACA Rep. 681, 1940), used by the paper's Ref. 16 lineage.
JONES_WAGNER = WagnerApproximation(amplitudes=(0.165, 0.335), lags=(0.0455, 0.3))


@dataclass(frozen=True)
class SectionLoads:
    """Theodorsen's loads on a section as coefficient matrices in its own coordinates.

    Coordinates ``xi = [h/b, alpha, beta]`` (``beta`` omitted for a section without flap).
    Generalised forces conjugate to ``xi`` (``-L b``, ``M_alpha``, ``M_beta``), divided by
    ``rho b**4``, for motion at ``Omega = U / b`` [1/s]::

        F = -M_nc xi'' - Omega D_nc xi' - Omega**2 K_nc xi + 2 Omega w * CQ
        Q = Omega * e_d @ xi + e_v @ xi'      (3/4-chord upwash / b, [1/s])

    where ``CQ`` is the lift-deficiency operator C applied to ``Q`` (C = 1 quasi-steady;
    exact C(k) harmonic; Wagner lag states in the time domain). ``w`` distributes the
    circulatory lift over the generalised forces.

    Attributes
    ----------
    M_nc, D_nc, K_nc : ndarray, shape (n, n)
        Noncirculatory mass, damping and stiffness coefficients [-] (n = 3, or 2 without flap).
    w : ndarray, shape (n,)
        Distribution of the circulatory lift over the generalised forces [-].
    e_d, e_v : ndarray, shape (n,)
        Upwash ``Q`` from displacements and from rates [-].
    """

    M_nc: np.ndarray
    D_nc: np.ndarray
    K_nc: np.ndarray
    w: np.ndarray
    e_d: np.ndarray
    e_v: np.ndarray


def section_loads(a: float, c: float | None = None) -> SectionLoads:
    """Load coefficient matrices of Theodorsen's section, elastic axis ``a``, hinge ``c``.

    Parameters
    ----------
    a : float
        Moment reference / elastic axis [semichords from mid-chord].
    c : float or None
        Flap hinge [semichords]; ``None`` for a section without a flap (two coordinates).

    Returns
    -------
    SectionLoads
        Matrices for ``xi = [h/b, alpha]`` or ``[h/b, alpha, beta]`` (see class docstring).
    """
    pi = np.pi
    if not -1.0 < np.real(a) < 1.0:  # real part: a complex-step perturbed a passes through
        raise ValueError(f"elastic axis a = {a!r} must satisfy -1 < a < 1")
    # Non-circulatory (apparent mass) part: L = rho b^2 [pi h'' + pi U a' - pi b a a''], etc.
    M = np.array([[pi, -pi * a], [-pi * a, pi * (0.125 + a * a)]])
    D = np.array([[0.0, pi], [0.0, pi * (0.5 - a)]])
    K = np.zeros((2, 2))
    w = np.array([-pi, pi * (a + 0.5)])
    e_d = np.array([0.0, 1.0])
    e_v = np.array([1.0, 0.5 - a])
    if c is None:
        return SectionLoads(M, D, K, w, e_d, e_v)

    t = t_functions(c, a)
    # Rows: -L (plunge), M_alpha, M_beta; columns: h/b, alpha, beta.  Each entry is the
    # coefficient after moving the load to the left-hand side (F = -M xi'' - ...).
    M = np.array([
        [pi, -pi * a, -t.T1],
        [-pi * a, pi * (0.125 + a * a), -(t.T7 + (c - a) * t.T1)],
        [-t.T1, 2.0 * t.T13, -t.T3 / pi],
    ])
    D = np.array([
        [0.0, pi, -t.T4],
        [0.0, pi * (0.5 - a), t.T1 - t.T8 - (c - a) * t.T4 + 0.5 * t.T11],
        [0.0, -2.0 * t.T9 - t.T1 + t.T4 * (a - 0.5), -t.T4 * t.T11 / (2.0 * pi)],
    ])
    K = np.array([
        [0.0, 0.0, 0.0],
        [0.0, 0.0, t.T4 + t.T10],
        [0.0, 0.0, (t.T5 - t.T4 * t.T10) / pi],
    ])
    w = np.array([-pi, pi * (a + 0.5), -0.5 * t.T12])
    e_d = np.array([0.0, 1.0, t.T10 / pi])
    e_v = np.array([1.0, 0.5 - a, t.T11 / (2.0 * pi)])
    return SectionLoads(M, D, K, w, e_d, e_v)
