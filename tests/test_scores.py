"""The claims as a score (aeroservo.paper.claims.score_claims, claims_at, discrepancy) on the references."""
from __future__ import annotations

import dataclasses
import math
import re
from collections.abc import Mapping
from pathlib import Path

import pandas as pd
import yaml
import pytest

from aeroservo.workflow import adapter
from aeroservo.pipeline.cases import Case
from aeroservo.paper import claims
from aeroservo.pipeline.evaluation import FINAL_DESIGN_TABLES, HISTORY_TABLES
from aeroservo.design.ridges import ridge_speed

ROOT = Path(__file__).resolve().parents[1]
REFERENCE = ROOT / "results" / "reference"
CONTEXT = claims.claim_context(Case.from_config(yaml.safe_load((ROOT / "workflow" / "config" / "config.yaml").read_text())))
RECORDED = pd.read_csv(ROOT / "paper" / "claims_recorded.csv", dtype=str, keep_default_na=False)


@pytest.fixture(scope="module")
def reference():
    return {name: pd.read_csv(adapter.data_path(REFERENCE, name), float_precision="round_trip")
            for name in claims.source_tables()}


@pytest.fixture(scope="module")
def scores(reference):
    return claims.score_claims(reference, CONTEXT)


def test_score_gives_the_verdicts_and_values_of_evaluate_claims(reference, scores):
    table = pd.read_csv(ROOT / "paper" / "claims.csv", dtype=str, keep_default_na=False)
    evaluated = claims.evaluate_claims(table, reference, CONTEXT, RECORDED).set_index("id")
    got = scores.set_index("id").reindex(evaluated.index)
    assert set(scores["id"]) == set(evaluated.index)
    pd.testing.assert_series_equal(got["verdict"], evaluated["verdict"])
    pd.testing.assert_series_equal(got["project_value"], evaluated["project_value"])
    assert list(scores.columns) == list(claims.SCORE_COLUMNS)


def test_discrepancy_is_zero_exactly_when_reproduced(scores):
    d = scores["discrepancy [-]"]
    assert ((d == 0) == (scores["verdict"] == "reproduced")).all()
    assert (d[scores["verdict"] != "reproduced"] >= 1).all() and (d <= claims.ABSENT).all()


def test_missing_table_is_pending_with_nan(reference):
    data = {k: v for k, v in reference.items() if k != HISTORY_TABLES["airfoil"]}
    s = claims.score_claims(data, CONTEXT, ["fig07_final_a_e", "fig03_peak_elastic"]).set_index("id")
    assert s.loc["fig07_final_a_e", "verdict"] == "pending"
    assert math.isnan(s.loc["fig07_final_a_e", "discrepancy [-]"])
    assert s.loc["fig03_peak_elastic", "discrepancy [-]"] == 0


def _with_last(history: pd.DataFrame, column: str, value: float) -> pd.DataFrame:
    out = history.copy()
    out.loc[out["cycle"].idxmax(), column] = value
    return out


@pytest.mark.parametrize("claim_id, column, paper, tolerance", [
    ("fig07_final_a_e", "a_e", -0.189, 0.02),
    ("fig07_final_udes", "U_des", 6.0, 0.1),
])
def test_discrepancy_grows_with_a_synthetic_shift(reference, claim_id, column, paper, tolerance):
    name = HISTORY_TABLES["airfoil"]
    values = []
    for shift in (0.5, 1.5, 3.0, 10.0):
        data = {name: _with_last(reference[name], column, paper + shift * tolerance)}
        if column == "U_des":  # the claim is about the change from the initial value (6.0)
            data[name].loc[data[name]["cycle"].idxmin(), column] = paper
        result = claims.check_claim(claim_id, data, CONTEXT)
        values.append(result.discrepancy)
    assert values[0] == 0
    assert 1 <= values[1] < values[2] < values[3] < claims.ABSENT


def test_cycle_claim_discrepancy_counts_cycles(reference):
    name = HISTORY_TABLES["airfoil"]
    h = reference[name]

    def first_above_8_at(cycle):
        frame = h.copy()
        frame["objective_U [-]"] = [7.0 if c < cycle else 9.0 for c in frame["cycle"]]
        return claims.check_claim("fig07_stable_7_8_by_cycle_7", {name: frame}, CONTEXT).discrepancy

    assert first_above_8_at(7) == 0
    assert 1 <= first_above_8_at(8) < first_above_8_at(10) < claims.ABSENT
    assert first_above_8_at(6) == first_above_8_at(8)


def test_discrepancy_rules():
    assert claims.discrepancy("reproduced", 5.0) == 0
    assert math.isnan(claims.discrepancy("pending"))
    assert claims.discrepancy("qualitatively") == claims.QUALITATIVE_MISS
    assert claims.discrepancy("not") == claims.ABSENT == claims.discrepancy("not", math.inf)
    assert claims.discrepancy("not", 0.5) == 1.0  # a miss inside the tolerance is at the edge
    with pytest.raises(ValueError, match="discrepancy"):
        claims.ClaimCheck("x", "not", "e", 0.0)
    with pytest.raises(ValueError, match="discrepancy"):
        claims.ClaimCheck("x", "reproduced", "e", 1.0)


def test_screen_claims_need_no_tailoring_cycles(reference):
    screen, full = claims.claims_at("screen"), claims.claims_at("full")
    assert set(screen) < set(full) and full == tuple(claims.CLAIMS)
    assert {"fig07_initial_objective", "fig10_initial_objective", "fig13_initial_divergence_4_5"} <= set(screen)
    assert "fig07_final_a_e" not in screen and "fig12_zeros_separated" not in screen
    for claim_id in screen:
        assert not set(claims.CLAIMS[claim_id].sources) & set(FINAL_DESIGN_TABLES)
    with pytest.raises(ValueError, match="fidelity"):
        claims.claims_at("medium")


def test_initial_cycle_claims_read_cycle_zero_only(reference):
    """A declared initial-cycle check gives the same result on cycle 0 alone."""
    truncated = {name: frame[frame["cycle"] == 0] if name in HISTORY_TABLES.values() else frame
                 for name, frame in reference.items()}
    declared = [c.id for c in claims.CLAIMS.values() if c.initial_cycle_only]
    assert declared
    for claim_id in declared:
        assert claims.check_claim(claim_id, truncated, CONTEXT) == claims.check_claim(claim_id, reference, CONTEXT)


def test_ridge_is_the_highest_interior_maximum():
    U = [6.5, 7.0, 7.5, 8.0, 8.5, 9.0]
    assert ridge_speed([1, 2, 1, 5, 1, 0], U) == 8.0  # a lower bump comes first
    assert math.isnan(ridge_speed([1, 2, 3, 4, 5, 6], U))


def _cycle0(sigma4, kind4, sigma5, kind5) -> dict:
    row = {"cycle": [0, 1], "sigma_max(U=4) [1/s]": [sigma4, -9.0], "critical_kind(U=4)": [kind4, "real"],
           "sigma_max(U=5) [1/s]": [sigma5, -9.0], "critical_kind(U=5)": [kind5, "real"]}
    return {HISTORY_TABLES["aircraft"]: pd.DataFrame(row)}


@pytest.mark.parametrize("sigma4, kind4, sigma5, kind5, verdict", [
    (2.52, "real", 1.84, "real", "reproduced"),      # issue 16's s0756: unstable from U ~ 0, recovers above 5
    (2.52, "real", -0.1, "real", "qualitatively"),   # one of the two speeds
    (0.3, "complex", 0.2, "complex", "not"),         # flutter, not divergence
    (-0.5, "real", -0.4, "real", "not"),             # stable at both
    (float("nan"), float("nan"), 0.2, "real", "qualitatively"),   # a failed LQR at 4 reads back as NaN
])
def test_initial_divergence_reads_the_critical_eigenvalue_of_cycle_0(sigma4, kind4, sigma5, kind5, verdict):
    check = claims.check_claim("fig13_initial_divergence_4_5", _cycle0(sigma4, kind4, sigma5, kind5), CONTEXT)
    assert check.verdict == verdict, check.project_value


def _fig06_tables(recovery: float) -> dict:
    """Six a_e (one at most forward, -0.5) where the open loop flutters at 6 and the law (U_des = 6) holds to 7.5, but leaves a
    pair unstable at start that recovers at ``recovery``."""
    a_e = [-0.5, -0.25, -0.2, -0.15, -0.1, -0.05]
    boundaries = lambda start: pd.DataFrame({"a_e [-]": a_e, "unstable_at_start": [start] * 6})  # noqa: E731
    cross = lambda rows: pd.DataFrame([{"a_e [-]": a, "U [-]": u, "kind": "flutter", "direction": d}  # noqa: E731
                                       for a in a_e for u, d in rows])
    return {claims.AIRFOIL_OPEN: boundaries(0), claims.AIRFOIL_OPEN_CROSSINGS: cross([(6.0, "onset")]),
            "fig06_closed_loop_udes6.0_boundaries": boundaries(2),
            "fig06_closed_loop_udes6.0_crossings": cross([(recovery, "recovery"), (7.5, "onset")])}


def test_fig06_envelope_counts_from_envelope_from():
    """A slow root unstable below the envelope's lower speed does not decide Fig. 6's envelope
    checks (paper/model.md §16.20); one unstable at that speed still does."""
    below, at = _fig06_tables(recovery=0.8), _fig06_tables(recovery=2.4)
    extended = lambda data, U_low: claims.check_claim(  # noqa: E731
        "fig06_envelope_extended", data, {**CONTEXT, "envelope_from": U_low}).verdict
    assert CONTEXT["envelope_from"] == 2.0
    assert extended(below, 2.0) == "reproduced" and extended(below, 0.0) == "not"
    assert extended(at, 2.0) == "not"
    forward = claims.check_claim("fig06_forward_little_benefit", below, CONTEXT)
    assert forward.verdict == "not" and "+1.50" in forward.project_value and "0 of 6 forward" in forward.project_value


def test_claims_without_evidence_are_checked_but_in_no_score(reference):
    """True by construction (max_cycles) or constant over the space: reported, never scored."""
    unscored = {c.id for c in claims.CLAIMS.values() if c.no_evidence}
    assert unscored == {"fig02_aft_lowers_divergence", "fig07_stopped_cycle_11", "fig10_stopped_cycle_19"}
    assert not unscored & set(claims.scored_claims())
    assert claims.scored_claims(["fig07_stopped_cycle_11", "fig07_final_a_e"]) == ("fig07_final_a_e",)
    table = pd.read_csv(ROOT / "paper" / "claims.csv", dtype=str, keep_default_na=False)
    result = claims.evaluate_claims(table, reference, CONTEXT, RECORDED).set_index("id")
    assert set(result.index[result["no_evidence"] != ""]) == unscored



# --- pinned on the references -------------------------------------------------------------------

GOLDEN = ROOT / "tests" / "golden"


def _golden_scores(scores: pd.DataFrame) -> str:
    return scores.assign(**{"discrepancy [-]": scores["discrepancy [-]"].map(repr)}).to_csv(index=False)


def test_claims_on_the_references_are_pinned_byte_for_byte(reference, scores, tmp_path):
    """results/claims.csv as the pipeline writes it from the committed reference tables, and every
    discrepancy to the last bit (the search's scores), are the pinned ones. A deliberate change of a
    verdict or value rewrites tests/golden/ with this test's two outputs, in the commit that says why."""
    table = pd.read_csv(ROOT / "paper" / "claims.csv", dtype=str, keep_default_na=False)
    adapter.write_csv(claims.evaluate_claims(table, reference, CONTEXT, RECORDED), tmp_path / "claims.csv")
    assert (tmp_path / "claims.csv").read_bytes() == (GOLDEN / "claims_on_reference.csv").read_bytes()
    assert _golden_scores(scores) == (GOLDEN / "scores_on_reference.csv").read_text()


# --- the claims as records ----------------------------------------------------------------------


def _numbers(value):
    if isinstance(value, Mapping):
        return [x for v in value.values() for x in _numbers(v)]
    if isinstance(value, (tuple, list)):
        return [x for v in value for x in _numbers(v)]
    return [value] if isinstance(value, (int, float)) and not isinstance(value, bool) else []


#: A number the paper states in other words.
IN_OTHER_WORDS = {("fig07_final_udes", 0.0): "virtually where it started"}  # the change of U_des


def test_each_paper_number_of_a_record_is_in_the_papers_words():
    """A record's ``paper`` numbers are the ones paper/claims.csv states in words (the number is
    written once in code; a change to one side alone fails here)."""
    table = pd.read_csv(ROOT / "paper" / "claims.csv", dtype=str, keep_default_na=False).set_index("id")
    for claim_id, claim in claims.CLAIMS.items():
        words = table.loc[claim_id, "statement"] + " " + table.loc[claim_id, "paper_value"]
        for number in _numbers(claim.paper):
            said = IN_OTHER_WORDS.get((claim_id, number))
            assert (said in words if said else re.search(rf"(?<![\d.]){re.escape(f'{number:g}')}(?![\d])", words)), (
                claim_id, number, words)


@pytest.mark.parametrize("claim_id, change, verdict", [
    ("fig07_final_a_e", {}, "qualitatively"),                        # -0.223: 0.034 from -0.189
    ("fig07_final_a_e", {"reproduced": 0.04}, "reproduced"),         # a wider band
    ("fig07_final_a_e", {"paper": -0.22}, "reproduced"),             # another paper value
    ("fig07_final_a_e", {"qualitative": claims.Band(-0.2)}, "not"),  # a narrower qualitative band
    ("fig13_final_flutter_7_04", {"reproduced": 0.2}, "reproduced"),  # 7.18 against 7.04
    ("fig13_final_flutter_7_04", {"qualitative": 0.1}, "not"),
    ("fig07_stopped_cycle_11", {"paper": 12}, "qualitatively"),
    ("fig03_peak_elastic", {"reproduced": {"a_e": 0.01, "U_des": 0.3, "x median": 3}}, "qualitatively"),
    ("fig04_zeros_cluster_flutter", {"reproduced": 0.05}, "qualitatively"),
    ("fig05_udes55_low", {"reproduced": 0.5}, "qualitatively"),
    ("fig12_modified_structure", {"paper": {"x_bar": 5.0, "a_e": -0.36}}, "reproduced"),
])
def test_the_verdict_follows_the_records_numbers(reference, claim_id, change, verdict):
    claim = dataclasses.replace(claims.CLAIMS[claim_id], **change)
    data = {name: reference[name] for name in claim.sources}
    assert claim.check(data, CONTEXT).verdict == verdict


def test_generic_verdicts():
    record = dataclasses.replace(claims.CLAIMS["fig07_final_a_e"], paper=1.0, reproduced=0.1, qualitative=0.5)
    reading = lambda value: claims.Reading(value, "v", "e")  # noqa: E731
    assert [claims.near(record, reading(v)).verdict for v in (1.05, 1.3, 2.0, None)] == [
        "reproduced", "qualitatively", "not", "not"]
    assert claims.near(record, reading(1.3)).discrepancy == claims.discrepancy("qualitatively", abs(1.3 - 1.0) / 0.1)
    cycle = dataclasses.replace(record, paper=7, step=1, qualitative=claims.Band(0))
    assert [claims.near(cycle, reading(c)).verdict for c in (7, 9, 0)] == ["reproduced", "qualitatively", "not"]
    assert claims.near(cycle, reading(9)).discrepancy == claims.discrepancy("qualitatively", 2)
    two = dataclasses.replace(record, qualitative=1)
    assert [claims.parts(two, reading(p)).verdict for p in ((True, True), (True, False), (False, False))] == [
        "reproduced", "qualitatively", "not"]
    assert claims.parts(dataclasses.replace(two, qualitative=None), reading((True, False))).verdict == "not"
