# Stability boundaries over a_e: Fig. 2 (the aircraft, open loop) and Fig. 6 (the airfoil, open and
# closed loop, with the exact-Theodorsen flutter speed beside the Jones model's: the approximation's
# own error).


rule aircraft_open_loop_boundaries:
    input:
        script_inputs("pipeline.products"),
        job_script="workflow/scripts/open_loop_boundaries.py",
    output:
        crossings="{root}/data/fig02_crossings.csv",
        boundaries="{root}/data/fig02_boundaries.csv",
    log:
        "{root}/logs/aircraft_open_loop_boundaries.log",
    benchmark:
        "{root}/benchmarks/aircraft_open_loop_boundaries.tsv"
    # the longest job the figure job waits for
    priority: PRIORITY_FIGURE_PATH
    conda:
        ENV
    params:
        **job_params(
            "aircraft_open_loop_boundaries",
            grid=cfg("open_loop", "aircraft"),
            case=case_params("aircraft", "stability"),
        ),
    shell:
        JOB


# The airfoil's Fig. 6 tables in one job per study that draws Fig. 6: the open-loop boundaries, the
# exact-Theodorsen flutter speed beside them, and the closed-loop boundaries at each configured design
# speed (each a second or less of work: a job of its own spent as long again starting Python). The
# rule is named after the study, `airfoil_boundaries_<study>` (`airfoil_boundaries_paper` for the paper).
for _root, _study in STUDIES.items():
    if f"{_root}/figures/fig06.png" not in study_figures(_root):
        continue
    _config = _study["config"]
    _udes = closed_loop_udes(_root)

    rule:
        name:
            f"airfoil_boundaries_{_study['name']}"
        input:
            script_inputs("pipeline.products", "physics.flutter", "pipeline.cases"),
            job_script="workflow/scripts/airfoil_boundaries.py",
        output:
            open_crossings=f"{_root}/data/fig06_open_loop_crossings.csv",
            open_boundaries=f"{_root}/data/fig06_open_loop_boundaries.csv",
            exact_flutter=f"{_root}/data/fig06_exact_flutter.csv",
            closed=[
                f"{_root}/data/fig06_closed_loop_udes{udes}_{table}.csv"
                for udes in _udes
                for table in ("crossings", "boundaries")
            ],
        log:
            f"{_root}/logs/airfoil_boundaries.log",
        benchmark:
            f"{_root}/benchmarks/airfoil_boundaries.tsv"
        priority: figure_path_priority(_root)
        conda:
            ENV
        params:
            **job_params(
                f"airfoil_boundaries_{_study['name']}",
                open_grid=_config["open_loop"]["airfoil"],
                closed_grid=_config["closed_loop"],
                # the design speeds as their file names carry them, in the order of `closed`
                U_des=[float(udes) for udes in _udes],
                case=case_entry(_config, "airfoil", ["lqr", "stability"]),
            ),
        shell:
            JOB
