"""Adapter: one chunk of a cost grid's shear-centre rows (Figs. 3, 5)."""
import numpy as np

from aeroservo.workflow import adapter
from aeroservo.pipeline.cases import Grid, ModelCase
from aeroservo.pipeline.products import cost_grid_table

log = adapter.start(snakemake)  # noqa: F821 - provided by Snakemake
p = snakemake.params  # noqa: F821
w = snakemake.wildcards  # noqa: F821
rows = np.array_split(np.arange(p.grid["a_e"]["num"]), int(w.n))[int(w.chunk) - 1]
frame = cost_grid_table(ModelCase.from_config(**p.case), Grid.from_config(p.grid), rows=rows,
                        workers=snakemake.threads)  # noqa: F821
log.info("chunk %s of %s: %d points; statuses %s", w.chunk, w.n, len(frame), frame["status"].value_counts().to_dict())
adapter.write_csv(frame, snakemake.output[0])  # noqa: F821
