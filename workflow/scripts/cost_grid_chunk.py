"""Adapter: one chunk of a cost grid's shear-centre rows (Figs. 3, 5)."""
import numpy as np

import adapter
from aeroservo.cases import control_settings, model_from_config
from aeroservo.control import cost_grid

log = adapter.start(snakemake)  # noqa: F821 - provided by Snakemake
p = snakemake.params  # noqa: F821
w = snakemake.wildcards  # noqa: F821
model = model_from_config(p.model, p.airfoil, p.aircraft, p.assumptions, tail_ratio=p.grid.get("tail_ratio"))
a_e = np.array_split(adapter.linspace(p.grid["a_e"]), int(w.n))[int(w.chunk) - 1]
settings = control_settings(p.control, p.assumptions, model)
grid = cost_grid(model, a_e, adapter.linspace(p.grid["U_des"]), settings["Q"], settings["R"], X0=settings["X0"],
                 weighting=settings["weighting"], workers=snakemake.threads)  # noqa: F821
frame = grid.frame()
log.info("chunk %s of %s: %d points; statuses %s", w.chunk, w.n, len(frame), frame["status"].value_counts().to_dict())
adapter.write_csv(frame, snakemake.output[0])  # noqa: F821
