"""Adapter of the target ``verify_search``: the rebuilt search summary and supported set against their
committed references, compared as they are on disk now (the same comparison and tolerance table as
``aeroservo verify``)."""
import sys
from pathlib import Path

from aeroservo.workflow import adapter
from aeroservo.tools import verify
from aeroservo.tools.cli import format_report, read_table, read_tolerances

log = adapter.start(snakemake)  # noqa: F821 - provided by Snakemake
inp = snakemake.input  # noqa: F821
tolerances = read_tolerances(Path(inp.tolerances))
failed = []
for name, rebuilt, reference in zip(snakemake.params.files, inp.rebuilt, inp.reference):  # noqa: F821
    report = verify.compare_table(name, read_table(Path(rebuilt)), read_table(Path(reference)), tolerances)
    text = format_report(report)
    log.info("\n%s", text)
    print(text, end="", flush=True)
    if not verify.report_passed(report):
        failed.append(f"{rebuilt} differs from its reference {reference}")
if failed:
    print("verify_search: FAILED: " + "; ".join(failed), file=sys.stderr)
    sys.exit(1)
