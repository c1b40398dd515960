"""The search's answer: the supported set, the default beside the best supported candidate, their
figures, the report's search section, and a missing committed file."""
import copy
import shutil
import subprocess
import sys
from pathlib import Path

import jupytext
import nbformat
import pandas as pd
import pytest
import yaml
from matplotlib.figure import Figure

from aeroservo.paper import answer, search, supported
from aeroservo.pipeline import evaluation
from aeroservo.figures import plots
from aeroservo.pipeline.cases import Case

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
import search_synthetic as synthetic  # noqa: E402

CONFIG = yaml.safe_load((ROOT / "workflow" / "config" / "config.yaml").read_text())
DIMS = search.parse_dimensions(CONFIG, CONFIG["reconstruction_search"]["dimensions"])
NAMES = ["x", "choice"]


def _candidates():
    """A synthetic candidate table: the default and five Sobol points of the first sample, two of the second."""
    rows = [("default", "full", 3.0), ("s0000", "full", 2.5), ("s0001", "full", 1.0), ("s0002", "full", 1.75),
            ("s0003", "full", 1.75), ("s0004", "full", 9.0), ("t0000", "second_seed", 0.1),
            ("t0001", "second_seed", 1.2)]
    return pd.DataFrame([{"candidate": c, "stage": s, "fidelity": "full", "x": 0.1 * i, "choice": f'"c{i % 2}"',
                          "score [-]": score, "n_scored": 4, "n_reproduced": 1, "a: verdict": "not"}
                         for i, (c, s, score) in enumerate(rows)])


# --- the supported set -----------------------------------------------------------------------

def test_the_supported_set_is_the_first_sample_within_the_tolerance_best_first():
    table = supported.supported_set(_candidates(), NAMES, tolerance=1.0, max_rows=24)
    # the second seed's better scores are not in the pool; ties in score ordered by id
    assert list(table["candidate"]) == ["s0001", "s0002", "s0003"]
    assert list(table.columns) == ["candidate", "score [-]", "x", "choice"]
    assert list(table["choice"]) == ['"c0"', '"c1"', '"c0"']  # cells as in the candidate table


def test_the_supported_set_takes_the_default_within_the_tolerance_and_stops_at_max_rows():
    table = supported.supported_set(_candidates(), NAMES, tolerance=2.0, max_rows=24)
    assert list(table["candidate"]) == ["s0001", "s0002", "s0003", "s0000", "default"]
    assert list(supported.supported_set(_candidates(), NAMES, 2.0, max_rows=2)["candidate"]) == ["s0001", "s0002"]
    assert list(supported.supported_set(_candidates(), NAMES, 0.0, max_rows=24)["candidate"]) == ["s0001"]


@pytest.mark.parametrize("edit, needle", [
    (lambda t: t.drop(columns="choice"), r"no column\(s\) \['choice'\]"),
    (lambda t: t[t["stage"] != "full"], "no candidate of stage 'full'"),
])
def test_a_table_without_what_the_supported_set_needs_is_refused(edit, needle):
    with pytest.raises(ValueError, match=needle):
        supported.supported_set(edit(_candidates()), NAMES, 1.0, 24)
    with pytest.raises(ValueError, match="max_rows = 0"):
        supported.supported_set(_candidates(), NAMES, 1.0, 0)


def test_a_supported_set_of_other_dimensions_is_refused_naming_the_file():
    table = supported.supported_set(_candidates(), NAMES, 1.0, 24)
    supported.check_supported(table, NAMES, "s.csv")
    with pytest.raises(ValueError, match=r"s\.csv: .*missing \['y'\], unknown \['choice'\].*reconstruction_search"):
        supported.check_supported(table, ["x", "y"], "s.csv")
    with pytest.raises(ValueError, match="s.csv: no rows"):
        supported.check_supported(table.iloc[:0], NAMES, "s.csv")


def _summary(best="s0001", adopt=0.0, defaults=None):
    rows = [("verdict", "best_candidate", 1.0, best), ("verdict", "adopt", adopt, "")]
    rows += [("best_value", name, float("nan"), f"x (default {value})") for name, value in (defaults or {}).items()]
    return pd.DataFrame(rows, columns=["section", "item", "value", "detail"])


def test_a_supported_set_and_a_summary_of_two_runs_are_refused():
    table = supported.supported_set(_candidates(), NAMES, 1.0, 24)
    supported.check_against_summary(table, _summary("s0001"))
    with pytest.raises(ValueError, match="'s0001' is not the summary's best candidate 's0002'"):
        supported.check_against_summary(table, _summary("s0002"))


def test_the_labels_follow_the_summary_s_verdict():
    table = supported.supported_set(_candidates(), NAMES, 1.0, 24)
    assert supported.compared_ids(table) == ["default", "s0001"]
    assert supported.answer_labels(_summary(adopt=0.0), table) == {"default": "default",
                                                                    "s0001": "best supported (s0001)"}
    adopted = supported.answer_labels(_summary(adopt=1.0), table)
    assert adopted["default"] == "before the search" and adopted["s0001"].startswith("adopted (s0001")
    only = table.assign(candidate=["default", "s0002", "s0003"])
    assert supported.compared_ids(only) == ["default"] and list(supported.answer_labels(_summary(), only)) == ["default"]
    assert supported.DEFAULT_ID == search.DEFAULT_ID


def test_a_summary_without_a_verdict_is_named():
    with pytest.raises(ValueError, match="no row verdict,adopt"):
        supported.adopted(_summary().iloc[:1])


# --- the search's own tables ----------------------------------------------------------------------

@pytest.fixture(scope="module")
def synthetic_search():
    """The configured search, sized down, scored by the synthetic evaluator (as tests/test_search.py)."""
    c = copy.deepcopy(CONFIG)
    s = c["reconstruction_search"]
    s.update(candidates=16, second_seed={"seed": 7, "candidates": 8}, evaluator="search_synthetic:evaluate")
    s["claims"]["unscored"] = ["figD_pending"]
    s["adoption"].update(partitions=16)
    return c, search.run_search(c, synthetic.evaluate)


def test_the_supported_set_of_a_search_is_its_tied_candidates(synthetic_search):
    c, out = synthetic_search
    validation = c["reconstruction_search"]["validation"]
    table = supported.supported_set(out["candidates"], [d.name for d in DIMS], validation["tie_tolerance"], 24)
    first = out["candidates"][out["candidates"]["stage"] == "full"]
    tied = search.tied_candidates(first[["candidate", "score [-]"]], validation["tie_tolerance"])
    assert set(table["candidate"]) == set(tied[:24]) and table["candidate"].iloc[0] == tied[0]
    supported.check_against_summary(table, out["summary"])


def test_the_search_s_default_is_read_back_from_its_summary(synthetic_search):
    c, out = synthetic_search
    row = answer.search_default_row(out["summary"], DIMS)
    default = search.default_candidate(c, DIMS).iloc[0]
    for d in DIMS:
        assert row[d.name] == (pytest.approx(default[d.name], rel=1e-5) if d.numeric else default[d.name]), d.name
    with pytest.raises(ValueError, match="no default for dimension 'lqr_weighting'"):
        answer.search_default_row(out["summary"][out["summary"]["item"] != "lqr_weighting"], DIMS)


def test_the_configurations_compared(synthetic_search):
    c, out = synthetic_search
    table = supported.supported_set(out["candidates"], [d.name for d in DIMS], 1.0, 3)
    kept = answer.answer_configs(CONFIG, DIMS, table, _summary(adopt=0.0))
    assert list(kept) == list(dict.fromkeys(["default", *table["candidate"]]))
    assert kept["default"] == CONFIG  # today's configuration itself, not rebuilt from cells
    best = table.iloc[0]
    x_beta = kept[best["candidate"]]["assumptions"]["x_beta"]["value"]
    assert x_beta == best["x_beta"] and kept[best["candidate"]]["stability"] == CONFIG["stability"]  # no grids
    # adopted: the configuration is the best, and the default is rebuilt from the summary's record
    now = search.candidate_config(CONFIG, DIMS, best, {})
    summary = out["summary"].copy()
    summary.loc[(summary["section"] == "verdict") & (summary["item"] == "adopt"), "value"] = 1.0
    before = answer.answer_configs(now, DIMS, table, summary)
    assert before["default"]["assumptions"]["x_beta"]["value"] == CONFIG["assumptions"]["x_beta"]["value"]
    assert before[best["candidate"]] == now


# --- the answer's tables and figures ----------------------------------------------------------------

@pytest.fixture(scope="module")
def answer_tables():
    """The default and one other candidate (a different move limit) through both runs, on the paper's grids
    but a coarse closed-loop grid."""
    base = copy.deepcopy(CONFIG)
    base["closed_loop"]["a_e"]["num"] = 5
    base["open_loop"]["airfoil"]["a_e"]["num"] = 5
    other = copy.deepcopy(base)
    other["tailoring"]["airfoil"]["settings"]["move_limits"]["a_e"] = 0.04
    other["tailoring"]["aircraft"]["settings"]["move_limits"]["a_e"] = 0.04
    cases = {"default": Case.from_config(base), "s0007": Case.from_config(other)}
    return cases, {**answer.airfoil_answer(cases, ["default", "s0007"]),
                   **answer.aircraft_answer(cases, ["default", "s0007"])}


def test_the_answer_tables_hold_each_candidate_as_its_own_run(answer_tables):
    cases, tables = answer_tables
    assert set(tables) == set(answer.ANSWER_TABLES.values())
    for table in tables.values():
        assert table.columns[0] == "candidate" and list(dict.fromkeys(table["candidate"])) == ["default", "s0007"]
    histories = tables["answer_fig07_histories"]
    mine = histories[histories["candidate"] == "default"].drop(columns="candidate").reset_index(drop=True)
    alone = evaluation.tailoring_history(cases["default"].airfoil)
    kept = ["cycle", "a_e", "U_des", *answer.HISTORY_COLUMNS]
    assert list(mine.columns) == kept  # the drawn columns (the per-speed ones depend on the BLAS kernel)
    pd.testing.assert_frame_equal(mine, alone[kept])
    envelope = tables["answer_fig06_boundaries"]
    assert list(envelope.columns[:3]) == ["candidate", "loop", "a_e [-]"]
    assert envelope.groupby(["candidate", "loop"]).size().to_dict() == {
        ("default", "closed"): 5, ("default", "open"): 5, ("s0007", "closed"): 5, ("s0007", "open"): 5}
    assert set(tables["answer_fig13_root_locus"]["design"].str.split(":").str[0]) == {"initial", "final"}


def _grey_lines(ax):
    return [line for line in ax.get_lines() if line.get_color() == "0.6"]


def test_the_answer_figures_draw_both_and_the_supported_set_in_grey(answer_tables):
    _, tables = answer_tables
    labels = {"default": "default", "s0007": "best supported (s0007)"}
    fig = plots.answer_history_plot(tables["answer_fig10_histories"], ["a_e", "x_bar", "U_des", "Q_theta"], labels)
    visible = [ax for ax in fig.axes if ax.get_visible()]
    assert len(visible) == 6 and not any(_grey_lines(ax) for ax in visible)
    three = pd.concat([tables["answer_fig07_histories"],
                       tables["answer_fig07_histories"].query("candidate == 's0007'").assign(candidate="s0009")])
    fig = plots.answer_history_plot(three, ["a_e", "U_des"], labels, title="t")
    assert all(len(_grey_lines(ax)) == 1 for ax in fig.axes if ax.get_visible())
    envelope = plots.answer_envelope_plot(tables["answer_fig06_boundaries"], labels, U_max=15.0)
    loci = plots.answer_root_locus_plot(tables["answer_fig13_root_locus"], labels, time_scale=50.0)
    assert isinstance(envelope, Figure) and len(envelope.axes) == 2
    assert [ax.get_title().split("\n")[0] for ax in loci.axes[:4]] == ["default", "default", labels["s0007"],
                                                                      labels["s0007"]]


# --- the report's search section ---------------------------------------------------------------------

REPORT = ROOT / "paper" / "report.py"
TEMPLATE = ROOT / "paper" / "report_template" / "index.html.j2"
TINY_SUMMARY = '''section,item,value,detail
verdict,rule,0,"figure_cross_validation: ..."
verdict,best_candidate,30.4671638062533,s0008
verdict,cross_validated_total,37.5817239696199,"12 figures, each scored by the candidate chosen without it"
verdict,default_total,33.1920928396728,the default on the same 35 scored claims
verdict,beats_default_on_fit,1,score 30.47 vs default 33.19 on 35 scored claims
verdict,adopt,0,keep today's default: cross-validated total 37.58 vs default 33.19
leave_one_figure_out,fig02,1.19876918262486,chosen s0008 on the other figures (score 29.27); default scores 1.804
partitions,fraction_adopting,0.1171875,30 of 256 seeded (seed 16) one-per-figure held-out partitions adopt
partitions,most_chosen,0.37890625,s0008 is the best fit in 97 of 256 partitions (7 distinct)
top,s0008: score,30.4671638062533,17 of 35 scored claims reproduced
top,default: score,33.1920928396728,16 of 35 scored claims reproduced
best_value,lqr_weighting,1.09982773580617,(default 50)
best_value,objective_rule,,"""unstable"" (default ""interval"")"
degeneracy_full,lqr_weighting,0,undetermined: tied 1.1 .. 1.1 (1 candidates within 1 of the best score)
second_seed,best_candidate,29.7926711523851,t0001
second_seed,adopt,0,keep today's default: cross-validated total 33.71 vs default 33.19
second_seed,same_reconstruction,0,8 of 24 dimensions of t0001 within the first sample's degeneracy spread
second_seed,lqr_weighting,1,2.75187 in unit 0.000 .. 0.187 (1 .. 2.9)
degeneracy_second_seed,lqr_weighting,0,undetermined: tied 2.752 .. 2.752 (1 candidates within 1 of the best score)
lost_claim,fig07_initial_objective,1.5,not (first objective U = 5); default reproduced (first objective U = 7)
unscored,fig07_stopped_cycle_11,0.904761904761905,fraction of 21 candidates reproducing it; default reproduced
never_reproduced,fig07_second_flutter_mode,1.75,closest s0001 of 21: qualitatively (stability at 7 lost at cycle 1)
'''


def _search_section_notebook(path):
    """paper/report.py cut to its parameters, its helpers and the search section's cells."""
    cells = jupytext.read(REPORT).cells
    start = next(i for i, c in enumerate(cells) if "## Which reconstruction" in c.source)
    end = next(i for i, c in enumerate(cells) if c.cell_type == "markdown" and c.source.startswith("## Assumptions"))
    keep = [c for c in cells[:3] if c.cell_type == "code"] + cells[start:end]
    nbformat.write(nbformat.v4.new_notebook(cells=keep, metadata=jupytext.read(REPORT).metadata),
                   path.with_suffix(".ipynb"))
    return path.with_suffix(".ipynb")


def _render_search_section(tmp_path, summary_text):
    from render_report import render_html

    (tmp_path / "claims.csv").write_text("id,verdict,verdict_changed,no_evidence\nfig07_stopped_cycle_11,reproduced,"
                                         "False,true by construction: the run's max_cycles is 11\n")
    (tmp_path / "verify.csv").write_text("file,column,status,detail,max_abs_diff,max_rel_diff\n")
    summary = tmp_path / "summary.csv"
    if summary_text is not None:
        summary.write_text(summary_text)
    (tmp_path / "supported.csv").write_text("candidate,score [-]\ns0008,30.4671638062533\n")
    png = tmp_path / "answer_fig07.png"
    Figure(figsize=(1, 1)).savefig(png)
    parameters = {"figures_yaml": str(ROOT / "paper" / "figures.yaml"), "claims_csv": str(tmp_path / "claims.csv"),
                  "verify_csv": str(tmp_path / "verify.csv"), "search_summary_csv": str(summary),
                  "supported_csv": str(tmp_path / "supported.csv"), "answer_figures": [str(png)]}
    return render_html(_search_section_notebook(tmp_path / "section"), parameters, TEMPLATE, cwd=ROOT)


def test_the_report_reads_the_new_summary(tmp_path):
    page = _render_search_section(tmp_path, TINY_SUMMARY)
    for text in ("Not adopted", "37.58", "33.19", "s0008", "12% of the random held-out partitions adopt (30 of 256)", "t0001", "same reconstruction: <b>no</b>",
                 "lqr_weighting", "<td>undetermined</td>", "<td>1.1 .. 1.1</td>", "interval", "fig07_initial_objective", "true by construction",
                 "fig07_second_flutter_mode", "1 candidate(s)", "best supported (s0008)", "Fig. 7 for each"):
        assert text in page, text
    assert "answer_fig06.png not built" in page


def test_the_report_names_a_missing_or_old_summary(tmp_path):
    page = _render_search_section(tmp_path, None)
    assert "is not committed yet" in page and "No answer figures" in page
    old = "section,item,value,detail\nverdict,best_candidate,,s0756\nverdict,held_out_at_least_default,0,x\n"
    assert "is not in the format this report reads" in _render_search_section(tmp_path, old)


# --- a missing committed supported set --------------------------------------------------------------

def test_a_missing_supported_set_stops_the_build_naming_it_and_how_to_make_it(tmp_path):
    for name in ("Snakefile", "workflow", "src", "paper", "results/reference", "environment.lock"):
        source, target = ROOT / name, tmp_path / name
        target.parent.mkdir(parents=True, exist_ok=True)
        (shutil.copytree if source.is_dir() else shutil.copy)(source, target)
    (tmp_path / "results" / "reference" / "search" / "supported.csv").unlink()
    done = subprocess.run([sys.executable, "-m", "snakemake", "-n", "-j1", "results/data/answer_fig07_histories.csv"],
                          cwd=tmp_path, capture_output=True, text=True, timeout=300)
    log = done.stdout + done.stderr
    assert done.returncode != 0
    assert "results/reference/search/supported.csv is missing" in log and "reconstruction_search" in log, log[-2000:]
    assert "Traceback" not in log, log[-2000:]
