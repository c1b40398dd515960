"""Probe: both tailoring runs under structural readings (issue 16, item 2).

Runs aeroservo.tailor (through evaluation.tailoring_history) with the config's own settings
and prints, per run and reading, the cycles reached and the stop reason. Not a test; run as
``PYTHONPATH=src python tests/benchmarks/probe_readings.py [name=value ...]`` where each
``name=value`` sets ``assumptions.<name>.value`` (e.g. ``lag_realisation=roger``).
"""
import copy
import sys
import time
from pathlib import Path

import yaml

from aeroservo.pipeline.cases import ModelCase
from aeroservo.pipeline.evaluation import tailoring_history

CONFIG = Path(__file__).resolve().parents[2] / "workflow" / "config" / "config.yaml"


def main(argv):
    config = yaml.safe_load(CONFIG.read_text())
    c = copy.deepcopy(config)
    for item in argv:
        name, value = item.split("=", 1)
        c["assumptions"][name]["value"] = yaml.safe_load(value)
    for run in ("airfoil", "aircraft"):
        t0 = time.process_time()
        h = tailoring_history(ModelCase.from_config(c, run))
        last = h.iloc[-1]
        params = c["tailoring"][run]["settings"]["parameters"]
        print(f"{run} {' '.join(argv) or 'default'}: cycles reached {int(last['cycle'])}, "
              f"stop {last['stop_reason']!r}; final " + ", ".join(f"{p} = {last[p]:.4g}" for p in params)
              + f"; {time.process_time() - t0:.1f} s CPU", flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
