# LQR control laws and what the paper plots from them: cost grids (Figs. 3, 5) and pole-zero
# migrations (Figs. 4, 8); the closed-loop boundaries (Fig. 6) are in open_loop.smk.


wildcard_constraints:
    fig=r"fig0[35]",
    chunk=r"\d+",
    n=r"\d+",


rule cost_grid_chunk:
    """One chunk of shear-centre rows of a cost grid; chunks run as separate jobs."""
    input:
        script_inputs("pipeline.products"),
        job_script="workflow/scripts/cost_grid_chunk.py",
    output:
        "{root}/chunks/{fig}_cost_chunk{chunk}of{n}.csv",
    log:
        "{root}/logs/{fig}_cost_chunk{chunk}of{n}.log",
    benchmark:
        "{root}/benchmarks/cost_grid_chunk_{fig}_chunk{chunk}of{n}.tsv"
    conda:
        ENV
    # the study's own control.workers (Snakemake caps it at --cores; SLURM gets it as CPUs per task)
    threads: cfg("control", "workers")
    params:
        **job_params(
            "cost_grid_chunk",
            grid=lambda w: cfg("cost_grid", COST_GRID_MODEL[w.fig])(w),
            case=case_params(lambda w: COST_GRID_MODEL[w.fig], "lqr"),
        ),
    shell:
        JOB


rule cost_grid:
    """A cost grid (Figs. 3, 5), gathered from its chunks or, with ``chunks: 1``, solved in this
    job (a chunk job would spend most of its time starting Python), with the model's open-loop
    boundaries."""
    input:
        script_inputs("pipeline.products"),
        chunks=cost_grid_chunks,
        job_script="workflow/scripts/cost_grid_gather.py",
    output:
        cost="{root}/data/{fig}_cost.csv",
        boundaries="{root}/data/{fig}_open_loop_boundaries.csv",
    log:
        "{root}/logs/{fig}_cost_grid.log",
    benchmark:
        "{root}/benchmarks/cost_grid_{fig}.tsv"
    priority: PRIORITY_FIGURE_INPUTS
    conda:
        ENV
    threads: cost_grid_threads
    params:
        **job_params(
            "cost_grid",
            grid=lambda w: cfg("cost_grid", COST_GRID_MODEL[w.fig])(w),
            case=case_params(lambda w: COST_GRID_MODEL[w.fig], "lqr", "stability"),
        ),
    shell:
        JOB


rule aircraft_pole_zero:
    input:
        script_inputs("pipeline.products"),
        job_script="workflow/scripts/pole_zero.py",
    output:
        "{root}/data/fig04_poles_zeros.csv",
    log:
        "{root}/logs/aircraft_pole_zero.log",
    benchmark:
        "{root}/benchmarks/aircraft_pole_zero.tsv"
    priority: PRIORITY_FIGURE_INPUTS
    conda:
        ENV
    params:
        **job_params(
            "aircraft_pole_zero",
            grid=cfg("pole_zero", "aircraft"),
            case=case_params("aircraft"),
        ),
    shell:
        JOB


rule airfoil_pole_zero:
    input:
        script_inputs("pipeline.products"),
        history="{root}/data/fig07_airfoil_history.csv",
        job_script="workflow/scripts/pole_zero.py",
    output:
        "{root}/data/fig08_poles_zeros.csv",
    log:
        "{root}/logs/airfoil_pole_zero.log",
    benchmark:
        "{root}/benchmarks/airfoil_pole_zero.tsv"
    priority: PRIORITY_FIGURE_INPUTS
    conda:
        ENV
    params:
        **job_params(
            "airfoil_pole_zero",
            grid=cfg("pole_zero", "airfoil"),
            case=case_params("airfoil"),
        ),
    shell:
        JOB


rule lqr_weighting_study:
    input:
        script_inputs("pipeline.sweeps", "pipeline.cases"),
        job_script="workflow/scripts/lqr_weighting_study.py",
    output:
        "{root}/data/lqr_weighting_study.csv",
    log:
        "{root}/logs/lqr_weighting_study.log",
    benchmark:
        "{root}/benchmarks/lqr_weighting_study.tsv"
    priority: PRIORITY_REPORT
    conda:
        ENV
    params:
        **job_params(
            "lqr_weighting_study",
            study=cfg("weighting_study"),
            airfoil=case_params("airfoil", "stability"),
            aircraft=case_params("aircraft"),
            X0=cfg("control", "X0"),
        ),
    shell:
        JOB
