"""Adapter: open-loop stability boundaries over a_e (and tail size for the aircraft)."""
from aeroservo.workflow import adapter
from aeroservo.pipeline.cases import Grid, ModelCase
from aeroservo.pipeline.products import open_loop_tables

log = adapter.start(snakemake)  # noqa: F821 - provided by Snakemake
p = snakemake.params  # noqa: F821
crossings, summary = open_loop_tables(ModelCase.from_config(**p.case), Grid.from_config(p.grid))
adapter.write_boundaries(log, crossings, summary, snakemake.output.crossings, snakemake.output.boundaries)  # noqa: F821
