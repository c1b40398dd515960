# The assumptions sweep: the key results rebuilt with each alternative of each reconstructed
# assumption (config `assumptions:`), the variants shared out over a few jobs (each variant is a few
# seconds of work, and a job of its own would spend about as long again starting Python and lose
# the parts a job's variants share; one job for all was the build's longest, on its critical path),
# gathered into one table and figure.


# ASSUMPTION_VARIANT_JOBS (common.smk): `assumption_variants_1of2` and `_2of2` with -j2
VARIANT_PARAMS = variant_params()


for _part in range(1, ASSUMPTION_VARIANT_JOBS + 1):
    _share = variant_share(_part, ASSUMPTION_VARIANT_JOBS)

    rule:
        name:
            f"assumption_variants_{_part}of{ASSUMPTION_VARIANT_JOBS}"
        input:
            script_inputs("pipeline.sweeps", "pipeline.cases"),
            job_script="workflow/scripts/assumption_variants.py",
        output:
            _share,
        log:
            f"results/logs/assumption_variants_{_part}of{ASSUMPTION_VARIANT_JOBS}.log",
        benchmark:
            f"results/benchmarks/assumption_variants_{_part}of{ASSUMPTION_VARIANT_JOBS}.tsv"
        # long jobs (then the sweep and the report), started after the tables the paper's
        # figure job waits for (that job's chain is the longer)
        priority: PRIORITY_VARIANTS
        conda:
            ENV
        params:
            **job_params(
                f"assumption_variants_{_part}of{ASSUMPTION_VARIANT_JOBS}",
                # every variant by its output file (the job computes its outputs')
                **VARIANT_PARAMS,
            ),
        shell:
            JOB


rule assumption_sweep:
    """The variants gathered into one table, and its figure (drawn here: a job of its own would spend
    most of its time starting Python and matplotlib)."""
    input:
        script_inputs("pipeline.sweeps", "figures.plots"),
        variants=variant_files(),
        job_script="workflow/scripts/assumption_sweep.py",
    output:
        table="results/data/assumption_sweep.csv",
        png=report(
            "results/figures/assumption_sweep.png",
            caption="../report/assumption_sweep.rst",
            category="Assumptions sweep",
            labels={"figure": "assumptions sweep"},
        ),
        pdf="results/figures/assumption_sweep.pdf",
    log:
        "results/logs/assumption_sweep.log",
    benchmark:
        "results/benchmarks/assumption_sweep.tsv"
    priority: PRIORITY_REPORT
    conda:
        ENV
    params:
        **job_params("assumption_sweep"),
    shell:
        JOB
