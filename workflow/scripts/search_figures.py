"""Adapter: the reconstruction search's figures."""
import pandas as pd

from aeroservo.workflow import adapter
from aeroservo.workflow import search_io
from aeroservo.figures.search_plots import search_claims_plot, search_never_reproduced_plot, search_score_by_dimension_plot

log = adapter.start(snakemake)  # noqa: F821 - provided by Snakemake
config = snakemake.params.config  # noqa: F821
out = snakemake.output  # noqa: F821
dims = search_io.dimensions(config)
candidates = search_io.read_candidates(snakemake.input.candidates, dims)  # noqa: F821
summary = pd.read_csv(snakemake.input.summary, keep_default_na=False, na_values={"value": [""]})  # noqa: F821
top = [item.split(": ")[0] for item in summary.loc[summary["section"] == "top", "item"]]
shown = list(dict.fromkeys(top))
figures = {"search_claims": search_claims_plot(candidates, shown, config["reconstruction_search"]["discrepancy_cap"]),
           "search_score_by_dimension": search_score_by_dimension_plot(candidates, dims),
           "search_never_reproduced": search_never_reproduced_plot(summary)}
for name, fig in figures.items():
    adapter.save_figure(fig, out[f"{name}_png"], out[f"{name}_pdf"])
log.info("figures: %s", list(figures))
