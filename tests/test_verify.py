"""The comparison (aeroservo.tools.verify, pure) and the command around it (aeroservo.tools.cli verify|accept)."""

from __future__ import annotations

import errno
import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from aeroservo.tools import cli, verify

REPO_ROOT = Path(__file__).resolve().parents[1]

DIVERGENCE = "fig02a_divergence.csv"
FLUTTER = "fig05a_flutter.csv"
ROOT_LOCUS = "fig09/root_locus.csv"


def reference_tables() -> dict[str, pd.DataFrame]:
    """Small stand-ins for figure data, with NaN, inf, text and boolean columns."""
    divergence = pd.DataFrame(
        {
            "a_e [-]": [0.0, 0.1, 0.2, 0.3, 0.4],
            "tail_ratio [-]": [0.5, 0.5, 1.0, 1.0, 1.5],
            "U_divergence [-]": [1.25, 1.5, np.nan, np.inf, 2.75],
            "status": ["ok", "ok", "no_root", "infinite", "ok"],
        }
    )
    flutter = pd.DataFrame(
        {
            "gain [-]": [0, 1, 2],
            "U_flutter [-]": [3.1, 3.3, 3.7],
            "omega_flutter [-]": [0.81, 0.79, 0.74],
            "kind": ["bending-torsion", "bending-torsion", "control"],
            "converged": [True, True, False],
        }
    )
    root_locus = pd.DataFrame({"real [1/s]": [-0.1, -0.2], "imag [1/s]": [1.0, -1.0], "direction": ["up", "down"]})
    return {DIVERGENCE: divergence, FLUTTER: flutter, ROOT_LOCUS: root_locus}


def tolerance_table() -> pd.DataFrame:
    return pd.DataFrame(
        [
            (DIVERGENCE, "*", 1e-9, 1e-12, "closed form"),
            (DIVERGENCE, "U_divergence [-]", 1e-3, 0.0, "iterative root find"),
            ("fig05*.csv", "*", 1e-6, 1e-10, "flutter solver"),
            ("fig05*.csv", "omega_flutter [-]", 1e-2, 0.0, "frequency found by a coarse sweep"),
            ("fig09/*.csv", "*", 1e-8, 1e-12, "eigenvalues"),
        ],
        columns=list(verify.TOLERANCE_COLUMNS),
    )


def copied(tables: dict[str, pd.DataFrame]) -> dict[str, pd.DataFrame]:
    return {name: table.copy() for name, table in tables.items()}


def failures(report: pd.DataFrame) -> pd.DataFrame:
    return report[report["status"] != verify.STATUS_PASS]


def row_for(report: pd.DataFrame, file: str, column: str) -> pd.Series:
    selected = report[(report["file"] == file) & (report["column"] == column)]
    assert len(selected) == 1, selected
    return selected.iloc[0]


# ---------------------------------------------------------------------------
# compare_files / compare_table
# ---------------------------------------------------------------------------


def test_untouched_copy_passes():
    reference = reference_tables()
    report = verify.compare_files(copied(reference), reference, tolerance_table())
    assert list(report.columns) == list(verify.REPORT_COLUMNS)
    assert failures(report).empty
    assert verify.report_passed(report)
    # every column of every file is covered, text and boolean columns included
    assert len(report) == sum(len(table.columns) for table in reference.values())


def test_perturbation_beyond_tolerance_fails_naming_exactly_that_file_and_column():
    reference = reference_tables()
    rebuilt = copied(reference)
    rebuilt[DIVERGENCE].loc[4, "U_divergence [-]"] *= 1 + 1e-2  # rtol is 1e-3
    report = verify.compare_files(rebuilt, reference, tolerance_table())
    failed = failures(report)
    assert failed[["file", "column", "status"]].values.tolist() == [[DIVERGENCE, "U_divergence [-]", verify.STATUS_FAIL]]
    assert not verify.report_passed(report)
    row = failed.iloc[0]
    assert row["max_rel_diff"] == pytest.approx(1e-2)
    assert row["max_abs_diff"] == pytest.approx(2.75e-2)
    assert (row["rtol"], row["atol"]) == (1e-3, 0.0)
    assert "row 4" in row["detail"] and "2.75" in row["detail"]
    assert "1 of 5 rows" in row["detail"]


def test_worst_element_is_named_among_several_failures():
    reference = reference_tables()
    rebuilt = copied(reference)
    rebuilt[FLUTTER].loc[0, "U_flutter [-]"] += 1e-4
    rebuilt[FLUTTER].loc[2, "U_flutter [-]"] += 1e-3
    row = row_for(verify.compare_files(rebuilt, reference, tolerance_table()), FLUTTER, "U_flutter [-]")
    assert row["status"] == verify.STATUS_FAIL
    assert "2 of 3 rows" in row["detail"] and "worst row 2" in row["detail"]


def test_perturbation_within_tolerance_passes():
    reference = reference_tables()
    rebuilt = copied(reference)
    rebuilt[DIVERGENCE].loc[0, "U_divergence [-]"] *= 1 + 1e-4  # rtol is 1e-3
    rebuilt[FLUTTER].loc[1, "omega_flutter [-]"] *= 1 - 5e-3  # rtol is 1e-2
    report = verify.compare_files(rebuilt, reference, tolerance_table())
    assert verify.report_passed(report)
    row = row_for(report, DIVERGENCE, "U_divergence [-]")
    assert row["max_rel_diff"] == pytest.approx(1e-4)
    assert "row 0" in row["detail"]


def test_missing_column_is_reported_without_raising():
    reference = reference_tables()
    rebuilt = copied(reference)
    rebuilt[FLUTTER] = rebuilt[FLUTTER].drop(columns=["omega_flutter [-]"])
    report = verify.compare_files(rebuilt, reference, tolerance_table())
    assert failures(report)[["file", "column", "status"]].values.tolist() == [
        [FLUTTER, "omega_flutter [-]", verify.STATUS_MISSING_COLUMN]
    ]
    assert not verify.report_passed(report)


def test_extra_column_is_a_failure():
    reference = reference_tables()
    rebuilt = copied(reference)
    rebuilt[FLUTTER]["damping [-]"] = [0.01, 0.02, 0.03]
    report = verify.compare_files(rebuilt, reference, tolerance_table())
    row = row_for(report, FLUTTER, "damping [-]")
    assert row["status"] == verify.STATUS_EXTRA_COLUMN
    assert (row["rtol"], row["atol"]) == (1e-6, 1e-10)  # the glob '*' row would cover it once accepted
    assert len(failures(report)) == 1
    assert not verify.report_passed(report)


def test_missing_row_is_a_shape_mismatch_not_a_crash():
    reference = reference_tables()
    rebuilt = copied(reference)
    rebuilt[DIVERGENCE] = rebuilt[DIVERGENCE].iloc[:-1]
    report = verify.compare_files(rebuilt, reference, tolerance_table())
    failed = failures(report)
    assert set(failed["file"]) == {DIVERGENCE}
    assert set(failed["status"]) == {verify.STATUS_SHAPE_MISMATCH}
    assert list(failed["column"]) == list(reference[DIVERGENCE].columns)
    assert all(detail.startswith("reference has 5 rows, rebuilt 4") for detail in failed["detail"])
    assert set(failed["n_rows_rebuilt"]) == {4} and set(failed["n_rows_reference"]) == {5}


def test_numeric_column_without_tolerance_is_reported():
    reference = {"fig07_gains.csv": pd.DataFrame({"K [-]": [1.0, 2.0], "label": ["a", "b"]})}
    report = verify.compare_files(copied(reference), reference, tolerance_table())
    assert row_for(report, "fig07_gains.csv", "K [-]")["status"] == verify.STATUS_NO_TOLERANCE
    assert row_for(report, "fig07_gains.csv", "label")["status"] == verify.STATUS_PASS  # text needs no tolerance
    assert not verify.report_passed(report)


def test_text_column_change_is_caught():
    reference = reference_tables()
    rebuilt = copied(reference)
    rebuilt[ROOT_LOCUS].loc[1, "direction"] = "up"
    report = verify.compare_files(rebuilt, reference, tolerance_table())
    failed = failures(report)
    assert failed[["file", "column", "status"]].values.tolist() == [[ROOT_LOCUS, "direction", verify.STATUS_MISMATCH_TEXT]]
    assert "'up' vs reference 'down'" in failed.iloc[0]["detail"]


def test_boolean_column_must_match_exactly():
    reference = reference_tables()
    rebuilt = copied(reference)
    rebuilt[FLUTTER].loc[2, "converged"] = True
    row = row_for(verify.compare_files(rebuilt, reference, tolerance_table()), FLUTTER, "converged")
    assert row["status"] == verify.STATUS_MISMATCH_TEXT


def test_text_in_a_numeric_reference_column_is_caught():
    reference = reference_tables()
    rebuilt = copied(reference)
    rebuilt[FLUTTER]["U_flutter [-]"] = ["3.1", "3.3", "error"]
    row = row_for(verify.compare_files(rebuilt, reference, tolerance_table()), FLUTTER, "U_flutter [-]")
    assert row["status"] == verify.STATUS_MISMATCH_TEXT
    assert "compared as text" in row["detail"]


@pytest.mark.parametrize(
    ("rebuilt_value", "reference_value", "passes"),
    [
        (np.nan, np.nan, True),
        (np.inf, np.inf, True),
        (-np.inf, -np.inf, True),
        (np.inf, -np.inf, False),
        (np.nan, 1.0, False),
        (1.0, np.nan, False),
        (1e308, np.inf, False),
        (np.inf, 1e308, False),
        (1e-13, 0.0, True),  # within atol
        (1e-11, 0.0, False),
    ],
)
def test_nan_and_infinity_semantics(rebuilt_value, reference_value, passes):
    tolerances = pd.DataFrame([("t.csv", "*", 0.5, 1e-12, "")], columns=list(verify.TOLERANCE_COLUMNS))
    rebuilt = pd.DataFrame({"x [-]": [2.0, rebuilt_value]})
    reference = pd.DataFrame({"x [-]": [2.0, reference_value]})
    row = verify.compare_table("t.csv", rebuilt, reference, tolerances).iloc[0]
    assert row["status"] == (verify.STATUS_PASS if passes else verify.STATUS_FAIL)
    if not passes and not (np.isfinite(rebuilt_value) and np.isfinite(reference_value)):
        assert row["max_abs_diff"] == np.inf


def test_integer_and_nullable_columns_compare_numerically():
    tolerances = pd.DataFrame([("t.csv", "*", 0.0, 0.0, "")], columns=list(verify.TOLERANCE_COLUMNS))
    reference = pd.DataFrame({"n [-]": pd.array([1, None, 3], dtype="Int64")})
    same = verify.compare_table("t.csv", reference.copy(), reference, tolerances)
    assert same.iloc[0]["status"] == verify.STATUS_PASS
    changed = verify.compare_table("t.csv", pd.DataFrame({"n [-]": pd.array([1, None, 4], dtype="Int64")}), reference, tolerances)
    assert changed.iloc[0]["status"] == verify.STATUS_FAIL


def test_declared_files_missing_unreferenced_and_orphaned():
    reference = reference_tables()
    rebuilt = copied(reference)
    rebuilt[FLUTTER] = None  # declared, not on disk, has a reference
    rebuilt["fig98_absent.csv"] = None  # declared, not on disk, no reference either
    rebuilt["fig99_new.csv"] = pd.DataFrame({"x [-]": [1.0]})  # declared, no reference
    del rebuilt[ROOT_LOCUS]  # its reference is no longer declared
    report = verify.compare_files(rebuilt, reference, tolerance_table())
    assert failures(report)[["file", "column", "status"]].values.tolist() == [
        [FLUTTER, verify.FILE_LEVEL_COLUMN, verify.STATUS_MISSING_FILE],
        [ROOT_LOCUS, verify.FILE_LEVEL_COLUMN, verify.STATUS_ORPHANED_REFERENCE],
        ["fig98_absent.csv", verify.FILE_LEVEL_COLUMN, verify.STATUS_MISSING_FILE],
        ["fig99_new.csv", verify.FILE_LEVEL_COLUMN, verify.STATUS_UNREFERENCED_FILE],
    ]
    assert row_for(report, FLUTTER, "")["n_rows_reference"] == 3


def test_nothing_declared_and_no_reference_is_not_a_pass():
    report = verify.compare_files({}, {}, tolerance_table())
    assert list(report.columns) == list(verify.REPORT_COLUMNS) and report.empty
    assert not verify.report_passed(report)
    assert cli.format_report(report).endswith("0 checked, 0 failed\n")


def test_format_report_aligns_columns_and_summarises():
    reference = reference_tables()
    rebuilt = copied(reference)
    rebuilt[DIVERGENCE].loc[4, "U_divergence [-]"] *= 1.01
    rebuilt[FLUTTER] = None
    report = verify.compare_files(rebuilt, reference, tolerance_table())
    lines = cli.format_report(report).splitlines()
    assert lines[-1] == f"{len(report)} checked, 2 failed"
    body = lines[:-1]
    assert len(body) == len(report) + 1  # header plus one line per file and column
    assert len({line.index(file) for line, file in zip(body[1:], report["file"])}) == 1
    failing_line = next(line for line in body if "U_divergence [-]" in line)
    assert failing_line.startswith("fail ") and "rtol=1.0e-03" in failing_line and "1.000e-02" in failing_line


# ---------------------------------------------------------------------------
# Tolerances
# ---------------------------------------------------------------------------


def test_tolerance_precedence():
    tolerances = pd.DataFrame(
        [
            ("fig*.csv", "*", 4.0, 0.0, "glob, any column"),
            ("fig*.csv", "U [-]", 3.0, 0.0, "glob, exact column"),
            ("fig05a.csv", "*", 2.0, 0.0, "exact file, any column"),
            ("fig05a.csv", "U [-]", 1.0, 0.0, "exact file, exact column"),
            ("fig05b*.csv", "*", 5.0, 0.0, "more specific glob"),
            ("*.csv", "*", 6.0, 0.0, "least specific glob"),
        ],
        columns=list(verify.TOLERANCE_COLUMNS),
    )
    assert verify.tolerance_for("fig05a.csv", "U [-]", tolerances) == (1.0, 0.0)
    assert verify.tolerance_for("fig05a.csv", "V [-]", tolerances) == (2.0, 0.0)
    assert verify.tolerance_for("fig06.csv", "U [-]", tolerances) == (3.0, 0.0)
    assert verify.tolerance_for("fig06.csv", "V [-]", tolerances) == (4.0, 0.0)
    assert verify.tolerance_for("fig05b_x.csv", "V [-]", tolerances) == (5.0, 0.0)  # longer glob wins
    assert verify.tolerance_for("fig05b_x.csv", "U [-]", tolerances) == (3.0, 0.0)  # exact column beats '*'
    assert verify.tolerance_for("other.csv", "U [-]", tolerances) == (6.0, 0.0)
    assert verify.tolerance_for("other.txt", "U [-]", tolerances) is None
    # an exact file name is not treated as a pattern for another file, and matching is case-sensitive
    assert verify.tolerance_for("FIG05A.CSV", "U [-]", tolerances[tolerances["file"] == "fig05a.csv"]) is None


def test_tolerance_precedence_drives_compare():
    reference = reference_tables()
    rebuilt = copied(reference)
    rebuilt[FLUTTER].loc[0, "omega_flutter [-]"] *= 1 + 5e-3  # fine under its own 1e-2, not under the file's 1e-6
    rebuilt[FLUTTER].loc[0, "U_flutter [-]"] *= 1 + 5e-6  # beyond the file-wide 1e-6
    report = verify.compare_files(rebuilt, reference, tolerance_table())
    assert row_for(report, FLUTTER, "omega_flutter [-]")["status"] == verify.STATUS_PASS
    assert row_for(report, FLUTTER, "U_flutter [-]")["status"] == verify.STATUS_FAIL


@pytest.mark.parametrize(
    "bad_row",
    [
        (DIVERGENCE, "*", -1.0, 0.0, "negative"),
        (DIVERGENCE, "*", np.nan, 0.0, "missing"),
        (DIVERGENCE, "*", 1e-3, np.inf, "infinite"),
    ],
)
def test_malformed_tolerances_are_rejected(bad_row):
    with pytest.raises(ValueError):
        verify.validate_tolerances(pd.DataFrame([bad_row], columns=list(verify.TOLERANCE_COLUMNS)))


def test_duplicate_tolerance_rows_are_rejected():
    table = pd.concat([tolerance_table(), tolerance_table().iloc[:1]], ignore_index=True)
    with pytest.raises(ValueError, match="more than one row"):
        verify.compare_files(reference_tables(), reference_tables(), table)


def test_negative_tolerance_is_rejected_naming_the_row_and_line():
    table = tolerance_table()
    table.loc[2, "rtol"] = -1e-6
    with pytest.raises(ValueError, match=r"'rtol' must be a finite number >= 0: row 2 \(CSV line 4\) \(fig05\*\.csv, \*\)"):
        verify.validate_tolerances(table)


# ---------------------------------------------------------------------------
# What accepting would change
# ---------------------------------------------------------------------------


def test_value_changes_lists_every_changed_value():
    reference = reference_tables()[DIVERGENCE]
    rebuilt = reference.copy()
    rebuilt.loc[0, "U_divergence [-]"] = 1.2500000001  # a tiny change is still a change
    rebuilt.loc[2, "U_divergence [-]"] = 2.0  # NaN -> number
    rebuilt.loc[3, "status"] = "hand-edited"
    changes = verify.value_changes(DIVERGENCE, rebuilt, reference)
    assert list(changes.columns) == list(verify.CHANGE_COLUMNS)
    assert changes[["column", "row", "reference", "rebuilt"]].values.tolist() == [
        ["U_divergence [-]", 0, "1.25", "1.2500000001"],
        ["U_divergence [-]", 2, "", "2.0"],
        ["status", 3, "infinite", "hand-edited"],
    ]
    assert verify.value_changes(DIVERGENCE, reference.copy(), reference).empty


def test_value_changes_shows_rows_on_one_side_as_absent():
    reference = reference_tables()[FLUTTER]
    changes = verify.value_changes(FLUTTER, reference.iloc[:2], reference)
    assert set(changes["row"]) == {2} and set(changes["rebuilt"]) == {verify.ABSENT}
    assert len(changes) == len(reference.columns)


def test_missing_tolerances_names_numeric_columns_only():
    tables = {"fig11_new.csv": pd.DataFrame({"y [-]": [1.0], "note": ["a"]}), DIVERGENCE: reference_tables()[DIVERGENCE],
              "gone.csv": None}
    lacking = verify.missing_tolerances(tables, tolerance_table())
    assert lacking.values.tolist() == [["fig11_new.csv", "y [-]"]]


# ---------------------------------------------------------------------------
# The command, on small trees in temporary folders
# ---------------------------------------------------------------------------


def write_tree(root: Path, tables: dict[str, pd.DataFrame]) -> None:
    for name, table in tables.items():
        path = root / name
        path.parent.mkdir(parents=True, exist_ok=True)
        table.to_csv(path, index=False)


DECLARED = sorted(reference_tables())


@pytest.fixture
def project(tmp_path: Path, monkeypatch) -> Path:
    """A results/ tree whose declared data files are untouched copies of their references."""
    write_tree(tmp_path / "results" / "data", reference_tables())
    write_tree(tmp_path / "results" / "reference" / "data", reference_tables())
    tolerance_table().to_csv(tmp_path / "results" / "reference" / "tolerances.csv", index=False)
    (tmp_path / "results" / "verify").mkdir()
    (tmp_path / "results" / "verify" / "declared.txt").write_text("".join(f"{name}\n" for name in DECLARED))
    monkeypatch.chdir(tmp_path)
    monkeypatch.setattr(sys.stdin, "isatty", lambda: False)
    return tmp_path


def run(capsys, *argv: str) -> tuple[int, str, str]:
    status = cli.main(list(argv))
    out, err = capsys.readouterr()
    return status, out, err


def edit_value(path: Path, column: str, row: int, value) -> None:
    table = pd.read_csv(path)
    table.loc[row, column] = value
    table.to_csv(path, index=False)


DATA = Path("results/data")
REFERENCE_DATA = Path("results/reference/data")


def record_declared(names) -> None:
    """What a build that declares ``names`` records."""
    Path("results/verify/declared.txt").write_text("".join(f"{name}\n" for name in names))


def test_verify_passes_on_an_untouched_copy_and_writes_what_it_is_asked(project, capsys):
    status, out, _ = run(capsys, "verify", "--report", "results/verify/report.txt", "--report-csv", "r.csv",
                         "--record-declared", "d.txt", *[str(DATA / name) for name in DECLARED])
    assert status == 0, out
    assert out.startswith("reference verification PASSED") and "checked, 0 failed" in out
    # the report file: what was printed, then every column
    text = Path("results/verify/report.txt").read_text()
    assert text.startswith(out) and "status  file                   column" in text[len(out):]
    report = pd.read_csv("r.csv", keep_default_na=False)
    assert set(report["status"]) == {verify.STATUS_PASS} and ROOT_LOCUS in set(report["file"])  # nested folders
    assert Path("d.txt").read_text().splitlines() == DECLARED


def test_verify_reads_the_recorded_declared_list_and_fails_on_a_change(project, capsys):
    edit_value(DATA / DIVERGENCE, "U_divergence [-]", 1, 1.515)
    status, out, err = run(capsys, "verify")
    assert status == 1
    failing = [line for line in out.splitlines() if line.split(" ")[0] in (verify.STATUS_FAIL, "missing_file")]
    assert len(failing) == 1 and DIVERGENCE in failing[0] and "U_divergence [-]" in failing[0]
    assert "aeroservo accept" in err


def test_verify_fails_naming_a_declared_file_that_is_missing(project, capsys):
    (DATA / FLUTTER).unlink()
    (REFERENCE_DATA / FLUTTER).unlink()  # no reference either: still named, still a failure
    status, out, _ = run(capsys, "verify")
    assert status == 1
    assert any(line.startswith(verify.STATUS_MISSING_FILE) and FLUTTER in line for line in out.splitlines())


def test_verify_without_a_declared_list_is_an_error_not_a_pass(project, capsys):
    Path("results/verify/declared.txt").unlink()
    status, _, err = run(capsys, "verify")
    assert status == 2 and "declared.txt" in err and "snakemake -j2" in err


def test_a_stray_file_is_listed_but_not_compared(project, capsys):
    pd.DataFrame({"x": [1]}).to_csv(DATA / "scratch_notes.csv", index=False)
    status, out, _ = run(capsys, "verify")
    assert status == 0, out
    assert "does not declare" in out and "scratch_notes.csv" in out.split("checked")[-1]


def test_an_unreadable_data_file_fails_naming_it(project, capsys):
    (DATA / FLUTTER).write_bytes(b"gain [-],U_flutter [-]\n0,\xff\n")
    status, out, _ = run(capsys, "verify")
    assert status == 1
    line = next(line for line in out.splitlines() if line.startswith(verify.STATUS_UNREADABLE_FILE))
    assert FLUTTER in line and "not UTF-8" in line and "line 2" in line


@pytest.mark.parametrize("content, needles", [
    (b"file,column,rtol,atol,why\nfig.csv,x,1e-9,0,caf\xe9\n", ["not UTF-8", "line 2"]),
    (b"file,column,rtol,atol,why\nfig.csv,x,1e-9,0,ok\nfig.csv,y,1e-9,0,a,b\n", ["line 3 has 6 fields"]),
    (b"file,column,rtol\nfig.csv,x,1e-9\n", ["lacks ['atol']"]),
    (b"file,column,rtol,atol,why\nfig.csv,x,-1e-9,0,negative\n", ["'rtol' must be a finite number >= 0", "CSV line 2"]),
])
def test_a_bad_tolerance_table_is_one_clear_error_naming_the_file(project, capsys, content, needles):
    Path("results/reference/tolerances.csv").write_bytes(content)
    for command in ("verify", "accept"):
        status, _, err = run(capsys, command)
        assert status == 2, command
        assert err.count("\n") == 1 and "Traceback" not in err
        assert "results/reference/tolerances.csv" in err and all(needle in err for needle in needles), err


def test_never_fail_records_a_bad_tolerance_table_in_the_report(project, capsys):
    table = tolerance_table()
    table.loc[0, "atol"] = -1.0
    table.to_csv("results/reference/tolerances.csv", index=False)
    status, out, _ = run(capsys, "verify", "--never-fail", "--report-csv", "r.csv")
    assert status == 0 and "FAILED" in out
    report = pd.read_csv("r.csv", keep_default_na=False)
    assert report[["file", "status"]].values.tolist() == [["tolerances.csv", verify.STATUS_INVALID_TOLERANCES]]
    assert "'atol' must be a finite number >= 0" in report["detail"][0]


def test_a_declared_file_outside_the_data_folder_is_refused(project, capsys):
    status, _, err = run(capsys, "verify", "elsewhere/x.csv")
    assert status == 2 and "outside --data" in err


def test_accept_shows_every_changed_value_and_writes_nothing_without_consent(project, capsys):
    edit_value(DATA / FLUTTER, "U_flutter [-]", 0, 9.9)
    edit_value(DATA / FLUTTER, "kind", 2, "hand-edited")
    before = (REFERENCE_DATA / FLUTTER).read_bytes()
    status, out, _ = run(capsys, "accept", "--details")
    assert status == 1
    assert "U_flutter [-]: values change beyond tolerance" in out
    assert "row 0 (CSV line 2): 3.1 -> 9.9" in out and "row 2 (CSV line 4): control -> hand-edited" in out
    assert "Nothing written" in out
    assert (REFERENCE_DATA / FLUTTER).read_bytes() == before


def test_accept_copies_declared_files_only_and_lists_missing_tolerances(project, capsys):
    edit_value(DATA / FLUTTER, "U_flutter [-]", 0, 9.9)
    pd.DataFrame({"z [-]": [1.0], "tag": ["x"]}).to_csv(DATA / "fig12_new.csv", index=False)
    pd.DataFrame({"note": ["mine"]}).to_csv(DATA / "scratch_notes.csv", index=False)
    declared = [str(DATA / name) for name in [*DECLARED, "fig12_new.csv"]]
    record_declared([*DECLARED, "fig12_new.csv"])  # the pipeline now declares the new file
    status, out, _ = run(capsys, "accept", "--yes", "--details", *declared)
    assert status == 0, out
    assert "fig12_new.csv: new file" in out and "fig12_new.csv,z [-],RTOL,ATOL,WHY" in out
    assert "scratch_notes.csv" in out.split("does not declare")[1]
    assert out.index("values change beyond tolerance") < out.index("Accepted:")  # shown before written
    for name in (FLUTTER, "fig12_new.csv"):
        assert (REFERENCE_DATA / name).read_bytes() == (DATA / name).read_bytes()
    assert not (REFERENCE_DATA / "scratch_notes.csv").exists()
    # the new numeric column still needs a tolerance row, so verification fails on that alone
    status, _, _ = run(capsys, "verify", "--report-csv", "r.csv", *declared)
    assert status == 1
    report = pd.read_csv("r.csv")
    assert failures(report)[["file", "column", "status"]].values.tolist() == [
        ["fig12_new.csv", "z [-]", verify.STATUS_NO_TOLERANCE]]


def test_accept_with_nothing_changed_writes_nothing(project, capsys):
    status, out, _ = run(capsys, "accept", "--yes", "--prune")
    assert status == 0 and "Nothing to accept." in out


def test_prune_keeps_the_reference_of_a_declared_file_that_is_merely_missing(project, capsys):
    (DATA / FLUTTER).unlink()
    status, out, _ = run(capsys, "accept", "--yes", "--prune")
    assert status == 0
    assert (REFERENCE_DATA / FLUTTER).exists()
    assert f"{FLUTTER}: declared but not on disk; its reference is kept" in out


def test_prune_deletes_only_references_no_longer_declared(project, capsys):
    record_declared([name for name in DECLARED if name != ROOT_LOCUS])  # the last build no longer declares it
    status, out, _ = run(capsys, "accept", "--yes")
    assert status == 0 and "--prune deletes it" in out and (REFERENCE_DATA / ROOT_LOCUS).exists()
    status, out, _ = run(capsys, "accept", "--yes", "--prune")
    assert status == 0 and not (REFERENCE_DATA / ROOT_LOCUS).exists()
    assert out.rstrip().splitlines()[-1].startswith(f"Accepted: 0 file(s) copied, 1 deleted ({ROOT_LOCUS})")
    assert run(capsys, "verify")[0] == 0


def test_the_command_runs_as_a_module(project):
    result = subprocess.run([sys.executable, "-m", "aeroservo.tools.cli", "verify"], cwd=project, capture_output=True,
                            text=True, timeout=120, env={"PYTHONPATH": str(REPO_ROOT / "src"), "PATH": ""})
    assert result.returncode == 0, result.stdout + result.stderr
    assert "reference verification PASSED" in result.stdout


# ---------------------------------------------------------------------------
# One line per file (issue 17, item 2)
# ---------------------------------------------------------------------------


def summary_for(summary: pd.DataFrame, file: str) -> pd.Series:
    selected = summary[summary["file"] == file]
    assert len(selected) == 1, selected
    return selected.iloc[0]


def test_summary_has_one_line_per_file_with_columns_rows_beyond_and_the_worst_change():
    reference = reference_tables()
    rebuilt = copied(reference)
    rebuilt[DIVERGENCE].loc[1, "U_divergence [-]"] *= 1 + 1e-4  # within rtol 1e-3
    rebuilt[DIVERGENCE].loc[4, "U_divergence [-]"] *= 1 + 1e-2  # 10x beyond
    rebuilt[DIVERGENCE].loc[4, "a_e [-]"] += 1e-3  # same row: counted once
    rebuilt[DIVERGENCE].loc[2, "status"] = "ok"  # a text change: beyond any tolerance
    rebuilt[FLUTTER].loc[0, "U_flutter [-]"] *= 1 + 1e-8  # within rtol 1e-6
    rebuilt[ROOT_LOCUS] = rebuilt[ROOT_LOCUS].iloc[:1]
    summary = verify.summarize_files(rebuilt, reference, tolerance_table())
    assert list(summary.columns) == list(verify.SUMMARY_COLUMNS)
    assert summary["file"].tolist() == sorted(reference)
    divergence = summary_for(summary, DIVERGENCE)
    assert divergence["verdict"] == verify.VERDICT_FAIL
    assert (divergence["n_columns_checked"], divergence["n_rows"], divergence["n_rows_beyond"]) == (4, 5, 2)
    # a text change is beyond any tolerance, so it is the worst (rows 2 and 4 are beyond: 2)
    assert divergence["worst"] == "status, row 2 (CSV line 4): 'no_root' -> 'ok' (text)"
    rebuilt[DIVERGENCE].loc[2, "status"] = "no_root"
    worst = summary_for(verify.summarize_files(rebuilt, reference, tolerance_table()), DIVERGENCE)["worst"]
    assert worst.startswith("a_e [-], row 4 (CSV line 6): 0.4 -> 0.401")  # 1e-3 against 4e-10: worse than 10x
    flutter = summary_for(summary, FLUTTER)
    assert flutter["verdict"] == verify.VERDICT_PASS and flutter["n_rows_beyond"] == 0
    assert "U_flutter [-], row 0" in flutter["worst"] and flutter["worst_ratio"] == pytest.approx(3.1e-8 / (3.1e-6 + 1e-10), rel=1e-6)
    shape = summary_for(summary, ROOT_LOCUS)
    assert shape["verdict"] == verify.VERDICT_CHANGED_SHAPE and "row count 2 -> 1" in shape["worst"]
    # the verdict passes exactly where every report row of the file passes
    report = verify.compare_files(rebuilt, reference, tolerance_table())
    passing = {file for file, rows in report.groupby("file") if (rows["status"] == verify.STATUS_PASS).all()}
    assert passing == set(summary.loc[summary["verdict"] == verify.VERDICT_PASS, "file"])


def test_summary_names_new_missing_and_orphaned_files_and_added_columns():
    reference = reference_tables()
    rebuilt = copied(reference)
    rebuilt[FLUTTER] = None
    rebuilt["fig99_new.csv"] = pd.DataFrame({"x [-]": [1.0]})
    rebuilt[DIVERGENCE]["extra [-]"] = 1.0
    del rebuilt[ROOT_LOCUS]
    summary = verify.summarize_files(rebuilt, reference, tolerance_table())
    verdicts = dict(zip(summary["file"], summary["verdict"]))
    assert verdicts == {DIVERGENCE: verify.VERDICT_CHANGED_SHAPE, FLUTTER: verify.VERDICT_MISSING_FILE,
                        ROOT_LOCUS: verify.VERDICT_ORPHANED_REFERENCE, "fig99_new.csv": verify.VERDICT_NEW_FILE}
    assert "column(s) added: extra [-]" in summary_for(summary, DIVERGENCE)["worst"]


def test_loose_tolerances_are_those_above_the_stated_bound():
    loose = verify.loose_tolerances(tolerance_table())
    assert loose[["file", "column"]].values.tolist() == [["fig05*.csv", "omega_flutter [-]"]]  # rtol 1e-2
    assert verify.loose_tolerances(tolerance_table(), bound=1e-1).empty


def test_config_differences_name_every_differing_key():
    old = {"airfoil": {"mu": 40, "a_e": [-0.3, 0.3]}, "seed": 1, "gone": {"x": 1}}
    new = {"airfoil": {"mu": 80, "a_e": [-0.3, 0.3]}, "seed": 1, "added": True}
    assert verify.config_differences(old, new) == [
        ("added", verify.NOT_SET, True), ("airfoil.mu", 40, 80), ("gone.x", 1, verify.NOT_SET)]
    assert verify.config_differences(old, old) == []


# ---------------------------------------------------------------------------
# accept and verify for people (issue 17, items 2, 3 and 5)
# ---------------------------------------------------------------------------


def summary_lines(out: str, first: str) -> list[str]:
    """The one line per file after the header that starts with ``first``."""
    lines = out.splitlines()
    start = next(i for i, line in enumerate(lines) if line.startswith(f"{first}  file"))
    return [line for line in lines[start + 1:start + 1 + len(DECLARED)]]


def test_accept_copies_only_files_beyond_tolerance_and_all_copies_every_file(project, capsys):
    edit_value(DATA / DIVERGENCE, "U_divergence [-]", 1, 1.5 * (1 + 1e-5))  # within rtol 1e-3: bytes differ
    edit_value(DATA / FLUTTER, "U_flutter [-]", 2, 3.7 * 1.5)  # the tampered value
    divergence_before = (REFERENCE_DATA / DIVERGENCE).read_bytes()
    status, out, _ = run(capsys, "accept", "--yes")
    assert status == 0, out
    assert (REFERENCE_DATA / FLUTTER).read_bytes() == (DATA / FLUTTER).read_bytes()
    assert (REFERENCE_DATA / DIVERGENCE).read_bytes() == divergence_before
    assert out.rstrip().splitlines()[-1] == f"Accepted: 1 file(s) copied ({FLUTTER}), 0 deleted, under {REFERENCE_DATA}."
    status, out, _ = run(capsys, "accept", "--yes", "--all")
    assert status == 0 and (REFERENCE_DATA / DIVERGENCE).read_bytes() == (DATA / DIVERGENCE).read_bytes()
    assert f"Accepted: 1 file(s) copied ({DIVERGENCE})" in out


def test_accept_copies_a_reshaped_file_whose_values_are_within_tolerance(project, capsys):
    table = pd.read_csv(DATA / DIVERGENCE)
    table.iloc[:4].to_csv(DATA / DIVERGENCE, index=False)  # a row fewer
    table = pd.read_csv(DATA / FLUTTER)
    table.rename(columns={"kind": "mode"}).to_csv(DATA / FLUTTER, index=False)  # a column renamed
    status, out, _ = run(capsys, "accept", "--yes")
    assert status == 0, out
    assert f"Accepted: 2 file(s) copied ({DIVERGENCE}, {FLUTTER})" in out
    assert run(capsys, "verify")[0] == 0


def test_accept_opens_with_one_line_per_file_and_shows_values_only_with_details(project, capsys):
    edit_value(DATA / FLUTTER, "U_flutter [-]", 2, 3.7 * 1.5)
    edit_value(DATA / DIVERGENCE, "U_divergence [-]", 1, 1.5 * (1 + 1e-5))
    status, out, _ = run(capsys, "accept")
    assert status == 1 and "Nothing written" in out
    lines = summary_lines(out, "action")
    assert [line.split()[:2] for line in lines] == [["keep", DIVERGENCE], ["copy", FLUTTER], ["same", ROOT_LOCUS]]
    flutter = lines[1]
    assert "5" in flutter.split()[2] and "1 of 3" in flutter
    assert "U_flutter [-], row 2 (CSV line 4): 3.7 -> 5.55" in flutter and "x its tolerance" in flutter
    assert "->" not in out.split(lines[-1])[1]  # no value-by-value detail without --details
    _, detailed, _ = run(capsys, "accept", "--details")
    assert "    row 2 (CSV line 4): 3.7 -> 5.55" in detailed


def test_verify_opens_with_the_same_summary_and_failures_only_hides_passing_files(project, capsys):
    edit_value(DATA / FLUTTER, "U_flutter [-]", 2, 3.7 * 1.5)
    status, out, _ = run(capsys, "verify")
    assert status == 1
    assert [line.split()[:2] for line in summary_lines(out, "status")] == [
        ["pass", DIVERGENCE], ["fail", FLUTTER], ["pass", ROOT_LOCUS]]
    assert "3 file(s), 1 not passing; 12 checked, 1 failed" in out
    assert "max abs" not in out  # the column table only with --details
    status, out, _ = run(capsys, "verify", "--failures-only")
    assert status == 1
    body = out.split("status  file")[1].splitlines()[1:]
    assert body[0].startswith(f"fail    {FLUTTER}") and body[1].startswith("3 file(s), 1 not passing")
    status, out, _ = run(capsys, "verify", "--failures-only", "--details")
    lines = out.splitlines()
    columns = lines[next(i for i, line in enumerate(lines) if "max abs" in line) + 1:]
    assert columns[0].startswith(f"fail    {FLUTTER}  U_flutter [-]") and columns[1] == "1 checked, 1 failed"


def test_verify_flags_a_tolerance_looser_than_the_stated_bound(project, capsys):
    status, out, _ = run(capsys, "verify")
    assert status == 0
    note = next(line for line in out.splitlines() if "looser than rtol 0.001" in line)
    assert "fig05*.csv omega_flutter [-] rtol=0.01" in note


def test_verify_of_a_subset_never_calls_the_others_orphaned(project, capsys):
    status, out, _ = run(capsys, "verify", str(DATA / DIVERGENCE))
    assert status == 0, out
    assert verify.STATUS_ORPHANED_REFERENCE not in out and "prune" not in out
    assert "2 reference(s) of other files were not checked" in out
    assert "does not declare" not in out  # the other declared files are not strays either


def test_prune_with_data_files_is_refused_and_deletes_nothing(project, capsys):
    before = sorted(REFERENCE_DATA.rglob("*.csv"))
    status, _, err = run(capsys, "accept", "--yes", "--prune", str(DATA / FLUTTER))
    assert status == 2 and "--prune refused" in err and "DATA_FILE" in err and err.count("\n") == 1
    assert sorted(REFERENCE_DATA.rglob("*.csv")) == before


@pytest.mark.parametrize("content", ["", f"{DIVERGENCE}\n", "nonsense.csv\n"])
def test_prune_with_another_declared_list_is_refused_and_deletes_nothing(project, capsys, content):
    before = sorted(REFERENCE_DATA.rglob("*.csv"))
    Path("other.txt").write_text(content)
    status, _, err = run(capsys, "accept", "--yes", "--prune", "--declared", "other.txt")
    assert status == 2 and "--prune refused: --declared other.txt" in err
    assert sorted(REFERENCE_DATA.rglob("*.csv")) == before


def test_prune_against_an_empty_recorded_list_is_refused(project, capsys):
    record_declared([])
    status, _, err = run(capsys, "accept", "--yes", "--prune")
    assert status == 2 and "declares no file" in err
    assert len(list(REFERENCE_DATA.rglob("*.csv"))) == len(DECLARED)


def test_prune_lists_what_it_would_delete_and_asks(project, capsys):
    record_declared([name for name in DECLARED if name != ROOT_LOCUS])
    status, out, _ = run(capsys, "accept", "--prune")  # no terminal, no --yes: nothing written
    assert status == 1 and f"{ROOT_LOCUS}: reference of a file the pipeline does not declare; would be deleted" in out
    assert "Nothing written" in out and (REFERENCE_DATA / ROOT_LOCUS).exists()


def test_accept_refuses_an_undeclared_file_naming_it(project, capsys):
    pd.DataFrame({"note": ["mine"]}).to_csv(DATA / "scratch_notes.csv", index=False)
    status, _, err = run(capsys, "accept", "--yes", str(DATA / "scratch_notes.csv"))
    assert status == 2 and "scratch_notes.csv not declared by the pipeline" in err and err.count("\n") == 1
    assert not (REFERENCE_DATA / "scratch_notes.csv").exists()


def test_accept_records_the_configuration_and_verify_names_the_keys_that_differ(project, capsys):
    cli.write_config_record({"airfoil": {"mu": 40}, "seed": 1}, cli.DEFAULT_BUILD_CONFIG)
    status, out, _ = run(capsys, "accept", "--yes")
    assert status == 0 and "configuration recorded in results/reference/config.json" in out
    recorded = json.loads(Path("results/reference/config.json").read_text())
    assert recorded == cli.config_record({"airfoil": {"mu": 40}, "seed": 1})
    assert "config: the one the references were built with" in run(capsys, "verify")[1]
    cli.write_config_record({"airfoil": {"mu": 80}, "seed": 1, "new": "x"}, cli.DEFAULT_BUILD_CONFIG)
    status, out, _ = run(capsys, "verify")
    line = next(line for line in out.splitlines() if line.startswith("config:"))
    assert "in 2 key(s): airfoil.mu: 40 -> 80; new: '(not set)' -> 'x'" in line
    # a subset's accept leaves the record alone
    status, out, _ = run(capsys, "accept", "--yes", str(DATA / FLUTTER))
    assert status == 0 and "Nothing to accept." in out and json.loads(Path("results/reference/config.json").read_text()) == recorded


@pytest.mark.parametrize("errno_, words", [(errno.EROFS, "Read-only file system"),
                                           (errno.ENOSPC, "No space left on device")])
def test_an_unwritable_results_folder_is_one_line_naming_the_path(project, capsys, monkeypatch, errno_, words):
    edit_value(DATA / FLUTTER, "U_flutter [-]", 0, 9.9)

    def refuse(*args, **kwargs):
        raise OSError(errno_, os.strerror(errno_))

    monkeypatch.setattr(cli.tempfile, "NamedTemporaryFile", refuse)
    status, _, err = run(capsys, "accept", "--yes")
    assert status == 2 and err.count("\n") == 1 and "Traceback" not in err
    assert f"results/reference/data/{FLUTTER}: cannot write: {words}; nothing was written" in err
    status, _, err = run(capsys, "verify", "--report", "results/verify/report.txt")
    assert status == 2 and err.count("\n") == 1 and f"results/verify/report.txt: cannot write: {words}" in err


def test_a_failure_midway_names_what_was_already_written(project, capsys, monkeypatch):
    edit_value(DATA / DIVERGENCE, "U_divergence [-]", 0, 9.9)
    edit_value(DATA / FLUTTER, "U_flutter [-]", 0, 9.9)
    real = cli.tempfile.NamedTemporaryFile

    def full_after_one(*args, **kwargs):
        if kwargs["prefix"].startswith(f".{Path(FLUTTER).name}"):
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        return real(*args, **kwargs)

    monkeypatch.setattr(cli.tempfile, "NamedTemporaryFile", full_after_one)
    status, _, err = run(capsys, "accept", "--yes")
    assert status == 2 and f"{FLUTTER}: cannot write" in err and f"1 file(s) copied ({DIVERGENCE})" in err


def test_verify_from_the_wrong_folder_is_one_line_saying_where_to_run_it(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    for command in ("verify", "accept"):
        status, _, err = run(capsys, command)
        assert status == 2 and err.count("\n") == 1, err
        assert "results/reference: no such folder in" in err and "project's root" in err


@pytest.mark.parametrize("argv, words", [(["--data", "nowhere"], "nowhere: no such folder in"),
                                         (["results/data"], "results/data: a folder, not a data file")])
def test_a_data_folder_that_is_not_one_is_one_line(project, capsys, argv, words):
    for command in ("verify", "accept"):
        status, _, err = run(capsys, command, *argv)
        assert status == 2 and err.count("\n") == 1 and words in err, err
