"""Benchmark: the CPU cost of one reconstruction candidate at each fidelity (aeroservo.pipeline.products).

One candidate = :func:`aeroservo.pipeline.evaluation.claim_tables` at a fidelity followed by
:func:`aeroservo.paper.claims.score_claims` on the claims that fidelity decides. The configuration is
``workflow/config/config.yaml`` with every a_e, U and U_des grid coarsened to at most
``--points`` points (what a search screens on), and optionally a coarser cross-checking sweep
(``stability.sweep_points``) and fewer Fig. 2 tail ratios. Run it with one BLAS thread
(``OPENBLAS_NUM_THREADS=1``), as each search worker runs. Process CPU seconds are reported, with the
ratio to a baseline measured in the same process (one airfoil LQR design and its closed-loop
boundaries), so that numbers from different machines compare.

The goal of the reconstruction search (issue 9): screen >= 1000 candidates and run the full
claim set on >= 32 in <= 15 min on 2 cores, i.e. roughly 1000 * screen + 32 * full <= 1800 CPU
seconds.

Run from the repository root::

    PYTHONPATH=src .venv/bin/python tests/benchmarks/bench_products.py --points 21 --repeat 3
    PYTHONPATH=src .venv/bin/python tests/benchmarks/bench_products.py --points 11 --sweep-points 40 --tail-ratios 0 1 3
    PYTHONPATH=src .venv/bin/python tests/benchmarks/bench_products.py --preset screen
    PYTHONPATH=src .venv/bin/python tests/benchmarks/bench_products.py --profile screen
"""
from __future__ import annotations

import argparse
import copy
import cProfile
import pstats
import time
from pathlib import Path

import yaml

from aeroservo.paper import claims
from aeroservo.pipeline import evaluation, products
from aeroservo.pipeline.cases import Case, ModelCase
from aeroservo.design.control import closed_loop_boundaries

CONFIG = Path(__file__).resolve().parents[2] / "workflow" / "config" / "config.yaml"


def coarsened(config: dict, points: int, sweep_points: int | None = None, tail_ratios=None) -> dict:
    """A copy of ``config`` whose grid specs ``{start, stop, num}`` have at most ``points`` points,
    with ``stability.sweep_points`` and Fig. 2's tail ratios replaced when given."""
    out = copy.deepcopy(config)
    if sweep_points is not None:
        out["stability"]["sweep_points"] = sweep_points
    if tail_ratios is not None:
        out["open_loop"]["aircraft"]["tail_ratio"] = list(tail_ratios)

    def walk(node):
        if isinstance(node, dict):
            if {"start", "stop", "num"} <= set(node):
                node["num"] = min(int(node["num"]), points)
            for value in node.values():
                walk(value)

    walk(out)
    return out


def screen_preset(config: dict) -> dict:
    """Grids coarsened as far as the default configuration's screen verdicts all survive (measured
    on this project: a_e 21 points, every U_des 37, Fig. 4's U 16 (0.5 steps, so U = 6 is on it),
    a 40-point cross-checking sweep, Fig. 2 at b_t/b = 0, 1, 3)."""
    out = coarsened(config, 10**6, sweep_points=40, tail_ratios=(0.0, 1.0, 3.0))
    for section in (out["open_loop"]["aircraft"], out["open_loop"]["airfoil"], out["closed_loop"],
                    out["cost_grid"]["aircraft"], out["cost_grid"]["airfoil"]):
        section["a_e"]["num"] = 21
    for section in (out["cost_grid"]["aircraft"], out["cost_grid"]["airfoil"]):
        section["U_des"]["num"] = 37
    out["pole_zero"]["aircraft"]["U"]["num"] = 16
    return out


def candidate(config: dict, fidelity: str):
    case = Case.from_config(config)
    return claims.score_claims(evaluation.claim_tables(case, fidelity), claims.claim_context(case),
                               claims.claims_at(fidelity))


def baseline(config: dict) -> None:
    case = ModelCase.from_config(config, "airfoil", ["lqr"])
    closed_loop_boundaries([case.model], [{"a_e [-]": case.model.a_e}], 6.0, 15.0, **case.lqr.kwargs())


def cpu_seconds(function, *args, repeat: int = 1) -> float:
    """Smallest process CPU time of ``repeat`` calls [s]."""
    best = float("inf")
    for _ in range(repeat):
        start = time.process_time()
        function(*args)
        best = min(best, time.process_time() - start)
    return best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--points", type=int, default=21, help="largest number of points of any grid")
    parser.add_argument("--preset", choices=["screen"], help="the screen_preset grids instead of --points")
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--sweep-points", type=int, help="stability.sweep_points (default: the config's)")
    parser.add_argument("--tail-ratios", type=float, nargs="+", help="Fig. 2's b_t/b values (default: the config's)")
    parser.add_argument("--profile", choices=evaluation.FIDELITIES, help="print a cProfile of one candidate")
    args = parser.parse_args()
    config = yaml.safe_load(CONFIG.read_text())
    if args.preset:
        config = screen_preset(config)
        args.points = "preset"
    else:
        config = coarsened(config, args.points, args.sweep_points, args.tail_ratios)
    if args.profile:
        profiler = cProfile.Profile()
        profiler.runcall(candidate, config, args.profile)
        pstats.Stats(profiler).sort_stats("cumulative").print_stats(30)
        return
    unit = cpu_seconds(baseline, config, repeat=5 * args.repeat)
    print(f"baseline (one airfoil LQR design + closed-loop boundaries): {unit:.4f} s CPU")
    cost = {}
    for fidelity in evaluation.FIDELITIES:
        cost[fidelity] = cpu_seconds(candidate, config, fidelity, repeat=args.repeat)
        print(f"{fidelity:>6}: {cost[fidelity]:.3f} s CPU per candidate ({cost[fidelity] / unit:.0f} x baseline; "
              f"{len(claims.claims_at(fidelity))} claims, grids <= {args.points} points)")
    budget = 1000 * cost["screen"] + 32 * cost["full"]
    print(f"1000 screens + 32 full: {budget:.0f} s CPU = {budget / 2 / 60:.1f} min on 2 cores (goal <= 15 min)")


if __name__ == "__main__":
    main()
