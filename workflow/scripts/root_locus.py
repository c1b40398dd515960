"""Adapter: closed-loop velocity root loci of a tailoring run's initial and final designs (Figs. 9, 13)."""
import pandas as pd

import adapter
from aeroservo.cases import control_settings, final_design, model_from_config
from aeroservo.control import closed_loop_root_locus, design_law

log = adapter.start(snakemake)  # noqa: F821 - provided by Snakemake
p = snakemake.params  # noqa: F821
kind = "aircraft" if "aircraft" in p.keys() else "airfoil"
model = model_from_config(kind, p.airfoil, p.get("aircraft"), p.assumptions, tail_ratio=p.run.get("tail_ratio"))
settings = control_settings(p.control, p.assumptions, model)
history = pd.read_csv(snakemake.input.history)  # noqa: F821
designs = {"initial": dict(p.run["design0"]), "final": final_design(history, list(p.run["design0"]))}
frames = []
for label, design in designs.items():
    designed, law = design_law(model, design, settings["Q"], settings["R"], weighting=settings["weighting"])
    log.info("%s design %s: LQR %s", label, design, law.status)
    if not law.ok:
        log.warning("no usable law for the %s design: %s", label, law.message)
        continue
    frame = closed_loop_root_locus(designed, law.G, adapter.linspace(p.U))
    frame.insert(0, "design", f"{label}: " + ", ".join(f"{k} = {v:.4g}" for k, v in design.items()))
    frames.append(frame)
adapter.write_csv(pd.concat(frames, ignore_index=True), snakemake.output[0])  # noqa: F821
