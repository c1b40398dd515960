"""Fig. 1 of the paper, drawn from an :class:`~aeroservo.physics.models.Aircraft`'s own geometry.

The four-degree-of-freedom model is a rigid fuselage free only in pitch ``theta`` about a
pivot, a wing held at its shear centre by a plunge spring (``h``) and a torsion spring
(``alpha_e``), with a trailing-edge flap (``beta``), and a rigid tail for pitch
stabilisation. Everything is drawn to scale along the body axis in wing semichords ``b``
(flow from left to right, pivot at the origin); heights (wing and tail stand-off above the
fuselage) and symbol sizes are schematic. Positive senses follow the model: ``h`` down,
``theta`` and ``alpha_e`` nose up, ``beta`` trailing edge down (all clockwise here).

Artists that tests or callers may want to find carry a ``gid``: ``"wing"``, ``"flap"``,
``"wing_chord"`` (undeflected chord, from ``x_bar - 1`` to ``x_bar + 1``), ``"tail"``,
``"tail_strut"``, ``"fuselage"``, ``"pivot"``, ``"shear_centre"``, ``"cg"``, ``"flap_hinge"``,
``"plunge_spring"``, ``"torsion_spring"``.
"""
from __future__ import annotations

import numpy as np
import pandas as pd
from matplotlib.figure import Figure
from matplotlib.patches import Circle, FancyArrowPatch, Polygon, Rectangle, Wedge

from ..physics.models import Aircraft
from .style import figure_size, styled

__all__ = ["aircraft_schematic_plot", "schematic_geometry"]

# Schematic (not to scale) vertical layout and symbol sizes [wing semichords].
_Y_WING = 1.85  # wing chord line above the fuselage axis
_Y_TAIL = 0.7  # tail chord line above the fuselage axis
_BEAM_HALF = 0.06  # fuselage half-depth
_THICKNESS = 0.12  # NACA 00xx thickness ratio of the drawn sections
_BETA_DRAW = np.deg2rad(12.0)  # drawn flap deflection
_GHOST_TAIL_RATIO = 0.5  # nominal tail size drawn when tail_ratio == 0
_Y_DIM_WING = -0.78  # dimension line for x_bar
_Y_DIM_TAIL = -1.22  # dimension line for x_tail

_INK = "0.1"
_WING_FILL = "#dbe6f2"
_FLAP_FILL = "#f4dcc4"
_TAIL_FILL = "#dde9d8"
_ACCENT = "#b2182b"  # degree-of-freedom arrows
_DIM = "0.35"
_FONT = 8  # the style's text size (aeroservo.mplstyle); symbols a little larger


def _naca_half_thickness(s, t=_THICKNESS):
    """Half-thickness of a NACA 00xx section over chord at chordwise fraction ``s``."""
    s = np.asarray(s, dtype=float)
    return 5.0 * t * (0.2969 * np.sqrt(s) - 0.1260 * s - 0.3516 * s**2 + 0.2843 * s**3 - 0.1036 * s**4)


def _section(x_mid, half_chord, y, x_from=None, x_to=None, n=80):
    """Closed outline (upper surface forward-to-aft, lower back) of a symmetric section.

    Restricted to ``x_from <= x <= x_to`` (absolute positions).
    """
    le, te = x_mid - half_chord, x_mid + half_chord
    x0 = le if x_from is None else max(le, x_from)
    x1 = te if x_to is None else min(te, x_to)
    s0, s1 = np.clip([(x0 - le) / (2 * half_chord), (x1 - le) / (2 * half_chord)], 0.0, 1.0)
    if s0 == 0.0:  # cosine spacing clusters points at the nose
        s = (1 - np.cos(np.linspace(0.0, np.arccos(1 - 2 * s1), n))) / 2
    else:
        s = np.linspace(s0, s1, n)
    x = le + 2 * half_chord * s
    x[0], x[-1] = x0, x1
    z = 2 * half_chord * _naca_half_thickness(s)
    upper = np.column_stack([x, y + z])
    lower = np.column_stack([x[::-1], y - z[::-1]])
    return np.vstack([upper, lower])


def _rotate(points, centre, angle):
    """Rotate points counter-clockwise by ``angle`` [rad] about ``centre``."""
    c, s = np.cos(angle), np.sin(angle)
    d = np.asarray(points, dtype=float) - centre
    return np.column_stack([c * d[:, 0] - s * d[:, 1], s * d[:, 0] + c * d[:, 1]]) + centre


def _zigzag(x, y0, y1, n_coils=5, width=0.11, lead=0.09):
    """Vertical zig-zag spring from ``y0`` up to ``y1`` at abscissa ``x``."""
    ys = np.linspace(y0 + lead, y1 - lead, 2 * n_coils + 1)
    xs = np.full_like(ys, x)
    xs[1:-1:2] += width
    xs[2:-1:2] -= width
    return np.concatenate([[x], xs, [x]]), np.concatenate([[y0], ys, [y1]])


def _spiral(centre, r_in, r_out, turns=2.25, start=np.pi / 2, n=240):
    """Archimedean spiral (clock spring) from ``r_in`` to ``r_out``."""
    phi = np.linspace(0.0, 2 * np.pi * turns, n)
    r = r_in + (r_out - r_in) * phi / phi[-1]
    ang = start + phi
    return centre[0] + r * np.cos(ang), centre[1] + r * np.sin(ang)


def _arc_arrow(ax, centre, radius, deg_from, deg_to, label=None, label_deg=None, label_pad=0.16,
               color=_ACCENT, lw=1.3, zorder=6, **text_kw):
    """Curved arrow along a circle (degrees measured counter-clockwise from +x)."""
    a0, a1 = np.deg2rad(deg_from), np.deg2rad(deg_to)
    cx, cy = centre
    arrow = FancyArrowPatch(
        (cx + radius * np.cos(a0), cy + radius * np.sin(a0)),
        (cx + radius * np.cos(a1), cy + radius * np.sin(a1)),
        connectionstyle=f"arc3,rad={np.tan((a1 - a0) / 4):.6f}",
        arrowstyle="-|>,head_length=5,head_width=2.6", color=color, lw=lw, zorder=zorder,
        shrinkA=0, shrinkB=0,
    )
    ax.add_patch(arrow)
    if label is not None:
        am = np.deg2rad((deg_from + deg_to) / 2 if label_deg is None else label_deg)
        r = radius + label_pad
        ax.text(cx + r * np.cos(am), cy + r * np.sin(am), label, color=color, fontsize=_FONT + 2,
                ha="center", va="center", zorder=zorder, **text_kw)
    return arrow


def _dimension(ax, x0, x1, y, label, ext_from=(None, None)):
    """Horizontal dimension line between ``x0`` and ``x1`` at height ``y``, label above it."""
    ax.add_patch(FancyArrowPatch((x0, y), (x1, y), arrowstyle="<|-|>,head_length=5,head_width=2.2",
                                 color=_DIM, lw=0.9, shrinkA=0, shrinkB=0, zorder=2))
    for x, y_start in zip((x0, x1), ext_from):
        if y_start is not None:
            ax.plot([x, x], [y_start, y - 0.09], color=_DIM, lw=0.6, zorder=1, solid_capstyle="butt")
    ax.text(0.5 * (x0 + x1), y + 0.03, label, ha="center", va="bottom", fontsize=_FONT + 1,
            color=_INK, zorder=3, bbox=dict(boxstyle="square,pad=0.08", fc="white", ec="none"))


def _cg_symbol(ax, x, y, r, gid="cg"):
    """Quartered-disc centre-of-gravity symbol."""
    ax.add_patch(Circle((x, y), r, fc="white", ec=_INK, lw=0.9, zorder=9, gid=gid))
    for t0 in (0.0, 180.0):
        ax.add_patch(Wedge((x, y), r, t0, t0 + 90.0, fc=_INK, ec="none", zorder=9))


def _fit_limits(ax, xlim, ylim):
    """Set limits containing ``xlim``, ``ylim`` whose ratio matches the axes box (centred)."""
    bbox = ax.get_position()
    w_in, h_in = ax.figure.get_size_inches()
    box_ratio = (bbox.height * h_in) / (bbox.width * w_in)
    (x0, x1), (y0, y1) = xlim, ylim
    if (y1 - y0) / (x1 - x0) < box_ratio:
        pad = 0.5 * ((x1 - x0) * box_ratio - (y1 - y0))
        y0, y1 = y0 - pad, y1 + pad
    else:
        pad = 0.5 * ((y1 - y0) / box_ratio - (x1 - x0))
        x0, x1 = x0 - pad, x1 + pad
    ax.set_xlim(x0, x1)
    ax.set_ylim(y0, y1)


def _stations(aircraft: Aircraft) -> dict[str, float]:
    """Positions along the body axis [semichords aft of the pivot] and the two lengths drawn."""
    if not isinstance(aircraft, Aircraft):
        raise TypeError(f"aircraft must be an Aircraft, got {type(aircraft).__name__}")
    af, xb = aircraft.airfoil, float(aircraft.x_bar)
    return {"pivot": 0.0, "wing_leading_edge": xb - 1.0, "wing_mid_chord": xb,
            "shear_centre": xb + float(af.a_e), "centre_of_gravity": xb + float(af.x_cg),
            "flap_hinge": xb + float(af.c), "wing_trailing_edge": xb + 1.0,
            "tail_mid_chord": float(aircraft.x_tail), "tail_semichord": float(aircraft.tail_ratio),
            "body_gyration": float(aircraft.body_gyration)}


def schematic_geometry(aircraft: Aircraft) -> pd.DataFrame:
    """The geometry :func:`aircraft_schematic_plot` draws, as a table (Fig. 1's data file).

    Parameters
    ----------
    aircraft : Aircraft
        The model drawn.

    Returns
    -------
    DataFrame
        Columns ``item`` and ``x_from_pivot [semichords]``: pivot, wing leading edge, mid-chord,
        shear centre, centre of gravity, flap hinge and trailing edge, tail mid-chord (positions
        aft of the pivot), then the tail semichord ``b_t/b`` and the body radius of gyration
        (lengths) [wing semichords].
    """
    return pd.DataFrame(list(_stations(aircraft).items()), columns=["item", "x_from_pivot [semichords]"])


def _draw_fuselage(ax, xt, bt) -> None:
    """Fuselage (slender rigid beam) reaching past the tail, and the pivot with theta."""
    x_beam_end = xt + 0.35 * bt
    ax.add_patch(Rectangle((-0.55, -_BEAM_HALF), x_beam_end + 0.55, 2 * _BEAM_HALF, fc="0.55", ec=_INK,
                           lw=0.9, zorder=3, gid="fuselage"))
    tri = np.array([[0.0, 0.0], [-0.2, -0.34], [0.2, -0.34]])
    ax.add_patch(Polygon(tri, closed=True, fc="white", ec=_INK, lw=1.0, zorder=2, gid="pivot"))
    ax.plot([-0.32, 0.32], [-0.34, -0.34], color=_INK, lw=1.1, zorder=2)
    for xh in np.linspace(-0.28, 0.32, 6):
        ax.plot([xh, xh - 0.09], [-0.34, -0.43], color=_INK, lw=0.7, zorder=2)
    ax.add_patch(Circle((0.0, 0.0), 0.055, fc="white", ec=_INK, lw=1.0, zorder=4))
    _arc_arrow(ax, (0.0, 0.0), 0.42, 145.0, 35.0, label=r"$\theta$", label_deg=90.0, label_pad=0.15)
    ax.text(-0.42, -0.28, "pivot", ha="right", va="center", fontsize=_FONT - 1, color=_INK)


def _draw_free_stream(ax, xb, yw) -> None:
    """Free-stream arrow U ahead of the wing."""
    x_u = min(xb - 1.0 - 0.4, 2.3)  # ahead of the wing
    ax.add_patch(FancyArrowPatch((x_u - 1.2, yw), (x_u, yw), arrowstyle="-|>,head_length=7,head_width=3",
                                 color="0.45", lw=1.2, shrinkA=0, shrinkB=0))
    ax.text(x_u - 0.6, yw + 0.1, r"$U$", ha="center", va="bottom", fontsize=_FONT + 1, color="0.3")


def _draw_wing(ax, af, xb, yw, x_hinge) -> None:
    """Wing main section up to the flap, the deflected flap, the chord line and beta."""
    half_t_hinge = 2 * _naca_half_thickness((1 + af.c) / 2)  # at the hinge [semichords]
    r_nose = max(half_t_hinge, 0.02)
    gap = 0.018
    main = _section(xb, 1.0, yw, x_to=x_hinge - r_nose - gap)
    ax.add_patch(Polygon(main, closed=True, fc=_WING_FILL, ec=_INK, lw=1.1, zorder=5, gid="wing"))
    aft = _section(xb, 1.0, yw, x_from=x_hinge, n=40)
    n_half = len(aft) // 2
    upper, lower = aft[:n_half], aft[n_half:]
    nose_ang = np.linspace(np.pi / 2, 3 * np.pi / 2, 25)
    nose = np.column_stack([x_hinge + r_nose * np.cos(nose_ang), yw + r_nose * np.sin(nose_ang)])
    flap = np.vstack([nose, lower[::-1][1:], upper[::-1][1:]])  # nose top->bottom, lower to TE, upper back
    flap = _rotate(flap, np.array([x_hinge, yw]), -_BETA_DRAW)
    ax.add_patch(Polygon(flap, closed=True, fc=_FLAP_FILL, ec=_INK, lw=1.1, zorder=5, gid="flap"))
    ax.add_patch(Circle((x_hinge, yw), 0.028, fc="white", ec=_INK, lw=0.8, zorder=8, gid="flap_hinge"))
    # undeflected chord (reference for beta), leading to trailing edge
    ax.plot([xb - 1.0, xb + 1.0], [yw, yw], color="0.4", lw=0.6, ls=(0, (6, 2, 1, 2)), zorder=6,
            gid="wing_chord")
    # beta: rotation sense of the flap about its hinge (trailing edge down)
    flap_len = 1.0 - af.c
    _arc_arrow(ax, (x_hinge, yw), flap_len + 0.14, 28.0, -34.0, label=r"$\beta$", label_deg=-3.0,
               label_pad=0.17)
    ax.annotate("flap hinge", xy=(x_hinge, yw - 0.03), xytext=(x_hinge + 0.15, yw - 0.62),
                ha="left", va="center", fontsize=_FONT - 1, color=_INK, zorder=7,
                arrowprops=dict(arrowstyle="-", color="0.3", lw=0.6, shrinkA=1, shrinkB=2))


def _draw_springs(ax, x_sc, yw) -> None:
    """Plunge and torsion springs at the shear centre, with the h and alpha_e arrows."""
    y_carriage = yw - 0.42
    zx, zy = _zigzag(x_sc, _BEAM_HALF, y_carriage, n_coils=4)
    ax.plot(zx, zy, color=_INK, lw=1.0, zorder=4, gid="plunge_spring", solid_joinstyle="miter")
    ax.plot([x_sc - 0.15, x_sc + 0.15], [y_carriage, y_carriage], color=_INK, lw=2.0, zorder=4,
            solid_capstyle="butt")
    r_coil, turns = 0.17, 1.6
    # clock spring about the shear centre, its outer end at the bottom, leading to the carriage
    sx, sy = _spiral((x_sc, yw), 0.05, r_coil, turns=turns, start=-np.pi / 2 - 2 * np.pi * turns)
    ax.plot(np.concatenate([sx, [x_sc, x_sc]]), np.concatenate([sy, [yw - r_coil, y_carriage]]),
            color=_INK, lw=0.95, zorder=7, gid="torsion_spring")
    ax.add_patch(Circle((x_sc, yw), 0.035, fc=_INK, ec=_INK, zorder=8, gid="shear_centre"))
    # degree-of-freedom arrows: h (down) beside the plunge spring, alpha_e (nose up) above
    ax.add_patch(FancyArrowPatch((x_sc - 0.36, y_carriage + 0.05), (x_sc - 0.36, y_carriage - 0.5),
                                 arrowstyle="-|>,head_length=5,head_width=2.6", color=_ACCENT, lw=1.3,
                                 shrinkA=0, shrinkB=0, zorder=6))
    ax.text(x_sc - 0.44, y_carriage - 0.22, r"$h$", ha="right", va="center", color=_ACCENT,
            fontsize=_FONT + 2)
    _arc_arrow(ax, (x_sc, yw), 0.5, 140.0, 40.0, label=r"$\alpha_e$", label_deg=90.0, label_pad=0.17)


def _draw_centre_of_gravity(ax, x_cg, x_sc, yw) -> None:
    """Centre-of-gravity symbol and the s.c./c.g. labels."""
    _cg_symbol(ax, x_cg, yw, 0.06)
    # labels with leader lines: s.c. below-left (clear of the h arrow), c.g. above on its own
    # side of the shear centre, passing under the alpha_e arrow
    ax.annotate("s.c.", xy=(x_sc, yw), xytext=(x_sc - 0.62, yw - 0.3), fontsize=_FONT - 1, color=_INK,
                ha="right", va="center", zorder=7,
                arrowprops=dict(arrowstyle="-", color="0.3", lw=0.6, shrinkA=1, shrinkB=2))
    cg_aft = x_cg >= x_sc
    x_cg_txt = max(x_cg, x_sc + 0.2) + 0.62 if cg_aft else min(x_cg, x_sc - 0.2) - 0.62
    ax.annotate("c.g.", xy=(x_cg, yw), xytext=(x_cg_txt, yw + 0.34), fontsize=_FONT - 1,
                color=_INK, ha="left" if cg_aft else "right", va="center", zorder=7,
                arrowprops=dict(arrowstyle="-", color="0.3", lw=0.6, shrinkA=1, shrinkB=4))


def _draw_tail(ax, xt, bt, yt, has_tail) -> None:
    """Tail rigidly attached to the body, or its ghost (dashed) when ``has_tail`` is False."""
    tail_style = dict(ls="-", alpha=1.0) if has_tail else dict(ls=(0, (4, 2.5)), alpha=0.55)
    tail_ec = _INK if has_tail else "0.45"
    tail_fc = _TAIL_FILL if has_tail else "none"
    strut = np.array([[xt - 0.45 * bt - 0.12, _BEAM_HALF], [xt, yt - 0.02], [xt + 0.45 * bt + 0.12, _BEAM_HALF]])
    ax.add_patch(Polygon(strut, closed=False, fill=False, ec=tail_ec, lw=1.6 if has_tail else 1.0, zorder=3,
                         gid="tail_strut", joinstyle="round", **tail_style))
    ax.add_patch(Polygon(_section(xt, bt, yt), closed=True, fc=tail_fc, ec=tail_ec, lw=1.1, zorder=5,
                         gid="tail", **tail_style))
    ax.add_patch(Circle((xt, yt), 0.03, fc=tail_ec, ec="none", zorder=6, alpha=tail_style["alpha"]))
    _dimension(ax, xt, xt + bt, yt + 0.3, r"$b_t$", ext_from=(yt + 0.05, yt + 0.02))
    if not has_tail:
        ax.text(xt, yt + 0.72, "no tail", ha="center", va="bottom", fontsize=_FONT, color="0.35",
                style="italic")


@styled
def aircraft_schematic_plot(aircraft: Aircraft, ax=None) -> Figure:
    """Draw Fig. 1 (the 4-DOF aeroservoelastic model) from ``aircraft``'s geometry.

    Parameters
    ----------
    aircraft : Aircraft
        Supplies ``x_bar``, ``x_tail``, ``tail_ratio`` and the wing section's ``a_e``
        (shear centre), ``c`` (flap hinge) and centre of gravity. With ``tail_ratio == 0``
        the tail is drawn ghosted (dashed, nominal ratio 0.5) and marked "no tail".
    ax : matplotlib.axes.Axes, optional
        Axes to draw into; by default a new page-wide ``Figure`` (7 x 2.45 in) is created
        without pyplot, so no global state is touched.

    Returns
    -------
    matplotlib.figure.Figure
        The figure holding the drawing (``ax.figure`` when ``ax`` is given).
    """
    at = _stations(aircraft)
    if ax is None:
        fig = Figure(figsize=figure_size("page", 2.45))
        ax = fig.add_axes((0.005, 0.01, 0.99, 0.98))
    else:
        fig = ax.figure

    af = aircraft.airfoil
    xb, xt = at["wing_mid_chord"], at["tail_mid_chord"]
    has_tail = at["tail_semichord"] > 0
    bt = at["tail_semichord"] if has_tail else _GHOST_TAIL_RATIO
    x_sc, x_cg, x_hinge = at["shear_centre"], at["centre_of_gravity"], at["flap_hinge"]
    yw, yt = _Y_WING, _Y_TAIL

    _draw_fuselage(ax, xt, bt)
    _draw_free_stream(ax, xb, yw)
    _draw_wing(ax, af, xb, yw, x_hinge)
    _draw_springs(ax, x_sc, yw)
    _draw_centre_of_gravity(ax, x_cg, x_sc, yw)
    _draw_tail(ax, xt, bt, yt, has_tail)

    # ---- dimensions from the pivot ----------------------------------------------------------
    _dimension(ax, 0.0, xb, _Y_DIM_WING, r"$\bar{x}$", ext_from=(-0.48, yw - 0.03))
    _dimension(ax, 0.0, xt, _Y_DIM_TAIL, r"$\bar{x}_t$", ext_from=(-0.48, yt - 0.02))
    ax.text(0.005, 0.985, "lengths in wing semichords $b$, to scale along the body axis",
            transform=ax.transAxes, ha="left", va="top", fontsize=_FONT - 1.5, color="0.4")

    # ---- frame: limits padded to the axes box so that equal aspect needs no adjustment ----
    _fit_limits(ax, (-1.25, max(xt + bt + 0.45, xb + 1.0 + 0.9)), (_Y_DIM_TAIL - 0.3, yw + 0.9))
    ax.set_aspect("equal", adjustable="box")
    ax.set_axis_off()
    return fig
