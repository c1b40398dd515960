"""Benchmark: the exact-Theodorsen flutter table, the k sweep one k at a time against all k at once.

:func:`aeroservo.physics.flutter.exact_flutter_table` (Fig. 6's oracle; rule ``airfoil_boundaries_<study>``)
used to evaluate each section's k sweep one reduced frequency at a time: a scalar
``aerodynamic_matrix`` (with its T-functions and C(k)) and one ``eigvals`` per k, and branch
tracking by ``linear_sum_assignment`` per k. It now builds ``A(k)`` for the whole sweep at once,
the T-functions once per section, one stacked ``eigvals``, and tracks branches on Python scalars.

This script times, in one process and on the paper's configuration (``workflow/config/config.yaml``,
Fig. 6's a_e grid and U_max, the Jones-model table as built), the table computed by

* ``old``: :mod:`aeroservo.physics.flutter` as it was at ``--old-rev`` (read with ``git show``), and
* ``new``: the working tree's :mod:`aeroservo.physics.flutter`,

and prints the process CPU seconds of each (the smallest of ``--repeat`` runs) and their ratio. It
exits non-zero if the two tables differ in any bit. Run it from the repository root after a build,
with one BLAS thread (as each job runs)::

    PYTHONPATH=src OPENBLAS_NUM_THREADS=1 .venv/bin/python tests/benchmarks/bench_flutter.py
"""
from __future__ import annotations

import argparse
import importlib.util
import subprocess
import sys
import time
from pathlib import Path

import pandas as pd
import yaml

from aeroservo.physics import flutter
from aeroservo.pipeline.cases import airfoil_from_config

ROOT = Path(__file__).resolve().parents[2]
CONFIG = ROOT / "workflow" / "config" / "config.yaml"
JONES = ROOT / "results" / "data" / "fig06_open_loop_boundaries.csv"
#: main before the k sweep was vectorised
OLD_REV = "d2bb722"


def old_flutter_module(rev: str):
    """:mod:`aeroservo.physics.flutter` as it was at git revision ``rev``, imported beside the current one."""
    source = subprocess.run(["git", "show", f"{rev}:src/aeroservo/physics/flutter.py"], cwd=ROOT, check=True,
                            capture_output=True, text=True).stdout
    name = f"aeroservo._flutter_{rev}"
    spec = importlib.util.spec_from_loader(name, loader=None)
    module = importlib.util.module_from_spec(spec)
    module.__package__ = "aeroservo"  # its relative imports (.theodorsen) resolve in the package
    sys.modules[name] = module  # dataclasses look their module up here
    exec(compile(source, f"{rev}:src/aeroservo/physics/flutter.py", "exec"), module.__dict__)
    return module


def cpu_seconds(function, *args, repeat: int = 1):
    """Smallest process CPU time of ``repeat`` calls [s], and the last call's result."""
    best, result = float("inf"), None
    for _ in range(repeat):
        start = time.process_time()
        result = function(*args)
        best = min(best, time.process_time() - start)
    return best, result


def table_differences(old: pd.DataFrame, new: pd.DataFrame) -> dict:
    """``{column: max |new - old|}`` of the columns that differ at all (a count for text ones)."""
    out = {}
    for column in old.columns:
        a, b = old[column], new[column]
        if a.equals(b):
            continue
        if pd.api.types.is_numeric_dtype(a):
            out[column] = float((b - a).abs().max())
        else:
            out[column] = int((a != b).sum())
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--old-rev", default=OLD_REV, help="git revision of the old aeroservo.physics.flutter")
    parser.add_argument("--jones", type=Path, default=JONES, help="the Jones model's open-loop boundaries")
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    if not args.jones.is_file():
        raise SystemExit(f"{args.jones} not found: build first (.venv/bin/snakemake -j2) or pass --jones")
    config = yaml.safe_load(CONFIG.read_text())
    airfoil = airfoil_from_config(config["airfoil"], config["assumptions"])
    jones = pd.read_csv(args.jones)
    U_max = float(config["open_loop"]["airfoil"]["U_max"])
    old = old_flutter_module(args.old_rev)
    cost, tables = {}, {}
    for label, module in (("old", old), ("new", flutter)):
        cost[label], tables[label] = cpu_seconds(module.exact_flutter_table, airfoil, jones, U_max,
                                                 repeat=args.repeat)
        print(f"{label} ({args.old_rev if label == 'old' else 'working tree'}): {cost[label]:.3f} s CPU "
              f"for {len(jones)} a_e values")
    print(f"speed-up: {cost['old'] / cost['new']:.2f} x")
    differences = table_differences(tables["old"], tables["new"])
    if differences:
        print(f"tables differ: {differences}")
        raise SystemExit(1)
    print("tables bit-identical")


if __name__ == "__main__":
    main()
