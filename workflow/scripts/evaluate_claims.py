"""Adapter: the paper's claims (paper/claims.csv) with the project's values and verdicts (aeroservo.paper.claims)
beside what was recorded when each gap was explained (paper/claims_recorded.csv)."""
import pandas as pd

from aeroservo.workflow import adapter
from aeroservo.paper.claims import evaluate_claims

log = adapter.start(snakemake)  # noqa: F821 - provided by Snakemake
inp = snakemake.input  # noqa: F821
table = pd.read_csv(inp.table, dtype=str, keep_default_na=False)
recorded = pd.read_csv(inp.recorded, dtype=str, keep_default_na=False)
# only the declared inputs, by table id: a stale file from an earlier run must not turn a pending
# claim into a verdict
data = {table: pd.read_csv(path, float_precision="round_trip")
        for table, path in snakemake.params.tables.items()}  # noqa: F821
result = evaluate_claims(table, data, snakemake.params.context, recorded)  # noqa: F821
log.info("verdicts: %s", result["verdict"].value_counts().to_dict())
changed = result[result["verdict_changed"]]
if len(changed):
    log.warning("verdicts differing from the recorded ones (revisit paper/claims_recorded.csv):\n%s",
                changed[["id", "recorded_verdict", "verdict", "project_value"]].to_string())
adapter.write_csv(result, snakemake.output[0])  # noqa: F821
