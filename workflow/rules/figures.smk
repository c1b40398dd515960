# Figure rendering: data files in, PNG and PDF out (plotting functions from src/aeroservo/figures/plots.py).
# Fig. 1 is a rule of its own (it computes its geometry); every other figure of a study is drawn by
# one job per study, `figures_<study>` (`figures_paper` for the paper), in one process: a job per
# figure spent most of its time starting Python, pandas and matplotlib (README, "Speed").
# FIGURES_DRAWN says which function of workflow/scripts/figures.py draws each figure, from which data.


rule fig01:
    input:
        script_inputs("figures.schematic", "pipeline.cases"),
        job_script="workflow/scripts/fig01_schematic.py",
    output:
        png=in_report(figure("fig01")["png"]),
        pdf=figure("fig01")["pdf"],
        geometry="{root}/data/fig01_geometry.csv",
    log:
        "{root}/logs/fig01.log",
    benchmark:
        "{root}/benchmarks/fig01.tsv"
    priority: PRIORITY_FIGURE_INPUTS
    conda:
        ENV
    params:
        **job_params(
            "fig01",
            case=case_params("aircraft"),
            tail_ratio=cfg("schematic", "tail_ratio"),
        ),
    shell:
        JOB


# figure -> (drawing function in workflow/scripts/figures.py, its data files, its params); each
# params value is a constant or a function of the study (cfg, study_title). Fig. 6 is drawn once per design
# speed ({udes}); fig06 itself is the first configured speed's (the paper's 6.0).
FIGURES_DRAWN = {
    "fig02": (
        "open_loop_aircraft",
        {"crossings": "fig02_crossings", "boundaries": "fig02_boundaries"},
        {
            "U_max": cfg("open_loop", "aircraft", "U_max"),
            "title": study_title(
                lambda c: rf"Aircraft, open loop ($\bar x_t = {c['aircraft']['x_tail']:g}$, "
                rf"$\bar x = {c['aircraft']['x_bar']:g}$): boundaries vs tail size $b_t/b$"
            ),
        },
    ),
    "fig03": (
        "cost_contours",
        {"cost": "fig03_cost", "boundaries": "fig03_open_loop_boundaries"},
        {
            "title": study_title(
                lambda c: rf"Aircraft (no tail, $\bar x = {c['aircraft']['x_bar']:g}$): LQR cost $J$"
            )
        },
    ),
    "fig04": (
        "pole_zero",
        {"data": "fig04_poles_zeros"},
        {
            "panels": "structure",
            "time_scale": cfg("airfoil", "omega_h"),
            "title": study_title(
                lambda c: rf"Aircraft (no tail, $\bar x = {c['aircraft']['x_bar']:g}$): poles and channel zeros vs $\bar U$"
            ),
        },
    ),
    "fig05": (
        "cost_contours",
        {"cost": "fig05_cost", "boundaries": "fig05_open_loop_boundaries"},
        {"title": study_title("Airfoil: LQR cost $J$")},
    ),
    "fig06_udes{udes}": (
        "envelope",
        {
            "open_crossings": "fig06_open_loop_crossings",
            "open_boundaries": "fig06_open_loop_boundaries",
            "closed_crossings": "fig06_closed_loop_udes{udes}_crossings",
            "closed_boundaries": "fig06_closed_loop_udes{udes}_boundaries",
            "exact_flutter": "fig06_exact_flutter",
        },
        {
            "U_max": cfg("open_loop", "airfoil", "U_max"),
            "title": study_title("Airfoil: stability boundaries"),
        },
    ),
    "fig07": (
        "tailoring_history",
        {"history": "fig07_airfoil_history"},
        {
            "parameters": cfg("tailoring", "airfoil", "settings", "parameters"),
            "title": study_title("Airfoil tailoring: design-cycle history"),
        },
    ),
    "fig08": (
        "pole_zero",
        {"data": "fig08_poles_zeros"},
        {
            "panels": "structure",
            "time_scale": cfg("airfoil", "omega_h"),
            "title": study_title(r"Airfoil: poles and channel zeros vs $\bar U$"),
        },
    ),
    "fig09": (
        "root_locus",
        {"data": "fig09_root_locus"},
        {
            "time_scale": cfg("airfoil", "omega_h"),
            "title": study_title(
                r"Airfoil: closed-loop velocity root loci (eigenvalues of $A(\bar U) + BG$)"
            ),
        },
    ),
    "fig10": (
        "tailoring_history",
        {"history": "fig10_aircraft_history"},
        {
            "parameters": cfg("tailoring", "aircraft", "settings", "parameters"),
            "title": study_title("Aircraft tailoring (no tail): design-cycle history"),
        },
    ),
    "fig11": (
        "sensitivity_history",
        {"history": "fig10_aircraft_history"},
        {
            "parameter": "Q_theta",
            "title": study_title(
                r"Aircraft: optimal sensitivities $\partial F_s / \partial Q_\theta$ per design cycle"
            ),
        },
    ),
    "fig12": (
        "pole_zero",
        {"data": "fig12_poles_zeros"},
        {
            "panels": "structure",
            "time_scale": cfg("airfoil", "omega_h"),
            "title": study_title(
                r"Aircraft, modified structure: poles and channel zeros vs $\bar U$"
            ),
        },
    ),
    "fig13": (
        "root_locus",
        {"data": "fig13_root_locus"},
        {
            "time_scale": cfg("airfoil", "omega_h"),
            "title": study_title(
                r"Aircraft: closed-loop velocity root loci (eigenvalues of $A(\bar U) + BG$)"
            ),
        },
    ),
}


for _root, _study in STUDIES.items():
    _drawn, _copies = study_figure_jobs(_root, FIGURES_DRAWN)
    if not _drawn:
        continue

    rule:
        name:
            f"figures_{_study['name']}"
        input:
            script_inputs("figures.plots"),
            sorted({path for job in _drawn.values() for path in job["data"].values()}),
            job_script="workflow/scripts/figures.py",
        output:
            [
                in_report(path, _root) if path.endswith(".png") else path
                for path in [
                    job[ext] for job in _drawn.values() for ext in ("png", "pdf")
                ]
                + [
                    f"{_root}/figures/{name}.{ext}"
                    for name in _copies
                    for ext in ("png", "pdf")
                ]
            ],
        log:
            f"{_root}/logs/figures_{_study['name']}.log",
        benchmark:
            f"{_root}/benchmarks/figures_{_study['name']}.tsv"
        # the report waits for the paper's: started as soon as its tables are there
        priority: figure_path_priority(_root)
        conda:
            ENV
        params:
            **job_params(
                f"figures_{_study['name']}",
                figures=_drawn,
                copies=_copies,
            ),
        shell:
            JOB
