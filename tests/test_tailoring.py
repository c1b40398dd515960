"""The design cycle of Eq. 14: the LP step, settings validation and short airfoil runs."""
import re
import time

import numpy as np
import pytest

from aeroservo import Aircraft, Airfoil, PolynomialStateSpace
from aeroservo.physics.models import DesignRange, design_ranges
from aeroservo.design.sensitivity import check_design
from aeroservo.physics.stability import SWEEP_POINTS
from aeroservo.design.tailoring import (OBJECTIVE_RULES, TailoringSettings, classify_speed, next_move_limits,
                                 objective_index, parse_settings, solve_design_lp, tailor, validate_settings)

START = {"a_e": -0.4, "U_des": 6.0}
SPEEDS = list(range(2, 11))


def airfoil_settings(**changes):
    s = {
        "speeds": SPEEDS,
        "parameters": ["a_e", "U_des"],
        "bounds": {"a_e": [-0.6, 0.2], "U_des": [3.0, 9.0]},
        "move_limits": {"a_e": 0.02, "U_des": 0.25},
        "max_cycles": 3,
        "weighting": "omega_h",
        "time_unit": "seconds",
    }
    s.update(changes)
    return s


# ------------------------------------------------------------------------------------------
# The LP step on hand-built linear problems
# ------------------------------------------------------------------------------------------

BIG = [(-10.0, 10.0), (-10.0, 10.0)]


def test_lp_known_optimum_with_active_constraint_and_move_limit():
    # min -dp1 - 2 dp2  s.t. -0.5 + dp1 + dp2 <= 0, |dp| <= 1  ->  dp = (-0.5, 1), objective -1.5
    lp = solve_design_lp([0.0, 0.0], [-1.0, -2.0], [(-0.5, [1.0, 1.0])], BIG, [1.0, 1.0], [True, True],
                         names=["x", "y"], constraint_labels=["g"])
    assert lp.status == "optimal"
    np.testing.assert_allclose(lp.dp, [-0.5, 1.0], atol=1e-9)
    assert lp.predicted == pytest.approx(-1.5)
    assert "g" in lp.active and "move dy=+1" in lp.active
    assert lp.max_violation <= 1e-9


def test_lp_respects_side_constraints():
    # p2 = 0.9 with p2 <= 1: dp2 <= 0.1, then the constraint leaves dp1 <= 0.4
    lp = solve_design_lp([0.0, 0.9], [-1.0, -2.0], [(-0.5, [1.0, 1.0])], [(-10, 10), (-10, 1.0)],
                         [1.0, 1.0], [True, True], names=["x", "y"], constraint_labels=["g"])
    np.testing.assert_allclose(lp.dp, [0.4, 0.1], atol=1e-9)
    assert "y at upper bound 1" in lp.active and "g" in lp.active


def test_lp_frozen_parameter_does_not_move():
    lp = solve_design_lp([0.0, 0.0], [-1.0, -2.0], [(-0.5, [1.0, 1.0])], BIG, [1.0, 1.0], [True, False])
    np.testing.assert_allclose(lp.dp, [0.5, 0.0], atol=1e-9)
    none = solve_design_lp([0.0, 0.0], [-1.0, -2.0], [], BIG, [1.0, 1.0], [False, False])
    assert none.status == "no_free_parameters" and np.all(none.dp == 0)


def test_lp_without_constraints_goes_to_the_move_limits():
    lp = solve_design_lp([0.0, 0.0], [3.0, -0.5], [], BIG, [0.02, 0.25], [True, True])
    np.testing.assert_allclose(lp.dp, [-0.02, 0.25])


def test_infeasible_lp_minimises_the_largest_violation():
    # 5 + dp1 + dp2 <= 0 cannot be met with |dp| <= 1: best is dp = (-1, -1), violation 3
    lp = solve_design_lp([0.0, 0.0], [1.0, 0.0], [(5.0, [1.0, 1.0])], BIG, [1.0, 1.0], [True, True])
    assert lp.status == "infeasible->min_violation"
    np.testing.assert_allclose(lp.dp, [-1.0, -1.0], atol=1e-9)
    assert lp.max_violation == pytest.approx(3.0)
    assert "violation" in lp.message


def test_infeasible_lp_then_lowers_the_objective_among_least_violating_steps():
    # 2 + dp1 <= 0 and 2 - dp1 <= 0 conflict: dp1 = 0 (violation 2); dp2 is then free for the objective
    lp = solve_design_lp([0.0, 0.0], [0.0, -1.0], [(2.0, [1.0, 0.0]), (2.0, [-1.0, 0.0])], BIG, [1.0, 1.0],
                         [True, True])
    assert lp.status == "infeasible->min_violation"
    np.testing.assert_allclose(lp.dp, [0.0, 1.0], atol=1e-8)  # violation slack 1e-9 relative
    assert lp.max_violation == pytest.approx(2.0)


def test_classification():
    assert classify_speed(-0.1, -0.5) == "stable"
    assert classify_speed(0.2, -0.5) == "indeterminate"
    assert classify_speed(0.2, 0.0) == "unstable"
    assert classify_speed(-0.1, -0.5, unstable_between=True) == "unstable_between"


# ------------------------------------------------------------------------------------------
# Short airfoil runs
# ------------------------------------------------------------------------------------------


@pytest.fixture(scope="module")
def short_run():
    return tailor(Airfoil(), START, airfoil_settings())


def test_history_has_the_documented_columns(short_run):
    h = short_run.history
    expected = ["cycle", "a_e", "U_des", "objective_U [-]", "lp_status", "active_constraints",
                "predicted_dF_k [-]", "achieved_dF_k [-]", "free_parameters"]
    for u in SPEEDS:
        expected += [f"F_s(U={u}) [-]", f"sigma_max(U={u}) [1/s]", f"critical_imag(U={u}) [1/s]",
                     f"critical_kind(U={u})", f"state(U={u})"]
        expected += [f"dF_s(U={u})/d{p}" for p in ("a_e", "U_des")]
    assert set(expected) <= set(h.columns)
    assert list(h["cycle"]) == [0, 1, 2, 3]
    assert short_run.stop_reason == "max_cycles"
    assert h.loc[0, "a_e"] == -0.4 and h.loc[0, "U_des"] == 6.0
    assert short_run.final_design == {"a_e": h.iloc[-1]["a_e"], "U_des": h.iloc[-1]["U_des"]}


def test_first_objective_speed_is_7(short_run):
    h = short_run.history
    assert h.loc[0, "objective_U [-]"] == 7.0
    # F_s(6) < 0 at the start (paper/model.md §17: -0.136); at 7 the index is positive although
    # the point itself is stable: the flutter hump (6.35, 6.76) lies between 6 and 7
    assert h.loc[0, "F_s(U=6) [-]"] == pytest.approx(-0.136, abs=5e-3)
    assert h.loc[0, "F_s(U=7) [-]"] > 0 > h.loc[0, "sigma_max(U=7) [1/s]"]
    assert h.loc[0, "state(U=7)"] == "unstable_between"
    assert "flutter onset 6.34" in h.loc[0, "crossings"]


def test_objective_rules_differ_at_the_start():
    first = {}
    for rule in ("interval", "unstable", "index"):
        run = tailor(Airfoil(), START, airfoil_settings(max_cycles=1, objective_rule=rule))
        first[rule] = run.history.loc[0, "objective_U [-]"]
    # the paper's rule (F_s >= 0) and the interval rule pick 7; the pointwise sigma_max rule
    # skips the hump and picks the divergence at 9
    assert first == {"interval": 7.0, "unstable": 9.0, "index": 7.0}


def test_indeterminate_speed_below_the_objective_gets_eigenvalue_constraints():
    # pointwise rule: objective 9 (divergence); 7 is stable at the point (sigma_max < 0, the hump
    # between 6 and 7 is ignored by this rule) but F_s(7) > 0 and it was never certified, so its
    # critical eigenvalues are constrained instead of F_s(7)
    run = tailor(Airfoil(), START, airfoil_settings(max_cycles=1, objective_rule="unstable"))
    row = run.history.loc[0]
    assert row["objective_U [-]"] == 9.0 and row["state(U=7)"] == "unstable_between"
    assert row["F_s(U=7) [-]"] > 0 > row["sigma_max(U=7) [1/s]"]
    assert "7:sigma" in row["constrained"] and "6:F" in row["constrained"]
    assert "sigma[U=7" in row["active_constraints"]
    ignore = tailor(Airfoil(), START, airfoil_settings(max_cycles=1, objective_rule="unstable",
                                                       indeterminate="ignore")).history.loc[0]
    assert "7:" not in ignore["constrained"]


def test_predicted_and_achieved_agree_in_sign_on_the_first_cycle(short_run):
    h = short_run.history
    pred, ach = h.loc[0, "predicted_dF_k [-]"], h.loc[0, "achieved_dF_k [-]"]
    assert pred < 0 and np.sign(pred) == np.sign(ach)
    # achieved is the next row's index at the same objective speed
    Uk = int(h.loc[0, "objective_U [-]"])
    assert ach == pytest.approx(h.loc[1, f"F_s(U={Uk}) [-]"] - h.loc[0, f"F_s(U={Uk}) [-]"])
    assert np.isnan(h.iloc[-1]["achieved_dF_k [-]"])  # last LP is an estimate, not applied
    assert not h.iloc[-1]["step_applied"] and h.iloc[:-1]["step_applied"].all()


def test_parameters_stay_within_bounds_and_move_limits(short_run):
    h = short_run.history
    assert h["a_e"].between(-0.6, 0.2).all() and h["U_des"].between(3.0, 9.0).all()
    assert (h["a_e"].diff().abs().dropna() <= 0.02 + 1e-12).all()
    assert (h["U_des"].diff().abs().dropna() <= 0.25 + 1e-12).all()
    np.testing.assert_allclose(h["a_e"].diff().dropna(), h["da_e"].iloc[:-1], atol=1e-12)


def test_tight_bounds_are_active():
    run = tailor(Airfoil(), START, airfoil_settings(bounds={"a_e": [-0.41, -0.395], "U_des": [5.9, 6.1]},
                                                     max_cycles=4))
    h = run.history
    assert h["a_e"].between(-0.41, -0.395).all() and h["U_des"].between(5.9, 6.1).all()
    assert h["active_constraints"].str.contains("bound").any()


def test_free_overrides_freeze_parameters_per_cycle():
    run = tailor(Airfoil(), START, airfoil_settings(free={"default": ["U_des"], "overrides": {"2": ["a_e"]}}))
    h = run.history
    assert list(h["free_parameters"]) == ["U_des", "a_e", "U_des", "U_des"]
    da, du = h["a_e"].diff().dropna().to_numpy(), h["U_des"].diff().dropna().to_numpy()
    # cycle 1 and 3 change U_des only, cycle 2 a_e only
    assert da[0] == 0 and da[2] == 0 and da[1] != 0
    assert du[1] == 0 and du[0] != 0 and du[2] != 0


def test_all_stable_stops_without_lp():
    run = tailor(Airfoil(), START, airfoil_settings(speeds=[2, 3, 4, 5]))
    assert run.stop_reason == "all_stable" and len(run.history) == 1
    assert run.history.loc[0, "lp_status"] == "not_solved"


def test_convergence_and_no_progress_stops():
    frozen = airfoil_settings(free=[], max_cycles=10)
    run = tailor(Airfoil(), START, frozen)
    assert run.stop_reason == "converged" and len(run.history) == 2
    run = tailor(Airfoil(), START, {**frozen, "convergence": {"tol": 1e-9, "cycles": 50},
                                    "no_progress": {"cycles": 2}})
    assert run.stop_reason.startswith("no_progress") and len(run.history) == 3


class _Uncontrollable:
    time_scale = 1.0

    def coefficients(self, a_e=0.0):
        A0 = np.array([[1.0, 0.0], [0.0, -1.0]]) + 0 * a_e
        Z = np.zeros((2, 2))
        return PolynomialStateSpace(A0, Z, Z, np.array([[0.0], [1.0]]), np.eye(2), ("x1", "x2"), ("x1", "x2"))


def test_failed_lqr_stops_with_a_reason():
    run = tailor(_Uncontrollable(), {"a_e": 0.0, "U_des": 1.0},
                 airfoil_settings(speeds=[1.0], bounds={"a_e": [-0.5, 0.5], "U_des": [0.5, 2.0]}, weighting="seconds"))
    assert run.stop_reason.startswith("lqr_failed") and "uncontrollable_unstable_mode" in run.stop_reason
    assert len(run.history) == 1 and np.isnan(run.history.loc[0, "F_s(U=1) [-]"])


def test_airfoil_cycle_is_fast():
    t = time.perf_counter()
    run = tailor(Airfoil(), START, airfoil_settings(max_cycles=4))
    per_cycle = (time.perf_counter() - t) / len(run.history)
    assert per_cycle < 0.5


# ------------------------------------------------------------------------------------------
# Settings validation
# ------------------------------------------------------------------------------------------


@pytest.mark.parametrize("change, key", [
    ({"speeds": []}, "speeds"),
    ({"speeds": [2, 2, 3]}, "speeds"),
    ({"speeds": [2, -1]}, "speeds"),
    ({"parameters": ["a_e", "x_bar"]}, "parameters"),
    ({"parameters": []}, "parameters"),
    ({"bounds": {"a_e": [-0.6, 0.2]}}, "bounds"),
    ({"bounds": {"a_e": [0.2, -0.6], "U_des": [3, 9]}}, "bounds.a_e"),
    ({"bounds": {"a_e": [-0.3, 0.2], "U_des": [3, 9]}}, "bounds.a_e"),  # excludes design0
    ({"bounds": {"a_e": [-1.5, 0.2], "U_des": [3, 9]}}, "bounds.a_e"),
    ({"move_limits": {"a_e": 0.0, "U_des": 0.25}}, "move_limits.a_e"),
    ({"move_limits": {"a_e": 0.02}}, "move_limits"),
    ({"free": ["x_bar"]}, "free"),
    ({"free": {"default": ["a_e"], "overrides": {"2-1": ["a_e"]}}}, "free.overrides"),
    ({"free": {"default": ["a_e"], "overrides": {"1-3": ["a_e"], "3-4": ["U_des"]}}}, "free.overrides"),
    ({"max_cycles": -1}, "max_cycles"),
    ({"convergence": {"tol": -1}}, "convergence.tol"),
    ({"no_progress": {"tol": 0.1}}, "no_progress"),
    ({"rho": -1}, "rho"),
    ({"weighting": "hours"}, "weighting"),
    ({"time_unit": "hours"}, "time_unit"),
    ({"constraint_margin": -0.1}, "constraint_margin"),
    ({"objective_rule": "lowest"}, "objective_rule"),
    ({"indeterminate": "hold"}, "indeterminate"),
    ({"Q": {"theta": 2.0}}, "Q"),
    ({"sweep_points": 5}, "sweep_points"),
    ({"ks_set": "pairs"}, "ks_set"),
    ({"move_limit_policy": "halve"}, "move_limit_policy"),
    ({"movelimits": {}}, "movelimits"),
])
def test_bad_settings_name_the_key(change, key):
    s = airfoil_settings(**change)
    with pytest.raises(ValueError, match=key.replace(".", r"\.").replace("[", r"\[")):
        validate_settings(Airfoil(), START, s)


AIRCRAFT_START = {"a_e": -0.4, "x_bar": 5.0, "U_des": 6.0, "Q_theta": 1.0}


def aircraft_settings(**changes):
    return airfoil_settings(**{
        "parameters": ["a_e", "x_bar", "U_des", "Q_theta"],
        "bounds": {"a_e": [-0.6, 0.2], "x_bar": [3.0, 7.0], "U_des": [3.0, 9.0], "Q_theta": [0.01, 10.0]},
        "move_limits": {"a_e": 0.02, "x_bar": 0.25, "U_des": 0.25, "Q_theta": 0.25}, **changes})


@pytest.mark.parametrize("model, settings, message", [
    # each parser names the key, the value and the valid range
    (Airfoil(), airfoil_settings(max_cycles=-1), "max_cycles = -1: must be an integer >= 0"),
    (Airfoil(), airfoil_settings(max_cycles=2.0), "max_cycles = 2.0: must be an integer >= 0"),
    (Airfoil(), airfoil_settings(convergence={"cycles": 0}), "convergence.cycles = 0: must be an integer >= 1"),
    (Airfoil(), airfoil_settings(convergence={"tol": {"a_e": 0.0}}),
     "convergence.tol.a_e = 0.0: must be a finite number > 0"),
    (Airfoil(), airfoil_settings(no_progress={"cycles": 0}), "no_progress.cycles = 0: must be an integer >= 1"),
    (Airfoil(), airfoil_settings(no_progress={"cycles": 2, "tol": -1.0}),
     "no_progress.tol = -1.0: must be a finite number >= 0"),
    (Airfoil(), airfoil_settings(rho=0.0), "rho = 0.0: must be a finite number > 0"),
    (Airfoil(), airfoil_settings(R=float("nan")), "R = nan: must be a finite number > 0"),
    (Airfoil(), airfoil_settings(constraint_margin=-0.1), "constraint_margin = -0.1: must be a finite number >= 0"),
    (Airfoil(), airfoil_settings(move_limits={"a_e": 0.02, "U_des": -1}),
     "move_limits.U_des = -1: must be a finite number > 0"),
    (Airfoil(), airfoil_settings(time_unit="hours"), "time_unit = 'hours': must be one of ('seconds', 'omega_h')"),
    (Airfoil(), airfoil_settings(objective_rule="lowest"),
     "objective_rule = 'lowest': must be one of ('interval', 'unstable', 'index')"),
    (Airfoil(), airfoil_settings(ks_set="pairs"), "ks_set = 'pairs': must be one of ('all_eigenvalues', 'pairs_once')"),
    (Airfoil(), airfoil_settings(speeds=[2, -1]), "speeds = [2, -1]: must be finite airspeeds >= 0"),
    (Airfoil(), airfoil_settings(free={"default": ["a_e"], "overrides": {"0": ["a_e"]}}),
     "free.overrides key = '0': must be a range lo-hi with 1 <= lo <= hi"),
    # bounds must lie inside the model's own range of each parameter (models.design_ranges)
    (Airfoil(), airfoil_settings(bounds={"a_e": [-0.6, 0.7], "U_des": [3, 9]}),
     "bounds.a_e = [-0.6, 0.7]: must be inside the range of a_e: in (-1, 0.6) semichords"),
    (Airfoil(), airfoil_settings(bounds={"a_e": [-0.6, 0.2], "U_des": [0, 9]}),
     "bounds.U_des = [0, 9]: must be inside the range of U_des: in (0, inf)"),
    (Aircraft(), aircraft_settings(bounds={"a_e": [-0.6, 0.2], "x_bar": [3.0, 9.0], "U_des": [3.0, 9.0],
                                           "Q_theta": [0.01, 10.0]}),
     "bounds.x_bar = [3.0, 9.0]: must be inside the range of x_bar: in (1, 9) semichords"),
    (Aircraft(tail_ratio=1.0), aircraft_settings(bounds={"a_e": [-0.6, 0.2], "x_bar": [3.0, 8.0],
                                                         "U_des": [3.0, 9.0], "Q_theta": [0.01, 10.0]}),
     "in (1, 8) semichords"),
    (Aircraft(), aircraft_settings(bounds={"a_e": [-0.6, 0.2], "x_bar": [3.0, 7.0], "U_des": [3.0, 9.0],
                                           "Q_theta": [-1.0, 10.0]}),
     "bounds.Q_theta = [-1.0, 10.0]: must be inside the range of Q_theta: in [0, inf)"),
])
def test_settings_parsers_name_the_key_and_the_valid_range(model, settings, message):
    start = AIRCRAFT_START if isinstance(model, Aircraft) else START
    with pytest.raises(ValueError, match=re.escape(message)):
        parse_settings(model, start, settings)


def test_settings_are_a_frozen_object_and_validate_settings_its_dict():
    st = parse_settings(Airfoil(), START, airfoil_settings(max_cycles=0))
    assert isinstance(st, TailoringSettings) and st.max_cycles == 0 and st.speeds == [float(u) for u in SPEEDS]
    with pytest.raises(AttributeError):
        st.rho = 2.0
    assert validate_settings(Airfoil(), START, airfoil_settings(max_cycles=0)) == st.as_dict()


def test_max_cycles_zero_evaluates_the_initial_design_only():
    run = tailor(Airfoil(), START, airfoil_settings(max_cycles=0))
    assert run.stop_reason == "max_cycles" and list(run.history["cycle"]) == [0]
    assert not run.history["step_applied"].any() and run.final_design == START


@pytest.mark.parametrize("model, design, message", [
    (Airfoil(), {"a_e": 0.7, "U_des": 6.0}, "design a_e = 0.7: must be in (-1, 0.6) semichords"),
    (Airfoil(c=0.8), {"a_e": 0.7, "U_des": 6.0}, None),  # the range follows the model's flap hinge
    (Airfoil(), {"a_e": -0.4, "U_des": 0.0}, "design U_des = 0.0: must be in (0, inf)"),
    (Aircraft(tail_ratio=1.0), {**AIRCRAFT_START, "x_bar": 8.0}, "design x_bar = 8.0: must be in (1, 8) semichords"),
    (Aircraft(), {**AIRCRAFT_START, "Q_theta": -0.5}, "design Q_theta = -0.5: must be in [0, inf)"),
    (Aircraft(), {"a_e": -0.4, "U_des": 6.0}, "design is missing ['x_bar']"),
    (Airfoil(), {**START, "x_bar": 5.0}, "invalid design keys ['x_bar']: a Airfoil design has ['a_e', 'U_des']"),
])
def test_designs_are_checked_against_the_model_ranges(model, design, message):
    if message is None:
        assert check_design(model, design) == design
        return
    with pytest.raises(ValueError, match=re.escape(message)):
        check_design(model, design)


def test_model_kind_comes_from_the_model_not_its_class_name():
    class Wing(Airfoil):  # a subclass is still an airfoil, whatever its name
        pass

    assert list(design_ranges(Wing())) == ["a_e", "U_des"]

    class NarrowStub(_Uncontrollable):  # a constructed case may state its own ranges
        def design_ranges(self):
            return {"a_e": DesignRange(-0.5, 0.5), "U_des": DesignRange(0.0)}

    assert list(design_ranges(_Uncontrollable())) == ["a_e", "U_des"]  # typical-section default
    assert check_design(_Uncontrollable(), {"a_e": 0.7, "U_des": 1.0})["a_e"] == 0.7
    with pytest.raises(ValueError, match=re.escape("design a_e = 0.7: must be in (-0.5, 0.5)")):
        check_design(NarrowStub(), {"a_e": 0.7, "U_des": 1.0})


def test_model_construction_and_design_checks_share_the_range():
    with pytest.raises(ValueError, match="a_e = 0.65"):
        Airfoil(a_e=0.65)
    assert not Airfoil().design_ranges()["a_e"].contains(0.65)
    assert Aircraft().design_ranges()["a_e"] == Airfoil().design_ranges()["a_e"]


def test_missing_required_setting():
    s = airfoil_settings()
    del s["move_limits"]
    with pytest.raises(ValueError, match="move_limits"):
        tailor(Airfoil(), START, s)


def test_defaults_filled_in():
    st = validate_settings(Airfoil(), START, airfoil_settings())
    assert st["rho"] == 1.0 and st["constraint_margin"] == 0.0
    assert st["objective_rule"] == "interval" and st["indeterminate"] == "auto"
    assert st["free"] == {"default": ["a_e", "U_des"], "overrides": []}
    assert st["convergence"]["cycles"] == 2 and st["no_progress"] is None
    assert st["sweep_points"] == SWEEP_POINTS
    assert st["ks_set"] == "all_eigenvalues"
    assert st["move_limit_policy"] == "fixed"


def test_history_records_the_least_damped_eigenvalue_of_every_speed(short_run):
    """Its real part is sigma_max; a pair is complex with |omega| > 0, a real root has omega = 0."""
    h = short_run.history
    for u in SPEEDS:
        kind, imag = h[f"critical_kind(U={u})"], h[f"critical_imag(U={u}) [1/s]"]
        assert set(kind) <= {"real", "complex"}
        assert ((kind == "real") == (imag == 0)).all() and (imag >= 0).all()
    # the start's flutter hump between 6 and 7 is an oscillatory root (paper/model.md §17)
    assert h.loc[0, "critical_kind(U=7)"] == "complex" and h.loc[0, "critical_imag(U=7) [1/s]"] > 1


def test_critical_eigenvalue_is_the_largest_real_part_with_positive_imaginary_part():
    from aeroservo.design.sensitivity import critical_eigenvalue, eigenvalue_kind
    lam = critical_eigenvalue([-1.0, 0.5 - 3j, 0.5 + 3j, 0.2])
    assert lam == 0.5 + 3j and eigenvalue_kind(lam) == "complex"
    assert eigenvalue_kind(critical_eigenvalue([-1.0 + 2j, -1.0 - 2j, 2.52])) == "real"
    assert eigenvalue_kind(critical_eigenvalue([np.nan + 0j, 1.0])) == ""


@pytest.mark.parametrize("model, start, settings", [
    (Airfoil(lag_realisation="roger"), START, airfoil_settings(max_cycles=2)),
    (Aircraft(airfoil=Airfoil(lag_realisation="roger")), AIRCRAFT_START,
     aircraft_settings(max_cycles=1, free=["U_des", "Q_theta"])),
], ids=["airfoil", "aircraft"])
def test_roger_lag_form_gets_past_cycle_0(model, start, settings):
    """Roger's exactly repeated lag poles (-b_i U/b, which no design parameter moves) stopped both
    runs at cycle 0 with defective_eigenvalue; they now get derivative zero, noted in the history."""
    run = tailor(model, start, settings)
    assert run.stop_reason == "max_cycles", run.stop_reason
    assert list(run.history["step_applied"]) == [True] * settings["max_cycles"] + [False]
    assert run.history["note"].str.contains("constant_repeated_eigenvalues").all()
    minimal = tailor(model.with_(lag_realisation="minimal"), start, settings).history
    assert not minimal["note"].str.contains("constant_repeated").any()


def test_pairs_once_certifies_the_aircraft_start_at_u2():
    """The aircraft's first design at U = 2 (sigma_max = -0.46 [1/s]): every eigenvalue summed, the
    index is positive and the speed indeterminate; each pair once, the index certifies it."""
    runs = {ks: tailor(Aircraft(), AIRCRAFT_START, aircraft_settings(max_cycles=0, ks_set=ks)).history.iloc[0]
            for ks in ("all_eigenvalues", "pairs_once")}
    every, once = runs["all_eigenvalues"], runs["pairs_once"]
    assert every["sigma_max(U=2) [1/s]"] == pytest.approx(once["sigma_max(U=2) [1/s]"], abs=1e-12)
    assert once["sigma_max(U=2) [1/s]"] < 0 < every["F_s(U=2) [-]"]
    assert once["sigma_max(U=2) [1/s]"] <= once["F_s(U=2) [-]"] < 0
    assert (every["state(U=2)"], once["state(U=2)"]) == ("indeterminate", "stable")


# ------------------------------------------------------------------------------------------
# Move limits that shrink when a parameter's step reverses (move_limit_policy)
# ------------------------------------------------------------------------------------------


def test_shrink_on_oscillation_halves_a_limit_on_a_reversal_and_not_otherwise():
    move, last = np.array([0.25, 0.02, 0.5]), np.zeros(3)
    # first moves: nothing to reverse
    move, last = next_move_limits(move, last, [0.25, 0.02, -0.1], "shrink_on_oscillation")
    assert move.tolist() == [0.25, 0.02, 0.5] and last.tolist() == [0.25, 0.02, -0.1]
    # parameter 0 reverses (halved); 1 keeps its sign (kept); 2 is frozen (zero step, kept)
    move, last = next_move_limits(move, last, [-0.25, 0.01, 0.0], "shrink_on_oscillation")
    assert move.tolist() == [0.125, 0.02, 0.5] and last.tolist() == [-0.25, 0.01, -0.1]
    # a frozen parameter's next move is compared with its move before the freeze: 2 reverses now
    move, last = next_move_limits(move, last, [-0.1, 0.02, 0.3], "shrink_on_oscillation")
    assert move.tolist() == [0.125, 0.02, 0.25] and last.tolist() == [-0.1, 0.02, 0.3]
    # a step below 1e-9 of the limit is no move, whatever its sign
    move, last = next_move_limits(move, last, [1e-12, -1e-12, 0.0], "shrink_on_oscillation")
    assert move.tolist() == [0.125, 0.02, 0.25] and last.tolist() == [-0.1, 0.02, 0.3]
    # "fixed" never changes a limit, reversal or not
    fixed, _ = next_move_limits([0.25, 0.02], [0.25, 0.02], [-0.25, -0.02], "fixed")
    assert fixed.tolist() == [0.25, 0.02]
    with pytest.raises(ValueError, match="move_limit_policy = 'halve': must be one of"):
        next_move_limits([0.25], [0.1], [-0.1], "halve")


def test_shrink_on_oscillation_in_a_run_halves_exactly_after_each_reversal():
    """The limits a run's LPs use (``move_limit_<p>``) follow the rule, recomputed here from the
    applied steps; "fixed" gives today's history exactly, without those columns."""
    params = ["a_e", "U_des"]
    run = tailor(Airfoil(), START, airfoil_settings(max_cycles=8, move_limit_policy="shrink_on_oscillation"))
    h = run.history
    expected, last, halvings = dict(airfoil_settings()["move_limits"]), {p: 0.0 for p in params}, 0
    for _, row in h.iterrows():
        for p in params:
            assert row[f"move_limit_{p}"] == pytest.approx(expected[p], rel=1e-15), (row["cycle"], p)
            assert abs(row[f"d{p}"]) <= row[f"move_limit_{p}"] * (1 + 1e-9)
        if not row["step_applied"]:
            break
        for p in params:
            step = row[f"d{p}"]
            if abs(step) > 1e-9 * expected[p]:
                if step * last[p] < 0:
                    expected[p] /= 2
                    halvings += 1
                last[p] = step
    assert halvings >= 2  # the airfoil's start reverses both parameters within 8 cycles
    default = tailor(Airfoil(), START, airfoil_settings(max_cycles=8)).history
    fixed = tailor(Airfoil(), START, airfoil_settings(max_cycles=8, move_limit_policy="fixed")).history
    assert not any(c.startswith("move_limit_") for c in fixed.columns)
    assert fixed.equals(default)


# ------------------------------------------------------------------------------------------
# The objective rule (assumption tailoring_objective_rule, a search dimension)
# ------------------------------------------------------------------------------------------

# A synthetic cycle: speed 2 stable with a spuriously positive index (slow poles), 3-5 certified,
# a flutter hump between 5 and 6 (6 itself stable and certified), 7 and 8 unstable.
SYNTHETIC_SPEEDS = [2, 3, 4, 5, 6, 7, 8]
SYNTHETIC = [(0.3, -0.2, False), (-0.5, -0.9, False), (-0.4, -0.8, False), (-0.2, -0.6, False),
             (-0.3, -0.7, True), (0.8, 0.7, False), (2.0, 1.9, False)]  # (F, sigma_max, unstable between)


def test_each_objective_rule_selects_its_documented_speed_on_a_synthetic_cycle():
    F = [f for f, _, _ in SYNTHETIC]
    states = [classify_speed(*case) for case in SYNTHETIC]
    assert states == ["indeterminate", "stable", "stable", "stable", "unstable_between", "unstable", "unstable"]
    chosen = {rule: SYNTHETIC_SPEEDS[objective_index(rule, F, states)] for rule in OBJECTIVE_RULES}
    # index: the paper's literal F_s >= 0; unstable: an unstable eigenvalue at the speed itself;
    # interval: the first speed whose interval (U_j-1, U_j] holds an instability
    assert chosen == {"index": 2, "unstable": 7, "interval": 6}
    calm = ["stable"] * len(F)
    assert [objective_index(rule, [-1.0] * len(F), calm) for rule in OBJECTIVE_RULES] == [None] * 3
    assert objective_index("index", [-1.0, 0.0], ["stable", "indeterminate"]) == 1  # F = 0 counts
    with pytest.raises(ValueError, match="objective_rule = 'lowest'"):
        objective_index("lowest", F, states)
