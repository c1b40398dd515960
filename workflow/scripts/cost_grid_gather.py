"""Adapter: gather a cost grid's chunks into one file, with the model's open-loop boundaries."""
import pandas as pd

import adapter
from aeroservo.products import open_loop_summary

log = adapter.start(snakemake)  # noqa: F821 - provided by Snakemake
p = snakemake.params  # noqa: F821
frame = pd.concat([pd.read_csv(path) for path in snakemake.input.chunks], ignore_index=True)  # noqa: F821
failed = frame[frame["status"] != "ok"]
log.info("%d grid points from %d chunks; %d not solved by the fast path or failed: %s", len(frame),
         len(snakemake.input.chunks), len(failed), failed["status"].value_counts().to_dict())  # noqa: F821
adapter.write_csv(frame, snakemake.output.cost)  # noqa: F821
adapter.write_csv(open_loop_summary(p.grid, p.model, p.airfoil, p.aircraft, p.assumptions, sweep_points=p.sweep_points),
                  snakemake.output.boundaries)  # noqa: F821
