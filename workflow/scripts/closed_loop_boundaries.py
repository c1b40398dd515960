"""Adapter: airfoil closed-loop boundaries vs a_e, the law designed at U_des held fixed (Fig. 6)."""
import adapter
from aeroservo.products import closed_loop_tables

log = adapter.start(snakemake)  # noqa: F821 - provided by Snakemake
p = snakemake.params  # noqa: F821
U_des = float(snakemake.wildcards.udes)  # noqa: F821
crossings, summary = closed_loop_tables(p.grid, p.airfoil, p.assumptions, p.control, U_des, sweep_points=p.sweep_points)
bad = summary[summary["lqr_status"] != "ok"]
log.info("U_des = %g: %d designs, %d crossings; statuses other than ok:\n%s", U_des, len(summary),
         len(crossings), bad[["a_e [-]", "lqr_status"]].to_string())
adapter.write_csv(crossings, snakemake.output.crossings)  # noqa: F821
adapter.write_csv(summary, snakemake.output.boundaries)  # noqa: F821
