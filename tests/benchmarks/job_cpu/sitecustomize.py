"""Per-process CPU of a build (README, "Speed"); a measurement aid, not a test.

Python imports ``sitecustomize`` at start-up from ``PYTHONPATH``, and the jobs inherit the build's
``PYTHONPATH``, so

    PYTHONPATH=tests/benchmarks/job_cpu JOB_CPU_LOG=/tmp/job_cpu.tsv .venv/bin/snakemake -j2 --forceall

appends one line per Python process (the main Snakemake process, each job, and their Python
children) to ``JOB_CPU_LOG``: rule (or script name), wildcards, user, sys, waited children's user
and sys [s] (``os.times()`` at exit), and its wall time [s]. Snakemake's own benchmark files
sample a job's CPU and miss most of a short job's.
"""
import atexit
import os
import sys
import time

_STARTED = time.time()


def _append_cpu_times():
    times = os.times()
    job = getattr(sys.modules.get("__main__"), "snakemake", None)  # set by Snakemake's script preamble
    name = getattr(job, "rule", None) or os.path.basename(sys.argv[0] if sys.argv else "?")
    wildcards = dict(job.wildcards.items()) if job is not None else {}
    fields = [name, wildcards, times.user, times.system, times.children_user, times.children_system,
              time.time() - _STARTED]
    with open(os.environ.get("JOB_CPU_LOG", "job_cpu.tsv"), "a", encoding="utf-8") as log:
        log.write("\t".join(f"{f:.3f}" if isinstance(f, float) else str(f) for f in fields) + "\n")


atexit.register(_append_cpu_times)
