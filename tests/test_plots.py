"""Plot functions: data in, Figure out; failures are marked, not dropped."""
import copy
import functools
import io
import re
from pathlib import Path

import matplotlib
import matplotlib.lines
import matplotlib.text
import numpy as np
import pandas as pd
import pytest
import yaml
from matplotlib.figure import Figure

import search_synthetic
from aeroservo.figures import plots, style
from aeroservo.paper import search
from aeroservo.physics.models import Aircraft
from aeroservo.paper.supported import answer_labels


def _cost_frame(failed=()):
    a, U = np.meshgrid([-0.4, -0.2, 0.0], [4.0, 5.0, 6.0], indexing="ij")
    frame = pd.DataFrame({"a_e [-]": a.ravel(), "U_des [-]": U.ravel(), "J [-]": 1.0 + a.ravel() ** 2 + U.ravel(),
                          "status": "ok"})
    for i in failed:
        frame.loc[i, ["J [-]", "status"]] = [np.nan, "uncontrollable_unstable_mode"]
    return frame


def _legends(fig):
    """Every legend of the figure: the axes' own and the figure's (beneath the panels)."""
    return [*(ax.get_legend() for ax in fig.axes if ax.get_legend() is not None), *fig.legends]


def _legend_labels(fig):
    return [t.get_text() for legend in _legends(fig) for t in legend.get_texts()]


def test_cost_contours_mark_failed_points():
    fig = plots.cost_contour_plot(_cost_frame(failed=[4]))
    assert isinstance(fig, Figure)
    labels = _legend_labels(fig)
    assert any("no usable law (1 points)" in s for s in labels)


def test_boundaries_plot_has_a_panel_per_kind_and_a_curve_per_group():
    summary = pd.DataFrame({"a_e [-]": [-0.4, -0.2] * 2, "tail_ratio [-]": [0.0, 0.0, 1.0, 1.0],
                            "U_divergence [-]": [np.inf, 8.0, 9.0, 7.0], "U_flutter [-]": [6.0, 7.0, 6.5, np.inf]})
    crossings = pd.DataFrame({"a_e [-]": [-0.4], "tail_ratio [-]": [0.0], "U [-]": [9.0], "kind": ["flutter"],
                              "direction": ["recovery"], "frequency [rad/s]": [10.0]})
    fig = plots.boundaries_plot(summary, crossings, group="tail_ratio [-]")
    assert len(fig.axes) == 2
    assert len(fig.axes[1].lines) == 2 and len(fig.axes[1].collections) == 1  # the recovery marker


def test_history_and_sensitivity_plots_read_the_history_columns():
    history = pd.DataFrame({"cycle": [0, 1, 2], "a_e": [-0.4, -0.38, -0.36], "U_des": [6.0, 5.75, 5.8],
                            "objective_U [-]": [7.0, 7.0, 8.0], "F_s(U=7) [-]": [0.3, 0.1, -0.2],
                            "F_s(U=8) [-]": [0.5, 0.4, 0.2], "dF_s(U=7)/dU_des": [0.1, 0.2, 0.3],
                            "dF_s(U=8)/dU_des": [0.0, 0.1, 0.1]})
    fig = plots.tailoring_history_plot(history, ["a_e", "U_des"])
    assert len(fig.axes) == 3
    fig = plots.sensitivity_history_plot(history, "U_des")
    assert len(fig.axes[0].lines) == 3  # two speeds and the zero line


def test_pole_zero_plot_draws_unverified_zeros_hollow():
    data = pd.DataFrame({"U [-]": [5.0, 5.0, 5.0], "kind": ["pole", "zero", "zero"], "channel": ["", "h", "h"],
                         "real [1/s]": [-1.0, -2.0, -3.0], "imag [1/s]": [50.0, 40.0, 30.0],
                         "verified": [True, True, False]})
    fig = plots.pole_zero_plot(data, time_scale=50.0)
    assert r"unverified zeros $N_{\tilde h}$" in _legend_labels(fig)


def test_envelope_plot_draws_the_exact_flutter_speed_and_its_difference():
    summary = pd.DataFrame({"a_e [-]": [-0.4, -0.2], "U_divergence [-]": [14.1, 8.2], "U_flutter [-]": [6.0, 7.2]})
    exact = pd.DataFrame({"a_e [-]": [-0.4, -0.2], "U_flutter_exact [-]": [6.06, 7.3],
                          "U_flutter_jones [-]": [6.0, 7.2], "difference [-]": [-0.06, -0.1], "status": "ok"})
    plain = plots.envelope_plot([("open loop", summary, None, "-")])
    assert len(plain.axes) == 1
    fig = plots.envelope_plot([("open loop", summary, None, "-")], exact=exact)
    assert len(fig.axes) == 2
    assert any("exact Theodorsen" in s for s in _legend_labels(fig))
    np.testing.assert_array_equal(fig.axes[1].lines[0].get_ydata(), [-0.06, -0.1])


# ---------------------------------------------------------------------------------------------
# Style (issue 19): every visible text in mathematical notation, ...
# ---------------------------------------------------------------------------------------------

_RAW = re.compile(r"(?<![A-Za-z\\{])(x_bar|Q_theta|U_des|a_e|F_s|dF_s|omega_h|b_t/b|x_beta)")


def _history():
    return pd.DataFrame({"cycle": [0, 1, 2, 3, 4], "a_e": [-0.4, -0.38, -0.36, -0.36, -0.36],
                         "x_bar": [5.0, 5.1, 5.2, 5.2, 5.2], "U_des": [6.0, 5.75, 5.8, 5.8, 5.8],
                         "Q_theta": [1.0, 2.0, 3.0, 3.2, 3.25], "objective_U [-]": [7.0, 7.0, 8.0, 8.0, 8.0],
                         "stable_up_to [-]": [6.0, 6.5, 7.0, 7.2, 7.3], "F_s(U=7) [-]": [0.3, 0.1, -0.2, -0.3, -0.3],
                         "F_s(U=8) [-]": [0.5, 0.4, 0.2, -0.1, -0.2], "dF_s(U=7)/dQ_theta": [0.1, 0.2, 0.3, 0.3, 0.3],
                         "dF_s(U=8)/dQ_theta": [0.0, 0.1, 0.1, 0.1, 0.1]})


_NAMES = ["boundaries", "envelope", "cost", "pole_zero", "pole_zero_numeric", "root_locus", "history", "sensitivity",
          "sweep", "answer_envelope", "answer_history", "answer_root_locus"]


@functools.lru_cache(maxsize=1)
def _figures():
    """Every plot function of the package on small synthetic data, with the pipeline's raw texts."""
    summary = pd.DataFrame({"a_e [-]": [-0.4, -0.2] * 2, "tail_ratio [-]": [0.0, 0.0, 1.0, 1.0],
                            "U_divergence [-]": [np.inf, np.inf, 9.0, 7.0], "U_flutter [-]": [6.0, 7.0, 6.5, 7.5]})
    poles = pd.DataFrame({"structure": "a_e = -0.4", "a_e [-]": -0.4, "U [-]": [5.0, 6.0, 5.0], "kind": ["pole", "pole", "zero"],
                          "channel": ["", "", "h"], "real [1/s]": [-1.0, -2.0, -3.0], "imag [1/s]": [50.0, 40.0, 30.0],
                          "verified": True})
    design = ["initial: a_e = -0.4, x_bar = 5, U_des = 6, Q_theta = 1", "final: a_e = -0.36, x_bar = 5, U_des = 6, Q_theta = 3"]
    locus = pd.DataFrame({"candidate": "default", "design": design, "U [-]": [5.0, 6.0], "real [1/s]": [-1.0, -2.0],
                          "imag [1/s]": [50.0, 40.0]})
    histories = pd.concat([_history().assign(candidate=c) for c in ("default", "best", "other")])
    answer = pd.concat([summary[summary["tail_ratio [-]"] == 0].assign(loop=loop, candidate=c)
                        for loop in ("open", "closed") for c in ("default", "best")])
    sweep = pd.DataFrame({"assumption": ["baseline", "x_beta"], "value": ["", "0.1"],
                          "metric": "airfoil tailoring final U_des, a_e = -0.4", "result": [6.0, 6.2],
                          "baseline": 6.0, "change": [0.0, 0.2], "appears": 0})
    labels = {"default": "default (U_des = 6)", "best": "best: x_bar = 5"}
    return {
        "boundaries": plots.boundaries_plot(summary, group="tail_ratio [-]", group_label="b_t/b", title="a_e sweep"),
        "envelope": plots.envelope_plot([("open loop", summary[summary["tail_ratio [-]"] == 0], None, "-")],
                                        title="U_des = 6"),
        "cost": plots.cost_contour_plot(_cost_frame(), summary[summary["tail_ratio [-]"] == 0], title="a_e, U_des"),
        "pole_zero": plots.pole_zero_plot(poles, panels="structure", time_scale=50.0, title="Fig. 4"),
        "pole_zero_numeric": plots.pole_zero_plot(poles, panels="a_e [-]", time_scale=50.0),
        "root_locus": plots.root_locus_plot(locus, panels="design", time_scale=50.0, title="omega_h"),
        "history": plots.tailoring_history_plot(_history(), ["a_e", "x_bar", "U_des", "Q_theta"], title="F_s"),
        "sensitivity": plots.sensitivity_history_plot(_history(), "Q_theta", title="dF_s/dQ_theta"),
        "sweep": plots.assumption_sweep_plot(sweep),
        "answer_envelope": plots.answer_envelope_plot(answer, labels, title="U_des = 6"),
        "answer_history": plots.answer_history_plot(histories, ["a_e", "U_des"], labels),
        "answer_root_locus": plots.answer_root_locus_plot(locus, labels, time_scale=50.0),
    }


def _visible_texts(fig, draw=True):
    if draw:
        fig.draw_without_rendering()  # tick labels are written at draw time
    texts = [t for t in fig.findobj(matplotlib.text.Text) if t.get_visible() and t.get_text().strip()]
    for ax in fig.axes:
        if ax.get_legend() is not None:
            texts += [t for t in ax.get_legend().get_texts() if t.get_text().strip()]
    return [t.get_text() for t in texts]


def _raw_identifiers(fig, draw=True):
    """Visible texts with a raw identifier outside ``$...$``; identifiers shown as typed
    (in style.ID_FONT, e.g. claim ids) are exempt."""
    if draw:
        fig.draw_without_rendering()
    ids = {t.get_text() for t in fig.findobj(matplotlib.text.Text) if style.ID_FONT in t.get_fontfamily()}
    return [s for s in _visible_texts(fig, draw=False)
            if s not in ids and any(_RAW.search(part) for part in s.split("$")[::2])]


@pytest.mark.parametrize("name", _NAMES)
def test_every_visible_text_is_in_mathematical_notation(name):
    fig = _figures()[name]
    assert list(_figures()) == _NAMES
    raw = _raw_identifiers(fig)
    assert raw == [], f"{name}: raw identifiers in {raw}"


def _titles(fig):
    return [t.get_text() for ax in fig.axes for t in (ax.title, ax._left_title, ax._right_title) if t.get_text()]


def test_single_panel_figures_have_no_panel_label():
    figs = _figures()
    for name in ("pole_zero", "pole_zero_numeric", "sensitivity"):  # one panel each (Figs. 4, 12, 11)
        assert not any(re.match(r"\([a-h]\)", t) for t in _titles(figs[name])), name
    assert any(t.startswith("(a)") for t in _titles(figs["root_locus"]))  # two panels keep their letters


@pytest.mark.parametrize("name", ["history", "sensitivity", "answer_history"])
def test_design_cycle_axes_tick_at_integers(name):
    fig = _figures()[name]
    fig.draw_without_rendering()
    cycle = _history()["cycle"].to_numpy()  # every axis drawing against the cycle
    cycle_axes = [ax for ax in fig.axes if ax.get_visible()
                  and any(np.array_equal(line.get_xdata(), cycle) for line in ax.lines)]
    assert cycle_axes
    for ax in cycle_axes:
        ticks = ax.get_xticks()
        np.testing.assert_array_equal(ticks, np.round(ticks), err_msg=f"{name}: {ticks}")


def _shows_data(artist):
    data = artist.get_ydata() if isinstance(artist, matplotlib.lines.Line2D) else artist.get_offsets()
    return np.isfinite(np.asarray(data, dtype=float)).any()


def _has_crossing_markers(ax, filled):
    """Unlabelled scatters (the crossing markers) with a filled (onset) or open (recovery) marker."""
    for c in ax.collections:
        if c.get_label().startswith("_") and len(c.get_offsets()):
            alpha = c.get_facecolors()[:, 3] if len(c.get_facecolors()) else np.zeros(1)
            if (alpha > 0).any() if filled else (alpha == 0).any():
                return True
    return False


def _legend_entries_without_artist(fig):
    missing = []
    owners = [([ax], ax.get_legend()) for ax in fig.axes] + [(fig.axes, legend) for legend in fig.legends]
    for axes, legend in owners:
        if legend is None:
            continue
        drawn = {plots.math_text(a.get_label()) for ax in axes for a in [*ax.lines, *ax.collections] if _shows_data(a)}
        for label in (t.get_text() for t in legend.get_texts()):
            ok = (any(_has_crossing_markers(ax, filled=True) for ax in axes) if label == "further onset"
                  else any(_has_crossing_markers(ax, filled=False) for ax in axes) if label.startswith("recovery")
                  else plots.math_text(label) in drawn)
            if not ok:
                missing.append(label)
    return missing


@pytest.mark.parametrize("name", _NAMES)
def test_every_legend_entry_has_its_artist(name):
    assert _legend_entries_without_artist(_figures()[name]) == [], name


def test_crossing_marker_entries_only_with_their_markers():
    summary = pd.DataFrame({"a_e [-]": [-0.4, -0.2], "U_divergence [-]": [9.0, 8.0], "U_flutter [-]": [6.0, 7.0]})
    crossings = pd.DataFrame({"a_e [-]": [-0.4], "U [-]": [9.5], "kind": ["flutter"], "direction": ["recovery"]})
    labels = _legend_labels(plots.envelope_plot([("open", summary, crossings, "-")]))
    assert "recovery (mode restabilises)" in labels and "further onset" not in labels


def test_sweep_cells_show_the_signed_change_in_contrasting_ink():
    table = pd.DataFrame({"assumption": ["baseline", "baseline", "k", "k"], "value": ["", "", "1", "1"],
                          "metric": ["m1", "m2", "m1", "m2"], "result": [2.0, 4.0, 0.5, 4.04],
                          "baseline": [2.0, 4.0, 2.0, 4.0], "change": [0.0, 0.0, -1.5, 0.04], "appears": 0})
    fig = plots.assumption_sweep_plot(table)
    change, side = fig.axes[:2]
    norm = change.images[0].norm
    assert norm.vmin == -norm.vmax  # one diverging scale, centred at 0
    # -75 % (beyond the scale: the darkest blue) in white, +1 % (near white) in black
    assert {t.get_text(): t.get_color() for t in change.texts} == {"\N{MINUS SIGN}75": "white", "+1.0": "black"}
    assert [t.get_text() for t in side.texts] == ["2", "4"]  # the absolute values: the table beside


def _is_round(ticks):
    """Evenly spaced ticks at multiples of 1, 2, 2.5 or 5 times a power of ten."""
    ticks = np.asarray(ticks, dtype=float)
    step = np.diff(ticks)
    if len(step) == 0:
        return True
    mantissa = step[0] / 10.0 ** np.floor(np.log10(step[0]))
    return (np.allclose(step, step[0]) and any(np.isclose(mantissa, m) for m in (1, 2, 2.5, 5))
            and np.allclose(ticks / step[0], np.round(ticks / step[0])))


@pytest.mark.parametrize("name", ["cost", "pole_zero", "root_locus", "answer_root_locus"])
def test_colour_bars_tick_at_round_values(name):
    fig = _figures()[name]
    fig.draw_without_rendering()
    bars = [ax for ax in fig.axes if ax.get_label() == "<colorbar>"]
    assert bars
    for bar in bars:
        ticks = bar.get_yticks()
        lo, hi = bar.get_ylim()
        visible = ticks[(ticks >= lo - 1e-9) & (ticks <= hi + 1e-9)]
        assert len(visible) >= 2 and _is_round(visible), f"{name}: {visible}"


def _within(xy, box):
    """Which display points ``xy`` (n x 2) lie inside ``box`` (a display Bbox)."""
    xy = np.asarray(xy, dtype=float).reshape(-1, 2)
    return (xy[:, 0] >= box.x0) & (xy[:, 0] <= box.x1) & (xy[:, 1] >= box.y0) & (xy[:, 1] <= box.y1)


def _points_under_legends(fig, draw=True):
    """Drawn data points (line vertices, scatter markers) inside a legend's box, per axes."""
    if draw:
        fig.draw_without_rendering()
    covered = []
    for legend in _legends(fig):
        box = legend.get_window_extent()
        for ax, artist in ((ax, a) for ax in fig.axes for a in [*ax.lines, *ax.collections]):
            if isinstance(artist, matplotlib.lines.Line2D):
                xy = np.column_stack([artist.get_xdata(), artist.get_ydata()]).astype(float)
                xy = artist.get_transform().transform(xy[np.isfinite(xy).all(axis=1)])
            elif hasattr(artist, "get_offsets") and len(artist.get_offsets()):
                xy = artist.get_offset_transform().transform(np.asarray(artist.get_offsets(), dtype=float))
            else:
                continue
            # a point shows only inside its axes (one clipped beyond the limits cannot be covered)
            inside = _within(xy, box) & _within(xy, ax.bbox)
            if inside.any():
                covered.append((ax.get_title(), artist.get_label(), int(inside.sum())))
    return covered


@pytest.mark.parametrize("name", _NAMES)
def test_legends_do_not_cover_data(name):
    assert _points_under_legends(_figures()[name]) == [], name


def test_a_crowded_history_keeps_its_legend_off_the_data():
    rng = np.random.default_rng(0)
    cycles = np.arange(20)
    history = pd.DataFrame({"cycle": cycles, "a_e": -0.4 + 0.001 * cycles, "objective_U [-]": 7.0})
    for U in range(1, 11):  # ten speeds whose indices fill the whole panel
        history[f"F_s(U={U}) [-]"] = rng.uniform(-20, 20, len(cycles))
        history[f"dF_s(U={U})/da_e"] = rng.uniform(-20, 20, len(cycles))
    assert _points_under_legends(plots.tailoring_history_plot(history, ["a_e"])) == []
    assert _points_under_legends(plots.sensitivity_history_plot(history, "a_e")) == []


def test_a_crowded_boundary_panel_keeps_its_legend_off_the_data():
    a_e = np.linspace(-0.6, 0.2, 17)
    summary = pd.DataFrame({"a_e [-]": np.tile(a_e, 2), "tail_ratio [-]": np.repeat([0.0, 1.0], len(a_e)),
                            "U_divergence [-]": 8.0 - 2 * np.tile(a_e, 2), "U_flutter [-]": 6.0 - np.tile(a_e, 2)})
    a, U = np.meshgrid(a_e, np.linspace(0.5, 14.5, 15))  # recovery markers over the whole panel
    crossings = pd.DataFrame({"a_e [-]": a.ravel(), "tail_ratio [-]": 0.0, "U [-]": U.ravel(), "kind": "flutter",
                              "direction": "recovery"})
    fig = plots.boundaries_plot(summary, crossings, group="tail_ratio [-]", U_max=15.0)
    assert _points_under_legends(fig) == []


# ---------------------------------------------------------------------------------------------
# Every figure the pipeline makes (issue 19): drawn by its plotting function from the committed
# reference tables, with the pipeline's titles (a study's prefixed with its name, as
# workflow/rules/common.smk's study_title writes them), checked for clipped text, legends over
# data and raw identifiers. The search figures use the synthetic search (tests/search_synthetic.py).
# ---------------------------------------------------------------------------------------------

ROOT = Path(__file__).resolve().parents[1]
CONFIG = yaml.safe_load((ROOT / "workflow" / "config" / "config.yaml").read_text())
OMEGA_H, U_MAX = CONFIG["airfoil"]["omega_h"], CONFIG["open_loop"]["airfoil"]["U_max"]
STUDY = "seconds_weighting: "  # the longest study name today


def _reference(name, **kwargs):
    return pd.read_csv(ROOT / "results" / "reference" / "data" / f"{name}.csv", **kwargs)


def _envelope(udes, prefix=""):
    series = [("open loop", _reference("fig06_open_loop_boundaries"), _reference("fig06_open_loop_crossings"), "-"),
              (rf"closed loop ($\bar U_{{des}}$ = {udes})", _reference(f"fig06_closed_loop_udes{udes}_boundaries"),
               _reference(f"fig06_closed_loop_udes{udes}_crossings"), "--")]
    return plots.envelope_plot(series, U_max=U_MAX, exact=_reference("fig06_exact_flutter"),
                               title=rf"{prefix}Airfoil: stability boundaries, LQR law designed at $\bar U_{{des}}$ = {udes}")


def _paper_figures(prefix=""):
    """Figs. 2-13 as figures.smk draws them (``prefix``: a study's name)."""
    pz = dict(panels="structure", time_scale=OMEGA_H)
    parameters = {run: CONFIG["tailoring"][run]["settings"]["parameters"] for run in ("airfoil", "aircraft")}
    locus = r"closed-loop velocity root loci (eigenvalues of $A(\bar U) + BG$)"
    return {
        "fig02": lambda: plots.boundaries_plot(
            _reference("fig02_boundaries"), _reference("fig02_crossings"), group="tail_ratio [-]", group_label="$b_t/b$",
            U_max=U_MAX, title=rf"{prefix}Aircraft, open loop ($\bar x_t = 10$, $\bar x = 5$): boundaries vs tail size $b_t/b$"),
        "fig03": lambda: plots.cost_contour_plot(_reference("fig03_cost"), _reference("fig03_open_loop_boundaries"),
                                                 title=rf"{prefix}Aircraft (no tail, $\bar x = 5$): LQR cost $J$"),
        "fig04": lambda: plots.pole_zero_plot(_reference("fig04_poles_zeros"), **pz, title=(
            rf"{prefix}Aircraft (no tail, $\bar x = 5$): poles and channel zeros vs $\bar U$")),
        "fig05": lambda: plots.cost_contour_plot(_reference("fig05_cost"), _reference("fig05_open_loop_boundaries"),
                                                 title=f"{prefix}Airfoil: LQR cost $J$"),
        **{f"fig06_udes{u:g}" if u != CONFIG["closed_loop"]["U_des"][0] else "fig06":
           functools.partial(_envelope, f"{u:.1f}", prefix) for u in CONFIG["closed_loop"]["U_des"]},
        "fig07": lambda: plots.tailoring_history_plot(_reference("fig07_airfoil_history"), parameters["airfoil"],
                                                      title=f"{prefix}Airfoil tailoring: design-cycle history"),
        "fig08": lambda: plots.pole_zero_plot(_reference("fig08_poles_zeros"), **pz,
                                              title=rf"{prefix}Airfoil: poles and channel zeros vs $\bar U$"),
        "fig09": lambda: plots.root_locus_plot(_reference("fig09_root_locus"), panels="design", time_scale=OMEGA_H,
                                               title=f"{prefix}Airfoil: {locus}"),
        "fig10": lambda: plots.tailoring_history_plot(_reference("fig10_aircraft_history"), parameters["aircraft"],
                                                      title=f"{prefix}Aircraft tailoring (no tail): design-cycle history"),
        "fig11": lambda: plots.sensitivity_history_plot(_reference("fig10_aircraft_history"), "Q_theta", title=(
            rf"{prefix}Aircraft: optimal sensitivities $\partial F_s / \partial Q_\theta$ per design cycle")),
        "fig12": lambda: plots.pole_zero_plot(_reference("fig12_poles_zeros"), **pz, title=(
            rf"{prefix}Aircraft, modified structure: poles and channel zeros vs $\bar U$")),
        "fig13": lambda: plots.root_locus_plot(_reference("fig13_root_locus"), panels="design", time_scale=OMEGA_H,
                                               title=f"{prefix}Aircraft: {locus}"),
    }


def _answer_figures():
    """The answer figures as workflow/scripts/answer_figures.py draws them."""
    search_dir = ROOT / "results" / "reference" / "search"
    supported = pd.read_csv(search_dir / "supported.csv", dtype={"candidate": str}, usecols=["candidate"])
    summary = pd.read_csv(search_dir / "summary.csv", keep_default_na=False, na_values={"value": [""]})
    labels = answer_labels(summary, supported)
    parameters = {run: CONFIG["tailoring"][run]["settings"]["parameters"] for run in ("airfoil", "aircraft")}
    read = functools.partial(_reference, dtype={"candidate": str})
    n = f"{len(supported)} supported candidates"
    return {
        "answer_fig06": lambda: plots.answer_envelope_plot(read("answer_fig06_boundaries"), labels, U_max=U_MAX, title=(
            r"Airfoil: stability boundaries, LQR law designed at $\bar U_{des}$ = 6")),
        "answer_fig07": lambda: plots.answer_history_plot(read("answer_fig07_histories"), parameters["airfoil"], labels,
                                                          title=f"Airfoil tailoring: design-cycle history ({n})"),
        "answer_fig10": lambda: plots.answer_history_plot(read("answer_fig10_histories"), parameters["aircraft"], labels,
                                                          title=f"Aircraft tailoring (no tail): design-cycle history ({n})"),
        "answer_fig13": lambda: plots.answer_root_locus_plot(read("answer_fig13_root_locus"), labels, time_scale=OMEGA_H,
                                                             title=r"Aircraft: closed-loop velocity root loci "
                                                                   r"(eigenvalues of $A(\bar U) + BG$)"),
    }


@functools.lru_cache(maxsize=1)
def _synthetic_search():
    config = copy.deepcopy(CONFIG)
    config["reconstruction_search"].update(candidates=16, second_seed={"seed": 7, "candidates": 8},
                                           evaluator="search_synthetic:evaluate")
    config["reconstruction_search"]["claims"]["unscored"] = ["figD_pending"]  # the synthetic claims'
    out = search.run_search(config, search_synthetic.evaluate)
    dims = search.parse_dimensions(config, config["reconstruction_search"]["dimensions"])
    candidates = pd.read_csv(io.StringIO(out["candidates"].to_csv(index=False)),
                             dtype={d.name: str for d in dims if not d.numeric})
    return candidates, out["summary"], dims


def _other_figures():
    """Fig. 1, the sweep, the search's figures and the rule graph."""
    from aeroservo.tools.rulegraph import rule_graph_plot
    from aeroservo.figures.schematic import aircraft_schematic_plot
    from aeroservo.figures.search_plots import (search_claims_plot, search_never_reproduced_plot,
                                        search_score_by_dimension_plot)
    sweep = _reference("assumption_sweep", dtype={"value": str}, keep_default_na=False, na_values=[""])
    edges = [("cost_grid", "figures_paper"), ("airfoil_tailoring", "figures_paper"), ("figures_paper", "report"),
             ("assumption_variants", "assumption_sweep"), ("assumption_sweep", "report")]
    shown = lambda c: list(c.loc[c["stage"] == "full", "candidate"].head(5)) + ["default"]  # noqa: E731
    return {
        "fig01": lambda: aircraft_schematic_plot(Aircraft()),
        "assumption_sweep": lambda: plots.assumption_sweep_plot(
            sweep, title="What the paper did not state: how each assumption moves the key results"),
        "search_claims": lambda: search_claims_plot(_synthetic_search()[0], shown(_synthetic_search()[0])),
        "search_score_by_dimension": lambda: search_score_by_dimension_plot(*_synthetic_search()[::2]),
        "search_never_reproduced": lambda: search_never_reproduced_plot(_synthetic_search()[1]),
        "rulegraph": lambda: rule_graph_plot(edges, title="The pipeline's rules (snakemake --rulegraph; target `all` "
                                                          "not drawn)"),
    }


_PIPELINE = {**_paper_figures(), **{f"study {k}": v for k, v in _paper_figures(STUDY).items()
                                     if k in ("fig05", "fig06", "fig07")},
             **_answer_figures(), **_other_figures()}


def test_search_figures_show_claim_ids_as_typed():
    from aeroservo.figures.search_plots import search_claims_plot
    candidates = _synthetic_search()[0]
    renamed = candidates.rename(columns=lambda c: c.replace(": ", "_a_e: ", 1) if c.endswith(": verdict")
                                or c.endswith(": discrepancy [-]") else c)
    fig = search_claims_plot(renamed, ["default"])
    fig.draw_without_rendering()
    labels = fig.axes[0].get_yticklabels()
    assert [t.get_text() for t in labels] == [c[: -len(": verdict")] for c in renamed if c.endswith(": verdict")]
    assert all(t.get_text().endswith("_a_e") and style.ID_FONT in t.get_fontfamily() for t in labels)




def _unshown_tick_labels(fig):
    """Tick labels matplotlib keeps but does not draw: those of ticks outside their axis' view."""
    hidden = set()
    for ax in fig.axes:
        for axis in (ax.xaxis, ax.yaxis):
            lo, hi = sorted(axis.get_view_interval())
            tol = 1e-9 * max(abs(lo), abs(hi), 1.0)
            for tick in [*axis.get_major_ticks(), *axis.get_minor_ticks()]:
                if not lo - tol <= tick.get_loc() <= hi + tol:
                    hidden |= {id(tick.label1), id(tick.label2)}
    return hidden


def _clipped_texts(fig):
    """Visible texts (titles, labels, tick labels, legends, annotations) reaching outside the drawn figure."""
    inside = fig.bbox.padded(1.0)  # a pixel of rounding
    hidden = _unshown_tick_labels(fig)
    clipped = []
    for text in fig.findobj(matplotlib.text.Text):
        if text.get_visible() and text.get_text().strip() and id(text) not in hidden:
            box = text.get_window_extent()
            if not (inside.x0 <= box.x0 and box.x1 <= inside.x1 and inside.y0 <= box.y0 and box.y1 <= inside.y1):
                clipped.append(text.get_text())
    return clipped


def test_every_figure_of_the_report_is_tested():
    figures = yaml.safe_load((ROOT / "paper" / "figures.yaml").read_text())["figures"]
    shown = {Path(image).stem for figure in figures for image in figure["images"]}
    assert shown <= set(_PIPELINE), sorted(shown - set(_PIPELINE))


@pytest.mark.parametrize("name", list(_PIPELINE))
def test_pipeline_figure_text_fits_legends_clear_and_notation(name):
    fig = _PIPELINE[name]()
    fig.draw_without_rendering()  # once: the checks below read the drawn figure
    if name != "rulegraph":  # a diagram as large as the graph it draws
        assert fig.get_figwidth() in style.WIDTHS.values(), f"{name}: {fig.get_figwidth()} in wide"
    assert _clipped_texts(fig) == [], f"{name}: text outside the figure"
    assert _points_under_legends(fig, draw=False) == [], f"{name}: a legend covers data"
    raw = _raw_identifiers(fig, draw=False)
    assert raw == [], f"{name}: raw identifiers in {raw}"


def test_a_text_past_the_figure_edge_is_caught():
    fig = Figure(figsize=(2.0, 1.0))
    fig.text(0.9, 0.5, "a long text past the edge")
    fig.draw_without_rendering()
    assert _clipped_texts(fig) == ["a long text past the edge"]


def test_figures_are_drawn_in_the_package_style_whatever_the_callers_rcparams():
    assert style.STYLE.is_file()  # found through importlib.resources, as installed
    with matplotlib.rc_context({"font.size": 20.0, "xtick.labelsize": 20.0, "legend.fontsize": 20.0}):
        fig = plots.sensitivity_history_plot(_history(), "Q_theta")
    fig.draw_without_rendering()
    assert {t.get_fontsize() for t in fig.axes[0].get_xticklabels()} == {7.0}
    assert {t.get_fontsize() for t in fig.legends[0].get_texts()} == {7.0}
    assert fig.axes[0].xaxis.label.get_fontsize() == 8.0


def test_cell_ink_contrasts_with_the_cell():
    assert style.ink_on((0.0, 0.0, 0.0, 1.0)) == "white" and style.ink_on((1.0, 1.0, 1.0, 1.0)) == "black"
    assert style.ink_on((0.4, 0.0, 0.12)) == "white"  # RdBu_r's dark red end
    assert style.ink_on((0.96, 0.96, 0.96)) == "black"  # its white middle


def test_saved_pdfs_embed_truetype_fonts_and_are_byte_identical(tmp_path):
    from aeroservo.workflow.adapter import save_figure
    fig = _PIPELINE["fig04"]()
    pdfs = []
    for k in range(2):
        save_figure(fig, tmp_path / f"f{k}.png", tmp_path / f"f{k}.pdf")
        pdfs.append((tmp_path / f"f{k}.pdf").read_bytes())
    assert pdfs[0] == pdfs[1]
    assert b"/FontFile2" in pdfs[0] and b"/Type3" not in pdfs[0]  # TrueType (Type 42), as journals ask
