"""The configuration and the studies are read as written, or rejected at start-up naming the file,
line and column or the key, before any job and leaving nothing behind (issue 11, sections 2 and 6)."""
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

import numpy as np

from aeroservo.pipeline.cases import (airfoil_from_config, aircraft_from_config, check_assumption_ranges, control_settings,
                             tailoring_settings)
from aeroservo.design.control import cost_grid, lqr_design
from aeroservo.physics.models import Aircraft
from aeroservo.design.tailoring import validate_settings
from aeroservo.pipeline.catalogue import udes_label
from aeroservo.pipeline.config_schema import ConfigError, config_errors, grid_override_errors
from aeroservo.workflow.config_checks import load_yaml

ROOT = Path(__file__).resolve().parents[1]
CONFIG = "workflow/config/config.yaml"
SCHEMA = load_yaml(ROOT / "workflow" / "schemas" / "config.schema.yaml")


def _copy_project(tmp_path):
    for name in ("Snakefile", "workflow", "src", "paper", "results/reference", "environment.lock"):
        src, dst = ROOT / name, tmp_path / name
        dst.parent.mkdir(parents=True, exist_ok=True)
        (shutil.copytree if src.is_dir() else shutil.copy)(src, dst, **({"ignore": shutil.ignore_patterns(
            "__pycache__")} if src.is_dir() else {}))
    return tmp_path


def _dry_run(project, *args, python=sys.executable):
    result = subprocess.run([python, "-m", "snakemake", "-n", *args], cwd=project, capture_output=True, text=True)
    return result.returncode, result.stdout + result.stderr


def _assert_rejected(project, *needles):
    code, message = _dry_run(project)
    assert code != 0, message
    for needle in needles:
        assert needle in message, message
    written = [p for p in (project / "results").rglob("*") if p.is_file() and "reference" not in p.parts]
    assert written == [], "a rejected config must leave no output behind"


def _config_text(old, new):
    text = (ROOT / CONFIG).read_text()
    assert text.count(old) >= 1, old
    return text.replace(old, new, 1)


def _parsed(old, new):
    return yaml.safe_load(_config_text(old, new))


# --- values: read as written or rejected naming the key (fast, no Snakemake) ------------------

COST_AIRFOIL = "  airfoil:                 # Fig. 5\n    a_e: {start: -0.6, stop: 0.2, num: 81}"
CLOSED_LOOP_A_E = "  U_des: [6.0, 5.5, 6.5]\n  a_e: {start: -0.6, stop: 0.2, num: 81}"


@pytest.mark.parametrize("old, new, needle", [
    (COST_AIRFOIL, COST_AIRFOIL.replace("num: 81", "num: 41.0"), "cost_grid.airfoil.a_e.num: 41.0 is not of type 'integer'"),
    ("chunks: 1\n\n# Fig. 6", "chunks: 3.0\n\n# Fig. 6", "cost_grid.airfoil.chunks: 3.0 is not of type 'integer'"),
    (CLOSED_LOOP_A_E, CLOSED_LOOP_A_E.replace("num: 81", "num: 81.0"), "closed_loop.a_e.num: 81.0"),
    ("alpha_e: 0.1745", "alpha_e: .nan", "control.X0.alpha_e = nan: every number must be finite"),
    ("mu: 40.0", "mu: .inf", "airfoil.mu = inf"),
    ("alternatives: [0.3, 1.0]", "alternatives: [0.3, .nan]", "assumptions.actuator_damping.alternatives.1 = nan"),
    ("Q: {}", "Q: {phi: 2.0}", "'phi' is not one of ['theta', 'h'"),
    ("U_des: {start: 1.0, stop: 10.0, num: 81}\n    chunks: 1\n\n# Fig. 6",
     "U_des: {start: 1.0, stop: 1.0, num: 81}\n    chunks: 1\n\n# Fig. 6", "cost_grid.airfoil.U_des: start == stop"),
    (COST_AIRFOIL, COST_AIRFOIL.replace("num: 81", "num: 1"), "cost_grid.airfoil.a_e.num: 1 is less than the minimum of 2"),
    ("chunks: 1\n\n# Fig. 6", "chunks: 82\n\n# Fig. 6", "cost_grid.airfoil.chunks = 82: more chunks than shear-centre rows"),
    ("U_des: [6.0, 5.5, 6.5]", "U_des: [6.0, 6.00, 5.5]", "closed_loop.U_des: [6.0, 6.0, 5.5] has non-unique elements"),
    ("schematic:\n  tail_ratio: 1.0", "schematic:\n  tail_ratio: -1.0", "schematic.tail_ratio: -1.0 is less than the minimum of 0"),
    # issue 17: a value matching none of the forms says what each wants, and why 0 is not a time scale
    ("value: omega_h         #", "value: 0         #", "assumptions.lqr_weighting.value: 0 is none of its forms (a "
     "weighting's name, or the LQR's time scale omega_ref [rad/s], which must be > 0: J is integrated over omega_ref t"),
    ("a_e: [-0.4, final]", "a_e: [-0.4, finale]", "'finale' is none of its forms: 'finale' is not of type 'number'; "
     "'final' was expected"),
    ("value: all_eigenvalues", "value: pairs", "assumptions.ks_set.value: 'pairs' is not one of ['all_eigenvalues', 'pairs_once']"),
    ("value: fixed\n", "value: halve\n",
     "assumptions.move_limit_policy.value: 'halve' is not one of ['fixed', 'shrink_on_oscillation']"),
])
def test_a_value_that_would_be_misread_is_rejected_naming_the_key(old, new, needle):
    errors = config_errors(_parsed(old, new), SCHEMA)
    assert any(needle in e for e in errors), errors


def test_plunge_reference_is_a_checked_assumption_that_reaches_both_models():
    text = "  plunge_reference:\n    value: shear_centre"
    errors = config_errors(_parsed(text, text.replace("shear_centre", "leading_edge")), SCHEMA)
    assert any("assumptions.plunge_reference" in e and "leading_edge" in e for e in errors), errors
    config = _parsed(text, text.replace("shear_centre", "mid_chord"))
    assert config_errors(config, SCHEMA) == []
    wing = airfoil_from_config(config["airfoil"], config["assumptions"])
    body = aircraft_from_config(config["airfoil"], config["aircraft"], config["assumptions"])
    assert wing.plunge_reference == body.airfoil.plunge_reference == "mid_chord"
    default = yaml.safe_load((ROOT / CONFIG).read_text())
    assert airfoil_from_config(default["airfoil"], default["assumptions"]).plunge_reference == "shear_centre"
    dimensions = default["reconstruction_search"]["dimensions"]
    assert list(dimensions)[-2:] == ["plunge_reference", "lag_realisation"]
    assert dimensions["plunge_reference"]["choices"] == ["shear_centre", "mid_chord"]
    assert dimensions["lag_realisation"]["choices"] == ["minimal", "roger"]


def test_the_paper_config_is_valid():
    assert config_errors(yaml.safe_load((ROOT / CONFIG).read_text()), SCHEMA) == []


# issue 17: the search's grid overrides are checked as the config is (each ran silently or failed mid-job)
@pytest.mark.parametrize("overrides, needle", [
    ({"cost_grid.airfoil.a_e.num": 1}, "cost_grid.airfoil.a_e.num: 1 is less than the minimum of 2"),
    ({"closed_loop.U_des": [6.0, 6.0]}, "closed_loop.U_des: [6.0, 6.0] has non-unique elements"),
    ({"stability.sweep_points": 5}, "stability.sweep_points: 5 is less than the minimum of 10"),
    ({"cost_grid.airfoil.a_e.num": 21.0}, "cost_grid.airfoil.a_e.num: 21.0 is not of type 'integer'"),
    ({"open_loop.airfoil.a_e.stop": -0.6}, "open_loop.airfoil.a_e: start == stop == -0.6"),
    ({"cost_grid.airfoil.chunks": 30}, "cost_grid.airfoil.chunks = 30: more chunks than shear-centre rows "
     "(cost_grid.airfoil.a_e.num = 21)"),
    ({"cost_grid.airfoil.a_e": {"start": -0.6, "stop": 0.2, "num": 3}},
     "key paths overlap ('cost_grid.airfoil.a_e.num' is inside 'cost_grid.airfoil.a_e')"),
])
def test_a_search_grid_override_is_checked_like_the_config_naming_the_key(overrides, needle):
    c = yaml.safe_load((ROOT / CONFIG).read_text())
    assert grid_override_errors(c, SCHEMA) == []
    c["reconstruction_search"]["grids"].update(overrides)
    errors = grid_override_errors(c, SCHEMA)
    assert len(errors) == 1 and "reconstruction_search.grids" in errors[0] and needle in errors[0], errors


@pytest.mark.parametrize("U, label", [(6.0, "6.0"), (6, "6.0"), (5.5, "5.5"), (6.25, "6.25"), (6.04, "6.04"),
                                      (10.0, "10.0"), (0.00001, "0.00001")])
def test_a_design_speed_label_carries_the_value_exactly(U, label):
    assert udes_label(U) == label and float(label) == U


def test_q_theta_is_the_aircraft_body_pitch_weight_and_the_airfoil_runs_without_it():
    c = _parsed("Q: {}", "Q: {theta: 2.0}")
    c["control"]["X0"]["theta"] = 0.05
    assert config_errors(c, SCHEMA) == []
    airfoil = airfoil_from_config(c["airfoil"], c["assumptions"])
    aircraft = aircraft_from_config(c["airfoil"], c["aircraft"], c["assumptions"])
    for_airfoil = control_settings(c["control"], c["assumptions"], airfoil)
    assert for_airfoil["Q"] is None and "theta" not in for_airfoil["X0"]
    for_aircraft = control_settings(c["control"], c["assumptions"], aircraft)
    assert for_aircraft["Q"] == {"theta": 2.0} and for_aircraft["X0"]["theta"] == 0.05
    weighted = cost_grid(aircraft, [-0.4], [6.0], X0=for_aircraft["X0"], Q=for_aircraft["Q"])
    plain = cost_grid(aircraft, [-0.4], [6.0], X0=for_aircraft["X0"])
    assert weighted.J[0, 0] != plain.J[0, 0]  # the weight reaches the aircraft's law
    for run, model in (("airfoil", airfoil), ("aircraft", aircraft)):
        entry = c["tailoring"][run]
        validate_settings(model, entry["design0"], tailoring_settings(entry, c["control"], c["assumptions"], model))


@pytest.mark.parametrize("name, field", [
    ("x_beta", "airfoil.x_alpha"),        # would build x_alpha = -0.025 (issue 17)
    ("body_mass_ratio", "aircraft.x_tail"),
    ("lqr_weighting", "airfoil.mu"),      # a setting read by name, pointed at a model field
    ("wing_coordinates", "aircraft.tail_ratio"),
    ("x_beta", None),
])
def test_an_assumption_field_other_than_the_one_it_documents_is_rejected_naming_it(name, field):
    c = yaml.safe_load((ROOT / CONFIG).read_text())
    c["assumptions"][name]["field"] = field
    assert config_errors(c, SCHEMA) == []  # the schema takes any text; the model checks it
    with pytest.raises(ValueError, match=re.escape(f"invalid assumptions.{name}.field = {field!r}: must be ")):
        aircraft_from_config(c["airfoil"], c["aircraft"], c["assumptions"])


def test_an_assumption_outside_the_config_sets_a_field_of_its_model_only():
    c = yaml.safe_load((ROOT / CONFIG).read_text())
    extra = {"value": 0.05, "alternatives": [], "source": "a user's own", "confidence": "low"}
    built = airfoil_from_config(c["airfoil"], {**c["assumptions"], "mine": {**extra, "field": "airfoil.x_beta"}})
    assert built.x_beta == 0.05
    with pytest.raises(ValueError, match=re.escape("assumptions.mine.field = 'airfoil.x_gamma': 'x_gamma' is not a")):
        airfoil_from_config(c["airfoil"], {**c["assumptions"], "mine": {**extra, "field": "airfoil.x_gamma"}})


CONTROL_HEADER = "# the assumption control_effort_scale; a key control.R is rejected, naming it.\ncontrol:\n"


@pytest.mark.parametrize("c", [4.0, 0.05])
def test_control_effort_scale_r_to_cr_is_q_to_q_over_c(c):
    """J = int(y'Qy + u'Ru) dt: scaling R by c scales the cost by c against Q/c, so the law is that
    of Q/c and R = 1 and the cost c times its cost (an identity of Eqs. 7-10), for both models."""
    scaled = _parsed("control_effort_scale:\n    value: 1.0", f"control_effort_scale:\n    value: {c}")
    assert config_errors(scaled, SCHEMA) == []
    base = yaml.safe_load((ROOT / CONFIG).read_text())
    for model in (airfoil_from_config(base["airfoil"], base["assumptions"]),
                  aircraft_from_config(base["airfoil"], base["aircraft"], base["assumptions"])):
        settings = control_settings(scaled["control"], scaled["assumptions"], model)
        assert settings["R"] == c
        law = lqr_design(model, 6.0, **settings)
        over_c = dict(base["control"], Q={name: 1.0 / c for name in model.coefficients().output_names})
        reference = lqr_design(model, 6.0, **control_settings(over_c, base["assumptions"], model))
        plain = lqr_design(model, 6.0, **control_settings(base["control"], base["assumptions"], model))
        assert law.ok and reference.ok
        np.testing.assert_allclose(law.G, reference.G, rtol=1e-8, atol=1e-10 * np.abs(law.G).max())
        assert law.J == pytest.approx(c * reference.J, rel=1e-8)
        assert not np.allclose(law.G, plain.G, rtol=1e-3)  # R reaches the law
    for run in ("airfoil", "aircraft"):
        model = aircraft_from_config(base["airfoil"], base["aircraft"], base["assumptions"]) if run == "aircraft" \
            else airfoil_from_config(base["airfoil"], base["assumptions"])
        assert tailoring_settings(scaled["tailoring"][run], scaled["control"], scaled["assumptions"], model)["R"] == c


@pytest.mark.parametrize("name, value", [("ks_set", "pairs_once"), ("move_limit_policy", "shrink_on_oscillation")])
def test_a_tailoring_assumption_reaches_both_runs(name, value):
    c = _parsed(f"  {name}:\n    value: {DEFAULTS[name]}", f"  {name}:\n    value: {value}")
    assert config_errors(c, SCHEMA) == []
    models = {"airfoil": airfoil_from_config(c["airfoil"], c["assumptions"]),
              "aircraft": aircraft_from_config(c["airfoil"], c["aircraft"], c["assumptions"])}
    for run, model in models.items():
        entry = c["tailoring"][run]
        settings = validate_settings(model, entry["design0"], tailoring_settings(entry, c["control"], c["assumptions"], model))
        assert settings[name] == value


DEFAULTS = {"ks_set": "all_eigenvalues", "move_limit_policy": "fixed"}


def test_the_old_control_r_key_is_rejected_naming_the_assumption():
    old = _parsed(CONTROL_HEADER, CONTROL_HEADER + "  R: 1.0\n")
    errors = config_errors(old, SCHEMA)
    assert errors == ["control.R: 1.0: this key is no longer read; it moved to assumptions.control_effort_scale.value "
                      "(set assumptions.control_effort_scale.value instead and delete this key)"], errors
    airfoil = airfoil_from_config(old["airfoil"], old["assumptions"])
    with pytest.raises(ValueError, match=re.escape("control.R = 1.0 is no longer read")
                       + ".*assumptions.control_effort_scale.value"):
        control_settings(old["control"], old["assumptions"], airfoil)


@pytest.mark.parametrize("old, new, needle", [
    ("control_effort_scale:\n    value: 1.0", "control_effort_scale:\n    value: 0.0",
     "assumptions.control_effort_scale.value: 0.0 is less than or equal to the minimum of 0"),
])
def test_a_bad_control_effort_scale_is_rejected_by_the_schema(old, new, needle):
    errors = config_errors(_parsed(old, new), SCHEMA)
    assert any(needle in e for e in errors), errors


def test_a_control_effort_scale_outside_its_range_is_rejected_naming_the_range():
    c = _parsed("control_effort_scale:\n    value: 1.0", "control_effort_scale:\n    value: 500.0")
    with pytest.raises(ValueError, match=re.escape("assumptions.control_effort_scale.value = 500.0: outside "
                                                   "its range [0.01, 100]")):
        check_assumption_ranges(c["assumptions"])


def test_design_parameter_ranges_have_one_source_the_model_classes():
    run = SCHEMA["definitions"]["tailoring_run"]["properties"]
    design0 = run["design0"]["properties"]
    names = list(Aircraft().design_ranges())
    assert list(design0) == names and run["settings"]["properties"]["parameters"]["items"]["enum"] == names
    assert all(spec == {"type": "number"} for spec in design0.values()), "numeric ranges belong to the models"


def test_a_design0_outside_the_model_range_is_rejected_naming_key_and_range():
    c = _parsed("design0: {a_e: -0.4, x_bar: 5.0", "design0: {a_e: -0.4, x_bar: 9.5")
    assert config_errors(c, SCHEMA) == []  # the schema leaves the range to the model
    aircraft = aircraft_from_config(c["airfoil"], c["aircraft"], c["assumptions"])
    entry = c["tailoring"]["aircraft"]
    with pytest.raises(ValueError, match=re.escape("design x_bar = 9.5: must be in (1, 9) semichords")):
        validate_settings(aircraft, entry["design0"], tailoring_settings(entry, c["control"], c["assumptions"], aircraft))


# --- YAML files: strict reading, named by file, line and column -------------------------------

@pytest.mark.parametrize("text, needle", [
    ("a: 1\nb: 2\na: 3\n", "line 3, column 1: duplicate key 'a' (first given at line 1, column 1)"),
    ("a:\n  b: 1\n  b: 2\n", "line 3, column 3: duplicate key 'b'"),
    ("", "line 1, column 1: the file is empty"),
    ("# only a comment\n", "line 1, column 1: the file is empty"),
    ("a: [1, 2\nb: 3\n", "line 2, column 2"),
    ("- a\n- b\n", "line 1, column 1: the document is a list; it must be a mapping"),
    ("42\n", "the document is a single value 42"),
])
def test_a_yaml_file_that_would_be_misread_is_rejected_naming_file_line_and_column(tmp_path, text, needle):
    path = tmp_path / "some.yaml"
    path.write_text(text)
    with pytest.raises(ConfigError, match="some.yaml") as error:
        load_yaml(path)
    assert needle in str(error.value)


def test_keys_merged_in_with_an_anchor_may_be_overridden(tmp_path):
    path = tmp_path / "anchors.yaml"
    path.write_text("base: &b {x: 1, y: 2}\nother:\n  <<: *b\n  y: 3\n")
    assert load_yaml(path)["other"] == {"x": 1, "y": 3}


# --- start-up: the pipeline stops before any job (Snakemake dry runs) -------------------------

@pytest.mark.parametrize("old, new, needles", [
    ("  mu: 40.0\n", "  mu: 40.0\n  mu: 80.0\n", [f"{CONFIG}, line 10, column 3: duplicate key 'mu'"]),
    ("  mu: 40.0\n", "  mu: [40.0\n", [f"{CONFIG}, line 10, column 4"]),
    (COST_AIRFOIL, COST_AIRFOIL.replace("num: 81", "num: 41.0"), ["cost_grid.airfoil.a_e.num: 41.0"]),
    ("alpha_e: 0.1745", "alpha_e: .nan", ["control.X0.alpha_e = nan"]),
    (CONTROL_HEADER, CONTROL_HEADER + "  R: 2.0\n", ["control.R: 2.0: this key is no longer read; it moved to "
                                                      "assumptions.control_effort_scale.value"]),
])
def test_a_bad_config_file_stops_the_pipeline_at_start_up(tmp_path, old, new, needles):
    project = _copy_project(tmp_path)
    (project / CONFIG).write_text(_config_text(old, new))
    _assert_rejected(project, *needles)


def test_an_assumption_pointed_at_another_field_stops_the_pipeline_at_start_up(tmp_path):
    project = _copy_project(tmp_path)
    (project / CONFIG).write_text(_config_text("field: airfoil.x_beta", "field: airfoil.x_alpha"))
    _assert_rejected(project, "config: invalid model configuration: invalid assumptions.x_beta.field = "
                              "'airfoil.x_alpha': must be 'airfoil.x_beta'")


GRID_FIRST = "    stability.sweep_points: 40\n"  # the first line of reconstruction_search.grids


@pytest.mark.parametrize("line, needles", [
    ("    closed_loop.U_des: [6.0, 6.0]\n", ["config: invalid reconstruction_search.grids:",
                                              "reconstruction_search.grids, with its overrides applied: "
                                              "closed_loop.U_des: [6.0, 6.0] has non-unique elements"]),
    ("    cost_grid.aircraft.chunks: 2.0\n", ["cost_grid.aircraft.chunks: 2.0 is not of type 'integer'"]),
    # past the schema, the models are built from it too, as from the config
    ("    assumptions.x_beta.value: 0.5\n", ["config: reconstruction_search.grids, with its overrides "
                                              "applied: invalid model configuration:", "x_beta"]),
])
def test_a_bad_search_grid_override_stops_the_pipeline_at_start_up(tmp_path, line, needles):
    project = _copy_project(tmp_path)
    (project / CONFIG).write_text(_config_text(GRID_FIRST, GRID_FIRST + line))
    _assert_rejected(project, *needles)


def test_a_config_file_given_on_the_command_line_is_read_strictly_too(tmp_path):
    project = _copy_project(tmp_path)
    (project / "extra.yaml").write_text("control:\n  workers: 1\n  workers: 2\n")
    code, message = _dry_run(project, "--configfile", "extra.yaml")
    assert code != 0 and "extra.yaml, line 3, column 3: duplicate key 'workers'" in message, message


def test_an_empty_config_file_stops_the_pipeline_naming_it(tmp_path):
    project = _copy_project(tmp_path)
    (project / CONFIG).write_text("")
    _assert_rejected(project, f"{CONFIG}, line 1, column 1: the file is empty")


@pytest.mark.parametrize("name, text, needles", [
    ("listed.yaml", "- description: a list\n- base: airfoil\n", ["workflow/studies/listed.yaml, line 1, column 1",
                                                                 "the document is a list"]),
    ("twice.yaml", "description: a study given a key twice\nbase: airfoil\nbase: aircraft\nproducts: [boundaries]\n",
     ["workflow/studies/twice.yaml, line 3, column 1: duplicate key 'base'"]),
    ("blank.yaml", "", ["workflow/studies/blank.yaml, line 1, column 1: the file is empty"]),
    ("broken.yml", 'description: "unterminated\nbase: airfoil\n', ["workflow/studies/broken.yml, line 3, column 1"]),
    ("odd.yaml", "description: a study with an infinite mass ratio\nbase: airfoil\nproducts: [boundaries]\n"
     "overrides: {airfoil: {mu: .inf}}\n", ["study 'odd'", "overrides.airfoil.mu = inf"]),
    # the search runs on the config alone: a study's search settings would be ignored (issue 17)
    ("searching.yaml", "description: a study with its own search\nbase: airfoil\nproducts: [boundaries]\n"
     "overrides: {reconstruction_search: {seed: 7}}\n", ["study 'searching'", "overrides.reconstruction_search: a "
                                                         "study cannot change the reconstruction search"]),
])
def test_a_bad_study_file_stops_the_pipeline_naming_it(tmp_path, name, text, needles):
    project = _copy_project(tmp_path)
    (project / "workflow" / "studies" / name).write_text(text)
    _assert_rejected(project, *needles)


def test_a_study_saved_as_yml_is_read_like_yaml_and_one_name_needs_one_file(tmp_path):
    project = _copy_project(tmp_path)
    study = "description: a study saved with the yml extension\nbase: airfoil\nproducts: [boundaries]\n"
    (project / "workflow" / "studies" / "short_ext.yml").write_text(study)
    code, message = _dry_run(project, "short_ext")
    assert code == 0 and "results/studies/short_ext/figures/fig06.png" in message, message
    (project / "workflow" / "studies" / "short_ext.yaml").write_text(study)
    _assert_rejected(project, "short_ext", "two files")


def test_design_speed_files_carry_the_configured_value(tmp_path):
    project = _copy_project(tmp_path)
    (project / CONFIG).write_text(_config_text("U_des: [6.0, 5.5, 6.5]", "U_des: [6.25, 6.0, 6.04]"))
    code, message = _dry_run(project, "--forceall")
    assert code == 0, message
    for label in ("6.25", "6.0", "6.04"):
        assert f"results/figures/fig06_udes{label}.png" in message
    assert "udes6.2." not in message and "udes6.2_" not in message


def test_q_theta_in_the_config_passes_start_up(tmp_path):
    project = _copy_project(tmp_path)
    (project / CONFIG).write_text(_config_text("Q: {}", "Q: {theta: 2.0}"))
    code, message = _dry_run(project)
    assert code == 0, message


def test_jobs_run_in_a_clone_and_venv_whose_paths_have_a_space(tmp_path):
    """Snakemake runs ``script:`` jobs with the interpreter's path unquoted (exit status 127)."""
    spaced = tmp_path / "a clone"
    project = _copy_project(spaced)
    (spaced / "the venv").symlink_to(Path(sys.prefix), target_is_directory=True)
    python = spaced / "the venv" / "bin" / Path(sys.executable).name
    target = "results/data/fig01_geometry.csv"
    env = {**os.environ, "PYTHONDONTWRITEBYTECODE": "1"}
    result = subprocess.run([str(python), "-m", "snakemake", "-j1", target], cwd=project, capture_output=True,
                            text=True, env=env)
    assert result.returncode == 0, result.stdout + result.stderr
    assert (project / target).is_file()
