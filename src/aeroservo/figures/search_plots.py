"""Figures of the reconstruction search: its tables in, a matplotlib Figure out (no files).

Column names are those of ``results/search/candidates.csv`` and ``summary.csv``
(:func:`aeroservo.paper.search.search_outputs`).
"""
from __future__ import annotations

import textwrap
from collections.abc import Sequence

import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from .plots import in_notation, math_text
from .style import ID_FONT, figure_size, ink_on, legend_below

__all__ = ["search_claims_plot", "search_score_by_dimension_plot", "search_never_reproduced_plot"]

_VERDICT_MARK = {"reproduced": "R", "qualitatively": "Q", "not": "N", "pending": "P"}
_STAGE_STYLE = {"full": ("tab:blue", 6), "second_seed": ("tab:orange", 6)}


def _claim_ids(candidates: pd.DataFrame) -> list[str]:
    return [c[: -len(": verdict")] for c in candidates.columns if c.endswith(": verdict")]


@in_notation
def search_claims_plot(candidates: pd.DataFrame, shown: Sequence[str], cap: float = 2.0) -> Figure:
    """Claims x candidates: each claim's discrepancy [-] (colour) and verdict (letter).

    Parameters
    ----------
    candidates : DataFrame
        ``candidates.csv``; its full-fidelity rows (every stage's) are drawn.
    shown : sequence of str
        Candidate ids, in column order (e.g. the best few and ``default``).
    cap : float
        Top of the colour scale (the score's discrepancy cap) [-].
    """
    full = candidates[candidates["fidelity"] == "full"].drop_duplicates("candidate").set_index("candidate")
    ids = _claim_ids(candidates)
    disc = np.array([[full.at[c, f"{i}: discrepancy [-]"] for c in shown] for i in ids], dtype=float)
    fig = Figure(figsize=figure_size("column" if len(shown) <= 6 else "page", 1.2 + 0.15 * len(ids)),
                 layout="constrained")
    ax = fig.add_subplot()
    image = ax.imshow(np.nan_to_num(disc, nan=cap), cmap="RdYlGn_r", vmin=0, vmax=cap, aspect="auto")
    for row, claim in enumerate(ids):
        for col, cand in enumerate(shown):
            ax.text(col, row, _VERDICT_MARK.get(full.at[cand, f"{claim}: verdict"], "?"), ha="center", va="center",
                    color=ink_on(image.cmap(image.norm(np.nan_to_num(disc[row, col], nan=cap)))),
                    fontsize="small")
    # tick labels are made at draw time, after the notation decorator: in notation here
    ax.set_xticks(range(len(shown)), [math_text(s) for s in shown], rotation=45, ha="right")
    ax.set_yticks(range(len(ids)), ids, fontfamily=ID_FONT)
    fig.colorbar(image, ax=ax, label="discrepancy [-]")
    fig.suptitle("Claims of the best candidates (full fidelity)\nR reproduced, Q qualitatively, N not, P pending")
    return fig


@in_notation
def search_score_by_dimension_plot(candidates: pd.DataFrame, dimensions: Sequence) -> Figure:
    """Score [-] (scored claims) against each dimension's value, one panel per dimension, by stage.

    Parameters
    ----------
    candidates : DataFrame
        ``candidates.csv``.
    dimensions : sequence of aeroservo.paper.search.Dimension
        Numeric ones are drawn on their scale, discrete ones by choice index.
    """
    ncols = 4
    nrows = int(np.ceil(len(dimensions) / ncols))
    fig = Figure(figsize=figure_size("page", 1.7 * nrows + 0.2), layout="constrained")
    for k, d in enumerate(dimensions):
        ax = fig.add_subplot(nrows, ncols, k + 1)
        for stage, (colour, size) in _STAGE_STYLE.items():
            rows = candidates[(candidates["stage"] == stage) & (candidates["candidate"] != "default")]
            x = rows[d.name].astype(float) if d.numeric else rows[d.name].map(
                lambda text: [_canon(c) for c in d.choices].index(text) if text in [_canon(c) for c in d.choices]
                else np.nan)
            ax.scatter(x, rows["score [-]"], s=size, c=colour, label=stage, linewidths=0)
        if d.numeric and d.scale == "log":
            ax.set_xscale("log")
        if not d.numeric:
            choices = [math_text(_short(_canon(c).replace('"', ""), 12)) for c in d.choices]
            ax.set_xticks(range(len(d.choices)), choices, rotation=30, ha="right")
        ax.set_title(d.name, fontsize="small")  # a key name: it cannot wrap
        if k % ncols == 0:
            ax.set_ylabel("score [-]")
    legend_below(fig, [fig.axes[0].get_legend_handles_labels()], ncols=2)
    return fig


def _canon(value) -> str:
    from ..paper.search import encode
    return encode(value)


def _short(text, most: int) -> str:
    """``text`` cut to at most ``most`` characters, the cut marked with an ellipsis."""
    text = str(text)
    return text if len(text) <= most else text[:most - 1] + "…"


@in_notation
def search_never_reproduced_plot(summary: pd.DataFrame) -> Figure:
    """The claims no candidate reproduces: the least discrepancy [-] reached, with the closest candidate.

    Parameters
    ----------
    summary : DataFrame
        ``summary.csv`` (:func:`aeroservo.paper.search.search_summary`); its ``never_reproduced`` rows
        are drawn.
    """
    rows = summary[summary["section"] == "never_reproduced"]
    fig = Figure(figsize=figure_size("page", 0.9 + 0.22 * max(len(rows), 1)), layout="constrained")
    ax = fig.add_subplot()
    if len(rows) == 0:
        ax.text(0.5, 0.5, "every claim is reproduced by some candidate", ha="center", va="center")
        ax.set_axis_off()
        return fig
    y = np.arange(len(rows))
    ax.barh(y, rows["value"].fillna(0), color="tab:red")
    for k, detail in enumerate(rows["detail"]):  # beside the axes (x in axes units), where the layout makes room
        ax.text(1.02, k, textwrap.fill(_short(detail, 120), 60), transform=ax.get_yaxis_transform(), va="center",
                fontsize="x-small")
    ax.set_yticks(y, rows["item"], fontfamily=ID_FONT)
    ax.invert_yaxis()
    ax.set_xlabel("least discrepancy reached by any candidate [-]")
    ax.set_title("Claims no candidate reproduces")
    return fig
