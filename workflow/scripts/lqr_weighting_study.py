"""Adapter: which LQR weighting convention reproduces the paper's statements (evidence table)."""
from aeroservo.workflow import adapter
from aeroservo.pipeline.cases import ModelCase, grid_values
from aeroservo.pipeline.sweeps import weighting_study

log = adapter.start(snakemake)  # noqa: F821 - provided by Snakemake
p = snakemake.params  # noqa: F821
s = p.study
airfoil = ModelCase.from_config(**p.airfoil)
table = weighting_study(airfoil.model, ModelCase.from_config(**p.aircraft).at(tail_ratio=s["aircraft_tail_ratio"]),
                        s["weightings"], X0=p.X0, a_e=grid_values(s["a_e"]), U_des=s["U_des"],
                        U_max=s["U_max"], ridge_a_e=s["ridge_a_e"],
                        ridge_U=(s["ridge_U"]["start"], s["ridge_U"]["stop"], s["ridge_U"]["num"]),
                        sweep_points=airfoil.sweep_points)
log.info("\n%s", table.to_string())
adapter.write_csv(table, snakemake.output[0])  # noqa: F821
