"""Figures: data (DataFrames) in, a matplotlib Figure out. Only the adapters save files.

Column names follow the pipeline's data files (units in brackets), so a user can plot a
rebuilt CSV directly: ``boundaries_plot(pandas.read_csv("results/data/fig02_boundaries.csv"), ...)``.
"""
from __future__ import annotations

import functools
import re
import textwrap

import numpy as np
import pandas as pd
from matplotlib.figure import Figure
from matplotlib.patheffects import withStroke
from matplotlib.ticker import MaxNLocator

from ..linalg.lqr_status import is_usable_lqr_status
from .style import figure_size, ink_on, legend_below, styled
from ..design.tailoring_history import TailoringHistory

__all__ = ["SYMBOLS", "math_text", "in_notation", "boundaries_plot", "envelope_plot", "cost_contour_plot",
           "pole_zero_plot",
           "root_locus_plot",
           "tailoring_history_plot", "sensitivity_history_plot", "assumption_sweep_plot", "answer_envelope_plot",
           "answer_history_plot", "answer_root_locus_plot"]

#: The mathematical notation of every identifier a figure may show: the one definition of each symbol.
SYMBOLS = {"a_e": r"$a_e$", "x_bar": r"$\bar x$", "U_des": r"$\bar U_{des}$", "Q_theta": r"$Q_\theta$",
           "F_s": r"$F_s$", "b_t/b": r"$b_t/b$", "omega_h": r"$\omega_h$", "tail_ratio": r"$b_t/b$",
           "x_beta": r"$x_\beta$"}
# an identifier, also as the last part of a name (aircraft_move_Q_theta), with an optional derivative
# ``d`` (dF_s/dQ_theta) and a speed index (F_s2)
_IDENTIFIER = re.compile(r"(?<![A-Za-z0-9\\{])(d?)("
                         + "|".join(re.escape(k) for k in sorted(SYMBOLS, key=len, reverse=True)) + r")(\d*)(?!\w)")


def math_text(text: str) -> str:
    """``text`` with every raw identifier of :data:`SYMBOLS` outside ``$...$`` in its notation.

    ``F_s2`` (an index with its speed) becomes ``$F_{s2}$``, a derivative ``dF_s`` becomes
    ``$\\partial F_s$``; text already between dollars is kept.

    Parameters
    ----------
    text : str
        A figure's title, label or legend entry (anything else is converted with ``str``).

    Returns
    -------
    str
        The text in mathematical notation, for matplotlib's mathtext.
    """
    def symbol(m):
        math = SYMBOLS[m.group(2)]
        math = math if not m.group(3) else math[:-2] + "{" + math[-2] + m.group(3) + "}$"
        return math if not m.group(1) else r"$\partial " + math[1:]
    parts = str(text).split("$")
    parts[::2] = [_IDENTIFIER.sub(symbol, part) for part in parts[::2]]
    return "$".join(parts)


def in_notation(plot):
    """Decorate a plot function: every text of its figure in :func:`math_text`, in the project's style.

    Titles, labels, legends and annotations are rewritten once the figure is built; tick labels are
    made at draw time, so a plot function writes its own in :func:`math_text`. The figure is built
    in :func:`aeroservo.figures.style.styled`, which then fits the titles to their width.

    Parameters
    ----------
    plot : callable
        Returns a :class:`~matplotlib.figure.Figure`.

    Returns
    -------
    callable
        The decorated plot function.
    """
    @functools.wraps(plot)
    def wrapper(*args, **kwargs):
        fig = plot(*args, **kwargs)
        for text in fig.findobj(lambda a: hasattr(a, "get_text") and hasattr(a, "set_text")):
            if text.get_text():
                text.set_text(math_text(text.get_text()))
        return fig
    return styled(wrapper)


#: Tick and level spacings: 1, 2, 2.5 or 5 times a power of ten.
_ROUND_STEPS = (1, 2, 2.5, 5, 10)

_KIND_COLUMN = {"divergence": "U_divergence [-]", "flutter": "U_flutter [-]"}
_KIND_COLOUR = {"divergence": "tab:red", "flutter": "tab:blue"}


def _finite(values):
    values = np.asarray(values, dtype=float)
    return np.where(np.isfinite(values), values, np.nan)


def _drawn(label: str, values) -> str | None:
    """``label`` if ``values`` has a finite point to draw, else None: no legend entry without its curve."""
    return label if np.isfinite(np.asarray(values, dtype=float)).any() else None


def _mark_other_crossings(ax, crossings, summary, x, first_column, colour):
    """Crossings other than the first onset already drawn as the line: onset filled, recovery open."""
    first = dict(zip(summary[x], summary[first_column]))
    is_first = [(d == "onset") and np.isclose(u, first.get(v, np.nan), rtol=1e-12, atol=0)
                for v, u, d in zip(crossings[x], crossings["U [-]"], crossings["direction"])]
    rest = crossings[~np.asarray(is_first, dtype=bool)]
    if len(rest):
        ax.scatter(rest[x], rest["U [-]"], s=10, edgecolors=colour, linewidths=0.7, zorder=3, gid="crossings",
                   facecolors=np.where(rest["direction"] == "onset", colour, "none"))


def _marker_entries(ax):
    """The axes' legend entries, then entries explaining its crossing markers: ``(handles, labels)``."""
    from matplotlib.lines import Line2D
    handles, labels = ax.get_legend_handles_labels()
    alphas = [c.get_facecolors()[:, 3] for c in ax.collections if c.get_gid() == "crossings"]
    if any((a > 0).any() for a in alphas):
        handles.append(Line2D([], [], ls="", marker="o", color="grey", ms=4))
        labels.append("further onset")
    if any((a == 0).any() for a in alphas):
        handles.append(Line2D([], [], ls="", marker="o", mfc="none", color="grey", ms=4))
        labels.append("recovery (mode restabilises)")
    return handles, labels


@in_notation
def boundaries_plot(summary: pd.DataFrame, crossings: pd.DataFrame | None = None, *, x: str = "a_e [-]",
                    group: str | None = None, group_label: str | None = None, kinds=("divergence", "flutter"),
                    U_max: float | None = None, title: str | None = None) -> Figure:
    """One panel per instability kind: first-onset speed against ``x``, one curve per group.

    Parameters
    ----------
    summary : DataFrame
        One row per model with ``x``, ``group`` and ``U_divergence [-]``/``U_flutter [-]``
        (inf when the instability does not occur below ``U_max``).
    crossings : DataFrame, optional
        Every crossing (``U [-]``, ``kind``, ``direction``), drawn as markers.
    x, group : str
        Columns for the abscissa and for the curve family (e.g. ``tail_ratio [-]``).
    group_label : str, optional
        How the legend names the group (default: the column name).
    kinds : sequence of str
        Instability kinds, one panel each.
    U_max : float, optional
        Upper end of the airspeed range [-]: the upper limit of the speed axis.
    title : str, optional
        Figure title.

    Notes
    -----
    Lines join the first onsets; every other crossing is a marker (onset filled, recovery
    open), so humps and recoveries stay visible.
    """
    fig = Figure(figsize=figure_size("page", 3.3), layout="constrained")
    axes = fig.subplots(1, len(kinds), squeeze=False)[0]
    groups = [None] if group is None else sorted(summary[group].unique())
    colours = [f"C{i}" for i in range(len(groups))]
    for ax, kind, letter in zip(axes, kinds, "abcdefgh"):
        for g, colour in zip(groups, colours):
            rows = summary if g is None else summary[summary[group] == g]
            label = kind if g is None else f"{group_label or group} = {g:g}"
            ax.plot(rows[x], _finite(rows[_KIND_COLUMN[kind]]), color=colour, lw=1.6,
                    label=_drawn(label, rows[_KIND_COLUMN[kind]]))
            if crossings is not None and not crossings.empty:
                sel = crossings if g is None else crossings[crossings[group] == g]
                _mark_other_crossings(ax, sel[sel["kind"] == kind], rows, x, _KIND_COLUMN[kind], colour)
        ax.set_xlabel(r"shear-centre position $a_e$ [semichords]")
        ax.set_ylabel(r"$\bar U = U/(b\,\omega_h)$")
        ax.set_title(_panel_title(letter, kind, len(kinds)))
        if U_max is not None:
            ax.set_ylim(0, U_max)
        ax.grid(True)
    legend_below(fig, [_marker_entries(ax) for ax in axes], ncols=5)  # Fig. 2b's crossings fill the panel
    if title:
        fig.suptitle(title)
    return fig


@in_notation
def envelope_plot(series, *, x: str = "a_e [-]", U_max: float | None = None, title: str | None = None,
                  exact: pd.DataFrame | None = None) -> Figure:
    """Flutter and divergence boundaries of several variants (e.g. open and closed loop) on one axis.

    Parameters
    ----------
    series : sequence of (label, summary, crossings, linestyle)
        ``summary``/``crossings`` as in :func:`boundaries_plot`; every crossing is marked
        (onset filled, recovery open), the first onsets joined by lines.
    x : str
        Column of the horizontal axis (shear-centre position ``a_e [-]``).
    U_max : float, optional
        Upper limit of the airspeed axis ``U/(b omega_h)`` [-].
    title : str, optional
    exact : DataFrame, optional
        :func:`aeroservo.physics.flutter.exact_flutter_table`: its exact-Theodorsen flutter speed is
        drawn beside the curves, and its ``difference [-]`` (Jones minus exact) in a panel below.
    """
    fig = Figure(figsize=figure_size("page", 3.4 if exact is None else 4.2), layout="constrained")
    if exact is None:
        ax = fig.subplots()
    else:
        ax, ax_diff = fig.subplots(2, 1, sharex=True, height_ratios=[3, 1])
    for label, summary, crossings, style in series:
        for kind in ("flutter", "divergence"):
            colour = _KIND_COLOUR[kind]
            ax.plot(summary[x], _finite(summary[_KIND_COLUMN[kind]]), ls=style, color=colour, lw=1.5,
                    label=_drawn(f"{label}: {kind}", summary[_KIND_COLUMN[kind]]))
            if crossings is not None and not crossings.empty:
                _mark_other_crossings(ax, crossings[crossings["kind"] == kind], summary, x, _KIND_COLUMN[kind], colour)
        if "lqr_status" in summary:
            failed = summary[~is_usable_lqr_status(summary["lqr_status"])]
            if len(failed):
                ax.scatter(failed[x], np.zeros(len(failed)), marker="x", color="k", clip_on=False, zorder=4,
                           label=f"{label}: no usable law ({len(failed)})")
    ax.set_ylabel(r"$\bar U = U/(b\,\omega_h)$")
    if U_max is not None:
        ax.set_ylim(0, U_max)
    ax.grid(True)
    if exact is not None:
        ax.plot(exact[x], _finite(exact["U_flutter_exact [-]"]), ls=":", color="k", lw=1.2,
                label=_drawn("open loop, exact Theodorsen (flap held): flutter", exact["U_flutter_exact [-]"]))
        _difference_panel(ax_diff, exact, x)
    _legend_outside(ax, *_marker_entries(ax))
    (ax if exact is None else ax_diff).set_xlabel(r"shear-centre position $a_e$ [semichords]")
    if title:
        fig.suptitle(title)
    return fig


def _difference_panel(ax, exact: pd.DataFrame, x: str) -> None:
    """Jones-model minus exact-Theodorsen open-loop flutter speed against ``x``."""
    ax.plot(exact[x], exact["difference [-]"], color="k", lw=1.2, marker=".", ms=3)
    ax.axhline(0.0, color="grey", lw=0.6)
    ax.set_ylabel(r"$\Delta\bar U_F$ (Jones $-$ exact)")
    ax.grid(True)


@in_notation
def cost_contour_plot(cost: pd.DataFrame, boundaries: pd.DataFrame | None = None, *, levels: int = 24,
                      title: str | None = None) -> Figure:
    """Contours of log10 J over shear-centre position and design airspeed (Figs. 3, 5).

    Parameters
    ----------
    cost : DataFrame
        ``a_e [-]``, ``U_des [-]``, ``J [-]``, ``status`` on a full grid.
    boundaries : DataFrame, optional
        Open-loop ``a_e [-]``, ``U_flutter [-]``, ``U_divergence [-]`` drawn on top.
    levels : int
        Most contour levels (they sit at round values of log10 J).
    title : str, optional
        Figure title.

    Notes
    -----
    Grid points where the synthesis failed are marked with a cross, never silently dropped.
    """
    grid = cost.pivot(index="U_des [-]", columns="a_e [-]", values="J [-]")
    a_e, U = grid.columns.to_numpy(), grid.index.to_numpy()
    logJ = np.log10(grid.to_numpy())
    fig = Figure(figsize=figure_size("column", 3.6), layout="constrained")
    ax = fig.subplots()
    finite = logJ[np.isfinite(logJ)]
    if finite.size:
        lv = MaxNLocator(levels, steps=_ROUND_STEPS).tick_values(finite.min(), finite.max())  # round levels, about `levels`
        cf = ax.contourf(a_e, U, logJ, levels=lv, cmap="viridis")
        ax.contour(a_e, U, logJ, levels=lv[::3], colors="k", linewidths=0.4, alpha=0.6)
        ticks = MaxNLocator(6, steps=_ROUND_STEPS).tick_values(lv[0], lv[-1])
        fig.colorbar(cf, ax=ax, label=r"$\log_{10} J$", ticks=ticks[(ticks >= lv[0]) & (ticks <= lv[-1])])
    failed = cost[~is_usable_lqr_status(cost["status"])]
    if len(failed):
        ax.scatter(failed["a_e [-]"], failed["U_des [-]"], marker="x", color="red", s=14,
                   label=f"no usable law ({len(failed)} points)")
    if boundaries is not None:
        for kind, style in (("flutter", "-"), ("divergence", "--")):
            # white on the dark contours, outlined so that it shows in the legend's white box too
            ax.plot(boundaries["a_e [-]"], _finite(boundaries[_KIND_COLUMN[kind]]), color="white", ls=style,
                    lw=1.6, path_effects=[withStroke(linewidth=2.8, foreground="k")],
                    label=_drawn(f"open-loop {kind}", boundaries[_KIND_COLUMN[kind]]))
    ax.set_xlim(a_e.min(), a_e.max())
    ax.set_ylim(U.min(), U.max())
    ax.set_xlabel(r"shear-centre position $a_e$ [semichords]")
    ax.set_ylabel(r"design airspeed $\bar U_{des}$")
    legend_below(fig, [ax.get_legend_handles_labels()], ncols=2)
    if title:
        fig.suptitle(title)
    return fig


def _legend_outside(ax, *handles_labels) -> None:
    """The legend to the right of the axes, where it cannot cover a curve (a speed per entry fills a panel)."""
    ax.legend(*handles_labels, loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)


def _cycle_axis(ax) -> None:
    """A design-cycle abscissa: labelled, and ticked at whole cycles only."""
    ax.set_xlabel("design cycle")
    ax.xaxis.set_major_locator(MaxNLocator(integer=True))


def _panel_title(letter: str, name: str, n_panels: int) -> str:
    """``(a) name``, but only ``name`` on a single-panel figure: a lone panel needs no letter."""
    return name if n_panels == 1 else f"({letter}) {name}"


def _complex_plane(ax, scale, xlim, ylim):
    ax.axvline(0.0, color="k", lw=0.8)
    ax.set_xlim(*xlim)
    ax.set_ylim(*ylim)
    ax.set_xlabel(r"Re$(s)/\omega_h$" if scale != 1 else "Re(s) [1/s]")
    ax.set_ylabel(r"Im$(s)/\omega_h$" if scale != 1 else "Im(s) [1/s]")
    ax.grid(True)


_ZERO_MARKERS = {"theta": "s", "h": "^", "alpha_e": "o", "beta": "D"}
_ZERO_LABELS = {"theta": r"$N_\theta$", "h": r"$N_{\tilde h}$", "alpha_e": r"$N_{\alpha_e}$", "beta": r"$N_\beta$"}


@in_notation
def pole_zero_plot(data: pd.DataFrame, *, panels: str | None = None, time_scale: float = 1.0,
                   xlim=(-2.0, 0.6), ylim=(0.0, 2.2), title: str | None = None) -> Figure:
    """Pole and zero migrations with airspeed in the upper half plane (Figs. 4, 8, 12).

    Parameters
    ----------
    data : DataFrame
        Columns of :func:`aeroservo.design.control.pole_zero_migration` (``U [-]``, ``kind``,
        ``channel``, ``real [1/s]``, ``imag [1/s]``, ``verified``), plus ``panels`` if given.
    panels : str, optional
        Column splitting the data into side-by-side panels (e.g. ``a_e [-]``).
    time_scale : float
        Divide s by this (``omega_h`` [rad/s]) for nondimensional axes.
    xlim, ylim : tuple of float
        Axis limits [units of s / time_scale].
    title : str, optional
        Figure title.

    Notes
    -----
    Poles are coloured by airspeed; each channel's zeros have their own marker; zeros that
    failed verification are drawn hollow and grey.
    """
    keys = [None] if panels is None else list(dict.fromkeys(data[panels]))  # in data order
    fig = Figure(figsize=figure_size("column" if len(keys) == 1 else "page", 3.4), layout="constrained")
    axes = fig.subplots(1, len(keys), squeeze=False)[0]
    U_all = data["U [-]"]
    norm_kw = dict(vmin=U_all.min(), vmax=U_all.max(), cmap="plasma")
    sc = None
    for ax, key, letter in zip(axes, keys, "abcdefgh"):
        part = data if key is None else data[data[panels] == key]
        poles = part[part["kind"] == "pole"]
        sc = ax.scatter(poles["real [1/s]"] / time_scale, poles["imag [1/s]"] / time_scale, c=poles["U [-]"], s=8,
                        marker=".", **norm_kw, label="poles")
        zeros = part[part["kind"] == "zero"]
        for channel in zeros["channel"].unique():
            z = zeros[zeros["channel"] == channel]
            good = z[z["verified"]]
            ax.scatter(good["real [1/s]"] / time_scale, good["imag [1/s]"] / time_scale, c=good["U [-]"],
                       marker=_ZERO_MARKERS.get(channel, "P"), s=20, edgecolors="k", linewidths=0.3, **norm_kw,
                       label=f"zeros {_ZERO_LABELS.get(channel, channel)}")
            bad = z[~z["verified"]]
            if len(bad):
                ax.scatter(bad["real [1/s]"] / time_scale, bad["imag [1/s]"] / time_scale, facecolors="none",
                           edgecolors="grey", marker=_ZERO_MARKERS.get(channel, "P"), s=20,
                           label=f"unverified zeros {_ZERO_LABELS.get(channel, channel)}")
        _complex_plane(ax, time_scale, xlim, ylim)
        if key is not None:
            name = key if isinstance(key, str) else f"{panels.split(' [')[0]} = {key:g}"
            ax.set_title(_panel_title(letter, name, len(keys)))
    legend_below(fig, [ax.get_legend_handles_labels() for ax in axes], ncols=3)
    if sc is not None:
        fig.colorbar(sc, ax=list(axes), label=r"airspeed $\bar U$")
    if title:
        fig.suptitle(title)
    return fig


@in_notation
def root_locus_plot(data: pd.DataFrame, *, panels: str | None = None, time_scale: float = 1.0,
                    xlim=(-2.0, 0.6), ylim=(0.0, 2.2), title: str | None = None) -> Figure:
    """Closed-loop velocity root loci: eigenvalues of ``A(U) + B G`` coloured by airspeed (Figs. 9, 13).

    Parameters
    ----------
    data : DataFrame
        ``U [-]``, ``real [1/s]``, ``imag [1/s]`` (from
        :func:`aeroservo.design.control.closed_loop_root_locus`), plus ``panels`` if given.
    panels : str, optional
        Column splitting the data into side-by-side panels.
    time_scale : float
        Divide s by this (``omega_h`` [rad/s]) for nondimensional axes.
    xlim, ylim : tuple of float
        Axis limits [units of s / time_scale].
    title : str, optional
        Figure title.
    """
    keys = [None] if panels is None else list(dict.fromkeys(data[panels]))
    fig = Figure(figsize=figure_size("column" if len(keys) == 1 else "page", 3.0), layout="constrained")
    axes = fig.subplots(1, len(keys), squeeze=False)[0]
    sc = None
    for ax, key, letter in zip(axes, keys, "abcdefgh"):
        part = data if key is None else data[data[panels] == key]
        sc = ax.scatter(part["real [1/s]"] / time_scale, part["imag [1/s]"] / time_scale, c=part["U [-]"], s=6,
                        cmap="plasma", vmin=data["U [-]"].min(), vmax=data["U [-]"].max())
        _complex_plane(ax, time_scale, xlim, ylim)
        if key is not None:
            ax.set_title(_panel_title(letter, key, len(keys)))
    if sc is not None:
        fig.colorbar(sc, ax=list(axes), label=r"airspeed $\bar U$")
    if title:
        fig.suptitle(title)
    return fig


@in_notation
def tailoring_history_plot(history: TailoringHistory | pd.DataFrame, parameters, *,
                           title: str | None = None) -> Figure:
    """Design-cycle history (Figs. 7, 10): (a) parameters, (b) stability indices per cycle.

    Parameters
    ----------
    history : TailoringHistory or DataFrame
        The run's history (:class:`~aeroservo.design.tailoring_history.TailoringHistory`), or its table
        form: it needs the design parameters, ``objective_U`` and ``F_s`` at every speed.
    parameters : sequence of str
        Parameter columns to draw, each on its own axis in panel (a).
    title : str, optional
        Figure title.
    """
    history = TailoringHistory.of(history)
    cycles = history.cycles
    fig = Figure(figsize=figure_size("page", 4.0), layout="constrained")
    left, right = fig.subfigures(1, 2, width_ratios=[1, 1.15])
    axes = left.subplots(len(parameters), 1, sharex=True, squeeze=False)[:, 0]
    for ax, name in zip(axes, parameters):
        ax.plot(cycles, history.values(name), "o-", ms=3.5, lw=1.3)
        ax.set_ylabel(math_text(name))
        ax.grid(True)
    axes[0].set_title("(a) design parameters")
    _cycle_axis(axes[-1])  # the parameter axes share it
    ax = right.subplots()
    objective = history.objective_U
    for i, U in enumerate(history.speeds):
        F = history.F_s(U)
        ax.plot(cycles, F, "o-", ms=3, lw=1.1, color=f"C{i % 10}", label=rf"$F_{{s{U:g}}}$")
        is_obj = np.isclose(objective, U)
        ax.scatter(cycles[is_obj], F[is_obj], s=60, facecolors="none", edgecolors="k", lw=0.8)
    ax.axhline(0.0, color="k", lw=0.8)
    ax.set_yscale("symlog", linthresh=1.0)  # the sign matters most; large indices compressed
    _cycle_axis(ax)
    ax.set_ylabel(r"stability index $F_s$ (symlog)")
    ax.set_title("(b) stability indices (circled: objective speed)")
    ax.grid(True)
    _legend_outside(ax)
    if title:
        fig.suptitle(title)
    return fig


@in_notation
def sensitivity_history_plot(history: TailoringHistory | pd.DataFrame, parameter: str, *,
                             title: str | None = None) -> Figure:
    """Optimal sensitivities ``dF_s(U)/d<parameter>`` against design cycle (Fig. 11).

    Parameters
    ----------
    history : TailoringHistory or DataFrame
        Tailoring history (or its table form) with the sensitivities to ``parameter``.
    parameter : str
        Design parameter whose sensitivities are drawn.
    title : str, optional
        Figure title.
    """
    fig = Figure(figsize=figure_size("column", 3.2), layout="constrained")
    ax = fig.subplots()
    history = TailoringHistory.of(history)
    for i, U in enumerate(history.speeds):
        ax.plot(history.cycles, history.dF_s(U, parameter), "o-", ms=3, lw=1.1, color=f"C{i % 10}",
                label=rf"$\partial F_{{s{U:g}}}/\partial {math_text(parameter).strip('$')}$")
    ax.axhline(0.0, color="k", lw=0.8)
    _cycle_axis(ax)
    ax.set_ylabel(f"sensitivity per unit {parameter}")
    ax.grid(True)
    legend_below(fig, [ax.get_legend_handles_labels()], ncols=4)
    if title:
        fig.suptitle(title)
    return fig


#: The signed change [%] where the sweep's diverging colour scale saturates, the same both ways (centred at 0).
_SWEEP_CLIP = 50.0


def _signed(text: str) -> str:
    """``text`` with a typographic minus, as the tick labels have."""
    return text.replace("-", "\N{MINUS SIGN}")


def _sweep_cell(r) -> tuple[float, str]:
    """A variant's signed change from the baseline [%] (±inf: the result exists only in the variant,
    "new", or only in the baseline, "gone") and its cell text (blank when unmoved)."""
    if r.appears:
        return np.sign(r.appears) * np.inf, "new" if r.appears > 0 else "gone"
    if not np.isfinite(r.change):
        return 0.0, ""  # missing under both
    percent = 100.0 * r.change / (abs(r.baseline) if r.baseline != 0 else 1.0)
    if abs(percent) < 0.05:
        return 0.0, ""
    return percent, _signed(f"{percent:+.0f}" if abs(percent) >= 9.95 else f"{percent:+.1f}")


def _two_lines(metric: str) -> str:
    """A key result's name in lines of at most 34 characters, never broken at an assignment's "="."""
    return textwrap.fill(metric.replace(" = ", "\N{NO-BREAK SPACE}=\N{NO-BREAK SPACE}"), 34)


def _baseline_table(ax, metrics, baseline) -> None:
    """The baseline's absolute value of each key result, one row per metric, beside the change map."""
    ax.set_axis_off()
    ax.set_xlim(0.0, 1.0)
    for i, metric in enumerate(metrics):
        ax.text(0.9, i, _signed(f"{baseline.get(metric, np.nan):.4g}"), ha="right", va="center")
    ax.set_title("baseline", loc="right")


@in_notation
def assumption_sweep_plot(table: pd.DataFrame, *, title: str | None = None) -> Figure:
    """How far each assumption's alternatives move each key result: one row per result, one column per variant.

    Parameters
    ----------
    table : DataFrame
        From :func:`aeroservo.pipeline.sweeps.sweep_table`: ``assumption``, ``value``, ``metric``,
        ``result``, ``baseline``, ``change``, ``appears``.
    title : str, optional
        Figure title.

    Notes
    -----
    Colour and cell text are the same number, the signed change from the baseline [%], on one
    diverging scale centred at 0 (saturating at ±50 %; "new" / "gone": the result exists only in the
    variant / only in the baseline); the text is black or white by the cell's luminance. The
    baseline's absolute values are the table beside the map; every variant's are in ``table``.
    """
    variants = table[table["assumption"] != "baseline"]
    columns = list(dict.fromkeys(zip(variants["assumption"], variants["value"])))
    metrics = list(dict.fromkeys(table["metric"]))
    percent = np.zeros((len(metrics), len(columns)))
    text = np.full(percent.shape, "", dtype=object)
    for r in variants.itertuples():
        i, j = metrics.index(r.metric), columns.index((r.assumption, r.value))
        percent[i, j], text[i, j] = _sweep_cell(r)
    fig = Figure(figsize=figure_size("page", 0.25 * len(metrics) + 2.2), layout="constrained")
    ax, side = fig.subplots(1, 2, sharey=True, width_ratios=[len(columns), 2.0])
    image = ax.imshow(np.clip(percent, -_SWEEP_CLIP, _SWEEP_CLIP), cmap="RdBu_r", vmin=-_SWEEP_CLIP,
                      vmax=_SWEEP_CLIP, aspect="auto")
    for (i, j), cell in np.ndenumerate(text):
        if cell:
            ax.text(j, i, cell, ha="center", va="center", fontsize="small",
                    color=ink_on(image.cmap(image.norm(np.clip(percent[i, j], -_SWEEP_CLIP, _SWEEP_CLIP)))))
    ax.xaxis.tick_top()
    # tick labels are made at draw time, after the notation decorator: in notation here; two lines each
    ax.set_xticks(range(len(columns)), [math_text(f"{a} =\n{v}") for a, v in columns], rotation=90)
    ax.set_yticks(range(len(metrics)), [math_text(_two_lines(m)) for m in metrics])
    ax.tick_params(length=0)
    _baseline_table(side, metrics, table[table["assumption"] == "baseline"].set_index("metric")["result"])
    fig.colorbar(image, ax=[ax, side], location="bottom", shrink=0.6, extend="both",
                 ticks=np.linspace(-_SWEEP_CLIP, _SWEEP_CLIP, 5), label=f"change from the baseline [%]; beyond "
                                                                       f"±{_SWEEP_CLIP:g} at the ends")
    if title:
        fig.suptitle(title)
    return fig


# ---------------------------------------------------------------------------------------------
# The search's answer: the default beside the best supported reconstruction (aeroservo.paper.answer)
# ---------------------------------------------------------------------------------------------

#: Colours of the compared candidates, in the order of their labels (the default first).
_COMPARED_COLOURS = ("tab:blue", "tab:orange")


@in_notation
def answer_envelope_plot(boundaries: pd.DataFrame, labels, *, x: str = "a_e [-]", U_max: float | None = None,
                         title: str | None = None) -> Figure:
    """Fig. 6 of each compared candidate side by side: open- and closed-loop boundaries against ``x``.

    Parameters
    ----------
    boundaries : DataFrame
        ``candidate``, ``loop`` (``open``/``closed``), ``x``, ``U_divergence [-]``,
        ``U_flutter [-]`` (inf when absent below the speed range), and for the closed loop
        ``lqr_status`` (:func:`aeroservo.paper.answer.airfoil_answer`).
    labels : mapping of str to str
        Panel title by candidate id, in panel order.
    x : str
        Column of the horizontal axis (shear-centre position ``a_e [-]``).
    U_max : float, optional
        Upper limit of the airspeed axis ``U/(b omega_h)`` [-].
    title : str, optional
        Figure title.
    """
    fig = Figure(figsize=figure_size("page", 3.3), layout="constrained")
    axes = fig.subplots(1, len(labels), squeeze=False, sharey=True)[0]
    for ax, (cid, label), letter in zip(axes, labels.items(), "abcdefgh"):
        mine = boundaries[boundaries["candidate"] == cid]
        for loop, style in (("open", "-"), ("closed", "--")):
            part = mine[mine["loop"] == loop]
            for kind in ("flutter", "divergence"):
                ax.plot(part[x], _finite(part[_KIND_COLUMN[kind]]), ls=style, color=_KIND_COLOUR[kind], lw=1.5,
                        label=_drawn(f"{loop} loop: {kind}", part[_KIND_COLUMN[kind]]))
            if loop == "closed" and "lqr_status" in part:
                failed = part[~is_usable_lqr_status(part["lqr_status"])]
                if len(failed):
                    ax.scatter(failed[x], np.zeros(len(failed)), marker="x", color="k", clip_on=False, zorder=4,
                               label=f"no usable law ({len(failed)})")
        ax.set_title(_panel_title(letter, label, len(labels)))
        ax.set_xlabel(r"shear-centre position $a_e$ [semichords]")
        if U_max is not None:
            ax.set_ylim(0, U_max)
        ax.grid(True)
    legend_below(fig, [ax.get_legend_handles_labels() for ax in axes], ncols=3)
    axes[0].set_ylabel(r"$\bar U = U/(b\,\omega_h)$")
    if title:
        fig.suptitle(title)
    return fig


@in_notation
def answer_history_plot(histories: pd.DataFrame, parameters, labels, *, title: str | None = None) -> Figure:
    """Tailoring histories (Figs. 7, 10): the compared candidates in colour over the other supported ones in grey.

    One panel per design parameter, one of the objective speed and one of ``stable_up_to [-]``,
    each against the design cycle.

    Parameters
    ----------
    histories : DataFrame
        ``candidate``, ``cycle``, a column per parameter, ``objective_U [-]`` and
        ``stable_up_to [-]`` (the first instability above U = 0 [-]), one row per candidate and
        cycle (:func:`aeroservo.paper.answer.airfoil_answer`, :func:`aeroservo.paper.answer.aircraft_answer`).
    parameters : sequence of str
        Design parameter columns, one panel each.
    labels : mapping of str to str
        Legend label by candidate id of the compared candidates (drawn in colour, in order); every
        other candidate of ``histories`` is drawn as a thin grey line beneath them.
    title : str, optional
        Figure title.
    """
    columns = [*parameters, "objective_U [-]", "stable_up_to [-]"]
    ncols = 3 if len(columns) > 4 else 2
    nrows = -(-len(columns) // ncols)
    fig = Figure(figsize=figure_size("page", 1.9 * nrows + 0.8), layout="constrained")
    axes = fig.subplots(nrows, ncols, squeeze=False).ravel()
    others = [cid for cid in dict.fromkeys(histories["candidate"]) if cid not in labels]
    ylabels = {"objective_U [-]": r"objective speed $\bar U$", "stable_up_to [-]": r"stable up to $\bar U$"}
    for ax, name, letter in zip(axes, columns, "abcdefgh"):
        for k, cid in enumerate(others):
            part = histories[histories["candidate"] == cid]
            ax.plot(part["cycle"], _finite(part[name]), color="0.6", lw=0.7, zorder=1,
                    label=f"the other supported candidates ({len(others)})" if k == 0 else None)
        for (cid, label), colour in zip(labels.items(), _COMPARED_COLOURS):
            part = histories[histories["candidate"] == cid]
            ax.plot(part["cycle"], _finite(part[name]), "o-", ms=3, lw=1.5, color=colour, zorder=3, label=label)
        ax.set_ylabel(ylabels.get(name, math_text(name)))
        ax.set_title(f"({letter})", loc="left")
        ax.xaxis.set_major_locator(MaxNLocator(integer=True))
        ax.grid(True)
    for ax in axes[len(columns):]:
        ax.set_visible(False)
    for ax in axes[len(columns) - ncols:len(columns)]:
        _cycle_axis(ax)
    legend_below(fig, [axes[0].get_legend_handles_labels()], ncols=3)
    if title:
        fig.suptitle(title)
    return fig


@in_notation
def answer_root_locus_plot(loci: pd.DataFrame, labels, *, time_scale: float = 1.0, xlim=(-2.0, 0.6),
                           ylim=(0.0, 2.2), title: str | None = None) -> Figure:
    """Closed-loop velocity root loci (Fig. 13): one row per compared candidate, initial and final design.

    Parameters
    ----------
    loci : DataFrame
        ``candidate``, ``design`` (text starting ``initial:`` or ``final:``), ``U [-]``,
        ``real [1/s]``, ``imag [1/s]`` (:func:`aeroservo.paper.answer.aircraft_answer`).
    labels : mapping of str to str
        Row label by candidate id, in row order.
    time_scale : float
        Divide s by this (``omega_h`` [rad/s]) for nondimensional axes.
    xlim, ylim : tuple of float
        Axis limits [units of s / time_scale].
    title : str, optional
        Figure title.
    """
    fig = Figure(figsize=figure_size("page", 2.9 * len(labels) + 0.4), layout="constrained")
    axes = fig.subplots(len(labels), 2, squeeze=False)
    norm = dict(cmap="plasma", vmin=loci["U [-]"].min(), vmax=loci["U [-]"].max())
    sc = None
    for row, (cid, label) in zip(axes, labels.items()):
        mine = loci[loci["candidate"] == cid]
        for ax, which in zip(row, ("initial", "final")):
            part = mine[mine["design"].str.startswith(f"{which}:")]
            if len(part):
                sc = ax.scatter(part["real [1/s]"] / time_scale, part["imag [1/s]"] / time_scale, c=part["U [-]"],
                                s=6, **norm)
                ax.set_title(f"{label}\n{part['design'].iloc[0]}")
            else:
                ax.set_title(f"{label}\n{which} design: no usable law")
            _complex_plane(ax, time_scale, xlim, ylim)
    if sc is not None:
        fig.colorbar(sc, ax=list(axes.ravel()), label=r"airspeed $\bar U$")
    if title:
        fig.suptitle(title)
    return fig
