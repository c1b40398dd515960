"""Benchmark: the CPU cost of one fully scored reconstruction candidate, as the search scores it.

One candidate = :func:`aeroservo.paper.search.claims_evaluator` at ``"full"`` on the configuration a
search chunk job builds (:func:`aeroservo.paper.search.candidate_config`: ``workflow/config/config.yaml``
with the search's ``reconstruction_search.grids`` and the default's values). Run it with one BLAS
thread (``OPENBLAS_NUM_THREADS=1``), as each search worker runs; ``--profile`` profiles after
the warm-up, so without first imports. The goal (issue 16): 1,024
candidates, every one fully scored, in <= 15 min wall on 2 cores, i.e. <= ~1.7 s CPU each.

Run from the repository root::

    OPENBLAS_NUM_THREADS=1 PYTHONPATH=src .venv/bin/python tests/benchmarks/bench_search_candidate.py --repeat 3
    OPENBLAS_NUM_THREADS=1 PYTHONPATH=src .venv/bin/python tests/benchmarks/bench_search_candidate.py --profile 30
    OPENBLAS_NUM_THREADS=1 PYTHONPATH=src .venv/bin/python tests/benchmarks/bench_search_candidate.py --sobol 8

``--sobol N`` times the first N Sobol candidates of the configured search instead of the default
(their tailoring runs stop at different cycles, so their cost varies).

Measured on 6e7583c (OPENBLAS_NUM_THREADS=1, the machine shared with other sessions): the first 8
Sobol candidates 1.10-1.24 s CPU each, mean 1.18 s. Profile of the default (cProfile, 4.6 s with
the profiler's overhead and 0.9 s of first imports): stability_boundaries 1.6 s (221 calls: the
companion-form generalised eigenproblems 0.45 s, the root polishing's single eigvals 0.55 s; the
cross-check sweep is already one stacked eigvals), the pole-zero tables' transmission zeros 0.7 s,
the tailoring runs' evaluations 0.65 s, model assembly 0.3 s.

Issue 16's speed pass (8951be0 against dfa2be4, every table bit for bit the same), measured at a
load average of 5-6, so CPU times 2-2.5 times the quiet ones; ``--sobol 8`` alternating with
dfa2be4 (``PYTHONPATH`` at a copy of its ``src``) in the same window: mean 3.09 -> 2.64 and
2.81 -> 2.13 s CPU (ratio 0.85, 0.76); ``--sobol 4``: 3.07 -> 2.24, 2.58 -> 1.99 (0.73, 0.77).
Candidates with the minimal lag states (~1.5 s at this load) gain 15-40 %, those with Roger's
(~3.5 s: flutter pencils 2.5 times larger, their QZ half of the time) 12-30 %. At load ~1
(12:40 UTC, same way): ``--sobol 8`` 1.84 -> 1.53 and 1.79 -> 1.54 s (0.83, 0.86; minimal
candidates ~1.13 -> ~0.88 s, Roger's ~2.55 -> ~2.2 s; without s0000, which the warm-up has
run: 1.74 -> 1.46, 0.84), the default ``--repeat 3`` 1.15 -> 0.88 and 1.11 -> 0.87 s (0.76,
0.78; flattered: every model of a repeat is already assembled, as within a candidate only in
the search). The whole first seed, measured on 9794ccf (1,024 candidates and the default, 2 free
cores): 16.0 min wall, 1.82 s of CPU per candidate (the search section of workflow/README.md;
the committed run's 1.09 s was read from Snakemake's benchmark ``cpu_time``, which
stops counting at its sampler's last tick).
What went: 271 model assemblies per candidate to 94 (equal models share one), the zeros'
ring points one stacked solve per channel and their balancing and controllable part one per
airspeed, the candidates' spectra and the scale's norms one stacked call each, polishing each
speed's spectrum once, the Fig. 6 envelope claims' per-a_e itertuples. What is left is LAPACK:
the divergence and flutter pencils' QZ (``scipy.linalg.eigvals(L, R)``, 442 calls), the
cross-check sweeps' and polishing's ``eigvals`` and the cost grids' Hamiltonian ``eig``, about
60 % of a candidate; none can change without changing the numbers' last bits.

Last bits accepted (b4a1bb6, 79689d1; the committed search rerun and re-accepted): the
crossings' pencils are m + (nonzero rows of M2) wide instead of 2m (the Roger aircraft's flutter
pencil 201, was 306), and the search's 40-point cross-check sweeps check 10 low speeds instead
of 40. See docs/performance.md for the paired measurements and the whole run.

Roger's unseen lag states (db0e4b3, last bits accepted again): their own pencils and the
complement's instead of the whole (the Roger aircraft's flutter pencil 96 + 15, was 201);
the first 12 Sobol candidates in-process with and without, order alternating: 25.71 -> 19.71 s
(0.77). The whole first seed then took 882 s wall, 1.66 s of CPU per candidate.
"""
from __future__ import annotations

import argparse
import cProfile
import pstats
import time
from pathlib import Path

import yaml

from aeroservo.paper import search

CONFIG = Path(__file__).resolve().parents[2] / "workflow" / "config" / "config.yaml"


def candidate_configs(config, n_sobol):
    """The default's search configuration, or the first ``n_sobol`` Sobol candidates' ones."""
    section = config["reconstruction_search"]
    dims = search.parse_dimensions(config, section["dimensions"])
    if n_sobol:
        size = 1 << max(n_sobol - 1, 0).bit_length()  # the smallest power of 2 >= n_sobol
        table = search.candidate_table(dims, search.sobol_units(len(dims), size, section["seed"]), "s").head(n_sobol)
    else:
        table = search.default_candidate(config, dims)
    return [(row["candidate"], search.candidate_config(config, dims, row, section["grids"]))
            for row in table.to_dict("records")]


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=1, help="evaluations of each candidate (best kept)")
    parser.add_argument("--sobol", type=int, default=0, help="time the first N Sobol candidates, not the default")
    parser.add_argument("--profile", type=int, default=0, metavar="N", help="print the N costliest functions")
    args = parser.parse_args()
    config = yaml.safe_load(CONFIG.read_text())
    configs = candidate_configs(config, args.sobol)
    search.claims_evaluator(configs[0][1], "full")  # warm-up: imports and caches
    if args.profile:
        profile = cProfile.Profile()
        profile.enable()
        for _, c in configs:
            search.claims_evaluator(c, "full")
        profile.disable()
        pstats.Stats(profile).sort_stats("cumulative").print_stats(args.profile)
        pstats.Stats(profile).sort_stats("tottime").print_stats(args.profile)
        return
    total = 0.0
    for name, c in configs:
        best = float("inf")
        for _ in range(args.repeat):
            start = time.process_time()
            search.claims_evaluator(c, "full")
            best = min(best, time.process_time() - start)
        total += best
        print(f"{name}: {best:.3f} s CPU")
    print(f"mean {total / len(configs):.3f} s CPU per candidate over {len(configs)}")


if __name__ == "__main__":
    main()
