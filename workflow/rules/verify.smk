# Verification of a rebuild against the committed references (results/reference/): every declared
# data CSV (DATA_TARGETS), column by column, within results/reference/tolerances.csv. Both rules
# run the one command, `python -m aeroservo.cli verify` (the console script `aeroservo verify`).
#
#   verify_data  part of the default build; never fails: writes the report for the reproduction
#                report, and the declared list that a hand-run `aeroservo verify|accept` reads.
#   verify       the target `snakemake -j2 verify`: has no output, so it runs every time it is
#                asked and compares the bytes on disk now; its inputs are the data files, so a
#                missing one is rebuilt first. Fails when anything does not pass.
#                No `benchmark:` here: a benchmark file is a product of the job, and with one the
#                rule would be skipped as up to date (an edit under `touch -r` would then pass).
from pathlib import Path as _Path

REFERENCE_DIR = "results/reference"
REFERENCE_TOLERANCES = f"{REFERENCE_DIR}/tolerances.csv"
REFERENCE_DATA = sorted(str(p) for p in _Path(REFERENCE_DIR, "data").rglob("*.csv"))
VERIFY_REPORT = {
    "report": "results/verify/report.txt",
    "report_csv": "results/verify/report.csv",
}


# The verdict is for the person who asked: on a cluster too, run it here so it prints here.
localrules:
    verify,
    verify_search,


rule verify_data:
    input:
        src("cli"),
        REFERENCE_DATA,
        data=DATA_TARGETS,
        tolerances=REFERENCE_TOLERANCES,
    output:
        **VERIFY_REPORT,
        declared="results/verify/declared.txt",
    log:
        "results/logs/verify_data.log",
    benchmark:
        "results/benchmarks/verify_data.tsv"
    priority: PRIORITY_REPORT
    conda:
        ENV
    params:
        # the interpreter running Snakemake (jobs find aeroservo through PYTHONPATH, common.smk)
        python=sys.executable,
        # the folders, from the files (Snakemake's lint: no hard-coded path prefixes)
        data=lambda w, input: os.path.dirname(input.data[0]),
        reference=lambda w, input: os.path.dirname(input.tolerances),
    shell:
        "{params.python:q} -m aeroservo.cli verify --never-fail --data {params.data:q} --reference {params.reference:q}"
        " --tolerances {input.tolerances:q} --report {output.report:q} --report-csv {output.report_csv:q}"
        " --record-declared {output.declared:q} {input.data:q} > {log:q} 2>&1"


rule verify:
    """Target: compare the data on disk now with the references; exit non-zero unless every row passed."""
    input:
        src("cli"),
        REFERENCE_DATA,
        data=DATA_TARGETS,
        tolerances=REFERENCE_TOLERANCES,
    log:
        "results/logs/verify.log",
    conda:
        ENV
    params:
        python=sys.executable,
        data=lambda w, input: os.path.dirname(input.data[0]),
        reference=lambda w, input: os.path.dirname(input.tolerances),
    shell:
        "{params.python:q} -m aeroservo.cli verify --data {params.data:q} --reference {params.reference:q}"
        " --tolerances {input.tolerances:q} {input.data:q} 2>&1 | tee {log:q}"


rule verify_search:
    """Target: the rebuilt search summary against results/reference/search/summary.csv, as it is on
    disk now (no output and no benchmark, so it always runs; see rule verify)."""
    input:
        script_inputs("verify", "cli"),
        rebuilt="results/search/summary.csv",
        reference="results/reference/search/summary.csv",
        tolerances="results/reference/tolerances.csv",
    log:
        "results/search/logs/verify_search.log",
    conda:
        ENV
    params:
        file="search/summary.csv",  # its name in tolerances.csv
    script:
        "../scripts/search_verify.py"
