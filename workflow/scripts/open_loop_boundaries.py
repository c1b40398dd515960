"""Adapter: open-loop stability boundaries over a_e (and tail size for the aircraft)."""
import adapter
from aeroservo.products import open_loop_tables

log = adapter.start(snakemake)  # noqa: F821 - provided by Snakemake
p = snakemake.params  # noqa: F821
crossings, summary = open_loop_tables(p.grid, p.airfoil, p.assumptions, aircraft=p.get("aircraft"),
                                      sweep_points=p.sweep_points)
bad = summary[~summary["consistent"]]
if len(bad):
    log.warning("%d cases whose crossings disagree with the unstable-count sweep:\n%s", len(bad), bad)
log.info("%d models, %d crossings", len(summary), len(crossings))
adapter.write_csv(crossings, snakemake.output.crossings)  # noqa: F821
adapter.write_csv(summary, snakemake.output.boundaries)  # noqa: F821
