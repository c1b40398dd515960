"""Adapter: one tailoring run (airfoil: Fig. 7; aircraft: Figs. 10, 11), one row per design cycle, and
what is plotted from its designs: the closed-loop root loci of the initial and final design (Figs. 9,
13) and, for the aircraft, the poles and zeros of the final structure (Fig. 12).

Those tables are computed from the history as written (read back from its file), so they are the
numbers a job of their own would compute from it.
"""
from aeroservo.workflow import adapter
from aeroservo.pipeline.cases import Grid, ModelCase, grid_values
from aeroservo.pipeline.evaluation import tailoring_history
from aeroservo.pipeline.products import pole_zero_table, root_locus_table
from aeroservo.design.tailoring_history import TailoringHistory

log = adapter.start(snakemake)  # noqa: F821 - provided by Snakemake
p = snakemake.params  # noqa: F821
out = snakemake.output  # noqa: F821
case = ModelCase.from_config(**p.case)
history = tailoring_history(case)
run = TailoringHistory.from_frame(history)
log.info("stopped after %d cycles: %s; final design %s", len(run.cycles) - 1, run.stop_reason, run.final_design)
history = adapter.write_csv_read_back(history, out.history)

loci, laws = root_locus_table(case, grid_values(p.U), history)
for label, law in laws.items():
    log.info("%s design: LQR %s", label, law.status)
    if not law.ok:
        log.warning("no usable law for the %s design: %s", label, law.message)
adapter.write_csv(loci, out.root_locus)

if "poles_zeros" in out.keys():
    poles_zeros = pole_zero_table(case, Grid.from_config(p.grid), history, final_structure=True)
    adapter.write_poles_zeros(log, poles_zeros, out.poles_zeros)
