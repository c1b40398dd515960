"""Adapter of the target ``verify_search``: the rebuilt search summary against its committed reference,
compared as it is on disk now (the same comparison and tolerance table as ``aeroservo verify``)."""
import sys
from pathlib import Path

import adapter
from aeroservo import verify
from aeroservo.cli import format_report, read_table, read_tolerances

log = adapter.start(snakemake)  # noqa: F821 - provided by Snakemake
inp = snakemake.input  # noqa: F821
report = verify.compare_table(snakemake.params.file, read_table(Path(inp.rebuilt)),  # noqa: F821
                              read_table(Path(inp.reference)), read_tolerances(Path(inp.tolerances)))
text = format_report(report)
log.info("\n%s", text)
print(text, end="", flush=True)
if not verify.report_passed(report):
    print("verify_search: FAILED: results/search/summary.csv differs from its reference", file=sys.stderr)
    sys.exit(1)
