"""Adapter: the answer figures, the default beside the best supported candidate (aeroservo.figures.plots.answer_*)."""
import pandas as pd

from aeroservo.workflow import adapter
from aeroservo.paper.supported import answer_labels
from aeroservo.figures.plots import answer_envelope_plot, answer_history_plot, answer_root_locus_plot

log = adapter.start(snakemake)  # noqa: F821 - provided by Snakemake
p = snakemake.params  # noqa: F821
inp = snakemake.input  # noqa: F821
out = snakemake.output  # noqa: F821
supported = pd.read_csv(inp.supported, dtype={"candidate": str}, usecols=["candidate"])
summary = pd.read_csv(inp.summary, keep_default_na=False, na_values={"value": [""]})
labels = answer_labels(summary, supported)
log.info("compared: %s; supported set: %d candidates", labels, len(supported))


def read(fig):
    return pd.read_csv(inp[fig], dtype={"candidate": str})


n = len(supported)
noun = "candidate" if n == 1 else "candidates"
figures = {
    "fig06": answer_envelope_plot(read("fig06"), labels, U_max=p.U_max,
                                  title=rf"Airfoil: stability boundaries, LQR law designed at $\bar U_{{des}}$ = {p.U_des:g}"),
    "fig07": answer_history_plot(read("fig07"), p.parameters["airfoil"], labels,
                                 title=f"Airfoil tailoring: design-cycle history ({n} supported {noun})"),
    "fig10": answer_history_plot(read("fig10"), p.parameters["aircraft"], labels,
                                 title=f"Aircraft tailoring (no tail): design-cycle history ({n} supported {noun})"),
    "fig13": answer_root_locus_plot(read("fig13"), labels, time_scale=p.time_scale,
                                    title=r"Aircraft: closed-loop velocity root loci (eigenvalues of $A(\bar U) + BG$)"),
}
# the paper figures' 150 dpi: at the style's 7 in wide the four are as many pixels as they were at
# 100 dpi and up to 11.8 in (the report page stays under test_report_contents' 5 MB)
for fig, figure in figures.items():
    adapter.save_figure(figure, out[f"{fig}_png"], out[f"{fig}_pdf"])
    log.info("%s: %s, %s", fig, out[f"{fig}_png"], out[f"{fig}_pdf"])
