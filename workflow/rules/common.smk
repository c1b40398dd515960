# Helpers shared by every stage: src dependency tracking, the environment of jobs, the config
# and study validation (aeroservo.workflow.studies), and the models built from them (a bad value
# fails at start-up, naming its key).
import functools
import os
import re
import sys
from pathlib import Path
from types import SimpleNamespace

ROOT = Path(workflow.basedir)
SRC_PACKAGE = ROOT / "src" / "aeroservo"

# Jobs import aeroservo as installed (README, "Set up and rebuild every figure"); they run their
# adapter script through `shell:` (aeroservo.workflow.job, which says why).
os.environ.update(
    # one BLAS thread per job: the matrices are small and jobs run in parallel (-j2)
    OMP_NUM_THREADS="1",
    OPENBLAS_NUM_THREADS="1",
    MKL_NUM_THREADS="1",
    MPLBACKEND="Agg",
)

from aeroservo.workflow import job as _job  # noqa: E402

JOB = _job.JOB  # the shell command of every rule that runs an adapter script


from aeroservo.pipeline.cases import case_config  # noqa: E402
from aeroservo.pipeline.catalogue import COST_GRID_FIGURES, udes_label  # noqa: E402
from aeroservo.paper.claims import claim_context  # noqa: E402
from aeroservo.tools.costs import build_cpu_estimate  # noqa: E402
from aeroservo.workflow.sources import DATA_FILES, sibling_imports  # noqa: E402
from aeroservo.workflow.adapter import data_path  # noqa: E402 (a table id's file)
from aeroservo.workflow.config_checks import ConfigError, load_yaml  # noqa: E402
from aeroservo.workflow import studies as _studies  # noqa: E402

CONFIG_SCHEMA = ROOT / "workflow" / "schemas" / "config.schema.yaml"
STUDY_SCHEMA = ROOT / "workflow" / "schemas" / "study.schema.yaml"
STUDY_DIR = ROOT / "workflow" / "studies"
PAPER_ROOT = _studies.PAPER_ROOT

# What each product of a study builds, by base model (figure names as in the paper).
PRODUCT_FIGURES = {
    "airfoil": {
        "boundaries": ["fig06"],
        "cost_grid": ["fig05"],
        "pole_zero": ["fig08"],
        "tailoring": ["fig07", "fig09"],
    },
    "aircraft": {
        "schematic": ["fig01"],
        "boundaries": ["fig02"],
        "cost_grid": ["fig03"],
        "pole_zero": ["fig04"],
        "tailoring": ["fig10", "fig11", "fig12", "fig13"],
    },
}


def _checked(function, *args):
    """``function(*args)`` (aeroservo.workflow.studies), its ConfigError a WorkflowError with the
    same message: a bad config or study stops the run before any job, naming the file or key.
    """
    try:
        return function(*args)
    except ConfigError as error:
        raise WorkflowError(str(error)) from None


def check_models(cfg, where):
    """The case a configuration defines (aeroservo.workflow.studies.checked_case)."""
    return _checked(_studies.checked_case, cfg, where)


def study_files():
    """The study files, ``workflow/studies/*.yaml`` and ``*.yml`` (one name, one file)."""
    return _checked(_studies.study_files, STUDY_DIR, ROOT)


def rule_names():
    """The pipeline's rules and ``all``: a study's target rule is named after it, so it must not
    take one of these names (aeroservo.workflow.studies.load_studies)."""
    return {"all"} | {
        m.group(1)
        for smk in (ROOT / "workflow" / "rules").glob("*.smk")
        for m in re.finditer(r"^rule\s+(\w+)\s*:", smk.read_text(), re.M)
    }


# The paper's case and every study's, checked: {root: study} (aeroservo.workflow.studies).
STUDIES = _checked(
    _studies.load_studies,
    config,
    load_yaml(CONFIG_SCHEMA),
    load_yaml(STUDY_SCHEMA),
    STUDY_DIR,
    rule_names(),
    PRODUCT_FIGURES,
    ROOT,
)
# The run's configuration as every job gets it (aeroservo.workflow.job): validated above.
JOB_CONFIG = _job.to_json(config, "the configuration")


def job_params(rule, **params):
    """The ``params:`` of rule ``rule``, which runs its adapter script (workflow/scripts) through
    ``shell: JOB``: ``params`` (values or functions of the wildcards), read by the script as
    ``snakemake.params``, and the job's own (aeroservo.workflow.job.job_params)."""
    return _job.job_params(rule, JOB_CONFIG, **params)


# Every alternative of every assumption, checked: the sweep (aeroservo.workflow.studies).
ASSUMPTION_VARIANTS = _checked(_studies.assumption_variants, config)


def variant_files(wildcards=None):
    return _studies.variant_files(ASSUMPTION_VARIANTS)


def variant_params():
    """What every variant job reads (aeroservo.workflow.studies.variant_params)."""
    return _studies.variant_params(config, ASSUMPTION_VARIANTS)


def variant_share(part, jobs):
    """The output files of assumption-variant job ``part`` (1-based) of ``jobs`` (assumptions.smk)."""
    return _studies.variant_share(ASSUMPTION_VARIANTS, part, jobs)


def variant_jobs():
    """How many jobs the variants are dealt out to: one per core of the run (`workflow.cores`, e.g.
    `-j2`), at most one per variant; one per variant when no core count is given (a cluster's
    --executor). Exported, so that a cluster job's own Snakemake defines the same rules.
    """
    try:
        cores = workflow.cores
    except WorkflowError:
        cores = len(ASSUMPTION_VARIANTS)
    os.environ.setdefault(
        "AEROSERVO_VARIANT_JOBS", str(max(1, min(cores, len(ASSUMPTION_VARIANTS))))
    )
    return int(os.environ["AEROSERVO_VARIANT_JOBS"])


ASSUMPTION_VARIANT_JOBS = variant_jobs()


# passed on to a job's own Snakemake on a cluster (Snakemake's envvars directive)
envvars:
    "AEROSERVO_VARIANT_JOBS",


def cfg(*keys):
    """A params function: the value at ``keys`` in the configuration of the output's study."""

    def lookup(wildcards):
        node = STUDIES[wildcards.root]["config"]
        for key in keys:
            node = node[key]
        return node

    return lookup


def case_entry(config, kind, parts=()):
    """What the ``kind`` model's case with ``parts`` reads of ``config`` (aeroservo.pipeline.cases.case_config),
    as a job's ``ModelCase.from_config(**params.case)`` takes it."""
    return {
        "config": case_config(config, kind, parts),
        "kind": kind,
        "parts": list(parts),
    }


def case_params(kind, *parts):
    """A params function: :func:`case_entry` of the output's study. A job gets only what its case
    reads, so a change elsewhere (an aircraft-only assumption, for an airfoil job) does not rerun
    it. ``kind`` may be a function of the wildcards."""

    def lookup(wildcards):
        model = kind(wildcards) if callable(kind) else kind
        return case_entry(STUDIES[wildcards.root]["config"], model, parts)

    return lookup


def study_title(text):
    """A params function: a figure title, ``text`` or ``text(config)`` for the output's study,
    prefixed with the study's name outside the paper's own tree (so a study's figure says what it is).
    """

    def title(wildcards):
        study = STUDIES[wildcards.root]
        made = text(study["config"]) if callable(text) else text
        return made if wildcards.root == PAPER_ROOT else f"{study['name']}: {made}"

    return title


@functools.cache
def _imports(source_name):
    """The file of the module ``source_name`` of aeroservo and the sibling modules it imports.

    A name is dotted below aeroservo: ``physics.stability`` is ``physics/stability.py``, a
    subpackage ``paper.claims`` its ``paper/claims/__init__.py``, a name its ``__init__`` defines
    that file; the imports are named the same way (aeroservo.workflow.sources.sibling_imports).
    Cached: every rule asks for its modules.
    """
    path = SRC_PACKAGE.joinpath(*source_name.split("."))
    if path.is_dir():
        path, package = path / "__init__.py", source_name
    elif path.with_suffix(".py").is_file():
        path, package = path.with_suffix(".py"), source_name.rpartition(".")[0]
    else:  # a name its package's __init__ defines (``from . import freeze_heap``)
        return _imports(source_name.rpartition(".")[0])
    return path, sibling_imports(path.read_text(), package)


def src(*names):
    """The src files that the modules ``names`` use, transitively, with the data files they read
    (aeroservo.workflow.sources.DATA_FILES): declared as rule inputs so that a change to a src
    module reruns exactly the targets whose code imports it. A subpackage's files are its
    ``__init__.py`` and the modules it imports.
    (``aeroservo/__init__.py`` only re-exports names and is deliberately not tracked.)
    """
    seen, todo = set(), list(names)
    while todo:
        name = todo.pop()
        if name not in seen:
            seen.add(name)
            todo.extend(_imports(name)[1])
    files = [_imports(m)[0] for m in seen] + [
        SRC_PACKAGE / data for m in seen for data in DATA_FILES.get(m, ())
    ]
    return sorted(str(f.relative_to(ROOT)) for f in files)


def workflow_modules(*names):
    """The files of the modules ``names`` of aeroservo.workflow (the pipeline's plumbing), with
    the package's ``__init__.py``: rule inputs, as src() gives the science modules'."""
    package = SRC_PACKAGE.relative_to(ROOT) / "workflow"
    return [str(package / f"{name}.py") for name in ("__init__", *names)]


def script_inputs(*names):
    """src modules plus the adapters' shared helper module."""
    return src(*names) + workflow_modules("adapter", "job")


# Cost-grid figures and the model whose grid they show.
COST_GRID_MODEL = COST_GRID_FIGURES


def _cost_grid_chunk_count(wildcards):
    study_config = STUDIES[wildcards.root]["config"]
    return study_config["cost_grid"][COST_GRID_MODEL[wildcards.fig]]["chunks"]


def cost_grid_threads(wildcards):
    """The gathering job's threads: the study's ``control.workers`` when it solves the grid itself
    (one chunk), else one (it only concatenates)."""
    if _cost_grid_chunk_count(wildcards) == 1:
        return STUDIES[wildcards.root]["config"]["control"]["workers"]
    return 1


def cost_grid_chunks(wildcards):
    """The chunk files a cost grid is gathered from (``cost_grid.<model>.chunks`` of its study);
    none for one chunk, which the gathering job solves itself."""
    n = _cost_grid_chunk_count(wildcards)
    if n == 1:
        return []
    return [
        f"{wildcards.root}/chunks/{wildcards.fig}_cost_chunk{i}of{n}.csv"
        for i in range(1, n + 1)
    ]


def closed_loop_udes(root):
    return [udes_label(U) for U in STUDIES[root]["config"]["closed_loop"]["U_des"]]


def figure(name):
    """The PNG and PDF patterns of a figure in any study, e.g. figure("fig02")."""
    return {
        "png": f"{{root}}/figures/{name}.png",
        "pdf": f"{{root}}/figures/{name}.pdf",
    }


def study_figures(root):
    """Every figure file a study's products build (the paper: all of them)."""
    study = STUDIES[root]
    names = sorted(
        {
            fig
            for base in study["base"]
            for product in study["products"]
            for fig in PRODUCT_FIGURES[base].get(product, [])
        }
    )
    files = [f"{root}/figures/{name}.{ext}" for name in names for ext in ("png", "pdf")]
    if "fig06" in names:
        files += [
            f"{root}/figures/fig06_udes{u}.{ext}"
            for u in closed_loop_udes(root)
            for ext in ("png", "pdf")
        ]
    return files


# Snakemake's own report (`snakemake --report report.zip`): every figure PNG is marked with
# report(), captioned by a file rule report_captions writes from paper/figures.yaml.
from aeroservo.tools.reporting import figure_label  # noqa: E402

CAPTION_DIR = "results/report/captions"


def caption_file(root, stem):
    """The caption (reStructuredText) of figure file ``stem`` of study ``root`` in Snakemake's
    report. Fig. 1's rule has a ``{root}`` wildcard and a caption is one fixed file per report()
    flag, so Fig. 1 has one caption for every study (it names the study when rendered).
    """
    if stem == "fig01":
        return f"{CAPTION_DIR}/fig01.rst"
    return f"{CAPTION_DIR}/{STUDIES[root]['name']}/{stem}.rst"


def figure_captions():
    """``{caption file: what it captions}`` for every figure PNG of every study (rule report_captions)."""
    captions = {}
    for root, study in STUDIES.items():
        for path in study_figures(root):
            stem = Path(path).stem
            any_study = stem == "fig01"
            if path.endswith(".png"):
                captions[caption_file(root, stem)] = {
                    "figure": stem.split("_")[0],
                    "stem": stem,
                    "study": "paper" if any_study else study["name"],
                    "root": PAPER_ROOT if any_study else root,
                    "description": None if any_study else study.get("description"),
                    "any_study": any_study,
                }
    return dict(sorted(captions.items()))


FIGURE_CAPTIONS = figure_captions()


def in_report(png, root=None):
    """The figure file ``png`` of study ``root`` marked for Snakemake's report, captioned from
    paper/figures.yaml: one category per figure of the paper (``Fig. 06``: two digits, as the
    report sorts its categories as text), each study's file beside the paper's in it.
    ``root=None`` for a ``{root}`` pattern: the study is the job's.
    """
    stem = Path(png).stem
    label = figure_label(stem)
    if root is None:
        study = lambda wildcards: STUDIES[wildcards.root]["name"]
        labels = lambda wildcards: {"figure": label, "study": study(wildcards)}
    else:
        study = STUDIES[root]["name"]
        labels = {"figure": label, "study": study}
    # a caption's path is relative to the rule file's folder, workflow/rules/
    return report(
        png,
        caption=f"../../{caption_file(root or PAPER_ROOT, stem)}",
        category=f"Fig. {stem[3:5]}",
        subcategory=study,
        labels=labels,
    )


def study_figure_jobs(root, figures_drawn):
    """What the study's figure job draws (``figures_drawn`` is FIGURES_DRAWN of figures.smk):
    ``{figure: {"draw", "data", "params", "png", "pdf"}}`` with the study's paths and values (Fig. 6
    once per design speed), and the copies ``{figure: drawn figure}`` (fig06 is the first speed's).
    """
    wildcards = SimpleNamespace(root=root)
    names = {Path(path).stem for path in study_figures(root)} - {"fig01"}
    drawn = {}
    for pattern, (draw, data, params) in figures_drawn.items():
        for udes in closed_loop_udes(root) if "{udes}" in pattern else [None]:
            name = pattern.format(udes=udes)
            if name not in names:
                continue
            values = {
                key: value(wildcards) if callable(value) else value
                for key, value in params.items()
            }
            drawn[name] = {
                "draw": draw,
                "params": values | ({"udes": udes} if udes else {}),
                "data": {
                    key: data_path(root, stem.format(udes=udes))
                    for key, stem in data.items()
                },
                **{ext: f"{root}/figures/{name}.{ext}" for ext in ("png", "pdf")},
            }
    copies = (
        {"fig06": f"fig06_udes{closed_loop_udes(root)[0]}"} if "fig06" in names else {}
    )
    return drawn, copies


def report_studies():
    """What the report's Studies section shows of each study: its file, folder, description,
    model, products, overrides and figure files (each drawn one; Fig. 6 is a copy of its first
    design speed's, so that one is shown). Called in report.smk, after figures.smk's FIGURES_DRAWN.
    """
    shown = []
    for root, study in STUDIES.items():
        if root == PAPER_ROOT:
            continue
        copies = study_figure_jobs(root, FIGURES_DRAWN)[1]
        shown.append(
            {
                **{key: study[key] for key in ("name", "file", "description")},
                **{key: study[key] for key in ("products", "overrides")},
                "root": root,
                "base": study["base"][0],
                "figures": [
                    path
                    for path in study_figures(root)
                    if path.endswith(".png") and Path(path).stem not in copies
                ],
            }
        )
    return shown


wildcard_constraints:
    root=r"results(/studies/[a-z][a-z0-9_]*)?",


# Every rule names the pinned environment; it is used only with `--sdm conda` (see the README).
ENV = "../envs/aeroservo.yaml"

# Job priorities (workflow/README.md, "Speed"): the paper's figure job, and the long jobs whose
# tables it waits for, first; then the small tables it waits for; then the assumption variants (the
# sweep's chain is shorter); then the report and the tables only it reads, so that it runs beside
# the studies instead of alone at the end; the studies last.
PRIORITY_FIGURE_PATH = 10
PRIORITY_FIGURE_INPUTS = 8
PRIORITY_VARIANTS = 5
PRIORITY_REPORT = 1


def figure_path_priority(root):
    """Priority of a per-study job on the figure path: first in the paper's tree, last in a study's."""
    return PRIORITY_FIGURE_PATH if root == PAPER_ROOT else 0


# The start-up CPU-time estimate (aeroservo.tools.costs; workflow/README.md, "Speed"). Snakemake knows
# a run's targets only after reading the Snakefile, so they are read from its command line.
# Modes that run no job print no estimate.
NO_JOB_MODES = (
    "rulegraph",
    "dag",
    "filegraph",
    "d3dag",
    "lint",
    "unlock",
    "cleanup_metadata",
    "summary",
    "detailed_summary",
    "list_rules",
    "list_target_rules",
    "touch",
)


def command_line():
    """Snakemake's parsed command line, or None when it was not started from its command line
    (through its Python API, say): then the estimate is of the default target."""
    import contextlib
    import io

    if "snakemake" not in Path(sys.argv[0]).parts + (Path(sys.argv[0]).name,):
        return None
    from snakemake.cli import get_argument_parser

    try:
        with contextlib.redirect_stderr(io.StringIO()):
            return get_argument_parser().parse_args(sys.argv[1:])
    except SystemExit:
        return None


SEARCH_TARGETS = {"reconstruction_search", "verify_search"}


def estimate_targets(targets):
    """What the targets build, for the estimate: (the paper's tree, the studies' roots, the
    search). A target that is neither a study, the search nor ``all`` counts as the paper's tree.
    """
    roots = {s["name"]: root for root, s in STUDIES.items() if root != PAPER_ROOT}
    paper, studies, search = False, set(), False
    for target in set(targets) or {"all"}:
        parts = target.split("/")
        if target == "all":
            paper, studies = True, studies | set(roots.values())
        elif target in roots:
            studies.add(roots[target])
        elif parts[:2] == ["results", "studies"] and len(parts) > 2:
            studies.add("/".join(parts[:3]))
        elif target in SEARCH_TARGETS or parts[:2] == ["results", "search"]:
            search = True
        else:
            paper = True
    return paper, sorted(studies & set(roots.values())), search


def report_cpu_estimate(variant_jobs):
    """Print the build's CPU-time estimate and its largest parts when it is above
    ``cost_model.report_above_minutes``; nothing below. Printed to stderr itself, not through
    Snakemake's logger, so that ``--quiet`` keeps it."""
    if not workflow.is_main_process:
        return  # a job's own Snakemake (on a cluster node, say)
    args = command_line()
    if any(getattr(args, mode, None) for mode in NO_JOB_MODES):
        return
    paper, roots, search = estimate_targets(args.targets if args is not None else ())
    text = build_cpu_estimate(
        config,
        [STUDIES[root] for root in roots],
        paper=paper,
        search=search,
        variant_jobs=variant_jobs,
    ).report()
    if text:
        print(text, file=sys.stderr, flush=True)
