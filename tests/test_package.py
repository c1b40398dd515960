"""The package a user imports: installed (README, Quick start), lazy, with its console script."""
import importlib.metadata
import subprocess
import sys
from pathlib import Path

import pytest

import aeroservo

ROOT = Path(__file__).resolve().parents[1]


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
    # the figure jobs import only aeroservo.plots (Fig. 1's schematic builds the model, so needs scipy)
    code = ("import sys, aeroservo.plots; "
            "print('scipy' in sys.modules, 'matplotlib.pyplot' in sys.modules)")
    done = _run_python(code, tmp_path)
    assert done.returncode == 0, done.stderr
    assert done.stdout.split() == ["False", "False"]


def test_every_public_name_and_submodule_resolves():
    for name in aeroservo.__all__:
        assert getattr(aeroservo, name) is getattr(importlib.import_module(
            f"aeroservo.{aeroservo._EXPORTS[name]}"), name)
    assert aeroservo.stability is importlib.import_module("aeroservo.stability")
    assert set(aeroservo.__all__) <= set(dir(aeroservo))


def test_unknown_attribute_names_itself():
    with pytest.raises(AttributeError, match="no attribute 'Airfoyl'"):
        aeroservo.Airfoyl  # noqa: B018


def test_console_script_is_registered():
    scripts = {ep.name: ep.value for ep in importlib.metadata.entry_points(group="console_scripts")}
    assert scripts.get("aeroservo") == "aeroservo.cli:main"
    assert (Path(sys.executable).parent / "aeroservo").is_file()
