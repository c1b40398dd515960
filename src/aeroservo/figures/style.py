"""The project's one figure style: ``aeroservo.mplstyle`` and the journal's figure widths.

Every plotting function of the package is decorated with :func:`styled`: it builds its figure
inside the style (shipped in the package, :data:`STYLE`), makes each axis' first ticks there too
(the ticks a later draw adds copy them) and fits the titles to their width. A figure is then the
same wherever it is saved, whatever the caller's own ``rcParams``.
"""
from __future__ import annotations

import functools
import importlib.resources
import re

import matplotlib.style
from matplotlib.figure import Figure

__all__ = ["STYLE", "WIDTHS", "ID_FONT", "SAVE_RC", "figure_size", "styled", "fit_titles", "legend_below", "ink_on"]

#: The style file, inside the installed package.
STYLE = importlib.resources.files(__package__) / "aeroservo.mplstyle"

#: The font family of identifiers a reader looks up as typed (claim ids): shown literally, never
#: in notation, so "fig07_final_a_e" reads as it does in ``results/claims.csv``.
ID_FONT = "monospace"

#: The settings read only when a figure is saved (so not in :data:`STYLE`, which a figure is drawn
#: in): fonts embedded in the PDF as TrueType (Type 42), which journals ask for, not Type 3.
SAVE_RC = {"pdf.fonttype": 42}

#: Figure widths [in] of J. Aircraft (AIAA): one column, and the full page (two columns).
WIDTHS = {"column": 3.5, "page": 7.0}

# a word of a title: a run of characters without spaces, a math span ($...$) counting as one; an
# assignment ("$a_e$ = -0.4") is one word, so a line never ends at its "="
_WORD = re.compile(r"(?:\$[^$]*\$|[^\s$])+(?: = (?:\$[^$]*\$|[^\s$])+)*")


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


def ink_on(rgba) -> str:
    """Black or white, whichever contrasts more with a background of colour ``rgba``.

    Parameters
    ----------
    rgba : sequence of float
        The background's sRGB colour [-] (each channel 0 to 1), e.g. a colour map's colour of a cell.

    Returns
    -------
    str
        ``"black"`` above the WCAG relative luminance 0.179 (equal contrast either way), else ``"white"``.
    """
    linear = [c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4 for c in rgba[:3]]
    return "black" if 0.2126 * linear[0] + 0.7152 * linear[1] + 0.0722 * linear[2] > 0.179 else "white"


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
            fit_titles(fig)
        return fig
    return wrapper


def _wrap(text, width: float) -> None:
    """Break ``text``'s lines at spaces (never inside ``$...$``) so each is at most ``width`` pixels wide."""
    lines = []
    for paragraph in text.get_text().split("\n"):
        line = ""
        for word in _WORD.findall(paragraph):
            trial = f"{line} {word}" if line else word
            text.set_text(trial)
            if line and text.get_window_extent().width > width:
                lines.append(line)
                trial = word
            line = trial
        lines.append(line)
    text.set_text("\n".join(lines))


def fit_titles(fig: Figure) -> None:
    """Wrap every axes title wider than its axes, and every figure text wider than the figure.

    Parameters
    ----------
    fig : Figure
        Not drawn: an axes' width is its width before the layout (the subplot parameters'),
        which a constrained layout mostly widens (so a title may wrap sooner than it must).
    """
    limits = [(ax.title, ax.get_position().width * fig.bbox.width) for ax in fig.axes if ax.get_visible()]
    limits += [(t, 0.96 * fig.bbox.width) for t in fig.texts]
    for text, width in limits:
        if text.get_text() and text.get_window_extent().width > width:
            _wrap(text, width)
