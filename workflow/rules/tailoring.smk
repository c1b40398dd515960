# Integrated aeroservoelastic tailoring (Eqs. 13-23): the two design runs and what is plotted
# from their initial and final designs (Figs. 7, 9-13).


rule airfoil_tailoring:
    input:
        script_inputs("evaluation"),
    output:
        "{root}/data/fig07_airfoil_history.csv",
    log:
        "{root}/logs/airfoil_tailoring.log",
    benchmark:
        "{root}/benchmarks/airfoil_tailoring.tsv"
    conda:
        ENV
    params:
        run=cfg("tailoring", "airfoil"),
        airfoil=cfg("airfoil"),
        assumptions=cfg("assumptions"),
        control=cfg("control"),
    script:
        "../scripts/tailoring_run.py"


rule aircraft_tailoring:
    input:
        script_inputs("evaluation"),
    output:
        "{root}/data/fig10_aircraft_history.csv",
    log:
        "{root}/logs/aircraft_tailoring.log",
    benchmark:
        "{root}/benchmarks/aircraft_tailoring.tsv"
    conda:
        ENV
    params:
        run=cfg("tailoring", "aircraft"),
        airfoil=cfg("airfoil"),
        aircraft=cfg("aircraft"),
        assumptions=cfg("assumptions"),
        control=cfg("control"),
    script:
        "../scripts/tailoring_run.py"


rule airfoil_root_locus:
    input:
        script_inputs("products"),
        history="{root}/data/fig07_airfoil_history.csv",
    output:
        "{root}/data/fig09_root_locus.csv",
    log:
        "{root}/logs/airfoil_root_locus.log",
    benchmark:
        "{root}/benchmarks/airfoil_root_locus.tsv"
    conda:
        ENV
    params:
        run=cfg("tailoring", "airfoil"),
        U=cfg("tailoring", "root_locus", "airfoil_U"),
        airfoil=cfg("airfoil"),
        assumptions=cfg("assumptions"),
        control=cfg("control"),
    script:
        "../scripts/root_locus.py"


rule aircraft_root_locus:
    input:
        script_inputs("products"),
        history="{root}/data/fig10_aircraft_history.csv",
    output:
        "{root}/data/fig13_root_locus.csv",
    log:
        "{root}/logs/aircraft_root_locus.log",
    benchmark:
        "{root}/benchmarks/aircraft_root_locus.tsv"
    conda:
        ENV
    params:
        run=cfg("tailoring", "aircraft"),
        U=cfg("tailoring", "root_locus", "aircraft_U"),
        airfoil=cfg("airfoil"),
        aircraft=cfg("aircraft"),
        assumptions=cfg("assumptions"),
        control=cfg("control"),
    script:
        "../scripts/root_locus.py"


rule aircraft_modified_pole_zero:
    input:
        script_inputs("products"),
        history="{root}/data/fig10_aircraft_history.csv",
    output:
        "{root}/data/fig12_poles_zeros.csv",
    log:
        "{root}/logs/aircraft_modified_pole_zero.log",
    benchmark:
        "{root}/benchmarks/aircraft_modified_pole_zero.tsv"
    conda:
        ENV
    params:
        grid=cfg("tailoring", "pole_zero_aircraft"),
        run=cfg("tailoring", "aircraft"),
        airfoil=cfg("airfoil"),
        aircraft=cfg("aircraft"),
        assumptions=cfg("assumptions"),
    script:
        "../scripts/pole_zero.py"
