"""Adapter: gather the assumption variants into one table with the change from the baseline, and draw
the sweep's figure from the table as written (how far each assumption moves each key result)."""
import pandas as pd

from aeroservo.workflow import adapter
from aeroservo.figures.plots import assumption_sweep_plot
from aeroservo.pipeline.sweeps import sweep_table

adapter.start(snakemake)  # noqa: F821 - provided by Snakemake
out = snakemake.output  # noqa: F821
frames = [pd.read_csv(path, dtype={"assumption_value": str}, keep_default_na=False, na_values=[""])
          for path in snakemake.input.variants]  # noqa: F821
results = [(f["assumption"].iloc[0], f["assumption_value"].iloc[0], f[["metric", "value"]]) for f in frames]
table = adapter.write_csv_read_back(sweep_table(results), out.table, dtype={"value": str}, keep_default_na=False,
                                    na_values=[""])
fig = assumption_sweep_plot(table, title="What the paper did not state: how each assumption moves the key results")
adapter.save_figure(fig, out.png, out.pdf)
