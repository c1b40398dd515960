"""The project's one figure style: ``aeroservo.mplstyle`` and the journal's figure widths.

Every plotting function of the package is decorated with :func:`styled`: it builds its figure
inside the style (shipped in the package, :data:`STYLE`), makes each axis' first ticks there too
(the ticks a later draw adds copy them). A figure is then the same wherever it is saved, whatever
the caller's own ``rcParams``.
"""
from __future__ import annotations

import functools
import importlib.resources

import matplotlib.style
from matplotlib.figure import Figure

__all__ = ["STYLE", "WIDTHS", "figure_size", "styled", "legend_below"]

#: The style file, inside the installed package.
STYLE = importlib.resources.files(__package__) / "aeroservo.mplstyle"

#: Figure widths [in] of J. Aircraft (AIAA): one column, and the full page (two columns).
WIDTHS = {"column": 3.5, "page": 7.0}

def figure_size(width: str, height: float) -> tuple[float, float]:
    """``(width, height)`` in inches for a named journal width.

    Parameters
    ----------
    width : {"column", "page"}
        A key of :data:`WIDTHS`.
    height : float
        Figure height [in].

    Returns
    -------
    tuple of float
        A ``figsize``.
    """
    return WIDTHS[width], float(height)


def legend_below(fig: Figure, entries, ncols: int) -> None:
    """One legend beneath the panels, where it covers no data (constrained layout makes room).

    Parameters
    ----------
    fig : Figure
        A figure with ``layout="constrained"``.
    entries : iterable of (handles, labels)
        One pair per axes (e.g. ``ax.get_legend_handles_labels()``), merged by label.
    ncols : int
        Most legend columns.
    """
    merged = {}
    for handles, labels in entries:
        for handle, label in zip(handles, labels):
            merged.setdefault(label, handle)
    if merged:
        fig.legend(list(merged.values()), list(merged), loc="outside lower center", ncols=min(ncols, len(merged)))


def styled(plot):
    """Decorate a plotting function: its figure built in :data:`STYLE`, titles fitted, drawn once.

    Parameters
    ----------
    plot : callable
        Returns a :class:`~matplotlib.figure.Figure`.

    Returns
    -------
    callable
        The same function, drawing in the project's style.
    """
    @functools.wraps(plot)
    def wrapper(*args, **kwargs):
        with importlib.resources.as_file(STYLE) as path, matplotlib.style.context(path):
            fig = plot(*args, **kwargs)
            for ax in fig.axes:  # ticks are made lazily: the first here, in the style
                for axis in (ax.xaxis, ax.yaxis):
                    axis.get_major_ticks(1), axis.get_minor_ticks(1)
        return fig
    return wrapper
