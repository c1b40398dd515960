# The default targets: every figure and data file of the paper (the built-in study under results/)
# and of every configured study under results/studies/<name>/ (rule `all` in the Snakefile).
FIGURES = [f"fig{n:02d}" for n in range(1, 14)]
CLOSED_LOOP_UDES = closed_loop_udes(PAPER_ROOT)

# Every table the DAG writes (a file under <root>/data/, adapter.data_path) is a record of
# aeroservo.pipeline.catalogue: the paper's tree writes all of them, a study those of its figures, the tables
# they are computed from and the others their jobs write (study_tables). A new table is a record
# there, and is then accepted deliberately (README, "Verify a rebuild"). The claims registry checks
# its sources against the same list.
from aeroservo.pipeline.catalogue import study_tables  # noqa: E402


def study_data(root):
    """Every data file a study's jobs write (the paper's tree: every table of the catalogue)."""
    figures = {Path(path).stem.split("_")[0] for path in study_figures(root)}
    tables = study_tables(figures, every=root == PAPER_ROOT)
    return [
        data_path(root, table.format(udes=udes))
        for table in tables
        for udes in (closed_loop_udes(root) if "{udes}" in table else [None])
    ]


# The search's answer in the default build (workflow/rules/answer.smk): the default beside the best
# supported reconstruction, rebuilt on the paper's grids from the committed supported set. Its table
# ids are aeroservo.paper.answer.ANSWER_TABLES (the search's own modules are
# left alone: editing them would invalidate the search's finished chunks).
from aeroservo.paper.answer import (
    ANSWER_TABLES,
    RUN_TABLES as ANSWER_RUN_TABLES,
)  # noqa: E402

SUPPORTED_REFERENCE = "results/reference/search/supported.csv"
SEARCH_SUMMARY_REFERENCE = "results/reference/search/summary.csv"


# A build without them fails at DAG building with Snakemake's "Missing input files" (no job runs);
# this says first what they are and how to make them.
for _path in (SUPPORTED_REFERENCE, SEARCH_SUMMARY_REFERENCE):
    if not os.path.exists(_path):
        print(
            f"{_path} is missing: the report and the answer figures (workflow/rules/answer.smk) "
            "read the committed reconstruction search; run `snakemake -j2 reconstruction_search`, "
            f"then copy results/search/{os.path.basename(_path)} to {_path} and commit it",
            file=sys.stderr,
        )

ANSWER_DATA = {
    fig: data_path(PAPER_ROOT, table) for fig, table in ANSWER_TABLES.items()
}
ANSWER_FIGURES = {
    f"{fig}_{ext}": f"results/figures/answer_{fig}.{ext}"
    for fig in ANSWER_TABLES
    for ext in ("png", "pdf")
}

# The paper's data files: what `verify` compares with the committed references
# (results/reference/data/).
DATA_TARGETS = study_data(PAPER_ROOT) + list(ANSWER_DATA.values())

# The reproduction report (workflow/rules/report.smk) is part of the default build.
REPORT = "results/report/report.html"

# Every data file is a target too: Snakemake rebuilds a missing intermediate file only when a job
# downstream of it must run anyway (snakemake/snakemake#1978), so a deleted data file, or the
# output of a job killed mid-run, would otherwise stay missing behind up-to-date figures.
DEFAULT_TARGETS = [
    path for root in STUDIES for path in study_figures(root) + study_data(root)
] + [
    "results/figures/assumption_sweep.png",
    "results/figures/assumption_sweep.pdf",
    *ANSWER_DATA.values(),
    *ANSWER_FIGURES.values(),
    REPORT,
    # the captions of Snakemake's own report (`snakemake --report report.zip` after a build)
    *FIGURE_CAPTIONS,
]
