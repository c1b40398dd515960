"""Adapter: one tailoring run (airfoil: Fig. 7; aircraft: Figs. 10, 11), one row per design cycle."""
import adapter
from aeroservo.evaluation import tailoring_history

log = adapter.start(snakemake)  # noqa: F821 - provided by Snakemake
p = snakemake.params  # noqa: F821
history = tailoring_history(p.run, p.airfoil, p.assumptions, p.control, aircraft=p.get("aircraft"))
log.info("stopped after %d cycles: %s; final design %s", len(history) - 1, history["stop_reason"].iloc[-1],
         history.iloc[-1][list(p.run["design0"])].to_dict())
adapter.write_csv(history, snakemake.output[0])  # noqa: F821
