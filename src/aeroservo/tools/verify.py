"""Compare rebuilt data tables with the committed references, column by column.

Pure functions: DataFrames in, a report DataFrame out. Reading files, printing and copying are
the command's (:mod:`aeroservo.tools.cli`).

Rules
-----
* A numeric column (numeric dtype, booleans excluded) passes when every element satisfies
  ``|rebuilt - reference| <= atol + rtol * |reference|`` (the :func:`numpy.isclose` form, the
  reference second); NaN equals NaN and an infinity only the infinity of the same sign.
  ``rtol`` and ``atol`` come from the tolerance table (columns ``file, column, rtol, atol,
  why``, :func:`tolerance_for`); a numeric column without a row fails (``no_tolerance``).
* Every other column must match exactly as text, missing matching missing.
* Rows are matched by position; tables with different row counts are not compared element-wise
  (``shape_mismatch``).
* The files compared are the declared ones (the keys of ``rebuilt`` in :func:`compare_files`).
  A declared file that is not on disk, a declared file without a reference and a reference the
  pipeline no longer declares are failures, as is everything else but ``pass``: a reference
  changes only when someone accepts it.
"""

from __future__ import annotations

import fnmatch
from collections.abc import Mapping

import numpy as np
import pandas as pd

STATUS_PASS = "pass"
STATUS_FAIL = "fail"
STATUS_MISSING_COLUMN = "missing_column"
STATUS_EXTRA_COLUMN = "extra_column"
STATUS_SHAPE_MISMATCH = "shape_mismatch"
STATUS_NO_TOLERANCE = "no_tolerance"
STATUS_MISMATCH_TEXT = "mismatch_text"
STATUS_MISSING_FILE = "missing_file"
STATUS_UNREFERENCED_FILE = "unreferenced_file"
STATUS_ORPHANED_REFERENCE = "orphaned_reference"
STATUS_UNREADABLE_FILE = "unreadable_file"
STATUS_INVALID_TOLERANCES = "invalid_tolerances"

REPORT_COLUMNS = (
    "file",
    "column",
    "status",
    "max_abs_diff",
    "max_rel_diff",
    "rtol",
    "atol",
    "n_rows_rebuilt",
    "n_rows_reference",
    "detail",
)
#: Columns of :func:`value_changes`: one row per value that accepting would change.
CHANGE_COLUMNS = ("file", "column", "row", "reference", "rebuilt")
TOLERANCE_COLUMNS = ("file", "column", "rtol", "atol", "why")
#: ``column`` value of a tolerance row that covers every numeric column.
ALL_NUMERIC_COLUMNS = "*"
#: ``column`` value of report rows that describe a whole file.
FILE_LEVEL_COLUMN = ""
#: What :func:`value_changes` shows for a value on one side only.
ABSENT = "(absent)"

_GLOB_CHARACTERS = "*?["


def row_label(position: int) -> str:
    """Name a data row by position and by its line in the CSV file.

    Parameters
    ----------
    position : int
        Row position, 0 for the first data row.

    Returns
    -------
    str
        E.g. ``"row 0 (CSV line 2)"`` (the header is line 1).
    """
    return f"row {position} (CSV line {position + 2})"


# ---------------------------------------------------------------------------
# Tolerances
# ---------------------------------------------------------------------------


def _rows_where(mask: np.ndarray) -> str:
    return ", ".join(row_label(int(position)) for position in np.flatnonzero(mask))


def validate_tolerances(tolerances: pd.DataFrame) -> pd.DataFrame:
    """Check the tolerance table and return a cleaned copy.

    Parameters
    ----------
    tolerances : pandas.DataFrame
        Columns ``file, column, rtol, atol`` and optionally ``why``, one row per line of
        ``tolerances.csv`` in order. ``file`` is a CSV name relative to the data folder or a
        glob (``fnmatch``, case-sensitive); ``column`` an exact column name or ``*``.

    Returns
    -------
    pandas.DataFrame
        Copy with ``file`` and ``column`` stripped, ``rtol`` and ``atol`` [same unit as the
        column] as floats, ``why`` as text and a fresh integer index.

    Raises
    ------
    ValueError
        Naming the row and its CSV line: a required column absent, an empty ``file`` or
        ``column``, an ``rtol`` or ``atol`` that is not a finite number >= 0, or two rows for
        the same ``file`` and ``column``.
    """
    absent = [name for name in TOLERANCE_COLUMNS[:4] if name not in tolerances.columns]
    if absent:
        raise ValueError(f"the header lacks {absent}; expected the columns {list(TOLERANCE_COLUMNS)}")
    cleaned = tolerances.copy().reset_index(drop=True)
    cleaned["why"] = cleaned["why"].fillna("").astype(str) if "why" in cleaned.columns else ""
    for name in ("file", "column"):
        text = cleaned[name].fillna("").astype(str).str.strip()
        if (text == "").any():
            raise ValueError(f"empty '{name}' in {_rows_where((text == '').to_numpy())}")
        cleaned[name] = text
    for name in ("rtol", "atol"):
        values = pd.to_numeric(cleaned[name], errors="coerce").astype(float).to_numpy()
        invalid = ~np.isfinite(values) | (values < 0)
        if invalid.any():
            bad = "; ".join(f"{row_label(int(i))} ({cleaned.at[i, 'file']}, {cleaned.at[i, 'column']}) has "
                            f"{tolerances[name].iloc[i]!r}" for i in np.flatnonzero(invalid))
            raise ValueError(f"'{name}' must be a finite number >= 0: {bad}")
        cleaned[name] = values
    duplicated = cleaned.duplicated(subset=["file", "column"], keep=False).to_numpy()
    if duplicated.any():
        raise ValueError(f"more than one row for the same file and column: {_rows_where(duplicated)}")
    return cleaned


def _is_glob(pattern: str) -> bool:
    return any(character in pattern for character in _GLOB_CHARACTERS)


def _literal_length(pattern: str) -> int:
    """Number of non-wildcard characters: the more, the more specific."""
    return sum(character not in _GLOB_CHARACTERS for character in pattern)


def _lookup(file: str, column: str, table: pd.DataFrame) -> tuple[float, float] | None:
    """:func:`tolerance_for` on a table that :func:`validate_tolerances` has cleaned."""
    is_glob = table["file"].map(_is_glob)
    exact_file = (~is_glob) & (table["file"] == file)
    glob_file = is_glob & table["file"].map(lambda pattern: fnmatch.fnmatchcase(file, pattern))
    exact_column = table["column"] == str(column)
    any_column = table["column"] == ALL_NUMERIC_COLUMNS
    for selected in (exact_file & exact_column, exact_file & any_column, glob_file & exact_column, glob_file & any_column):
        candidates = table[selected]
        if not candidates.empty:
            best = candidates.loc[candidates["file"].map(_literal_length).idxmax()]  # first of equals
            return float(best["rtol"]), float(best["atol"])
    return None


def tolerance_for(file: str, column: str, tolerances: pd.DataFrame) -> tuple[float, float] | None:
    """The tolerance that applies to one column of one file.

    Most specific first: exact file and exact column; exact file and ``*``; matching glob and
    exact column; matching glob and ``*``. Among globs at one level the one with the most
    literal characters wins (``fig05a_*.csv`` beats ``fig05*.csv``), then the first row.

    Parameters
    ----------
    file : str
        CSV name relative to the data folder, e.g. ``"fig02_boundaries.csv"``.
    column : str
        Exact column name, e.g. ``"U_flutter [-]"``.
    tolerances : pandas.DataFrame
        Tolerance table, see :func:`validate_tolerances`.

    Returns
    -------
    tuple of float or None
        ``(rtol [-], atol [unit of the column])``, or None if no row applies.
    """
    return _lookup(file, column, validate_tolerances(tolerances))


# ---------------------------------------------------------------------------
# One column
# ---------------------------------------------------------------------------


def is_numeric_column(values: pd.Series) -> bool:
    """Tell whether a column is compared with a tolerance (numeric, not boolean).

    Parameters
    ----------
    values : pandas.Series
        One column of a table.

    Returns
    -------
    bool
        True for integer, float and nullable numeric dtypes; False for booleans and text.
    """
    return pd.api.types.is_numeric_dtype(values.dtype) and not pd.api.types.is_bool_dtype(values.dtype)


def _numeric_differences(rebuilt: np.ndarray, reference: np.ndarray, rtol: float, atol: float):
    """Absolute and relative differences, pass mask and badness (difference over allowance).

    Equal elements (NaN vs NaN, equal infinities included) differ by 0; irreconcilable ones
    (NaN vs number, infinity vs anything else, non-zero vs zero reference) by ``inf``. With NaN
    tolerances (no tolerance row) only equal elements pass.
    """
    equal = (rebuilt == reference) | (np.isnan(rebuilt) & np.isnan(reference))
    both_finite = np.isfinite(rebuilt) & np.isfinite(reference)
    with np.errstate(invalid="ignore", over="ignore", divide="ignore"):
        abs_diff = np.where(equal, 0.0, np.where(both_finite, np.abs(rebuilt - reference), np.inf))
        magnitude = np.abs(reference)
        rel_diff = np.where(equal, 0.0, np.where(both_finite & (magnitude > 0), abs_diff / magnitude, np.inf))
        allowed = atol + rtol * magnitude
        within = equal | (both_finite & (abs_diff <= allowed))
        badness = np.where(allowed > 0, abs_diff / allowed, np.inf)
        badness = np.where(equal, 0.0, np.where(both_finite & ~np.isnan(badness), badness, np.inf))
    return abs_diff, rel_diff, within, badness


def _as_text(values: pd.Series) -> list[str | None]:
    return [None if pd.isna(value) else str(value) for value in values.astype(object).to_numpy()]


def _compare_numeric_column(rebuilt: pd.Series, reference: pd.Series, tolerance) -> dict:
    rtol, atol = tolerance if tolerance is not None else (np.nan, np.nan)
    new = rebuilt.to_numpy(dtype=float, na_value=np.nan)
    old = reference.to_numpy(dtype=float, na_value=np.nan)
    abs_diff, rel_diff, within, badness = _numeric_differences(new, old, rtol, atol)
    fields = {"max_abs_diff": float(abs_diff.max(initial=0.0)), "max_rel_diff": float(rel_diff.max(initial=0.0)),
              "rtol": rtol, "atol": atol}
    ranking = badness if tolerance is not None else abs_diff
    worst = ""
    if ranking.size and ranking.max() > 0:
        at = int(np.argmax(ranking))  # first of equally bad elements
        worst = f"{row_label(at)}: rebuilt {float(new[at])!r} vs reference {float(old[at])!r}"
    n_outside = int((~within).sum())
    if tolerance is None:
        fields["status"] = STATUS_NO_TOLERANCE
        fields["detail"] = "numeric column without a tolerance row; add one to the tolerance table" + (
            f"; largest difference at {worst}" if worst else "; values identical")
    elif n_outside:
        fields["status"] = STATUS_FAIL
        fields["detail"] = f"{n_outside} of {len(within)} rows outside tolerance; worst {worst}"
    else:
        fields["status"] = STATUS_PASS
        fields["detail"] = f"largest difference at {worst}" if worst else "identical"
    return fields


def _compare_text_column(rebuilt: pd.Series, reference: pd.Series) -> dict:
    new, old = _as_text(rebuilt), _as_text(reference)
    differing = [position for position, (x, y) in enumerate(zip(new, old)) if x != y]
    note = ""
    if is_numeric_column(rebuilt) != is_numeric_column(reference):
        note = f" (compared as text: rebuilt dtype {rebuilt.dtype}, reference dtype {reference.dtype})"
    if not differing:
        return {"status": STATUS_PASS, "detail": "identical" + note}
    first = differing[0]
    return {"status": STATUS_MISMATCH_TEXT,
            "detail": f"{len(differing)} of {len(old)} rows differ; first {row_label(first)}:"
                      f" rebuilt {new[first]!r} vs reference {old[first]!r}{note}"}


# ---------------------------------------------------------------------------
# Report frames
# ---------------------------------------------------------------------------


def _report_row(file: str, column: str, status: str, **fields) -> dict:
    row = {name: np.nan for name in REPORT_COLUMNS}
    row.update(file=file, column=column, status=status, n_rows_rebuilt=pd.NA, n_rows_reference=pd.NA, detail="")
    row.update(fields)
    return row


def _report_frame(rows: list[dict]) -> pd.DataFrame:
    frame = pd.DataFrame(rows, columns=list(REPORT_COLUMNS))
    for name in ("file", "column", "status", "detail"):
        frame[name] = frame[name].astype(object)
    for name in ("max_abs_diff", "max_rel_diff", "rtol", "atol"):
        frame[name] = frame[name].astype(float)
    for name in ("n_rows_rebuilt", "n_rows_reference"):
        frame[name] = frame[name].astype("Int64")
    return frame


def concat_reports(pieces: list[pd.DataFrame]) -> pd.DataFrame:
    """Concatenate report frames, keeping the report's columns and dtypes.

    Parameters
    ----------
    pieces : list of pandas.DataFrame
        Reports of :func:`compare_files`, :func:`compare_table` or :func:`problem_report`.

    Returns
    -------
    pandas.DataFrame
        Their rows in order, columns :data:`REPORT_COLUMNS` (empty if ``pieces`` is).
    """
    return _report_frame([record for piece in pieces for record in piece.to_dict("records")])


def problem_report(file: str, status: str, detail: str) -> pd.DataFrame:
    """A one-row report for a whole file that could not be compared (it counts as a failure).

    Parameters
    ----------
    file : str
        The file's name as the report shows it, e.g. ``"tolerances.csv"``.
    status : str
        E.g. :data:`STATUS_UNREADABLE_FILE` or :data:`STATUS_INVALID_TOLERANCES`.
    detail : str
        What is wrong, for a person.

    Returns
    -------
    pandas.DataFrame
        One row with the columns :data:`REPORT_COLUMNS`; ``column`` empty.
    """
    return _report_frame([_report_row(file, FILE_LEVEL_COLUMN, status, detail=detail)])


# ---------------------------------------------------------------------------
# Tables and files
# ---------------------------------------------------------------------------


def _check_unique_columns(table: pd.DataFrame, file: str, side: str) -> None:
    if not table.columns.is_unique:
        duplicates = sorted({str(name) for name in table.columns[table.columns.duplicated()]})
        raise ValueError(f"{side} table {file!r} has duplicate column names {duplicates}")


def _compare_column(file, name, rebuilt, reference, table, counts) -> dict:
    """One report row for the column ``name`` of a file (``table``: validated tolerances)."""
    column = str(name)
    if name not in rebuilt.columns:
        return _report_row(file, column, STATUS_MISSING_COLUMN, detail="column in reference but not in rebuilt data",
                           **counts)
    numeric = is_numeric_column(rebuilt[name]) and (name not in reference.columns or is_numeric_column(reference[name]))
    tolerance = _lookup(file, column, table) if numeric else None
    rtol, atol = tolerance if tolerance is not None else (np.nan, np.nan)
    lacking = "; it also needs a tolerance row" if numeric and tolerance is None else ""
    if name not in reference.columns:
        return _report_row(file, column, STATUS_EXTRA_COLUMN, rtol=rtol, atol=atol, **counts,
                           detail="column in rebuilt data but not in reference; accept it deliberately" + lacking)
    if counts["n_rows_rebuilt"] != counts["n_rows_reference"]:
        detail = f"reference has {counts['n_rows_reference']} rows, rebuilt {counts['n_rows_rebuilt']}" + lacking
        return _report_row(file, column, STATUS_SHAPE_MISMATCH, rtol=rtol, atol=atol, detail=detail, **counts)
    if numeric:
        return _report_row(file, column, **_compare_numeric_column(rebuilt[name], reference[name], tolerance), **counts)
    return _report_row(file, column, **_compare_text_column(rebuilt[name], reference[name]), **counts)


def _compare_validated(file, rebuilt, reference, table) -> pd.DataFrame:
    _check_unique_columns(rebuilt, file, "rebuilt")
    _check_unique_columns(reference, file, "reference")
    counts = {"n_rows_rebuilt": len(rebuilt), "n_rows_reference": len(reference)}
    names = list(reference.columns) + [name for name in rebuilt.columns if name not in reference.columns]
    return _report_frame([_compare_column(file, name, rebuilt, reference, table, counts) for name in names])


def compare_table(file: str, rebuilt: pd.DataFrame, reference: pd.DataFrame, tolerances: pd.DataFrame) -> pd.DataFrame:
    """Compare one rebuilt table with its reference, column by column.

    Parameters
    ----------
    file : str
        CSV name relative to the data folder, used to look up tolerances and in the report.
    rebuilt : pandas.DataFrame
        The table as the pipeline wrote it now.
    reference : pandas.DataFrame
        The committed reference. Rows are matched by position.
    tolerances : pandas.DataFrame
        Tolerance table, see :func:`validate_tolerances`.

    Returns
    -------
    pandas.DataFrame
        One row per column (reference columns first, then new ones), columns
        :data:`REPORT_COLUMNS`; differences [unit of the column] are NaN for text columns and
        where nothing was compared element-wise, tolerances NaN where none applies.

    Raises
    ------
    ValueError
        If a table has duplicate column names or the tolerance table is malformed. Differences
        in shape or content never raise.
    """
    return _compare_validated(file, rebuilt, reference, validate_tolerances(tolerances))


def _file_row(file: str, table: pd.DataFrame | None, reference_table: pd.DataFrame | None, declared: bool) -> dict:
    """The report row of a file that has no counterpart to be compared with."""
    if not declared:
        return _report_row(file, FILE_LEVEL_COLUMN, STATUS_ORPHANED_REFERENCE, n_rows_reference=len(reference_table),
                           detail="reference of a file the pipeline does not declare; "
                                  "remove it with `aeroservo accept --prune`")
    if table is None:
        n_reference = pd.NA if reference_table is None else len(reference_table)
        return _report_row(file, FILE_LEVEL_COLUMN, STATUS_MISSING_FILE, n_rows_reference=n_reference,
                           detail="declared data file is not on disk; rebuild it (snakemake -j2)")
    return _report_row(file, FILE_LEVEL_COLUMN, STATUS_UNREFERENCED_FILE, n_rows_rebuilt=len(table),
                       detail="declared data file has no reference; accept it deliberately")


def compare_files(
    rebuilt: Mapping[str, pd.DataFrame | None],
    reference: Mapping[str, pd.DataFrame],
    tolerances: pd.DataFrame,
) -> pd.DataFrame:
    """Compare every declared data file with its reference.

    Parameters
    ----------
    rebuilt : mapping of str to pandas.DataFrame or None
        One entry per data file the pipeline declares, keyed by CSV name relative to the data
        folder; None when the file is not on disk.
    reference : mapping of str to pandas.DataFrame
        Every committed reference table, keyed the same way.
    tolerances : pandas.DataFrame
        Tolerance table, see :func:`validate_tolerances` (checked once, first).

    Returns
    -------
    pandas.DataFrame
        Files in sorted order: :func:`compare_table` rows for a declared file with a
        reference, and one file-level row (``column`` empty) for a declared file not on disk
        (``missing_file``), one without a reference (``unreferenced_file``), and a reference
        that no declared file matches (``orphaned_reference``).
    """
    table = validate_tolerances(tolerances)
    pieces = []
    for file in sorted(set(rebuilt) | set(reference)):
        new, old = rebuilt.get(file), reference.get(file)
        if new is not None and old is not None:
            pieces.append(_compare_validated(file, new, old, table))
        else:
            pieces.append(_report_frame([_file_row(file, new, old, declared=file in rebuilt)]))
    return concat_reports(pieces)


def report_passed(report: pd.DataFrame) -> bool:
    """Tell whether a report is a pass: at least one row, and every row ``pass``.

    Parameters
    ----------
    report : pandas.DataFrame
        A report of :func:`compare_files` or :func:`compare_table`.

    Returns
    -------
    bool
        False for an empty report (nothing compared is not a pass).
    """
    return bool(len(report)) and bool((report["status"] == STATUS_PASS).all())


# ---------------------------------------------------------------------------
# What accepting would change
# ---------------------------------------------------------------------------


def value_changes(file: str, rebuilt: pd.DataFrame, reference: pd.DataFrame) -> pd.DataFrame:
    """Every value that copying ``rebuilt`` over ``reference`` would change.

    Parameters
    ----------
    file : str
        CSV name relative to the data folder (copied into the ``file`` column).
    rebuilt, reference : pandas.DataFrame
        The two tables; rows matched by position, columns by name.

    Returns
    -------
    pandas.DataFrame
        Columns :data:`CHANGE_COLUMNS`: one row per cell of a shared column whose text differs
        (NaN equals NaN), including rows on one side only (the other side shows
        :data:`ABSENT`); ``row`` is the position (0 = the first data row). Columns on one side
        only are left to the report (``missing_column``, ``extra_column``).
    """
    rows = []
    n_rows = max(len(rebuilt), len(reference))
    for name in (name for name in reference.columns if name in rebuilt.columns):
        new, old = _as_text(rebuilt[name]), _as_text(reference[name])
        for position in range(n_rows):
            before = old[position] if position < len(old) else ABSENT
            after = new[position] if position < len(new) else ABSENT
            if before != after:
                rows.append((file, str(name), position, "" if before is None else before, "" if after is None else after))
    return pd.DataFrame(rows, columns=list(CHANGE_COLUMNS))


def missing_tolerances(tables: Mapping[str, pd.DataFrame | None], tolerances: pd.DataFrame) -> pd.DataFrame:
    """Numeric columns that no tolerance row covers.

    Parameters
    ----------
    tables : mapping of str to pandas.DataFrame or None
        Tables keyed by CSV name relative to the data folder (None entries are skipped).
    tolerances : pandas.DataFrame
        Tolerance table, see :func:`validate_tolerances`.

    Returns
    -------
    pandas.DataFrame
        Columns ``file, column``, in file order then column order.
    """
    table = validate_tolerances(tolerances)
    lacking = [(file, str(name)) for file, data in sorted(tables.items()) if data is not None
               for name in data.columns if is_numeric_column(data[name]) and _lookup(file, str(name), table) is None]
    return pd.DataFrame(lacking, columns=["file", "column"])


# ---------------------------------------------------------------------------
# One line per file: what a person reads first
# ---------------------------------------------------------------------------

#: Verdicts of :func:`summarize_files`, one per file.
VERDICT_PASS = "pass"
VERDICT_FAIL = "fail"
VERDICT_CHANGED_SHAPE = "changed_shape"
VERDICT_NO_TOLERANCE = "no_tolerance"
VERDICT_NEW_FILE = "new_file"
VERDICT_MISSING_FILE = "missing_file"
VERDICT_ORPHANED_REFERENCE = "orphaned_reference"
#: Verdicts whose file ``aeroservo accept`` copies by default: a value beyond tolerance, a
#: changed row count or set of columns, or no reference yet.
VERDICTS_TO_ACCEPT = (VERDICT_FAIL, VERDICT_CHANGED_SHAPE, VERDICT_NEW_FILE)

SUMMARY_COLUMNS = (
    "file",
    "verdict",
    "n_columns_checked",
    "n_rows",
    "n_rows_beyond",
    "worst",
    "worst_ratio",
)

#: A tolerance row whose ``rtol`` is above this bound [-] is flagged as loose in verify's output
#: (no measured column of this project needs more; a looser row would hide a changed result).
LOOSE_RTOL = 1e-3


def loose_tolerances(tolerances: pd.DataFrame, bound: float = LOOSE_RTOL) -> pd.DataFrame:
    """Tolerance rows looser than a stated bound.

    Parameters
    ----------
    tolerances : pandas.DataFrame
        Tolerance table, see :func:`validate_tolerances`.
    bound : float
        Largest ``rtol`` [-] not flagged (default :data:`LOOSE_RTOL`).

    Returns
    -------
    pandas.DataFrame
        The rows with ``rtol > bound``, columns :data:`TOLERANCE_COLUMNS`, in table order.
    """
    table = validate_tolerances(tolerances)
    return table.loc[table["rtol"] > bound, list(TOLERANCE_COLUMNS)].reset_index(drop=True)


def _summary_row(file: str, verdict: str, **fields) -> dict:
    row = {"file": file, "verdict": verdict, "n_columns_checked": 0, "n_rows": pd.NA, "n_rows_beyond": pd.NA,
           "worst": "", "worst_ratio": np.nan}
    row.update(fields)
    return row


def _ratio_words(ratio: float, has_tolerance: bool) -> str:
    if np.isfinite(ratio):
        return f"{ratio:.2g} x its tolerance"
    return "beyond its tolerance" if has_tolerance else "no tolerance row"


def _column_outcome(file, name, rebuilt, reference, table):
    """(within mask, badness, text of the worst element) of one shared column, rows matched."""
    new, old = rebuilt[name], reference[name]
    if is_numeric_column(new) and is_numeric_column(old):
        tolerance = _lookup(file, str(name), table)
        rtol, atol = tolerance if tolerance is not None else (np.nan, np.nan)
        values_new = new.to_numpy(dtype=float, na_value=np.nan)
        values_old = old.to_numpy(dtype=float, na_value=np.nan)
        _, rel_diff, within, badness = _numeric_differences(values_new, values_old, rtol, atol)
        if tolerance is None:
            badness = np.where(within, 0.0, np.inf)

        def words(at: int) -> str:
            rel = f"rel {rel_diff[at]:.1e}; " if np.isfinite(rel_diff[at]) else ""
            return (f"{name}, {row_label(at)}: {float(values_old[at])!r} -> {float(values_new[at])!r}"
                    f" ({rel}{_ratio_words(badness[at], tolerance is not None)})")

        return within, badness, words, tolerance is None
    text_new, text_old = _as_text(new), _as_text(old)
    within = np.array([x == y for x, y in zip(text_new, text_old)], dtype=bool)
    badness = np.where(within, 0.0, np.inf)

    def words(at: int) -> str:
        return f"{name}, {row_label(at)}: {text_old[at]!r} -> {text_new[at]!r} (text)"

    return within, badness, words, False


def _summarize_pair(file: str, rebuilt: pd.DataFrame, reference: pd.DataFrame, table: pd.DataFrame) -> dict:
    _check_unique_columns(rebuilt, file, "rebuilt")
    _check_unique_columns(reference, file, "reference")
    shared = [name for name in reference.columns if name in rebuilt.columns]
    removed = [str(name) for name in reference.columns if name not in rebuilt.columns]
    added = [str(name) for name in rebuilt.columns if name not in reference.columns]
    changes = ([f"row count {len(reference)} -> {len(rebuilt)}"] if len(rebuilt) != len(reference) else []) + (
        [f"column(s) removed: {', '.join(removed)}"] if removed else []) + (
        [f"column(s) added: {', '.join(added)}"] if added else [])
    if len(rebuilt) != len(reference):
        return _summary_row(file, VERDICT_CHANGED_SHAPE, n_rows=len(rebuilt), worst="; ".join(changes),
                            worst_ratio=np.inf)
    beyond = np.zeros(len(rebuilt), dtype=bool)
    worst, worst_ratio, lacking = "", -1.0, False
    for name in shared:
        within, badness, words, no_tolerance = _column_outcome(file, name, rebuilt, reference, table)
        lacking |= no_tolerance
        beyond |= ~within
        if badness.size and badness.max() > max(worst_ratio, 0.0):
            at = int(np.argmax(badness))
            worst, worst_ratio = words(at), float(badness[at])
    verdict = (VERDICT_CHANGED_SHAPE if changes else VERDICT_FAIL if beyond.any()
               else VERDICT_NO_TOLERANCE if lacking else VERDICT_PASS)
    worst = "; ".join(changes + ([worst] if worst else [])) or "identical"
    return _summary_row(file, verdict, n_columns_checked=len(shared), n_rows=len(rebuilt),
                        n_rows_beyond=int(beyond.sum()), worst=worst, worst_ratio=max(worst_ratio, 0.0))


def summarize_files(
    rebuilt: Mapping[str, pd.DataFrame | None],
    reference: Mapping[str, pd.DataFrame],
    tolerances: pd.DataFrame,
) -> pd.DataFrame:
    """One line per file: how many columns were checked, rows beyond tolerance, the worst change.

    The same rules and the same files as :func:`compare_files`; a file's verdict is ``pass``
    exactly when every row :func:`compare_files` gives it passes.

    Parameters
    ----------
    rebuilt : mapping of str to pandas.DataFrame or None
        The declared data files, see :func:`compare_files`.
    reference : mapping of str to pandas.DataFrame
        The reference tables, keyed the same way.
    tolerances : pandas.DataFrame
        Tolerance table, see :func:`validate_tolerances`.

    Returns
    -------
    pandas.DataFrame
        Files in sorted order, columns :data:`SUMMARY_COLUMNS`: ``verdict`` (``pass``; ``fail``,
        a value beyond tolerance; ``changed_shape``, the row count or the columns changed;
        ``no_tolerance``, values equal but a numeric column lacks a tolerance row; ``new_file``;
        ``missing_file``; ``orphaned_reference``), the number of columns compared and of rows,
        the rows with at least one value beyond tolerance, and ``worst``: the element furthest
        from its reference relative to its tolerance (``worst_ratio``, difference over allowance;
        ``inf`` where no tolerance allows it), as ``column, row: reference -> rebuilt``.
    """
    table = validate_tolerances(tolerances)
    rows = []
    for file in sorted(set(rebuilt) | set(reference)):
        new, old = rebuilt.get(file), reference.get(file)
        if file not in rebuilt:
            rows.append(_summary_row(file, VERDICT_ORPHANED_REFERENCE, n_rows=len(old),
                                     worst="reference of a file the pipeline does not declare"))
        elif new is None:
            rows.append(_summary_row(file, VERDICT_MISSING_FILE, worst="declared data file is not on disk"))
        elif old is None:
            rows.append(_summary_row(file, VERDICT_NEW_FILE, n_rows=len(new), worst_ratio=np.inf,
                                     worst=f"no reference yet; {len(new.columns)} column(s)"))
        else:
            rows.append(_summarize_pair(file, new, old, table))
    frame = pd.DataFrame(rows, columns=list(SUMMARY_COLUMNS))
    for name in ("n_rows", "n_rows_beyond"):
        frame[name] = frame[name].astype("Int64")
    frame["n_columns_checked"] = frame["n_columns_checked"].astype(int)
    frame["worst_ratio"] = frame["worst_ratio"].astype(float)
    return frame


# ---------------------------------------------------------------------------
# The configuration the references were built with
# ---------------------------------------------------------------------------

#: What :func:`config_differences` shows for a key on one side only.
NOT_SET = "(not set)"


def _flatten(value, prefix: str = "") -> dict:
    if isinstance(value, Mapping) and value:
        flat = {}
        for key in sorted(value, key=str):
            flat.update(_flatten(value[key], f"{prefix}.{key}" if prefix else str(key)))
        return flat
    return {prefix: value}


def config_differences(reference: Mapping, rebuilt: Mapping) -> list[tuple[str, object, object]]:
    """The configuration keys whose values differ between two configurations.

    Parameters
    ----------
    reference : mapping
        The configuration the references were built with (nested mappings, as in
        ``config.yaml``).
    rebuilt : mapping
        The configuration of the build being verified.

    Returns
    -------
    list of tuple
        ``(dotted key, reference value, rebuilt value)`` in key order, one per leaf that differs
        (a list is one leaf); a key on one side only shows :data:`NOT_SET` on the other.
    """
    old, new = _flatten(reference), _flatten(rebuilt)
    return [(key, old.get(key, NOT_SET), new.get(key, NOT_SET)) for key in sorted(set(old) | set(new))
            if key not in old or key not in new or old[key] != new[key]]
