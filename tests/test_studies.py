"""Parameter studies by configuration, chunked grids, and the assumptions sweep."""
import copy
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from aeroservo.pipeline.sweeps import sweep_table

ROOT = Path(__file__).resolve().parents[1]
CONFIG = yaml.safe_load((ROOT / "workflow" / "config" / "config.yaml").read_text())
SNAKEMAKE = [sys.executable, "-m", "snakemake"]


def _project(tmp_path, studies):
    for name in ("Snakefile", "workflow", "src"):
        src = ROOT / name
        (shutil.copytree if src.is_dir() else shutil.copy)(src, tmp_path / name)
    for old in (tmp_path / "workflow" / "studies").glob("*.yaml"):
        old.unlink()
    for name, study in studies.items():
        (tmp_path / "workflow" / "studies" / f"{name}.yaml").write_text(yaml.safe_dump(study))
    return tmp_path


def _run(cwd, *args):
    return subprocess.run(SNAKEMAKE + list(args), cwd=cwd, capture_output=True, text=True)


SMALL_GRID = {"cost_grid": {"airfoil": {"a_e": {"start": -0.5, "stop": -0.1, "num": 7},
                                        "U_des": {"start": 4.0, "stop": 8.0, "num": 9}, "chunks": 1}}}


def _study(chunks, **extra):
    overrides = yaml.safe_load(yaml.safe_dump(SMALL_GRID))
    overrides["cost_grid"]["airfoil"]["chunks"] = chunks
    overrides.update(extra)
    return {"description": "a small cost grid for the tests", "base": "airfoil", "products": ["cost_grid"],
            "overrides": overrides}


@pytest.mark.parametrize("study, needle", [
    ({"description": "bad key in the overrides", "base": "airfoil", "products": ["cost_grid"],
      "overrides": {"airfoil": {"omega_theta": 1.0}}}, "omega_theta"),
    ({"description": "a product that does not exist", "base": "airfoil", "products": ["schematic"]}, "schematic"),
    ({"description": "model value out of range", "base": "airfoil", "products": ["boundaries"],
      "overrides": {"airfoil": {"r_alpha_sq": 0.01}}}, "r_alpha_sq"),
    ({"base": "airfoil", "products": ["boundaries"]}, "description"),
])
def test_invalid_study_fails_at_start_up_naming_study_and_key(tmp_path, study, needle):
    project = _project(tmp_path, {"broken_study": study})
    result = _run(project, "-n")
    message = result.stdout + result.stderr
    assert result.returncode != 0 and "broken_study" in message and needle in message
    assert not (project / "results").exists()


@pytest.mark.parametrize("name", ["report", "paper", "figures_heavy", "assumption_variants_1of2"])
def test_study_named_like_a_pipeline_rule_is_rejected_naming_the_file(tmp_path, name):
    # "paper": its figure job would be figures_paper, the paper's own; figures_*, assumption_variants_*:
    # names of rules made in loops
    project = _project(tmp_path, {name: _study(1)})
    result = _run(project, "-n")
    message = result.stdout + result.stderr
    assert result.returncode != 0 and f"workflow/studies/{name}.yaml" in message and "already a rule" in message



def test_a_study_builds_alone_under_its_own_folder(tmp_path):
    project = _project(tmp_path, {"small": _study(2)})
    plan = _run(project, "-n", "-p", "small")
    assert plan.returncode == 0, plan.stderr
    outputs = [line.split()[-1] for line in plan.stdout.splitlines() if line.strip().startswith("output:")]
    assert outputs and all(path.startswith("results/studies/small/") for o in outputs for path in o.split(","))


@pytest.mark.slow
def test_chunked_grid_is_identical_to_the_single_job_run(tmp_path):
    project = _project(tmp_path, {"one_chunk": _study(1), "three_chunks": _study(3)})
    built = _run(project, "-j2", "one_chunk", "three_chunks")
    assert built.returncode == 0, built.stderr
    one = (project / "results/studies/one_chunk/data/fig05_cost.csv").read_bytes()
    three = (project / "results/studies/three_chunks/data/fig05_cost.csv").read_bytes()
    assert one == three
    assert len(list((project / "results/studies/three_chunks/chunks").glob("*.csv"))) == 3


def _products(project):
    return {p.relative_to(project).as_posix(): p.read_bytes()
            for folder in ("data", "figures", "chunks", "provenance")
            for p in sorted((project / "results" / "studies").glob(f"*/{folder}/*")) if p.is_file()}


@pytest.mark.slow
def test_two_rebuilds_write_identical_data_figures_and_provenance(tmp_path):
    project = _project(tmp_path, {"small": _study(2)})
    assert _run(project, "-j2", "small").returncode == 0
    first = _products(project)
    shutil.rmtree(project / "results")
    assert _run(project, "-j2", "small").returncode == 0
    second = _products(project)
    assert any(name.endswith(".png") for name in first) and any(name.endswith(".csv") for name in first)
    assert sorted(first) == sorted(second)
    assert [name for name in first if first[name] != second[name]] == []


def test_sweep_table_reports_change_and_appearing_results():
    base = pd.DataFrame({"metric": ["flutter", "ridge"], "value": [6.0, np.nan]})
    alt = pd.DataFrame({"metric": ["flutter", "ridge"], "value": [6.5, 7.2]})
    gone = pd.DataFrame({"metric": ["flutter", "ridge"], "value": [np.inf, np.nan]})
    table = sweep_table([("baseline", "-", base), ("x", "1", alt), ("y", "2", gone)])
    x = table[table["assumption"] == "x"].set_index("metric")
    assert x.loc["flutter", "change"] == pytest.approx(0.5) and x.loc["ridge", "appears"] == 1
    y = table[table["assumption"] == "y"].set_index("metric")
    assert np.isnan(y.loc["flutter", "change"]) and y.loc["flutter", "appears"] == -1


def test_a_sweep_reuses_a_key_result_part_only_for_the_same_case(monkeypatch):
    """An assumptions sweep gives each variant the rows a fresh call computes, and computes again
    only the parts whose restricted case the variant changes (here the aircraft's)."""
    from aeroservo.pipeline import sweeps
    from aeroservo.pipeline.cases import ModelCase

    heavier = copy.deepcopy(CONFIG)
    heavier["assumptions"]["body_mass_ratio"]["value"] = 2.0
    variants = [tuple(ModelCase.from_config(c, kind) for kind in ("airfoil", "aircraft")) for c in (CONFIG, heavier)]
    settings = sweeps.KeyResultSettings(a_e=(-0.4, -0.2, 0.0))
    parts = [p for p in sweeps.KEY_RESULT_PARTS if not p.endswith("tailoring")]
    computed, real = [], sweeps.key_result_rows

    def spy(part, case, settings):
        computed.append(part)
        return real(part, case, settings)

    monkeypatch.setattr(sweeps, "key_result_rows", spy)
    first, second = sweeps.sweep_key_results(variants, settings, parts=parts)
    assert computed == parts + ["aircraft open loop", "aircraft cost ridge"]  # the airfoil's three reused
    monkeypatch.undo()
    pd.testing.assert_frame_equal(first, sweeps.key_results(*variants[0], settings, parts=parts))
    pd.testing.assert_frame_equal(second, sweeps.key_results(*variants[1], settings, parts=parts))
    assert not first["value"].equals(second["value"])  # the variant moves a result: a false reuse would show