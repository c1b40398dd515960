"""Tailoring settings: the checked form of :func:`aeroservo.design.tailoring.tailor`'s ``settings``.

One parser per key (:func:`parse_settings`), each naming the offending key, its value and what it
must be; defaults filled in. A module of its own, apart from the procedure, so that the pipeline's
case (:mod:`aeroservo.pipeline.cases`) checks a run's settings at start-up without importing the procedure.
"""
from __future__ import annotations

import numbers
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, fields

import numpy as np

from .control import WEIGHTINGS, design_weights
from ..physics.models import check_design, design_ranges
from ..physics.stability import KS_SETS, SWEEP_POINTS, TIME_UNITS

__all__ = ["OBJECTIVE_RULES", "INDETERMINATE_POLICIES", "MOVE_LIMIT_POLICIES", "TailoringSettings", "parse_settings",
           "validate_settings"]

OBJECTIVE_RULES = ("interval", "unstable", "index")
INDETERMINATE_POLICIES = ("auto", "eigenvalues", "index", "ignore")
MOVE_LIMIT_POLICIES = ("fixed", "shrink_on_oscillation")

_REQUIRED = ("speeds", "parameters", "bounds", "move_limits", "max_cycles")
_OPTIONAL = {
    "free": None,
    "convergence": None,
    "no_progress": None,
    "rho": 1.0,
    "weighting": "omega_h",
    "time_unit": "seconds",
    "constraint_margin": 0.0,
    "objective_rule": "interval",
    "indeterminate": "auto",
    "Q": None,
    "R": 1.0,
    "sweep_points": SWEEP_POINTS,
    "ks_set": "all_eigenvalues",
    "move_limit_policy": "fixed",
}


@dataclass(frozen=True)
class TailoringSettings:
    """Validated tailoring settings (:func:`parse_settings`; the keys are explained in :func:`tailor`).

    Attributes
    ----------
    speeds : list of float
        Ascending, distinct airspeeds U_j [-].
    parameters : list of str
        LP variables, in the order given.
    bounds : dict of str to (float, float)
        Side constraints [each parameter's unit].
    move_limits : dict of str to float
        Absolute move limits [each parameter's unit].
    max_cycles : int
        Steps to apply, >= 0.
    free : dict
        ``{"default": [...], "overrides": [(lo, hi, [...]), ...]}`` (inclusive cycle ranges).
    convergence : dict
        ``{"tol": {name: tol}, "cycles": N}``.
    no_progress : dict or None
        ``{"cycles": N, "tol": tol}``, or None (off).
    rho : float
        KS parameter [in the index's time unit].
    weighting : str or float
        LQR weighting (:data:`aeroservo.design.control.WEIGHTINGS` or omega_ref [rad/s]).
    time_unit : str
        Time unit of F_s (:data:`aeroservo.design.sensitivity.TIME_UNITS`).
    constraint_margin : float
        Linearised F_sj <= -margin [-], >= 0.
    objective_rule : str
        One of :data:`OBJECTIVE_RULES`.
    indeterminate : str
        One of :data:`INDETERMINATE_POLICIES`.
    Q : object
        Base output weights (:func:`aeroservo.design.control.output_weights`).
    R : float
        Control weight [-], > 0.
    sweep_points : int
        Points of the unstable-count sweep that cross-checks each closed loop's crossings
        (:func:`aeroservo.physics.stability.stability_boundaries`; config ``stability.sweep_points``).
    ks_set : str
        Eigenvalues the index sums, one of :data:`aeroservo.physics.stability.KS_SETS`.
    move_limit_policy : str
        One of :data:`MOVE_LIMIT_POLICIES` (:func:`next_move_limits`).
    """

    speeds: list
    parameters: list
    bounds: dict
    move_limits: dict
    max_cycles: int
    free: dict
    convergence: dict
    no_progress: dict | None
    rho: float
    weighting: object
    time_unit: str
    constraint_margin: float
    objective_rule: str
    indeterminate: str
    Q: object
    R: float
    sweep_points: int
    ks_set: str
    move_limit_policy: str

    def as_dict(self) -> dict:
        """The settings as a plain dict (the form :func:`validate_settings` returns)."""
        return {f.name: getattr(self, f.name) for f in fields(self)}


def invalid_setting(key, value, must) -> ValueError:
    """The error for tailoring setting ``key`` = ``value``, saying what it ``must`` be."""
    return ValueError(f"invalid tailoring setting {key} = {value!r}: must be {must}")


def _finite(x) -> bool:
    return isinstance(x, numbers.Real) and not isinstance(x, bool) and bool(np.isfinite(x))


def _integer(x) -> bool:
    return isinstance(x, numbers.Integral) and not isinstance(x, bool)


def _is_list(value) -> bool:
    return not isinstance(value, (str, bytes)) and isinstance(value, (Sequence, np.ndarray))


def _positive(key, value) -> float:
    if not (_finite(value) and value > 0):
        raise invalid_setting(key, value, "a finite number > 0")
    return float(value)


def _non_negative(key, value) -> float:
    if not (_finite(value) and value >= 0):
        raise invalid_setting(key, value, "a finite number >= 0")
    return float(value)


def _count(key, value, minimum: int, meaning: str = "") -> int:
    if not (_integer(value) and value >= minimum):
        raise invalid_setting(key, value, f"an integer >= {minimum}{meaning}")
    return int(value)


def _choice(key, value, choices):
    if value not in choices:
        raise invalid_setting(key, value, f"one of {choices}")
    return value


def _cycle_range(key):
    if _integer(key):
        return int(key), int(key)
    m = re.fullmatch(r"\s*(\d+)\s*(?:(?:-|\.\.|to)\s*(\d+)\s*)?", str(key))
    if not m:
        raise invalid_setting("free.overrides key", key, "a cycle number or a range like '8-9'")
    lo = int(m.group(1))
    hi = int(m.group(2)) if m.group(2) is not None else lo
    if lo < 1 or hi < lo:
        raise invalid_setting("free.overrides key", key, "a range lo-hi with 1 <= lo <= hi")
    return lo, hi


def _names(key, value, parameters):
    if isinstance(value, str) or not isinstance(value, Sequence):
        raise invalid_setting(key, value, "a list of parameter names")
    bad = [v for v in value if v not in parameters]
    if bad:
        raise invalid_setting(key, value, f"a list of names from parameters {list(parameters)} (unknown: {bad})")
    return [p for p in parameters if p in value]


def _parse_speeds(speeds) -> list:
    if not _is_list(speeds) or len(speeds) == 0:
        raise invalid_setting("speeds", speeds, "a non-empty list of airspeeds U/(b omega_h)")
    if not all(_finite(u) and u >= 0 for u in speeds):
        raise invalid_setting("speeds", speeds, "finite airspeeds >= 0")
    sp = sorted(float(u) for u in speeds)
    if len(set(sp)) != len(sp):
        raise invalid_setting("speeds", speeds, "distinct airspeeds")
    return sp


def _parse_parameters(params, model, design) -> list:
    if isinstance(params, str) or not isinstance(params, Sequence) or not params:
        raise invalid_setting("parameters", params, "a non-empty list of design parameter names")
    allowed = list(design_ranges(model))
    bad = [p for p in params if p not in allowed]
    if bad:
        raise invalid_setting("parameters", params, f"names from {allowed} for a {type(model).__name__} (unknown: {bad})")
    if len(set(params)) != len(params):
        raise invalid_setting("parameters", params, "distinct names")
    absent = [p for p in params if p not in design]
    if absent:
        raise invalid_setting("parameters", params, f"names present in design0 (missing there: {absent})")
    return list(params)


def _parse_bound(p, b, design_value, valid) -> tuple:
    key = f"bounds.{p}"
    if isinstance(b, str) or not isinstance(b, Sequence) or len(b) != 2:
        raise invalid_setting(key, b, "[lower, upper]")
    if not all(isinstance(v, numbers.Real) and not isinstance(v, bool) and not np.isnan(v) for v in b):
        raise invalid_setting(key, b, "two numbers (+-inf allowed)")
    lo, hi = float(b[0]), float(b[1])
    if not lo < hi:
        raise invalid_setting(key, b, "[lower, upper] with lower < upper")
    if not lo <= design_value <= hi:
        raise invalid_setting(key, b, f"bounds containing design0's {p} = {design_value:g}")
    if not valid.contains_bounds(lo, hi):
        raise invalid_setting(key, b, f"inside the range of {p}: {valid.describe()}")
    return lo, hi


def _parse_bounds(bounds, params, model, design) -> dict:
    if not isinstance(bounds, Mapping):
        raise invalid_setting("bounds", bounds, "a mapping {parameter: [lower, upper]}")
    ranges = design_ranges(model)
    out = {}
    for p in params:
        if p not in bounds:
            raise invalid_setting("bounds", dict(bounds), f"given for every parameter (missing {p!r})")
        out[p] = _parse_bound(p, bounds[p], design[p], ranges[p])
    return out


def _parse_move_limits(moves, params) -> dict:
    if not isinstance(moves, Mapping):
        raise invalid_setting("move_limits", moves, "a mapping {parameter: absolute step}")
    out = {}
    for p in params:
        if p not in moves:
            raise invalid_setting("move_limits", dict(moves), f"given for every parameter (missing {p!r})")
        out[p] = _positive(f"move_limits.{p}", moves[p])
    return out


def _parse_free(free, params) -> dict:
    if free is None:
        return {"default": list(params), "overrides": []}
    if not isinstance(free, Mapping):
        return {"default": _names("free", free, params), "overrides": []}
    extra = sorted(set(free) - {"default", "overrides"})
    if extra:
        raise invalid_setting("free", dict(free), f"a list, or a mapping with keys default, overrides (unknown {extra})")
    default = _names("free.default", free.get("default", params), params)
    ov = free.get("overrides") or {}
    if not isinstance(ov, Mapping):
        raise invalid_setting("free.overrides", ov, "a mapping {cycle or 'lo-hi': [names]}")
    overrides = sorted((*_cycle_range(k), _names(f"free.overrides[{k!r}]", names, params))
                       for k, names in ov.items())
    for (_, a1, _), (b0, _, _) in zip(overrides, overrides[1:]):
        if b0 <= a1:
            raise invalid_setting("free.overrides", dict(ov), "non-overlapping cycle ranges")
    return {"default": default, "overrides": overrides}


def _parse_convergence(conv, params, move_limits) -> dict:
    tol_default = {p: 1e-3 * move_limits[p] for p in params}
    if conv is None:
        return {"tol": tol_default, "cycles": 2}
    if not isinstance(conv, Mapping) or set(conv) - {"tol", "cycles"}:
        raise invalid_setting("convergence", conv, "a mapping with keys tol, cycles")
    tol = conv.get("tol", tol_default)
    if isinstance(tol, Mapping):
        bad = [p for p in tol if p not in params]
        if bad:
            raise invalid_setting("convergence.tol", dict(tol), f"keyed by parameters (unknown {bad})")
        tol = {p: tol.get(p, tol_default[p]) for p in params}
    else:
        tol = {p: tol for p in params}
    tol = {p: _positive(f"convergence.tol.{p}", t) for p, t in tol.items()}
    return {"tol": tol, "cycles": _count("convergence.cycles", conv.get("cycles", 2), 1)}


def _parse_no_progress(npg):
    if npg is None or npg is False:
        return None
    if not isinstance(npg, Mapping) or set(npg) - {"cycles", "tol"} or "cycles" not in npg:
        raise invalid_setting("no_progress", npg, "null or a mapping with keys cycles (required), tol")
    return {"cycles": _count("no_progress.cycles", npg["cycles"], 1),
            "tol": _non_negative("no_progress.tol", npg.get("tol", 0.0))}


def _parse_weighting(weighting):
    if not (weighting in WEIGHTINGS or (_finite(weighting) and weighting > 0)):
        raise invalid_setting("weighting", weighting, f"one of {WEIGHTINGS} or a time scale omega_ref > 0 [rad/s]")
    return weighting


def _parse_output_weights(Q, model, design):
    try:
        design_weights(model, design, Q)
    except ValueError as exc:
        raise invalid_setting("Q", Q, f"valid output weights ({exc})") from None
    return Q


def _check_keys(settings: Mapping) -> None:
    if not isinstance(settings, Mapping):
        raise ValueError(f"invalid tailoring settings {settings!r}: must be a mapping")
    unknown = sorted(set(settings) - set(_REQUIRED) - set(_OPTIONAL))
    if unknown:
        raise ValueError(f"invalid tailoring setting(s) {unknown}: known keys are "
                         f"{sorted(list(_REQUIRED) + list(_OPTIONAL))}")
    missing = [k for k in _REQUIRED if k not in settings]
    if missing:
        raise ValueError(f"missing tailoring setting(s) {missing}")


def parse_settings(model, design0: Mapping, settings: Mapping) -> TailoringSettings:
    """Check tailoring settings, one parser per key, and fill in defaults.

    Parameters
    ----------
    model : Airfoil or Aircraft
        Its :func:`aeroservo.physics.models.design_ranges` give the parameters and their valid bounds.
    design0 : mapping
        Initial design (:func:`aeroservo.physics.models.check_design`).
    settings : mapping
        See :func:`tailor`.

    Returns
    -------
    TailoringSettings

    Raises
    ------
    ValueError
        Naming the offending key, its value and what it must be.
    """
    _check_keys(settings)
    design = check_design(model, design0)
    s = {**_OPTIONAL, **dict(settings)}
    speeds = _parse_speeds(s["speeds"])
    params = _parse_parameters(s["parameters"], model, design)
    bounds = _parse_bounds(s["bounds"], params, model, design)
    moves = _parse_move_limits(s["move_limits"], params)
    return TailoringSettings(
        speeds=speeds, parameters=params, bounds=bounds, move_limits=moves,
        free=_parse_free(s["free"], params),
        max_cycles=_count("max_cycles", s["max_cycles"], 0, " (0: evaluate the initial design only)"),
        convergence=_parse_convergence(s["convergence"], params, moves),
        no_progress=_parse_no_progress(s["no_progress"]),
        rho=_positive("rho", s["rho"]),
        weighting=_parse_weighting(s["weighting"]),
        time_unit=_choice("time_unit", s["time_unit"], TIME_UNITS),
        constraint_margin=_non_negative("constraint_margin", s["constraint_margin"]),
        objective_rule=_choice("objective_rule", s["objective_rule"], OBJECTIVE_RULES),
        indeterminate=_choice("indeterminate", s["indeterminate"], INDETERMINATE_POLICIES),
        R=_positive("R", s["R"]),
        Q=_parse_output_weights(s["Q"], model, design),
        sweep_points=_count("sweep_points", s["sweep_points"], 10, " (points of the unstable-count sweep)"),
        ks_set=_choice("ks_set", s["ks_set"], KS_SETS),
        move_limit_policy=_choice("move_limit_policy", s["move_limit_policy"], MOVE_LIMIT_POLICIES))


def validate_settings(model, design0: Mapping, settings: Mapping) -> dict:
    """Check tailoring settings and fill in defaults; :func:`parse_settings` as a dict.

    Parameters
    ----------
    model : Airfoil or Aircraft
    design0 : mapping
        Initial design (:func:`aeroservo.physics.models.check_design`).
    settings : mapping
        See :func:`tailor`.

    Returns
    -------
    dict
        :meth:`TailoringSettings.as_dict`.

    Raises
    ------
    ValueError
        Naming the offending key.
    """
    return parse_settings(model, design0, settings).as_dict()
