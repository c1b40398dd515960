# Integrated aeroservoelastic tailoring (Eqs. 13-23): the two design runs, each job also writing what
# is plotted from its initial and final designs (Figs. 7, 9-13); a job of its own for each of those
# small tables spent most of its time starting Python (workflow/README.md, "Speed").


rule airfoil_tailoring:
    """The airfoil's run (Fig. 7) and the root loci of its initial and final designs (Fig. 9)."""
    input:
        script_inputs("pipeline.evaluation", "pipeline.products"),
        job_script="workflow/scripts/tailoring_run.py",
    output:
        history="{root}/data/fig07_airfoil_history.csv",
        root_locus="{root}/data/fig09_root_locus.csv",
    log:
        "{root}/logs/airfoil_tailoring.log",
    benchmark:
        "{root}/benchmarks/airfoil_tailoring.tsv"
    priority: PRIORITY_FIGURE_INPUTS
    conda:
        ENV
    params:
        **job_params(
            "airfoil_tailoring",
            case=case_params("airfoil", "tailoring"),
            U=cfg("tailoring", "root_locus", "airfoil_U"),
        ),
    shell:
        JOB


rule aircraft_tailoring:
    """The aircraft's run (Figs. 10, 11), the poles and zeros of its final structure (Fig. 12)
    and the root loci of its initial and final designs (Fig. 13)."""
    input:
        script_inputs("pipeline.evaluation", "pipeline.products"),
        job_script="workflow/scripts/tailoring_run.py",
    output:
        history="{root}/data/fig10_aircraft_history.csv",
        poles_zeros="{root}/data/fig12_poles_zeros.csv",
        root_locus="{root}/data/fig13_root_locus.csv",
    log:
        "{root}/logs/aircraft_tailoring.log",
    benchmark:
        "{root}/benchmarks/aircraft_tailoring.tsv"
    priority: PRIORITY_FIGURE_INPUTS
    conda:
        ENV
    params:
        **job_params(
            "aircraft_tailoring",
            case=case_params("aircraft", "tailoring"),
            U=cfg("tailoring", "root_locus", "aircraft_U"),
            grid=cfg("tailoring", "pole_zero_aircraft"),
        ),
    shell:
        JOB
