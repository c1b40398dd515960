"""Structural models: the three-DOF airfoil and the four-DOF pitching aircraft.

Derivation: paper/model.md §2-§8 (the paper's Eqs. 1 and 4-6).

Both models produce the paper's state-space form (Eq. 6) ``x' = A(U) x + B u`` with time in
seconds, ``u = beta_c`` the commanded flap angle [rad], and the nondimensional airspeed
``U = U / (b omega_h)``. Because every aerodynamic term is a monomial in ``U/b``, the
system matrix is an exact quadratic ``A(U) = A0 + U A1 + U**2 A2`` for fixed structure;
:meth:`Airfoil.coefficients` returns the three matrices so that grids over airspeed
need no Python loop.

Units and coordinates: plunge ``h`` is divided by the wing semichord ``b`` (positive down),
angles in rad (pitch nose up, flap trailing edge down), rates in 1/s and rad/s. The plunge is
measured at the design shear centre (``plunge_reference="shear_centre"``) or at mid-chord
(``"mid_chord"``): a change of generalised coordinates ``h_sc = h_mid + a_e alpha_e`` applied
before assembly (paper/model.md §3), which leaves every eigenvalue as it is and makes ``B``
independent of ``a_e`` and ``x_bar``.
Generalised forces are divided by ``m b**2`` (``m`` the wing mass per span).

Aerodynamic lag states (Eq. 4): with ``lag_realisation="minimal"`` each lifting surface
gets one state per Wagner lag, ``z_i' = b_i (U/b) (Q - z_i)`` with ``Q`` the 3/4-chord
upwash divided by b [1/s]; with ``"roger"`` one state vector per lag holds
``s/(s + b_i U/b)`` applied to the surface's coordinates (the paper's Roger form), which
adds poles at ``-b_i U/b`` that are uncontrollable or unobservable.
"""
from __future__ import annotations

import numbers
from collections import OrderedDict
from collections.abc import Mapping
from dataclasses import dataclass, field, replace
from functools import cached_property

import numpy as np

from .theodorsen import JONES_WAGNER, WagnerApproximation, section_loads

__all__ = [
    "Airfoil",
    "Aircraft",
    "PolynomialStateSpace",
    "STIFFNESS_CONVENTIONS",
    "LAG_REALISATIONS",
    "PLUNGE_REFERENCES",
    "TAIL_AERODYNAMICS",
    "check_model",
    "check_airspeed",
    "DesignRange",
    "design_ranges",
    "check_design",
]

#: ``"fixed_stiffness"``: K_alpha stays the reference section's as a_e moves (mass and stiffness
#: fixed); ``"fixed_frequency"``: omega_alpha stays 100 rad/s about every a_e.
STIFFNESS_CONVENTIONS = ("fixed_stiffness", "fixed_frequency")
LAG_REALISATIONS = ("minimal", "roger")
#: Where the plunge coordinate ``h`` is measured: at the design shear centre ``a_e`` (where the
#: plunge spring acts) or at mid-chord (where the mass data are given), paper/model.md §3, §16.16.
PLUNGE_REFERENCES = ("shear_centre", "mid_chord")
#: ``"unsteady"``: the tail is a Theodorsen section with its own Wagner lag states;
#: ``"quasi_steady"``: C(k) = 1 on the tail (no lag states).
TAIL_AERODYNAMICS = ("unsteady", "quasi_steady")


@dataclass(frozen=True)
class PolynomialStateSpace:
    """``x' = (A0 + U A1 + U**2 A2) x + B u``, ``y = C x``; time in seconds.

    Attributes
    ----------
    A0, A1, A2 : ndarray, shape (n, n)
        Coefficients of the system matrix in powers of the nondimensional airspeed
        ``U = U/(b omega_h)`` [1/s].
    B : ndarray, shape (n, 1)
        Input matrix for the commanded flap angle [1/s**2 per rad in the rate rows].
    C : ndarray, shape (ny, n)
        Selects every non-aerodynamic state (the paper's C: identity with the
        aerodynamic lag states removed) [-].
    state_names, output_names : tuple of str
    unobservable : ndarray of shape (n, k), or None
        An orthonormal basis [-] of states that no other state and no output sees: each of
        ``A0, A1, A2`` maps their span into itself and ``C`` is zero on it, so their eigenvalues
        are those of the ``k x k`` block alone (Roger's extra lag states, paper/model.md §6). None
        when there are none, or for a complex-stepped state space.
    """

    A0: np.ndarray
    A1: np.ndarray
    A2: np.ndarray
    B: np.ndarray
    C: np.ndarray
    state_names: tuple[str, ...]
    output_names: tuple[str, ...]
    unobservable: np.ndarray | None = None

    def read_only(self) -> "PolynomialStateSpace":
        """This state space with its arrays made read-only, so that a shared copy cannot be changed."""
        for matrix in (self.A0, self.A1, self.A2, self.B, self.C, self.unobservable):
            if matrix is not None:
                matrix.setflags(write=False)
        return self

    def A(self, U):
        """System matrix at airspeed(s) ``U``; an array of speeds gives a stack (..., n, n)."""
        U = np.asarray(U, dtype=float)[..., None, None]
        return self.A0 + U * self.A1 + U * U * self.A2

    def dA_dU(self, U):
        """Derivative of the system matrix with respect to the nondimensional airspeed."""
        return self.A1 + 2.0 * float(U) * self.A2


# --------------------------------------------------------------------------------------------
# Assembly shared by both models: mass and stiffness in generalised coordinates q, lifting
# surfaces given by a kinematic map xi = T q into their own coordinates.
# --------------------------------------------------------------------------------------------


@dataclass(frozen=True)
class _Surface:
    name: str
    T: np.ndarray  # (n_xi, n_q): own coordinates [h/b_s, alpha(, beta)] from q
    ratio: float  # semichord / wing semichord
    a: float  # moment reference of its loads [own semichords]
    c: float | None  # flap hinge, None without flap
    wagner: WagnerApproximation | None  # None: quasi-steady, C = 1
    coordinate_names: tuple[str, ...]


def _surface_terms(mass, stiffness, surfaces, mu, omega_h, lag_realisation, nq, dtype):
    """Structural plus aerodynamic terms by power of U, and the lag-state blocks of all surfaces.

    Returns ``(M, Kq, Dq, E_blocks, lag_rows, lag_names)`` as used by :func:`_assemble`.
    """
    # Second-order terms by power p of U: M q'' = sum_p U^p (-Kp q - Dp q' + Ep lag)
    M = np.array(mass, dtype=dtype)
    Kq = [np.array(stiffness, dtype=dtype), np.zeros((nq, nq), dtype), np.zeros((nq, nq), dtype)]
    Dq = [np.zeros((nq, nq), dtype) for _ in range(3)]
    E_blocks: list[list[np.ndarray]] = []  # per lag block: coefficient by power
    # Lag dynamics by power: lag' = sum_p U^p (Lq q + Lv q' + Ll lag)
    lag_rows: list[dict] = []
    lag_names: list[str] = []

    for s in surfaces:
        loads = section_loads(s.a, s.c)
        kappa = s.ratio**4 / (np.pi * mu)  # loads scale with rho b_s^4; normalised by m b^2
        w_per_U = omega_h / s.ratio  # U_s / b_s = U omega_h / ratio
        T = s.T
        M = M + kappa * T.T @ loads.M_nc @ T
        Dq[1] = Dq[1] + kappa * w_per_U * T.T @ loads.D_nc @ T
        Kq[2] = Kq[2] + kappa * w_per_U**2 * T.T @ loads.K_nc @ T
        # circulatory force 2 (U/b_s) kappa T^T w * CQ
        Tw = 2.0 * kappa * w_per_U * (T.T @ loads.w)[:, None]
        ed = (loads.e_d @ T)[None, :]
        ev = (loads.e_v @ T)[None, :]
        if s.wagner is None:
            Kq[2] = Kq[2] - w_per_U * Tw @ ed
            Dq[1] = Dq[1] - Tw @ ev
            continue
        A_i, b_i = s.wagner.amplitudes, s.wagner.lags
        phi0 = s.wagner.steady_fraction
        if lag_realisation == "minimal":
            # CQ = phi0 Q + sum A_i z_i,  z_i' = b_i (U/b_s)(Q - z_i)
            Kq[2] = Kq[2] - phi0 * w_per_U * Tw @ ed
            Dq[1] = Dq[1] - phi0 * Tw @ ev
            for i, (Ai, bi) in enumerate(zip(A_i, b_i)):
                E_blocks.append([np.zeros((nq, 1), dtype), Ai * Tw, np.zeros((nq, 1), dtype)])
                lag_rows.append({
                    "Lq": [None, None, bi * w_per_U**2 * ed],
                    "Lv": [None, bi * w_per_U * ev, None],
                    "Ll": [None, -bi * w_per_U * np.eye(1), None],
                })
                lag_names.append(f"lag_{s.name}_{i + 1}")
        else:
            # Roger: v_i = s/(s + b_i U/b_s) xi,  CQ = (U/b_s) ed xi + phi0 ev xi' - sum A_i (U/b_s)(ed - b_i ev) v_i
            Kq[2] = Kq[2] - w_per_U * Tw @ ed
            Dq[1] = Dq[1] - phi0 * Tw @ ev
            n_xi = T.shape[0]
            for i, (Ai, bi) in enumerate(zip(A_i, b_i)):
                g = (loads.e_d - bi * loads.e_v)[None, :]
                E_blocks.append([np.zeros((nq, n_xi), dtype), np.zeros((nq, n_xi), dtype), -Ai * w_per_U * Tw @ g])
                lag_rows.append({
                    "Lq": [None, None, None],
                    "Lv": [np.asarray(T, dtype), None, None],
                    "Ll": [None, -bi * w_per_U * np.eye(n_xi), None],
                    "load": g[0],  # the loads see v_i only through g . v_i
                })
                lag_names.extend(f"lag_{s.name}_{i + 1}_{nm}" for nm in s.coordinate_names)
    return M, Kq, Dq, E_blocks, lag_rows, lag_names


def _assemble(
    mass: np.ndarray,
    stiffness: np.ndarray,
    coordinate_names: tuple[str, ...],
    flap_index: int,
    surfaces: list[_Surface],
    mu: float,
    omega_h: float,
    omega_beta: float,
    actuator_damping: float,
    lag_realisation: str,
) -> PolynomialStateSpace:
    """Build A0, A1, A2, B, C from structure and surfaces (see the module docstring).

    Written without float() casts on parameters so that a complex-step derivative with
    respect to a structural parameter passes through exactly.
    """
    nq = len(coordinate_names)
    dtype = np.result_type(mass, stiffness, *[s.T for s in surfaces], float)
    M, Kq, Dq, E_blocks, lag_rows, lag_names = _surface_terms(
        mass, stiffness, surfaces, mu, omega_h, lag_realisation, nq, dtype)

    sizes = [blk[0].shape[1] for blk in E_blocks]
    n_lag = int(sum(sizes))
    n = 2 * nq + n_lag
    A = [np.zeros((n, n), dtype) for _ in range(3)]
    B = np.zeros((n, 1), dtype)

    # Irreversible flap: beta'' = omega_beta^2 (u - beta) - 2 zeta omega_beta beta' (Eq. 5, unit static gain)
    fi = flap_index
    act_q = np.zeros(nq, dtype)
    act_q[fi] = -omega_beta**2
    act_v = np.zeros(nq, dtype)
    act_v[fi] = -2.0 * actuator_damping * omega_beta
    struct = [i for i in range(nq) if i != fi]
    Mss = M[np.ix_(struct, struct)]
    Msb = M[struct, fi]

    q, v = slice(0, nq), slice(nq, 2 * nq)
    for p in range(3):
        A[p][q, v] = np.eye(nq) if p == 0 else 0.0
    A[0][nq + fi, q] = act_q
    A[0][nq + fi, v] = act_v
    B[nq + fi, 0] = omega_beta**2

    # Structural rows: Mss q_s'' = sum_p U^p(...)_s - Msb beta''
    solve = lambda rhs: np.linalg.solve(Mss, rhs)  # noqa: E731 - local shorthand
    rows = [nq + i for i in struct]
    for p in range(3):
        rhs_q = -Kq[p][struct, :]
        rhs_v = -Dq[p][struct, :]
        if p == 0:
            rhs_q = rhs_q - np.outer(Msb, act_q)
            rhs_v = rhs_v - np.outer(Msb, act_v)
        A[p][np.ix_(rows, range(nq))] = solve(rhs_q)
        A[p][np.ix_(rows, range(nq, 2 * nq))] = solve(rhs_v)
    B[rows, 0] = solve(-Msb * omega_beta**2)

    start = 2 * nq
    unobservable = []
    for blk, lr, size in zip(E_blocks, lag_rows, sizes):
        cols = slice(start, start + size)
        for p in range(3):
            A[p][rows, cols] = solve(blk[p][struct, :])
            for key, target in (("Lq", q), ("Lv", v), ("Ll", cols)):
                term = lr[key][p]
                if term is not None:
                    A[p][cols, target] = A[p][cols, target] + term
        if "load" in lr and dtype == float:  # not for a complex step: no one deflates those
            unobservable.append(_unseen_lag_states(lr["load"], n, cols))
        start += size

    rate_names = tuple(f"{nm}_dot" for nm in coordinate_names)
    state_names = tuple(coordinate_names) + rate_names + tuple(lag_names)
    output_names = state_names[: 2 * nq]
    C = np.eye(n)[: 2 * nq]
    basis = np.hstack(unobservable) if unobservable else None
    return PolynomialStateSpace(A[0], A[1], A[2], B, C, state_names, output_names, basis)


def _unseen_lag_states(load, n, cols):
    """An orthonormal basis, in the n states, of one Roger lag vector's directions ``v`` with
    ``load . v = 0``: nothing reads them, and ``v' = -b_i (U/b_s) v`` keeps them there (§6)."""
    _, _, vh = np.linalg.svd(load[None, :])
    basis = np.zeros((n, load.size - 1))
    basis[cols] = vh[1:].T
    return basis


def _plunge_map(plunge_reference: str, a_e, nq: int, h: int, alpha: int):
    """The map ``q_sc = T q`` from a model's coordinates to those with the plunge at the shear centre.

    None for ``"shear_centre"`` (the coordinates are those already). For ``"mid_chord"``,
    ``h_sc = h_mid + a_e alpha``: a point ``x`` semichords aft of mid-chord moves down by
    ``h_mid + x alpha`` (paper/model.md §3). ``a_e`` may be complex (complex step).
    """
    if plunge_reference == "shear_centre":
        return None
    T = np.eye(nq, dtype=np.result_type(a_e, float))
    T[h, alpha] = a_e
    return T


def _in_coordinates(T, mass, stiffness, surfaces):
    """Mass, stiffness and lifting surfaces in the coordinates ``q`` with ``q_sc = T q`` (None: unchanged).

    A congruence of the second-order system (``T^T M T``, ``T^T K T``, surface maps ``T_s T``); ``T``
    leaves the flap alone, so the first-order model is the similarity ``diag(T, T, I)`` of the old one.
    """
    if T is None:
        return mass, stiffness, surfaces
    return T.T @ mass @ T, T.T @ stiffness @ T, [replace(s, T=s.T @ T) for s in surfaces]


def _check(condition: bool, key: str, value, valid: str) -> None:
    if not condition:
        raise ValueError(f"invalid {key} = {value!r}: must be {valid}")


def _check_choice(key: str, value, choices) -> None:
    _check(value in choices, key, value, "one of " + ", ".join(map(repr, choices)))


def _check_real(key: str, value) -> None:
    """A finite real number; bools are rejected although Python counts them as integers."""
    is_real = isinstance(value, numbers.Real) and not isinstance(value, (bool, np.bool_))
    _check(is_real and bool(np.isfinite(value)), key, value, "a finite real number")


#: State spaces assembled so far, by :func:`_state_space_key` of the model and the arguments of its
#: ``coefficients``, newest last. One candidate of the search builds 271 models of 94 distinct
#: values and asks for 84 complex-stepped or moved state spaces of 31 (issue 16); equal values
#: share one assembly. Bounded so a long search does not grow it.
_STATE_SPACES: OrderedDict = OrderedDict()
_STATE_SPACES_SIZE = 1024


def _state_space_key(model, arguments: tuple):
    """An exact key of a model's value and its ``coefficients`` arguments, or None (not shared).

    The dataclass ``repr``: a float by its shortest round-trip text, which is exact (-0.0 and 0.0
    differ, so do 1 and 1.0), names as text. Only for this module's model types holding a plain
    :class:`WagnerApproximation` and plain-number arguments, whose repr is complete and exact
    (an array's is rounded); 30 times cheaper than walking the fields.
    """
    airfoil = getattr(model, "airfoil", model)
    wagner = getattr(airfoil, "wagner", None)
    plain = (type(model) in (Airfoil, Aircraft) and type(airfoil) is Airfoil
             and type(wagner) is WagnerApproximation
             and all(type(v) in (float, int) for v in (*wagner.amplitudes, *wagner.lags))
             and all(type(a) in (float, int, complex, np.float64, np.complex128) for a in arguments))
    return repr((model, arguments)) if plain else None


def _shared_state_space(model, arguments: tuple, assemble) -> PolynomialStateSpace:
    """``assemble()`` made read-only, or the copy already made for an equal model and equal
    ``coefficients`` arguments (:data:`_STATE_SPACES`)."""
    key = _state_space_key(model, arguments)
    if key is None:  # not shared: the own state space read-only as always, others as assembled
        return assemble() if arguments else assemble().read_only()
    shared = _STATE_SPACES.get(key)
    if shared is None:
        shared = _STATE_SPACES[key] = assemble().read_only()
        if len(_STATE_SPACES) > _STATE_SPACES_SIZE:
            _STATE_SPACES.popitem(last=False)
    else:
        _STATE_SPACES.move_to_end(key)
    return shared


def check_model(model, argument: str = "model"):
    """Return ``model`` if it is a model, else raise a TypeError naming the argument.

    A model is an :class:`Airfoil`, an :class:`Aircraft`, or any object with their
    ``coefficients()`` method and ``time_scale`` [rad/s] (e.g. a constructed test case).

    Parameters
    ----------
    model : object
        The value passed to a public function.
    argument : str
        The argument's name, for the message.
    """
    duck = callable(getattr(model, "coefficients", None)) and hasattr(model, "time_scale")
    if not (isinstance(model, (Airfoil, Aircraft)) or duck):
        raise TypeError(f"invalid {argument}: got {type(model).__name__}, must be an Airfoil or an Aircraft "
                        "(or an object with their coefficients() and time_scale)")
    return model


def _all_real(values) -> bool:
    """Whether every element of an object array is a real number other than a bool."""
    return all(isinstance(v, numbers.Real) and not isinstance(v, (bool, np.bool_))
               for v in np.asarray(values, dtype=object).ravel())


def check_airspeed(U, argument: str = "U"):
    """Return the airspeed(s) ``U`` [-] as float (array if given one), else raise ValueError.

    Parameters
    ----------
    U : float or array_like
        Nondimensional airspeed(s) ``U/(b omega_h)`` [-]; each must be a real number (not a bool
        or text, which NumPy would convert: ``'6'`` to 6.0, ``True`` to 1.0), finite and >= 0.
    argument : str
        The argument's name, for the message.
    """
    kind = np.asarray(U).dtype.kind if not isinstance(U, (str, bytes)) else "U"
    if kind in "bUSOV" and not (kind == "O" and _all_real(U)):
        what = "bool" if kind == "b" else "text" if kind in "US" else type(U).__name__
        raise ValueError(f"invalid {argument} = {U!r}: must be a nondimensional airspeed, a real number "
                         f"(not {what}), finite and >= 0")
    try:
        values = np.asarray(U, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"invalid {argument} = {U!r}: must be a nondimensional airspeed, finite and >= 0") from None
    bad = values[~(np.isfinite(values) & (values >= 0))]
    _check(bad.size == 0, argument, float(bad[0]) if bad.size else U, "a finite nondimensional airspeed >= 0")
    return values if values.ndim else float(values)


@dataclass(frozen=True)
class DesignRange:
    """The values one design parameter may take: the interval from ``lower`` to ``upper``.

    The one source of the design-parameter ranges (paper/model.md §14): the models expose
    theirs through ``design_ranges()``; the design checks of :mod:`aeroservo.design.sensitivity` and
    the tailoring bounds read them.

    Attributes
    ----------
    lower : float
        Lower end [the parameter's unit]; excluded unless ``closed_lower``.
    upper : float
        Upper end [the parameter's unit], always excluded; ``inf`` for none.
    closed_lower : bool
        Whether ``lower`` itself is allowed.
    unit : str
        The parameter's unit, for messages.
    reason : str
        Why the range ends where it does, for messages.
    required : bool
        Whether every design must give the parameter.
    """

    lower: float
    upper: float = float("inf")
    closed_lower: bool = False
    unit: str = ""
    reason: str = ""
    required: bool = True

    def contains(self, value: float) -> bool:
        """Whether ``value`` lies in the range."""
        above = value >= self.lower if self.closed_lower else value > self.lower
        return bool(above and value < self.upper)

    def contains_bounds(self, lower: float, upper: float) -> bool:
        """Whether side constraints ``[lower, upper]`` lie in the range (``upper = inf`` if the range is unbounded)."""
        return self.contains(lower) and (upper < self.upper or upper == self.upper == float("inf"))

    def describe(self) -> str:
        """The range as text, e.g. ``"in (-1, 0.6) semichords (shear centre ahead of the flap hinge c)"``."""
        text = f"in {'[' if self.closed_lower else '('}{self.lower:g}, {self.upper:g})"
        text += f" {self.unit}" if self.unit else ""
        return text + (f" ({self.reason})" if self.reason else "")


_U_DES_RANGE = DesignRange(0.0, reason="LQR design airspeed U_des/(b omega_h)")
_Q_THETA_RANGE = DesignRange(0.0, closed_lower=True, reason="LQR weight on the output theta", required=False)


def design_ranges(model) -> dict:
    """The design parameters of ``model`` and their ranges, in the order of the LP variables.

    Parameters
    ----------
    model : Airfoil, Aircraft or model-like object
        A model without its own ``design_ranges()`` (a constructed test case) is treated as a
        typical section: ``a_e`` in (-1, 1) semichords and ``U_des`` > 0.

    Returns
    -------
    dict of str to DesignRange
    """
    own = getattr(model, "design_ranges", None)
    if callable(own):
        return own()
    return {"a_e": DesignRange(-1.0, 1.0, unit="semichords"), "U_des": _U_DES_RANGE}


@dataclass(frozen=True)
class Airfoil:
    """Three-DOF typical section (plunge, pitch about the shear centre ``a_e``, irreversible flap).

    Defaults are the Stanford section of Edwards as tabulated by Karpel (NASA CR-3482, 1981,
    Table 1); ``x_beta``'s sign and every field after ``a_e`` are reconstructed assumptions
    (see the project's assumptions list). Lengths in semichords from mid-chord, aft positive.

    Parameters
    ----------
    mu : float
        Mass ratio ``m / (pi rho b**2)`` [-].
    a : float
        Reference elastic axis, about which ``x_alpha`` and ``r_alpha_sq`` are given [-].
    c : float
        Flap hinge position [-].
    x_alpha : float
        Centre of gravity aft of ``a`` [-].
    r_alpha_sq : float
        Squared radius of gyration about ``a`` [-]; must exceed ``x_alpha**2``.
    x_beta : float
        Flap centre of gravity aft of the hinge [-].
    r_beta_sq : float
        Squared flap radius of gyration about the hinge [-]; must exceed ``x_beta**2``.
    omega_h, omega_alpha, omega_beta : float
        Uncoupled plunge, pitch (about ``a``) and flap/actuator frequencies [rad/s].
    a_e : float, optional
        Design shear centre [-]; default ``a``. Mass properties stay fixed as it moves.
    stiffness_convention : {"fixed_stiffness", "fixed_frequency"}
        Whether the pitch spring ``K_alpha`` or the frequency ``omega_alpha`` is held as
        ``a_e`` moves.
    actuator_damping : float
        Damping ratio of the actuator of Eq. 5 [-], > 0.
    lag_realisation : {"minimal", "roger"}
    plunge_reference : {"shear_centre", "mid_chord"}
        Where the plunge coordinate ``h`` is measured (paper/model.md §3); the eigenvalues do
        not depend on it, ``B`` and the LQR outputs do.
    wagner : WagnerApproximation
        Exponential Wagner approximation; default R. T. Jones' two terms.
    """

    mu: float = 40.0
    a: float = -0.4
    c: float = 0.6
    x_alpha: float = 0.2
    r_alpha_sq: float = 0.25
    x_beta: float = -0.025
    r_beta_sq: float = 0.00625
    omega_h: float = 50.0
    omega_alpha: float = 100.0
    omega_beta: float = 300.0
    a_e: float | None = None
    stiffness_convention: str = "fixed_stiffness"
    actuator_damping: float = 0.7
    lag_realisation: str = "minimal"
    wagner: WagnerApproximation = field(default=JONES_WAGNER)
    plunge_reference: str = "shear_centre"

    def __post_init__(self):
        a_e_from_a = self.a_e is None
        if a_e_from_a:
            object.__setattr__(self, "a_e", self.a)
        for key in ("mu", "a", "c", "x_alpha", "r_alpha_sq", "x_beta", "r_beta_sq", "omega_h",
                    "omega_alpha", "omega_beta", "a_e", "actuator_damping"):
            _check_real(key, getattr(self, key))
        _check(self.mu > 0, "mu", self.mu, "> 0")
        for key in ("a", "c", "a_e"):
            _check(-1 < getattr(self, key) < 1, key, getattr(self, key), "in (-1, 1) semichords")
        # the flap is the chord aft of its hinge: a shear centre behind it would sit on the flap
        _check(self.design_ranges()["a_e"].contains(self.a_e), "a_e", self.a_e,
               f"in (-1, c) = (-1, {self.c:g}) semichords (shear centre ahead of the flap hinge c)"
               + ("; a_e defaults to a" if a_e_from_a else ""))
        _check(-1 < self.a + self.x_alpha < 1, "x_alpha", self.x_alpha,
               f"such that the c.g. a + x_alpha lies in (-1, 1) (a = {self.a})")
        _check(self.r_alpha_sq > self.x_alpha**2, "r_alpha_sq", self.r_alpha_sq,
               f"> x_alpha**2 = {self.x_alpha**2:g} (positive inertia about the c.g.)")
        _check(self.r_beta_sq > self.x_beta**2, "r_beta_sq", self.r_beta_sq,
               f"> x_beta**2 = {self.x_beta**2:g} (positive flap inertia about its c.g.)")
        for key in ("omega_h", "omega_alpha", "omega_beta", "actuator_damping"):
            _check(getattr(self, key) > 0, key, getattr(self, key), "> 0")
        _check_choice("stiffness_convention", self.stiffness_convention, STIFFNESS_CONVENTIONS)
        _check_choice("lag_realisation", self.lag_realisation, LAG_REALISATIONS)
        _check_choice("plunge_reference", self.plunge_reference, PLUNGE_REFERENCES)
        _check(isinstance(self.wagner, WagnerApproximation), "wagner", self.wagner, "a WagnerApproximation")

    # -- mass properties about the design shear centre (fixed about mid-chord, paper/model.md §2) --
    @property
    def x_cg(self) -> float:
        """Centre of gravity [semichords from mid-chord]."""
        return self.a + self.x_alpha

    @property
    def x_alpha_e(self) -> float:
        """Centre of gravity aft of the design shear centre ``a_e`` [-]."""
        return _x_alpha_e(self, self.a_e)

    @property
    def r_alpha_sq_e(self) -> float:
        """Squared radius of gyration about ``a_e`` [-]."""
        return _r_alpha_sq_e(self, self.a_e)

    @property
    def pitch_stiffness(self) -> float:
        """``K_alpha / (m b**2)`` about ``a_e`` [1/s**2]."""
        return _pitch_stiffness(self, self.a_e)

    @property
    def divergence_speed(self) -> float:
        """Analytic divergence speed ``U/(b omega_h)`` of the section (inf if a_e <= -1/2)."""
        denom = 1.0 + 2.0 * self.a_e
        if denom <= 0:
            return np.inf
        return float(np.sqrt(self.mu * self.pitch_stiffness / denom) / self.omega_h)

    def with_(self, **changes) -> "Airfoil":
        """A copy with fields changed (validated again)."""
        return replace(self, **changes)

    def coordinate_names(self) -> tuple[str, ...]:
        return ("h", "alpha_e", "beta")

    def mass_matrix(self, a_e=None) -> np.ndarray:
        """Structural mass matrix for ``[h/b, alpha, beta]`` divided by ``m b**2`` [-] (``h`` at the
        ``plunge_reference``)."""
        a_e = self.a_e if a_e is None else a_e
        T = self._plunge_map(a_e)
        mass = _wing_mass(self, a_e)
        return mass if T is None else T.T @ mass @ T

    def _plunge_map(self, a_e):
        return _plunge_map(self.plunge_reference, a_e, 3, 0, 1)

    def coefficients(self, a_e=None) -> PolynomialStateSpace:
        """State space as a polynomial in airspeed (``a_e`` may be complex for complex-step).

        Without arguments the model's own state space, assembled once and shared (read-only);
        with numbers as arguments also shared, read-only, among equal models.
        """
        if a_e is None:
            return self._own_coefficients
        return _shared_state_space(self, (a_e,), lambda: self._assembled(a_e))

    @cached_property
    def _own_coefficients(self) -> PolynomialStateSpace:
        # cached_property writes to the instance __dict__, which a frozen dataclass allows;
        # replace() builds a new instance, so a changed model never sees a stale cache; an equal
        # model's assembly is reused (read-only, keyed by exact value)
        return _shared_state_space(self, (), lambda: self._assembled(self.a_e))

    def _assembled(self, a_e) -> PolynomialStateSpace:
        wing = _wing_surface(self, a_e, np.eye(3))
        K = np.diag([self.omega_h**2, 0.0, 0.0]).astype(np.result_type(a_e, float))
        K[1, 1] = _pitch_stiffness(self, a_e)
        mass, K, surfaces = _in_coordinates(self._plunge_map(a_e), _wing_mass(self, a_e), K, [wing])
        return _assemble(mass, K, self.coordinate_names(), 2, surfaces, self.mu,
                         self.omega_h, self.omega_beta, self.actuator_damping, self.lag_realisation)

    def state_space(self, U: float):
        """``(A, B, C)`` at nondimensional airspeed ``U = U/(b omega_h)``; time in seconds.

        State order: ``h, alpha_e, beta, h_dot, alpha_e_dot, beta_dot`` then the lag states
        (``lag_wing_1, lag_wing_2`` for the minimal realisation). ``h`` is plunge / b at the
        ``plunge_reference``.
        """
        return _state_space(self.coefficients(), U)

    @property
    def state_names(self) -> tuple[str, ...]:
        return self.coefficients().state_names

    @property
    def time_scale(self) -> float:
        """Reference frequency ``omega_h`` [rad/s] that makes time nondimensional."""
        return self.omega_h

    def design_ranges(self) -> dict:
        """Design parameters ``a_e`` [semichords] and ``U_des`` [-] with their :class:`DesignRange`."""
        shear_centre = DesignRange(-1.0, self.c, unit="semichords",
                                   reason="shear centre ahead of the flap hinge c")
        return {"a_e": shear_centre, "U_des": _U_DES_RANGE}


def _x_alpha_e(af: Airfoil, a_e):
    return af.x_cg - a_e


def _r_alpha_sq_e(af: Airfoil, a_e):
    return af.r_alpha_sq - af.x_alpha**2 + (af.x_cg - a_e) ** 2


def _pitch_stiffness(af: Airfoil, a_e):
    if af.stiffness_convention == "fixed_stiffness":
        return af.r_alpha_sq * af.omega_alpha**2 + 0.0 * a_e
    return _r_alpha_sq_e(af, a_e) * af.omega_alpha**2


def _wing_mass(af: Airfoil, a_e) -> np.ndarray:
    xa, ra2 = _x_alpha_e(af, a_e), _r_alpha_sq_e(af, a_e)
    coupling = af.r_beta_sq + (af.c - a_e) * af.x_beta
    return np.array([
        [1.0 + 0 * a_e, xa, af.x_beta + 0 * a_e],
        [xa, ra2, coupling],
        [af.x_beta + 0 * a_e, coupling, af.r_beta_sq + 0 * a_e],
    ])


def _wing_surface(af: Airfoil, a_e, T) -> _Surface:
    return _Surface("wing", T, 1.0, a_e, af.c, af.wagner, ("h", "alpha", "beta"))


def _state_space(coeffs: PolynomialStateSpace, speed):
    U = check_airspeed(speed)
    if np.size(U) != 1:
        raise ValueError(f"invalid U = {speed!r}: state_space takes one airspeed; coefficients().A(U) takes an array")
    U = float(np.reshape(U, -1)[0])
    return coeffs.A(U), coeffs.B.copy(), coeffs.C.copy()


@dataclass(frozen=True)
class Aircraft:
    """Four-DOF "aircraft": fuselage pitching about a pivot, spring-mounted wing, rigid tail.

    Generalised coordinates ``[theta, h, alpha_e, beta]``: body pitch, wing plunge / b and
    pitch *relative to the fuselage* (the springs act on them), flap. The wing shear centre
    lies ``x_bar + a_e`` semichords aft of the pivot, so its absolute plunge is
    ``h + (x_bar + a_e) theta`` and its pitch ``theta + alpha_e``. With the wing's
    ``plunge_reference = "mid_chord"``, ``h`` is the relative plunge of the wing's mid-chord,
    ``h_sc - a_e alpha_e``, whose absolute plunge is ``h + x_bar theta``. The tail (mid-chord
    ``x_tail`` aft of the pivot, semichord ``tail_ratio * b``) moves with the body.

    Parameters
    ----------
    airfoil : Airfoil
        The wing section (its ``a_e`` is the design shear centre).
    x_bar : float
        Wing mid-chord aft of the pivot [wing semichords].
    x_tail : float
        Tail mid-chord aft of the pivot [wing semichords]; the paper's 10.
    tail_ratio : float
        Tail-to-wing semichord ratio ``b_t / b`` [-]; 0 removes the tail.
    body_gyration : float
        Radius of gyration of fuselage and tail about the pivot [wing semichords]; paper: 10.
    body_mass_ratio : float
        Fuselage-and-tail mass over wing mass [-] (not stated in the paper; assumption).
    tail_aerodynamics : {"unsteady", "quasi_steady"}
        Whether the tail has its own Wagner lag states.
    """

    airfoil: Airfoil = field(default_factory=Airfoil)
    x_bar: float = 5.0
    x_tail: float = 10.0
    tail_ratio: float = 0.0
    body_gyration: float = 10.0
    body_mass_ratio: float = 1.0
    tail_aerodynamics: str = "unsteady"

    def __post_init__(self):
        _check(isinstance(self.airfoil, Airfoil), "airfoil", type(self.airfoil).__name__, "an Airfoil")
        for key in ("x_bar", "x_tail", "tail_ratio", "body_gyration", "body_mass_ratio"):
            _check_real(key, getattr(self, key))
        _check(self.tail_ratio >= 0, "tail_ratio", self.tail_ratio, ">= 0")
        wing_position = self.design_ranges()["x_bar"]  # the design range is the model's own check
        _check(self.x_bar > wing_position.lower, "x_bar", self.x_bar,
               f"> {wing_position.lower:g} (wing leading edge aft of the pivot)")
        _check(self.x_bar < wing_position.upper, "x_tail", self.x_tail,
               f"> x_bar + 1 + tail_ratio = {self.x_bar + 1 + self.tail_ratio:g} (tail behind the wing)")
        _check(self.body_gyration > 0, "body_gyration", self.body_gyration, "> 0")
        _check(self.body_mass_ratio > 0, "body_mass_ratio", self.body_mass_ratio, "> 0")
        _check_choice("tail_aerodynamics", self.tail_aerodynamics, TAIL_AERODYNAMICS)

    @property
    def a_e(self) -> float:
        return self.airfoil.a_e

    @property
    def time_scale(self) -> float:
        return self.airfoil.omega_h

    def design_ranges(self) -> dict:
        """Design parameters ``a_e``, ``x_bar`` [semichords], ``U_des`` [-] and ``Q_theta`` [-] with their ranges."""
        wing_position = DesignRange(1.0, self.x_tail - self.tail_ratio - 1.0, unit="semichords",
                                    reason="wing leading edge aft of the pivot, trailing edge ahead of "
                                           "the tail: x_tail - tail_ratio - 1")
        return {"a_e": self.airfoil.design_ranges()["a_e"], "x_bar": wing_position,
                "U_des": _U_DES_RANGE, "Q_theta": _Q_THETA_RANGE}

    def with_(self, **changes) -> "Aircraft":
        """A copy with aircraft fields, or airfoil fields (e.g. ``a_e``), changed."""
        airfoil_keys = {k for k in changes if k in Airfoil.__dataclass_fields__}
        own = {k: v for k, v in changes.items() if k not in airfoil_keys}
        if airfoil_keys:
            own["airfoil"] = self.airfoil.with_(**{k: changes[k] for k in airfoil_keys})
        return replace(self, **own)

    def coordinate_names(self) -> tuple[str, ...]:
        return ("theta", "h", "alpha_e", "beta")

    def _wing_map(self, a_e, x_bar):
        # rows: wing absolute [h_w/b, alpha_w, beta]; columns: [theta, h, alpha_e, beta]
        T = np.zeros((3, 4), dtype=np.result_type(a_e, x_bar, float))
        T[0, 0] = x_bar + a_e
        T[0, 1] = 1.0
        T[1, 0] = 1.0
        T[1, 2] = 1.0
        T[2, 3] = 1.0
        return T

    def mass_matrix(self, a_e=None, x_bar=None) -> np.ndarray:
        """Structural mass matrix for ``[theta, h, alpha_e, beta]`` divided by ``m b**2`` [-] (``h``
        at the wing's ``plunge_reference``)."""
        a_e = self.a_e if a_e is None else a_e
        x_bar = self.x_bar if x_bar is None else x_bar
        T = self._plunge_map(a_e)
        mass = self._shear_centre_mass(a_e, x_bar)
        return mass if T is None else T.T @ mass @ T

    def _plunge_map(self, a_e):
        return _plunge_map(self.airfoil.plunge_reference, a_e, 4, 1, 2)

    def _shear_centre_mass(self, a_e, x_bar) -> np.ndarray:
        """The mass matrix with ``h`` at the shear centre, whatever the plunge reference."""
        Tw = self._wing_map(a_e, x_bar)
        M = Tw.T @ _wing_mass(self.airfoil, a_e) @ Tw
        M[0, 0] = M[0, 0] + self.body_mass_ratio * self.body_gyration**2
        return M

    def coefficients(self, a_e=None, x_bar=None) -> PolynomialStateSpace:
        """State space as a polynomial in airspeed (``a_e``, ``x_bar`` may be complex).

        Without arguments the model's own state space, assembled once and shared (read-only);
        with numbers as arguments also shared, read-only, among equal models.
        """
        if a_e is None and x_bar is None:
            return self._own_coefficients
        a_e, x_bar = self.a_e if a_e is None else a_e, self.x_bar if x_bar is None else x_bar
        return _shared_state_space(self, (a_e, x_bar), lambda: self._assembled(a_e, x_bar))

    @cached_property
    def _own_coefficients(self) -> PolynomialStateSpace:
        return _shared_state_space(self, (), lambda: self._assembled(self.a_e, self.x_bar))  # see Airfoil's

    def _assembled(self, a_e, x_bar) -> PolynomialStateSpace:
        af = self.airfoil
        surfaces = [_wing_surface(af, a_e, self._wing_map(a_e, x_bar))]
        if self.tail_ratio > 0:
            Tt = np.zeros((2, 4))
            Tt[0, 0] = self.x_tail / self.tail_ratio  # tail plunge in tail semichords
            Tt[1, 0] = 1.0
            wagner = af.wagner if self.tail_aerodynamics == "unsteady" else None
            surfaces.append(_Surface("tail", Tt, self.tail_ratio, 0.0, None, wagner, ("h", "alpha")))
        K = np.zeros((4, 4), dtype=np.result_type(a_e, x_bar, float))
        K[1, 1] = af.omega_h**2
        K[2, 2] = _pitch_stiffness(af, a_e)
        mass, K, surfaces = _in_coordinates(self._plunge_map(a_e), self._shear_centre_mass(a_e, x_bar), K,
                                            surfaces)
        return _assemble(mass, K, self.coordinate_names(), 3, surfaces, af.mu,
                         af.omega_h, af.omega_beta, af.actuator_damping, af.lag_realisation)

    def state_space(self, U: float):
        """``(A, B, C)`` at nondimensional airspeed ``U``; time in seconds.

        State order: ``theta, h, alpha_e, beta``, their rates (``*_dot``), the wing lag
        states, then the tail lag states (none when ``tail_ratio == 0``).
        """
        return _state_space(self.coefficients(), U)

    @property
    def state_names(self) -> tuple[str, ...]:
        return self.coefficients().state_names


def check_design(model, design: Mapping) -> dict:
    """Return ``design`` as floats, checked against the model's design parameters and ranges.

    Parameters
    ----------
    model : Airfoil, Aircraft or model-like object
        Its :func:`aeroservo.physics.models.design_ranges` name the parameters and their ranges.
    design : mapping of str to float
        Parameter values [each parameter's unit].

    Returns
    -------
    dict of str to float

    Raises
    ------
    ValueError
        Naming the unknown, missing or out-of-range parameter and its valid range.
    """
    if not isinstance(design, Mapping):
        raise ValueError(f"invalid design = {design!r}: must be a mapping of parameter name to value")
    ranges = design_ranges(model)
    kind = type(model).__name__
    unknown = [k for k in design if k not in ranges]
    if unknown:
        raise ValueError(f"invalid design keys {unknown}: a {kind} design has {list(ranges)}")
    required = [k for k, r in ranges.items() if r.required]
    missing = [k for k in required if k not in design]
    if missing:
        raise ValueError(f"design is missing {missing}: a {kind} design needs {required}")
    out = {}
    for k, v in design.items():
        try:
            value = float(v)
        except (TypeError, ValueError):
            raise ValueError(f"invalid design {k} = {v!r}: must be a finite number") from None
        if not np.isfinite(value):
            raise ValueError(f"invalid design {k} = {v!r}: must be a finite number")
        if not ranges[k].contains(value):
            raise ValueError(f"invalid design {k} = {v!r}: must be {ranges[k].describe()}")
        out[k] = value
    return out
