"""The package a user imports: installed (README, Quick start), lazy, with its console script."""
import ast
import importlib.metadata
import os
import shutil
import subprocess
import sys
import tomllib
import zipfile
from pathlib import Path

import pytest
import yaml

import aeroservo
from aeroservo.tools import cli

ROOT = Path(__file__).resolve().parents[1]
PACKAGE = ROOT / "src" / "aeroservo"


def _module_files():
    """Every module of the package but the pipeline's plumbing (aeroservo.workflow): its
    ``__init__.py`` and every module of each layer (``physics/models.py``,
    ``paper/claims/records.py``)."""
    layers = [PACKAGE / name for name in aeroservo.LAYERS if name != "workflow"]
    return [PACKAGE / "__init__.py"] + [path for layer in layers for path in sorted(layer.rglob("*.py"))]


def _package_of(path):
    """The subpackage of aeroservo the module file ``path`` is in (``"paper.claims"``), or ``""``."""
    return "" if path.parent == PACKAGE else ".".join(path.parent.relative_to(PACKAGE).parts)


def _name(path):
    """``path`` as the tests name it: relative to the package (``paper/claims/records.py``)."""
    return str(path.relative_to(PACKAGE))


def _run_python(code, cwd):
    """Run ``code`` in a fresh interpreter of this venv, without PYTHONPATH (as a user would)."""
    env = {"PATH": "/usr/bin:/bin"}
    return subprocess.run([sys.executable, "-c", code], cwd=cwd, env=env, capture_output=True, text=True, timeout=120)


def test_aeroservo_is_imported_from_this_checkout_as_installed(tmp_path):
    done = _run_python("import aeroservo; print(aeroservo.__file__)", tmp_path)
    assert done.returncode == 0, (
        f"`import aeroservo` fails outside the checkout: run the README's quick start "
        f"(`.venv/bin/pip install --no-deps --no-build-isolation -e .`)\n{done.stderr}")
    assert Path(done.stdout.strip()) == ROOT / "src" / "aeroservo" / "__init__.py"


def test_import_loads_no_numerics_until_a_name_is_used(tmp_path):
    code = ("import sys, aeroservo; print('scipy' in sys.modules, 'pandas' in sys.modules); "
            "aeroservo.Airfoil; print('scipy' in sys.modules)")
    done = _run_python(code, tmp_path)
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ["False", "False", "True"]


def test_figure_functions_load_neither_scipy_nor_pyplot(tmp_path):
    # the figure jobs import only aeroservo.figures.plots (Fig. 1's schematic builds the model, so needs scipy)
    code = ("import sys, aeroservo.figures.plots; "
            "print('scipy' in sys.modules, 'matplotlib.pyplot' in sys.modules)")
    done = _run_python(code, tmp_path)
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ["False", "False"]


def test_the_modules_every_snakemake_start_up_imports_leave_scipy_stats_out(tmp_path):
    # common.smk imports these at parse time (every build, dry run and test that runs Snakemake);
    # scipy.stats alone takes about 1 s to import, so the search imports its Sobol sampler lazily
    code = ("import sys, aeroservo.paper.search, aeroservo.pipeline.cases, aeroservo.design.tailoring, aeroservo.pipeline.products; "
            "print('scipy.stats' in sys.modules)")
    done = _run_python(code, tmp_path)
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ["False"]


def test_every_public_name_and_submodule_resolves():
    for name in aeroservo.__all__:
        assert getattr(aeroservo, name) is getattr(importlib.import_module(
            f"aeroservo.{aeroservo._EXPORTS[name]}"), name)
    assert aeroservo.physics is importlib.import_module("aeroservo.physics")
    assert set(aeroservo.__all__) <= set(dir(aeroservo))


def test_every_module_is_in_a_layer():
    assert {p.stem for p in PACKAGE.glob("*.py")} == {"__init__"}
    assert {p.parent.name for p in PACKAGE.glob("*/__init__.py")} == set(aeroservo.LAYERS) == aeroservo._SUBMODULES


def test_the_module_files_of_the_tests_include_every_layer_and_the_claims():
    names = {_name(path) for path in _module_files()}
    assert {"paper/claims/__init__.py", "paper/claims/records.py", "physics/stability.py"} <= names
    assert not any(name.startswith("workflow/") for name in names)


def _layer(dotted: str) -> int:
    return aeroservo.LAYERS.index(dotted.split(".")[0])


def test_no_layer_imports_one_above_it():
    """Each module imports only from its own layer and the ones below (aeroservo.LAYERS): the
    physics knows nothing of the pipeline, the pipeline nothing of the paper's claims."""
    from aeroservo.workflow.sources import sibling_imports

    upward = {_name(path): sorted(m for m in sibling_imports(path.read_text(), _package_of(path))
                                  if _layer(m) > _layer(_package_of(path)))
              for path in _module_files() if path.parent != PACKAGE}
    assert not {name: found for name, found in upward.items() if found}


def test_the_layering_test_sees_an_upward_import():
    from aeroservo.workflow.sources import sibling_imports

    found = sibling_imports("from ..pipeline.cases import Case\n", "physics")
    assert found == {"pipeline.cases"} and _layer("pipeline.cases") > _layer("physics")


def test_every_relative_import_of_a_name_from_the_package_names_a_module():
    """common.smk's src() reads ``from . import x`` as module x.py (a rule input); ``from . import
    __version__`` stopped every Snakemake start-up with a FileNotFoundError."""
    modules = {_name(path).removesuffix(".py").replace("/", ".") for path in _module_files()}
    found = {(_name(path), alias.name) for path in _module_files()
             for node in ast.walk(ast.parse(path.read_text()))
             if isinstance(node, ast.ImportFrom) and node.level == 1 and node.module is None
             for alias in node.names
             if ".".join(filter(None, (_package_of(path), alias.name))) not in modules | aeroservo._SUBMODULES}
    assert not found, f"import these by module, or absolutely (`import aeroservo`): {sorted(found)}"


# Private helpers one module takes from another (none: each is public where it is shared).
KNOWN_PRIVATE_USES = set()


def _private_uses(path):
    """``from .x import _y`` (``..x`` in a subpackage) and ``x._y`` for sibling modules ``x``
    imported by ``path``."""
    tree = ast.parse(path.read_text())
    siblings, uses = set(), set()
    for node in ast.walk(tree):
        if isinstance(node, ast.ImportFrom) and node.level >= 1:
            names = [a.name for a in node.names]
            uses |= {f"{node.module}.{n}" for n in names if node.module and n.startswith("_")}
            if node.module is None:
                siblings |= {a.asname or a.name for a in node.names}
    for node in ast.walk(tree):
        if (isinstance(node, ast.Attribute) and isinstance(node.value, ast.Name) and node.value.id in siblings
                and node.attr.startswith("_") and not node.attr.startswith("__")):
            uses.add(f"{node.value.id}.{node.attr}")
    return {(_name(path), use) for use in uses}


def test_no_module_uses_another_modules_private_names():
    found = set().union(*(_private_uses(p) for p in _module_files()))
    assert found == KNOWN_PRIVATE_USES


# The package's one I/O command may name its reference folder's files; every other module speaks of
# table ids (aeroservo.pipeline.catalogue), and the workflow alone says which file holds a table.
FILE_NAMING_MODULES = {"tools/cli.py"}


def _csv_literals(source: str) -> list[tuple[int, str]]:
    """``(line, text)`` of every string constant naming a ``.csv`` file, docstrings (bare string
    statements) aside; the parts of an f-string are constants too."""
    tree = ast.parse(source)
    docstrings = {id(node.value) for node in ast.walk(tree)
                  if isinstance(node, ast.Expr) and isinstance(node.value, ast.Constant)}
    return [(node.lineno, node.value) for node in ast.walk(tree)
            if isinstance(node, ast.Constant) and isinstance(node.value, str) and ".csv" in node.value
            and id(node) not in docstrings]


def test_the_csv_finder_sees_code_and_skips_docstrings():
    source = '"""Reads ``x.csv``."""\ndef f(u):\n    """``y.csv``"""\n    return f"fig06_{u}.csv", "a.csv"\n'
    assert sorted(text for _, text in _csv_literals(source)) == [".csv", "a.csv"]


def test_no_data_file_name_in_src_outside_the_command():
    found = {(_name(path), line, text) for path in _module_files()
             if _name(path) not in FILE_NAMING_MODULES for line, text in _csv_literals(path.read_text())}
    assert not found, f"file names in src (use a table id of aeroservo.pipeline.catalogue): {sorted(found)}"


def test_unknown_attribute_names_itself():
    with pytest.raises(AttributeError, match="no attribute 'Airfoyl'"):
        aeroservo.Airfoyl  # noqa: B018


def test_console_script_is_registered():
    scripts = {ep.name: ep.value for ep in importlib.metadata.entry_points(group="console_scripts")}
    assert scripts.get("aeroservo") == "aeroservo.tools.cli:main"
    assert (Path(sys.executable).parent / "aeroservo").is_file()


# --- fit to be cited and reused (issue 19, item 4) ------------------------------------------

PYPROJECT = tomllib.loads((ROOT / "pyproject.toml").read_text())["project"]


def test_the_version_is_the_package_metadata_and_the_command_prints_it(capsys):
    assert aeroservo.__version__ == importlib.metadata.version("aeroservo") == PYPROJECT["version"]
    assert "__version__" in dir(aeroservo)
    with pytest.raises(SystemExit) as done:
        cli.main(["--version"])
    assert done.value.code == 0 and capsys.readouterr().out == f"aeroservo {PYPROJECT['version']}\n"


def test_the_licence_and_the_citation_agree_with_pyproject():
    assert PYPROJECT["license"] == "MIT" and PYPROJECT["license-files"] == ["LICENSE"]
    assert (ROOT / "LICENSE").read_text().startswith("MIT License\n")
    cff = yaml.safe_load((ROOT / "CITATION.cff").read_text())
    assert (cff["cff-version"], cff["type"], cff["version"], cff["license"]) == (
        "1.2.0", "software", PYPROJECT["version"], PYPROJECT["license"])
    paper, = cff["references"]
    assert [a["family-names"] for a in paper["authors"]] == ["Zeiler", "Weisshaar"]
    assert (paper["journal"], paper["volume"], paper["issue"], paper["year"]) == ("Journal of Aircraft", 25, 1, 1988)
    assert "86-1005" in paper["notes"]
    assert f"## {PYPROJECT['version']} (" in (ROOT / "CHANGELOG.md").read_text()


def test_a_wheel_builds_and_installs_in_a_fresh_venv(tmp_path):
    """`pip wheel --no-deps --no-build-isolation .`, then `import aeroservo` from a venv holding only it."""
    source = tmp_path / "source"
    source.mkdir()
    for name in ("pyproject.toml", "README.md", "LICENSE", "src"):
        copy = shutil.copytree if (ROOT / name).is_dir() else shutil.copy2
        copy(ROOT / name, source / name, **({"ignore": shutil.ignore_patterns("__pycache__", "*.egg-info")}
                                           if (ROOT / name).is_dir() else {}))
    wheels, venv = tmp_path / "wheels", tmp_path / "venv"
    steps = [[sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "--no-index", "-q",
              "-w", str(wheels), "."],
             [sys.executable, "-m", "venv", str(venv)]]
    for step in steps:
        done = subprocess.run(step, cwd=source, capture_output=True, text=True, timeout=300)
        assert done.returncode == 0, done.stdout[-2000:] + done.stderr[-2000:]
    wheel, = wheels.glob("aeroservo-*.whl")
    with zipfile.ZipFile(wheel) as archive:
        names = set(archive.namelist())
    modules = {f"aeroservo/{p.relative_to(PACKAGE).as_posix()}" for p in PACKAGE.rglob("*.py")
               if "__pycache__" not in p.parts}
    assert modules <= names, sorted(modules - names)
    assert "aeroservo/figures/aeroservo.mplstyle" in names  # the figure style (aeroservo.figures.style.STYLE)
    assert f"aeroservo-{PYPROJECT['version']}.dist-info/licenses/LICENSE" in names, sorted(names)
    python = venv / "bin" / "python"
    alone = {k: v for k, v in os.environ.items() if k != "PYTHONPATH"}  # nothing but the venv
    done = subprocess.run([python, "-m", "pip", "install", "--no-deps", "--no-index", "-q", str(wheel)],
                          env=alone, capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stderr[-2000:]
    code = "import aeroservo; print(aeroservo.__version__); print(aeroservo.__file__)"
    done = subprocess.run([python, "-c", code], cwd=tmp_path, env={"PATH": "/usr/bin:/bin"},
                          capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    version, where = done.stdout.split()
    assert version == PYPROJECT["version"] and Path(where).is_relative_to(venv), done.stdout
    assert (venv / "bin" / "aeroservo").is_file()  # the console script (its numerics need the lock's packages)


def _ast_sibling_imports(text, package=""):
    """What :func:`aeroservo.workflow.sources.sibling_imports` should give, from the syntax tree: a
    relative import resolved from ``package`` (``from .x.y import z`` in ``paper``: ``paper.x.y``)."""
    found = set()
    parts = package.split(".") if package else []
    for node in ast.walk(ast.parse(text)):
        if isinstance(node, ast.ImportFrom) and node.level >= 1:
            base = parts[:len(parts) + 1 - node.level]
            names = [alias.name for alias in node.names] if node.module is None else [node.module]
            found.update(".".join([*base, name]) for name in names)
        elif isinstance(node, ast.ImportFrom) and node.module and node.module.startswith("aeroservo."):
            found.add(node.module.removeprefix("aeroservo."))
    return found


def test_the_rule_inputs_import_scan_reads_what_python_imports():
    """common.smk's src() finds a module's sibling imports with a regular expression
    (aeroservo.workflow.sources), not a parse: it must give what the syntax tree gives."""
    from aeroservo.workflow.sources import sibling_imports

    differ = {_name(path): sibling_imports(path.read_text(), _package_of(path))
              ^ _ast_sibling_imports(path.read_text(), _package_of(path)) for path in _module_files()}
    assert not {name: d for name, d in differ.items() if d}
    claims = PACKAGE / "paper" / "claims" / "__init__.py"
    assert sibling_imports(claims.read_text(), "paper.claims") >= {"paper.claims.records"}


def test_the_import_scan_resolves_a_subpackage_s_relative_imports():
    from aeroservo.workflow.sources import sibling_imports

    text = ("from .records import Claim\nfrom . import tables\nfrom ...physics.stability import x\n"
            "from .. import search\ndef f():\n    from ...pipeline.evaluation import (\n        a,\n        b,\n    )\n")
    expected = {"paper.claims.records", "paper.claims.tables", "physics.stability", "paper.search",
                "pipeline.evaluation"}
    assert sibling_imports(text, "paper.claims") == _ast_sibling_imports(text, "paper.claims") == expected
    assert sibling_imports("from aeroservo.paper.claims import Claim\n") == {"paper.claims"}
    with pytest.raises(ValueError, match="beyond the package"):
        sibling_imports("from .... import x\n", "paper.claims")


def test_every_data_file_of_the_package_is_a_rule_input_of_its_reader():
    """A data file beside the modules (the figure style) is followed as a rule input only when
    aeroservo.workflow.sources.DATA_FILES names it, under a module that exists."""
    from aeroservo.workflow.sources import DATA_FILES

    data = {p.relative_to(PACKAGE).as_posix() for p in PACKAGE.rglob("*")
            if p.is_file() and p.suffix not in (".py", ".pyc") and "__pycache__" not in p.parts}
    assert data == {name for names in DATA_FILES.values() for name in names}
    assert all(PACKAGE.joinpath(*module.split(".")).with_suffix(".py").is_file() for module in DATA_FILES)
