"""Plot functions: data in, Figure out; failures are marked, not dropped."""
import numpy as np
import pandas as pd
from matplotlib.figure import Figure

from aeroservo import plots


def _cost_frame(failed=()):
    a, U = np.meshgrid([-0.4, -0.2, 0.0], [4.0, 5.0, 6.0], indexing="ij")
    frame = pd.DataFrame({"a_e [-]": a.ravel(), "U_des [-]": U.ravel(), "J [-]": 1.0 + a.ravel() ** 2 + U.ravel(),
                          "status": "ok"})
    for i in failed:
        frame.loc[i, ["J [-]", "status"]] = [np.nan, "uncontrollable_unstable_mode"]
    return frame


def test_cost_contours_mark_failed_points():
    fig = plots.cost_contour_plot(_cost_frame(failed=[4]))
    assert isinstance(fig, Figure)
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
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
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert "unverified h" in labels


def test_envelope_plot_draws_the_exact_flutter_speed_and_its_difference():
    summary = pd.DataFrame({"a_e [-]": [-0.4, -0.2], "U_divergence [-]": [14.1, 8.2], "U_flutter [-]": [6.0, 7.2]})
    exact = pd.DataFrame({"a_e [-]": [-0.4, -0.2], "U_flutter_exact [-]": [6.06, 7.3],
                          "U_flutter_jones [-]": [6.0, 7.2], "difference [-]": [-0.06, -0.1], "status": "ok"})
    plain = plots.envelope_plot([("open loop", summary, None, "-")])
    assert len(plain.axes) == 1
    fig = plots.envelope_plot([("open loop", summary, None, "-")], exact=exact)
    assert len(fig.axes) == 2
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert any("exact Theodorsen" in s for s in labels)
    np.testing.assert_array_equal(fig.axes[1].lines[0].get_ydata(), [-0.06, -0.1])
