# The assumptions sweep: the key results rebuilt with each alternative of each reconstructed
# assumption (config `assumptions:`), all variants in one job (each is a few seconds of work, and
# a job of its own would spend about as long again starting Python), gathered into one table and
# figure.


rule assumption_variants:
    input:
        script_inputs("sweeps", "cases"),
    output:
        variant_files(),
    params:
        # one entry per output file, in the same order
        variants=[{"assumption": name, "value": value, "config": variant}
                  for (name, _), (value, variant) in ASSUMPTION_VARIANTS.items()],
    # the longest job of a build and on its critical path (then the sweep, its figure, the report):
    # start it first
    priority: 10
    conda:
        ENV
    benchmark:
        "results/benchmarks/assumption_variants.tsv",
    log:
        "results/logs/assumption_variants.log",
    script:
        "../scripts/assumption_variants.py"


rule assumption_sweep:
    input:
        script_inputs("sweeps"),
        variants=variant_files(),
    output:
        "results/data/assumption_sweep.csv",
    conda:
        ENV
    benchmark:
        "results/benchmarks/assumption_sweep.tsv",
    log:
        "results/logs/assumption_sweep.log",
    script:
        "../scripts/assumption_sweep.py"


rule assumption_sweep_figure:
    input:
        script_inputs("plots"),
        table="results/data/assumption_sweep.csv",
    output:
        png="results/figures/assumption_sweep.png",
        pdf="results/figures/assumption_sweep.pdf",
    conda:
        ENV
    benchmark:
        "results/benchmarks/assumption_sweep_figure.tsv",
    log:
        "results/logs/assumption_sweep_figure.log",
    script:
        "../scripts/fig_assumption_sweep.py"
