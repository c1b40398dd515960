"""Adapter: the key results under one variant of the assumptions (one job of the sweep)."""
import adapter
from aeroservo.cases import aircraft_from_config, airfoil_from_config, control_settings, grid_values, tailoring_settings
from aeroservo.sweeps import key_results

log = adapter.start(snakemake)  # noqa: F821 - provided by Snakemake
c = snakemake.params.config  # noqa: F821
w = snakemake.wildcards  # noqa: F821
runs = {run: (c["tailoring"][run]["design0"], tailoring_settings(c["tailoring"][run], c["control"], c["assumptions"]))
        for run in ("airfoil", "aircraft")}
study = c["weighting_study"]
frame = key_results(airfoil_from_config(c["airfoil"], c["assumptions"]),
                    aircraft_from_config(c["airfoil"], c["aircraft"], c["assumptions"],
                                         tail_ratio=c["tailoring"]["aircraft"].get("tail_ratio", 0.0)),
                    **control_settings(c["control"], c["assumptions"]), airfoil_run=runs["airfoil"],
                    aircraft_run=runs["aircraft"], a_e=grid_values(study["a_e"]), U_des=study["U_des"],
                    U_max=study["U_max"])
frame.insert(0, "assumption_value", str(snakemake.params.value))  # noqa: F821
frame.insert(0, "assumption", w.assumption)
log.info("%s = %s:\n%s", w.assumption, snakemake.params.value, frame.to_string())  # noqa: F821
adapter.write_csv(frame, snakemake.output[0])  # noqa: F821
