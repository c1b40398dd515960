"""Models built from the configuration sections (aeroservo.pipeline.cases), as every rule builds them."""
import copy
from pathlib import Path

import pytest
import yaml

from aeroservo import Aircraft, Airfoil
from aeroservo.pipeline.cases import ModelCase, model_from_config

CONFIG = yaml.safe_load((Path(__file__).resolve().parents[1] / "workflow" / "config" / "config.yaml").read_text())


def test_model_from_config_builds_the_kind_asked_for_with_its_assumptions():
    airfoil = model_from_config("airfoil", CONFIG["airfoil"], None, CONFIG["assumptions"], a_e=-0.2)
    assert isinstance(airfoil, Airfoil) and airfoil.a_e == -0.2
    assert airfoil.x_beta == CONFIG["assumptions"]["x_beta"]["value"]
    aircraft = model_from_config("aircraft", CONFIG["airfoil"], CONFIG["aircraft"], CONFIG["assumptions"],
                                 tail_ratio=1.0, a_e=-0.3, x_bar=4.5)
    assert isinstance(aircraft, Aircraft)
    assert (aircraft.tail_ratio, aircraft.a_e, aircraft.x_bar) == (1.0, -0.3, 4.5)
    # without a tail_ratio the aircraft has none (the paper's tailless runs)
    assert model_from_config("aircraft", CONFIG["airfoil"], CONFIG["aircraft"], CONFIG["assumptions"]).tail_ratio == 0.0


@pytest.mark.parametrize("kind, tail_ratio, needle", [("wing", None, "kind"), ("airfoil", 0.5, "tail_ratio")])
def test_model_from_config_rejects_an_unknown_kind_and_a_tail_on_the_airfoil(kind, tail_ratio, needle):
    with pytest.raises(ValueError, match=needle):
        model_from_config(kind, CONFIG["airfoil"], CONFIG["aircraft"], CONFIG["assumptions"], tail_ratio=tail_ratio)


def _with(name, **entry):
    return {**CONFIG["assumptions"], name: {**CONFIG["assumptions"][name], **entry}}


def test_unweighted_flap_states_zero_q_on_beta_in_the_law_and_the_runs():
    from aeroservo.pipeline.cases import control_settings, tailoring_settings

    airfoil, aircraft = Airfoil(), Aircraft(airfoil=Airfoil())
    assert control_settings(CONFIG["control"], CONFIG["assumptions"], airfoil)["Q"] is None  # the paper's Q = I
    assumptions = _with("flap_states_weighted", value=False)
    expected = {"beta": 0.0, "beta_dot": 0.0}
    assert control_settings(CONFIG["control"], assumptions, airfoil)["Q"] == expected
    assert tailoring_settings(CONFIG["tailoring"]["airfoil"], CONFIG["control"], assumptions, airfoil)["Q"] == expected
    with_theta = {**CONFIG["control"], "Q": {"theta": 2.0}}
    assert control_settings(with_theta, assumptions, aircraft)["Q"] == {"theta": 2.0, **expected}
    assert control_settings(with_theta, assumptions, airfoil)["Q"] == expected  # the airfoil has no theta


def test_numeric_weighting_and_x0_reading_pass_through():
    from aeroservo.pipeline.cases import control_settings

    settings = control_settings(CONFIG["control"], {**_with("lqr_weighting", value=10.0),
                                                    "initial_rate_units": {"value": "rad_per_s"}}, Airfoil())
    assert settings["weighting"] == 10.0 and settings["x0_rates"] == "rad_per_s"


@pytest.mark.parametrize("name, entry, needle", [
    ("body_mass_ratio", {"range": {"min": 10.0, "max": 0.1, "source": "reversed on purpose"}}, r"body_mass_ratio\.range"),
    ("x_beta", {"value": 0.2}, r"x_beta\.value = 0\.2: outside its range"),
    ("lqr_weighting", {"value": 500.0}, r"lqr_weighting\.value"),
])
def test_bad_assumption_range_is_named(name, entry, needle):
    from aeroservo.pipeline.cases import check_assumption_ranges

    check_assumption_ranges(CONFIG["assumptions"])  # the shipped ranges hold their values
    with pytest.raises(ValueError, match=needle):
        check_assumption_ranges(_with(name, **entry))


def test_the_configured_sweep_points_reach_every_stability_check(monkeypatch):
    """``stability.sweep_points`` is read as written: the tailoring runs (through their settings),
    the assumptions sweep's key results and the weighting study cross-check with it, not with the
    default (a spy on every stability_boundaries call records what it was given)."""
    from aeroservo.physics import stability
    from aeroservo.pipeline import sweeps
    from aeroservo.design import tailoring
    from aeroservo.pipeline.evaluation import tailoring_history

    seen, real = [], stability.stability_boundaries

    def spy(*args, sweep_points=stability.SWEEP_POINTS, **kwargs):
        seen.append(sweep_points)
        return real(*args, sweep_points=sweep_points, **kwargs)

    for module in (stability, sweeps, tailoring):
        monkeypatch.setattr(module, "stability_boundaries", spy)
    c, points = CONFIG, 37
    c = {**c, "stability": {"sweep_points": points}}
    tailoring_history(ModelCase.from_config(c, "airfoil"), max_cycles=0)
    airfoil, aircraft = (ModelCase.from_config(c, kind, ["lqr", "stability"]) for kind in ("airfoil", "aircraft"))
    sweeps.key_results(airfoil, aircraft, sweeps.KeyResultSettings(a_e=(-0.4, 0.0)),
                       parts=[p for p in sweeps.KEY_RESULT_PARTS if not p.endswith("tailoring")])
    sweeps.weighting_study(airfoil.model, aircraft.model, ["omega_h"], X0=c["control"]["X0"], a_e=[-0.4, 0.0],
                           sweep_points=points)
    assert len(seen) > 10 and set(seen) == {points}


# --- the typed case (aeroservo.pipeline.cases.Case) -----------------------------------------------------

from aeroservo.pipeline.cases import CASE_PARTS, MODEL_KINDS, Case, Grid, case_config  # noqa: E402

PART_CHOICES = [(), ("lqr",), ("stability",), ("lqr", "stability"), ("tailoring",)]


@pytest.mark.parametrize("kind", MODEL_KINDS)
@pytest.mark.parametrize("parts", PART_CHOICES)
def test_a_jobs_part_of_the_config_builds_the_same_case_as_the_whole(kind, parts):
    assert ModelCase.from_config(case_config(CONFIG, kind, parts), kind, parts) == ModelCase.from_config(CONFIG, kind, parts)


@pytest.mark.parametrize("parts", PART_CHOICES)
def test_an_aircraft_only_assumption_changes_no_airfoil_case(parts):
    changed = {**CONFIG, "assumptions": {**_with("body_mass_ratio", value=2.0),
                                         "tail_aerodynamics": {**CONFIG["assumptions"]["tail_aerodynamics"],
                                                               "value": "quasi_steady"}}}
    assert case_config(changed, "airfoil", parts) == case_config(CONFIG, "airfoil", parts)
    assert case_config(changed, "aircraft", parts) != case_config(CONFIG, "aircraft", parts)


def test_a_case_without_the_run_ignores_the_tailoring_settings_and_sources():
    changed = copy.deepcopy(CONFIG)
    changed["tailoring"]["airfoil"]["settings"]["max_cycles"] = 3
    changed["assumptions"]["x_beta"]["source"] = "another source"
    changed["assumptions"]["time_unit"]["value"] = "omega_h"  # read by the runs only
    for parts in (("lqr", "stability"), ()):
        assert case_config(changed, "airfoil", parts) == case_config(CONFIG, "airfoil", parts)
    assert case_config(changed, "airfoil", ["tailoring"]) != case_config(CONFIG, "airfoil", ["tailoring"])


def test_the_whole_case_holds_both_models_every_grid_and_the_runs():
    case = Case.from_config(CONFIG)
    assert case.aircraft.run.tail_ratio == 0.0 and case.airfoil.run.tail_ratio is None
    assert case.airfoil.lqr.R == CONFIG["assumptions"]["control_effort_scale"]["value"]
    assert case.aircraft.sweep_points == CONFIG["stability"]["sweep_points"]
    assert case.grids["pole_zero.airfoil"].a_e == (-0.4, "final")
    assert len(case.grids["cost_grid.airfoil"].values("a_e")) == CONFIG["cost_grid"]["airfoil"]["a_e"]["num"]
    assert case.model("aircraft") is case.aircraft


def test_a_part_not_built_is_named():
    case = ModelCase.from_config(case_config(CONFIG, "airfoil"), "airfoil", ())
    with pytest.raises(ValueError, match="without its lqr settings"):
        case.need("lqr")
    with pytest.raises(ValueError, match=r"invalid case parts \['law'\]"):
        case_config(CONFIG, "airfoil", ["law"])


def test_bad_grids_and_runs_are_named_at_start_up():
    with pytest.raises(ValueError, match=r"invalid cost_grid\.airfoil: unknown key\(s\) \['U_design'\]"):
        Grid.from_config({**CONFIG["cost_grid"]["airfoil"], "U_design": 1.0}, "cost_grid.airfoil")
    bad = copy.deepcopy(CONFIG)
    bad["tailoring"]["aircraft"]["settings"]["move_limits"]["a_e"] = -1.0
    with pytest.raises(ValueError, match=r"^tailoring\.aircraft: .*move_limits"):
        Case.from_config(bad)
    with pytest.raises(ValueError, match=r"x_beta\.value = 0\.2: outside its range"):
        Case.from_config({**CONFIG, "assumptions": _with("x_beta", value=0.2)})


def test_only_the_parts_a_computation_reads_decide_its_reuse():
    """The runs do not read X0's reading (their settings hold what they read of the law), so a
    sweep reuses them across initial_rate_units; the law's part differs."""
    other = {**CONFIG, "assumptions": _with("initial_rate_units", value="rad_per_s")}
    mine, theirs = (ModelCase.from_config(c, "aircraft") for c in (CONFIG, other))
    assert mine.only(["tailoring"]) == theirs.only(["tailoring"]) and mine.only(["tailoring"]).lqr is None
    assert mine.only(["lqr"]) != theirs.only(["lqr"])
