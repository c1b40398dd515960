"""Committed references, and the verification of a rebuild against them.

The references (results/reference/data/) and the tolerance table are checked on their own; the
verification is exercised on copies (never on the repository's own references), through the
command and through the real `snakemake verify` target on a copy of the built project.
"""
import os
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from aeroservo.tools import cli, verify

ROOT = Path(__file__).resolve().parents[1]
REFERENCE = ROOT / "results" / "reference"
TOLERANCES = REFERENCE / "tolerances.csv"
DECLARED = ROOT / "results" / "verify" / "declared.txt"
SNAKEMAKE = [sys.executable, "-m", "snakemake"]
IN_CI = bool(os.environ.get("CI"))
# a column whose tolerance is tight (rtol 1e-10) and whose values are finite floats
PERTURBED_FILE, PERTURBED_COLUMN = "fig02_boundaries.csv", "U_flutter [-]"


def _references():
    return {path.name: cli.read_table(path) for path in sorted((REFERENCE / "data").glob("*.csv"))}


def _tolerances():
    return cli.read_tolerances(TOLERANCES)


def _require_build():
    """Skip (outside CI) when the pipeline has not been run in this checkout."""
    needed = [ROOT / "results" / "data", DECLARED]
    missing = [str(p.relative_to(ROOT)) for p in needed if not p.exists()]
    if missing:
        if IN_CI:
            pytest.fail(f"CI runs the pipeline before the tests, but {missing} is missing")
        pytest.skip(f"needs a built pipeline ({', '.join(missing)} missing): run `.venv/bin/snakemake -j2` first")


def test_every_numeric_reference_column_has_a_justified_tolerance():
    references, tolerances = _references(), _tolerances()
    assert references, "results/reference/data/ holds no CSV"
    lacking = verify.missing_tolerances(references, tolerances)
    assert lacking.empty, f"numeric reference columns without a tolerance row: {lacking.values.tolist()}"
    unexplained = tolerances[tolerances["why"].str.strip() == ""]
    assert unexplained.empty, f"tolerance rows without a reason: {unexplained[['file', 'column']].values.tolist()}"


def test_every_tolerance_row_names_an_existing_reference_column():
    # the search's committed summary and supported set have rows too, named from results/reference/
    # (rule verify_search)
    references = {**_references(), **{f"search/{name}": cli.read_table(REFERENCE / "search" / name)
                                       for name in ("summary.csv", "supported.csv")}}
    tolerances = _tolerances()
    stale = [(row.file, row.column) for row in tolerances.itertuples()
             if row.file not in references or (row.column != verify.ALL_NUMERIC_COLUMNS
                                               and row.column not in references[row.file].columns)]
    assert not stale, f"tolerance rows for files or columns that have no reference: {stale}"


def test_references_pass_against_themselves():
    report = verify.compare_files(_references(), _references(), _tolerances())
    assert verify.report_passed(report), verify.format_report(report)


def _perturbed_reference_copy(tmp_path, factor):
    """A copy of results/reference with one value of PERTURBED_COLUMN scaled by ``factor``."""
    copy = tmp_path / "reference"
    shutil.copytree(REFERENCE, copy)
    path = copy / "data" / PERTURBED_FILE
    table = pd.read_csv(path, float_precision="round_trip")
    row = int(np.flatnonzero(np.isfinite(table[PERTURBED_COLUMN].to_numpy()))[0])
    table.loc[row, PERTURBED_COLUMN] *= factor
    table.to_csv(path, index=False, float_format="%.15g")
    return copy, row


def _verify_against(reference, capsys, *extra):
    """`aeroservo verify` of the committed references (as rebuilt data) against ``reference``."""
    declared = [str(path) for path in sorted((REFERENCE / "data").glob("*.csv"))]
    status = cli.main(["verify", "--data", str(REFERENCE / "data"), "--reference", str(reference), *extra, *declared])
    return status, capsys.readouterr().out


def test_perturbed_reference_fails_naming_file_and_column(tmp_path, capsys):
    reference, row = _perturbed_reference_copy(tmp_path, 1 + 1e-6)  # far outside rtol = 1e-10
    status, out = _verify_against(reference, capsys, "--report-csv", str(tmp_path / "report.csv"))
    assert status == 1
    report = pd.read_csv(tmp_path / "report.csv", keep_default_na=False)
    failing = report[report["status"] != verify.STATUS_PASS]
    assert failing[["file", "column", "status"]].values.tolist() == [[PERTURBED_FILE, PERTURBED_COLUMN, "fail"]]
    assert f"CSV line {row + 2}" in out and "reference verification FAILED" in out


def test_perturbation_within_tolerance_passes(tmp_path, capsys):
    reference, _ = _perturbed_reference_copy(tmp_path, 1 + 1e-12)  # inside rtol = 1e-10
    status, out = _verify_against(reference, capsys)
    assert status == 0, out


def test_rebuilt_data_match_the_references(capsys):
    """The data of the last build in this checkout (CI: the fresh build) are within tolerance."""
    _require_build()
    status = cli.main(["verify", "--data", str(ROOT / "results" / "data"), "--reference", str(REFERENCE),
                       "--declared", str(DECLARED)])
    out = capsys.readouterr().out
    assert status == 0, out


# ---------------------------------------------------------------------------
# The snakemake targets, on copies of the project
# ---------------------------------------------------------------------------


def _copy_project(tmp_path, with_results):
    """The project; with the built results/ (modification times kept, so nothing is rebuilt)."""
    names = ["Snakefile", "workflow", "src", "paper", "environment.lock"] + (["results"] if with_results else [])
    for name in names:
        source, target = ROOT / name, tmp_path / name
        if source.is_dir():
            shutil.copytree(source, target, ignore=shutil.ignore_patterns("__pycache__", "provenance", "benchmarks"))
        else:
            shutil.copy2(source, target)
    if not with_results:
        shutil.copytree(REFERENCE, tmp_path / "results" / "reference")
    return tmp_path


def _snakemake(project, *args):
    return subprocess.run(SNAKEMAKE + ["-j1", *args], cwd=project, capture_output=True, text=True, timeout=600)


def _planned(result):
    """Rule names of the jobs a dry run lists."""
    return {line.split()[1].rstrip(":") for line in (result.stdout + result.stderr).splitlines()
            if line.startswith(("rule ", "localrule "))}


def _plan_files(result):
    """(inputs of rule `all`, outputs of every other job) of a dry run."""
    targets, outputs, rule = set(), set(), None
    for line in (result.stdout + result.stderr).splitlines():
        if line.startswith(("rule ", "localrule ")):
            rule = line.split()[1].rstrip(":")
        elif line.startswith("    input: ") and rule == "all":
            targets.update(line.split(": ", 1)[1].split(", "))
        elif line.startswith("    output: ") and rule != "all":
            outputs.update(line.split(": ", 1)[1].split(", "))
    return targets, outputs


@pytest.fixture(scope="module")
def built_copy(tmp_path_factory):
    _require_build()
    return _copy_project(tmp_path_factory.mktemp("built"), with_results=True)


def test_verify_target_compares_what_is_on_disk_now(built_copy):
    untouched = _snakemake(built_copy, "verify")
    assert untouched.returncode == 0, untouched.stdout[-3000:] + untouched.stderr[-3000:]
    assert "reference verification PASSED" in untouched.stdout
    # an edit that keeps the file's modification time still fails: verify reads the bytes every time
    path = built_copy / "results" / "data" / PERTURBED_FILE
    saved = built_copy / "saved.csv"
    shutil.copy2(path, saved)
    table = pd.read_csv(path, float_precision="round_trip")
    table.loc[0, PERTURBED_COLUMN] *= 1 + 1e-6
    table.to_csv(path, index=False, float_format="%.15g")
    shutil.copystat(saved, path)  # touch -r
    edited = _snakemake(built_copy, "verify")
    shutil.copy2(saved, path)
    assert edited.returncode != 0
    failing = [line for line in edited.stdout.splitlines() if line.startswith("fail ")]
    assert len(failing) == 1 and PERTURBED_FILE in failing[0] and PERTURBED_COLUMN in failing[0], edited.stdout[-3000:]
    assert "verify: FAILED" in edited.stdout + edited.stderr


def test_a_missing_data_file_is_rebuilt(built_copy):
    data = built_copy / "results" / "data"
    study_file = built_copy / "results" / "studies" / "seconds_weighting" / "data" / "fig07_airfoil_history.csv"
    saved = {path: path.read_bytes() for path in (data / "fig05_cost.csv", study_file)}
    stats = {path: path.stat() for path in saved}
    for path in saved:
        path.unlink()
    planned = _planned(_snakemake(built_copy, "-n"))
    for path, content in saved.items():  # put them back as they were, modification times included
        path.write_bytes(content)
        os.utime(path, ns=(stats[path].st_atime_ns, stats[path].st_mtime_ns))
    assert {"cost_grid", "airfoil_tailoring"} <= planned, planned
    # `snakemake verify` rebuilds a missing data file first (the cheapest: Fig. 1's geometry), then passes
    (data / "fig01_geometry.csv").unlink()
    rebuilt = _snakemake(built_copy, "verify")
    assert rebuilt.returncode == 0, rebuilt.stdout[-3000:] + rebuilt.stderr[-3000:]
    assert "fig01" in _planned(rebuilt) and "reference verification PASSED" in rebuilt.stdout


def test_a_negative_tolerance_fails_verify_but_not_the_default_build(built_copy):
    tolerances = built_copy / "results" / "reference" / "tolerances.csv"
    original = tolerances.read_text()
    tolerances.write_text(original.replace(",1e-10,", ",-1e-10,", 1))
    try:  # rule verify_data (the default build's) and the target verify, in one run
        result = _snakemake(built_copy, "--keep-going", "results/verify/report.csv", "verify")
    finally:
        tolerances.write_text(original)
    log = result.stdout + result.stderr
    assert "Finished jobid" in log and "(Rule: verify_data)" in log, log[-3000:]
    report = pd.read_csv(built_copy / "results" / "verify" / "report.csv", keep_default_na=False)
    assert report["status"].tolist() == [verify.STATUS_INVALID_TOLERANCES]
    # the target fails with one line naming the file, then the hint (issue 17: no RuleException)
    assert result.returncode != 0 and "results/reference/tolerances.csv: 'rtol' must be a finite number" in log, log[-3000:]
    assert "verify: could not run" in log and "Traceback" not in log, log[-3000:]
    assert "tolerances.csv" in result.stdout and "must be a finite number >= 0" in result.stdout
    assert "Traceback" not in log


def test_every_data_file_the_dag_writes_is_a_default_target(tmp_path):
    """Snakemake leaves a missing intermediate file missing when everything after it is up to date,
    so every data file must be requested (a study whose Fig. 8 needs Fig. 7's table included)."""
    project = _copy_project(tmp_path, with_results=False)
    study = {"description": "poles and zeros only", "base": "airfoil", "products": ["pole_zero"], "overrides": {}}
    (project / "workflow" / "studies" / "zeros_only.yaml").write_text(yaml.safe_dump(study))
    result = _snakemake(project, "-n", "--forceall")
    assert result.returncode == 0, result.stderr[-3000:]
    targets, outputs = _plan_files(result)
    data = {path for path in outputs if "/data/" in path}
    assert "results/studies/zeros_only/data/fig07_airfoil_history.csv" in data
    assert data <= targets, sorted(data - targets)
