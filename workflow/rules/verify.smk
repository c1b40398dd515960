# Verification of a rebuild against the committed references (results/reference/): every declared
# data CSV (DATA_TARGETS), column by column, within results/reference/tolerances.csv. Both rules
# run the one command, `aeroservo verify` (src/aeroservo/tools/cli.py), through workflow/scripts/verify_run.py.
#
#   verify_data  part of the default build; never fails: writes the report for the reproduction
#                report, the declared list that a hand-run `aeroservo verify|accept` reads, and the
#                build's configuration record (results/verify/config.json) that `aeroservo accept`
#                records with the references. A missing tolerances.csv is a row of its report.
#   verify       the target `snakemake -j2 verify`: has no output, so it runs every time it is
#                asked and compares the bytes on disk now; its inputs are the data files, so a
#                missing one is rebuilt first. Fails when anything does not pass: the job itself
#                succeeds and leaves its verdict for the hooks below, so that the run ends with
#                the summary and one hint line, not Snakemake's RuleException and traceback.
#                No `benchmark:` here: a benchmark file is a product of the job, and with one the
#                rule would be skipped as up to date (an edit under `touch -r` would then pass).
from pathlib import Path as _Path

REFERENCE_DIR = "results/reference"
REFERENCE_TOLERANCES = f"{REFERENCE_DIR}/tolerances.csv"
# the configuration the references were built with (`aeroservo accept` records it)
REFERENCE_CONFIG = f"{REFERENCE_DIR}/config.json"
REFERENCE_DATA = sorted(str(p) for p in _Path(REFERENCE_DIR, "data").rglob("*.csv"))
VERIFY_REPORT = {
    "report": "results/verify/report.txt",
    "report_csv": "results/verify/report.csv",
}
# A failed verification of this run (one file per rule), named after this Snakemake process and
# the time it read this file, so a verdict left by a killed run is never taken for this run's
# (workflow/scripts/verify_run.py: the job writes it, the hooks below print it and fail the run).
VERIFY_VERDICTS = (
    f"results/verify/.failed-{os.getpid()}-{__import__('time').time_ns()}-"
)

from aeroservo.workflow.verify_run import report_verdicts  # noqa: E402

# The hooks registered before this file (common.smk's) still run first: Snakemake keeps one of each.
_EARLIER_ONSUCCESS = globals().get("onsuccess")
_EARLIER_ONERROR = globals().get("onerror")


onsuccess:
    if _EARLIER_ONSUCCESS is not None:
        _EARLIER_ONSUCCESS()
    if report_verdicts(VERIFY_VERDICTS):
        sys.exit(1)


onerror:
    if _EARLIER_ONERROR is not None:
        _EARLIER_ONERROR()
    report_verdicts(VERIFY_VERDICTS)


# The verdict is for the person who asked: on a cluster too, run it here so it prints here.
localrules:
    verify,
    verify_search,


rule verify_data:
    input:
        src("tools.cli"),
        workflow_modules("job", "verify_run"),
        REFERENCE_DATA,
        # tolerances.csv and config.json when they exist: without them the job still runs and
        # says so; an accepted configuration reruns it, so its report names today's
        lambda w: [
            f for f in (REFERENCE_TOLERANCES, REFERENCE_CONFIG) if os.path.exists(f)
        ],
        data=DATA_TARGETS,
        job_script="workflow/scripts/verify_run.py",
    output:
        **VERIFY_REPORT,
        declared="results/verify/declared.txt",
        build_config="results/verify/config.json",
    log:
        "results/logs/verify_data.log",
    benchmark:
        "results/benchmarks/verify_data.tsv"
    priority: PRIORITY_REPORT
    conda:
        ENV
    params:
        **job_params(
            "verify_data",
            mode="record",
            reference=lambda w: REFERENCE_DIR,
            verdict=None,
        ),
    shell:
        JOB


rule verify:
    """Target: compare the data on disk now with the references; the run fails unless every row passed."""
    input:
        src("tools.cli"),
        workflow_modules("job", "verify_run"),
        REFERENCE_DATA,
        # tolerances.csv when it exists: without it the job still runs and says so
        lambda w: [REFERENCE_TOLERANCES] if os.path.exists(REFERENCE_TOLERANCES) else [],
        data=DATA_TARGETS,
        job_script="workflow/scripts/verify_run.py",
    log:
        "results/logs/verify.log",
    conda:
        ENV
    params:
        **job_params(
            "verify",
            mode="check",
            reference=lambda w: REFERENCE_DIR,
            verdict=lambda w: f"{VERIFY_VERDICTS}verify",
        ),
    shell:
        JOB


rule verify_search:
    """Target: the rebuilt search summary and supported set against results/reference/search/, as
    they are on disk now (no output and no benchmark, so it always runs; see rule verify).
    """
    input:
        script_inputs("tools.verify", "tools.cli"),
        rebuilt=["results/search/summary.csv", "results/search/supported.csv"],
        reference=[
            "results/reference/search/summary.csv",
            "results/reference/search/supported.csv",
        ],
        tolerances="results/reference/tolerances.csv",
        job_script="workflow/scripts/search_verify.py",
    log:
        "results/search/logs/verify_search.log",
    conda:
        ENV
    params:
        **job_params(
            "verify_search",
            files=[
                "search/summary.csv",
                "search/supported.csv",
            ],  # their names in tolerances.csv
        ),
    shell:
        JOB
