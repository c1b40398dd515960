# Open-loop stability boundaries (no control): Fig. 2 (aircraft) and the open-loop half of Fig. 6,
# with the exact-Theodorsen flutter speed beside the Jones model's (the approximation's own error).


rule aircraft_open_loop_boundaries:
    input:
        script_inputs("products"),
    output:
        crossings="{root}/data/fig02_crossings.csv",
        boundaries="{root}/data/fig02_boundaries.csv",
    log:
        "{root}/logs/aircraft_open_loop_boundaries.log",
    benchmark:
        "{root}/benchmarks/aircraft_open_loop_boundaries.tsv"
    conda:
        ENV
    params:
        grid=cfg("open_loop", "aircraft"),
        airfoil=cfg("airfoil"),
        aircraft=cfg("aircraft"),
        assumptions=cfg("assumptions"),
        sweep_points=cfg("stability", "sweep_points"),
    script:
        "../scripts/open_loop_boundaries.py"


rule airfoil_open_loop_boundaries:
    input:
        script_inputs("products"),
    output:
        crossings="{root}/data/fig06_open_loop_crossings.csv",
        boundaries="{root}/data/fig06_open_loop_boundaries.csv",
    log:
        "{root}/logs/airfoil_open_loop_boundaries.log",
    benchmark:
        "{root}/benchmarks/airfoil_open_loop_boundaries.tsv"
    conda:
        ENV
    params:
        grid=cfg("open_loop", "airfoil"),
        airfoil=cfg("airfoil"),
        assumptions=cfg("assumptions"),
        sweep_points=cfg("stability", "sweep_points"),
    script:
        "../scripts/open_loop_boundaries.py"


rule airfoil_exact_flutter:
    input:
        script_inputs("flutter", "cases"),
        open_boundaries="{root}/data/fig06_open_loop_boundaries.csv",
    output:
        "{root}/data/fig06_exact_flutter.csv",
    log:
        "{root}/logs/airfoil_exact_flutter.log",
    benchmark:
        "{root}/benchmarks/airfoil_exact_flutter.tsv"
    conda:
        ENV
    params:
        U_max=cfg("open_loop", "airfoil", "U_max"),
        airfoil=cfg("airfoil"),
        assumptions=cfg("assumptions"),
    script:
        "../scripts/exact_flutter.py"
