"""Adapter: the candidates one stage of the reconstruction search evaluates."""
import adapter
import search_io
from aeroservo.search import partition, score_candidates, stage_candidates

log = adapter.start(snakemake)  # noqa: F821 - provided by Snakemake
config = snakemake.params.config  # noqa: F821
dims = search_io.dimensions(config)
previous = None
if "claims" in snakemake.input.keys():  # noqa: F821
    values = search_io.read_candidates(snakemake.input.candidates, dims)  # noqa: F821
    claims = search_io.read_claims(snakemake.input.claims)  # noqa: F821
    fit, held = partition(config["reconstruction_search"], list(dict.fromkeys(claims["id"])))
    previous = (values, score_candidates(claims, fit, held, config["reconstruction_search"]["discrepancy_cap"]))
table = stage_candidates(snakemake.wildcards.stage, config, dims, previous)  # noqa: F821
log.info("%d candidates", len(table))
adapter.write_csv(table, snakemake.output[0])  # noqa: F821
