"""Adapter: Fig. 1, the aircraft model drawn from its own geometry, and the geometry it drew."""
from aeroservo.workflow import adapter
from aeroservo.pipeline.cases import ModelCase
from aeroservo.figures.schematic import aircraft_schematic_plot, schematic_geometry

adapter.start(snakemake)  # noqa: F821 - provided by Snakemake
p = snakemake.params  # noqa: F821
aircraft = ModelCase.from_config(**p.case).at(tail_ratio=p.tail_ratio)
adapter.write_csv(schematic_geometry(aircraft), snakemake.output.geometry)  # noqa: F821
adapter.save_figure(aircraft_schematic_plot(aircraft), snakemake.output.png, snakemake.output.pdf)  # noqa: F821
