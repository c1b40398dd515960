# ---
# jupyter:
#   jupytext:
#     formats: py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
#   kernelspec:
#     display_name: Python 3
#     language: python
#     name: python3
# ---

# %% [markdown]
# # aeroservo: reproduction report
#
# A rebuild of T. A. Zeiler and T. A. Weisshaar, *Integrated Aeroservoelastic Tailoring of
# Lifting Surfaces*, Journal of Aircraft 25(1), 1988. For each of the paper's thirteen figures
# this page shows the project's figure, what it shows, what the paper says about it, each of the
# paper's quantitative statements about it with the project's value and a verdict, and where the
# figure comes from (Snakemake rules, `src/aeroservo` functions, data files). Then the evidence
# for the LQR weighting convention, how far each unstated assumption moves the key results, the
# configuration of this build, and at the end the model's equations with the functions that
# compute them, the reconstruction's assumptions and the check of this build's data against the
# committed references. The model is derived in `paper/model.md` in the repository.
#
# Verdicts: **reproduced** (holds within the tolerance stated in `aeroservo.paper.claims`),
# **qualitatively** (the feature is there, its size or place is not), **not** (absent or
# contradicted), **pending** (the pipeline does not produce the data yet). The *explanation*
# column names the assumption that explains a gap.

# %% tags=["parameters"]
# Defaults for running this notebook by hand from the repository root after a build; the rule
# `report` (workflow/rules/report.smk) injects the actual values below this cell.
figures_yaml = "paper/figures.yaml"
claims_csv = "results/claims.csv"
verify_csv = "results/verify/report.csv"
weighting_csv = "results/data/lqr_weighting_study.csv"
sweep_csv = "results/data/assumption_sweep.csv"
sweep_png = "results/figures/assumption_sweep.png"
model_md = "paper/model.md"
exact_flutter_csv = "results/data/fig06_exact_flutter.csv"
rulegraph_png = "results/dag/rulegraph.png"
search_summary_csv = "results/reference/search/summary.csv"  # committed: the search is too heavy for every build
supported_csv = "results/reference/search/supported.csv"  # committed with it (rule search_supported)
answer_figures = [f"results/figures/answer_{fig}.png" for fig in ("fig06", "fig07", "fig10", "fig13")]
figure_files = []
studies = []  # each study of workflow/studies/: name, file, root, description, base, products, overrides, figures
config = {}
provenance = {}

# %%
import base64
import html
import re
from pathlib import Path

import pandas as pd
import yaml
from IPython.display import HTML, display

FIGURES = yaml.safe_load(Path(figures_yaml).read_text())["figures"]
CLAIMS = pd.read_csv(claims_csv, dtype=str, keep_default_na=False)
VERIFY = pd.read_csv(verify_csv, dtype={"file": str, "column": str, "status": str, "detail": str},
                     keep_default_na=False, na_values={"max_abs_diff": [""], "max_rel_diff": [""]})
BUILT = {str(Path(p)) for p in figure_files}
COMMIT = provenance.get("commit", "unknown")
DIRTY = provenance.get("dirty", "unknown")
CLAIM_COLUMNS = ["id", "statement", "paper_value", "project_value", "verdict", "explanation"]


def esc(value) -> str:
    """HTML-escaped text of a cell."""
    return html.escape("" if value is None else str(value))


def table(frame: pd.DataFrame, columns=None, verdict_column=None) -> str:
    """A plain HTML table (escaped cells), verdict cells coloured by class."""
    columns = list(columns or frame.columns)
    head = "".join(f"<th>{esc(c)}</th>" for c in columns)
    rows = []
    for record in frame[columns].to_dict("records"):
        cells = []
        for c in columns:
            css = f' class="verdict-{esc(record[c])}"' if c == verdict_column else ""
            cells.append(f"<td{css}>{esc(record[c])}</td>")
        rows.append("<tr>" + "".join(cells) + "</tr>")
    return f'<table class="report"><thead><tr>{head}</tr></thead><tbody>{"".join(rows)}</tbody></table>'


def image(path: str) -> str:
    """The PNG at ``path`` embedded as base64, with the file's stem as id."""
    data = base64.b64encode(Path(path).read_bytes()).decode("ascii")
    stem = Path(path).stem
    return (f'<div><img class="figure" id="{esc(stem)}" alt="{esc(stem)}" '
            f'src="data:image/png;base64,{data}"/><div class="meta">{esc(path)}</div></div>')


# %%
# the table of contents: filled in from the exported page's headings (workflow/scripts/render_report.py)
from aeroservo.tools.reporting import CONTENTS_PLACEHOLDER

display(HTML(CONTENTS_PLACEHOLDER))

# %% [markdown]
# ## This build

# %%
VERDICT_ORDER = ("reproduced", "qualitatively", "not", "pending")
counts = CLAIMS["verdict"].value_counts()
verdicts = ", ".join(f"{counts.get(v, 0)} {v}" for v in VERDICT_ORDER)
n_fail = int((VERIFY["status"] != "pass").sum())
verify_line = (f"all {len(VERIFY)} checked columns and files within tolerance" if n_fail == 0 and len(VERIFY)
               else f"{n_fail} of {len(VERIFY)} rows not passing (see the end of this page)")
built_figures = [f for f in FIGURES if any(str(Path(p)) in BUILT for p in f["images"])]
changed = CLAIMS[CLAIMS["verdict_changed"].str.lower() == "true"]
unscored = CLAIMS[CLAIMS["no_evidence"] != ""]
rows = [
    ("commit", COMMIT + ("" if DIRTY is False else " (working tree differs from it)" if DIRTY is True
                         else " (dirty flag unknown)")),
    ("environment.lock sha256", provenance.get("lock_sha256", "unknown")),
    ("figures built", f"{len(built_figures)} of {len(FIGURES)}"),
    ("claims", f"{len(CLAIMS)}: {verdicts}"),
    ("claims checked but in no score (they carry no evidence)", ", ".join(unscored["id"]) or "none"),
    ("verification against results/reference", verify_line),
]
if len(changed):
    rows.append(("verdicts differing from paper/claims_recorded.csv", ", ".join(changed["id"])))
display(HTML(table(pd.DataFrame(rows, columns=["item", "value"]))))

# %% [markdown]
# ## Figures

# %%
EXACT_FLUTTER = pd.read_csv(exact_flutter_csv)


def jones_error_paragraph(exact: pd.DataFrame) -> str:
    """Fig. 6: how far the Jones approximation alone moves the open-loop flutter speed."""
    both = exact[exact["status"] == "ok"]
    head = ("<p><b>The rational approximation's own error.</b> The models replace Theodorsen's C(k) by "
            "R. T. Jones' two-lag fit; the dotted curve is the exact-Theodorsen flutter speed (k-method, "
            "flap held) and the lower panel the Jones model's minus it "
            "(<code>results/data/fig06_exact_flutter.csv</code>). ")
    if both.empty:
        return head + "No a_e has flutter in both below the plotted range.</p>"
    worst = both.loc[both["difference [-]"].abs().idxmax()]
    size = abs(worst["difference [-]"])
    return head + (f"Where both flutter ({len(both)} of {len(exact)} a_e values), the largest |difference| is "
                   f"{size:.3f} at a_e = {worst['a_e [-]']:g} ({size / worst['U_flutter_exact [-]']:.1%}): "
                   "a gap to the paper's open-loop curve larger than this is not the approximation's.</p>")


for fig in FIGURES:
    number = int(fig["id"][3:])
    built = [p for p in fig["images"] if str(Path(p)) in BUILT]
    fig_verdicts = CLAIMS.loc[CLAIMS["id"].isin(fig["claims"]), "verdict"].value_counts()
    agreement = ", ".join(f"{fig_verdicts[v]} {v}" for v in VERDICT_ORDER if v in fig_verdicts) or "none stated"
    status = f"{'built' if built else 'not built'}; the paper's statements about it: {agreement}"
    parts = [f'<h3 id="section-{esc(fig["id"])}">Fig. {number}: {esc(fig["title"])}</h3>',
             f'<p class="meta">status: {status}</p>']
    if built:
        parts += [image(p) for p in built]
    else:
        parts.append(f'<p class="missing">Not built: {esc(fig.get("not_built", "no PNG was built"))}.</p>')
    parts.append(f'<p><b>The project\'s figure.</b> {esc(fig["caption"])}</p>')
    parts.append(f'<p><b>What the paper says.</b> {esc(fig["paper"])}</p>')
    if fig["id"] == "fig06":
        parts.append(jones_error_paragraph(EXACT_FLUTTER))
    rows = CLAIMS[CLAIMS["id"].isin(fig["claims"])]
    rows = rows.assign(explanation=[f"Not scored: {why}. {text}" if why else text
                                    for why, text in zip(rows["no_evidence"], rows["explanation"])])
    if len(rows):
        parts.append("<p><b>The paper's statements, checked.</b></p>")
        parts.append(table(rows, CLAIM_COLUMNS, verdict_column="verdict"))
    else:
        parts.append("<p><b>The paper's statements, checked.</b> none (the figure states no result)</p>")
    parts.append(
        f'<p class="meta">rules: {esc(", ".join(fig["rules"]))}; src: {esc(", ".join(fig["src"]))}; '
        f'data: {esc(", ".join(fig["data"]))}; commit {esc(COMMIT)}</p>')
    display(HTML("\n".join(parts)))

# %% [markdown]
# ## Studies
#
# Each parameter study in `workflow/studies/` is the paper's case with some settings changed,
# built by the paper's own rules under `results/studies/<name>/`
# (`workflow/README.md`, "Parameter studies"); a study added there appears here at the next build.
# For each: what it changes from the paper's configuration, and each of its figures (left) beside
# the paper's figure of the same kind (right). Both are shown at half resolution to keep this page
# small: the study's figure links to its file (when the page is opened where it was built,
# `results/report/`), the paper's to its full-size section above.

# %%
import os

from aeroservo.tools.reporting import downscaled_png, override_rows

PAGE_FOLDER = "results/report"  # where this page is written: links to files are relative to it


def thumbnail(path: str, ident: str, href: str, caption: str) -> str:
    """The figure at ``path`` at half resolution, embedded, linking to ``href``, with a caption."""
    data = base64.b64encode(downscaled_png(Path(path).read_bytes())).decode("ascii")
    return (f'<figure><a href="{esc(href)}"><img class="thumbnail" id="{esc(ident)}" alt="{esc(path)}" '
            f'src="data:image/png;base64,{data}"/></a><figcaption class="meta">{caption}</figcaption></figure>')


def baseline_of(stem: str):
    """The paper's figure file of the same kind as a study's ``stem`` (Fig. 6 at the same design
    speed if the paper has one, else its Fig. 6), or None."""
    for candidate in (stem, stem.split("_")[0]):
        path = str(Path("results/figures") / f"{candidate}.png")
        if path in BUILT:
            return path
    return None


def figure_pair(study: dict, path: str) -> str:
    """A study's figure file beside the paper's of the same kind."""
    stem = Path(path).stem
    entry = next(f for f in FIGURES if f["id"] == stem[:5])
    number = int(stem[3:5])
    speed = f" (this file: the law designed at U_des = {stem.partition('_udes')[2]})" if "_udes" in stem else ""
    head = f'<p><b>Fig. {number}: {esc(entry["title"])}</b>{esc(speed)}</p>'
    if not Path(path).exists():
        return head + f'<p class="missing">Not built: {esc(path)}.</p>'
    left = thumbnail(path, f"study-{study['name']}-{stem}", os.path.relpath(path, PAGE_FOLDER),
                     f"study {esc(study['name'])}: <code>{esc(path)}</code>")
    paper = baseline_of(stem)
    right = ('<figure><p class="missing">The paper has no figure of this kind.</p></figure>' if paper is None else
             thumbnail(paper, f"paper-{study['name']}-{stem}", f"#section-{entry['id']}",
                       f"the paper's: <code>{esc(paper)}</code>"
                       + ("" if Path(paper).stem == stem else " (at the paper's first design speed)")
                       + f" (full size in Fig. {number} above)"))
    return head + f'<div class="pair">{left}{right}</div>'


def study_section(study: dict) -> str:
    """One study: its description, its overrides beside the paper's values, its figures beside the paper's."""
    overrides = pd.DataFrame(override_rows(study["overrides"], config), columns=["setting", "study", "paper"])
    parts = [f'<h3 id="study-{esc(study["name"])}">Study {esc(study["name"])}</h3>',
             f"<p>{esc(study['description'])}</p>",
             f'<p class="meta">file <code>{esc(study["file"])}</code>; model: {esc(study["base"])}; products: '
             f'{esc(", ".join(study["products"]))}; built under <code>{esc(study["root"])}/</code></p>',
             "<p><b>What it changes.</b></p>",
             table(overrides.rename(columns={"study": "this study", "paper": "the paper"})) if len(overrides)
             else "<p>Nothing: the paper's configuration.</p>"]
    parts += [figure_pair(study, path) for path in study["figures"]]
    return "\n".join(parts)


display(HTML("\n".join(study_section(study) for study in studies) if studies
             else "<p>No study: none is configured in <code>workflow/studies/</code>, or the notebook was run by "
                  "hand (the rule <code>report</code> passes every study).</p>"))

# %% [markdown]
# ## Evidence for the LQR weighting convention
#
# The paper's statements about Figs. 3, 5 and 6 evaluated with the weights read in time
# ω_h t (`omega_h`) and in seconds (`seconds`), from `results/data/lqr_weighting_study.csv`.

# %%
weighting = pd.read_csv(weighting_csv, dtype=str, keep_default_na=False)
display(HTML(table(weighting)))

# %% [markdown]
# ## How far each unstated assumption moves the key results
#
# Every alternative of every assumption with alternatives, rebuilt one at a time with all else
# at the paper's values (rules `assumption_variants_<k>of<n>`, `results/data/assumption_sweep.csv`). Each
# cell is the change of a key result from this build's baseline; "appears" / "vanishes" marks a
# result (an instability, a crossing) that exists under only one of the two. A row of blanks is a
# conclusion no reconstructed choice moves. Closed-loop "stable U" values are the first instability
# above U = 0 (`stable_up_to`): a law that destabilises the low-speed end scores 0 there even when
# it is stable at its design speed.

# %%
sweep = pd.read_csv(sweep_csv, keep_default_na=False, na_values=[""])
variants = sweep[sweep["assumption"] != "baseline"].copy()
variants["variant"] = variants["assumption"] + " = " + variants["value"].astype(str)


def _change_text(row) -> str:
    if row["appears"] == 1:
        return "appears"
    if row["appears"] == -1:
        return "vanishes"
    change = row["change"]
    return "" if pd.isna(change) or abs(change) < 1e-6 else f"{change:+.3g}"


variants["cell"] = variants.apply(_change_text, axis=1)
metrics = list(dict.fromkeys(sweep["metric"]))
moved = (variants.pivot(index="metric", columns="variant", values="cell")
         .reindex(metrics).reset_index())
baseline = sweep[sweep["assumption"] == "baseline"].set_index("metric")["result"]
moved.insert(1, "baseline", [f"{baseline.get(m, float('nan')):.4g}" for m in moved["metric"]])
robust = [m for m in metrics if (moved.set_index("metric").loc[m].drop("baseline") == "").all()]
display(HTML((image(sweep_png) if Path(sweep_png).exists() else "<p class='missing'>assumption_sweep.png not built</p>")
             + table(moved)
             + f"<p>Unmoved by every alternative: {esc('; '.join(robust) if robust else 'none')}.</p>"))

# %% [markdown]
# ## Configuration of this build

# %%
display(HTML("<details><summary>workflow/config/config.yaml (validated, defaults filled in)</summary><pre>"
             + esc(yaml.safe_dump(config, sort_keys=False)) + "</pre></details>"))


# %% [markdown]
# ## The model: each equation of the paper and the function that computes it
#
# From the table in `paper/model.md` §18; the derivation of each row is in the section named in
# its last column.

# %%
# The page sits at results/report/, so the repository file is two folders up.
MODEL_LINK = '<a href="../../paper/model.md">paper/model.md</a>'


def equation_table(path: str) -> pd.DataFrame:
    """The rows between model.md's equation-table markers, as text cells (backticks dropped)."""
    body = Path(path).read_text().split("<!-- equation-table:start -->", 1)[1]
    body = body.split("<!-- equation-table:end -->", 1)[0]
    rows = [[cell.strip().replace("`", "") for cell in line.strip().strip("|").split("|")]
            for line in body.strip().splitlines() if line.startswith("|")]
    return pd.DataFrame(rows[2:], columns=rows[0])


display(HTML(f"<p>Derivation, units and every reconstructed choice: {MODEL_LINK}.</p>"
             + table(equation_table(model_md))))

# %% [markdown]
# ## Which reconstruction does the paper support?
#
# The paper withholds its matrices and several settings, so every result stands on a
# reconstruction. The reconstruction search (target `reconstruction_search`, configured under
# `reconstruction_search:` in `workflow/config/config.yaml`; `paper/model.md` §20) samples the unstated
# assumptions jointly, scores each candidate by the paper's own statements (sum of capped
# discrepancies, lower is better) and adopts its best candidate only if figure-level
# cross-validation says so: each figure is scored by the candidate chosen on the other figures,
# and that total must beat the default's. A second, independent sample shows whether the same
# reconstruction comes out, and the candidates tied with the best (the supported set) show which
# assumptions the evidence pins down. The search is heavy, so this section reads its committed
# summary and supported set, `results/reference/search/summary.csv` and `supported.csv`.

# %%
def read_summary(path):
    """The search summary, or None (with the reason) when it is missing or of another format."""
    if not Path(path).exists():
        return None, f"{path} is not committed yet: run <code>snakemake -j2 reconstruction_search</code> and commit its summary."
    frame = pd.read_csv(path, keep_default_na=False, na_values={"value": [""]})
    items = set(zip(frame["section"], frame["item"]))
    needed = {("verdict", k) for k in ("best_candidate", "cross_validated_total", "default_total", "adopt")}
    if not needed <= items:
        return None, (f"{path} is not in the format this report reads (no rows {sorted(needed - items)}): "
                      "rerun <code>snakemake -j2 reconstruction_search</code> and commit its summary.")
    return frame, ""


def section(frame, name):
    """The rows of one summary section (item, value, detail)."""
    return frame[frame["section"] == name].drop(columns="section").reset_index(drop=True)


def rows_of(frame, name):
    """``{item: (value, detail)}`` of one summary section."""
    return {r.item: (r.value, r.detail) for r in section(frame, name).itertuples(index=False)}


def yes(value) -> str:
    return "yes" if value == 1 else "no"


def verdict_paragraph(frame, n_supported):
    """A sentence each: the adoption rule's verdict, the partitions, the second seed, the supported set."""
    v, parts, second = rows_of(frame, "verdict"), rows_of(frame, "partitions"), rows_of(frame, "second_seed")
    best, adopt = v["best_candidate"][1], v["adopt"][0] == 1
    fit = v.get("beats_default_on_fit", (float("nan"), ""))
    lines = [f"<b>{'Adopted' if adopt else 'Not adopted'}.</b> Figure-level cross-validation (each figure scored by "
             f"the candidate chosen on the other figures) totals {v['cross_validated_total'][0]:.4g} against the "
             f"default's {v['default_total'][0]:.4g} (lower is better), so "
             + (f"the best candidate, {esc(best)}, is adopted." if adopt else "today's default stays."),
             f"The best candidate on every scored claim is <b>{esc(best)}</b> (score {v['best_candidate'][0]:.4g}); "
             f"it beats the default on the fit: {yes(fit[0])} ({esc(fit[1])})."]
    if "fraction_adopting" in parts:
        counts = re.match(r"(\d+) of (\d+)", parts["fraction_adopting"][1])
        share = f" ({counts[1]} of {counts[2]})" if counts else ""
        lines.append(f"Under the older fixed-partition rule {parts['fraction_adopting'][0]:.0%} of the random "
                     f"held-out partitions adopt{share}; {esc(parts['most_chosen'][1])}.")
    if "best_candidate" in second:
        lines.append(f"The second seed's best is <b>{esc(second['best_candidate'][1])}</b>: adopt "
                     f"{yes(second['adopt'][0])}; the same reconstruction: "
                     f"<b>{yes(second['same_reconstruction'][0])}</b> ({esc(second['same_reconstruction'][1])}).")
    else:
        lines.append("No second seed was run.")
    lines.append(f"The supported set (<code>supported.csv</code>): {n_supported} candidate(s) within the tie tolerance "
                 "of the best score, drawn in grey in the tailoring histories below.")
    return "<p>" + "<br>".join(lines) + "</p>"


DEFAULT_TEXT = re.compile(r"^(?P<mine>.*?)\s*\(default (?P<default>.*)\)\s*$", re.S)


TIED_TEXT = re.compile(r"^(?P<status>\w+): tied (?P<tied>.*?) \(\d+ candidates? within .*\)$", re.S)


def status_of(rows, name):
    """(pinned/free/undetermined, the tied values) of one dimension's degeneracy row."""
    found = TIED_TEXT.match(rows.get(name, (0, ""))[1])
    return (found["status"], found["tied"]) if found else (rows.get(name, (0, ""))[1], "")


def assumptions_table(frame):
    """Per dimension: the best candidate's value beside the default's, pinned or free, the second seed's."""
    rows = []
    first, second_status = rows_of(frame, "degeneracy_full"), rows_of(frame, "degeneracy_second_seed")
    second = rows_of(frame, "second_seed")
    for r in section(frame, "best_value").itertuples(index=False):
        found = DEFAULT_TEXT.match(r.detail)
        mine, default = (found["mine"], found["default"]) if found else ("", r.detail)
        status, tied = status_of(first, r.item)
        rows.append({"dimension": r.item, "best": f"{r.value:.4g}" if pd.notna(r.value) else mine,
                     "default": default, "first sample": status, "tied values": tied,
                     "second seed's best": second.get(r.item, (0, ""))[1],
                     "second sample": status_of(second_status, r.item)[0]})
    return pd.DataFrame(rows)


def figure_table(frame):
    """Leave one figure out: the candidate chosen without each figure, its score there and the default's."""
    rows = []
    for r in section(frame, "leave_one_figure_out").itertuples(index=False):
        chosen = re.match(r"chosen (\S+)", r.detail)
        default = re.search(r"default scores (\S+)", r.detail)
        rows.append({"figure": r.item, "chosen on the other figures": chosen[1] if chosen else r.detail,
                     "its score on the figure [-]": f"{r.value:.4g}", "default's [-]": default[1] if default else ""})
    return pd.DataFrame(rows)


def unscored_table(frame):
    """The claims in no score, why (the claims registry's reason) and how many candidates reproduce each."""
    why = dict(zip(CLAIMS["id"], CLAIMS["no_evidence"])) if "no_evidence" in CLAIMS else {}
    return pd.DataFrame([{"claim": r.item, "why it is in no score": why.get(r.item) or "listed in "
                          "reconstruction_search.claims.unscored", "candidates reproducing it": f"{r.value:.0%}",
                          "detail": r.detail} for r in section(frame, "unscored").itertuples(index=False)])


def small_table(frame, name, value_name, empty="none"):
    rows = section(frame, name)
    if rows.empty:
        return f"<p>{esc(empty)}</p>"
    rows = rows.assign(value=[f"{x:.4g}" for x in rows["value"]]).rename(columns={"value": value_name})
    return table(rows)


SEARCH, search_problem = read_summary(search_summary_csv)
SUPPORTED = pd.read_csv(supported_csv, dtype={"candidate": str}) if Path(supported_csv).exists() else None
if SEARCH is None:
    display(HTML(f"<p class='missing'>{search_problem}</p>"))
else:
    top = section(SEARCH, "top").assign(item=lambda t: t["item"].str.replace(": score", "", regex=False))
    display(HTML(
        verdict_paragraph(SEARCH, "no" if SUPPORTED is None else len(SUPPORTED))
        + "<h4>Scores of the best candidates and the default</h4>"
        + table(top.assign(value=[f"{x:.4g}" for x in top["value"]]).rename(
            columns={"item": "candidate", "value": "score [-]", "detail": "claims"}))
        + "<h4>The best candidate's assumptions, beside the default's; which ones the evidence pins</h4>"
          "<p>A dimension is <i>pinned</i> when the candidates tied with the best (within the tie tolerance) "
          "share its value, <i>free</i> when they spread over its range, <i>undetermined</i> when fewer than two "
          "tie; the second seed's best is in or outside the first sample's window.</p>"
        + table(assumptions_table(SEARCH))
        + "<h4>Claims the best candidate loses to the default</h4>"
        + small_table(SEARCH, "lost_claim", "discrepancy [-]")
        + "<h4>Leave one figure out</h4><p>For each figure, the best candidate on the other figures' claims, "
          "scored on the left-out figure, beside the default's score on it.</p>"
        + table(figure_table(SEARCH))
        + "<h4>Claims in no score</h4>" + table(unscored_table(SEARCH))
        + "<h4>Claims no candidate reproduces</h4>"
        + small_table(SEARCH, "never_reproduced", "least discrepancy [-]")))

# %% [markdown]
# ### The default beside the best supported reconstruction
#
# The search scores on coarse grids; here the default and the best supported candidate are rebuilt
# on the paper's own grids (rules `answer_airfoil`, `answer_aircraft`, `answer_figures`, from the
# committed `supported.csv`; data `results/data/answer_*.csv`), and every supported candidate's
# tailoring runs with them.

# %%
ANSWER_SENTENCES = {
    "answer_fig06": "Fig. 6 for each: the airfoil's open-loop (solid) and closed-loop (dashed) flutter (blue) and "
                    "divergence (red) speeds against the shear-centre position, the law designed at the first "
                    "configured design speed; where a dashed curve lies above its solid one the control extends "
                    "the envelope.",
    "answer_fig07": "Fig. 7 for each: the airfoil's tailoring run cycle by cycle (design parameters, objective speed, "
                    "the speed it is stable up to); the thin grey lines are the other supported candidates, whose "
                    "spread is how much the paper's statements leave the run open.",
    "answer_fig10": "Fig. 10 for each: the aircraft's tailoring run cycle by cycle, the other supported candidates "
                    "in grey beneath the two.",
    "answer_fig13": "Fig. 13 for each (rows): the aircraft's closed-loop eigenvalues as the airspeed rises "
                    "(colour), for the run's initial and final designs (columns); a branch crossing into the right "
                    "half plane is an instability.",
}
if SEARCH is not None and SUPPORTED is not None:
    from aeroservo.paper.supported import answer_labels

    labels = answer_labels(SEARCH, SUPPORTED)
    parts = [f"<p>Compared: {esc(' and '.join(labels.values()))}.</p>"]
    for stem, sentence in ANSWER_SENTENCES.items():
        png = next((p for p in answer_figures if Path(p).stem == stem), None)
        if png is not None and Path(png).exists():
            parts += [image(png), f"<p>{esc(sentence)}</p>"]
        else:
            parts.append(f"<p class='missing'>{esc(stem)}.png not built.</p>")
    display(HTML("\n".join(parts)))
else:
    display(HTML(f"<p class='missing'>No answer figures: {esc(supported_csv)} or the summary is not committed "
                 "(run <code>snakemake -j2 reconstruction_search</code> and commit its summary.csv and "
                 "supported.csv under results/reference/search/).</p>"))

# %% [markdown]
# ## Assumptions
#
# Every choice the paper leaves open is a named entry under `assumptions:` in
# `workflow/config/config.yaml`; these are the values this build used. What each one means and
# why it was chosen: `paper/model.md` §16.

# %%
assumptions = pd.DataFrame([
    {"assumption": name, "value": entry.get("value"), "alternatives": ", ".join(map(str, entry.get("alternatives", []))),
     "source": entry.get("source", ""), "confidence": entry.get("confidence", "")}
    for name, entry in config.get("assumptions", {}).items()
])
display(HTML(table(assumptions) if len(assumptions) else "<p>no assumptions in the configuration</p>"))

# %% [markdown]
# ## Verification of this build against the committed references
#
# Each data CSV under `results/data/` compared column by column with its copy under
# `results/reference/data/`, within `results/reference/tolerances.csv`
# (`snakemake -j2 verify` fails on any row that does not pass).

# %%
summary = VERIFY.groupby("status").size().rename("rows").reset_index()
display(HTML(table(summary)))
failing = VERIFY[VERIFY["status"] != "pass"]
if len(failing):
    display(HTML("<p class='missing'>Rows not passing:</p>"
                 + table(failing, ["file", "column", "status", "max_abs_diff", "max_rel_diff", "rtol", "atol", "detail"])))
else:
    display(HTML(f"<p>Every one of the {len(VERIFY)} rows passes "
                 f"({VERIFY['file'].nunique()} files).</p>"))


# %% [markdown]
# ## How the pipeline is built
#
# The rules of the Snakemake pipeline and which rule's output each one reads, from
# `snakemake --rulegraph` (rule `rulegraph`, edge list `results/dag/rulegraph.csv`), drawn in layers
# from the rules that need no other output (left) to this report (right). A rule stands for all
# its jobs (every study, every design speed, every chunk).

# %%
display(HTML(image(rulegraph_png) if Path(rulegraph_png).exists() else "<p class='missing'>rulegraph.png not built</p>"))
