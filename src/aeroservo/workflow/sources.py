"""Which modules of ``aeroservo`` a module imports: how workflow/rules/common.smk's ``src()`` finds
the src files a rule uses (its inputs, so that a change to one reruns exactly the jobs that use it).

Read with one regular expression instead of :func:`ast.parse` (a third of a dry run's start-up went
to parsing the modules); tests/test_package.py checks that both give the same modules for every
module of the package.
"""
from __future__ import annotations

import re

#: The package's data files, by the module that reads them: inputs of every rule whose code
#: imports that module, as its source is (tests/test_package.py: every data file is listed).
DATA_FILES = {"figures.style": ("figures/aeroservo.mplstyle",)}

# `from . import a, b`, `from .x import y`, `from ..x import y` (in a subpackage), `from aeroservo.x
# import y` (parenthesised names too), at any indentation (a function's lazy import counts)
_IMPORT = re.compile(r"^[ \t]*from[ \t]+(\.+|aeroservo\.)([\w.]*)[ \t]+import[ \t]+(\([^)]*\)|[^\n]*)", re.M)


def _names(listed: str) -> set:
    names = set()
    for line in listed.strip("()").splitlines():
        for name in line.split("#")[0].split(","):
            if name.strip():
                names.add(name.split(" as ")[0].strip())
    return names


def sibling_imports(text: str, package: str = "") -> set:
    """The modules of ``aeroservo`` that the module source ``text`` imports.

    Parameters
    ----------
    text : str
        A module's source.
    package : str, optional
        The subpackage of ``aeroservo`` the module is in, dotted below ``aeroservo``
        (``"paper.claims"`` for ``paper/claims/__init__.py`` and ``paper/claims/records.py``);
        empty for a module of ``aeroservo`` itself. Relative imports are resolved from it.

    Returns
    -------
    set of str
        Dotted names below ``aeroservo``, of a module or of a name a package's ``__init__``
        defines: in ``design``, ``from .control import x`` gives ``design.control``, ``from
        ..physics.models import x`` and ``from aeroservo.physics.models import x`` give
        ``physics.models``, and ``from . import sensitivity`` gives ``design.sensitivity``.
    """
    found = set()
    for prefix, module, listed in _IMPORT.findall(text):
        if prefix == "aeroservo.":
            found.add(module)
            continue
        parts = package.split(".") if package else []
        if len(prefix) - 1 > len(parts):
            raise ValueError(f"relative import {prefix}{module} reaches beyond the package aeroservo")
        base = parts[:len(parts) + 1 - len(prefix)]
        found |= {".".join([*base, name]) for name in (_names(listed) if not module else {module})}
    return found
