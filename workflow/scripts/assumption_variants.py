"""Adapter: the key results under a share of the variants of the assumptions, one output file per variant
(rules ``assumption_variants_<k>of<n>``, which deal the variants out in turn; ``params.variants`` holds
every variant by its output file, ``params.config`` the sections of the configuration they change one
value of).

The share's variants run in this one process (aeroservo.pipeline.sweeps.sweep_key_results): a part of the key
results whose restricted case an earlier variant of the share had (the airfoil's parts under an
aircraft-only assumption, say) is taken from it, so a variant's numbers are those its own job would
compute. Each file is written as soon as it is done.
"""
from aeroservo.workflow import adapter
from aeroservo.workflow.studies import variant_config
from aeroservo.pipeline.cases import MODEL_KINDS, ModelCase, grid_values
from aeroservo.pipeline.sweeps import KeyResultSettings, sweep_key_results


def variant_cases(config, variants):
    """The (airfoil, aircraft) cases of each variant, of the configuration common.smk builds and
    checks for it (aeroservo.workflow.studies.variant_config)."""
    for variant in variants:
        c = variant_config(config, variant["assumption"], variant["value"])
        yield tuple(ModelCase.from_config(c, kind) for kind in MODEL_KINDS)


log = adapter.start(snakemake)  # noqa: F821 - provided by Snakemake
p = snakemake.params  # noqa: F821
study = p.config["weighting_study"]
settings = KeyResultSettings(a_e=tuple(grid_values(study["a_e"]).tolist()), U_des=study["U_des"], U_max=study["U_max"])
variants = [p.variants[path] for path in snakemake.output]  # noqa: F821
for path, variant, frame in zip(snakemake.output, variants,  # noqa: F821
                                sweep_key_results(variant_cases(p.config, variants), settings)):
    frame.insert(0, "assumption_value", str(variant["value"]))
    frame.insert(0, "assumption", variant["assumption"])
    log.info("%s = %s -> %s:\n%s", variant["assumption"], variant["value"], path, frame.to_string())
    adapter.write_csv(frame, path)
