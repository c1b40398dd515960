"""The reconstruction search: its space, its engine (with a synthetic evaluator) and its target."""
import copy
import io
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from aeroservo.paper import search
from aeroservo.paper.supported import supported_set

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
import search_synthetic as synthetic  # noqa: E402

CONFIG = yaml.safe_load((ROOT / "workflow" / "config" / "config.yaml").read_text())


def _small(config=CONFIG, candidates=16, second=8, per_chunk=64, partitions=64):
    """The configured search, sized down, scored by the synthetic evaluator."""
    c = copy.deepcopy(config)
    s = c["reconstruction_search"]
    s.update(candidates=candidates, second_seed={"seed": 7, "candidates": second}, candidates_per_chunk=per_chunk,
             evaluator="search_synthetic:evaluate")
    s["claims"]["unscored"] = ["figD_pending"]  # carries no evidence: pending for every candidate
    s["adoption"].update(partitions=partitions)
    return c


def _csv(frame):
    return frame.to_csv(index=False, float_format="%.15g")


# --- the space -----------------------------------------------------------------------------

@pytest.mark.parametrize("spec, needle", [
    ({"key": "assumptions.body_mas_ratio.value", "range": [0.1, 1.0]}, "body_mas_ratio"),
    ({"key": "assumptions.x_beta.value", "range": [0.05, -0.05]}, "lo < hi"),
    ({"key": "assumptions.x_beta.value", "range": [0.0, 0.05], "scale": "log"}, "lo > 0"),
    ({"key": "assumptions.time_unit.value", "choices": []}, "empty choices"),
    ({"key": "assumptions.time_unit.value", "choices": ["seconds"], "range": [0, 1]}, "exactly one"),
])
def test_bad_dimension_rejected_naming_it(spec, needle):
    with pytest.raises(ValueError) as error:
        search.parse_dimensions(CONFIG, {"my_dimension": {**spec, "source": "test"}})
    assert "my_dimension" in str(error.value) and needle in str(error.value)


def test_every_configured_dimension_parses_and_round_trips():
    dims = search.validate_search(CONFIG, search.evaluator_claim_ids(search.claims_evaluator))
    assert len(dims) >= 15 and all(d.source for d in dims)
    for d in dims:
        for u in (0.0, 0.3, 0.999):
            value = d.value(u)
            if d.numeric:
                assert d.unit(value) == pytest.approx(u)
            else:
                assert d.value(d.unit(value)) == value


@pytest.mark.parametrize("ids", [["fig99_nothing"], ["fig07_stopped_cycle_11", "fig07_stopped_cycle_11"]])
def test_unscored_claims_must_be_known_and_distinct(ids):
    c = copy.deepcopy(CONFIG)
    c["reconstruction_search"]["claims"]["unscored"] = ids
    with pytest.raises(ValueError, match=r"claims\.unscored.*fig"):
        search.validate_search(c, search.evaluator_claim_ids(search.claims_evaluator))


def test_committed_unscored_claims_are_the_registry_s():
    """The search's list is the claims registered as carrying no evidence (Claim.no_evidence)."""
    from aeroservo.paper import claims

    unscored = CONFIG["reconstruction_search"]["claims"]["unscored"]
    assert len(unscored) == len(set(unscored))
    assert set(unscored) == set(claims.CLAIMS) - set(claims.scored_claims())


@pytest.mark.parametrize("spec, needle", [
    ({"key": "airfoil.mu", "choices": [0.5, 1.0, 2.0], "scale": "log"},
     "my_dimension: scale given with choices; they apply to a numeric `range` only"),
    ({"key": "airfoil.mu", "choices": [0.5, 1.0, 2.0], "aliases": {"one": 1.0}},
     "my_dimension: aliases given with choices"),
    ({"key": "airfoil.mu", "range": [0.5, 2.0], "aliases": {"one": 1.0}},
     "my_dimension.aliases: key 'airfoil.mu' is not an assumption's value"),
])
def test_a_dimension_setting_that_would_be_ignored_is_rejected_naming_it(spec, needle):
    c = _small()
    c["reconstruction_search"]["dimensions"]["my_dimension"] = {**spec, "source": "test"}
    search.parse_dimensions(c, c["reconstruction_search"]["dimensions"])  # taken silently before issue 17
    with pytest.raises(ValueError, match=re.escape(f"reconstruction_search.dimensions.{needle}")):
        search.validate_search(c, synthetic.CLAIM_IDS)


@pytest.mark.parametrize("key, n, needle", [("candidates", 24, "candidates = 24"),
                                            ("candidates", 0, "candidates = 0"),
                                            ("second_seed", 12, "second_seed.candidates = 12")])
def test_sobol_count_must_be_a_power_of_two(key, n, needle):
    c = _small()
    if key == "second_seed":
        c["reconstruction_search"]["second_seed"]["candidates"] = n
    else:
        c["reconstruction_search"][key] = n
    with pytest.raises(ValueError, match=needle):
        search.validate_search(c, synthetic.CLAIM_IDS)


def test_no_second_sample_is_allowed():
    out = search.run_search(_small(second=0), synthetic.evaluate)
    assert set(out["candidates"]["stage"]) == {"full"}
    assert "second_seed" not in set(out["summary"]["section"])


def test_committed_search_is_fixed_before_the_run():
    """Issue 16: >= 1024 Sobol candidates, every one fully scored, the cross-validation rule, >= 200 seeded partitions."""
    s = CONFIG["reconstruction_search"]
    assert s["candidates"] >= 1024 and s["candidates"] & (s["candidates"] - 1) == 0
    assert s["second_seed"]["candidates"] >= 1024 and s["second_seed"]["seed"] != s["seed"]
    assert s["adoption"]["rule"] == "figure_cross_validation" and s["adoption"]["partitions"] >= 200
    assert set(search.STAGE_FIDELITY.values()) == {"full"}, "a stage scores candidates on fewer claims"


# --- the engine ----------------------------------------------------------------------------

def test_same_seed_same_candidates_and_another_seed_differs():
    first = search.run_search(_small(), synthetic.evaluate)
    again = search.run_search(_small(), synthetic.evaluate)
    assert _csv(first["candidates"]) == _csv(again["candidates"])
    assert _csv(first["summary"]) == _csv(again["summary"])
    other = _small()
    other["reconstruction_search"]["seed"] += 1
    assert _csv(search.run_search(other, synthetic.evaluate)["candidates"]) != _csv(first["candidates"])


def test_every_candidate_of_both_samples_gets_every_claim():
    out = search.run_search(_small(), synthetic.evaluate)["candidates"]
    assert list(out["stage"].value_counts().sort_index().items()) == [("full", 17), ("second_seed", 8)]
    assert set(out["fidelity"]) == {"full"}
    for claim in synthetic.CLAIM_IDS:
        assert f"{claim}: verdict" in out and f"{claim}: discrepancy [-]" in out
        assert out[f"{claim}: verdict"].notna().all(), f"{claim} left undecided for some candidate"
    assert out["candidate"].is_unique, "the two samples' ids collide"
    assert (out.loc[out["candidate"] == "default", "body_mass_ratio"] == 1.0).all()
    assert (out["n_scored"] == len(synthetic.CLAIM_IDS) - 1).all()


def test_score_sums_capped_discrepancies_and_counts_pending_as_the_cap():
    long = pd.DataFrame({"candidate": ["a"] * 3, "id": ["x", "y", "z"], "figure": ["f"] * 3,
                         "verdict": ["not", "reproduced", "pending"], "discrepancy": [7.0, 0.0, np.nan],
                         "project_value": ["", "", ""]})
    scores = search.score_candidates(long, ["x", "y", "z"], cap=2.0)
    assert scores.loc[0, "score [-]"] == 4.0 and scores.loc[0, "n_reproduced"] == 1
    assert search.score_candidates(long, ["x", "y"], cap=2.0).loc[0, "score [-]"] == 2.0


def test_unscored_claims_count_in_no_score_and_stay_in_the_summary():
    scored = _small()
    scored["reconstruction_search"]["claims"]["unscored"] = ["figD_pending", "figA_mass"]
    out = search.run_search(scored, synthetic.evaluate)
    base = search.run_search(_small(), synthetic.evaluate)
    candidates = out["candidates"].set_index("candidate")
    mass = base["candidates"].set_index("candidate")["figA_mass: discrepancy [-]"].clip(upper=2.0)
    expected = base["candidates"].set_index("candidate")["score [-]"] - mass
    np.testing.assert_allclose(candidates["score [-]"], expected.loc[candidates.index], rtol=1e-12)
    summary = out["summary"]
    assert set(summary.loc[summary["section"] == "unscored", "item"]) == {"figD_pending", "figA_mass"}
    assert "figD_pending" not in set(summary.loc[summary["section"] == "never_reproduced", "item"])
    lofo = summary[summary["section"] == "leave_one_figure_out"]
    assert len(lofo) == 4


def test_chunking_does_not_change_rows():
    c = _small()
    dims = search.validate_search(c, synthetic.CLAIM_IDS)
    values = search.stage_candidates("full", c, dims)
    grids = c["reconstruction_search"]["grids"]
    whole = search.evaluate_candidates(c, dims, values, "full", synthetic.evaluate, grids)
    parts = [search.evaluate_candidates(c, dims, values.iloc[search.chunk_rows(len(values), i, 3)], "full",
                                        synthetic.evaluate, grids) for i in (1, 2, 3)]
    assert _csv(pd.concat(parts, ignore_index=True)) == _csv(whole)


# --- the workflow target -------------------------------------------------------------------

def _project(tmp_path, edit=None, **sizes):
    for name in ("Snakefile", "workflow", "src", "paper", "results/reference", "environment.lock",
                 "tests/search_synthetic.py"):
        src, dst = ROOT / name, tmp_path / name
        dst.parent.mkdir(parents=True, exist_ok=True)
        (shutil.copytree if src.is_dir() else shutil.copy)(src, dst)
    path = tmp_path / "workflow" / "config" / "config.yaml"
    config = _small(yaml.safe_load(path.read_text()), **sizes)
    if edit:
        edit(config)
    path.write_text(yaml.safe_dump(config, sort_keys=False))  # dimension order = column order
    return tmp_path


def _snakemake(project, *args):
    env = dict(os.environ, PYTHONPATH=str(project / "tests"))
    return subprocess.run([sys.executable, "-m", "snakemake", "-j2", *args], cwd=project, env=env,
                          capture_output=True, text=True)


def _planned(project, target):
    out = _snakemake(project, target, "-n", "--quiet", "rules").stdout
    counts = {}
    for line in out.splitlines():
        parts = line.split()
        if len(parts) == 2 and parts[1].isdigit() and parts[0] not in ("total", "job"):
            counts[parts[0]] = int(parts[1])
    return counts


@pytest.mark.slow
def test_workflow_search_resumable_and_identical_for_any_chunking(tmp_path):
    two = _project(tmp_path / "two", per_chunk=9)    # 17 candidates (default + 16) in 2 chunks, 8 in 1
    done = _snakemake(two, "reconstruction_search")
    assert done.returncode == 0, done.stderr[-3000:]
    assert sorted(p.name for p in (two / "results/search/chunks").glob("*.csv")) == [
        "full_1of2.csv", "full_2of2.csv", "second_seed_1of1.csv"]
    one = _project(tmp_path / "one", per_chunk=64)
    assert _snakemake(one, "reconstruction_search").returncode == 0
    for name in ("candidates.csv", "summary.csv", "supported.csv"):
        assert (one / "results/search" / name).read_bytes() == (two / "results/search" / name).read_bytes()
    # the workflow computes what the engine computes in one process
    # (the same numbers; the jobs' CSVs round each discrepancy to 15 digits before the scores sum them)
    in_process = search.run_search(_small(per_chunk=9), synthetic.evaluate)["candidates"]
    rebuilt = pd.read_csv(two / "results/search/candidates.csv")
    pd.testing.assert_frame_equal(rebuilt, pd.read_csv(io.StringIO(_csv(in_process))), check_exact=False, rtol=1e-13)
    # the supported set: the tied candidates of the first sample, best first, cells as in candidates.csv
    validation = _small()["reconstruction_search"]["validation"]
    dims = [d.name for d in search.validate_search(_small(), synthetic.CLAIM_IDS)]
    expected = supported_set(rebuilt, dims, validation["tie_tolerance"], validation["supported_max"])
    pd.testing.assert_frame_equal(pd.read_csv(two / "results/search/supported.csv"), expected)
    # a run killed while chunk 2 of the first sample ran: chunk 1 and the candidates survive, nothing after
    results = two / "results" / "search"
    kept = {results / "full_candidates.csv", results / "chunks" / "full_1of2.csv"}
    for path in results.rglob("*.csv"):
        if path not in kept:
            path.unlink()
    stamp = (results / "chunks" / "full_1of2.csv").stat().st_mtime_ns
    planned = _planned(two, "results/search/full.csv")
    assert planned == {"search_chunk": 1, "search_gather": 1}, planned
    assert _snakemake(two, "reconstruction_search").returncode == 0
    assert (results / "chunks" / "full_1of2.csv").stat().st_mtime_ns == stamp, "a finished chunk was recomputed"
    assert (results / "candidates.csv").read_bytes() == (one / "results/search/candidates.csv").read_bytes()


@pytest.mark.parametrize("edit, needle", [
    (lambda c: c["reconstruction_search"]["dimensions"].update(
        bad_range={"key": "assumptions.x_beta.value", "range": [0.1, 0.1], "source": "t"}), "bad_range"),
    (lambda c: c["reconstruction_search"]["dimensions"].update(
        unknown_key={"key": "assumptions.nothing.value", "range": [0, 1], "source": "t"}), "unknown_key"),
    (lambda c: c["reconstruction_search"]["dimensions"].update(
        invalid_value={"key": "airfoil.mu", "range": [-10.0, 40.0], "source": "t"}),
     "invalid_value"),
])
def test_workflow_rejects_a_bad_dimension_before_any_job(tmp_path, edit, needle):
    project = _project(tmp_path, edit=edit)
    result = _snakemake(project, "-n", "reconstruction_search")
    assert result.returncode != 0
    assert needle in result.stdout + result.stderr
    assert not (project / "results" / "search").exists()


# --- validation tables ---------------------------------------------------------------------

def _long(rows):
    return pd.DataFrame(rows, columns=["candidate", "id", "figure", "verdict", "discrepancy", "project_value"])


def test_lost_claims_and_leave_one_figure_out_by_hand():
    long = _long([
        ("default", "a1", "A", "reproduced", 0.0, "1"), ("default", "b1", "B", "not", 2.0, "9"),
        ("cand", "a1", "A", "qualitatively", 1.5, "2"), ("cand", "b1", "B", "reproduced", 0.0, "3"),
    ])
    lost = search.lost_claims(long, "cand", cap=2.0)
    assert list(lost["id"]) == ["a1"] and lost.loc[0, "default_verdict"] == "reproduced"
    lofo = search.leave_one_figure_out(long, cap=2.0).set_index("figure")
    # leaving A out, the best on B is cand, which scores 1.5 on A (the default 0)
    assert lofo.at["A", "chosen"] == "cand" and lofo.at["A", "left_out_score [-]"] == 1.5
    assert lofo.at["B", "chosen"] == "default" and lofo.at["B", "left_out_score [-]"] == 2.0
    never = search.never_reproduced(long)
    assert never.empty


def test_degeneracy_pins_what_the_ties_share():
    dims = search.parse_dimensions(CONFIG, {k: CONFIG["reconstruction_search"]["dimensions"][k]
                                            for k in ("x_beta", "stability_index_time")})
    values = pd.DataFrame({"candidate": ["p", "q", "r"], "x_beta": [0.01, 0.011, -0.04],
                           "stability_index_time": ['"seconds"', '"omega_h"', '"seconds"']})
    scores = pd.DataFrame({"candidate": ["p", "q", "r"], "score [-]": [1.0, 1.1, 5.0]})
    table = search.degeneracy(dims, values, scores, tolerance=0.25, pinned_spread=0.34).set_index("dimension")
    assert table.at["x_beta", "status"] == "pinned" and table.at["x_beta", "spread [-]"] == pytest.approx(0.01)
    assert table.at["x_beta", "tied"] == "0.01 .. 0.011"
    assert table.at["stability_index_time", "status"] == "free"
    assert table.at["stability_index_time", "tied"] == '"seconds" | "omega_h"'
    assert (table["n_tied"] == 2).all()
    # the second sample's best agrees within the window (the tied range widened to 0.34 of x_beta's)
    tied = values.set_index("candidate").loc[["p", "q"]]
    near = {"x_beta": 0.02, "stability_index_time": '"omega_h"'}
    far = {"x_beta": -0.04, "stability_index_time": '"seconds"'}
    assert search.same_reconstruction(dims, tied, near, 0.34)["agrees"].all()
    assert list(search.same_reconstruction(dims, tied, far, 0.34)["agrees"]) == [False, True]


def _cv_long():
    """Two figures with two claims each; candidate a wins both figures' claims, b fits A by luck."""
    rows = []
    table = {"default": [1.0, 1.0, 1.0, 1.0], "a": [0.5, 0.5, 0.5, 0.5], "b": [0.0, 0.0, 2.0, 2.0]}
    for cand, disc in table.items():
        for (cid, fig), d in zip((("a1", "A"), ("a2", "A"), ("b1", "B"), ("b2", "B")), disc):
            rows.append((cand, cid, fig, "reproduced" if d <= 0.5 else "qualitatively", d, ""))
    return _long(rows)


def test_cross_validation_by_hand():
    lofo = search.leave_one_figure_out(_cv_long(), cap=2.0).set_index("figure")
    # leaving A out, a is best on B (1.0) and scores 1.0 on A; leaving B out, b is best on A (0) and scores 4 on B
    assert lofo.at["A", "chosen"] == "a" and lofo.at["A", "left_out_score [-]"] == 1.0
    assert lofo.at["B", "chosen"] == "b" and lofo.at["B", "left_out_score [-]"] == 4.0
    rule = search.cross_validated_adoption(lofo, margin=0.0)
    assert rule == {"procedure_total": 5.0, "default_total": 4.0, "adopt": False}
    # a is the best on every claim (2.0 vs 4.0), yet the procedure does not beat the default
    scores = search.score_candidates(_cv_long(), ["a1", "a2", "b1", "b2"], 2.0)
    assert search.ranked(scores)["candidate"].iloc[0] == "a"
    # figure A's row alone: 1.0 against the default's 2.0 adopts, unless the margin is 1.0 or more
    assert search.cross_validated_adoption(lofo.loc[["A"]], 0.0)["adopt"] is True
    assert search.cross_validated_adoption(lofo.loc[["A"]], 1.0)["adopt"] is False


def test_random_partitions_by_hand():
    table = search.random_partitions(_cv_long(), ["a1", "a2", "b1", "b2"], 2.0, 200, seed=3)
    # every partition holds out one claim per figure: the fit is 2 claims; b fits (1 claim of A, 1 of B) at 2.0,
    # a at 1.0, the default at 2.0: a is the best and beats the default on the held-out pair (1.0 vs 2.0)
    assert len(table) == 200 and table["adopt"].all() and set(table["best"]) == {"a"}
    assert set(table["held_out"].str.split().map(len)) == {2}
    assert table["held_out"].nunique() == 4, "the partitions do not vary"
    again = search.random_partitions(_cv_long(), ["a1", "a2", "b1", "b2"], 2.0, 200, seed=3)
    pd.testing.assert_frame_equal(table, again)


def test_search_plots_draw_the_synthetic_search():
    from matplotlib.figure import Figure

    from aeroservo.figures.search_plots import (search_claims_plot, search_never_reproduced_plot,
                                        search_score_by_dimension_plot)
    c = _small()
    out = search.run_search(c, synthetic.evaluate)
    dims = search.parse_dimensions(c, c["reconstruction_search"]["dimensions"])
    candidates = pd.read_csv(io.StringIO(_csv(out["candidates"])), dtype={d.name: str for d in dims if not d.numeric})
    shown = list(candidates.loc[candidates["stage"] == "full", "candidate"].head(3))
    for fig in (search_claims_plot(candidates, shown), search_score_by_dimension_plot(candidates, dims),
                search_never_reproduced_plot(out["summary"])):
        assert isinstance(fig, Figure) and fig.axes
