# Helpers of the reconstruction search's rules (workflow/rules/search.smk): its configuration
# checked at start-up, the configuration each job reads, and the chunk files of each stage.
from aeroservo.paper.search import (
    STAGES,
    evaluator_claim_ids,
    n_chunks,
    resolve_evaluator,
    validate_search,
)  # noqa: E402
from aeroservo.pipeline.cases import deep_merge, nested  # noqa: E402
from aeroservo.pipeline.config_schema import grid_override_errors  # noqa: E402

SEARCH = "results/search"
SEARCH_SECTION = config["reconstruction_search"]
SEARCH_FIGURES = [
    "search_claims",
    "search_score_by_dimension",
    "search_never_reproduced",
]


def check_search_grids(cfg, schema):
    """The search's grid overrides, applied to the config as a candidate's are, must leave a
    configuration that passes the config's own checks: the schema's (config_checks) and the models'.
    """
    found = grid_override_errors(cfg, schema)
    if found:
        raise WorkflowError(
            "config: invalid reconstruction_search.grids:\n  " + "\n  ".join(found)
        )
    check_models(
        deep_merge(cfg, nested(cfg["reconstruction_search"]["grids"])),
        "config: reconstruction_search.grids, with its overrides applied",
    )


def check_search(cfg):
    """Reject a bad search section before any job, naming the key or dimension; return the dimensions."""
    section = cfg["reconstruction_search"]
    try:
        evaluate = resolve_evaluator(section["evaluator"])
        dimensions = validate_search(cfg, evaluator_claim_ids(evaluate))
    except ValueError as error:
        raise WorkflowError(f"config: {error}") from None
    schema = load_yaml(CONFIG_SCHEMA)
    check_search_grids(cfg, schema)
    # every end of every range (and every choice) must itself be a valid configuration; a value
    # changes only its own top-level section, so that section is what is validated (no constraint
    # of the schema spans two sections), with one compiled validator per section, ~1 ms a value
    import jsonschema

    base = {k: v for k, v in cfg.items() if k != "reconstruction_search"}
    validators = {}
    for d in dimensions:
        section = d.key.split(".")[0]
        if section not in validators:
            one = schema | {
                "properties": {section: schema["properties"][section]},
                "required": [section],
            }
            validators[section] = jsonschema.validators.validator_for(schema)(one)
        for value in (d.lo, d.hi) if d.numeric else d.choices:
            merged = deep_merge(base, nested({d.key: value}))
            error = jsonschema.exceptions.best_match(
                validators[section].iter_errors({section: merged[section]})
            )
            if error is not None:
                where = ".".join(map(str, error.absolute_path))
                raise WorkflowError(
                    f"config: reconstruction_search.dimensions.{d.name}: value {value!r} at "
                    f"{d.key} is not a valid configuration ({where}: {error.message})"
                )
    return dimensions


SEARCH_DIMENSIONS = check_search(config)


def search_base(section_keys):
    """The configuration a search job reads: every section but the search's own, plus the search
    keys it needs (so that, e.g., a new held-out partition does not rerun the claim evaluations),
    and without the cost model, which changes no result (a new measurement reruns no chunk).
    """
    base = {
        k: v
        for k, v in config.items()
        if k not in ("reconstruction_search", "cost_model")
    }
    base["reconstruction_search"] = {k: SEARCH_SECTION[k] for k in section_keys}
    return base


def search_src():
    """src modules of the search and of its evaluator (when it lives in src/aeroservo)."""
    evaluator_module = SEARCH_SECTION["evaluator"].split(":")[0]
    names = ["search"] + (
        [evaluator_module.split(".")[1]]
        if evaluator_module.startswith("aeroservo.")
        else []
    )
    return script_inputs(*names)


def search_chunks(wildcards):
    n = n_chunks(SEARCH_SECTION, wildcards.stage)
    return [f"{SEARCH}/chunks/{wildcards.stage}_{i}of{n}.csv" for i in range(1, n + 1)]
