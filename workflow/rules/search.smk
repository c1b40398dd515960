# The reconstruction search (issue 9): target `reconstruction_search`, not part of `all`.
#
#   search_candidates  {stage}_candidates.csv: screen = default + Sobol sample; full = default + the
#                      best screened; refine = a cloud around the best full candidate
#   search_chunk       chunks/{stage}_<i>of<n>.csv: the claims of one chunk's candidates (resumable:
#                      a finished chunk is never recomputed; any chunking gathers the same bytes)
#   search_gather      {stage}.csv: the chunks of a stage, in order
#   search_outputs     candidates.csv (one row per candidate and stage), summary.csv
#   search_figures     figures/*.png|pdf
import copy as _copy

from aeroservo.search import STAGES, n_chunks, resolve_evaluator, evaluator_claim_ids, get_key  # noqa: E402
from aeroservo.search import validate_search, nested  # noqa: E402
from snakemake.utils import validate as _validate_schema  # noqa: E402

SEARCH = "results/search"
SEARCH_SECTION = config["reconstruction_search"]
SEARCH_FIGURES = ["search_claims", "search_score_by_dimension", "search_never_reproduced"]


def check_search(cfg):
    """Reject a bad search section before any job, naming the key or dimension; return the dimensions."""
    section = cfg["reconstruction_search"]
    try:
        evaluate = resolve_evaluator(section["evaluator"])
        dimensions = validate_search(cfg, evaluator_claim_ids(evaluate))
    except ValueError as error:
        raise WorkflowError(f"config: {error}") from None
    # every end of every range (and every choice) must itself be a valid configuration
    base = {k: v for k, v in cfg.items() if k != "reconstruction_search"}
    for d in dimensions:
        for value in (d.lo, d.hi) if d.numeric else d.choices:
            try:
                _validate_schema(deep_merge(_copy.deepcopy(base), nested({d.key: value})), CONFIG_SCHEMA)
            except WorkflowError as error:
                raise WorkflowError(f"config: reconstruction_search.dimensions.{d.name}: value {value!r} at "
                                    f"{d.key} is not a valid configuration: {error}") from None
    return dimensions


SEARCH_DIMENSIONS = check_search(config)


def search_base(section_keys):
    """The configuration a search job reads: every section but the search's own, plus the search
    keys it needs (so that, e.g., a new held-out partition does not rerun the claim evaluations)."""
    base = {k: v for k, v in config.items() if k != "reconstruction_search"}
    base["reconstruction_search"] = {k: SEARCH_SECTION[k] for k in section_keys}
    return base


def search_src():
    """src modules of the search and of its evaluator (when it lives in src/aeroservo)."""
    evaluator_module = SEARCH_SECTION["evaluator"].split(":")[0]
    names = ["search"] + ([evaluator_module.split(".")[1]] if evaluator_module.startswith("aeroservo.") else [])
    return script_inputs(*names)


def search_chunks(wildcards):
    n = n_chunks(SEARCH_SECTION, wildcards.stage)
    return [f"{SEARCH}/chunks/{wildcards.stage}_{i}of{n}.csv" for i in range(1, n + 1)]


def previous_stage(wildcards):
    """The candidates and claims of the stage before (none for the screen)."""
    index = STAGES.index(wildcards.stage)
    if index == 0:
        return {}
    before = STAGES[index - 1]
    return {"candidates": f"{SEARCH}/{before}_candidates.csv", "claims": f"{SEARCH}/{before}.csv"}


wildcard_constraints:
    stage="|".join(STAGES),
    i=r"\d+",


rule search_candidates:
    """The candidates one stage evaluates."""
    input:
        unpack(previous_stage),
        code=search_src(),
    output:
        f"{SEARCH}/{{stage}}_candidates.csv",
    params:
        config=search_base(["seed", "screen_candidates", "full_candidates", "refinement", "claims",
                            "discrepancy_cap", "dimensions"]),
    conda:
        ENV
    log:
        f"{SEARCH}/logs/{{stage}}_candidates.log",
    benchmark:
        f"{SEARCH}/benchmarks/{{stage}}_candidates.tsv",
    script:
        "../scripts/search_candidates.py"


rule search_chunk:
    """The claims of one chunk of a stage's candidates (one BLAS thread; chunks run in parallel)."""
    input:
        code=search_src(),
        candidates=f"{SEARCH}/{{stage}}_candidates.csv",
    output:
        f"{SEARCH}/chunks/{{stage}}_{{i}}of{{n}}.csv",
    params:
        config=search_base(["dimensions", "grids", "evaluator"]),
    threads: 1
    resources:
        runtime=60,
    conda:
        ENV
    log:
        f"{SEARCH}/logs/{{stage}}_{{i}}of{{n}}.log",
    benchmark:
        f"{SEARCH}/benchmarks/{{stage}}_{{i}}of{{n}}.tsv",
    script:
        "../scripts/search_chunk.py"


rule search_gather:
    """A stage's claims, gathered from its chunks in order."""
    input:
        code=script_inputs(),
        chunks=search_chunks,
    output:
        f"{SEARCH}/{{stage}}.csv",
    conda:
        ENV
    log:
        f"{SEARCH}/logs/{{stage}}_gather.log",
    benchmark:
        f"{SEARCH}/benchmarks/{{stage}}_gather.tsv",
    script:
        "../scripts/search_gather.py"


rule search_outputs:
    """candidates.csv and summary.csv (the validation of issue 9 item 4)."""
    input:
        code=search_src(),
        candidates=[f"{SEARCH}/{stage}_candidates.csv" for stage in STAGES],
        claims=[f"{SEARCH}/{stage}.csv" for stage in STAGES],
    output:
        candidates=f"{SEARCH}/candidates.csv",
        summary=f"{SEARCH}/summary.csv",
    params:
        config=search_base(list(SEARCH_SECTION)),
    conda:
        ENV
    log:
        f"{SEARCH}/logs/search_outputs.log",
    benchmark:
        f"{SEARCH}/benchmarks/search_outputs.tsv",
    script:
        "../scripts/search_outputs.py"


rule search_figures:
    """Claims x best candidates, score against each dimension, the never-reproduced claims."""
    input:
        code=script_inputs("search_plots"),
        candidates=f"{SEARCH}/candidates.csv",
        summary=f"{SEARCH}/summary.csv",
    output:
        **{f"{name}_{ext}": f"{SEARCH}/figures/{name}.{ext}" for name in SEARCH_FIGURES for ext in ("png", "pdf")},
    params:
        config=search_base(["dimensions", "discrepancy_cap"]),
    conda:
        ENV
    log:
        f"{SEARCH}/logs/search_figures.log",
    benchmark:
        f"{SEARCH}/benchmarks/search_figures.tsv",
    script:
        "../scripts/search_figures.py"


rule reconstruction_search:
    """Target: the reconstruction search (heavy; not part of `all`)."""
    input:
        rules.search_outputs.output,
        rules.search_figures.output,
