# The reproduction report: the paper's claims checked against the data (results/claims.csv), and
# paper/report.py executed into one self-contained HTML page (results/report/report.html). Also
# Snakemake's own report (`snakemake --report report.zip`): its front page, and the captions of
# the figures marked for it (in_report, common.smk).


report: "../report/workflow.rst"


from aeroservo.workflow.adapter import git_state  # noqa: E402
from aeroservo.paper.claims import source_tables as claim_source_tables  # noqa: E402

# The claims' tables by id, and their files. A claim whose table the DAG does not make (yet) is
# reported as pending, not waited for.
CLAIM_TABLES = {
    table: data_path(PAPER_ROOT, table)
    for table in claim_source_tables()
    if data_path(PAPER_ROOT, table) in DATA_TARGETS
}
REPORT_FIGURES = sorted(
    p
    for p in DEFAULT_TARGETS
    if p.startswith("results/figures/") and p.endswith(".png")
)


# what the Studies section shows of each study (report_studies, common.smk)
REPORT_STUDIES = report_studies()


rule claims:
    input:
        script_inputs("paper.claims"),
        table="paper/claims.csv",
        recorded="paper/claims_recorded.csv",
        data=list(CLAIM_TABLES.values()),
        job_script="workflow/scripts/evaluate_claims.py",
    output:
        "results/claims.csv",
    log:
        "results/logs/claims.log",
    benchmark:
        "results/benchmarks/claims.tsv"
    priority: PRIORITY_REPORT
    conda:
        ENV
    params:
        **job_params(
            "claims",
            context=claim_context(STUDIES[PAPER_ROOT]["case"]),
            tables=CLAIM_TABLES,
        ),
    shell:
        JOB


rule rulegraph:
    """The pipeline's rule graph, drawn for the report (no Graphviz needed)."""
    input:
        script_inputs("tools.rulegraph"),
        # the rules' code: the rule files, and the module that reads the studies (which add rules)
        workflow_modules("studies"),
        "Snakefile",
        sorted(
            str(p.relative_to(ROOT))
            for p in (ROOT / "workflow" / "rules").glob("*.smk")
        ),
        # the config (e.g. cost_grid chunks) and each study add rules: a change to either redraws the graph
        CONFIG_FILE,
        [str(p.relative_to(ROOT)) for p in study_files()],
        job_script="workflow/scripts/rulegraph.py",
    output:
        edges="results/dag/rulegraph.csv",
        png=report(
            "results/dag/rulegraph.png",
            caption="../report/rulegraph.rst",
            category="The pipeline",
            labels={"figure": "rule graph"},
        ),
        pdf="results/dag/rulegraph.pdf",
    log:
        "results/logs/rulegraph.log",
    benchmark:
        "results/benchmarks/rulegraph.tsv"
    # needs no data: run while the tables are made, not at the end before the report
    priority: PRIORITY_FIGURE_INPUTS
    conda:
        ENV
    params:
        **job_params("rulegraph"),
    shell:
        JOB


rule report:
    input:
        script_inputs(),
        **{f"answer_{fig}": ANSWER_FIGURES[f"{fig}_png"] for fig in ANSWER_TABLES},
        notebook="paper/report.py",
        figures="paper/figures.yaml",
        model="paper/model.md",
        template="paper/report_template/index.html.j2",
        claims="results/claims.csv",
        verify=VERIFY_REPORT["report_csv"],
        weighting="results/data/lqr_weighting_study.csv",
        sweep="results/data/assumption_sweep.csv",
        sweep_png="results/figures/assumption_sweep.png",
        exact_flutter="results/data/fig06_exact_flutter.csv",
        # committed (the search is not part of the default build)
        search_summary=SEARCH_SUMMARY_REFERENCE,
        supported=SUPPORTED_REFERENCE,
        lock="environment.lock",
        images=REPORT_FIGURES,
        # the contents and the Studies section's figure copies
        reporting=src("tools.reporting"),
        # the Studies section: every study's file and figures (a new study reruns the report)
        studies=[study["file"] for study in REPORT_STUDIES],
        study_images=[path for study in REPORT_STUDIES for path in study["figures"]],
        rulegraph=rules.rulegraph.output.png,
        job_script="workflow/scripts/render_report.py",
    output:
        report(
            REPORT,
            caption="../report/reproduction_report.rst",
            category="Reproduction report",
            labels={"page": "results/report/report.html"},
        ),
    log:
        "results/logs/report.log",
    benchmark:
        "results/benchmarks/report.tsv"
    priority: PRIORITY_REPORT
    conda:
        ENV
    params:
        **job_params(
            "report",
            # the report states the commit it was built from, so a new commit rebuilds it
            commit=git_state(ROOT)["commit"],
            config=config,
            studies=REPORT_STUDIES,
        ),
    shell:
        JOB


rule report_captions:
    """The caption of every figure file in Snakemake's own report, from paper/figures.yaml."""
    input:
        script_inputs("tools.reporting"),
        figures="paper/figures.yaml",
        job_script="workflow/scripts/report_captions.py",
    output:
        list(FIGURE_CAPTIONS),
    log:
        "results/logs/report_captions.log",
    benchmark:
        "results/benchmarks/report_captions.tsv"
    conda:
        ENV
    params:
        **job_params(
            "report_captions",
            captions=FIGURE_CAPTIONS,
        ),
    shell:
        JOB
