"""Identifiability of the reconstruction search, made hard enough to fail (issue 16, item 6).

A synthetic truth of seven dimensions -- five numeric (two on a log scale) and two choices, one of
them structural (``flap_states_weighted``: whether Q weighs the flap states, which changes the
form of the closed loop) -- is to be recovered by the committed search: its Sobol seed and its
second seed, 1,024 candidates each, every one scored on every claim, the committed cap and tie
tolerance.

The evaluator is synthetic, because the project's own costs ~1.2 s of CPU per fully scored
candidate (2 x 1,025 candidates would take ~40 min of CPU per run of this test). It is built to
depend on the dimensions the way the real claims do, not one claim per dimension:

- "open-loop" speeds that are functions of several dimensions (a divergence speed of x_beta and
  the mass ratio, a flutter speed of damping, weighting, mass ratio and the structural choice),
  so single claims leave ridges that only their combination breaks;
- a cost level whose scaling depends on the structural choice;
- a toy tailoring run (sequential steps towards a target design under a move limit, stopped on
  convergence or at ``max_cycles`` = 19): its final design, its stop cycle (an integer) and its
  stop reason (pass/fail) are claims, as in Figs. 7, 10 and 11; its target depends on the mass
  ratio, x_beta and the structural choice;
- the number of the run's speeds that diverge at cycle 0 (an integer of the divergence speed and
  the run's first speed, the Fig. 13 story), and a pass/fail threshold claim (flutter at least
  0.8 above divergence);
- a claim true by construction, marked unscored.

A claim's discrepancy is the distance between the candidate's output and the truth's over a
tolerance, bounded by 2 as the real checks are (``search_synthetic._bounded``); pass/fail claims
are 0 or 2.

Recovery tolerance, fixed before the search was run: every numeric value within
:data:`RECOVERY` = 0.25 of the truth in unit coordinates of its range (1,024 Sobol points over
5 numeric dimensions x 6 choice cells put ~5 points in such a box around the truth, so the
tolerance is the sampling resolution, not slack), every choice equal.

Measured (the committed seeds 1988 and 2016, this module's tests): seed 1988's best recovers all
seven; seed 2016's best recovers the five numeric values and the run's speeds but weighs the flap
states (the structural choice): an expected failure, strict. For both seeds the supported set
(every candidate within the tie tolerance) covers the truth on every dimension and reports the
structural choice free: the summary does not claim to pin what 1,024 points cannot decide. Without
the structural dimension (flap states fixed at today's reading) the recovery fails.
"""
import copy
import math
import sys
from pathlib import Path

import pandas as pd
import pytest
import yaml

from aeroservo.paper import search

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests"))
from search_synthetic import _bounded, _verdict  # noqa: E402  (the same bounding and verdicts)

CONFIG = yaml.safe_load((ROOT / "workflow" / "config" / "config.yaml").read_text())

#: The hidden reconstruction: every value off today's default.
TRUTH = {"body_mass_ratio": 0.5, "actuator_damping": 0.55, "x_beta": 0.015, "lqr_weighting": 20.0,
         "aircraft_move_Q_theta": 0.3, "flap_states_weighted": False, "aircraft_speeds": [4, 5, 6, 7, 8, 9, 10]}
#: Recovery tolerance in unit coordinates of each numeric range (choices: equal), fixed before the run.
RECOVERY = 0.25
#: The toy tailoring run's cycle limit and start design.
MAX_CYCLES, DESIGN0 = 19, 0.0


def _omega_ref(value):
    return {"seconds": 1.0, "omega_h": 50.0}.get(value, value)


def outputs(config) -> dict:
    """The toy model's statements of one configuration (what the claims read)."""
    a = config["assumptions"]
    run = config["tailoring"]["aircraft"]["settings"]
    m = math.log10(a["body_mass_ratio"]["value"])
    z = a["actuator_damping"]["value"]
    xb = 20.0 * a["x_beta"]["value"]
    w = math.log10(_omega_ref(a["lqr_weighting"]["value"]))
    flap = a["flap_states_weighted"]["value"]
    step = run["move_limits"]["Q_theta"]
    U_D = 5.0 + 1.5 * xb - 0.8 * m
    U_F = 6.0 + (1.2 if flap else 0.6) * z - 0.5 * w + 0.3 * m
    log_J = 0.4 * w + math.log10(1.3 if flap else 1.0) + math.log10(1.0 + 0.2 * z)
    target = 3.0 + m + (0.8 if flap else -0.8) * xb
    q, cycles, reason = DESIGN0, 0, "max_cycles"
    while cycles < MAX_CYCLES:
        if abs(target - q) < 1e-12:
            reason = "converged"
            break
        q += max(-step, min(step, target - q))
        cycles += 1
    return {"U_D": U_D, "U_F": U_F, "log_J": log_J, "margin": U_F - U_D >= 0.8, "final": q, "cycles": cycles,
            "reason": reason, "n_divergent": sum(1 for U in run["speeds"] if U < U_D), "mass_damping": m + 2.0 * z}


#: Claims: id, figure, statement read, kind (graded by a tolerance, or pass/fail), tolerance.
CLAIMS = (
    ("figA_divergence_speed", "figA", "U_D", 0.15),
    ("figA_flutter_speed", "figA", "U_F", 0.15),
    ("figA_flutter_above_divergence", "figA", "margin", None),
    ("figB_cost_level", "figB", "log_J", 0.05),
    ("figB_mass_and_damping", "figB", "mass_damping", 0.2),
    ("figC_final_design", "figC", "final", 0.1),
    ("figC_stop_cycle", "figC", "cycles", 1.0),
    ("figC_stop_reason", "figC", "reason", None),
    ("figD_initial_divergence", "figD", "n_divergent", 0.67),
    ("figD_true_by_construction", "figD", None, None),
)


def evaluator(paper: dict):
    """An evaluator scoring a candidate's statements against the synthetic paper's."""
    def evaluate(config, fidelity):
        mine = outputs(config)
        rows = []
        for cid, figure, key, tolerance in CLAIMS:
            if key is None:
                x = 0.0
            elif tolerance is None:
                x = 0.0 if mine[key] == paper[key] else math.inf
            else:
                x = abs(mine[key] - paper[key]) / tolerance
            d = 2.0 if math.isinf(x) else _bounded(x)
            rows.append({"id": cid, "figure": figure, "verdict": _verdict(d), "discrepancy": d,
                         "project_value": "" if key is None else str(mine[key])})
        return pd.DataFrame(rows)

    evaluate.claim_ids = tuple(c[0] for c in CLAIMS)
    return evaluate


def _config(dimensions=tuple(TRUTH), candidates=None, second=None):
    c = copy.deepcopy(CONFIG)
    s = c["reconstruction_search"]
    s["dimensions"] = {k: s["dimensions"][k] for k in dimensions}
    s["claims"]["unscored"] = ["figD_true_by_construction"]
    if candidates is not None:
        s["candidates"] = candidates
    if second is not None:
        s["second_seed"]["candidates"] = second
    return c


def _truth_config(c):
    """``c`` with the truth's values written at their keys (searched or not)."""
    dims = CONFIG["reconstruction_search"]["dimensions"]
    return search.deep_merge(c, search.nested({dims[k]["key"]: v for k, v in TRUTH.items()}))


def misses(dimensions, best, truth=TRUTH, tolerance=RECOVERY) -> list[str]:
    """The dimensions whose value in ``best`` (cells as a candidate table stores them) misses the truth."""
    out = []
    for d in dimensions:
        value = best[d.name]
        if d.numeric:
            if not abs(d.unit(float(value)) - d.unit(truth[d.name])) <= tolerance:
                out.append(f"{d.name}: {float(value):.4g} (truth {truth[d.name]})")
        elif value != search.encode(truth[d.name]):
            out.append(f"{d.name}: {value} (truth {search.encode(truth[d.name])})")
    return out


def _best(out, section):
    summary = out["summary"].set_index(["section", "item"])
    best_id = summary.at[(section, "best_candidate"), "detail"]
    return out["candidates"].set_index("candidate").loc[best_id], summary


@pytest.fixture(scope="module")
def committed():
    c = _config()
    paper = outputs(_truth_config(c))
    return c, evaluator(paper), search.run_search(c, evaluator(paper))


def test_the_truth_is_off_the_default_and_scores_zero(committed):
    c, evaluate, _ = committed
    dims = search.validate_search(c, evaluate.claim_ids)
    assert len(dims) >= 6 and sum(not d.numeric for d in dims) >= 2
    assert (evaluate(_truth_config(c), "full")["discrepancy"] == 0).all()
    default = search.default_candidate(c, dims).iloc[0]
    missed = misses(dims, default)
    assert len(missed) >= 3 and any(m.startswith("flap_states_weighted") for m in missed), missed
    # the tailoring claims are among the scored ones, at full fidelity
    assert {"figC_final_design", "figC_stop_cycle", "figC_stop_reason"} <= set(evaluate.claim_ids)


def _truth_cells(dims):
    return {d.name: d.number(TRUTH[d.name]) if d.numeric else search.encode(TRUTH[d.name]) for d in dims}


def _sample(out, stage):
    """A sample's pool as the summary sees it: the default and the stage's candidates, with their scores."""
    c = out["candidates"]
    return pd.concat([c[c["candidate"] == "default"], c[c["stage"] == stage]]).drop_duplicates("candidate")


def test_the_committed_search_recovers_a_seven_dimension_truth_first_seed(committed):
    """Measured: seed 1988's best (s0555, score 5.16 vs the default's 13.13, 6 of 9 scored claims reproduced)
    is within 0.25 of the truth on every numeric dimension and has both choices right."""
    c, evaluate, out = committed
    dims = search.validate_search(c, evaluate.claim_ids)
    first, summary = _best(out, "verdict")
    assert misses(dims, first) == [], f"seed {c['reconstruction_search']['seed']}: best misses the truth"
    assert summary.at[("verdict", "adopt"), "value"] == 1.0


@pytest.mark.xfail(strict=True, reason="measured: seed 2016's best (t0970, score 4.68) has the numeric values "
                   "within 0.25 but weighs the flap states; the best with the truth's reading (t0450) scores 5.23")
def test_the_committed_search_recovers_a_seven_dimension_truth_second_seed(committed):
    c, evaluate, out = committed
    second, _ = _best(out, "second_seed")
    assert misses(search.validate_search(c, evaluate.claim_ids), second) == []


def test_the_second_seed_misses_only_the_structural_choice(committed):
    c, evaluate, out = committed
    second, summary = _best(out, "second_seed")
    missed = misses(search.validate_search(c, evaluate.claim_ids), second)
    assert [m.split(":")[0] for m in missed] == ["flap_states_weighted"], missed
    assert summary.at[("second_seed", "same_reconstruction"), "value"] == 0.0


@pytest.mark.parametrize("stage", ["full", "second_seed"])
def test_the_supported_set_covers_the_truth_and_pins_no_wrong_value(committed, stage):
    """For both seeds: on every dimension the truth lies within the tied candidates' window (the
    degeneracy spread the summary reports), and the structural choice, which 1,024 points cannot
    decide, is reported free, not pinned."""
    c, evaluate, out = committed
    dims = search.validate_search(c, evaluate.claim_ids)
    pool = _sample(out, stage)
    tolerance, spread = (c["reconstruction_search"]["validation"][k] for k in ("tie_tolerance", "pinned_spread"))
    tied = pool.set_index("candidate").loc[search.tied_candidates(pool[["candidate", "score [-]"]], tolerance)]
    covered = search.same_reconstruction(dims, tied, _truth_cells(dims), spread)
    assert covered["agrees"].all(), covered[~covered["agrees"]].to_dict("records")
    summary = out["summary"].set_index(["section", "item"])
    status = summary.at[(f"degeneracy_{stage}", "flap_states_weighted"), "detail"]
    assert status.startswith("free: tied true | false"), status


def test_recovery_fails_without_the_structural_dimension():
    """With the structural choice left at today's reading (flap states weighted), the other six cannot
    be recovered: the test can fail."""
    c = _config(dimensions=[k for k in TRUTH if k != "flap_states_weighted"])
    paper = outputs(_truth_config(_config()))
    out = search.run_search(c, evaluator(paper))
    dims = search.validate_search(c, evaluator(paper).claim_ids)
    best, _ = _best(out, "verdict")
    assert misses(dims, best) != []


def test_misses_rejects_each_dimension_moved_off_the_truth():
    dims = search.validate_search(_config(), evaluator({}).claim_ids)
    truth = {d.name: d.number(TRUTH[d.name]) if d.numeric else search.encode(TRUTH[d.name]) for d in dims}
    assert misses(dims, truth) == []
    for d in dims:
        wrong = dict(truth)
        moved = d.value((d.unit(TRUTH[d.name]) + 0.3) % 1.0) if d.numeric else next(
            c for c in d.choices if c != TRUTH[d.name])
        wrong[d.name] = moved if d.numeric else search.encode(moved)
        assert misses(dims, wrong) != [], d.name
