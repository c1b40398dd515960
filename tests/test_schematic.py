"""Tests for the Fig. 1 model schematic (aeroservo.figures.schematic)."""
import io

import matplotlib

matplotlib.use("Agg")

import numpy as np
import pytest
from matplotlib.figure import Figure

from aeroservo import Aircraft
from aeroservo.figures.schematic import aircraft_schematic_plot, schematic_geometry

LABELS = [r"$\theta$", r"$h$", r"$\alpha_e$", r"$\beta$", r"$\bar{x}$", r"$\bar{x}_t$", r"$b_t$"]


def _texts(fig):
    return [t.get_text() for ax in fig.axes for t in ax.texts]


def _artist(fig, gid):
    ax = fig.axes[0]
    found = [a for a in list(ax.patches) + list(ax.lines) if a.get_gid() == gid]
    assert len(found) == 1, f"expected one artist with gid {gid!r}, found {len(found)}"
    return found[0]


def _xy(artist):
    if hasattr(artist, "get_xy"):
        return np.asarray(artist.get_xy())
    return np.column_stack([artist.get_xdata(), artist.get_ydata()])


def test_returns_figure_with_labels():
    fig = aircraft_schematic_plot(Aircraft())
    assert isinstance(fig, Figure)
    texts = _texts(fig)
    for label in LABELS:
        assert label in texts, label
    for word in ("pivot", "s.c.", "c.g.", "flap hinge"):
        assert word in texts


def test_draws_into_given_axes():
    fig = Figure()
    ax = fig.add_subplot()
    assert aircraft_schematic_plot(Aircraft(), ax=ax) is fig
    assert ax.get_aspect() == 1.0
    assert len(ax.patches) > 0


def test_wing_chord_follows_x_bar():
    for x_bar in (3.0, 5.0, 7.5):
        fig = aircraft_schematic_plot(Aircraft(x_bar=x_bar, x_tail=10.0))
        chord = _xy(_artist(fig, "wing_chord"))
        assert chord[:, 0].min() == pytest.approx(x_bar - 1.0)
        assert chord[:, 0].max() == pytest.approx(x_bar + 1.0)
        wing = _xy(_artist(fig, "wing"))
        assert wing[:, 0].min() == pytest.approx(x_bar - 1.0)
        # the main section stops ahead of the flap hinge; the flap lies aft of it
        hinge = x_bar + Aircraft().airfoil.c
        assert wing[:, 0].max() < hinge
        flap = _xy(_artist(fig, "flap"))
        assert flap[:, 0].max() == pytest.approx(hinge + (1.0 - Aircraft().airfoil.c) * np.cos(np.deg2rad(12)),
                                                 rel=1e-6)


def test_shear_centre_and_cg_positions():
    ac = Aircraft(x_bar=4.0).with_(a_e=0.1)
    fig = aircraft_schematic_plot(ac)
    assert _artist(fig, "shear_centre").center[0] == pytest.approx(4.0 + 0.1)
    assert _artist(fig, "cg").center[0] == pytest.approx(4.0 + 0.1 + ac.airfoil.x_alpha_e)


@pytest.mark.parametrize("tail_ratio", [0.0, 0.3, 0.5])
def test_tail_solid_iff_present(tail_ratio):
    fig = aircraft_schematic_plot(Aircraft(tail_ratio=tail_ratio, x_tail=10.0))
    tail = _artist(fig, "tail")
    strut = _artist(fig, "tail_strut")
    solid = tail_ratio > 0
    for patch in (tail, strut):
        assert (patch.get_linestyle() in ("-", "solid")) is solid
    assert (tail.get_facecolor()[3] > 0) is solid
    assert ("no tail" in _texts(fig)) is (not solid)
    drawn_ratio = tail_ratio if solid else 0.5
    xy = _xy(tail)
    assert xy[:, 0].min() == pytest.approx(10.0 - drawn_ratio)
    assert xy[:, 0].max() == pytest.approx(10.0 + drawn_ratio)


def test_save_png(tmp_path):
    fig = aircraft_schematic_plot(Aircraft(tail_ratio=0.4))
    path = tmp_path / "fig01.png"
    fig.savefig(path, dpi=80)
    assert path.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


def test_deterministic_and_no_pyplot_state():
    import matplotlib.pyplot as plt

    before = plt.get_fignums()
    images = []
    for _ in range(2):
        buf = io.BytesIO()
        aircraft_schematic_plot(Aircraft()).savefig(buf, format="png", dpi=60)
        images.append(buf.getvalue())
    assert images[0] == images[1]
    assert plt.get_fignums() == before


def test_rejects_non_aircraft():
    with pytest.raises(TypeError):
        aircraft_schematic_plot("not an aircraft")


def test_geometry_table_is_what_is_drawn():
    aircraft = Aircraft(x_bar=5.0, x_tail=10.0, tail_ratio=1.5)
    table = schematic_geometry(aircraft).set_index("item")["x_from_pivot [semichords]"]
    af = aircraft.airfoil
    assert table["shear_centre"] == pytest.approx(5.0 + af.a_e)
    assert table["centre_of_gravity"] == pytest.approx(5.0 + af.x_cg)
    assert table["tail_semichord"] == 1.5 and table["tail_mid_chord"] == 10.0
    fig = aircraft_schematic_plot(aircraft)
    chord = _xy(_artist(fig, "wing_chord"))
    assert chord[0, 0] == pytest.approx(table["wing_leading_edge"])
    assert chord[-1, 0] == pytest.approx(table["wing_trailing_edge"])
    assert _artist(fig, "shear_centre").center[0] == pytest.approx(table["shear_centre"])


def test_geometry_rejects_a_non_aircraft():
    with pytest.raises(TypeError, match="Aircraft"):
        schematic_geometry("aircraft")
