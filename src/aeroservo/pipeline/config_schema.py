"""The configuration's values checked against its schema, before any case is built from it.

Pure: a configuration and its schema (mappings) in, the reasons it is invalid out. What is checked:
the JSON schema, with an integer that must be written as an integer (JSON schema's ``integer``
takes 41.0), a grid whose ends differ (keyword ``x-nonzero-span`` in the schema), every number
finite (no .nan or .inf anywhere), no key that has moved (keyword ``x-moved-to``: ``control.R``
is the assumption ``control_effort_scale``, and the message names it) and no more cost-grid
chunks than shear-centre rows (and distinct design speeds, unique by the schema, never share a
file: their label, :func:`aeroservo.pipeline.catalogue.udes_label`, is the value exactly); and
the reconstruction search's grid overrides
(:func:`grid_override_errors`), applied to the config as a candidate's are, must leave a
configuration that passes the same checks. :meth:`aeroservo.pipeline.cases.Case.from_config`
runs these first when given the schema; reading the YAML files is the workflow's
(:mod:`aeroservo.workflow.config_checks`).
"""
from __future__ import annotations

import math
import numbers

import jsonschema

from .cases import deep_merge, nested

__all__ = ["ConfigError", "config_errors", "check_config", "grid_override_errors"]


class ConfigError(ValueError):
    """A YAML file or a configuration value the pipeline cannot take (the message says where)."""


def _is_int(value) -> bool:
    return isinstance(value, int) and not isinstance(value, bool)


def _nonzero_span(_validator, enabled, instance, _schema):
    if enabled and isinstance(instance, dict) and "start" in instance and instance.get("start") == instance.get("stop"):
        yield jsonschema.ValidationError(f"start == stop == {instance['start']!r}: a grid of num points needs "
                                         "start != stop")


def _moved_to(_validator, new_key, instance, _schema):
    """A key that is no longer read: any value is rejected, naming the key that replaced it."""
    yield jsonschema.ValidationError(f"{instance!r}: this key is no longer read; it moved to {new_key} "
                                     f"(set {new_key} instead and delete this key)")


def _validator(schema):
    base = jsonschema.validators.validator_for(schema)
    strict = jsonschema.validators.extend(
        base, validators={"x-nonzero-span": _nonzero_span, "x-moved-to": _moved_to},
        type_checker=base.TYPE_CHECKER.redefine("integer", lambda _checker, value: _is_int(value)))
    return strict(schema)


def _key(path) -> str:
    return ".".join(map(str, path)) or "(top level)"


def _nonfinite(node, path=()):
    if isinstance(node, dict):
        for key, value in node.items():
            yield from _nonfinite(value, path + (key,))
    elif isinstance(node, list):
        for i, value in enumerate(node):
            yield from _nonfinite(value, path + (i,))
    elif isinstance(node, numbers.Real) and not math.isfinite(node):
        yield f"{_key(path)} = {node!r}: every number must be finite"


def _chunk_errors(config):
    """A chunk is a job of shear-centre rows; an empty one fails inside the job."""
    for model, grid in (config.get("cost_grid") or {}).items():
        rows, chunks = grid["a_e"]["num"], grid["chunks"]
        if chunks > rows:
            yield (f"cost_grid.{model}.chunks = {chunks}: more chunks than shear-centre rows "
                   f"(cost_grid.{model}.a_e.num = {rows}); use at most {rows}")


def _message(error) -> str:
    """jsonschema's message, except that a value matching none of a ``oneOf``/``anyOf``'s forms
    says what each form wants (jsonschema says only "not valid under any of the given schemas"),
    after the schema's ``description`` of the value when it has one."""
    if error.validator not in ("oneOf", "anyOf") or not error.context:
        return error.message
    wants = "; ".join(dict.fromkeys(sub.message for sub in error.context))
    what = error.schema.get("description")
    return f"{error.instance!r} is none of its forms{f' ({what})' if what else ''}: {wants}"


def config_errors(config, schema) -> list:
    """Every reason why ``config`` is not a valid configuration under ``schema``.

    Parameters
    ----------
    config : mapping
        A whole configuration.
    schema : mapping
        Its JSON schema (``workflow/schemas/config.schema.yaml``, read).

    Returns
    -------
    list of str
        ``"<key>: <message>"`` lines; empty if it is valid.
    """
    found = list(_nonfinite(config))
    for error in sorted(_validator(schema).iter_errors(config), key=lambda e: list(map(str, e.absolute_path))):
        found.append(f"{_key(error.absolute_path)}: {_message(error)}")
    if not found:  # the schema holds: the cross-field checks can rely on it
        found = list(_chunk_errors(config))
    return found


def check_config(config, schema, where: str) -> None:
    """Raise :class:`ConfigError` listing :func:`config_errors`, prefixed with ``where``.

    Parameters
    ----------
    config, schema : mapping
        As for :func:`config_errors`.
    where : str
        What the configuration is, for the message (``"config"``).
    """
    found = config_errors(config, schema)
    if found:
        raise ConfigError(f"{where}: invalid configuration:\n  " + "\n  ".join(found))


def grid_override_errors(config, schema) -> list:
    """Every reason why the search's grid overrides (``reconstruction_search.grids``, values by
    dotted key path) make an invalid configuration, as lines naming the key; empty if they are valid.

    The overrides are applied to ``config`` as the search applies them to a candidate
    (:func:`aeroservo.paper.search.candidate_config`) and the result goes through :func:`config_errors`,
    so ``cost_grid.airfoil.a_e.num: 1`` or ``closed_loop.U_des: [6.0, 6.0]`` there is rejected as
    it is in the config itself. ``config`` must be valid already (the lines name the overrides).

    Parameters
    ----------
    config, schema : mapping
        As for :func:`config_errors`.

    Returns
    -------
    list of str
    """
    overrides = (config.get("reconstruction_search") or {}).get("grids") or {}
    inside = sorted(f"{k!r} is inside {o!r}" for k in overrides for o in overrides if k.startswith(f"{o}."))
    if inside:  # one would be lost or fail, by their order
        return [f"reconstruction_search.grids: key paths overlap ({'; '.join(inside)}); set each value once"]
    merged = deep_merge(config, nested(overrides))
    return [f"reconstruction_search.grids, with its overrides applied: {line}"
            for line in config_errors(merged, schema)]
