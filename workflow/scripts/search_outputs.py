"""Adapter: the search's candidates.csv and summary.csv."""
from aeroservo.workflow import adapter
from aeroservo.workflow import search_io
from aeroservo.paper.search import STAGES, search_outputs

log = adapter.start(snakemake)  # noqa: F821 - provided by Snakemake
config = snakemake.params.config  # noqa: F821
inp = snakemake.input  # noqa: F821
dims = search_io.dimensions(config)
stages = {stage: (search_io.read_candidates(values, dims), search_io.read_claims(claims))
          for stage, values, claims in zip(STAGES, inp.candidates, inp.claims)}
out = search_outputs(dims, config["reconstruction_search"], stages)
verdict = out["summary"][out["summary"]["section"] == "verdict"]
log.info("verdict:\n%s", verdict.to_string())
adapter.write_csv(out["candidates"], snakemake.output.candidates)  # noqa: F821
adapter.write_csv(out["summary"], snakemake.output.summary)  # noqa: F821
