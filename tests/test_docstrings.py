"""Docstring test in the manner of python-control's ``test_docstrings.py`` (issue 10 item 8).

Every public function and class of the ``aeroservo`` namespace and of each public module
(``aeroservo._SUBMODULES``; a module's ``__all__``, or its public names defined there) must

* have a numpydoc ``Parameters`` section (classes: ``Parameters`` or ``Attributes``) that names
  every argument of its signature (``self``/``cls`` aside; ``*args`` as ``*args``), and
* give units in brackets for every parameter that is a physical quantity: checkable rule, an
  entry whose type mentions ``float``, ``complex``, ``array_like`` or ``ndarray`` must have a
  ``[...]`` in its type line or description (``[-]`` for dimensionless). Types that mention
  ``bool``, ``str``, ``int`` or ``object`` (flags, labels, counts, indices), and mappings,
  callables and models, are exempt.
"""
from __future__ import annotations

import importlib
import inspect
import pkgutil
import re

import aeroservo

_SECTION = re.compile(r"^\s*([A-Z][A-Za-z ]+)\n\s*-{3,}\s*$", re.MULTILINE)
_QUANTITY_TYPE = re.compile(r"\b(float|complex|array_like|ndarray)\b")
_NOT_QUANTITY_TYPE = re.compile(r"\b(bool|str|int|object)\b")
_UNITS = re.compile(r"\[[^\]]*\]")


def _public_objects(module):
    names = getattr(module, "__all__", None)
    if names is None:
        names = [n for n, v in vars(module).items()
                 if not n.startswith("_") and getattr(v, "__module__", None) == module.__name__]
    for name in names:
        obj = getattr(module, name)
        if inspect.isfunction(obj) or inspect.isclass(obj):
            yield f"{module.__name__}.{name}", obj


def _layer_modules():
    """Each layer's modules and subpackages (a subpackage through its ``__all__``), the plumbing aside."""
    for layer in aeroservo.LAYERS[:-1]:
        package = importlib.import_module(f"aeroservo.{layer}")
        for info in pkgutil.iter_modules(package.__path__):
            yield importlib.import_module(f"aeroservo.{layer}.{info.name}")


def _all_public():
    seen = {}
    modules = [aeroservo, *_layer_modules()]
    for module in modules:
        for qualname, obj in _public_objects(module):
            seen.setdefault(id(obj), (qualname, obj))
    return sorted(seen.values(), key=lambda item: item[0])


PUBLIC = _all_public()


def sections(doc: str) -> dict[str, str]:
    """Split a cleaned numpydoc docstring into ``{header: body}``."""
    matches = list(_SECTION.finditer(doc))
    return {m.group(1).strip(): doc[m.end():(matches[i + 1].start() if i + 1 < len(matches)
                                            else len(doc))]
            for i, m in enumerate(matches)}


def parameter_entries(body: str) -> dict[str, tuple[str, str]]:
    """``{name: (type, type + description)}`` of a Parameters/Attributes section body."""
    lines = body.strip("\n").splitlines()
    indent = min((len(ln) - len(ln.lstrip()) for ln in lines if ln.strip()), default=0)
    entries, current = {}, []
    for line in lines:
        if line.strip() and len(line) - len(line.lstrip()) == indent:
            head, kind = (re.split(r"\s+:(?:\s+|$)", line.strip(), maxsplit=1) + [""])[:2]
            current = [kind]
            for name in head.split(","):
                entries[name.strip()] = current
        elif current:
            current.append(line.strip())
    return {name: (text[0], " ".join(text)) for name, text in entries.items()}


def signature_parameters(obj) -> list[tuple[str, str]]:
    try:
        sig = inspect.signature(obj)
    except (TypeError, ValueError):
        return []
    out = []
    for p in sig.parameters.values():
        if p.name in ("self", "cls"):
            continue
        prefix = {p.VAR_POSITIONAL: "*", p.VAR_KEYWORD: "**"}.get(p.kind, "")
        out.append((p.name, prefix + p.name))
    return out


def documented_parameters(obj) -> dict[str, tuple[str, str]]:
    found = sections(inspect.cleandoc(obj.__doc__ or ""))
    headers = ("Parameters", "Attributes") if inspect.isclass(obj) else ("Parameters",)
    entries = {}
    for header in headers:
        entries.update(parameter_entries(found.get(header, "")))
    return entries


def missing_parameters(obj) -> list[str]:
    entries = documented_parameters(obj)
    return [name for name, starred in signature_parameters(obj)
            if name not in entries and starred not in entries]


def missing_units(obj) -> list[str]:
    entries = documented_parameters(obj)
    names = {name for name, _ in signature_parameters(obj)}
    return [name for name, (kind, text) in entries.items()
            if name.lstrip("*") in names and _QUANTITY_TYPE.search(kind)
            and not _NOT_QUANTITY_TYPE.search(kind) and not _UNITS.search(text)]


def offences(qualname, obj) -> list[str]:
    """What ``obj``'s docstring breaks of the rules above (the module docstring), one line each."""
    if not signature_parameters(obj):
        return []
    if not obj.__doc__:
        return [f"{qualname} has no docstring"]
    found = []
    missing = missing_parameters(obj)
    if missing:
        found.append(f"{qualname}: parameters not in its docstring: {missing}")
    # prose inside a Parameters section would read as an entry: it belongs in Notes
    bad = [name for name in documented_parameters(obj) if not re.fullmatch(r"\*{0,2}\w+", name)]
    if bad:
        found.append(f"{qualname}: Parameters/Attributes lines that are not parameter names: {bad}")
    units = missing_units(obj)
    if units:
        found.append(f"{qualname}: float/array parameters without [units]: {units}")
    return found


def test_public_objects_found():
    names = [qualname for qualname, _ in PUBLIC]
    assert len(names) > 50
    assert "aeroservo.physics.flutter.aerodynamic_matrix" in names


def test_every_public_docstring_documents_its_parameters_with_units():
    """One test for the whole namespace: its failure lists every offender, one line each."""
    found = [line for qualname, obj in PUBLIC for line in offences(qualname, obj)]
    assert not found, f"{len(found)} docstring problems:\n" + "\n".join(found)


def test_checks_can_fail():
    def undocumented(speed, count):
        """Nothing.

        Parameters
        ----------
        speed : float
            Airspeed.
        """
    assert missing_parameters(undocumented) == ["count"]
    assert missing_units(undocumented) == ["speed"]
    assert offences("undocumented", undocumented) == [
        "undocumented: parameters not in its docstring: ['count']",
        "undocumented: float/array parameters without [units]: ['speed']"]
