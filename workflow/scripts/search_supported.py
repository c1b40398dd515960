"""Adapter: the search's supported set, supported.csv (aeroservo.paper.supported.supported_set)."""
import pandas as pd

from aeroservo.workflow import adapter
from aeroservo.workflow import search_io
from aeroservo.paper.supported import check_against_summary, supported_set

log = adapter.start(snakemake)  # noqa: F821 - provided by Snakemake
config = snakemake.params.config  # noqa: F821
inp = snakemake.input  # noqa: F821
dims = search_io.dimensions(config)
validation = config["reconstruction_search"]["validation"]
candidates = search_io.read_candidates(inp.candidates, dims)
summary = pd.read_csv(inp.summary, keep_default_na=False, na_values={"value": [""]})
table = supported_set(candidates, [d.name for d in dims], validation["tie_tolerance"], validation["supported_max"])
check_against_summary(table, summary)
log.info("%d supported candidates (within %g of the best score, at most %d): %s", len(table),
         validation["tie_tolerance"], validation["supported_max"], list(table["candidate"]))
adapter.write_csv(table, snakemake.output[0])  # noqa: F821
