# The default targets: every figure of the paper (the built-in study under results/) and every
# configured study under results/studies/<name>/ (rule `all` in the Snakefile).
FIGURES = [f"fig{n:02d}" for n in range(1, 14)]
CLOSED_LOOP_UDES = closed_loop_udes(PAPER_ROOT)

# The reproduction report (workflow/rules/report.smk) is part of the default build.
REPORT = "results/report/report.html"

DEFAULT_TARGETS = [path for root in STUDIES for path in study_figures(root)] + [
    "results/data/lqr_weighting_study.csv",
    "results/figures/assumption_sweep.png",
    "results/figures/assumption_sweep.pdf",
    REPORT,
]

# Every CSV the DAG writes under results/data/ for the paper: what `verify` compares with the
# committed references (results/reference/data/). A new data file goes here, and is then
# accepted deliberately (README, "Verify a rebuild").
DATA_TARGETS = [
    f"results/data/{name}.csv"
    for name in [
        "fig01_geometry",
        "fig02_crossings",
        "fig02_boundaries",
        "fig03_cost",
        "fig03_open_loop_boundaries",
        "fig04_poles_zeros",
        "fig05_cost",
        "fig05_open_loop_boundaries",
        "fig06_open_loop_crossings",
        "fig06_open_loop_boundaries",
        "fig06_exact_flutter",
        "fig07_airfoil_history",
        "fig08_poles_zeros",
        "fig09_root_locus",
        "fig10_aircraft_history",
        "fig12_poles_zeros",
        "fig13_root_locus",
        "lqr_weighting_study",
        "assumption_sweep",
    ]
] + expand(
    "results/data/fig06_closed_loop_udes{udes}_{table}.csv",
    udes=CLOSED_LOOP_UDES,
    table=["crossings", "boundaries"],
)
