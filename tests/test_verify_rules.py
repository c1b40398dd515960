"""The rules of workflow/rules/verify.smk through Snakemake itself, on a small tree: the rule file is
included by a stub Snakefile that defines what the pipeline's other rule files would (so no data
file is rebuilt), and hooks of its own that must still run (common.smk's, in the pipeline)."""
import json
import os
import subprocess
import sys
from pathlib import Path

import pandas as pd
import pytest

from test_verify import DECLARED, FLUTTER, edit_value, reference_tables, tolerance_table, write_tree

ROOT = Path(__file__).resolve().parents[1]
STUB = f"""
import os, sys
from pathlib import Path
from aeroservo.workflow import job as _job
ENV = os.path.abspath("env.yaml")
JOB = _job.JOB
def job_params(rule, **params): return _job.job_params(rule, _job.to_json(config, "config"), **params)
def workflow_modules(*names): return []
PRIORITY_REPORT = 0
DATA_TARGETS = sorted(str(p) for p in Path("results/data").rglob("*.csv"))
def src(*names): return []
def script_inputs(*names): return []
onsuccess:
    print("earlier onsuccess ran", file=sys.stderr)
onerror:
    print("earlier onerror ran", file=sys.stderr)
include: {str(ROOT / "workflow" / "rules" / "verify.smk")!r}
"""


@pytest.fixture
def tree(tmp_path: Path) -> Path:
    write_tree(tmp_path / "results" / "data", reference_tables())
    write_tree(tmp_path / "results" / "reference" / "data", reference_tables())
    tolerance_table().to_csv(tmp_path / "results" / "reference" / "tolerances.csv", index=False)
    (tmp_path / "Snakefile").write_text(STUB)
    (tmp_path / "env.yaml").write_text("channels: []\n")
    (tmp_path / "workflow").mkdir()
    (tmp_path / "workflow" / "scripts").symlink_to(ROOT / "workflow" / "scripts")  # the rules' job_script
    return tmp_path


def snakemake(tree: Path, *args: str) -> subprocess.CompletedProcess:
    return subprocess.run([sys.executable, "-m", "snakemake", "-j1", *args, "--config", "mu=40"], cwd=tree,
                          capture_output=True, text=True, timeout=300)


def test_a_failing_verify_ends_with_its_summary_and_one_hint_not_a_traceback(tree):
    passed = snakemake(tree, "verify")
    assert passed.returncode == 0, passed.stdout + passed.stderr
    assert "reference verification PASSED" in passed.stdout and "earlier onsuccess ran" in passed.stderr
    edit_value(tree / "results" / "data" / FLUTTER, "U_flutter [-]", 0, 9.9)
    failed = snakemake(tree, "verify")
    log = failed.stdout + failed.stderr
    assert failed.returncode == 1, log
    assert "RuleException" not in log and "Traceback" not in log and "Error in rule" not in log
    assert "earlier onsuccess ran" in failed.stderr
    last = failed.stderr.rstrip("\n").splitlines()[-4:]
    assert last[0].startswith("status  file") and last[1].startswith(f"fail    {FLUTTER}")
    assert last[2].startswith("3 file(s), 1 not passing") and last[3].startswith("verify: FAILED")
    assert not list((tree / "results" / "verify").glob(".failed-*"))  # the verdict is not left for a later run
    assert "reference verification FAILED" in (tree / "results" / "logs" / "verify.log").read_text()


def test_a_verify_that_cannot_run_ends_with_the_one_line_naming_the_file(tree):
    (tree / "results" / "reference" / "tolerances.csv").write_text("file,column,rtol,atol,why\nx.csv,y,-1,0,bad\n")
    result = snakemake(tree, "verify")
    assert result.returncode == 1 and "RuleException" not in result.stderr
    last = result.stderr.rstrip("\n").splitlines()[-2:]
    assert "results/reference/tolerances.csv" in last[0] and "must be a finite number >= 0" in last[0]
    assert last[1].startswith("verify: could not run")


def test_the_build_reports_a_missing_tolerance_table_and_records_its_configuration(tree):
    (tree / "results" / "reference" / "tolerances.csv").unlink()
    result = snakemake(tree, "results/verify/report.csv")
    assert result.returncode == 0, result.stdout + result.stderr
    report = pd.read_csv(tree / "results" / "verify" / "report.csv", keep_default_na=False)
    assert report[["file", "status"]].values.tolist() == [["tolerances.csv", "invalid_tolerances"]]
    assert "results/reference/tolerances.csv: no such tolerance table" in report["detail"][0]
    record = json.loads((tree / "results" / "verify" / "config.json").read_text())
    assert record["config"] == {"mu": 40} and len(record["sha256"]) == 64
    assert (tree / "results" / "verify" / "declared.txt").read_text().splitlines() == DECLARED
