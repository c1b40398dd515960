"""Adapter: open-loop poles and channel zeros against airspeed (Figs. 4, 8, 12)."""
import pandas as pd

from aeroservo.workflow import adapter
from aeroservo.pipeline.cases import Grid, ModelCase
from aeroservo.pipeline.products import pole_zero_table

log = adapter.start(snakemake)  # noqa: F821 - provided by Snakemake
p = snakemake.params  # noqa: F821
history = pd.read_csv(snakemake.input.history) if "history" in snakemake.input.keys() else None  # noqa: F821
frame = pole_zero_table(ModelCase.from_config(**p.case), Grid.from_config(p.grid), history)
adapter.write_poles_zeros(log, frame, snakemake.output[0])  # noqa: F821
