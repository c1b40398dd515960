"""LQR control laws for the models (Eqs. 7-12) and what the paper plots from them.

Derivation: paper/model.md §9-§11 (the paper's Eqs. 7-12).

The model's state space is in seconds. The weights Q and R of the quadratic cost are not
unit-free: the paper's Q = I, R = 1 weigh angles in rad and rates in rad per *time unit*,
and integrate over that time unit. ``weighting`` names the reading (an assumption of the
project, see its config):

a positive number ``omega_ref`` [rad/s]
    time ``tau = omega_ref t``: rates divided by ``omega_ref`` and the cost integrated over tau;
``"omega_h"``
    the same with ``omega_ref = omega_h``, the model's own time scale;
``"seconds"``
    the same with ``omega_ref = 1 rad/s``: rates in rad/s (1/s for ``h/b``), the cost integrated
    over seconds.

:func:`weighting_transform` is the one place these coordinates are made (paper/model.md, the
weighting conventions). The initial condition ``X0`` is read in the same units, or with its
rates in rad/s (``x0_rates="rad_per_s"``, :data:`X0_RATES`). Gains are always returned for the
model's own (seconds) states, so ``A + B G`` is the closed loop whatever the weighting.
"""
from __future__ import annotations

import numbers
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import pandas as pd

from ..linalg.cost_grid_kernel import cost_grid_from_coefficients
from ..physics.models import check_airspeed, check_model
from ..linalg.riccati import RiccatiSolution, solve_riccati
from ..physics.stability import SWEEP_POINTS, boundaries_table
from ..linalg.transmission_zeros import ChannelZeros, output_zeros

__all__ = [
    "WEIGHTINGS",
    "X0_RATES",
    "WeightingTransform",
    "weighting_time_scale",
    "weighting_transform",
    "LQRLaw",
    "CostGrid",
    "output_weights",
    "design_weights",
    "initial_state",
    "lqr_design",
    "cost_grid",
    "weighted_coefficients",
    "channel_zeros",
    "channels_zeros",
    "pole_zero_migration",
    "closed_loop_boundaries",
    "closed_loop_root_locus",
    "design_law",
]

#: Named weighting time scales; any positive number omega_ref [rad/s] is accepted as well.
WEIGHTINGS = ("omega_h", "seconds")
#: How the rates of X0 are read: per unit of the weighting's time tau, or in rad/s (converted).
X0_RATES = ("weighting", "rad_per_s")


@dataclass(frozen=True)
class LQRLaw:
    """A steady-state LQR law ``u = G x`` of a model, synthesised at ``U_des`` (:func:`lqr_design`).

    The Riccati solve behind it is kept whole (``riccati``, in the weighting's coordinates);
    ``G`` and ``closed_loop_abscissa`` are mapped back to the model's own (seconds) states.

    Attributes
    ----------
    G : ndarray, shape (1, n)
        Gain on the model's states (seconds units) [rad of flap command per state unit];
        NaN on failure.
    J : float
        Optimal cost ``X0ᵀ P X0`` [-] (NaN on failure or without ``X0``).
    U_des : float
        Design airspeed ``U/(b omega_h)`` [-].
    weighting : str or float
        The weighting it was designed in (a name of :data:`WEIGHTINGS` or omega_ref [rad/s]).
    closed_loop_abscissa : float
        Largest real part of ``eig(A(U_des) + B G)`` [1/s].
    riccati : RiccatiSolution
        The checked solve in the weighting's coordinates: its ``P``, ``status``, ``method``,
        ``residual`` [-] and ``message`` (:func:`aeroservo.linalg.riccati.solve_riccati`).
    """

    G: np.ndarray
    J: float
    U_des: float
    weighting: str | float
    closed_loop_abscissa: float
    riccati: RiccatiSolution

    @property
    def P(self) -> np.ndarray:
        """Stabilising Riccati solution in the weighting's units, shape (n, n) (NaN on failure)."""
        return self.riccati.P

    @property
    def status(self) -> str:
        """One of :data:`aeroservo.linalg.lqr_status.LQR_STATUSES`."""
        return self.riccati.status

    @property
    def ok(self) -> bool:
        """True when the law is usable (:func:`aeroservo.linalg.lqr_status.is_usable_lqr_status`)."""
        return self.riccati.ok


@dataclass(frozen=True)
class CostGrid:
    """LQR cost over shear-centre positions and design airspeeds.

    Attributes
    ----------
    a_e : ndarray, shape (M,)
        Shear-centre positions of the grid [semichords from mid-chord].
    U_des : ndarray, shape (K,)
        Design airspeeds ``U/(b omega_h)`` of the grid [-].
    J : ndarray, shape (M, K)
        ``X0ᵀ P X0`` [-], NaN where the synthesis failed.
    status : ndarray of str, shape (M, K)
    """

    a_e: np.ndarray
    U_des: np.ndarray
    J: np.ndarray
    status: np.ndarray

    def frame(self) -> pd.DataFrame:
        """Tidy table ``a_e [-], U_des [-], J [-], status`` (a_e major)."""
        A, U = np.meshgrid(self.a_e, self.U_des, indexing="ij")
        return pd.DataFrame({"a_e [-]": A.ravel(), "U_des [-]": U.ravel(), "J [-]": self.J.ravel(),
                             "status": self.status.ravel()})


def _output_names(model) -> tuple[str, ...]:
    return model.coefficients().output_names


def output_weights(model, Q=None) -> np.ndarray:
    """The output weight matrix Q of Eq. 7a for ``model``.

    Parameters
    ----------
    Q : None, mapping, 1-D or 2-D array_like
        None: identity (the paper's choice). A mapping ``{output name: weight}`` changes
        those diagonal entries and leaves the rest at 1 (e.g. ``{"theta": Q_theta}``).
        A 1-D array is the diagonal; a 2-D array is used as it is [1/output unit**2].
    model : Airfoil or Aircraft
        Supplies the output names.
    """
    names = _output_names(check_model(model))
    if Q is None:
        return np.eye(len(names))
    if isinstance(Q, Mapping):
        unknown = sorted(set(Q) - set(names))
        if unknown:
            raise ValueError(f"invalid Q keys {unknown}: outputs are {list(names)}")
        diag = np.array([float(Q.get(n, 1.0)) for n in names])
        if np.any(diag < 0) or not np.all(np.isfinite(diag)):
            raise ValueError(f"invalid Q = {dict(Q)}: weights must be finite and >= 0")
        return np.diag(diag)
    Q = np.asarray(Q, dtype=float)
    return np.diag(Q) if Q.ndim == 1 else Q


def design_weights(model, design: Mapping, Q=None) -> tuple[np.ndarray, dict]:
    """The output weight matrix of a tailoring design, and its derivative in ``Q_theta``.

    The one place a design's ``Q_theta`` enters Q (for :func:`design_law` and
    :func:`aeroservo.design.sensitivity.law_sensitivity`).

    Parameters
    ----------
    model : Airfoil or Aircraft
    design : mapping
        A tailoring design; only its ``Q_theta`` [-] (weight on output ``theta``) is read.
    Q : see :func:`output_weights`
        Base weights, on which ``Q_theta`` replaces the ``theta`` entry.

    Returns
    -------
    Q : ndarray, shape (ny, ny)
        Output weight matrix [-] (a copy).
    dQ : dict of str to ndarray, shape (ny, ny)
        ``{"Q_theta": dQ/dQ_theta}`` when the design has ``Q_theta``, else empty.

    Raises
    ------
    ValueError
        If the design has ``Q_theta`` but the model has no output ``theta``.
    """
    weights = np.array(output_weights(model, Q), dtype=float)
    if "Q_theta" not in design:
        return weights, {}
    names = _output_names(model)
    if "theta" not in names:
        raise ValueError(f"invalid design key 'Q_theta': the model has no output 'theta' (outputs {list(names)})")
    i = names.index("theta")
    weights[i, i] = float(design["Q_theta"])
    derivative = np.zeros_like(weights)
    derivative[i, i] = 1.0
    return weights, {"Q_theta": derivative}


def initial_state(model, X0: Mapping[str, float], *, x0_rates: str = "weighting", weighting="omega_h") -> np.ndarray:
    """State vector in the weighting's units from ``{state name: value}``, all other states zero.

    Parameters
    ----------
    x0_rates : {"weighting", "rad_per_s"}
        ``"weighting"``: X0 is given in the weighting's units already; ``"rad_per_s"``: its
        rates are in rad/s (1/s for ``h/b``) and are divided by omega_ref.
    weighting : see :func:`weighting_time_scale`
    model : Airfoil or Aircraft
        Supplies the state names.
    X0 : mapping of str to float
        Initial value of named states [state units: h/b -, angles rad, rates as ``x0_rates`` says].
    """
    names = check_model(model).coefficients().state_names
    unknown = sorted(set(X0) - set(names))
    if unknown:
        raise ValueError(f"invalid X0 keys {unknown}: states are {list(names)}")
    if x0_rates not in X0_RATES:
        raise ValueError(f"invalid x0_rates = {x0_rates!r}: must be one of {X0_RATES}")
    x0 = np.array([float(X0.get(n, 0.0)) for n in names])
    return weighting_transform(model, weighting).S * x0 if x0_rates == "rad_per_s" else x0


def weighting_time_scale(model, weighting) -> float:
    """The time scale omega_ref [rad/s] of an LQR weighting (module docstring).

    Parameters
    ----------
    model : Airfoil or Aircraft
        Gives omega_h (``model.time_scale``) for ``"omega_h"``.
    weighting : {"omega_h", "seconds"} or float
        A name of :data:`WEIGHTINGS` or omega_ref itself [rad/s], finite and > 0.

    Raises
    ------
    ValueError
        For another name or a number that is not finite and positive.
    """
    if isinstance(weighting, str):
        if weighting not in WEIGHTINGS:
            raise ValueError(f"invalid weighting = {weighting!r}: must be one of {WEIGHTINGS} or omega_ref > 0 [rad/s]")
        return 1.0 if weighting == "seconds" else float(model.time_scale)
    if isinstance(weighting, bool) or not isinstance(weighting, numbers.Real) or not (np.isfinite(weighting) and weighting > 0):
        raise ValueError(f"invalid weighting = {weighting!r}: must be one of {WEIGHTINGS} or a finite omega_ref > 0 [rad/s]")
    return float(weighting)


@dataclass(frozen=True)
class WeightingTransform:
    """The coordinates an LQR weighting reads the model in: ``x_w = S x``, ``tau = omega_ref t``.

    Attributes
    ----------
    S : ndarray, shape (n,)
        Per-state scale: ``1/omega_ref`` [s/rad] on the rate states (``*_dot``), 1 elsewhere.
    omega_ref : float
        Time scale [rad/s] (``d/dtau = d/dt / omega_ref``).
    """

    S: np.ndarray
    omega_ref: float

    def state_matrix(self, A: np.ndarray) -> np.ndarray:
        """``S A S^-1 / omega_ref`` of one state matrix or a stack of them [1/tau]."""
        return self.S[:, None] * A / self.S[None, :] / self.omega_ref

    def input_matrix(self, B: np.ndarray) -> np.ndarray:
        """``S B / omega_ref`` of an input matrix (or its derivative) [1/tau]."""
        return self.S[:, None] * B / self.omega_ref

    def gain_in_seconds(self, G_w: np.ndarray) -> np.ndarray:
        """A gain on weighted states as a gain on the model's own states: ``G_w S``."""
        return G_w * self.S[None, :]


def weighting_transform(model, weighting) -> WeightingTransform:
    """:class:`WeightingTransform` of ``model``'s states under ``weighting``
    (:func:`weighting_time_scale`).

    Parameters
    ----------
    model : Airfoil or Aircraft
        Supplies the states and ``time_scale`` [rad/s].
    weighting : {"omega_h", "seconds"} or float
        A name or omega_ref [rad/s] (:func:`weighting_time_scale`).
    """
    w = weighting_time_scale(model, weighting)
    names = model.coefficients().state_names
    return WeightingTransform(np.array([1.0 / w if n.endswith("_dot") else 1.0 for n in names]), w)


def lqr_design(model, U_des: float, Q=None, R: float = 1.0, *, X0=None, weighting: str | float = "omega_h",
               x0_rates: str = "weighting") -> LQRLaw:
    """Steady-state LQR law at design airspeed ``U_des`` (Eqs. 7-10).

    Parameters
    ----------
    model : Airfoil or Aircraft
    U_des : float
        Design airspeed ``U/(b omega_h)`` [-].
    Q : see :func:`output_weights`
    R : float
        Control weight [-], > 0.
    X0 : mapping of state name to value, optional
        Initial state for ``J = X0ᵀ P X0``; J is NaN when omitted.
    weighting : {"omega_h", "seconds"} or float
        Units in which Q, R and X0 are read: a name or omega_ref [rad/s] (module docstring).
    x0_rates : {"weighting", "rad_per_s"}
        How the rates of X0 are read (:func:`initial_state`).

    Returns
    -------
    LQRLaw
        Never raises for numerical trouble: a failed synthesis has NaN G/P/J and a status.

    Raises
    ------
    TypeError
        If ``model`` is not a model.
    ValueError
        If ``U_des`` is not a finite airspeed >= 0.
    """
    U_des = check_airspeed(U_des, "U_des")
    cs = check_model(model).coefficients()
    t = weighting_transform(model, weighting)
    res = solve_riccati(t.state_matrix(cs.A(float(U_des))), t.input_matrix(cs.B), cs.C, output_weights(model, Q), R)
    G = t.gain_in_seconds(res.G)
    J = res.cost(initial_state(model, X0, x0_rates=x0_rates, weighting=weighting)) if X0 is not None else float("nan")
    abscissa = res.closed_loop_abscissa * t.omega_ref
    return LQRLaw(G, J, float(U_des), weighting, abscissa, res)


def cost_grid(model, a_e, U_des, Q=None, R: float = 1.0, *, X0, weighting: str | float = "omega_h",
              workers: int = 1, x0_rates: str = "weighting") -> CostGrid:
    """LQR cost J over shear-centre positions and design airspeeds (Figs. 3 and 5).

    Builds ``A(U)`` from the exact polynomial coefficients of each structure and solves
    the whole grid's Riccati equations in batches (:func:`aeroservo.linalg.cost_grid_kernel.cost_grid_from_coefficients`).

    Parameters
    ----------
    model : Airfoil or Aircraft
        Base model; its ``a_e`` is replaced by each grid value.
    a_e, U_des : 1-D array_like
        Shear-centre positions [-] and design airspeeds [-].
    X0 : mapping of state name to value
        Read as ``x0_rates`` says (:func:`initial_state`).
    workers : int
        Processes over the a_e axis (results identical to ``workers=1``).
    Q, R, weighting, x0_rates
        As in :func:`lqr_design`.
    """
    check_model(model)
    a_e = np.asarray(a_e, dtype=float)
    U_des = np.asarray(check_airspeed(U_des, "U_des"), dtype=float)
    if a_e.ndim != 1 or U_des.ndim != 1 or not a_e.size or not U_des.size:
        raise ValueError("a_e and U_des must be non-empty 1-D arrays")
    A0, A1, A2, B, C = weighted_coefficients(model, a_e, weighting)
    J, status = cost_grid_from_coefficients(A0, A1, A2, B, C, output_weights(model, Q), R,
                                            U_des, initial_state(model, X0, x0_rates=x0_rates, weighting=weighting),
                                            workers=workers)
    return CostGrid(a_e, U_des, J, status)


def weighted_coefficients(model, a_e, weighting: str | float = "omega_h"):
    """Stacks of ``A0, A1, A2, B`` over shear-centre positions, in the weighting's coordinates.

    Parameters
    ----------
    model : Airfoil or Aircraft
        Base model.
    a_e : array_like, shape (M,)
        Shear-centre positions [semichords from mid-chord].
    weighting : {"omega_h", "seconds"} or float
        A name or omega_ref [rad/s] (:func:`weighting_time_scale`).

    Returns
    -------
    A0, A1, A2 : ndarray, shape (M, n, n)
    B : ndarray, shape (M, n, 1)
    C : ndarray, shape (ny, n)
        The grids' raw material: ``A_w(U) = A0 + U A1 + U**2 A2`` for ``model.with_(a_e=a_e[i])``.
    """
    t = weighting_transform(check_model(model), weighting)
    coeffs = [model.with_(a_e=float(x)).coefficients() for x in np.asarray(a_e, dtype=float)]
    A0, A1, A2 = (t.state_matrix(np.stack([getattr(c, k) for c in coeffs])) for k in ("A0", "A1", "A2"))
    B = np.stack([t.input_matrix(c.B) for c in coeffs])
    return A0, A1, A2, B, coeffs[0].C


def channel_zeros(model, U: float, output: str) -> ChannelZeros:
    """Zeros of one output channel of ``C (sI - A)^-1 B`` (Eq. 11) at airspeed ``U`` [1/s].

    Parameters
    ----------
    output : str
        A state name of the model (e.g. ``"theta"``, ``"h"``, ``"alpha_e"``).
    model : Airfoil or Aircraft
        Anything with ``coefficients()`` (:func:`aeroservo.physics.models.check_model`).
    U : float
        Airspeed ``U/(b omega_h)`` [-].
    """
    return channels_zeros(model, U, [output])[0]


def channels_zeros(model, U: float, outputs) -> list[ChannelZeros]:
    """:func:`channel_zeros` of several outputs at one airspeed, the work on ``A(U), B`` shared
    (:func:`aeroservo.linalg.transmission_zeros.output_zeros`; each result as from its own call).

    Parameters
    ----------
    model : Airfoil or Aircraft
    U : float
        Airspeed ``U/(b omega_h)`` [-].
    outputs : sequence of str
        State names of the model, one channel each.
    """
    U = check_airspeed(U)
    cs = check_model(model).coefficients()
    bad = [o for o in outputs if o not in cs.state_names]
    if bad:
        raise ValueError(f"invalid output = {bad[0]!r}: must be one of {list(cs.state_names)}")
    C = np.eye(len(cs.state_names))[[cs.state_names.index(o) for o in outputs]]
    return output_zeros(cs.A(float(U)), cs.B, C)


def pole_zero_migration(model, U_values, outputs) -> pd.DataFrame:
    """Open-loop poles and channel zeros as they move with airspeed (Figs. 4, 8, 12).

    Parameters
    ----------
    model : Airfoil or Aircraft
        Open-loop structure.
    U_values : array_like
        Airspeeds ``U/(b omega_h)`` [-].
    outputs : sequence of str
        Output channels whose zeros are traced (:func:`aeroservo.linalg.transmission_zeros.channel_zeros`).

    Returns
    -------
    DataFrame
        Columns ``U [-]``, ``kind`` (pole or zero), ``channel`` (output name; "" for poles),
        ``real [1/s]``, ``imag [1/s]``, ``verified`` (zeros checked by transfer-function
        evaluation and the zero dynamics; poles always True).
    """
    cs = check_model(model).coefficients()
    rows = []
    for U in np.atleast_1d(check_airspeed(U_values, "U_values")):
        for lam in np.linalg.eigvals(cs.A(U)):
            rows.append((U, "pole", "", lam.real, lam.imag, True))
        for out, z in zip(outputs, channels_zeros(model, U, outputs)):
            rows.extend((U, "zero", out, s.real, s.imag, bool(v)) for s, v in zip(z.zeros, z.verified))
    frame = pd.DataFrame(rows, columns=["U [-]", "kind", "channel", "real [1/s]", "imag [1/s]", "verified"])
    # The two members of a complex pair can differ in the last bits of their real parts, so that
    # sorting on the raw real part orders the pair by rounding noise, which differs between BLAS
    # builds. Sorting on the real part rounded to 10 significant digits, then on the imaginary
    # part, puts every pair in the same row order on every build.
    key = frame["real [1/s]"].map(lambda x: float(f"{x:.10g}"))
    order = frame.assign(_real=key).sort_values(["U [-]", "kind", "channel", "_real", "imag [1/s]"],
                                                kind="stable").index
    return frame.loc[order].reset_index(drop=True)


def closed_loop_boundaries(models, labels, U_des: float, U_max: float, Q=None, R: float = 1.0, *,
                           X0=None, weighting: str | float = "omega_h", x0_rates: str = "weighting",
                           sweep_points: int = SWEEP_POINTS):
    """Stability boundaries with the law designed at ``U_des`` held fixed as U varies (Fig. 6).

    Returns the two tables of :func:`aeroservo.physics.stability.boundaries_table`; the summary gains
    ``U_des [-]``, ``J [-]`` and ``lqr_status`` columns. Where the synthesis failed, the
    model's boundaries are not computed: its summary row has NaN speeds and the status.

    Parameters
    ----------
    models : sequence of Airfoil or Aircraft
        The structures, each with its own law.
    labels : sequence of dict
        Columns identifying each model, one dict per model (:func:`aeroservo.physics.stability.boundaries_table`).
    U_des : float
        Design airspeed of every law ``U/(b omega_h)`` [-].
    U_max : float
        Upper end of the airspeed range [-].
    Q, R, X0, weighting, x0_rates
        As in :func:`lqr_design`.
    sweep_points : int
        Points of each model's cross-checking sweep.
    """
    models = [check_model(m, f"models[{i}]") for i, m in enumerate(models)]
    designs = [lqr_design(m, U_des, Q, R, X0=X0, weighting=weighting, x0_rates=x0_rates) for m in models]
    good = [i for i, d in enumerate(designs) if d.ok]
    crossings, summary = boundaries_table([models[i] for i in good], [labels[i] for i in good], U_max,
                                          gains=[designs[i].G for i in good], sweep_points=sweep_points)
    summary.index = good
    full = pd.DataFrame([dict(lab) for lab in labels])
    for col in summary.columns:
        if col not in full:
            full[col] = summary[col]
    full["U_des [-]"] = float(U_des)
    full["J [-]"] = [d.J for d in designs]
    full["lqr_status"] = [d.status for d in designs]
    return crossings, full


def closed_loop_root_locus(model, G, U_values) -> pd.DataFrame:
    """Eigenvalues of ``A(U) + B G`` for a fixed gain as U varies (velocity root locus, Figs. 9, 13).

    Parameters
    ----------
    model : Airfoil or Aircraft
        The structure the gain acts on.
    G : array_like, shape (1, n)
        Fixed state-feedback gain of ``u = G x`` [rad per state unit].
    U_values : array_like
        Airspeeds ``U/(b omega_h)`` [-].

    Returns
    -------
    DataFrame
        Columns ``U [-]``, ``real [1/s]``, ``imag [1/s]``, one row per eigenvalue.
    """
    cs = check_model(model).coefficients()
    G = np.atleast_2d(np.asarray(G, dtype=float))
    U = np.asarray(check_airspeed(U_values, "U_values"), dtype=float)
    ev = np.linalg.eigvals(cs.A(U) + cs.B @ G)
    order = np.lexsort((ev.imag, ev.real), axis=-1)
    ev = np.take_along_axis(ev, order, axis=-1)
    return pd.DataFrame({"U [-]": np.repeat(U, ev.shape[1]), "real [1/s]": ev.real.ravel(),
                         "imag [1/s]": ev.imag.ravel()})


def design_law(model, design: Mapping, Q=None, R: float = 1.0, *, weighting: str | float = "omega_h"):
    """The structure and LQR law a tailoring design stands for.

    Parameters
    ----------
    design : mapping
        ``a_e`` (and ``x_bar`` for the aircraft) set the structure; ``U_des`` the design speed;
        ``Q_theta`` (aircraft) the weight on output ``theta``, on top of ``Q``.
    model : Airfoil or Aircraft
        Base structure.
    Q, R, weighting
        As in :func:`lqr_design`.

    Returns
    -------
    model : Airfoil or Aircraft
        The modified structure.
    law : LQRLaw
    """
    structure = {k: float(design[k]) for k in ("a_e", "x_bar") if k in design}
    designed = check_model(model).with_(**structure)
    weights, _ = design_weights(designed, design, Q)
    return designed, lqr_design(designed, float(design["U_des"]), weights, R, weighting=weighting)
