"""Identifiability of the reconstruction search against the project's own model (issue 9, first bullet).

A synthetic "paper" is made by the project's model itself under a known, non-default assumption
set (:data:`TRUTH`). Its statements are the claim values (``project_value``) that
:func:`aeroservo.paper.claims.score_claims` reports for it at the screen fidelity. The search must find
:data:`TRUTH` back, starting from today's default, within the sampling resolution.

How the targets enter: the registered checks compare with the *paper's* numbers, so they cannot
score against a synthetic paper. :func:`synthetic_paper_evaluator` keeps the project's machinery
(:func:`aeroservo.paper.search.claims_evaluator`: ``claim_tables`` -> ``score_claims``) and replaces
only the comparison: a claim's discrepancy is the largest normalised distance
``|c - t| / (rel |t| + abs)`` between the numbers its value states for the candidate (``c``) and
for the synthetic paper (``t``), bounded by 2 as the real checks are (``x`` up to 1 = reproduced,
then ``2 - 1/x``); a value stating a different count of numbers is a different statement
(discrepancy 2, the cap). The engine treats the evaluator as opaque
(``reconstruction_search.evaluator``'s contract), so no hook in search.py is needed.

Can fail: with a tight tolerance (2 %, 0.01) the same search picked flap states weighted (measured),
and :func:`misses` rejects today's default and any value moved half a range off the truth.
"""
import copy
import re
import sys
from pathlib import Path

import pandas as pd
import pytest
import yaml

from aeroservo.paper import search
from aeroservo.paper.claims import claims_at

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
from search_synthetic import _bounded, _verdict  # noqa: E402  (the same bounding and verdicts)

CONFIG = yaml.safe_load((ROOT / "workflow" / "config" / "config.yaml").read_text())

#: The hidden reconstruction (issue 9's probe: lighter body, slower weighting, flap states unweighted).
TRUTH = {"body_mass_ratio": 0.5, "lqr_weighting": 10.0, "flap_states_weighted": False}
#: Tolerance of a stated number: relative part [-] and absolute part [the number's unit]. Loose, so that
#: the score still falls towards the truth from a coarse Sobol sample (at 2 %/0.01 every candidate
#: off the truth saturates near the cap on most claims and the flap choice was missed).
TOLERANCE = {"rel": 0.3, "abs": 0.1}
#: A recovered numeric value lies within this of the truth in unit coordinates of its range (fixed
#: before the run: the resolution of 32 Sobol points in 3 dimensions, ~32^(-1/2) per axis at best).
RESOLUTION = 0.2
_NUMBER = re.compile(r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?")


def numbers(text: str) -> list[float]:
    """The numbers a claim value states, in order."""
    return [float(n) for n in _NUMBER.findall(str(text))]


def value_distance(candidate: str, target: str, rel: float, abs_: float) -> float:
    """Largest normalised distance [-] between two claim values' numbers; inf if they state different counts."""
    c, t = numbers(candidate), numbers(target)
    if len(c) != len(t):
        return float("inf")
    return max((abs(x - y) / (rel * abs(y) + abs_) for x, y in zip(c, t)), default=0.0)


def _project_claims(config) -> pd.DataFrame:
    """The project's screen-level claim scores of one configuration (its values are the statements)."""
    return search.claims_evaluator(config, "screen")


def _truth_config(base):
    values = {"assumptions.body_mass_ratio.value": TRUTH["body_mass_ratio"],
              "assumptions.lqr_weighting.value": TRUTH["lqr_weighting"],
              "assumptions.flap_states_weighted.value": TRUTH["flap_states_weighted"]}
    grids = base["reconstruction_search"]["grids"]
    return search.deep_merge(search.deep_merge(base, search.nested(grids)), search.nested(values))


def synthetic_paper_evaluator(paper: pd.DataFrame, rel: float, abs_: float):
    """An evaluator scoring a candidate's claim values against the synthetic paper's (``paper``: id -> value).

    Whatever fidelity the search asks for, the screen claims are scored (the synthetic paper states
    nothing about the tailoring runs, and the screen level is cheap).
    """
    targets = dict(zip(paper["id"], paper["project_value"]))

    def evaluate(config, fidelity):
        scores = _project_claims(config)
        x = [value_distance(v, targets[i], rel, abs_) for i, v in zip(scores["id"], scores["project_value"])]
        discrepancy = [_bounded(d) for d in x]
        return scores.assign(discrepancy=discrepancy, verdict=[_verdict(d) for d in discrepancy])

    evaluate.claim_ids = claims_at("screen")
    return evaluate


def _search_config(base=CONFIG, candidates=32):
    """The configured search on the three unknowns of :data:`TRUTH`, sized down, one sample."""
    c = copy.deepcopy(base)
    s = c["reconstruction_search"]
    s.update(candidates=candidates, second_seed={"seed": 1, "candidates": 0})
    s["dimensions"] = {k: s["dimensions"][k] for k in TRUTH}
    s["claims"]["unscored"] = [i for i in s["claims"]["unscored"] if i in claims_at("screen")]
    return c


def misses(dimensions, best: pd.Series, truth=TRUTH, resolution=RESOLUTION) -> list[str]:
    """The dimensions whose value in ``best`` is not the truth within ``resolution`` (a choice: not equal)."""
    out = []
    for d in dimensions:
        value = best[d.name]  # as a candidate table stores it: a float, or a choice's JSON text
        if d.numeric:
            if not abs(d.unit(float(value)) - d.unit(truth[d.name])) <= resolution:
                out.append(f"{d.name}: {value} (truth {truth[d.name]})")
        elif value != search.encode(truth[d.name]):
            out.append(f"{d.name}: {value} (truth {search.encode(truth[d.name])})")
    return out


def test_value_distance_reads_the_numbers_a_claim_states():
    assert numbers("peak J = 1.55 at (a_e, U_des) = (-0.44, 6.00); 1.8e+03") == [1.55, -0.44, 6.0, 1.8e3]
    assert value_distance("J = 1.00", "J = 1.00", 0.02, 0.01) == 0.0
    assert value_distance("J = 1.03", "J = 1.00", 0.02, 0.01) == pytest.approx(1.0)
    assert value_distance("a_e -0.4 .. 0", "a_e -0.4 .. 0; -0.1 .. 0.1", 0.02, 0.01) == float("inf")


@pytest.mark.slow
def test_search_recovers_a_synthetic_paper_made_by_the_project_model():
    c = _search_config()
    paper = _project_claims(_truth_config(c))
    evaluate = synthetic_paper_evaluator(paper, TOLERANCE["rel"], TOLERANCE["abs"])
    dims = search.validate_search(c, evaluate.claim_ids)
    # the truth scores 0 against itself; today's default is a different paper (so the test can fail)
    assert (evaluate(_truth_config(c), "screen")["discrepancy"] == 0).all()
    default = search.default_candidate(c, dims).iloc[0]
    assert misses(dims, default), "the default already is the truth: nothing to recover"
    out = search.run_search(c, evaluate)
    summary = out["summary"].set_index(["section", "item"])
    best_id = summary.at[("verdict", "best_candidate"), "detail"]
    best = out["candidates"].query("candidate == @best_id").iloc[0]
    # measured before issue 16 (seed 1988, 32 screened + refinement): flap_states false, lqr_weighting 8.9,
    # body_mass_ratio 0.88 (0.12 off: the screen claims pin it least)
    assert misses(dims, best) == [], f"best {best_id} misses the truth"
    assert summary.at[("verdict", "beats_default_on_fit"), "value"] == 1.0
    # a wrong recovery fails the same check: each dimension moved off the truth by more than the resolution
    for d in dims:
        wrong = best.copy()
        moved = d.value((d.unit(TRUTH[d.name]) + 0.5) % 1.0)
        wrong[d.name] = moved if d.numeric else search.encode(moved)
        assert misses(dims, wrong) != [], d.name
