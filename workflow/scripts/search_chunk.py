"""Adapter: the claims of one chunk of a stage's candidates."""
from aeroservo.workflow import adapter
from aeroservo.workflow import search_io
from aeroservo.paper.search import STAGE_FIDELITY, chunk_rows, evaluate_candidates, resolve_evaluator

log = adapter.start(snakemake)  # noqa: F821 - provided by Snakemake
config = snakemake.params.config  # noqa: F821
w = snakemake.wildcards  # noqa: F821
section = config["reconstruction_search"]
dims = search_io.dimensions(config)
values = search_io.read_candidates(snakemake.input.candidates, dims)  # noqa: F821
rows = values.iloc[chunk_rows(len(values), int(w.i), int(w.n))]
fidelity = STAGE_FIDELITY[w.stage]
claims = evaluate_candidates(config, dims, rows, fidelity, resolve_evaluator(section["evaluator"]),
                             section["grids"])
log.info("chunk %s of %s: %d candidates at %s fidelity; verdicts %s", w.i, w.n, len(rows), fidelity,
         claims["verdict"].value_counts().to_dict())
adapter.write_csv(claims, snakemake.output[0])  # noqa: F821
