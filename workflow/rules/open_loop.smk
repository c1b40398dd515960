# Open-loop stability boundaries (no control): Fig. 2 (aircraft) and the open-loop half of Fig. 6.


rule aircraft_open_loop_boundaries:
    input:
        script_inputs("products"),
    output:
        crossings="{root}/data/fig02_crossings.csv",
        boundaries="{root}/data/fig02_boundaries.csv",
    params:
        grid=cfg("open_loop", "aircraft"),
        airfoil=cfg("airfoil"),
        aircraft=cfg("aircraft"),
        assumptions=cfg("assumptions"),
        sweep_points=cfg("stability", "sweep_points"),
    conda:
        ENV
    log:
        "{root}/logs/aircraft_open_loop_boundaries.log",
    script:
        "../scripts/open_loop_boundaries.py"


rule airfoil_open_loop_boundaries:
    input:
        script_inputs("products"),
    output:
        crossings="{root}/data/fig06_open_loop_crossings.csv",
        boundaries="{root}/data/fig06_open_loop_boundaries.csv",
    params:
        grid=cfg("open_loop", "airfoil"),
        airfoil=cfg("airfoil"),
        assumptions=cfg("assumptions"),
        sweep_points=cfg("stability", "sweep_points"),
    conda:
        ENV
    log:
        "{root}/logs/airfoil_open_loop_boundaries.log",
    script:
        "../scripts/open_loop_boundaries.py"
