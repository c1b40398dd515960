"""Shared plumbing for the adapter scripts (workflow/scripts): logging, grids from config, atomic writes, figures.

Science does not live here; this module only moves data between files and ``aeroservo``.
"""
from __future__ import annotations

import atexit
import hashlib
import json
import logging
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

from . import freeze_heap

# CSV floats: 15 significant digits round-trip every value the verify step compares.
FLOAT_FORMAT = "%.15g"


def data_path(root, table_id: str) -> str:
    """The file of data table ``table_id`` (``aeroservo.pipeline.catalogue.TABLE_IDS``) in the output tree
    ``root`` (``results`` or ``results/studies/<name>``; ``"{root}"`` gives a rule pattern): the
    one place a table id becomes a file name, ``<root>/data/<id>.csv``."""
    return f"{root}/data/{table_id}.csv"


def start(snakemake) -> logging.Logger:
    """Send this job's log records (and uncaught errors) to the rule's ``log:`` file, write the
    job's provenance sidecar (:func:`write_provenance`), and spare the job the garbage
    collections it does not need."""
    log_path = Path(snakemake.log[0])
    log_path.parent.mkdir(parents=True, exist_ok=True)
    logging.basicConfig(filename=log_path, filemode="w", level=logging.INFO,
                        format="%(asctime)s %(levelname)s %(message)s", force=True)
    logger = logging.getLogger(snakemake.rule)

    def excepthook(kind, value, tb):
        logger.error("failed", exc_info=(kind, value, tb))
        sys.__excepthook__(kind, value, tb)

    sys.excepthook = excepthook
    # The imported modules' objects live as long as the job, and nothing needs collecting at its
    # exit: frozen, they are skipped by every garbage collection (the figure job: 10.9 -> 10.0 s),
    # and so is everything at exit (0.1-0.15 s of each job's exit with numpy, pandas and scipy).
    freeze_heap()
    atexit.register(freeze_heap)
    logger.info("rule %s: outputs %s", snakemake.rule, list(snakemake.output))
    logger.info("provenance: %s", write_provenance(snakemake))
    return logger


def _replace_atomically(path, write):
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.tmp{os.getpid()}")
    try:
        write(tmp)
        os.replace(tmp, path)
    finally:
        tmp.unlink(missing_ok=True)


def write_csv(frame, path) -> None:
    """Write a DataFrame as CSV, all at once (no partial file is ever left at ``path``)."""
    _replace_atomically(path, lambda tmp: frame.to_csv(tmp, index=False, float_format=FLOAT_FORMAT))


def write_csv_read_back(frame, path, **read_csv):
    """:func:`write_csv`, then the table as a reader of the file gets it (rounded as written): what a
    job that writes several tables computes the next from, so each is what a job of its own would
    compute from the file. ``read_csv``: keyword arguments of :func:`pandas.read_csv`."""
    import pandas as pd

    write_csv(frame, path)
    return pd.read_csv(path, **read_csv)


def write_boundaries(log, crossings, boundaries, crossings_path, boundaries_path, what="") -> None:
    """Write a boundaries table and its crossings, warning of cases whose crossings disagree with
    the unstable-count sweep (:func:`aeroservo.physics.stability.boundaries_table`)."""
    bad = boundaries[~boundaries["consistent"]]
    if len(bad):
        log.warning("%s%d cases whose crossings disagree with the unstable-count sweep:\n%s", what, len(bad), bad)
    log.info("%s%d models, %d crossings", what, len(boundaries), len(crossings))
    write_csv(crossings, crossings_path)
    write_csv(boundaries, boundaries_path)


def write_poles_zeros(log, frame, path) -> None:
    """Write a pole-zero table, warning of zeros that failed verification (kept, flagged)."""
    unverified = frame[~frame["verified"]]
    if len(unverified):
        log.warning("%d zeros failed verification (kept, flagged):\n%s", len(unverified), unverified)
    write_csv(frame, path)


def copy_file(source, path) -> None:
    """Copy a file byte for byte, all at once (no partial file is ever left at ``path``)."""
    _replace_atomically(path, lambda tmp: shutil.copyfile(source, tmp))


def save_figure(fig, png, pdf, dpi: int = 150) -> None:
    """Save a Figure as PNG and PDF without timestamps, so rebuilds are byte-identical, with the
    save-time settings of the figure style (:data:`aeroservo.figures.style.SAVE_RC`)."""
    import matplotlib

    from aeroservo.figures.style import SAVE_RC

    with matplotlib.rc_context(SAVE_RC):
        _replace_atomically(png, lambda tmp: fig.savefig(tmp, format="png", dpi=dpi, metadata={"Software": None}))
        _replace_atomically(pdf, lambda tmp: fig.savefig(
            tmp, format="pdf", metadata={"CreationDate": None, "Creator": None, "Producer": None}))


# ---------------------------------------------------------------------------------------------
# Provenance sidecars: results/provenance/<rule>.json (not declared as outputs)
# ---------------------------------------------------------------------------------------------

PROVENANCE_DIR = Path("results/provenance")
LOCK_FILE = Path("environment.lock")
UNKNOWN = "unknown"


def _git(args, cwd) -> str | None:
    """Output of ``git <args>`` in ``cwd``, or None without git or outside a repository."""
    try:
        done = subprocess.run(["git", *args], cwd=cwd, capture_output=True, text=True, timeout=30)
    except (OSError, subprocess.SubprocessError):
        return None
    return done.stdout if done.returncode == 0 else None


def git_state(root=".") -> dict:
    """The commit checked out in ``root`` and whether the working tree differs from it.

    Returns
    -------
    dict
        ``commit``: the 40-hex ``HEAD`` or ``"unknown"`` (no git, no ``.git``, e.g. a source
        archive); ``dirty``: True when ``git status --porcelain`` lists anything (tracked
        changes or untracked files; ignored files such as ``results/`` do not count), False
        when clean, ``"unknown"`` when it cannot be told.
    """
    commit = _git(["rev-parse", "HEAD"], root)
    if commit is None or not commit.strip():
        return {"commit": UNKNOWN, "dirty": UNKNOWN}
    status = _git(["status", "--porcelain"], root)
    return {"commit": commit.strip(), "dirty": UNKNOWN if status is None else bool(status.strip())}


def file_sha256(path) -> str:
    """Hex SHA-256 of a file's bytes, ``"unknown"`` if it does not exist."""
    path = Path(path)
    if not path.is_file():
        return UNKNOWN
    digest = hashlib.sha256()
    with path.open("rb") as handle:
        for block in iter(lambda: handle.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def provenance_path(snakemake) -> Path:
    """``results/provenance/<rule>.json``.

    Wildcard values are appended for wildcard rules (``cost_grid_chunk_chunk1_figfig05_n2.json``)
    so that their jobs do not overwrite each other; a ``root`` wildcard (the output tree of a
    study, e.g. ``results/studies/<name>``) chooses the directory instead:
    ``<root>/provenance/<rule>....json``.
    """
    wildcards = dict(snakemake.wildcards.items())
    directory = Path(wildcards.pop("root")) / "provenance" if "root" in wildcards else PROVENANCE_DIR
    suffix = "".join(f"_{name}{re.sub(r'[^A-Za-z0-9._-]', '-', str(value))}" for name, value in sorted(wildcards.items()))
    return directory / f"{snakemake.rule}{suffix}.json"


def provenance(snakemake) -> dict:
    """What a job was built from: commit, dirty flag, lock hash, the validated configuration of
    the run (``config``, defaults filled in; a study's own values are those in ``params``), params,
    inputs and outputs.

    Deterministic for a given commit and inputs (no timestamps, keys sorted when written):
    inputs carry their SHA-256, outputs only their paths (they are written after this).
    """
    return {
        "rule": snakemake.rule,
        "wildcards": dict(snakemake.wildcards.items()),
        **git_state(),
        "environment_lock_sha256": file_sha256(LOCK_FILE),
        "config": dict(snakemake.config),
        "params": dict(snakemake.params.items()),
        "inputs": [{"path": str(path), "sha256": file_sha256(path)} for path in snakemake.input],
        "outputs": [str(path) for path in snakemake.output],
        "log": [str(path) for path in snakemake.log],
    }


def write_provenance(snakemake) -> Path:
    """Write :func:`provenance` to :func:`provenance_path` (atomically) and return the path.

    Called by :func:`start`, so every adapter job leaves a sidecar; the JSON files are not
    rule outputs, so Snakemake neither requires nor deletes them.
    """
    path = provenance_path(snakemake)
    text = json.dumps(provenance(snakemake), indent=1, sort_keys=True, default=str) + "\n"
    write_text(text, path)
    return path


def write_text(text: str, path) -> None:
    """Write UTF-8 text all at once (no partial file is ever left at ``path``)."""
    _replace_atomically(path, lambda tmp: Path(tmp).write_text(text, encoding="utf-8"))
