"""Shared fixtures: one built copy of the project for every test that needs a built pipeline tree.

Building the pipeline takes most of a minute; the tests that drive Snakemake on a built tree copy
the checkout's own build (modification times kept) and bring it up to date once per session, so
the suite builds at most what the checkout has not built yet.
"""
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
PROJECT_FILES = ("Snakefile", "workflow", "src", "paper", "environment.lock", "results", ".snakemake/metadata")


def copy_project(source: Path, target: Path, names=PROJECT_FILES) -> Path:
    """Copy the project's ``names`` from ``source`` to ``target``, keeping modification times
    (so Snakemake sees a built tree as built) and leaving out bytecode caches."""
    for name in names:
        src, dst = source / name, target / name
        if src.is_dir():
            shutil.copytree(src, dst, ignore=shutil.ignore_patterns("__pycache__"), symlinks=True)
        elif src.exists():
            dst.parent.mkdir(parents=True, exist_ok=True)
            shutil.copy2(src, dst)
    return target


@pytest.fixture(scope="session")
def _built_tree(tmp_path_factory) -> Path:
    project = copy_project(ROOT, tmp_path_factory.mktemp("built") / "project")
    done = subprocess.run([sys.executable, "-m", "snakemake", "-j2", "--quiet"], cwd=project,
                          capture_output=True, text=True, timeout=1800)
    assert done.returncode == 0, done.stdout[-3000:] + done.stderr[-3000:]
    return project


@pytest.fixture
def built_project(_built_tree, tmp_path) -> Path:
    """A private copy of the fully built project (the default target up to date), to change freely."""
    return copy_project(_built_tree, tmp_path / "project")


def pytest_collection_modifyitems(session, config, items):
    """The modules with SLURM or slow tests first, each module's tests kept together and in order:
    pytest-xdist (``-n logical --dist loadfile --no-loadscope-reorder``, pyproject.toml) deals out
    whole modules in this order, so the longest start at once on their own workers and the short
    ones fill in around them."""
    marks = {}
    for item in items:
        marks.setdefault(item.path, set()).update(mark.name for mark in item.iter_markers())
    rank = {path: 0 if "slurm" in names else 1 if "slow" in names else 2 for path, names in marks.items()}
    items.sort(key=lambda item: rank[item.path])
