"""Start-up checks of the pipeline's YAML files (the config and the studies): read as written, or
rejected before any job runs, naming the file, line and column or the key.

No science here; used by the Snakefile and workflow/rules/common.smk. What is checked:

- the YAML itself (:func:`load_yaml`): parse errors, duplicate keys, an empty file and a document
  that is not a mapping, each named by file, line and column;
- the values (:func:`config_errors`): the JSON schema, with an integer that must be written as an
  integer (JSON schema's ``integer`` takes 41.0), a grid whose ends differ (keyword
  ``x-nonzero-span`` in the schema), every number finite (no .nan or .inf anywhere), no key that
  has moved (keyword ``x-moved-to``: ``control.R`` is the assumption ``control_effort_scale``,
  and the message names it) and no more cost-grid chunks than shear-centre rows;
- distinct design speeds (the schema makes ``closed_loop.U_des`` unique) never share a file: their
  label (:func:`aeroservo.pipeline.catalogue.udes_label`) is the value exactly;
- the reconstruction search's grid overrides (:func:`grid_override_errors`), applied
  to the config as a candidate's are, must leave a configuration that passes the same checks.
"""
from __future__ import annotations

import math
import numbers
from pathlib import Path

import jsonschema
import yaml

__all__ = ["ConfigError", "load_yaml", "config_errors", "check_config", "grid_override_errors"]


class ConfigError(ValueError):
    """A YAML file or a configuration value the pipeline cannot take (the message says where)."""


class _Strict:
    """A safe loader's constructor, except that a key given twice in one mapping is an error
    (PyYAML keeps the last value silently)."""

    def construct_mapping(self, node, deep=False):
        seen = {}
        for key_node, _ in node.value:
            if key_node.tag == "tag:yaml.org,2002:merge":
                continue  # keys merged in with << may be overridden
            key = self.construct_object(key_node, deep=True)
            try:
                first = seen.setdefault(key, key_node.start_mark)
            except TypeError:
                continue  # an unhashable key: the base class reports it
            if first is not key_node.start_mark:
                raise yaml.MarkedYAMLError(problem=f"duplicate key {key!r} (first given at line {first.line + 1}, "
                                                   f"column {first.column + 1})", problem_mark=key_node.start_mark)
        return super().construct_mapping(node, deep=deep)


class _StrictLoader(_Strict, yaml.SafeLoader):
    """PyYAML's pure-Python safe loader, strict: its messages name the line and column."""


#: The same strict loader on libyaml's parser when PyYAML has it, about ten times faster; a file
#: it refuses is read again by :class:`_StrictLoader`, whose messages the checks give.
_FastStrictLoader = type("_FastStrictLoader", (_Strict, yaml.CSafeLoader), {}) if yaml.__with_libyaml__ else None


def _document(text: str, loader_class):
    """(node, data) of the one YAML document ``text``."""
    loader = loader_class(text)
    try:
        node = loader.get_single_node()
        return node, None if node is None else loader.construct_document(node)
    finally:
        loader.dispose()


def _where(path, mark) -> str:
    return f"{path}, line {mark.line + 1}, column {mark.column + 1}"


def load_yaml(path, what: str = "", name=None) -> dict:
    """The mapping in the YAML file ``path``, read strictly.

    Parameters
    ----------
    path : str or Path
    what : str, optional
        What the file holds, for the messages (e.g. "a study: keys description, base, products").
    name : str, optional
        The file as the messages name it (default ``path``).

    Raises
    ------
    ConfigError
        For text that is not UTF-8, YAML that does not parse, a duplicate key, an empty file or a
        document that is not a mapping, naming the file, line and column.
    """
    path, name = Path(path), name or path
    try:
        text = path.read_bytes().decode("utf-8")
    except UnicodeDecodeError as error:
        raise ConfigError(f"{name}: not UTF-8 text (byte {error.start})") from None
    try:
        if _FastStrictLoader is not None:
            try:
                node, data = _document(text, _FastStrictLoader)
            except yaml.YAMLError:
                node, data = _document(text, _StrictLoader)  # the message, as the checks give it
        else:
            node, data = _document(text, _StrictLoader)
    except yaml.MarkedYAMLError as error:
        context = "" if error.context_mark is None else f" ({error.context}: {_where(name, error.context_mark)})"
        raise ConfigError(f"{_where(name, error.problem_mark or error.context_mark)}: {error.problem}{context}") from None
    except yaml.YAMLError as error:
        raise ConfigError(f"{name}: not valid YAML ({error})") from None
    holds = f" ({what})" if what else ""
    if node is None:
        raise ConfigError(f"{name}, line 1, column 1: the file is empty; it must be a mapping{holds}")
    if not isinstance(data, dict):
        kind = "list" if isinstance(data, list) else f"single value {data!r}"
        raise ConfigError(f"{_where(name, node.start_mark)}: the document is a {kind}; it must be a mapping{holds}")
    return data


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
    """Every reason why ``config`` is not a valid configuration under ``schema`` (a mapping), as
    ``"<key>: <message>"`` lines; empty if it is valid."""
    found = list(_nonfinite(config))
    for error in sorted(_validator(schema).iter_errors(config), key=lambda e: list(map(str, e.absolute_path))):
        found.append(f"{_key(error.absolute_path)}: {_message(error)}")
    if not found:  # the schema holds: the cross-field checks can rely on it
        found = list(_chunk_errors(config))
    return found


def check_config(config, schema, where: str) -> None:
    """Raise :class:`ConfigError` listing :func:`config_errors`, prefixed with ``where``."""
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
    """
    from aeroservo.paper.search import deep_merge, nested

    overrides = (config.get("reconstruction_search") or {}).get("grids") or {}
    inside = sorted(f"{k!r} is inside {o!r}" for k in overrides for o in overrides if k.startswith(f"{o}."))
    if inside:  # one would be lost or fail, by their order
        return [f"reconstruction_search.grids: key paths overlap ({'; '.join(inside)}); set each value once"]
    merged = deep_merge(config, nested(overrides))
    return [f"reconstruction_search.grids, with its overrides applied: {line}"
            for line in config_errors(merged, schema)]
