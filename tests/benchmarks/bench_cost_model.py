"""Benchmark: the per-call CPU costs of the build's CPU-time estimate (config ``cost_model.per_call``,
read by :func:`aeroservo.tools.costs.build_cpu_estimate`).

Each kind of call is timed in this process (``time.process_time``, best of ``--repeat``) on the
configuration's own models at a few grid sizes, and divided by its count; a call whose cost grows
with the cross-checking sweep is timed at two sweep sizes and split into a fixed part and a part per
sweep point. Python's and Snakemake's start-up are timed as child processes. Run it with one BLAS
thread, as every job runs, from the repository root::

    OPENBLAS_NUM_THREADS=1 PYTHONPATH=src .venv/bin/python tests/benchmarks/bench_cost_model.py --repeat 3
    OPENBLAS_NUM_THREADS=1 PYTHONPATH=src .venv/bin/python tests/benchmarks/bench_cost_model.py --job-log /tmp/job_cpu.tsv

``--job-log`` reads the per-process log of a forced rebuild (``job_cpu/sitecustomize.py``) and adds
what only a build shows: Snakemake's scheduling per job and the reporting jobs' work, and prints the
build's measured CPU beside the estimate. It prints the ``per_call`` entries, to be copied into
``workflow/config/config.yaml`` with the commit and machine in their ``source``.
"""
from __future__ import annotations

import argparse
import copy
import resource
import subprocess
import sys
import tempfile
import time
from dataclasses import replace
from pathlib import Path

import yaml

from aeroservo.tools import costs
from aeroservo.pipeline import products
from aeroservo.pipeline.cases import Grid, ModelCase, grid_values
from aeroservo.design.control import closed_loop_root_locus, design_law
from aeroservo.pipeline.evaluation import tailoring_history
from aeroservo.physics.flutter import exact_flutter_table

ROOT = Path(__file__).resolve().parents[2]
CONFIG = ROOT / "workflow" / "config" / "config.yaml"
SWEEPS = (40, 1000)  # the two sweep sizes a call is split at
REPORTING_JOBS = ("claims", "verify_data", "rulegraph", "report")
#: How each entry is measured, for its ``source``.
HOW = {
    "snakemake": "a dry run of the default target, as a child process",
    "job": "a child process importing what a job imports, plus Snakemake's CPU per job in a forced rebuild",
    "figure": "Fig. 5's contours of the 81 x 81 grid drawn and saved as PNG and PDF",
    "reporting": "the claims, verify_data, rulegraph and report jobs of a forced rebuild, less their start-up",
    "boundaries_airfoil": "open_loop_tables over 21 a_e at 40 and 1000 sweep points, the fixed part",
    "boundaries_airfoil_sweep_point": "open_loop_tables over 21 a_e at 40 and 1000 sweep points, the slope",
    "boundaries_aircraft": "open_loop_tables over 7 a_e x 6 tail ratios at 40 and 1000 sweep points, the fixed part",
    "boundaries_aircraft_sweep_point": "the same, the slope",
    "closed_loop_airfoil": "closed_loop_tables over 21 a_e at 40 sweep points, less the sweep",
    "exact_flutter_section": "exact_flutter_table over 21 a_e",
    "cost_grid_point_airfoil": "cost_grid_table of the paper's 81 x 81 grid",
    "cost_grid_point_aircraft": "cost_grid_table of the paper's 81 x 81 grid",
    "pole_zero_point_airfoil": "pole_zero_table at a_e = -0.4, the paper's speeds and outputs",
    "pole_zero_point_aircraft": "pole_zero_table at a_e = -0.4, the paper's speeds and outputs",
    "root_locus_point": "closed_loop_root_locus of the airfoil's initial design, Fig. 9's speeds",
    "tailoring_cycle_airfoil": "3-cycle runs with 9 and 3 speeds, the intercept less the stability check",
    "tailoring_speed_airfoil": "3-cycle runs with 9 and 3 speeds, the slope",
    "tailoring_cycle_aircraft": "3-cycle runs with 9 and 3 speeds, the intercept less the stability check",
    "tailoring_speed_aircraft": "3-cycle runs with 9 and 3 speeds, the slope",
    "search_candidate": "the first 4 Sobol candidates scored in full, the mean",
}


def best(repeat, call):
    """The least process CPU time of ``repeat`` calls of ``call()`` [s]."""
    times = []
    for _ in range(repeat):
        start = time.process_time()
        call()
        times.append(time.process_time() - start)
    return min(times)


def child_cpu(command):
    """User + system CPU of one child process running ``command`` [s]."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    subprocess.run(command, cwd=ROOT, check=True, capture_output=True)
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)


def boundary_costs(c, repeat):
    """Open-loop boundaries per call, split into a fixed part and a part per sweep point."""
    found = {}
    for model, grid in (("airfoil", {**c["open_loop"]["airfoil"], "a_e": {"start": -0.6, "stop": 0.2, "num": 21}}),
                        ("aircraft", {**c["open_loop"]["aircraft"], "a_e": {"start": -0.6, "stop": 0.2, "num": 7}})):
        calls = grid["a_e"]["num"] * len(grid.get("tail_ratio", [None]))
        case = ModelCase.from_config(c, model)
        per = [best(repeat, lambda s=s: products.open_loop_tables(replace(case, sweep_points=s), Grid.from_config(grid)))
               / calls for s in SWEEPS]
        slope = (per[1] - per[0]) / (SWEEPS[1] - SWEEPS[0])
        found[f"boundaries_{model}"] = per[0] - SWEEPS[0] * slope
        found[f"boundaries_{model}_sweep_point"] = slope
    return found


def closed_loop_costs(c, repeat, found):
    """A closed-loop a_e (its law and boundaries, the sweep counted apart) and an exact-flutter section."""
    grid = {**c["closed_loop"], "a_e": {"start": -0.6, "stop": 0.2, "num": 21}}
    s = SWEEPS[0]
    case = replace(ModelCase.from_config(c, "airfoil"), sweep_points=s)
    t = best(repeat, lambda: products.closed_loop_tables(case, Grid.from_config(grid), 6.0))
    found["closed_loop_airfoil"] = t / 21 - s * found["boundaries_airfoil_sweep_point"]
    open_grid = {**c["open_loop"]["airfoil"], "a_e": grid["a_e"]}
    _, jones = products.open_loop_tables(case, Grid.from_config(open_grid))
    found["exact_flutter_section"] = best(repeat, lambda: exact_flutter_table(case.model, jones, open_grid["U_max"])) / 21


def grid_costs(c, repeat, found):
    """A cost-grid point, a pole-zero point (speed x output) and a root-locus speed, per model."""
    for model in ("airfoil", "aircraft"):
        grid = c["cost_grid"][model]
        points = grid["a_e"]["num"] * grid["U_des"]["num"]
        case = ModelCase.from_config(c, model)
        found[f"cost_grid_point_{model}"] = best(repeat, lambda: products.cost_grid_table(
            case, Grid.from_config(grid))) / points
        pz = {**c["pole_zero"][model], "a_e": [-0.4]}
        count = pz["U"]["num"] * len(pz["outputs"])
        found[f"pole_zero_point_{model}"] = best(repeat, lambda: products.pole_zero_table(
            case, Grid.from_config(pz))) / count
    airfoil = ModelCase.from_config(c, "airfoil")
    designed, law = design_law(airfoil.model, c["tailoring"]["airfoil"]["design0"], airfoil.lqr.Q, airfoil.lqr.R,
                               weighting=airfoil.lqr.weighting)
    U = grid_values(c["tailoring"]["root_locus"]["airfoil_U"])
    found["root_locus_point"] = best(repeat, lambda: closed_loop_root_locus(designed, law.G, U)) / U.size


def tailoring_costs(c, repeat, found, cycles=3):
    """A design cycle and a speed of one, from runs of ``cycles`` cycles with all and with three speeds."""
    for model in ("airfoil", "aircraft"):
        per_row = {}
        for speeds in (c["tailoring"][model]["settings"]["speeds"], [2, 3, 4]):
            changed = copy.deepcopy(c)
            changed["tailoring"][model]["settings"]["speeds"] = speeds
            case = ModelCase.from_config(changed, model)
            rows = []

            def one():
                rows.append(len(tailoring_history(case, max_cycles=cycles)))
            per_row[len(speeds)] = best(repeat, one) / rows[-1]
        (n1, t1), (n2, t2) = sorted(per_row.items())
        speed = (t2 - t1) / (n2 - n1)
        sweep = c["stability"]["sweep_points"]
        found[f"tailoring_speed_{model}"] = speed
        cycle = t1 - n1 * speed - found[f"boundaries_{model}"] - sweep * found[f"boundaries_{model}_sweep_point"]
        if cycle < 0:
            print(f"# tailoring_cycle_{model}: {cycle:.3g} s from the fit, kept at 0 (noise: repeat more)")
        found[f"tailoring_cycle_{model}"] = max(cycle, 0.0)


def figure_cost(c, repeat, found):
    """One figure drawn and saved as PNG and PDF (Fig. 5's cost contours, the paper's grid)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from aeroservo.figures.plots import cost_contour_plot

    case, grid = ModelCase.from_config(c, "airfoil"), Grid.from_config(c["cost_grid"]["airfoil"])
    cost = products.cost_grid_table(case, grid)
    bounds = products.open_loop_summary(case, grid)
    with tempfile.TemporaryDirectory() as tmp:
        def draw():
            fig = cost_contour_plot(cost, bounds, title="Fig. 5")
            fig.savefig(Path(tmp) / "f.png", dpi=150)
            fig.savefig(Path(tmp) / "f.pdf")
            plt.close(fig)
        draw()  # first use: fonts and caches
        found["figure"] = best(repeat, draw)


def start_up_costs(found):
    """A job's Python start-up and imports, and Snakemake's own start-up (a dry run of the default target)."""
    imports = "import snakemake.iocontainers, snakemake.logging, pandas, scipy.linalg, aeroservo.pipeline.products"
    found["job"] = min(child_cpu([sys.executable, "-c", imports]) for _ in range(3))
    found["snakemake"] = min(child_cpu([sys.executable, "-m", "snakemake", "-n", "--quiet"]) for _ in range(2))


def search_cost(found, n=4):
    """A reconstruction candidate, the mean over the first ``n`` Sobol candidates (bench_search_candidate.py)."""
    sys.path.insert(0, str(Path(__file__).parent))
    from bench_search_candidate import candidate_configs

    from aeroservo.paper import search

    configs = candidate_configs(yaml.safe_load(CONFIG.read_text()), n)
    search.claims_evaluator(configs[0][1], "full")  # warm-up
    found["search_candidate"] = sum(best(1, lambda c=c: search.claims_evaluator(c, "full")) for _, c in configs) / n


def read_job_log(path):
    """(main process CPU, {job: CPU}, total CPU) of a sitecustomize log; a job's CPU includes its children."""
    rows = [line.rstrip("\n").split("\t") for line in open(path, encoding="utf-8")]
    cpu = {int(r[8]): sum(map(float, r[2:6])) for r in rows}
    main = min(rows, key=lambda r: float(r[7]))
    jobs = {f"{r[0]} {r[1]}": cpu[int(r[8])] for r in rows if int(r[9]) == int(main[8])}
    return float(main[2]) + float(main[3]), jobs, sum(float(r[2]) + float(r[3]) for r in rows)


def from_job_log(path, found, config):
    main, jobs, total = read_job_log(path)
    print(f"# job log {path}: {len(jobs)} jobs, main process {main:.2f} s, every process {total:.1f} s CPU")
    found["job"] += (main - found["snakemake"]) / len(jobs)  # Snakemake's own work per job
    found["reporting"] = sum(t - found["job"] for name, t in jobs.items() if name.split()[0] in REPORTING_JOBS)
    return total


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--job-log", help="a forced rebuild's sitecustomize log (job_cpu/sitecustomize.py)")
    args = parser.parse_args()
    c = yaml.safe_load(CONFIG.read_text())
    found = boundary_costs(c, args.repeat)
    closed_loop_costs(c, args.repeat, found)
    grid_costs(c, args.repeat, found)
    tailoring_costs(c, args.repeat, found)
    figure_cost(c, args.repeat, found)
    start_up_costs(found)
    search_cost(found)
    measured = from_job_log(args.job_log, found, c) if args.job_log else None
    found.setdefault("reporting", c["cost_model"]["per_call"]["reporting"]["seconds"])
    commit = subprocess.run(["git", "rev-parse", "--short", "HEAD"], cwd=ROOT, capture_output=True, text=True)
    cpu = next((line.split(":", 1)[1].strip() for line in open("/proc/cpuinfo") if line.startswith("model name")), "?")
    where = f"tests/benchmarks/bench_cost_model.py --repeat {args.repeat} on {commit.stdout.strip()}, {cpu}"
    for name in c["cost_model"]["per_call"]:
        if name in found:
            print(f'    {name}: {{seconds: {found[name]:.3g}, source: "{HOW[name]}; {where}"}}')
    config = copy.deepcopy(c)
    for name, seconds in found.items():
        config["cost_model"]["per_call"][name]["seconds"] = float(f"{seconds:.3g}")
    estimate = costs.build_cpu_estimate(config, studies_of(config))
    print(f"# default build estimated with these: {estimate.seconds:.1f} s CPU"
          + (f", measured {measured:.1f} s" if measured else ""))
    for part in estimate.largest(len(estimate.contributions)):
        print(f"#   {part.part}: {part.size} = {part.seconds:.2f} s")


def studies_of(config):
    """The shipped studies, merged onto ``config`` as common.smk merges them."""
    from aeroservo.pipeline.cases import deep_merge

    found = []
    for path in sorted((ROOT / "workflow" / "studies").glob("*.y*ml")):
        study = yaml.safe_load(path.read_text())
        found.append({"name": path.stem, "base": [study["base"]], "products": study["products"],
                      "config": deep_merge(copy.deepcopy(config), study.get("overrides", {}))})
    return found


if __name__ == "__main__":
    main()
