"""Adapter: a cost grid (Figs. 3, 5), gathered from its chunks or, with no chunks (``chunks: 1``),
solved here, with the model's open-loop boundaries."""
import pandas as pd

from aeroservo.workflow import adapter
from aeroservo.pipeline.cases import Grid, ModelCase
from aeroservo.pipeline.products import cost_grid_table, open_loop_summary

log = adapter.start(snakemake)  # noqa: F821 - provided by Snakemake
p = snakemake.params  # noqa: F821
chunks = snakemake.input.chunks  # noqa: F821
case, grid = ModelCase.from_config(**p.case), Grid.from_config(p.grid)
if chunks:
    frame = pd.concat([pd.read_csv(path) for path in chunks], ignore_index=True)
else:
    frame = cost_grid_table(case, grid, workers=snakemake.threads)  # noqa: F821
failed = frame[frame["status"] != "ok"]
log.info("%d grid points from %d chunks; %d not solved by the fast path or failed: %s", len(frame),
         max(len(chunks), 1), len(failed), failed["status"].value_counts().to_dict())
adapter.write_csv(frame, snakemake.output.cost)  # noqa: F821
adapter.write_csv(open_loop_summary(case, grid), snakemake.output.boundaries)  # noqa: F821
