"""Adapter: one tailoring run (airfoil: Fig. 7; aircraft: Figs. 10, 11), one row per design cycle."""
import adapter
from aeroservo.cases import model_from_config, tailoring_settings
from aeroservo.tailoring import tailor

log = adapter.start(snakemake)  # noqa: F821 - provided by Snakemake
p = snakemake.params  # noqa: F821
kind = "aircraft" if "aircraft" in p.keys() else "airfoil"
model = model_from_config(kind, p.airfoil, p.get("aircraft"), p.assumptions, tail_ratio=p.run.get("tail_ratio"))
run = tailor(model, p.run["design0"], tailoring_settings(p.run, p.control, p.assumptions, model))
log.info("stopped after %d cycles: %s; final design %s", len(run.history) - 1, run.stop_reason, run.final_design)
history = run.history.copy()
history["stop_reason"] = ""
history.loc[history.index[-1], "stop_reason"] = run.stop_reason
adapter.write_csv(history, snakemake.output[0])  # noqa: F821
