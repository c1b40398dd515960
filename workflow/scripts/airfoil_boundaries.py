"""Adapter: the airfoil's Fig. 6 tables (rule ``airfoil_boundaries_<study>``): open-loop boundaries vs
a_e, the exact-Theodorsen flutter speed beside them, and the closed-loop boundaries with the law
designed at each U_des held fixed.

The exact flutter table is computed from the open-loop boundaries as written (read back from their
file), so its numbers are those a job of its own would compute from them.
"""
import pandas as pd

from aeroservo.workflow import adapter
from aeroservo.pipeline.cases import Grid, ModelCase
from aeroservo.physics.flutter import exact_flutter_table
from aeroservo.pipeline.products import closed_loop_tables, open_loop_tables

log = adapter.start(snakemake)  # noqa: F821 - provided by Snakemake
p = snakemake.params  # noqa: F821
out = snakemake.output  # noqa: F821

case = ModelCase.from_config(**p.case)
open_grid, closed_grid = Grid.from_config(p.open_grid), Grid.from_config(p.closed_grid)
crossings, summary = open_loop_tables(case, open_grid)
adapter.write_boundaries(log, crossings, summary, out.open_crossings, out.open_boundaries, what="open loop: ")

jones = pd.read_csv(out.open_boundaries)
table = exact_flutter_table(case.model, jones, open_grid.U_max)
log.info("exact flutter: %d a_e values; status counts %s; max |difference| %.6g", len(table),
         table["status"].value_counts().to_dict(), table["difference [-]"].abs().max())
adapter.write_csv(table, out.exact_flutter)

# `closed` holds (crossings, boundaries) per design speed, in the order of U_des
if len(out.closed) != 2 * len(p.U_des):
    raise ValueError(f"{len(p.U_des)} design speeds for {len(out.closed)} closed-loop files")
for U_des, crossings_path, boundaries_path in zip(p.U_des, out.closed[0::2], out.closed[1::2]):
    crossings, summary = closed_loop_tables(case, closed_grid, U_des)
    bad = summary[summary["lqr_status"] != "ok"]
    log.info("closed loop, U_des = %g: %d designs, %d crossings; statuses other than ok:\n%s", U_des, len(summary),
             len(crossings), bad[["a_e [-]", "lqr_status"]].to_string())
    adapter.write_csv(crossings, crossings_path)
    adapter.write_csv(summary, boundaries_path)
