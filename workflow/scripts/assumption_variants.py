"""Adapter: the key results under a share of the variants of the assumptions, one output file per variant
(rules ``assumption_variants_<k>of<n>``, which deal the variants out in turn; ``params.variants`` holds
every variant by its output file, ``params.config`` the configuration they change one value of).

The share's variants run in this one process: the models and laws are rebuilt per variant, and a part of
the key results whose exact inputs an earlier variant of the share had (the airfoil's rows under an
aircraft-only assumption, say) is taken from it, so a variant's numbers are those its own job would
compute. Each file is written as soon as it is done.
"""
import copy

from aeroservo.workflow import adapter
from aeroservo.search import deep_merge
from aeroservo.cases import aircraft_from_config, airfoil_from_config, control_settings, grid_values, tailoring_settings
from aeroservo.sweeps import key_results


def variant_results(c, reuse):
    """The key results (:func:`aeroservo.sweeps.key_results`) of one full configuration ``c``, with
    the parts an earlier variant of this job computed from the same inputs taken from ``reuse``."""
    models = {"airfoil": airfoil_from_config(c["airfoil"], c["assumptions"]),
              "aircraft": aircraft_from_config(c["airfoil"], c["aircraft"], c["assumptions"],
                                               tail_ratio=c["tailoring"]["aircraft"].get("tail_ratio", 0.0))}
    runs = {run: (c["tailoring"][run]["design0"],
                  tailoring_settings(c["tailoring"][run], c["control"], c["assumptions"], model, c["stability"]))
            for run, model in models.items()}
    study = c["weighting_study"]
    # control.Q and X0 are shared: key_results gives each model the entries that name its own states
    return key_results(models["airfoil"], models["aircraft"],
                       **control_settings(c["control"], c["assumptions"], models["aircraft"]),
                       airfoil_run=runs["airfoil"], aircraft_run=runs["aircraft"], a_e=grid_values(study["a_e"]),
                       U_des=study["U_des"], U_max=study["U_max"],
                       sweep_points=c["stability"]["sweep_points"], reuse=reuse)


log = adapter.start(snakemake)  # noqa: F821 - provided by Snakemake
p = snakemake.params  # noqa: F821
reuse = {}
for path in snakemake.output:  # noqa: F821
    variant = p.variants[path]
    # as common.smk's load_assumption_variants builds (and checks) it
    c = p.config if variant["assumption"] == "baseline" else deep_merge(
        copy.deepcopy(p.config), {"assumptions": {variant["assumption"]: {"value": variant["value"]}}})
    frame = variant_results(c, reuse)
    frame.insert(0, "assumption_value", str(variant["value"]))
    frame.insert(0, "assumption", variant["assumption"])
    log.info("%s = %s -> %s:\n%s", variant["assumption"], variant["value"], path, frame.to_string())
    adapter.write_csv(frame, path)
