"""Adapter: every figure of one study but Fig. 1, drawn in this one process (rule ``figures_<study>``).

``snakemake.params.figures`` maps each figure to its drawing function below (FIGURES_DRAWN in
workflow/rules/figures.smk), its data files, its params and its PNG/PDF paths; each drawing
function reads the data and calls one plotting function of ``aeroservo.figures.plots``.
"""
import pandas as pd

from aeroservo.workflow import adapter
from aeroservo.figures.plots import (boundaries_plot, cost_contour_plot, envelope_plot, pole_zero_plot, root_locus_plot,
                             sensitivity_history_plot, tailoring_history_plot)
from aeroservo.design.tailoring_history import TailoringHistory


def open_loop_aircraft(data, p):
    """Fig. 2: the aircraft's open-loop divergence and flutter boundaries, one curve per tail size."""
    return boundaries_plot(pd.read_csv(data["boundaries"]), pd.read_csv(data["crossings"]), group="tail_ratio [-]",
                           group_label="$b_t/b$", U_max=p["U_max"], title=p["title"])


def envelope(data, p):
    """Fig. 6: the airfoil's open- and closed-loop stability boundaries vs a_e at one design speed."""
    series = [
        ("open loop", pd.read_csv(data["open_boundaries"]), pd.read_csv(data["open_crossings"]), "-"),
        (rf"closed loop ($\bar U_{{des}}$ = {p['udes']})", pd.read_csv(data["closed_boundaries"]),
         pd.read_csv(data["closed_crossings"]), "--"),
    ]
    return envelope_plot(series, U_max=p["U_max"], exact=pd.read_csv(data["exact_flutter"]),
                         title=rf"{p['title']}, LQR law designed at $\bar U_{{des}}$ = {p['udes']}")


def cost_contours(data, p):
    """Figs. 3, 5: LQR cost contours with the open-loop boundaries on top."""
    return cost_contour_plot(pd.read_csv(data["cost"]), pd.read_csv(data["boundaries"]), title=p["title"])


def pole_zero(data, p):
    """Figs. 4, 8, 12: pole-zero migrations with airspeed."""
    return pole_zero_plot(pd.read_csv(data["data"]), panels=p["panels"], time_scale=p["time_scale"], title=p["title"])


def root_locus(data, p):
    """Figs. 9, 13: closed-loop velocity root loci, initial and final design."""
    return root_locus_plot(pd.read_csv(data["data"]), panels="design", time_scale=p["time_scale"], title=p["title"])


def tailoring_history(data, p):
    """Figs. 7, 10: design-cycle history of a tailoring run."""
    history = TailoringHistory.from_frame(pd.read_csv(data["history"]))
    return tailoring_history_plot(history, p["parameters"], title=p["title"])


def sensitivity_history(data, p):
    """Fig. 11: optimal sensitivities of the stability indices per design cycle."""
    history = TailoringHistory.from_frame(pd.read_csv(data["history"]))
    return sensitivity_history_plot(history, p["parameter"], title=p["title"])


DRAWERS = {f.__name__: f for f in (open_loop_aircraft, envelope, cost_contours, pole_zero, root_locus,
                                   tailoring_history, sensitivity_history)}

log = adapter.start(snakemake)  # noqa: F821 - provided by Snakemake
outputs = set(snakemake.output)  # noqa: F821
for name, job in snakemake.params.figures.items():  # noqa: F821
    if not {job["png"], job["pdf"]} <= outputs:
        raise ValueError(f"{name}: {job['png']}, {job['pdf']} are not outputs of rule {snakemake.rule}")  # noqa: F821
    adapter.save_figure(DRAWERS[job["draw"]](job["data"], job["params"]), job["png"], job["pdf"])
    log.info("%s: %s(%s) -> %s, %s", name, job["draw"], job["data"], job["png"], job["pdf"])
# a figure that is another's file (Fig. 6 proper is the first design speed's), copied byte for byte
for name, source in snakemake.params.copies.items():  # noqa: F821
    for ext in ("png", "pdf"):
        target = next(path for path in outputs if path.endswith(f"/figures/{name}.{ext}"))
        adapter.copy_file(snakemake.params.figures[source][ext], target)  # noqa: F821
    log.info("%s: copy of %s", name, source)
