"""How far a build is from the fastest any schedule of its jobs could give (README, "Speed").

Reads the log of ``sitecustomize.py`` (next to this file) of one build,

    .venv/bin/python tests/benchmarks/job_cpu/schedule_bound.py /tmp/job_cpu.tsv --cores 2

and prints the build's wall time, Snakemake's start-up before the first job and its tail after the
last, the jobs' summed wall time, the cores' idle time in between (Snakemake's work between one
job and the next, and any core left waiting), and the bound ``start-up + sum / cores + tail``: no
order of these jobs on that many cores ends sooner, so a build near it is bound by its work, not
its order.
A job is a process that Snakemake started, directly or through a shell; the processes a job
starts (the report's kernel, the rule graph's planning run) are part of it. A measurement aid, not
a test.
"""
import argparse


def read_log(path):
    """``(name, start, end, pid, parent, grandparent)`` per process [Unix time, s]."""
    rows = []
    for line in open(path, encoding="utf-8"):
        fields = line.rstrip("\n").split("\t")
        wall, start = float(fields[6]), float(fields[7])
        rows.append((fields[0], start, start + wall, *map(int, fields[8:11])))
    return rows


def summary(rows, cores: int) -> dict:
    """Wall, start-up, tail, job count, summed and idle job time, and the bound [s] of ``read_log`` rows."""
    main_process = min(rows, key=lambda row: row[1])  # Snakemake starts before its jobs
    _, begin, end, pid = main_process[:4]
    logged = {row[3] for row in rows}
    # started by Snakemake itself, or by a shell it started (a shell rule)
    jobs = [row for row in rows if row[4] == pid or (row[5] == pid and row[4] not in logged)]
    first, last = min(row[1] for row in jobs), max(row[2] for row in jobs)
    busy = sum(row[2] - row[1] for row in jobs)
    return {"build": end - begin, "startup": first - begin, "tail": end - last, "jobs": len(jobs),
            "busy": busy, "idle": cores * (last - first) - busy,
            "bound": (first - begin) + busy / cores + (end - last)}


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("log")
    parser.add_argument("--cores", type=int, default=2)
    args = parser.parse_args()
    s = summary(read_log(args.log), args.cores)
    print(f"build {s['build']:.2f} s: start-up {s['startup']:.2f} s, {s['jobs']} jobs with "
          f"{s['busy']:.2f} s of wall time in all, tail {s['tail']:.2f} s")
    print(f"between the first job's start and the last one's end the cores were idle {s['idle']:.2f} s in all")
    print(f"bound on {args.cores} cores: {s['bound']:.2f} s")


if __name__ == "__main__":
    main()
