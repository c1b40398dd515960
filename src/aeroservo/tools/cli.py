"""The ``aeroservo`` command: ``verify`` a rebuild against the committed references, ``accept`` it.

A command, not science: this module is the package's one input/output adapter. It reads the data
files the pipeline declares, the references and the tolerance table, hands them to the pure
comparison in :mod:`aeroservo.tools.verify`, prints what it found and (``accept``) copies files. The
pipeline's rules call it too (``workflow/rules/verify.smk``).

Usage (``python -m aeroservo.tools.cli`` is the same without the console script)::

    aeroservo verify [--details] [--failures-only] [--data results/data] [DATA_FILE ...]
    aeroservo accept [--yes] [--all] [--details] [--prune]
    aeroservo --version

Both open with one line per file (columns checked, rows beyond tolerance, the worst change);
``--details`` adds every column (verify) or every changed value (accept). ``accept`` copies a
file only when a value is beyond tolerance, its rows or columns changed or it has no reference
(``--all``: every file whose bytes differ), and records the build's configuration with the
references (``config.json``), so that ``verify`` can name the keys that differ later.

The declared data files are ``DATA_TARGETS`` in ``workflow/rules/targets.smk``. Rules pass them
all as ``DATA_FILE`` arguments (``--all-declared``); run by hand, the command reads the list the
last build recorded (``--declared``, default ``results/verify/declared.txt``, one name per line
relative to ``--data``). ``DATA_FILE`` arguments alone check just those files: the references of
the others are neither compared nor called orphaned. ``accept`` refuses a file that list does
not declare, and ``--prune`` works only against that complete list (no ``DATA_FILE``, no other
``--declared``). A file under ``--data`` that is not declared is listed and neither compared nor
copied. Exit status: 0 pass (or accepted), 1 failed (or changes left pending), 2 an input could
not be read or an output not written (one line naming the file and, where it can, the line).
"""

from __future__ import annotations

import argparse
import csv
import hashlib
import io
import json
import os
import sys
import tempfile
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path

import pandas as pd

from . import verify

DEFAULT_DATA = Path("results/data")
DEFAULT_REFERENCE = Path("results/reference")
DEFAULT_DECLARED = Path("results/verify/declared.txt")
#: The configuration of the last build (rule ``verify_data`` writes it, :func:`write_config_record`).
DEFAULT_BUILD_CONFIG = Path("results/verify/config.json")
REFERENCE_DATA = "data"
TOLERANCES = "tolerances.csv"
#: The configuration the references were built with, under ``--reference`` (``accept`` writes it).
REFERENCE_CONFIG = "config.json"
ACCEPT_HINT = "accept intended changes with `aeroservo accept` (README, 'Verify a rebuild')"
#: At most this many differing configuration keys are named in full.
CONFIG_KEYS_SHOWN = 12


class InputError(Exception):
    """An input file that cannot be used, or an output that cannot be written; the message names it."""


# ---------------------------------------------------------------------------
# Reading
# ---------------------------------------------------------------------------


def _text(path: Path) -> str:
    """The UTF-8 text of ``path``, or an :class:`InputError` naming the file and line."""
    try:
        data = path.read_bytes()
    except OSError as error:
        raise InputError(f"{path}: cannot read: {error.strerror or error}") from None
    try:
        return data.decode("utf-8")
    except UnicodeDecodeError as error:
        line = data[: error.start].count(b"\n") + 1
        raise InputError(f"{path}: not UTF-8 text (line {line}, byte {data[error.start]:#04x})") from None


def read_table(path: Path) -> pd.DataFrame:
    """Read one data CSV, floats back exactly as written (pandas' round-trip parser).

    Parameters
    ----------
    path : pathlib.Path
        The CSV file.

    Returns
    -------
    pandas.DataFrame
        Its table; an empty file gives an empty table.

    Raises
    ------
    InputError
        If the file is not UTF-8 or not CSV, naming the file and the line.
    """
    text = _text(path)
    if not text.strip():
        return pd.DataFrame()
    try:
        return pd.read_csv(io.StringIO(text), float_precision="round_trip")
    except pd.errors.ParserError as error:
        raise InputError(f"{path}: malformed CSV: {error}") from None


def read_tolerances(path: Path) -> pd.DataFrame:
    """Read and check the tolerance table (:func:`aeroservo.tools.verify.validate_tolerances`).

    Parameters
    ----------
    path : pathlib.Path
        ``tolerances.csv``. Every field is read as text ("NA" stays a column name), so the
        checks see what is written.

    Returns
    -------
    pandas.DataFrame
        The cleaned table, ``rtol`` [-] and ``atol`` [unit of the column] as floats.

    Raises
    ------
    InputError
        If the file is missing, not UTF-8, not CSV with one field per header column, or a row
        is invalid; the message names the file and the line.
    """
    if not path.is_file():
        raise InputError(f"{path}: no such tolerance table")
    reader = csv.reader(io.StringIO(_text(path), newline=""))
    rows = list(reader)
    if not rows:
        raise InputError(f"{path}: empty; expected the header {','.join(verify.TOLERANCE_COLUMNS)}")
    header, width = rows[0], len(rows[0])
    for number, row in enumerate(rows[1:], start=2):
        if len(row) != width:
            raise InputError(f"{path}: line {number} has {len(row)} fields, the header {width} ({','.join(header)})")
    try:
        return verify.validate_tolerances(pd.DataFrame(rows[1:], columns=header, dtype=object))
    except ValueError as error:
        raise InputError(f"{path}: {error}") from None


def _check_here(args: argparse.Namespace) -> None:
    """One clear line when the command runs where there are no references (the wrong folder)."""
    if not args.reference.is_dir():
        raise InputError(f"{args.reference}: no such folder in {Path.cwd()}; run aeroservo from the project's root "
                         "(the folder holding the Snakefile), or pass --reference and --data")
    if not args.data.is_dir():
        raise InputError(f"{args.data}: no such folder in {Path.cwd()}; build first (snakemake -j2), or pass --data")
    folders = [str(path) for path in args.files if path.is_dir()]
    if folders:
        raise InputError(f"{', '.join(folders)}: a folder, not a data file; name CSV files, or none to check every "
                         "declared file")


def _read_declared_list(declared_file: Path) -> list[str]:
    if not declared_file.is_file():
        raise InputError(f"{declared_file}: no list of declared data files; build first (snakemake -j2), "
                         "or name the data files as arguments")
    return sorted({line.strip() for line in _text(declared_file).splitlines() if line.strip()})


@dataclass
class _Scope:
    """The files to compare; whether they are every declared file; the list the last build recorded."""

    names: list
    complete: bool
    recorded: set | None


def _scope(args: argparse.Namespace) -> _Scope:
    """The declared files to compare: the ``DATA_FILE`` arguments, else the recorded list (complete).

    ``DATA_FILE`` arguments are the complete list only with ``--all-declared`` or
    ``--record-declared`` (the rules' calls); otherwise they are a subset, and the references of
    the other files are neither compared nor called orphaned.
    """
    if not args.files:
        names = _read_declared_list(args.declared)
        return _Scope(names=names, complete=True, recorded=set(names))
    names = sorted({Path(os.path.relpath(path, args.data)).as_posix() for path in args.files})
    outside = [name for name in names if name == ".." or name.startswith("../")]
    if outside:
        raise InputError(f"declared data file(s) outside --data {args.data}: {outside}")
    complete = bool(getattr(args, "all_declared", False) or getattr(args, "record_declared", None))
    recorded = set(_read_declared_list(args.declared)) if args.declared.is_file() else None
    return _Scope(names=names, complete=complete, recorded=recorded)


@dataclass
class _Tree:
    """What is on disk: declared tables (None when absent), references, strays, read problems."""

    rebuilt: dict = field(default_factory=dict)
    reference: dict = field(default_factory=dict)
    strays: list = field(default_factory=list)
    problems: list = field(default_factory=list)
    unchecked: list = field(default_factory=list)


def _read_into(tables: dict, name: str, path: Path, problems: list) -> None:
    try:
        tables[name] = read_table(path)
    except InputError as error:
        problems.append(verify.problem_report(name, verify.STATUS_UNREADABLE_FILE, str(error)))


def _read_tree(data: Path, reference: Path, scope: _Scope) -> _Tree:
    """Read the declared data files in scope and their references; list undeclared data CSVs.

    Every reference CSV is read when the scope is complete (one that no declared file matches
    is orphaned); for a subset only the named files' references, the others are ``unchecked``.
    """
    tree = _Tree()
    for name in scope.names:
        path = data / name
        tree.rebuilt[name] = None
        if path.is_file():
            _read_into(tree.rebuilt, name, path, tree.problems)
    folder = reference / REFERENCE_DATA
    for path in sorted(folder.rglob("*.csv")):
        name = path.relative_to(folder).as_posix()
        if scope.complete or name in tree.rebuilt:
            _read_into(tree.reference, name, path, tree.problems)
        else:
            tree.unchecked.append(name)
    on_disk = {p.relative_to(data).as_posix() for p in data.rglob("*.csv")} if data.is_dir() else set()
    tree.strays = sorted(on_disk - set(scope.names) - (scope.recorded or set()))
    # an unreadable file is reported once, as a problem, and not compared
    unreadable = {str(piece["file"].iloc[0]) for piece in tree.problems}
    tree.rebuilt = {name: table for name, table in tree.rebuilt.items() if name not in unreadable}
    tree.reference = {name: table for name, table in tree.reference.items() if name not in unreadable}
    return tree


# ---------------------------------------------------------------------------
# Writing
# ---------------------------------------------------------------------------


def _write_atomic(path: Path, data: bytes) -> None:
    """Write ``data`` to ``path`` through a temporary file in its folder, so no reader sees half of it.

    A folder that cannot be written (read-only, a full disk) is one :class:`InputError` naming ``path``.
    """
    try:
        path.parent.mkdir(parents=True, exist_ok=True)
        handle = tempfile.NamedTemporaryFile("wb", dir=path.parent, prefix=f".{path.name}.", delete=False)
    except OSError as error:
        raise InputError(f"{path}: cannot write: {error.strerror or error}") from None
    try:
        with handle:
            handle.write(data)
        os.replace(handle.name, path)
    except BaseException as error:
        Path(handle.name).unlink(missing_ok=True)
        if isinstance(error, OSError):
            raise InputError(f"{path}: cannot write: {error.strerror or error}") from None
        raise


def _unlink(path: Path) -> None:
    try:
        path.unlink()
    except OSError as error:
        raise InputError(f"{path}: cannot delete: {error.strerror or error}") from None


# ---------------------------------------------------------------------------
# The configuration recorded with the references
# ---------------------------------------------------------------------------


def config_record(config: Mapping) -> dict:
    """The record of a build's configuration: its SHA-256 and its values.

    Parameters
    ----------
    config : mapping
        The validated configuration (defaults filled in), e.g. Snakemake's ``config``.

    Returns
    -------
    dict
        ``{"sha256": ..., "config": ...}``; the hash is of the JSON text with sorted keys and no
        whitespace, values that JSON cannot hold written as text.
    """
    values = json.loads(json.dumps(dict(config), sort_keys=True, default=str))
    canonical = json.dumps(values, sort_keys=True, separators=(",", ":"))
    return {"sha256": hashlib.sha256(canonical.encode("utf-8")).hexdigest(), "config": values}


def write_config_record(config: Mapping, path: Path) -> None:
    """Write :func:`config_record` of ``config`` to ``path`` atomically (the integrator's call too).

    Parameters
    ----------
    config : mapping
        The validated configuration of the build.
    path : pathlib.Path
        E.g. :data:`DEFAULT_BUILD_CONFIG`, or ``results/reference/config.json``.
    """
    text = json.dumps(config_record(config), indent=1, sort_keys=True) + "\n"
    _write_atomic(Path(path), text.encode("utf-8"))


def _read_config_record(path: Path) -> dict | None:
    """The record at ``path``, None if there is none; a malformed one is an :class:`InputError`."""
    if not path.is_file():
        return None
    try:
        record = json.loads(_text(path))
    except json.JSONDecodeError as error:
        raise InputError(f"{path}: not JSON (line {error.lineno}): {error.msg}") from None
    if not isinstance(record, dict) or not isinstance(record.get("config"), dict) or "sha256" not in record:
        raise InputError(f"{path}: not a configuration record (expected the keys 'sha256' and 'config')")
    return record


def _config_line(reference: Path, build_config: Path) -> str:
    """One line: whether the build's configuration is the one the references were built with."""
    recorded_path = reference / REFERENCE_CONFIG
    recorded, built = _read_config_record(recorded_path), _read_config_record(build_config)
    if recorded is None:
        return f"config: no record with the references ({recorded_path}); `aeroservo accept` writes one\n"
    if built is None:
        return f"config: the build's is not recorded ({build_config}); rebuild (snakemake -j2) to compare\n"
    if recorded["sha256"] == built["sha256"]:
        return f"config: the one the references were built with (sha256 {built['sha256'][:12]})\n"
    differences = verify.config_differences(recorded["config"], built["config"])
    shown = "; ".join(f"{key}: {old!r} -> {new!r}" for key, old, new in differences[:CONFIG_KEYS_SHOWN])
    more = f"; and {len(differences) - CONFIG_KEYS_SHOWN} more" if len(differences) > CONFIG_KEYS_SHOWN else ""
    return (f"config: differs from the one the references were built with ({recorded_path}) in "
            f"{len(differences)} key(s): {shown}{more}\n")


# ---------------------------------------------------------------------------
# Text for a person
# ---------------------------------------------------------------------------


def _number(value: float) -> str:
    return "-" if pd.isna(value) else f"{value:.3e}"


def _aligned(cells: list[list[str]]) -> list[str]:
    """Pad every cell but the last of each row to its column's width."""
    widths = [max(len(row[index]) for row in cells) for index in range(len(cells[0]) - 1)]
    return ["  ".join(cell.ljust(width) for cell, width in zip(row, widths)) + "  " + row[-1] for row in cells]


def format_report(report: pd.DataFrame) -> str:
    """Render a report for a person.

    Parameters
    ----------
    report : pandas.DataFrame
        A report of :func:`aeroservo.tools.verify.compare_files`.

    Returns
    -------
    str
        A header, one aligned line per row (status, file, column, largest absolute and
        relative difference, tolerance, detail), then ``"N checked, M failed"`` and a newline.
    """
    failed = int((report["status"] != verify.STATUS_PASS).sum())
    summary = f"{len(report)} checked, {failed} failed\n"
    if report.empty:
        return "nothing checked: no declared data file and no reference\n" + summary
    cells = [["status", "file", "column", "max abs", "max rel", "tolerance", "detail"]]
    for row in report.itertuples(index=False):
        tolerance = "-" if pd.isna(row.rtol) and pd.isna(row.atol) else f"rtol={row.rtol:.1e} atol={row.atol:.1e}"
        cells.append([row.status, row.file, row.column or "(file)", _number(row.max_abs_diff),
                      _number(row.max_rel_diff), tolerance, row.detail])
    return "\n".join(line.rstrip() for line in _aligned(cells)) + "\n" + summary


def _strays_note(strays: list[str], data: Path, action: str) -> str:
    if not strays:
        return ""
    return (f"{len(strays)} file(s) under {data} that the pipeline does not declare, not {action}:\n"
            + "".join(f"  {name}\n" for name in strays))


def _csv_line(fields: list[str]) -> str:
    buffer = io.StringIO()
    csv.writer(buffer, lineterminator="").writerow(fields)
    return buffer.getvalue()




def _rows_beyond(row) -> str:
    if pd.isna(row.n_rows_beyond):
        return "-"
    return f"{row.n_rows_beyond} of {row.n_rows}"


def format_summary(summary: pd.DataFrame, first: str = "status", words: Mapping | None = None) -> str:
    """One aligned line per file: a word, the file, columns checked, rows beyond tolerance, the worst change.

    Parameters
    ----------
    summary : pandas.DataFrame
        A summary of :func:`aeroservo.tools.verify.summarize_files` (columns
        :data:`aeroservo.tools.verify.SUMMARY_COLUMNS`).
    first : str
        Header of the first column.
    words : mapping, optional
        The first column's word for each file (default: its verdict).

    Returns
    -------
    str
        The header and the lines, each ending in a newline; empty when ``summary`` is.
    """
    if summary.empty:
        return ""
    words = words or {}
    cells = [[first, "file", "columns checked", "rows beyond tolerance", "worst change"]]
    for row in summary.itertuples(index=False):
        cells.append([words.get(row.file, row.verdict), row.file, str(row.n_columns_checked) if row.n_columns_checked
                      else "-", _rows_beyond(row), row.worst])
    return "".join(line.rstrip() + "\n" for line in _aligned(cells))


def _summary_of(tree: _Tree, tolerances: pd.DataFrame | InputError, name: str) -> pd.DataFrame:
    """The per-file summary; read problems and a bad tolerance table (``name``) are lines of their own."""
    rows = [{"file": str(piece["file"].iloc[0]), "verdict": str(piece["status"].iloc[0]), "n_columns_checked": 0,
             "n_rows": pd.NA, "n_rows_beyond": pd.NA, "worst": str(piece["detail"].iloc[0]),
             "worst_ratio": float("inf")} for piece in tree.problems]
    if isinstance(tolerances, InputError):
        rows.append({"file": name, "verdict": verify.STATUS_INVALID_TOLERANCES, "n_columns_checked": 0,
                     "n_rows": pd.NA, "n_rows_beyond": pd.NA, "worst": str(tolerances), "worst_ratio": float("inf")})
    else:
        rows += verify.summarize_files(tree.rebuilt, tree.reference, tolerances).to_dict("records")
    frame = pd.DataFrame(rows, columns=list(verify.SUMMARY_COLUMNS))
    for name in ("n_rows", "n_rows_beyond"):
        frame[name] = frame[name].astype("Int64")
    return frame


def _notes(tree: _Tree, tolerances: pd.DataFrame | InputError) -> str:
    """Lines about what was not compared and about loose tolerances."""
    notes = ""
    if tree.unchecked:
        notes += (f"note: only the named files were compared; {len(tree.unchecked)} reference(s) of other files "
                  "were not checked (run without DATA_FILE arguments to check every declared file)\n")
    if not isinstance(tolerances, InputError):
        loose = verify.loose_tolerances(tolerances)
        if len(loose):
            rows = "; ".join(f"{row.file} {row.column} rtol={row.rtol:g}" for row in loose.itertuples(index=False))
            notes += (f"note: {len(loose)} tolerance row(s) looser than rtol {verify.LOOSE_RTOL:g}, the bound of "
                      f"aeroservo.tools.verify.LOOSE_RTOL (a changed result could pass): {rows}\n")
    return notes


# ---------------------------------------------------------------------------
# verify
# ---------------------------------------------------------------------------


def _build_report(tree: _Tree, tolerances: pd.DataFrame | InputError, name: str) -> pd.DataFrame:
    """The comparison report; read problems and a bad tolerance table (``name``) are failing rows."""
    if isinstance(tolerances, InputError):
        bad = verify.problem_report(name, verify.STATUS_INVALID_TOLERANCES, str(tolerances))
        return verify.concat_reports(tree.problems + [bad])
    return verify.concat_reports(tree.problems + [verify.compare_files(tree.rebuilt, tree.reference, tolerances)])


def _verify_text(args, scope: _Scope, tree: _Tree, tolerances, tolerances_path: Path) -> tuple[str, str, bool, pd.DataFrame]:
    """(text printed, text of --report, passed, report) of one verification."""
    report = _build_report(tree, tolerances, tolerances_path.name)
    summary = _summary_of(tree, tolerances, tolerances_path.name)
    passed = verify.report_passed(report)
    failed = int((report["status"] != verify.STATUS_PASS).sum())
    not_passing = summary[summary["verdict"] != verify.VERDICT_PASS]
    head = (f"reference verification {'PASSED' if passed else 'FAILED'}\n"
            f"rebuilt data: {args.data} ({len(scope.names)} declared files{'' if scope.complete else ', named'})\n"
            f"reference data: {args.reference / REFERENCE_DATA}\ntolerances: {tolerances_path}\n"
            + _config_line(args.reference, args.build_config) + _notes(tree, tolerances) + "\n")
    shown = not_passing if args.failures_only else summary
    lines = format_summary(shown) or ("every file passes\n" if len(summary) else
                                      "nothing checked: no declared data file and no reference\n")
    closing = f"{len(summary)} file(s), {len(not_passing)} not passing; {len(report)} checked, {failed} failed\n"
    columns = format_report(report[report["status"] != verify.STATUS_PASS] if args.failures_only else report)
    strays = _strays_note(tree.strays, args.data, "compared")
    details = "\n" + columns if args.details else ""
    return (head + lines + closing + details + strays, head + lines + closing + "\n" + columns + strays,
            passed, report)


def _run_verify(args: argparse.Namespace) -> int:
    """``aeroservo verify``: compare what is on disk now, print the summary, exit 1 unless all pass.

    With ``--never-fail`` (the default build's rule ``verify_data``) it exits 0 whatever it
    found, and a bad tolerance table becomes a report row instead of an error.
    """
    _check_here(args)
    tolerances_path = args.tolerances or args.reference / TOLERANCES
    scope = _scope(args)
    tree = _read_tree(args.data, args.reference, scope)
    try:
        tolerances = read_tolerances(tolerances_path)
    except InputError as error:
        if not args.never_fail:
            raise
        tolerances = error
    text, full, passed, report = _verify_text(args, scope, tree, tolerances, tolerances_path)
    print(text, end="")
    if args.report:
        _write_atomic(args.report, full.encode("utf-8"))
    if args.report_csv:
        _write_atomic(args.report_csv, report.to_csv(index=False, lineterminator="\n").encode("utf-8"))
    if args.record_declared:
        _write_atomic(args.record_declared, "".join(f"{name}\n" for name in scope.names).encode("utf-8"))
    if passed or args.never_fail:
        return 0
    print(f"verify: FAILED; {ACCEPT_HINT}", file=sys.stderr)
    return 1


# ---------------------------------------------------------------------------
# accept
# ---------------------------------------------------------------------------

#: What a column's report status means to someone about to accept.
CHANGE_WORDS = {
    verify.STATUS_PASS: "values change within tolerance",
    verify.STATUS_FAIL: "values change beyond tolerance",
    verify.STATUS_NO_TOLERANCE: "values of a column without a tolerance row",
    verify.STATUS_MISMATCH_TEXT: "text values change",
    verify.STATUS_SHAPE_MISMATCH: "row count changes",
    verify.STATUS_MISSING_COLUMN: "column removed",
    verify.STATUS_EXTRA_COLUMN: "column added",
}
#: The first word of accept's line for a file: what accepting does with it.
ACTION_COPY, ACTION_KEEP, ACTION_SAME, ACTION_DELETE = "copy", "keep", "same", "delete"


@dataclass
class _AcceptPlan:
    """Which references accepting writes and deletes, and what it says about each file."""

    copy: list
    delete: list
    missing: list
    orphans: list
    actions: dict
    config: dict | None = None


def _plan_accept(tree: _Tree, summary: pd.DataFrame, args: argparse.Namespace, complete: bool) -> _AcceptPlan:
    """Copy each declared file on disk with a value beyond tolerance, a changed shape or no reference.

    ``--all``: every declared file on disk whose bytes differ from its reference. A declared file
    that is not on disk keeps its reference; a reference that no declared file matches is deleted
    only with ``--prune``. The build's configuration record is copied with the references when
    every declared file was compared (``complete``) and it differs from the one there.
    """
    folder = args.reference / REFERENCE_DATA
    verdicts = dict(zip(summary["file"], summary["verdict"]))
    actions, copy = {}, []
    for name in (name for name, table in tree.rebuilt.items() if table is not None):
        differs = not (folder / name).is_file() or (folder / name).read_bytes() != (args.data / name).read_bytes()
        wanted = verdicts.get(name) in verify.VERDICTS_TO_ACCEPT or (args.all and differs)
        actions[name] = ACTION_COPY if wanted and differs else ACTION_KEEP if differs else ACTION_SAME
        copy += [name] if actions[name] == ACTION_COPY else []
    missing = [name for name, table in tree.rebuilt.items() if table is None]
    orphans = sorted(set(tree.reference) - set(tree.rebuilt))
    actions.update({name: ACTION_DELETE if args.prune else ACTION_KEEP for name in orphans})
    actions.update({name: ACTION_KEEP for name in missing})
    built = _read_config_record(args.build_config) if complete else None
    recorded = _read_config_record(args.reference / REFERENCE_CONFIG)
    config = built if built is not None and (recorded is None or recorded["sha256"] != built["sha256"]) else None
    return _AcceptPlan(copy=copy, delete=orphans if args.prune else [], missing=missing, orphans=orphans,
                       actions=actions, config=config)


def _describe_file(name: str, tree: _Tree, report: pd.DataFrame) -> str:
    """Every change that copying the declared file ``name`` makes: columns, then each value."""
    table, old = tree.rebuilt[name], tree.reference.get(name)
    if old is None:
        return f"{name}: new file, {len(table)} rows, columns {', '.join(map(str, table.columns))}\n"
    values = verify.value_changes(name, table, old)
    rows = report[(report["file"] == name) & (report["status"] != verify.STATUS_PASS)]
    changed_columns = set(values["column"]) | set(rows["column"])
    if not changed_columns:
        return f"{name}: the bytes differ, every value is the same\n"
    lines = [f"{name}: {len(values)} value(s) change"]
    for row in report[(report["file"] == name) & report["column"].isin(changed_columns)].itertuples(index=False):
        lines.append(f"  {row.column}: {CHANGE_WORDS.get(row.status, row.status)} ({row.detail})")
        for change in values[values["column"] == row.column].itertuples(index=False):
            lines.append(f"    {verify.row_label(change.row)}: {change.reference} -> {change.rebuilt}")
    return "\n".join(lines) + "\n"


def _tolerance_templates(tree: _Tree, tolerances: pd.DataFrame) -> str:
    lacking = verify.missing_tolerances(tree.rebuilt, tolerances)
    if lacking.empty:
        return ""
    lines = [f"{len(lacking)} numeric column(s) have no tolerance row; add them to {TOLERANCES}, e.g.:",
             _csv_line(list(verify.TOLERANCE_COLUMNS))]
    lines += [_csv_line([row.file, row.column, "RTOL", "ATOL", "WHY"]) for row in lacking.itertuples(index=False)]
    return "\n".join(lines) + "\n"


def _confirmed(question: str, assume_yes: bool) -> bool:
    """True with ``--yes``; otherwise ask on a terminal; False without one."""
    if assume_yes:
        return True
    if not sys.stdin.isatty():
        return False
    try:
        return input(f"{question} [y/N] ").strip().lower() in {"y", "yes"}
    except EOFError:
        return False


def _check_prune(args: argparse.Namespace) -> None:
    """``--prune`` only against the complete declared list the last build recorded, or one clear refusal."""
    if args.files:
        raise InputError("--prune refused: it deletes every reference that the declared list lacks, so it works "
                         f"only against the complete list the last build recorded ({DEFAULT_DECLARED}), and "
                         "DATA_FILE arguments name only some files; rerun without them")
    if os.path.abspath(args.declared) != os.path.abspath(DEFAULT_DECLARED):
        raise InputError(f"--prune refused: --declared {args.declared} is not the list the last build recorded "
                         f"({DEFAULT_DECLARED}); rerun without --declared")
    if not _read_declared_list(args.declared):
        raise InputError(f"--prune refused: {args.declared} declares no file; rebuild (snakemake -j2) to record "
                         "the declared list")


def _check_declared(scope: _Scope, declared_file: Path) -> None:
    """``accept`` of named files: each must be on the list the last build recorded."""
    if scope.recorded is None:
        raise InputError(f"{declared_file}: no list of declared data files to check the named files against; "
                         "build first (snakemake -j2)")
    undeclared = [name for name in scope.names if name not in scope.recorded]
    if undeclared:
        raise InputError(f"not accepted: {', '.join(undeclared)} not declared by the pipeline (not in "
                         f"{declared_file}); only declared data files become references")


def _accept_notes(plan: _AcceptPlan, tree: _Tree, args: argparse.Namespace, tolerances: pd.DataFrame) -> str:
    """What accepting leaves alone, and the tolerance rows new columns need."""
    notes = "".join(f"{name}: declared but not on disk; its reference is kept (rebuild it: snakemake -j2)\n"
                    for name in plan.missing)
    notes += "".join(f"{name}: reference of a file the pipeline does not declare; "
                     + ("would be deleted (--prune)\n" if args.prune else "kept (--prune deletes it)\n")
                     for name in plan.orphans)
    kept = [name for name, action in plan.actions.items() if action == ACTION_KEEP and name in tree.reference
            and name not in plan.orphans and name not in plan.missing]
    if kept:
        notes += f"{len(kept)} file(s) differ only within tolerance and are kept (--all copies them)\n"
    if tree.unchecked:
        notes += f"{len(tree.unchecked)} reference(s) of files not named are neither compared nor touched\n"
    if plan.config is not None:
        notes += f"the build's configuration ({args.build_config}) will be recorded as {REFERENCE_CONFIG}\n"
    elif not tree.unchecked and not args.build_config.is_file():
        notes += (f"the build's configuration is not recorded ({args.build_config}), so {REFERENCE_CONFIG} is left "
                  "as it is; rebuild (snakemake -j2) to record it\n")
    return notes + _strays_note(tree.strays, args.data, "copied") + _tolerance_templates(tree, tolerances)


def _accepted_line(copied: list, deleted: list, config: bool, folder: Path) -> str:
    parts = [f"{len(copied)} file(s) copied" + (f" ({', '.join(copied)})" if copied else ""),
             f"{len(deleted)} deleted" + (f" ({', '.join(deleted)})" if deleted else "")]
    if config:
        parts.append(f"configuration recorded in {folder.parent / REFERENCE_CONFIG}")
    return f"Accepted: {', '.join(parts)}, under {folder}."


def _write_plan(plan: _AcceptPlan, args: argparse.Namespace) -> str:
    """Copy and delete as planned; an error names what was already written."""
    folder = args.reference / REFERENCE_DATA
    copied, deleted = [], []
    try:
        for name in plan.copy:
            _write_atomic(folder / name, (args.data / name).read_bytes())
            copied.append(name)
        for name in plan.delete:
            _unlink(folder / name)
            deleted.append(name)
        if plan.config is not None:
            _write_atomic(args.reference / REFERENCE_CONFIG,
                          (json.dumps(plan.config, indent=1, sort_keys=True) + "\n").encode("utf-8"))
    except InputError as error:
        done = _accepted_line(copied, deleted, False, folder) if copied or deleted else "nothing was written"
        raise InputError(f"{error}; {done[0].lower() + done[1:]}") from None
    return _accepted_line(copied, deleted, plan.config is not None, folder)


def _run_accept(args: argparse.Namespace) -> int:
    """``aeroservo accept``: one line per file, then copy what changed beyond tolerance over its reference."""
    _check_here(args)
    if args.prune:
        _check_prune(args)
    tolerances_path = args.tolerances or args.reference / TOLERANCES
    scope = _scope(args)
    if args.files:
        _check_declared(scope, args.declared)
    tree = _read_tree(args.data, args.reference, scope)
    if tree.problems:
        raise InputError("; ".join(str(piece["detail"].iloc[0]) for piece in tree.problems))
    tolerances = read_tolerances(tolerances_path)
    report = verify.compare_files(tree.rebuilt, tree.reference, tolerances)
    summary = verify.summarize_files(tree.rebuilt, tree.reference, tolerances)
    plan = _plan_accept(tree, summary, args, scope.complete)
    folder = args.reference / REFERENCE_DATA
    print(f"Accepting {len(scope.names)} declared data files under {args.data} as {folder}"
          f" ({'--all: every file that differs' if args.all else 'files beyond tolerance or reshaped'}):")
    print(format_summary(summary, first="action", words=plan.actions) or "no declared file and no reference\n",
          end="")
    if args.details:
        print("".join(_describe_file(name, tree, report) for name in plan.copy), end="")
    print(_accept_notes(plan, tree, args, tolerances), end="")
    if not plan.copy and not plan.delete and plan.config is None:
        print("Nothing to accept.")
        return 0
    question = (f"Copy {len(plan.copy)} file(s) into {folder} and delete {len(plan.delete)} there"
                + (" (and record the configuration)?" if plan.config is not None else "?"))
    if not _confirmed(question, args.yes):
        print("Nothing written; rerun with --yes (or answer y) to accept.")
        return 1
    print(_write_plan(plan, args))
    return 0


# ---------------------------------------------------------------------------
# Command line
# ---------------------------------------------------------------------------


def _build_parser() -> argparse.ArgumentParser:
    """The ``aeroservo`` parser with its subcommands ``verify`` and ``accept``, and ``--version``."""
    import aeroservo  # the package's metadata (an absolute import: common.smk's src() tracks no __init__)

    where = argparse.ArgumentParser(add_help=False)
    where.add_argument("--data", type=Path, default=DEFAULT_DATA, help="rebuilt data folder (default: %(default)s)")
    where.add_argument("--reference", type=Path, default=DEFAULT_REFERENCE,
                       help="folder holding data/, tolerances.csv and config.json (default: %(default)s)")
    where.add_argument("--tolerances", type=Path, help="tolerance table (default: <reference>/tolerances.csv)")
    where.add_argument("--declared", type=Path, default=DEFAULT_DECLARED,
                       help="declared data files, one per line, used when none is named (default: %(default)s)")
    where.add_argument("--build-config", type=Path, default=DEFAULT_BUILD_CONFIG,
                       help="the configuration record of the build (default: %(default)s)")
    where.add_argument("--details", action="store_true",
                       help="after the one line per file: every column (verify), every changed value (accept)")
    where.add_argument("files", nargs="*", type=Path, metavar="DATA_FILE", help="the declared data files")
    parser = argparse.ArgumentParser(prog="aeroservo", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"%(prog)s {aeroservo.__version__}")
    commands = parser.add_subparsers(dest="command", required=True)
    check = commands.add_parser("verify", parents=[where], help="compare the rebuilt data with the references")
    check.add_argument("--failures-only", action="store_true", help="show only the files and columns not passing")
    check.add_argument("--all-declared", action="store_true",
                       help="the DATA_FILEs are every declared file (as the rules pass them): other references "
                            "are orphaned")
    check.add_argument("--report", type=Path, help="also write the report text (with every column) here")
    check.add_argument("--report-csv", type=Path, help="also write the report table here")
    check.add_argument("--record-declared", type=Path,
                       help="write the declared names here (for a later --declared); implies --all-declared")
    check.add_argument("--never-fail", action="store_true", help="exit 0 whatever the verdict; record problems")
    take = commands.add_parser("accept", parents=[where], help="show what changes, then copy it into the references")
    take.add_argument("--yes", action="store_true", help="accept without asking (the changes are still shown first)")
    take.add_argument("--all", action="store_true",
                      help="copy every declared file whose bytes differ, not only those beyond tolerance")
    take.add_argument("--prune", action="store_true",
                      help="also delete references of files no longer declared (only against the recorded list)")
    return parser


def main(argv: list[str] | None = None) -> int:
    """Run ``aeroservo verify`` or ``aeroservo accept``.

    Parameters
    ----------
    argv : list of str, optional
        The arguments after the program name (default: ``sys.argv[1:]``).

    Returns
    -------
    int
        The exit status: 0 passed or accepted, 1 failed or left pending, 2 an input could not
        be read or an output not written (one line naming the file goes to stderr).
    """
    args = _build_parser().parse_args(argv)
    try:
        return {"verify": _run_verify, "accept": _run_accept}[args.command](args)
    except InputError as error:
        print(f"aeroservo {args.command}: error: {error}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    raise SystemExit(main())
