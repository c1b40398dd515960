"""The pipeline as users drive it: config validation at start-up, lint, and exact reruns."""
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

ROOT = Path(__file__).resolve().parents[1]
SNAKEMAKE = [sys.executable, "-m", "snakemake"]


def _copy_project(tmp_path):
    for name in ("Snakefile", "workflow", "src", "paper", "results/reference", "environment.lock"):
        src, dst = ROOT / name, tmp_path / name
        dst.parent.mkdir(parents=True, exist_ok=True)
        (shutil.copytree if src.is_dir() else shutil.copy)(src, dst)
    for cache in tmp_path.rglob("__pycache__"):
        shutil.rmtree(cache)
    return tmp_path


def _run(cwd, *args):
    return subprocess.run(SNAKEMAKE + list(args), cwd=cwd, capture_output=True, text=True)


def _with_config(tmp_path, edit):
    project = _copy_project(tmp_path)
    path = project / "workflow" / "config" / "config.yaml"
    config = yaml.safe_load(path.read_text())
    edit(config)
    path.write_text(yaml.safe_dump(config))
    return project


@pytest.mark.parametrize("edit, needle", [
    (lambda c: c["airfoil"].update(omega_theta=3.0), "omega_theta"),
    (lambda c: c.update(plot_style="dark"), "plot_style"),
    (lambda c: c["airfoil"].update(mu=-1.0), "mu"),
    (lambda c: c["open_loop"]["airfoil"]["a_e"].update(num=1), "num"),
    (lambda c: c["assumptions"]["stiffness_convention"].update(value="soft"), "soft"),
    (lambda c: c["airfoil"].pop("omega_h"), "omega_h"),
    # passes the schema, rejected by the model with the key named
    (lambda c: c["airfoil"].update(r_alpha_sq=0.03), "r_alpha_sq"),
])
def test_invalid_config_rejected_at_start_up_naming_the_key(tmp_path, edit, needle):
    project = _with_config(tmp_path, edit)
    result = _run(project, "-n")
    assert result.returncode != 0
    assert needle in result.stdout + result.stderr
    written = [p for p in (project / "results").rglob("*") if p.is_file() and "reference" not in p.parts]
    assert written == [], "a rejected config must leave no output behind"


def test_every_figure_but_fig01_has_one_drawing_function_in_the_figure_script():
    # FIGURES_DRAWN (figures.smk) names, per figure, the function of workflow/scripts/figures.py
    # that draws it in the study's figure job; workflow/README.md lists them
    drawn = dict(re.findall(r'^    "(fig[^"]+)": \(\n        "(\w+)",', (ROOT / "workflow/rules/figures.smk").read_text(), re.M))
    assert set(drawn) == {f"fig{n:02d}" for n in range(2, 14) if n != 6} | {"fig06_udes{udes}"}
    script = (ROOT / "workflow/scripts/figures.py").read_text()
    assert set(re.findall(r"^def (\w+)\(data, p\):", script, re.M)) == set(drawn.values())
    readme = (ROOT / "workflow/README.md").read_text()
    assert all(f"| `{draw}` |" in readme for draw in drawn.values())


def test_lint_is_clean():
    result = _run(ROOT, "--lint")
    assert result.returncode == 0, result.stdout + result.stderr


def test_a_dry_run_plans_every_figure():
    result = _run(ROOT, "-n", "--forceall")
    assert result.returncode == 0, result.stderr
    for rule in ("fig01", "figures_paper", "aircraft_open_loop_boundaries", "airfoil_boundaries_paper"):
        assert rule in result.stdout


def _planned_jobs(project):
    out = _run(project, "-n", "--quiet", "rules").stdout
    rules = set()
    for line in out.splitlines():
        parts = line.split()
        if len(parts) == 2 and parts[1].isdigit() and parts[0] not in ("total", "job"):
            rules.add(parts[0])
    return rules - {"all"}


@pytest.mark.slow
def test_src_change_reruns_exactly_the_targets_that_use_it(built_project):
    project = built_project
    assert _planned_jobs(project) == set()
    # the report embeds every figure and shows the claims and the verification of the data
    # one figure job per study draws all its figures but Fig. 1
    study_figures = {"figures_paper", "figures_heavy_wing", "figures_seconds_weighting"}
    # the sweep's figure is drawn by the job that writes the sweep's table, which verify_data reads
    figure_rules = study_figures | {"assumption_sweep", "verify_data", "report"}
    # each tailoring job also writes its root loci (and the aircraft's, its final poles and zeros)
    tailoring_products = {"airfoil_tailoring", "aircraft_tailoring", "airfoil_pole_zero",
                          "figures_paper", "figures_seconds_weighting",
                          # the sweeps module imports tailoring: the assumption variants (one job in a dry
                          # run, which has one core: assumptions.smk) and the weighting study
                          "assumption_variants_1of1", "assumption_sweep", "lqr_weighting_study",
                          "claims", "verify_data", "report",
                          # the search answer's histories of the default and the supported set
                          "answer_airfoil", "answer_aircraft", "answer_figures"}
    boundaries = {f"airfoil_boundaries_{name}" for name in ("paper", "heavy_wing", "seconds_weighting")}
    # the search answer's figures (workflow/rules/answer.smk) are drawn by the plots module too
    cases = {
        "figures/plots.py": figure_rules | {"answer_figures"},
        "figures/schematic.py": {"fig01", "verify_data", "report"},
        # the one figure style: every figure (aeroservo.figures.style)
        "figures/style.py": figure_rules | {"answer_figures", "fig01", "rulegraph"},
        "figures/aeroservo.mplstyle": figure_rules | {"answer_figures", "fig01", "rulegraph"},
        "design/tailoring.py": tailoring_products,
        # the answer's tables build candidates through aeroservo.paper.search, which imports the claims
        # (a module of the subpackage aeroservo.paper.claims: its __init__ imports every one)
        "paper/claims/records.py": {"claims", "report", "answer_airfoil", "answer_aircraft", "answer_figures",
                              "verify_data"},
        "tools/rulegraph.py": {"rulegraph", "report"},
        # the start-up loading of the studies, which add rules, is the rule graph's code too
        "workflow/studies.py": {"rulegraph", "report"},
        # the oracle's table beside Fig. 6's open-loop curves, written by the job of Fig. 6's tables
        # (which the claims read)
        "physics/flutter.py": {*boundaries, *study_figures, "claims", "verify_data", "report"},
    }
    for module, expected in cases.items():
        path = project / "src" / "aeroservo" / module
        original, stat = path.read_text(), path.stat()
        path.write_text(original + "\n# a change\n")
        assert _planned_jobs(project) == expected, module
        path.write_text(original)
        os.utime(path, ns=(stat.st_atime_ns, stat.st_mtime_ns))  # restored as it was: nothing to rerun


# The jobs of the airfoil's tables, in the paper's tree and in each study's.
AIRFOIL_JOBS = {"airfoil_tailoring", "airfoil_pole_zero", "airfoil_boundaries_paper", "airfoil_boundaries_heavy_wing",
                "airfoil_boundaries_seconds_weighting"}


@pytest.mark.slow
def test_an_aircraft_only_assumption_leaves_every_airfoil_job_up_to_date(built_project):
    """A job's parameters are what its case reads (aeroservo.pipeline.cases.case_config): the aircraft's
    body mass ratio reruns the aircraft's jobs, and no job of the airfoil's tables."""
    path = built_project / "workflow" / "config" / "config.yaml"
    config = yaml.safe_load(path.read_text())
    config["assumptions"]["body_mass_ratio"]["value"] = 2.0
    path.write_text(yaml.safe_dump(config, sort_keys=False))  # a user's edit of one value
    planned = _planned_jobs(built_project)
    assert {"aircraft_tailoring", "aircraft_open_loop_boundaries", "aircraft_pole_zero", "fig01"} <= planned
    assert not planned & AIRFOIL_JOBS
    # the airfoil's cost grid (fig05) and the aircraft's (fig03) share one rule: only fig03's reruns
    changed = {Path(line).name for line in _run(built_project, "--list-changes", "params").stdout.split()}
    assert "fig03_cost.csv" in changed and "fig05_cost.csv" not in changed


RULEGRAPH = "results/dag/rulegraph.png"


def _rulegraph_planned(project) -> bool:
    out = _run(project, RULEGRAPH, "-n", "--quiet", "rules")
    assert out.returncode == 0, out.stderr[-2000:]
    return any(line.split()[:1] == ["rulegraph"] for line in out.stdout.splitlines())


@pytest.mark.slow
def test_adding_or_removing_a_study_redraws_the_rule_graph(tmp_path):
    """A study brings its own rules (figures_<study>, ...), so the report's rule graph must follow it."""
    project = _copy_project(tmp_path)
    done = _run(project, RULEGRAPH, "-j1", "--quiet")
    assert done.returncode == 0, done.stderr[-2000:]
    assert not _rulegraph_planned(project)
    study = project / "workflow" / "studies" / "light_wing.yaml"
    study.write_text("description: The Edwards airfoil at mass ratio 20.\nbase: airfoil\n"
                     "products: [boundaries]\noverrides:\n  airfoil: {mu: 20.0}\n")
    assert _rulegraph_planned(project), "a new study leaves the rule graph as it was"
    study.unlink()
    shipped = project / "workflow" / "studies" / "heavy_wing.yaml"
    shipped.unlink()
    assert _rulegraph_planned(project), "a removed study leaves the rule graph as it was"
    shutil.copy2(ROOT / "workflow" / "studies" / "heavy_wing.yaml", shipped)  # as built: nothing to redraw
    assert not _rulegraph_planned(project)
    # the config decides some rules too (cost_grid_chunk exists only for a grid of more than one chunk)
    config = project / "workflow" / "config" / "config.yaml"
    config.write_text(config.read_text().replace("    chunks: 1\n", "    chunks: 2\n", 1))
    assert _rulegraph_planned(project), "a config edit leaves the rule graph as it was"
