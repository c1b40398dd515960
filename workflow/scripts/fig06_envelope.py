"""Adapter: Fig. 6, the airfoil's open- and closed-loop stability boundaries vs a_e."""
import pandas as pd

import adapter
from aeroservo.plots import envelope_plot

adapter.start(snakemake)  # noqa: F821 - provided by Snakemake
inp = snakemake.input  # noqa: F821
U_des = snakemake.wildcards.udes  # noqa: F821
series = [
    ("open loop", pd.read_csv(inp.open_boundaries), pd.read_csv(inp.open_crossings), "-"),
    (rf"closed loop ($\bar U_{{des}}$ = {U_des})", pd.read_csv(inp.closed_boundaries),
     pd.read_csv(inp.closed_crossings), "--"),
]
fig = envelope_plot(series, U_max=snakemake.params.U_max, exact=pd.read_csv(inp.exact_flutter),  # noqa: F821
                    title=rf"{snakemake.params.title}, LQR law designed at $\bar U_{{des}}$ = {U_des}")  # noqa: F821
adapter.save_figure(fig, snakemake.output.png, snakemake.output.pdf)  # noqa: F821
