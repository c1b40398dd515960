"""Per-process CPU of a build (README, "Speed"); a measurement aid, not a test.

Python imports ``sitecustomize`` at start-up from ``PYTHONPATH``, and the jobs inherit the build's
``PYTHONPATH``, so

    PYTHONPATH=tests/benchmarks/job_cpu JOB_CPU_LOG=/tmp/job_cpu.tsv .venv/bin/snakemake -j2 --forceall

appends one line per Python process (the main Snakemake process, each job, and their Python
children) to ``JOB_CPU_LOG``: rule (or script name), wildcards, user, sys, waited children's user
and sys [s] (``os.times()`` at exit), its wall time [s], its start (Unix time [s]), and the ids of itself, its parent and
its parent's parent (Linux's ``/proc``; a job runs under a shell Snakemake starts). Snakemake's
own benchmark files sample a job's CPU and miss most of a short job's. ``schedule_bound.py`` next
to this file reads the log as a timeline.
"""
import atexit
import os
import sys
import time

_STARTED = time.time()


def _parent_of(pid):
    try:
        with open(f"/proc/{pid}/stat", encoding="utf-8") as stat:
            return int(stat.read().rsplit(")", 1)[1].split()[1])
    except (OSError, IndexError, ValueError):
        return 0


_LINEAGE = [os.getpid(), os.getppid(), _parent_of(os.getppid())]


def _append_cpu_times():
    times = os.times()
    job = getattr(sys.modules.get("__main__"), "snakemake", None)  # set by Snakemake's script preamble
    name = getattr(job, "rule", None) or os.path.basename(sys.argv[0] if sys.argv else "?")
    wildcards = dict(job.wildcards.items()) if job is not None else {}
    fields = [name, wildcards, times.user, times.system, times.children_user, times.children_system,
              time.time() - _STARTED, _STARTED, *_LINEAGE]
    with open(os.environ.get("JOB_CPU_LOG", "job_cpu.tsv"), "a", encoding="utf-8") as log:
        log.write("\t".join(f"{f:.3f}" if isinstance(f, float) else str(f) for f in fields) + "\n")


atexit.register(_append_cpu_times)
