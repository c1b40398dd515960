"""The catalogue: one :class:`~aeroservo.paper.claims.records.Claim` record per claim of
``paper/claims.csv`` (:data:`CLAIMS`), in the order the search and the scores list them, and what is
derived from it: which claims are scored, which tables the checks read, which claims a fidelity decides.
"""
from __future__ import annotations

from ...pipeline.catalogue import FINAL_DESIGN_TABLES, HISTORY_TABLES, check_fidelity, closed_loop_table_id
from .boundaries import (
    ENVELOPE_SOURCES, FIG06_OTHER_U_DES, FIG06_U_DES, airfoil_closed, all_close, below_open_loop,
    body_freedom_counts, divergence_below_open_loop, divergence_falls_aft, envelope_runs, forward_gain,
    largest_tail_vs_airfoil, little_gain, long_enough, suppressed, unstable_at_design_speed,
)
from .cost_maps import (
    beyond_divergence, cost_at, cost_peak, low_cost, peak_near, ridge_in_band, ridge_speeds, row_maximum,
    second_region,
)
from .histories import (
    final_change, final_flutter, final_instabilities, final_structure, final_value, first_stable_through,
    first_step, flutter_modes, hump, initial_divergence, initial_objective, initial_objective_and_index,
    last_cycle, moved_to, never_stable_at, sensitivity_grew, stability_lost_again, unstable_first,
)
from .poles_zeros import (
    alpha_zero_moved, channels_near, elastic_pole_real_parts, every_channel_near, lowered,
    open_loop_flutter_change, stabilised, zeros_at_body_freedom_pole, zeros_at_elastic_pole, zeros_separated,
)
from .records import Band, Claim, near, parts
from .tables import AIRCRAFT_HISTORY, AIRFOIL_HISTORY, AIRFOIL_OPEN


def _catalogue(*claims: Claim) -> dict[str, Claim]:
    catalogue = {}
    for claim in claims:
        if claim.id in catalogue:
            raise ValueError(f"claim id {claim.id!r} appears twice")
        catalogue[claim.id] = claim
    return catalogue


_AIRCRAFT_ZEROS = ("fig04_poles_zeros", "fig12_poles_zeros")
_CHANNELS = ("theta", "h", "alpha_e")
_PEAK_WINDOW = {"a_e": (-0.6, -0.2), "U_des": (5.0, 6.8)}
_BY_CONSTRUCTION = ("true by construction: max_cycles = {cycles} (tailoring.{run}.settings) is the paper's own "
                    "count, so a run misses it only by stopping early, which the other history claims see")


#: Every claim, by id.
CLAIMS: dict[str, Claim] = _catalogue(
    Claim("fig02_bff_suppressed", "fig02", ("fig02_crossings",), body_freedom_counts, suppressed),
    Claim("fig02_isolated_airfoil_limit", "fig02", ("fig02_boundaries", "fig02_crossings", AIRFOIL_OPEN),
          largest_tail_vs_airfoil, all_close, reproduced=0.02, qualitative=0.5),
    Claim("fig02_aft_lowers_divergence", "fig02", ("fig02_boundaries",), divergence_falls_aft, parts,
          qualitative=0,
          no_evidence="the same verdict for every reconstruction searched (issue 16): the divergence speed falls "
                      "as the shear centre moves aft whatever the unstated choices"),
    Claim("fig03_peak_elastic", "fig03", ("fig03_cost",), cost_peak, peak_near,
          paper={"a_e": -0.4, "U_des": 6.0}, reproduced={"a_e": 0.1, "U_des": 0.3, "x median": 3},
          qualitative={"x median": 2}, where=_PEAK_WINDOW),
    Claim("fig03_ridge_7_8", "fig03", ("fig03_cost",), ridge_speeds, ridge_in_band,
          paper={"U_des": (7.0, 8.0), "a_e": (-0.45, 0.0)}, reproduced=1.5, where={"U_des": (6.5, 9.5)}),
    Claim("fig05_peak_elastic", "fig05", ("fig05_cost",), cost_peak, peak_near,
          paper={"a_e": -0.4, "U_des": 6.0}, reproduced={"a_e": 0.1, "U_des": 0.3, "x median": 3},
          qualitative={"x median": 2}, where=_PEAK_WINDOW),
    Claim("fig05_second_region_divergence", "fig05", ("fig05_cost", "fig05_open_loop_boundaries"),
          second_region, beyond_divergence, reproduced={"a_e above": -0.1}, where={"U_des": 6.5}),
    Claim("fig05_low_cost_near_midchord", "fig05", ("fig05_cost",), cost_at, low_cost,
          paper={"a_e": 0.0, "U_des": 6.0}, reproduced=1),
    Claim("fig05_udes55_low", "fig05", ("fig05_cost",), row_maximum, low_cost,
          paper={"U_des": 5.5}, reproduced=1, qualitative={"percentile": 75}),
    Claim("fig04_zeros_cluster_flutter", "fig04", ("fig04_poles_zeros",), zeros_at_elastic_pole,
          every_channel_near, paper={"U": 6.0}, reproduced=0.1, qualitative=0.2, where={"channels": _CHANNELS}),
    Claim("fig04_zeros_near_body_freedom", "fig04", ("fig04_poles_zeros",), zeros_at_body_freedom_pole,
          channels_near, reproduced=0.2, qualitative=1, where={"channels": ("h", "alpha_e")}),
    Claim("fig06_envelope_extended", "fig06", ENVELOPE_SOURCES, envelope_runs, long_enough,
          reproduced=5, where={"gain above": 0.05}),
    Claim("fig06_cl_divergence_below_ol", "fig06", (AIRFOIL_OPEN, airfoil_closed(FIG06_U_DES)),
          divergence_below_open_loop, below_open_loop,
          paper={"a_e": 0.0}, qualitative=0.1, where={"U_des": (FIG06_U_DES,)}),
    Claim("fig06_stable_at_design_speed", "fig06",
          (airfoil_closed(FIG06_U_DES), closed_loop_table_id(FIG06_U_DES, "crossings")),
          unstable_at_design_speed, parts, paper={"U": FIG06_U_DES}),
    Claim("fig06_other_design_speeds", "fig06", (AIRFOIL_OPEN, *map(airfoil_closed, FIG06_OTHER_U_DES)),
          divergence_below_open_loop, below_open_loop,
          paper={"U_des": FIG06_OTHER_U_DES}, qualitative=0.1, where={"a_e": 0.0}),
    Claim("fig06_forward_little_benefit", "fig06", ENVELOPE_SOURCES, forward_gain, little_gain,
          reproduced=0.1, where={"forward of": 0.0, "most forward": -0.45}),
    Claim("fig08_mode_stabilised", "fig08", ("fig08_poles_zeros",), elastic_pole_real_parts, stabilised,
          paper={"a_e": -0.2}, where={"from a_e": -0.4, "U": 7.0}),
    Claim("fig08_alpha_zero_moves_left", "fig08", ("fig08_poles_zeros",), alpha_zero_moved, parts,
          paper={"a_e": -0.2}, reproduced={"x farther": 5, "left": 0.1}, qualitative=1,
          where={"from a_e": -0.4, "U": 6.0}),
    Claim("fig07_initial_objective", "fig07", (AIRFOIL_HISTORY,), initial_objective, near,
          paper=7.0, step=1.0, initial_cycle_only=True),
    Claim("fig07_first_step", "fig07", (AIRFOIL_HISTORY,), first_step, parts,
          paper={"a_e": "up", "U_des": "down"}, qualitative=1),
    Claim("fig07_second_flutter_mode", "fig07", (AIRFOIL_HISTORY,), stability_lost_again, near,
          paper=5, step=1, qualitative=Band(), where={"U": 7.0}),
    Claim("fig07_stable_7_8_by_cycle_7", "fig07", (AIRFOIL_HISTORY,), first_stable_through, near,
          paper=7, step=1, qualitative=Band(0), where={"U": 8.0}),
    Claim("fig07_9_unreachable", "fig07", (AIRFOIL_HISTORY,), never_stable_at, parts,
          where={"U": 9.0}),
    Claim("fig07_stopped_cycle_11", "fig07", (AIRFOIL_HISTORY,), last_cycle, near,
          paper=11, step=1, qualitative=Band(), no_evidence=_BY_CONSTRUCTION.format(cycles=11, run="airfoil")),
    Claim("fig07_final_a_e", "fig07", (AIRFOIL_HISTORY,), final_value, near,
          paper=-0.189, reproduced=0.02, qualitative=Band(-0.4), where={"parameter": "a_e"}),
    Claim("fig07_final_udes", "fig07", (AIRFOIL_HISTORY,), final_change, near,
          paper=0.0, reproduced=0.1, qualitative=0.5, where={"parameter": "U_des"}),
    Claim("fig09_final_two_flutter_modes", "fig09", (AIRFOIL_HISTORY,), final_instabilities, flutter_modes,
          reproduced=2),
    Claim("fig10_initial_objective", "fig10", (AIRCRAFT_HISTORY,), initial_objective_and_index, unstable_first,
          paper=4.0, step=1.0, qualitative=5.0, where={"F_s at": 5.0}, initial_cycle_only=True),
    Claim("fig10_stable_6_by_cycle_12", "fig10", (AIRCRAFT_HISTORY,), first_stable_through, near,
          paper=12, step=1, qualitative=Band(0), where={"U": 6.0}),
    Claim("fig10_stable_7_by_cycle_16", "fig10", (AIRCRAFT_HISTORY,), first_stable_through, near,
          paper=16, step=1, qualitative=Band(0), where={"U": 7.0}),
    Claim("fig10_stopped_cycle_19", "fig10", (AIRCRAFT_HISTORY,), last_cycle, near,
          paper=19, step=1, qualitative=Band(), no_evidence=_BY_CONSTRUCTION.format(cycles=19, run="aircraft")),
    Claim("fig11_q_theta_more_effective", "fig11", (AIRCRAFT_HISTORY,), sensitivity_grew, parts,
          qualitative=1, where={"cycles": (7, 9), "U": (4.0, 5.0)}),
    Claim("fig12_modified_structure", "fig12", (AIRCRAFT_HISTORY,), final_structure, moved_to,
          paper={"x_bar": 4.5, "a_e": -0.5}, reproduced={"x_bar": 0.1, "a_e": 0.03},
          qualitative={"x_bar": "down", "a_e": "down"}),
    Claim("fig12_open_loop_flutter_lowered", "fig12", _AIRCRAFT_ZEROS, open_loop_flutter_change, lowered,
          reproduced=0.05, qualitative=0.05),
    Claim("fig12_zeros_separated", "fig12", _AIRCRAFT_ZEROS, zeros_separated, parts,
          qualitative=1, where={"U": 6.0, "channels": _CHANNELS}),
    Claim("fig13_final_flutter_7_04", "fig13", (AIRCRAFT_HISTORY,), final_flutter, near,
          paper=7.04, reproduced=0.1, qualitative=0.5),
    Claim("fig13_hump_near_5", "fig13", (AIRCRAFT_HISTORY,), hump, parts,
          paper={"U": 5.0}, reproduced={"onset": 0.5, "sigma_max": 1.0}),
    Claim("fig13_initial_divergence_4_5", "fig13", (AIRCRAFT_HISTORY,), initial_divergence, parts,
          paper={"U": (4.0, 5.0)}, qualitative=1, initial_cycle_only=True),
)


def scored_claims(ids=None) -> tuple[str, ...]:
    """The claims that carry evidence (:attr:`Claim.no_evidence` empty), in catalogue order.

    Parameters
    ----------
    ids : iterable of str, optional
        Restrict to these claim ids; default every claim.
    """
    wanted = set(CLAIMS) if ids is None else set(ids)
    return tuple(c.id for c in CLAIMS.values() if c.id in wanted and not c.no_evidence)


def source_tables() -> list[str]:
    """Every table id any check reads, sorted.

    Returns
    -------
    list of str
        Table ids (e.g. ``"fig03_cost"``).
    """
    return sorted({name for claim in CLAIMS.values() for name in claim.sources})


def claims_at(fidelity: str) -> tuple[str, ...]:
    """Ids of the claims the tables of ``fidelity`` decide (:func:`aeroservo.pipeline.evaluation.claim_tables`).

    Derived from what each check reads: at ``"screen"`` no table made from a tailoring run's
    final design, and of the tailoring histories cycle 0 only (:attr:`Claim.initial_cycle_only`).

    Parameters
    ----------
    fidelity : {"screen", "full"}

    Returns
    -------
    tuple of str
        In catalogue order (:data:`CLAIMS`).
    """
    if check_fidelity(fidelity) == "full":
        return tuple(CLAIMS)
    histories = set(HISTORY_TABLES.values())

    def screenable(claim: Claim) -> bool:
        return (not set(claim.sources) & set(FINAL_DESIGN_TABLES)
                and (claim.initial_cycle_only or not set(claim.sources) & histories))

    return tuple(claim.id for claim in CLAIMS.values() if screenable(claim))
