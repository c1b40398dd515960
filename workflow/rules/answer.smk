# The reconstruction search's answer in the default build: today's default beside the best supported
# reconstruction, on the paper's own grids, from the committed supported set and summary
# (results/reference/search/, written by the search's rules search_supported and search_outputs).
#
#   answer_airfoil    answer_fig06_boundaries.csv (both), answer_fig07_histories.csv (the supported set)
#   answer_aircraft   answer_fig10_histories.csv (the supported set), answer_fig13_root_locus.csv (both)
#   answer_figures    results/figures/answer_fig{06,07,10,13}.png|pdf


rule answer_airfoil:
    """Fig. 6's boundaries of the default and the best supported candidate, Fig. 7's history of each supported one."""
    input:
        code=script_inputs("paper.answer"),
        io=workflow_modules("search_io"),
        supported=SUPPORTED_REFERENCE,
        summary=SEARCH_SUMMARY_REFERENCE,
        job_script="workflow/scripts/answer_tables.py",
    output:
        **{fig: ANSWER_DATA[fig] for fig in ANSWER_RUN_TABLES["airfoil"]},
    log:
        "results/logs/answer_airfoil.log",
    benchmark:
        "results/benchmarks/answer_airfoil.tsv"
    # no inputs to wait for and the longest job with many supported candidates: start first
    priority: PRIORITY_FIGURE_PATH
    conda:
        ENV
    params:
        **job_params(
            "answer_airfoil",
            run="airfoil",
            config=config,
        ),
    shell:
        JOB


rule answer_aircraft:
    """Fig. 10's history of each supported candidate, Fig. 13's root loci of the default and the best."""
    input:
        code=script_inputs("paper.answer"),
        io=workflow_modules("search_io"),
        supported=SUPPORTED_REFERENCE,
        summary=SEARCH_SUMMARY_REFERENCE,
        job_script="workflow/scripts/answer_tables.py",
    output:
        **{fig: ANSWER_DATA[fig] for fig in ANSWER_RUN_TABLES["aircraft"]},
    log:
        "results/logs/answer_aircraft.log",
    benchmark:
        "results/benchmarks/answer_aircraft.tsv"
    # no inputs to wait for and the longest job with many supported candidates: start first
    priority: PRIORITY_FIGURE_PATH
    conda:
        ENV
    params:
        **job_params(
            "answer_aircraft",
            run="aircraft",
            config=config,
        ),
    shell:
        JOB


rule answer_figures:
    """Figs. 6, 7, 10 and 13 of the default beside the best supported candidate (the supported set in grey)."""
    input:
        **ANSWER_DATA,
        code=script_inputs("figures.plots", "paper.supported"),
        supported=SUPPORTED_REFERENCE,
        summary=SEARCH_SUMMARY_REFERENCE,
        job_script="workflow/scripts/answer_figures.py",
    output:
        **{
            key: (
                report(
                    path,
                    caption="../report/answer.rst",
                    category="Search answer",
                    labels={"figure": key.split("_")[0]},
                )
                if path.endswith(".png")
                else path
            )
            for key, path in ANSWER_FIGURES.items()
        },
    log:
        "results/logs/answer_figures.log",
    benchmark:
        "results/benchmarks/answer_figures.tsv"
    priority: PRIORITY_REPORT
    conda:
        ENV
    params:
        **job_params(
            "answer_figures",
            U_max=config["open_loop"]["airfoil"]["U_max"],
            time_scale=config["airfoil"]["omega_h"],
            parameters={
                run: config["tailoring"][run]["settings"]["parameters"]
                for run in ("airfoil", "aircraft")
            },
            U_des=config["closed_loop"]["U_des"][0],
        ),
    shell:
        JOB
