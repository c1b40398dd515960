"""Models from configuration mappings (the pipeline's validated config, or a user's dict).

Pure: a mapping in, a model out. Assumptions whose ``field`` is ``airfoil.<name>`` or
``aircraft.<name>`` are injected into the model; the others are used by the analyses.
"""
from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from .models import Aircraft, Airfoil
from .theodorsen import JONES_WAGNER

__all__ = ["WAGNER_APPROXIMATIONS", "assumption_values", "airfoil_from_config", "aircraft_from_config",
           "control_settings", "tailoring_settings", "final_design", "grid_values"]

#: Named exponential Wagner approximations selectable by the ``wagner_approximation`` assumption.
WAGNER_APPROXIMATIONS = {"jones": JONES_WAGNER}


def assumption_values(assumptions: Mapping, target: str) -> dict:
    """The ``{field: value}`` of every assumption whose field is ``<target>.<field>``."""
    out = {}
    for entry in assumptions.values():
        field = entry.get("field")
        if field and field.startswith(target + "."):
            out[field.split(".", 1)[1]] = entry["value"]
    if "wagner" in out:
        key = out["wagner"]
        if key not in WAGNER_APPROXIMATIONS:
            raise ValueError(f"invalid assumption wagner_approximation = {key!r}: must be one of "
                             + ", ".join(map(repr, WAGNER_APPROXIMATIONS)))
        out["wagner"] = WAGNER_APPROXIMATIONS[key]
    return out


def airfoil_from_config(airfoil: Mapping, assumptions: Mapping, **overrides) -> Airfoil:
    """An :class:`Airfoil` from the ``airfoil`` and ``assumptions`` config sections.

    ``overrides`` (e.g. ``a_e=-0.2``) take precedence over both.
    """
    fields = {**dict(airfoil), **assumption_values(assumptions, "airfoil"), **overrides}
    return Airfoil(**fields)


def aircraft_from_config(airfoil: Mapping, aircraft: Mapping, assumptions: Mapping, **overrides) -> Aircraft:
    """An :class:`Aircraft` from the config sections; airfoil fields in ``overrides`` go to the wing."""
    wing_keys = {k: v for k, v in overrides.items() if k in Airfoil.__dataclass_fields__}
    body_keys = {k: v for k, v in overrides.items() if k not in wing_keys}
    fields = {**dict(aircraft), **assumption_values(assumptions, "aircraft"), **body_keys}
    return Aircraft(airfoil=airfoil_from_config(airfoil, assumptions, **wing_keys), **fields)


def model_from_config(kind: str, airfoil: Mapping, aircraft: Mapping | None, assumptions: Mapping, *,
                      tail_ratio: float | None = None, **overrides) -> Airfoil | Aircraft:
    """The ``kind`` model, ``"airfoil"`` or ``"aircraft"``, from the config sections.

    ``tail_ratio`` (b_t/b [-]) and ``overrides`` as for :func:`aircraft_from_config`; an airfoil
    has no tail, so ``tail_ratio`` must then be None or 0.
    """
    if kind == "aircraft":
        tail = {} if tail_ratio is None else {"tail_ratio": tail_ratio}
        return aircraft_from_config(airfoil, aircraft, assumptions, **tail, **overrides)
    if kind != "airfoil":
        raise ValueError(f"invalid model kind {kind!r}: must be 'airfoil' or 'aircraft'")
    if tail_ratio:
        raise ValueError(f"invalid tail_ratio = {tail_ratio!r} for the airfoil: it has no tail (use 0 or omit it)")
    return airfoil_from_config(airfoil, assumptions, **overrides)


def control_settings(control: Mapping, assumptions: Mapping) -> dict:
    """Keyword arguments of :func:`aeroservo.control.lqr_design` from the config sections."""
    return {"Q": dict(control["Q"]) or None, "R": float(control["R"]), "X0": dict(control["X0"]),
            "weighting": assumptions["lqr_weighting"]["value"]}


def tailoring_settings(run: Mapping, control: Mapping, assumptions: Mapping) -> dict:
    """Settings of :func:`aeroservo.tailoring.tailor` from a ``tailoring.<run>`` config entry."""
    return {**dict(run["settings"]), "weighting": assumptions["lqr_weighting"]["value"],
            "time_unit": assumptions["time_unit"]["value"],
            "objective_rule": assumptions["tailoring_objective_rule"]["value"],
            "Q": dict(control["Q"]) or None, "R": float(control["R"])}


def final_design(history, parameters) -> dict:
    """The last design of a tailoring history table (one row per cycle)."""
    last = history.sort_values("cycle").iloc[-1]
    return {name: float(last[name]) for name in parameters}


def grid_values(spec: Mapping) -> np.ndarray:
    """``numpy.linspace`` from a config grid ``{start, stop, num}``, rounded to 12 digits so
    grid values print exactly (e.g. -0.4, not -0.39999999999999997) [the spec's unit]."""
    return np.round(np.linspace(spec["start"], spec["stop"], spec["num"]), 12)
