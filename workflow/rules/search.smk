# The reconstruction search (paper/model.md §20): target `reconstruction_search`, not part of `all`.
#
#   search_candidates  {stage}_candidates.csv: full = the default + the Sobol sample of `seed`;
#                      second_seed = the Sobol sample of `second_seed.seed`
#   search_chunk       chunks/{stage}_<i>of<n>.csv: every claim of one chunk's candidates (resumable:
#                      a finished chunk is never recomputed; any chunking gathers the same bytes)
#   search_gather      {stage}.csv: the chunks of a stage, in order
#   search_outputs     candidates.csv (one row per candidate and stage), summary.csv
#   search_supported   supported.csv: the first sample's candidates within validation.tie_tolerance
#                      of the best (at most validation.supported_max), committed for the answer
#                      figures of the default build (workflow/rules/answer.smk)
#   search_figures     figures/*.png|pdf


include: "search_common.smk"


wildcard_constraints:
    stage="|".join(STAGES),
    i=r"\d+",


rule search_candidates:
    """The candidates one stage evaluates."""
    input:
        code=search_src(),
        job_script="workflow/scripts/search_candidates.py",
    output:
        f"{SEARCH}/{{stage}}_candidates.csv",
    log:
        f"{SEARCH}/logs/{{stage}}_candidates.log",
    benchmark:
        "results/search/benchmarks/search_candidates_{stage}.tsv"
    conda:
        ENV
    params:
        **job_params(
            "search_candidates",
            config=search_base(["seed", "candidates", "second_seed", "dimensions"]),
        ),
    shell:
        JOB


rule search_chunk:
    """The claims of one chunk of a stage's candidates (one BLAS thread; chunks run in parallel)."""
    input:
        code=search_src(),
        candidates=f"{SEARCH}/{{stage}}_candidates.csv",
        job_script="workflow/scripts/search_chunk.py",
    output:
        f"{SEARCH}/chunks/{{stage}}_{{i}}of{{n}}.csv",
    log:
        f"{SEARCH}/logs/{{stage}}_{{i}}of{{n}}.log",
    benchmark:
        "results/search/benchmarks/search_chunk_{stage}_{i}of{n}.tsv"
    conda:
        ENV
    threads: 1
    resources:
        runtime=60,
    params:
        **job_params(
            "search_chunk",
            config=search_base(["dimensions", "grids", "evaluator"]),
        ),
    shell:
        JOB


rule search_gather:
    """A stage's claims, gathered from its chunks in order."""
    input:
        code=script_inputs(),
        chunks=search_chunks,
        job_script="workflow/scripts/search_gather.py",
    output:
        f"{SEARCH}/{{stage}}.csv",
    log:
        f"{SEARCH}/logs/{{stage}}_gather.log",
    benchmark:
        "results/search/benchmarks/search_gather_{stage}.tsv"
    conda:
        ENV
    params:
        **job_params("search_gather"),
    shell:
        JOB


rule search_outputs:
    """candidates.csv and summary.csv (the adoption rule and its checks, paper/model.md §20)."""
    input:
        code=search_src(),
        candidates=[f"{SEARCH}/{stage}_candidates.csv" for stage in STAGES],
        claims=[f"{SEARCH}/{stage}.csv" for stage in STAGES],
        job_script="workflow/scripts/search_outputs.py",
    output:
        candidates=f"{SEARCH}/candidates.csv",
        summary=f"{SEARCH}/summary.csv",
    log:
        f"{SEARCH}/logs/search_outputs.log",
    benchmark:
        "results/search/benchmarks/search_outputs.tsv"
    conda:
        ENV
    params:
        **job_params(
            "search_outputs",
            config=search_base(list(SEARCH_SECTION)),
        ),
    shell:
        JOB


rule search_supported:
    """The supported set: the candidates the evidence cannot tell apart from the best (paper/model.md §20)."""
    input:
        code=script_inputs("paper.supported"),
        io=workflow_modules("search_io"),
        candidates=f"{SEARCH}/candidates.csv",
        summary=f"{SEARCH}/summary.csv",
        job_script="workflow/scripts/search_supported.py",
    output:
        f"{SEARCH}/supported.csv",
    log:
        f"{SEARCH}/logs/search_supported.log",
    benchmark:
        "results/search/benchmarks/search_supported.tsv"
    conda:
        ENV
    params:
        **job_params(
            "search_supported",
            config=search_base(["dimensions", "validation"]),
        ),
    shell:
        JOB


rule search_figures:
    """Claims x best candidates, score against each dimension, the never-reproduced claims."""
    input:
        code=script_inputs("figures.search_plots"),
        candidates=f"{SEARCH}/candidates.csv",
        summary=f"{SEARCH}/summary.csv",
        job_script="workflow/scripts/search_figures.py",
    output:
        **{
            f"{name}_{ext}": f"{SEARCH}/figures/{name}.{ext}"
            for name in SEARCH_FIGURES
            for ext in ("png", "pdf")
        },
    log:
        f"{SEARCH}/logs/search_figures.log",
    benchmark:
        "results/search/benchmarks/search_figures.tsv"
    conda:
        ENV
    params:
        **job_params(
            "search_figures",
            config=search_base(["dimensions", "discrepancy_cap"]),
        ),
    shell:
        JOB


rule reconstruction_search:
    """Target: the reconstruction search (heavy; not part of `all`)."""
    input:
        rules.search_outputs.output,
        rules.search_supported.output,
        rules.search_figures.output,
