"""The job of the rules ``verify_data`` and ``verify`` (workflow/rules/verify.smk, through
workflow/scripts/verify_run.py): ``aeroservo verify`` on every declared data file, its output in the
rule's log.

``params.mode``:

* ``record`` (``verify_data``, the default build): never fails; writes the report, the declared
  list and the build's configuration record (``output.build_config``, which ``aeroservo accept``
  records with the references).
* ``check`` (the target ``verify``): prints the summary; when verification fails it writes the
  summary's failing lines and one hint to ``params.verdict`` and ends successfully, so that the
  rule file's ``onsuccess``/``onerror`` hook ends the run with them and a non-zero status instead
  of Snakemake's RuleException and traceback.
"""

import contextlib
import io
import os
import re
import sys
import tempfile
from pathlib import Path

from aeroservo.tools import cli

HINT = ("verify: FAILED (the files above); their columns: aeroservo verify --details --failures-only; "
        "intended changes: aeroservo accept (README, 'Verify a rebuild')")
INPUT_HINT = "verify: could not run (the line above names the file); fix it, then rerun snakemake -j2 verify"
_CLOSING = re.compile(r"^\d+ file\(s\), \d+ not passing; ")


def arguments(snakemake, build_config: str) -> list[str]:
    """The ``aeroservo verify`` arguments of this job: every declared data file, and the rule's outputs."""
    data = [str(path) for path in snakemake.input.data]
    argv = ["verify", "--all-declared", "--data", os.path.dirname(data[0]) if data else str(cli.DEFAULT_DATA),
            "--reference", snakemake.params.reference, "--build-config", build_config]
    if snakemake.params.mode == "record":
        out = snakemake.output
        argv += ["--never-fail", "--report", out.report, "--report-csv", out.report_csv,
                 "--record-declared", out.declared]
    return argv + data


def closing_lines(out: str, err: str, status: int) -> str:
    """What the run ends with: the summary's header, its lines not passing, its count line, one hint."""
    if status == 2:
        return "".join(line + "\n" for line in err.splitlines() if line.startswith("aeroservo verify: error:")) \
            + INPUT_HINT + "\n"
    lines = out.splitlines()
    start = next((i for i, line in enumerate(lines) if line.startswith("status  file")), None)
    end = next((i for i, line in enumerate(lines) if _CLOSING.match(line)), None)
    if start is None or end is None:
        return out + err + HINT + "\n"
    failing = [line for line in lines[start + 1:end] if not line.startswith("pass ")]
    return "\n".join([lines[start], *failing, lines[end], HINT]) + "\n"


def report_verdicts(prefix: str) -> bool:
    """Print and remove the verdicts whose paths start with ``prefix`` (stderr); True if there was one.

    The hooks of workflow/rules/verify.smk call it when the run ends, so that the run's output
    ends with them.
    """
    prefix_path = Path(prefix)
    folder = prefix_path.parent
    found = sorted(folder.glob(f"{prefix_path.name}*")) if folder.is_dir() else []
    for path in found:
        print(path.read_text(encoding="utf-8"), end="", file=sys.stderr, flush=True)
        path.unlink()
    return bool(found)


def run(snakemake) -> int:
    """Run the job; return its exit status."""
    with tempfile.TemporaryDirectory() as scratch:
        if snakemake.params.mode == "record":
            build_config = snakemake.output.build_config
        else:
            build_config = str(Path(scratch) / "config.json")  # the configuration of this run
        # the cost model (the start-up estimate's per-call costs) changes no result: kept out of the
        # record, so that a new measurement does not read as a configuration the references were not built with
        record = {k: v for k, v in snakemake.config.items() if k != "cost_model"}
        cli.write_config_record(record, Path(build_config))
        out, err = io.StringIO(), io.StringIO()
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            status = cli.main(arguments(snakemake, build_config))
    log = Path(snakemake.log[0])
    log.parent.mkdir(parents=True, exist_ok=True)
    log.write_text(out.getvalue() + err.getvalue(), encoding="utf-8")
    if snakemake.params.mode == "record":
        return status
    # one stream, as the shell rule's `2>&1` had it; the CLI's own hint is replaced by the one the run ends with
    print(out.getvalue() + "".join(line for line in err.getvalue().splitlines(True)
                                   if not line.startswith("verify: FAILED")), end="", flush=True)
    if status != 0:
        verdict = Path(snakemake.params.verdict)
        verdict.parent.mkdir(parents=True, exist_ok=True)
        verdict.write_text(closing_lines(out.getvalue(), err.getvalue(), status), encoding="utf-8")
    return 0

