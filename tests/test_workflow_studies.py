"""aeroservo.workflow.studies, called directly (no Snakemake): the studies and the assumption
variants that workflow/rules/common.smk loads at start-up, and the messages it stops with."""
import copy
from pathlib import Path

import pytest
import yaml

from aeroservo.pipeline.cases import Case
from aeroservo.workflow import studies
from aeroservo.workflow.config_checks import ConfigError, load_yaml

ROOT = Path(__file__).resolve().parents[1]
CONFIG = load_yaml(ROOT / "workflow" / "config" / "config.yaml")
CONFIG_SCHEMA = load_yaml(ROOT / "workflow" / "schemas" / "config.schema.yaml")
STUDY_SCHEMA = load_yaml(ROOT / "workflow" / "schemas" / "study.schema.yaml")
# as common.smk's PRODUCT_FIGURES, which the functions take as an argument
PRODUCTS = {"airfoil": {"boundaries": ["fig06"], "cost_grid": ["fig05"]},
            "aircraft": {"boundaries": ["fig02"], "schematic": ["fig01"]}}
RULES = {"all", "report", "cost_grid"}
STUDY = {"description": "a heavier wing", "base": "airfoil", "products": ["boundaries"],
         "overrides": {"airfoil": {"mu": 80.0}, "closed_loop": {"U_des": [6.0]}}}


def _load(tmp_path, files):
    """load_studies on a project whose studies' folder holds ``files`` ({name: mapping or text})."""
    folder = tmp_path / "workflow" / "studies"
    folder.mkdir(parents=True)
    for name, study in files.items():
        (folder / name).write_text(study if isinstance(study, str) else yaml.safe_dump(study))
    return studies.load_studies(CONFIG, CONFIG_SCHEMA, STUDY_SCHEMA, folder, RULES, PRODUCTS, tmp_path)


def _rejected(tmp_path, files, *needles):
    with pytest.raises(ConfigError) as raised:
        _load(tmp_path, files)
    for needle in needles:
        assert needle in str(raised.value), str(raised.value)


def test_the_paper_comes_first_and_a_study_is_merged_onto_the_config(tmp_path):
    loaded = _load(tmp_path, {"heavy.yaml": STUDY})
    assert list(loaded) == ["results", "results/studies/heavy"]
    paper, heavy = loaded.values()
    assert paper["name"] == "paper" and paper["config"] is CONFIG and isinstance(paper["case"], Case)
    assert paper["base"] == ["airfoil", "aircraft"] and paper["products"] == ["boundaries", "schematic"]
    assert heavy["config"]["airfoil"]["mu"] == 80.0 and heavy["case"].airfoil.model.mu == 80.0
    # the merge replaces the values it names and keeps every other of their sections
    assert heavy["config"]["airfoil"] == {**CONFIG["airfoil"], "mu": 80.0}
    assert heavy["config"]["closed_loop"] == {**CONFIG["closed_loop"], "U_des": [6.0]}
    assert CONFIG["airfoil"]["mu"] != 80.0  # the config is not modified
    assert {key: heavy[key] for key in ("name", "base", "products", "description", "file", "overrides")} == {
        "name": "heavy", "base": ["airfoil"], "products": ["boundaries"], "description": "a heavier wing",
        "file": "workflow/studies/heavy.yaml", "overrides": STUDY["overrides"]}


def test_a_study_without_overrides_is_the_config(tmp_path):
    study = {key: STUDY[key] for key in ("description", "base", "products")}
    heavy = _load(tmp_path, {"plain.yml": study})["results/studies/plain"]
    assert heavy["config"] == CONFIG and heavy["overrides"] == {}


@pytest.mark.parametrize("name", ["Heavy", "2wing", "heavy-wing"])
def test_a_study_name_that_cannot_name_a_target_is_rejected(tmp_path, name):
    _rejected(tmp_path, {f"{name}.yaml": STUDY}, f"study {name!r} (workflow/studies/{name}.yaml): the file name "
              "must be lower case letters, digits and _ (it names the target)")


@pytest.mark.parametrize("name", ["report", "all", "paper", "figures_heavy", "assumption_variants_1of2"])
def test_a_study_named_like_a_rule_is_rejected(tmp_path, name):
    _rejected(tmp_path, {f"{name}.yaml": STUDY}, f"study {name!r} (workflow/studies/{name}.yaml): {name!r} is "
              "already a rule of the pipeline", "rename the file")


def test_two_files_of_one_name_are_rejected(tmp_path):
    _rejected(tmp_path, {"heavy.yaml": STUDY, "heavy.yml": STUDY}, "study 'heavy': two files "
              "['workflow/studies/heavy.yaml', 'workflow/studies/heavy.yml'] define it; keep one")


@pytest.mark.parametrize("section, why", [
    ("reconstruction_search", "a study cannot change the reconstruction search"),
    ("cost_model", "a study cannot change the cost model"),
])
def test_a_study_may_not_override_what_only_the_config_sets(tmp_path, section, why):
    study = copy.deepcopy(STUDY)
    study["overrides"][section] = {"seed": 7}
    _rejected(tmp_path, {"odd.yaml": study}, f"study 'odd' (workflow/studies/odd.yaml): overrides.{section}: {why}",
              "would be ignored; remove it")


@pytest.mark.parametrize("change, needles", [
    ({"overrides": {"airfoil": {"omega_theta": 1.0}}}, ["study 'odd'", ", merged onto the config", "omega_theta"]),
    ({"overrides": {"airfoil": {"r_alpha_sq": 0.01}}}, ["study 'odd' (workflow/studies/odd.yaml): invalid model "
                                                         "configuration:", "r_alpha_sq"]),
    ({"products": ["schematic"]}, ["products ['schematic'] do not exist for base 'airfoil'; valid: "
                                   "['boundaries', 'cost_grid']"]),
    ({"description": None}, ["study 'odd'", "description"]),
])
def test_a_bad_study_is_rejected_naming_it_and_the_key(tmp_path, change, needles):
    _rejected(tmp_path, {"odd.yaml": {**STUDY, **change}}, *needles)


def test_a_bad_config_is_named_before_any_study(tmp_path):
    config = copy.deepcopy(CONFIG)
    config["airfoil"]["r_alpha_sq"] = 0.01
    folder = tmp_path / "studies"
    folder.mkdir()
    for twin in ("x.yaml", "x.yml"):  # a study's problem, not reached
        (folder / twin).write_text(yaml.safe_dump(STUDY))
    with pytest.raises(ConfigError, match=r"^config: invalid model configuration: .*r_alpha_sq"):
        studies.load_studies(config, CONFIG_SCHEMA, STUDY_SCHEMA, folder, RULES, PRODUCTS, tmp_path)


def test_every_alternative_of_every_assumption_is_a_variant_of_the_config():
    variants = studies.assumption_variants(CONFIG)
    expected = [("baseline", 0)] + [(name, i) for name, entry in CONFIG["assumptions"].items()
                                    for i in range(1, len(entry["alternatives"]) + 1)]
    assert list(variants) == expected
    assert variants[("baseline", 0)] == (None, CONFIG)
    value, variant = variants[("actuator_damping", 2)]
    assert value == CONFIG["assumptions"]["actuator_damping"]["alternatives"][1]
    assert variant["assumptions"]["actuator_damping"] == {**CONFIG["assumptions"]["actuator_damping"], "value": value}
    assert {k: v for k, v in variant.items() if k != "assumptions"} == {k: v for k, v in CONFIG.items()
                                                                         if k != "assumptions"}
    assert CONFIG["assumptions"]["actuator_damping"]["value"] != value


@pytest.mark.parametrize("name, value, needle", [
    ("x_beta", 0.5, "invalid assumptions.x_beta.value = 0.5: outside its range"),  # the range
    ("wagner_approximation", "sears", "must be one of 'jones'"),  # an airfoil model's value
    ("body_mass_ratio", -1.0, "body_mass_ratio"),  # an aircraft-only value
])
def test_a_bad_alternative_is_rejected_naming_the_variant(name, value, needle):
    config = copy.deepcopy(CONFIG)
    config["assumptions"][name]["alternatives"] = [value]
    if name != "x_beta":  # the model's own check, not the range's
        config["assumptions"][name].pop("range", None)
    with pytest.raises(ConfigError) as raised:
        studies.assumption_variants(config)
    message = str(raised.value)
    assert message.startswith(f"assumption sweep {name} = {value!r}: invalid model configuration: ") and needle in message


def test_variant_params_and_shares_cover_every_variant_once():
    variants = studies.assumption_variants(CONFIG)
    files = studies.variant_files(variants)
    assert files[0] == "results/assumptions/baseline/0.csv" and len(set(files)) == len(variants)
    params = studies.variant_params(CONFIG, variants)
    assert params["config"] == {k: CONFIG[k] for k in studies.VARIANT_SECTIONS}
    assert list(params["variants"]) == files
    assert params["variants"][files[0]] == {"assumption": "baseline", "value": None}
    for jobs in (1, 2, 3, len(files)):
        shares = [studies.variant_share(variants, part, jobs) for part in range(1, jobs + 1)]
        assert sorted(sum(shares, [])) == sorted(files) and all(shares)
