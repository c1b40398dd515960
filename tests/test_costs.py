"""The start-up CPU-time estimate (issue 17, item 5): it scales with the grid sizes, the default
build is below the reporting threshold and prints nothing, every cap at once prints the estimate
and what drives it, and the default build's estimate is near its measured CPU time."""
from __future__ import annotations

import copy
import re
import subprocess
import sys
from pathlib import Path

import pytest
import yaml

from aeroservo.tools.costs import build_cpu_estimate, duration_text
from aeroservo.pipeline.cases import deep_merge

ROOT = Path(__file__).resolve().parents[1]
CONFIG = yaml.safe_load((ROOT / "workflow" / "config" / "config.yaml").read_text())
SCHEMA = yaml.safe_load((ROOT / "workflow" / "schemas" / "config.schema.yaml").read_text())
HEADER = "CPU-time estimate of these targets"

# The default build's CPU time (the paper and both studies, 24 jobs), measured once, not timed
# here: a forced rebuild of 5293102 (with the cost model of the next commits), `/usr/bin/time
# .venv/bin/snakemake -j2 --forceall --quiet` with tests/benchmarks/job_cpu/sitecustomize.py,
# 2026-12-24, at a load average of 5.5 (other sessions' jobs, as when cost_model.per_call was
# measured): 57.2 s user + 4.8 s sys = 62.0 s (60.4 s in the Python processes of the job log);
# the estimate with the committed costs is 56.9 s. A quiet machine took 48-49 s user + 2.8 s sys
# (README, "Speed").
MEASURED_DEFAULT_BUILD_S = 62.0


def _studies(config):
    found = []
    for path in sorted((ROOT / "workflow" / "studies").glob("*.yaml")):
        study = yaml.safe_load(path.read_text())
        found.append({"name": path.stem, "base": [study["base"]], "products": study["products"],
                      "config": deep_merge(copy.deepcopy(config), study.get("overrides", {}))})
    return found


def _part(estimate, name):
    return sum(c.seconds for c in estimate.contributions if c.part == name)


def _synthetic(config, **costs):
    """``config`` with every per-call cost 0 but ``costs``."""
    config = copy.deepcopy(config)
    for name, entry in config["cost_model"]["per_call"].items():
        entry["seconds"] = costs.get(name, 0.0)
    return config


def _set(config, path, value):
    config = copy.deepcopy(config)
    node = config
    for key in path[:-1]:
        node = node[key]
    node[path[-1]] = value(node[path[-1]])
    return config


def _twice(value):
    return 2 * value  # a count doubled, or a list twice as long (the estimate counts its entries)


@pytest.mark.parametrize("path, part", [
    (("cost_grid", "airfoil", "a_e", "num"), "cost_grid.airfoil"),
    (("cost_grid", "aircraft", "a_e", "num"), "cost_grid.aircraft"),
    (("open_loop", "aircraft", "a_e", "num"), "open_loop.aircraft"),
    (("open_loop", "aircraft", "tail_ratio"), "open_loop.aircraft"),
    (("open_loop", "airfoil", "a_e", "num"), "open_loop.airfoil"),
    (("closed_loop", "a_e", "num"), "closed_loop"),
    (("closed_loop", "U_des"), "closed_loop"),
    (("pole_zero", "aircraft", "U", "num"), "pole_zero.aircraft"),
    (("pole_zero", "airfoil", "outputs"), "pole_zero.airfoil"),
])
def test_doubling_a_grid_doubles_its_part(path, part):
    before = build_cpu_estimate(CONFIG)
    after = build_cpu_estimate(_set(CONFIG, path, _twice))
    assert _part(before, part) > 0
    assert _part(after, part) == pytest.approx(2 * _part(before, part), rel=1e-12)
    others = [c for c in before.contributions if c.part not in (part, "figures")]
    assert all(c in after.contributions for c in others), "a grid moves its own part only"


def test_each_part_is_its_count_of_calls_times_their_cost():
    c = _synthetic(CONFIG, cost_grid_point_airfoil=1.0, boundaries_aircraft_sweep_point=1.0,
                   tailoring_speed_aircraft=1.0, search_candidate=1.0, job=1.0)
    e = build_cpu_estimate(c, search=True)
    assert _part(e, "cost_grid.airfoil") == 81 * 81
    # the sweep of Fig. 2's 81 x 6 calls, and the cost grid's open-loop boundaries over its 81 rows
    assert _part(e, "open_loop.aircraft") == 81 * 6 * 400 and _part(e, "cost_grid.aircraft") == 81 * 400
    assert _part(e, "tailoring.aircraft") == (19 + 1) * 9 + 20 * 400  # cycles 0..19, 9 speeds, each checked
    assert _part(e, "reconstruction_search") == 1024 + 1 + 1024
    doubled = build_cpu_estimate(_set(c, ("stability", "sweep_points"), _twice))
    assert _part(doubled, "open_loop.aircraft") == 2 * _part(e, "open_loop.aircraft")


def test_chunks_are_jobs_and_a_study_is_its_products():
    c = _synthetic(CONFIG, job=1.0, cost_grid_point_airfoil=1.0, figure=1.0)
    jobs = _part(build_cpu_estimate(c), "jobs' start-up")
    chunked = build_cpu_estimate(_set(c, ("cost_grid", "airfoil", "chunks"), lambda _: 9))
    assert _part(chunked, "jobs' start-up") == jobs + 9  # nine chunk jobs beside the one that gathers
    study = {"name": "wide", "base": ["airfoil"], "products": ["cost_grid"], "config": c}
    alone = build_cpu_estimate(c, [study], paper=False)
    assert [p.part for p in alone.contributions] == ["wide: cost_grid.airfoil", "figures", "jobs' start-up"]
    assert _part(alone, "jobs' start-up") == 2  # the grid's job and the study's figure job


def test_the_report_names_the_total_and_the_three_largest_parts():
    e = build_cpu_estimate(_set(CONFIG, ("cost_model", "report_above_minutes"), lambda _: 1e-3))
    lines = e.report().splitlines()
    assert len(lines) == 4 and lines[0].startswith(HEADER) and duration_text(e.seconds) in lines[0]
    assert [line.split(":")[0].strip() for line in lines[1:]] == [c.part for c in e.largest(3)]
    assert e.largest(3)[0].seconds >= e.largest(3)[1].seconds >= e.largest(3)[2].seconds
    assert [duration_text(s) for s in (40, 180, 5.4 * 3600)] == ["40 s", "3 min", "5.4 h"]


def test_the_default_build_is_below_the_threshold_and_near_its_measured_cpu_time():
    e = build_cpu_estimate(CONFIG, _studies(CONFIG))
    assert e.seconds < 60 * CONFIG["cost_model"]["report_above_minutes"] and e.report() == ""
    assert MEASURED_DEFAULT_BUILD_S / 2 <= e.seconds <= 2 * MEASURED_DEFAULT_BUILD_S, e.seconds


def test_every_call_cost_says_where_it_comes_from():
    entries = CONFIG["cost_model"]["per_call"]
    assert set(entries) == set(SCHEMA["properties"]["cost_model"]["properties"]["per_call"]["required"])
    for name, entry in entries.items():
        assert entry["seconds"] > 0 and "bench_cost_model.py" in entry["source"], name


def every_cap():
    """A config file setting every count the schema caps to its maximum: each grid's points, the
    cost grids' chunks, the sweep points, the tailoring cycles and the workers (the search's own
    grids keep one chunk, as a 21-row grid cannot take 1000)."""
    definitions, properties = SCHEMA["definitions"], SCHEMA["properties"]
    num = definitions["grid"]["properties"]["num"]["maximum"]
    chunks = properties["cost_grid"]["properties"]["airfoil"]["properties"]["chunks"]["maximum"]

    def capped(node):
        out = {}
        for key, value in node.items():
            if isinstance(value, dict) and {"start", "stop", "num"} <= set(value):
                out[key] = {"num": num}
            elif key == "chunks":
                out[key] = chunks
            elif isinstance(value, dict) and capped(value):
                out[key] = capped(value)
        return out

    caps = capped({k: v for k, v in CONFIG.items() if k not in ("reconstruction_search", "cost_model")})
    caps["stability"] = {"sweep_points": properties["stability"]["properties"]["sweep_points"]["maximum"]}
    cycles = definitions["tailoring_run"]["properties"]["settings"]["properties"]["max_cycles"]["maximum"]
    caps["tailoring"].update({run: {"settings": {"max_cycles": cycles}} for run in ("airfoil", "aircraft")})
    caps["control"] = {"workers": properties["control"]["properties"]["workers"]["maximum"]}
    caps["reconstruction_search"] = {"grids": {f"cost_grid.{m}.chunks": 1 for m in ("airfoil", "aircraft")}}
    return caps


def test_every_cap_at_once_is_hours_driven_by_the_sweeps():
    e = build_cpu_estimate(deep_merge(copy.deepcopy(CONFIG), every_cap()))
    assert e.seconds > 3600 and e.report().startswith(HEADER)
    assert "open_loop.aircraft" in [c.part for c in e.largest(3)]


def _planned_jobs(message):
    """The jobs a dry run's job stats plan, without the target rule ``all`` (no process)."""
    total = int(re.search(r"^total\s+(\d+)", message, re.M).group(1))
    return total - len(re.findall(r"^all\s+1$", message, re.M)[:1])


def test_a_dry_run_prints_the_estimate_above_the_threshold_only(tmp_path):
    from test_config import _copy_project, _dry_run

    project = _copy_project(tmp_path)
    (project / "caps.yaml").write_text(yaml.safe_dump(every_cap()))
    code, message = _dry_run(project)
    assert code == 0, message
    assert HEADER not in message  # the default build stays quiet
    # nothing is built in the copy: the dry run plans every job, and the estimate counts the same
    # (a dry run without --cores has one core: one assumption-variant job, assumptions.smk)
    assert _planned_jobs(message) == build_cpu_estimate(CONFIG, _studies(CONFIG), variant_jobs=1).jobs
    capped = deep_merge(copy.deepcopy(CONFIG), every_cap())
    for quiet in ([], ["--quiet"]):
        code, message = _dry_run(project, "--configfile", "caps.yaml", *quiet)
        assert code == 0, message
        if not quiet:  # 1000 chunk jobs for each of the paper's cost grids
            assert _planned_jobs(message) == build_cpu_estimate(capped, _studies(capped), variant_jobs=1).jobs > 2000
        block = message[message.index(HEADER):].splitlines()[:4]
        assert " h (above cost_model.report_above_minutes" in block[0], message
        assert any(line.startswith("  open_loop.aircraft: 2001 a_e × 6 tail ratios × 100000 sweep points ≈ ")
                   for line in block[1:]), block
    # a study's target counts that study only: with every cap, heavy_wing's own small grids stay below
    code, message = _dry_run(project, "heavy_wing", "--configfile", "caps.yaml")
    assert code == 0 and HEADER not in message, message
    code, message = _dry_run(project, "reconstruction_search")
    assert code == 0 and "  reconstruction_search: 1024 + 1024 (second seed) + 1 (the default) candidates" in message


def test_a_study_cannot_override_the_cost_model(tmp_path):
    from test_config import _copy_project, _dry_run

    project = _copy_project(tmp_path)
    (project / "workflow" / "studies" / "cheap.yaml").write_text(
        "description: a study that would change the cost model\nbase: airfoil\nproducts: [boundaries]\n"
        "overrides: {cost_model: {report_above_minutes: 1}}\n")
    code, message = _dry_run(project)
    assert code != 0 and "overrides.cost_model: a study cannot change the cost model" in message, message


if __name__ == "__main__":
    sys.exit(subprocess.call([sys.executable, "-m", "pytest", __file__]))
