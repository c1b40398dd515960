"""Adapter: the candidates one stage of the reconstruction search evaluates."""
from aeroservo.workflow import adapter
from aeroservo.workflow import search_io
from aeroservo.paper.search import stage_candidates

log = adapter.start(snakemake)  # noqa: F821 - provided by Snakemake
config = snakemake.params.config  # noqa: F821
table = stage_candidates(snakemake.wildcards.stage, config, search_io.dimensions(config))  # noqa: F821
log.info("%d candidates", len(table))
adapter.write_csv(table, snakemake.output[0])  # noqa: F821
