"""Benchmark: ``lqr_design`` with the model's state space assembled once, against every read.

The models cache their own polynomial coefficients (``Airfoil.coefficients()`` without
arguments), so one ``lqr_design`` call assembles the model at most once, where it used to
assemble it four times (the law, the weighting scale, Q and X0 each asked for it). This
script times, in one process and for the airfoil and the aircraft:

* ``every read``: a stand-in model whose ``coefficients()`` reassembles on each call, which
  is what every call paid before the cache;
* ``fresh model``: a new model instance per call, so the cache starts empty (one assembly;
  what a search candidate pays);
* ``same model``: repeated calls on one instance (no assembly after the first).

It prints the time per call, the assemblies per call and the speed-up ratios, and exits
non-zero if the three laws differ in any bit. Run from the repository root::

    PYTHONPATH=src OMP_NUM_THREADS=1 .venv/bin/python tests/benchmarks/bench_model_assembly.py
"""

from __future__ import annotations

import argparse
import sys
import time
from dataclasses import replace

import numpy as np

from aeroservo import Aircraft, Airfoil
from aeroservo.physics import models
from aeroservo.design.control import lqr_design

# the paper's initial condition (weighting units)
PAPER_X0 = {"alpha_e": 0.1745, "alpha_e_dot": -0.07635}


class EveryRead:
    """A model whose ``coefficients()`` assembles the matrices on every call (the uncached cost)."""

    def __init__(self, model):
        self.model = model
        self.time_scale = model.time_scale
        own = {"a_e": model.a_e} if isinstance(model, Airfoil) else {"a_e": model.a_e, "x_bar": model.x_bar}
        self._own = own

    def coefficients(self):
        return self.model.coefficients(**self._own)


def count_assemblies(fn) -> int:
    """How many times ``fn()`` assembles a model's matrices."""
    calls = 0
    original = models._assemble

    def counting(*args, **kwargs):
        nonlocal calls
        calls += 1
        return original(*args, **kwargs)

    models._assemble = counting
    try:
        fn()
    finally:
        models._assemble = original
    return calls


def per_call(fn, calls: int, repeats: int) -> float:
    """Best time per call over ``repeats`` loops of ``calls`` calls [s]."""
    best = np.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(calls):
            fn()
        best = min(best, (time.perf_counter() - t0) / calls)
    return best


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--calls", type=int, default=200, help="lqr_design calls per timing loop")
    parser.add_argument("--repeats", type=int, default=5, help="timing loops (best is kept)")
    parser.add_argument("--U-des", type=float, default=6.0, help="design airspeed U/(b omega_h) [-]")
    args = parser.parse_args(argv)

    failures = []
    for name, model in (("airfoil", Airfoil()), ("aircraft", Aircraft())):
        cases = {
            "every read": lambda: lqr_design(EveryRead(model), args.U_des, X0=PAPER_X0),
            "fresh model": lambda: lqr_design(replace(model), args.U_des, X0=PAPER_X0),
            "same model": lambda: lqr_design(model, args.U_des, X0=PAPER_X0),
        }
        laws = {case: fn() for case, fn in cases.items()}  # also warms the same-model cache
        assemblies = {case: count_assemblies(fn) for case, fn in cases.items()}
        times = {case: per_call(fn, args.calls, args.repeats) for case, fn in cases.items()}
        print(f"{name}: lqr_design at U_des = {args.U_des:g}")
        for case in cases:
            print(f"  {case:12s}: {times[case] * 1e6:9.1f} us per call, {assemblies[case]} assemblies per call")
        print(f"  ratio every read / fresh model: {times['every read'] / times['fresh model']:5.2f}x")
        print(f"  ratio every read / same model : {times['every read'] / times['same model']:5.2f}x")
        reference = laws["every read"]
        for case, law in laws.items():
            same = np.array_equal(law.G, reference.G) and np.array_equal(law.P, reference.P) and law.J == reference.J
            if not same:
                failures.append(f"{name}: the {case!r} law differs from the uncached one")
    for failure in failures:
        print("FAIL:", failure)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
