"""Adapter: airfoil closed-loop boundaries vs a_e, the law designed at U_des held fixed (Fig. 6)."""
import adapter
from aeroservo.cases import airfoil_from_config, control_settings
from aeroservo.control import closed_loop_boundaries

log = adapter.start(snakemake)  # noqa: F821 - provided by Snakemake
p = snakemake.params  # noqa: F821
U_des = float(snakemake.wildcards.udes)  # noqa: F821
a_e = adapter.linspace(p.grid["a_e"])
models = [airfoil_from_config(p.airfoil, p.assumptions, a_e=float(x)) for x in a_e]
labels = [{"a_e [-]": float(x)} for x in a_e]
crossings, summary = closed_loop_boundaries(models, labels, U_des, p.grid["U_max"],
                                            **control_settings(p.control, p.assumptions, models[0]))
bad = summary[summary["lqr_status"] != "ok"]
log.info("U_des = %g: %d designs, %d crossings; statuses other than ok:\n%s", U_des, len(summary),
         len(crossings), bad[["a_e [-]", "lqr_status"]].to_string())
adapter.write_csv(crossings, snakemake.output.crossings)  # noqa: F821
adapter.write_csv(summary, snakemake.output.boundaries)  # noqa: F821
