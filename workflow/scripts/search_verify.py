"""Adapter of the target ``verify_search``: the rebuilt search summary against its committed reference."""
import sys

import adapter
from verify_references import read_csv_table, verify

log = adapter.start(snakemake)  # noqa: F821 - provided by Snakemake
inp = snakemake.input  # noqa: F821
report = verify.compare_table(snakemake.params.file, read_csv_table(inp.rebuilt), read_csv_table(inp.reference),  # noqa: F821
                              read_csv_table(inp.tolerances))
text = verify.format_report(report)
adapter.write_text(text, snakemake.output[0])  # noqa: F821
print(text, end="", flush=True)
if not verify.report_passed(report):
    log.error("search summary differs from its reference")
    print(f"verify_search: FAILED, see {snakemake.output[0]}", file=sys.stderr)  # noqa: F821
    sys.exit(1)
