"""The pipeline's case: typed settings built, and checked, once from a configuration mapping.

:meth:`Case.from_config` is the one place a whole configuration (the pipeline's validated config,
or a user's dict) becomes what the science functions take: a :class:`ModelCase` per model (the
model with its assumptions applied, its LQR settings, its stability sweep, its tailoring run) and
a :class:`Grid` per table grid. :func:`case_config` gives the part of a configuration that one
model's case reads, which is what a rule passes its job (so an aircraft-only assumption changes
no airfoil job's parameters).

Pure: a mapping in, a model or settings out. Assumptions whose ``field`` is ``airfoil.<name>`` or
``aircraft.<name>`` are injected into the model; the others are used by the analyses.
"""
from __future__ import annotations

import copy
from collections.abc import Mapping
from dataclasses import dataclass, fields

import numpy as np

from ..physics.models import Aircraft, Airfoil
from ..physics.theodorsen import JONES_WAGNER

__all__ = ["WAGNER_APPROXIMATIONS", "ASSUMPTION_FIELDS", "assumption_values", "airfoil_from_config",
           "aircraft_from_config", "entries_for", "FLAP_OUTPUTS", "check_assumption_ranges", "output_weight_overrides", "control_settings",
           "tailoring_settings", "final_design", "get_key", "nested", "deep_merge", "grid_values", "CASE_PARTS", "MODEL_KINDS", "LQRSettings",
           "TailoringSetup", "ModelCase", "Grid", "GRID_PATHS", "Case", "case_config"]

#: Named exponential Wagner approximations selectable by the ``wagner_approximation`` assumption.
WAGNER_APPROXIMATIONS = {"jones": JONES_WAGNER}

#: The ``field`` of each assumption of the pipeline's config: where the code puts its value. A
#: model field (``airfoil.<f>``, ``aircraft.<f>``) is set from it; the others name the setting the
#: analyses read it as (by the assumption's name); None: fixed in the model, documented only.
ASSUMPTION_FIELDS = {
    "x_beta": "airfoil.x_beta", "stiffness_convention": "airfoil.stiffness_convention",
    "actuator_damping": "airfoil.actuator_damping", "lag_realisation": "airfoil.lag_realisation",
    "wagner_approximation": "airfoil.wagner", "body_mass_ratio": "aircraft.body_mass_ratio",
    "tail_aerodynamics": "aircraft.tail_aerodynamics", "time_unit": "time_unit",
    "lqr_weighting": "control.weighting", "tailoring_objective_rule": "tailoring.objective_rule",
    "flap_states_weighted": "control.Q", "initial_rate_units": "control.x0_rates",
    "tail_load_scaling": None, "wing_coordinates": None,
}


def _checked_field(name: str, entry: Mapping):
    """The ``field`` of assumption ``name``, which must be the one it documents: another model
    field would silently take its value (``x_beta`` written to ``airfoil.x_alpha``)."""
    field = entry.get("field")
    if name in ASSUMPTION_FIELDS:
        expected = ASSUMPTION_FIELDS[name]
        if field != expected:
            raise ValueError(f"invalid assumptions.{name}.field = {field!r}: must be {expected!r}, where the "
                             f"code puts the {name} assumption (the field documents it; it is not a setting)")
        return field
    model, _, attribute = (field or "").partition(".")
    classes = {"airfoil": Airfoil, "aircraft": Aircraft}
    if model in classes and attribute not in classes[model].__dataclass_fields__:
        raise ValueError(f"invalid assumptions.{name}.field = {field!r}: {attribute!r} is not a field of "
                         f"the {model} model")
    return field


def assumption_values(assumptions: Mapping, target: str) -> dict:
    """The ``{field: value}`` of every assumption whose field is ``<target>.<field>``.

    Parameters
    ----------
    assumptions : mapping
        The ``assumptions`` config section.
    target : str
        Model name the fields belong to (e.g. ``"airfoil"``).

    Raises
    ------
    ValueError
        For an assumption whose ``field`` is not the one it documents (:data:`ASSUMPTION_FIELDS`;
        an assumption not listed there must name a field of the model its field names).
    """
    out = {}
    for name, entry in assumptions.items():
        field = _checked_field(name, entry)
        if field and field.startswith(target + "."):
            out[field.split(".", 1)[1]] = entry["value"]
    if "wagner" in out:
        key = out["wagner"]
        if key not in WAGNER_APPROXIMATIONS:
            raise ValueError(f"invalid assumption wagner_approximation = {key!r}: must be one of "
                             + ", ".join(map(repr, WAGNER_APPROXIMATIONS)))
        out["wagner"] = WAGNER_APPROXIMATIONS[key]
    return out


def check_assumption_ranges(assumptions: Mapping) -> None:
    """Check the ``range`` of every numeric assumption: ``min < max`` and a numeric ``value``
    inside it (a named value, e.g. ``lqr_weighting = "omega_h"``, is not checked).

    Parameters
    ----------
    assumptions : mapping
        The ``assumptions`` config section.

    Raises
    ------
    ValueError
        Naming the assumption, its range and the offending value.
    """
    for name, entry in assumptions.items():
        span = entry.get("range")
        if span is None:
            continue
        lo, hi = float(span["min"]), float(span["max"])
        if not lo < hi:
            raise ValueError(f"invalid assumptions.{name}.range = [{lo:g}, {hi:g}]: min must be < max")
        value = entry["value"]
        if isinstance(value, (int, float)) and not isinstance(value, bool) and not lo <= value <= hi:
            raise ValueError(f"invalid assumptions.{name}.value = {value!r}: outside its range [{lo:g}, {hi:g}]")


def airfoil_from_config(airfoil: Mapping, assumptions: Mapping, **overrides) -> Airfoil:
    """An :class:`Airfoil` from the ``airfoil`` and ``assumptions`` config sections.

    ``overrides`` (e.g. ``a_e=-0.2``) take precedence over both.

    Parameters
    ----------
    airfoil, assumptions : mapping
        The ``airfoil`` and ``assumptions`` config sections.
    **overrides
        Airfoil fields taking precedence over both (e.g. ``a_e=-0.2``).
    """
    fields = {**dict(airfoil), **assumption_values(assumptions, "airfoil"), **overrides}
    return Airfoil(**fields)


def aircraft_from_config(airfoil: Mapping, aircraft: Mapping, assumptions: Mapping, **overrides) -> Aircraft:
    """An :class:`Aircraft` from the config sections; airfoil fields in ``overrides`` go to the wing.

    Parameters
    ----------
    airfoil, aircraft, assumptions : mapping
        The ``airfoil``, ``aircraft`` and ``assumptions`` config sections.
    **overrides
        Aircraft or airfoil fields taking precedence over the config (e.g. ``x_bar=1.5``).
    """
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
    _check_model(kind, tail_ratio)
    if kind == "aircraft":
        tail = {} if tail_ratio is None else {"tail_ratio": tail_ratio}
        return aircraft_from_config(airfoil, aircraft, assumptions, **tail, **overrides)
    return airfoil_from_config(airfoil, assumptions, **overrides)


def _check_model(kind: str, tail_ratio=None) -> None:
    """``kind`` is a model kind, and an airfoil's ``tail_ratio`` is None or 0 (it has no tail)."""
    if kind not in MODEL_KINDS:
        raise ValueError(f"invalid model kind {kind!r}: must be 'airfoil' or 'aircraft'")
    if kind == "airfoil" and tail_ratio:
        raise ValueError(f"invalid tail_ratio = {tail_ratio!r} for the airfoil: it has no tail (use 0 or omit it)")


def entries_for(model, values: Mapping | None) -> dict:
    """The entries of ``values`` that name a state of ``model``, in their order.

    For weights or initial values shared by models with different states: the configuration's
    ``control.Q`` and ``control.X0`` serve the airfoil and the aircraft, and only the aircraft has
    the body pitch ``theta``. Names that are not states of ``model`` are left out, so check them
    where the shared mapping is defined (the config schema lists every model's names).

    Parameters
    ----------
    model : Airfoil or Aircraft
    values : mapping of str to float, or None
        ``{state or output name: value}`` [units of the quantity named].

    Returns
    -------
    dict
    """
    names = set(model.coefficients().state_names)
    return {name: value for name, value in (values or {}).items() if name in names}


#: Outputs of the flap (actuator) states, left out of Q when ``flap_states_weighted`` is false.
FLAP_OUTPUTS = ("beta", "beta_dot")


def output_weight_overrides(control: Mapping, assumptions: Mapping, model) -> dict | None:
    """The Q entries of ``model`` that differ from 1, by output name (None: Q = I, the paper's choice).

    ``control.Q`` (the entries naming ``model``'s outputs, :func:`entries_for`), with beta and
    beta_dot weighted 0 when the ``flap_states_weighted`` assumption is false (an entry absent
    from ``assumptions`` means weighted).

    Parameters
    ----------
    control, assumptions : mapping
        The ``control`` and ``assumptions`` config sections.
    model : Airfoil or Aircraft
        The model whose outputs are weighted.
    """
    weights = dict(control["Q"])
    if not assumptions.get("flap_states_weighted", {}).get("value", True):
        weights.update({name: 0.0 for name in FLAP_OUTPUTS})
    return entries_for(model, weights) or None


def control_settings(control: Mapping, assumptions: Mapping, model) -> dict:
    """Keyword arguments of :func:`aeroservo.design.control.lqr_design` for ``model`` from the config sections.

    ``control.Q`` and ``control.X0`` are shared by the airfoil and the aircraft: ``model`` takes
    the entries that name its own outputs and states (:func:`entries_for`; the airfoil has no
    ``theta``, so ``Q: {theta: 2.0}`` weights the aircraft's body pitch only). ``weighting`` is the
    ``lqr_weighting`` assumption (a name or omega_ref [rad/s]); ``R`` the ``control_effort_scale``
    one [-]; ``x0_rates`` the ``initial_rate_units`` one (default ``"weighting"`` when absent).

    Parameters
    ----------
    control, assumptions : mapping
        The ``control`` and ``assumptions`` config sections.
    model : Airfoil or Aircraft
        The model the settings are for.

    Raises
    ------
    ValueError
        If ``control`` still has the key ``R``, which is now the assumption
        ``control_effort_scale`` (naming the new key).
    """
    if "R" in control:
        raise ValueError(f"control.R = {control['R']!r} is no longer read: the control weight R is the "
                         "assumption control_effort_scale; set assumptions.control_effort_scale.value instead")
    return {"Q": output_weight_overrides(control, assumptions, model),
            "R": float(assumptions["control_effort_scale"]["value"]),
            "X0": entries_for(model, control["X0"]), "weighting": assumptions["lqr_weighting"]["value"],
            "x0_rates": assumptions.get("initial_rate_units", {}).get("value", "weighting")}


def tailoring_settings(run: Mapping, control: Mapping, assumptions: Mapping, model,
                       stability: Mapping | None = None) -> dict:
    """Settings of :func:`aeroservo.design.tailoring.tailor` for ``model`` from a ``tailoring.<run>`` config entry.

    ``Q`` and ``R`` come as in :func:`control_settings`; a ``Q_theta`` in the
    run's design replaces the ``theta`` weight of ``control.Q`` (:func:`aeroservo.design.control.design_law`).
    The assumptions ``time_unit``, ``tailoring_objective_rule``, ``ks_set`` and
    ``move_limit_policy`` give the settings ``time_unit``, ``objective_rule``, ``ks_set`` and
    ``move_limit_policy``.

    Parameters
    ----------
    run : mapping
        The ``tailoring.<run>`` config entry.
    control, assumptions : mapping
        The ``control`` and ``assumptions`` config sections.
    model : Airfoil or Aircraft
        The model being tailored.
    stability : mapping, optional
        The ``stability`` config section: its ``sweep_points`` cross-check every closed loop of the
        run (the tailoring's default when None).
    """
    law = control_settings(control, assumptions, model)
    sweep = {} if stability is None else {"sweep_points": stability["sweep_points"]}
    return {**dict(run["settings"]), "weighting": law["weighting"],
            "time_unit": assumptions["time_unit"]["value"],
            "objective_rule": assumptions["tailoring_objective_rule"]["value"],
            "ks_set": assumptions["ks_set"]["value"],
            "move_limit_policy": assumptions["move_limit_policy"]["value"],
            "Q": law["Q"], "R": law["R"], **sweep}


def final_design(history, parameters) -> dict:
    """The last design of a tailoring history table (one row per cycle).

    Parameters
    ----------
    history : DataFrame
        Tailoring history with a ``cycle`` column and one column per parameter.
    parameters : sequence of str
        Design parameter columns to return.
    """
    last = history.sort_values("cycle").iloc[-1]
    return {name: float(last[name]) for name in parameters}


def get_key(config: Mapping, key: str):
    """The value at dotted key path ``key``; KeyError naming the first missing component.

    Parameters
    ----------
    config : mapping
        A nested configuration.
    key : str
        Dotted key path, e.g. ``"assumptions.body_mass_ratio.value"``.
    """
    node = config
    for depth, part in enumerate(key.split(".")):
        if not isinstance(node, Mapping) or part not in node:
            raise KeyError(f"{'.'.join(key.split('.')[:depth + 1])!r} is not in the configuration")
        node = node[part]
    return node


def nested(values: Mapping[str, object]) -> dict:
    """``{"a.b": 1, "a.c": 2}`` -> ``{"a": {"b": 1, "c": 2}}``.

    Parameters
    ----------
    values : mapping of str to object
        Values by dotted key path (deep-copied into the result).
    """
    out: dict = {}
    for key, value in values.items():
        *parents, last = key.split(".")
        node = out
        for part in parents:
            node = node.setdefault(part, {})
        node[last] = copy.deepcopy(value)
    return out


def deep_merge(base: Mapping, overrides: Mapping) -> dict:
    """``base`` with ``overrides`` applied key by key (mappings merged, everything else replaced).

    Parameters
    ----------
    base : mapping
        The nested configuration to start from (not modified).
    overrides : mapping
        Nested values that take precedence over ``base``.
    """
    out = dict(base)
    for key, value in overrides.items():
        merge = isinstance(value, Mapping) and isinstance(base.get(key), Mapping)
        out[key] = deep_merge(base[key], value) if merge else value
    return out


def grid_values(spec: Mapping) -> np.ndarray:
    """``numpy.linspace`` from a config grid ``{start, stop, num}``, rounded to 12 digits so
    grid values print exactly (e.g. -0.4, not -0.39999999999999997) [the spec's unit].

    Parameters
    ----------
    spec : mapping
        ``{start, stop, num}`` of the grid [the spec's unit; ``num`` a count].
    """
    return np.round(np.linspace(spec["start"], spec["stop"], spec["num"]), 12)


# --------------------------------------------------------------------------------------------
# The typed case
# --------------------------------------------------------------------------------------------

#: The models a case holds.
MODEL_KINDS = ("airfoil", "aircraft")
#: The parts of a :class:`ModelCase` besides its model, each read by some jobs only: ``lqr`` (the
#: control law's settings), ``stability`` (the cross-checking sweep) and ``tailoring`` (the run,
#: whose settings hold the other two).
CASE_PARTS = ("lqr", "stability", "tailoring")
# which part an assumption's field feeds, by the field's first name (others feed no model's case)
_FIELD_PARTS = {"airfoil": "airfoil", "aircraft": "aircraft", "control": "lqr", "tailoring": "tailoring",
                "time_unit": "tailoring"}


def _parts(parts) -> tuple[str, ...]:
    unknown = sorted(set(parts) - set(CASE_PARTS))
    if unknown:
        raise ValueError(f"invalid case parts {unknown}: must be among {list(CASE_PARTS)}")
    # a run's settings hold the law's and the sweep's
    return CASE_PARTS if "tailoring" in parts else tuple(p for p in CASE_PARTS if p in parts)


@dataclass(frozen=True)
class LQRSettings:
    """What :func:`aeroservo.design.control.lqr_design` reads besides the model and U_des
    (:func:`control_settings`).

    Attributes
    ----------
    Q : dict of str to float, or None
        Output weights that differ from 1 [-]; None: Q = I.
    R : float
        Control weight [-].
    X0 : dict of str to float
        Initial state by name [units of each state].
    weighting : str or float
        Time scale of the weighting (a name or omega_ref [rad/s]).
    x0_rates : str
        How X0's rates are read.
    """

    Q: dict | None
    R: float
    X0: dict
    weighting: str | float
    x0_rates: str

    def kwargs(self) -> dict:
        """The settings as keyword arguments of :func:`aeroservo.design.control.lqr_design`."""
        return {f.name: getattr(self, f.name) for f in fields(self)}


@dataclass(frozen=True)
class TailoringSetup:
    """One tailoring run's inputs: :func:`aeroservo.design.tailoring.tailor` (``model.with_(tail_ratio)``,
    ``design0``, ``settings``), checked when built.

    Attributes
    ----------
    design0 : dict of str to float
        Initial design [units of each parameter].
    settings : dict
        :func:`tailoring_settings` (the ``tailoring.<run>.settings`` entry with the law's and
        the assumptions' settings).
    tail_ratio : float or None
        b_t/b of the run's model [-] (None: the model's own).
    """

    design0: dict
    settings: dict
    tail_ratio: float | None = None


@dataclass(frozen=True)
class ModelCase:
    """One model's case: the model with its assumptions applied and the parts of the case that
    its jobs read (None when not built: see :data:`CASE_PARTS` and :func:`case_config`).

    Attributes
    ----------
    kind : {"airfoil", "aircraft"}
    model : Airfoil or Aircraft
        The configured model (structure and tail as configured; tables vary them).
    lqr : LQRSettings or None
    sweep_points : int or None
        Points of the cross-checking sweep of each model (config ``stability.sweep_points``).
    run : TailoringSetup or None
        The model's tailoring run (``tailoring.<kind>``).
    """

    kind: str
    model: Airfoil | Aircraft
    lqr: LQRSettings | None = None
    sweep_points: int | None = None
    run: TailoringSetup | None = None

    @classmethod
    def from_config(cls, config: Mapping, kind: str, parts=CASE_PARTS) -> "ModelCase":
        """The ``kind`` model's case from a configuration (whole, or :func:`case_config`'s part).

        Parameters
        ----------
        config : mapping
            Sections ``airfoil``, ``aircraft`` (for the aircraft), ``assumptions``, and as
            ``parts`` need: ``control`` (lqr), ``stability``, ``tailoring.<kind>``.
        kind : {"airfoil", "aircraft"}
        parts : sequence of str
            Which of :data:`CASE_PARTS` to build (``tailoring`` builds all three).

        Raises
        ------
        ValueError
            Naming the offending key (``tailoring.<kind>: ...`` for the run's settings).
        """
        _check_model(kind)
        parts = _parts(parts)
        assumptions = config["assumptions"]
        model = model_from_config(kind, config["airfoil"], config.get("aircraft"), assumptions)
        lqr = LQRSettings(**control_settings(config["control"], assumptions, model)) if "lqr" in parts else None
        sweep_points = config["stability"]["sweep_points"] if "stability" in parts else None
        run = None
        if "tailoring" in parts:
            from ..design.tailoring_settings import validate_settings

            entry = config["tailoring"][kind]
            run = TailoringSetup(dict(entry["design0"]), tailoring_settings(entry, config["control"], assumptions, model,
                                                                            config["stability"]), entry.get("tail_ratio"))
            try:
                validate_settings(cls(kind, model).at(tail_ratio=run.tail_ratio), run.design0, run.settings)
            except ValueError as error:
                raise ValueError(f"tailoring.{kind}: {error}") from None
        return cls(kind, model, lqr, sweep_points, run)

    def at(self, *, tail_ratio: float | None = None, **structure) -> Airfoil | Aircraft:
        """The model with ``tail_ratio`` (b_t/b [-]; None: the configured one) and structural
        fields (e.g. ``a_e=-0.2``) changed; the airfoil has no tail, so its ``tail_ratio`` must be
        None or 0."""
        _check_model(self.kind, tail_ratio)
        tail = {} if tail_ratio is None or self.kind == "airfoil" else {"tail_ratio": tail_ratio}
        changes = {**tail, **structure}
        return self.model.with_(**changes) if changes else self.model

    def only(self, parts) -> "ModelCase":
        """This case with the parts ``parts`` alone, the others None: what a computation that
        reads only those parts depends on, so two cases equal after ``only`` give it bit-equal
        inputs. Unlike :meth:`from_config`, ``"tailoring"`` keeps the run alone: its settings
        hold what the run reads of the law and the sweep (not X0, which it does not read)."""
        _parts(parts)
        return ModelCase(self.kind, self.model, *(getattr(self, f) if p in parts else None
                                                  for p, f in zip(CASE_PARTS, ("lqr", "sweep_points", "run"))))

    def need(self, part: str):
        """The part ``part`` of :data:`CASE_PARTS` (``"stability"``: the sweep points), which
        must have been built.

        Raises
        ------
        ValueError
            When the case was built without it (a rule that does not pass it to its job).
        """
        value = {"lqr": self.lqr, "stability": self.sweep_points, "tailoring": self.run}[part]
        if value is None:
            raise ValueError(f"the {self.kind} case was built without its {part} settings: build it with "
                             f"parts including {part!r} (case_config(config, {self.kind!r}, [{part!r}]))")
        return value


def case_config(config: Mapping, kind: str, parts=()) -> dict:
    """The part of ``config`` that the ``kind`` model's case with ``parts`` reads.

    What a rule passes its job: :meth:`ModelCase.from_config` builds the same case from it as
    from the whole ``config``, and a change elsewhere (an aircraft-only assumption, for the
    airfoil; the tailoring settings, for a job without the run) leaves it unchanged, so it reruns
    no job that does not read it. Assumptions keep only ``value`` and ``field`` (their sources
    and ranges, checked at start-up by :meth:`Case.from_config`, change no result).

    Parameters
    ----------
    config : mapping
        A whole configuration.
    kind : {"airfoil", "aircraft"}
    parts : sequence of str
        As for :meth:`ModelCase.from_config`; default the model alone.

    Returns
    -------
    dict
    """
    _check_model(kind)
    parts = _parts(parts)
    feeds = {"airfoil", kind, *parts}
    out = {"airfoil": dict(config["airfoil"]),
           "assumptions": {name: {"value": entry["value"], "field": entry.get("field")}
                           for name, entry in config["assumptions"].items()
                           if _FIELD_PARTS.get((entry.get("field") or "").split(".")[0]) in feeds}}
    if kind == "aircraft":
        out["aircraft"] = dict(config["aircraft"])
    if "lqr" in parts:
        out["control"] = {key: config["control"][key] for key in ("Q", "X0", "R") if key in config["control"]}
    if "stability" in parts:
        out["stability"] = {"sweep_points": config["stability"]["sweep_points"]}
    if "tailoring" in parts:
        out["tailoring"] = {kind: config["tailoring"][kind]}
    return out


@dataclass(frozen=True)
class Grid:
    """The axes of one table's grid, evaluated from its config entry (:meth:`from_config`).

    Attributes
    ----------
    a_e : tuple or None
        Shear-centre positions [-] (Fig. 8's may hold ``"final"``, the tailored a_e).
    U, U_des : tuple or None
        Airspeeds, design airspeeds [-].
    U_max : float or None
        Largest airspeed of a stability sweep [-].
    tail_ratio : float, tuple or None
        b_t/b [-], one or several.
    outputs : tuple of str or None
        Channel names of a pole-zero table.
    """

    a_e: tuple | None = None
    U: tuple | None = None
    U_des: tuple | None = None
    U_max: float | None = None
    tail_ratio: float | tuple | None = None
    outputs: tuple | None = None

    #: Keys of a grid's config entry that are the workflow's (how its jobs split it), not its axes.
    WORKFLOW_KEYS = ("chunks",)

    @classmethod
    def from_config(cls, entry: Mapping, where: str = "grid") -> "Grid":
        """A grid from its config entry: a ``{start, stop, num}`` spec gives
        :func:`grid_values`, a list a tuple, a number itself.

        Parameters
        ----------
        entry : mapping
            E.g. the ``cost_grid.aircraft`` config entry.
        where : str
            Its config path, for the error message.

        Raises
        ------
        ValueError
            For a key that is neither an axis nor one of :attr:`WORKFLOW_KEYS`.
        """
        axes = {f.name for f in fields(cls)}
        unknown = sorted(set(entry) - axes - set(cls.WORKFLOW_KEYS))
        if unknown:
            raise ValueError(f"invalid {where}: unknown key(s) {unknown}; valid: {sorted(axes)}")
        return cls(**{key: _axis(value) for key, value in entry.items() if key in axes})

    def values(self, axis: str) -> np.ndarray:
        """Axis ``axis`` as an array [the axis' unit]."""
        value = getattr(self, axis)
        if value is None:
            raise ValueError(f"the grid has no {axis} axis")
        return np.asarray(value, dtype=float)


def _axis(value):
    if isinstance(value, Mapping):
        return tuple(grid_values(value).tolist())
    return tuple(value) if isinstance(value, list) else value


#: The table grids of a configuration, by config path (:attr:`Case.grids`).
GRID_PATHS = ("open_loop.aircraft", "open_loop.airfoil", "cost_grid.aircraft", "cost_grid.airfoil", "closed_loop",
              "pole_zero.aircraft", "pole_zero.airfoil", "tailoring.pole_zero_aircraft")


@dataclass(frozen=True)
class Case:
    """A whole configuration's case: both models' cases and every table grid.

    Attributes
    ----------
    airfoil, aircraft : ModelCase
        With every part (:data:`CASE_PARTS`).
    grids : dict of str to Grid
        By config path (:data:`GRID_PATHS`).
    root_locus : dict of str to tuple
        Airspeeds of each run's root loci (Figs. 9, 13) [-], by model kind.
    claims : dict
        The assumptions the claim checks read (field ``claims.<name>``), by name.
    """

    airfoil: ModelCase
    aircraft: ModelCase
    grids: dict
    root_locus: dict
    claims: dict

    @classmethod
    def from_config(cls, config: Mapping, *, schema: Mapping | None = None, where: str = "config") -> "Case":
        """Check and build the case of a whole configuration: the one place a configuration is
        checked, its values against ``schema`` first (:mod:`aeroservo.pipeline.config_schema`),
        then every model, law, run, grid and assumption range as the case is built.

        Parameters
        ----------
        config : mapping
            A whole configuration (``workflow/config/config.yaml``'s structure).
        schema : mapping, optional
            Its JSON schema (``workflow/schemas/config.schema.yaml``, read); None: the values'
            types and ranges are taken as checked already.
        where : str
            What the configuration is, for the schema's message (``"config"``).

        Raises
        ------
        ConfigError
            ``"<where>: invalid configuration: ..."``, every key the schema refuses.
        ValueError
            Naming the offending key and its valid range.
        """
        if schema is not None:
            from .config_schema import check_config  # it merges configurations with this module's

            check_config(config, schema, where)
        check_assumption_ranges(config["assumptions"])
        models = {kind: ModelCase.from_config(config, kind) for kind in MODEL_KINDS}
        grids = {path: Grid.from_config(get_key(config, path), path) for path in GRID_PATHS}
        loci = {kind: _axis(config["tailoring"]["root_locus"][f"{kind}_U"]) for kind in MODEL_KINDS}
        return cls(models["airfoil"], models["aircraft"], grids, loci, assumption_values(config["assumptions"], "claims"))

    def model(self, kind: str) -> ModelCase:
        """The ``kind`` model's case."""
        _check_model(kind)
        return getattr(self, kind)
