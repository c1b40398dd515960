"""Start-up reading of the pipeline's YAML files (the config and the studies): read as written, or
rejected before any job runs, naming the file, line and column.

No science here; used by the Snakefile and :mod:`aeroservo.workflow.studies`. :func:`load_yaml`
refuses parse errors, duplicate keys, an empty file and a document that is not a mapping, each
named by file, line and column. The values are then checked against the schema by the case
(:mod:`aeroservo.pipeline.config_schema`, through
:meth:`aeroservo.pipeline.cases.Case.from_config`).
"""
from __future__ import annotations

from pathlib import Path

import yaml

# the one error of a start-up check, with the values' checks (re-exported: the Snakefile raises it)
from ..pipeline.config_schema import ConfigError

__all__ = ["ConfigError", "load_yaml"]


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
