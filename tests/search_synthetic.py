"""A cheap synthetic evaluator for the reconstruction search (no physics).

Each synthetic claim measures the distance of one configuration value from a hidden "paper"
reconstruction, divided by a tolerance (1 = at the edge of "reproduced"), and turns it into a
discrepancy [-] bounded by 2 as the real checks do. The search
engine must find the hidden values (identifiability) and must treat the evaluator as opaque.
Imported by the workflow's jobs through ``reconstruction_search.evaluator =
"search_synthetic:evaluate"`` with tests/ on PYTHONPATH.
"""
import math

import pandas as pd

#: The hidden reconstruction the synthetic "paper" was made from.
TRUTH = {"body_mass_ratio": 0.5, "actuator_damping": 0.45, "x_beta": 0.03, "speeds_start": 4,
         "move_a_e": 0.03, "weighting": 10.0}


def _omega_ref(assumptions):
    value = assumptions["lqr_weighting"]["value"]
    return {"seconds": 1.0, "omega_h": 50.0}.get(value, value)


def _claims(config):
    a = config["assumptions"]
    run = config["tailoring"]["airfoil"]["settings"]
    return [
        ("figA_mass", "figA", "screen", abs(math.log(a["body_mass_ratio"]["value"] / TRUTH["body_mass_ratio"])) / 0.4),
        ("figA_damping", "figA", "screen", abs(a["actuator_damping"]["value"] - TRUTH["actuator_damping"]) / 0.1),
        ("figB_x_beta", "figB", "screen", abs(a["x_beta"]["value"] - TRUTH["x_beta"]) / 0.015),
        ("figB_weighting", "figB", "screen", abs(math.log(_omega_ref(a) / TRUTH["weighting"])) / 0.5),
        ("figC_speeds", "figC", "full", abs(run["speeds"][0] - TRUTH["speeds_start"]) * 1.5),
        ("figC_move", "figC", "full", abs(run["move_limits"]["a_e"] - TRUTH["move_a_e"]) / 0.008),
        ("figD_mass_again", "figD", "full", abs(a["body_mass_ratio"]["value"] - TRUTH["body_mass_ratio"]) / 0.2),
        ("figD_pending", "figD", "full", math.nan),
    ]


CLAIM_IDS = tuple(c[0] for c in _claims({"assumptions": {k: {"value": 1.0} for k in
                                                           ("body_mass_ratio", "actuator_damping", "x_beta",
                                                            "lqr_weighting")},
                                         "tailoring": {"airfoil": {"settings": {"speeds": [1],
                                                                                "move_limits": {"a_e": 0}}}}}))


def _bounded(x):
    """Distance over tolerance -> discrepancy: x up to 1, then 2 - 1/x (bounded by 2, like the real checks)."""
    return x if math.isnan(x) or x <= 1 else 2.0 - 1.0 / x


def _verdict(d):
    if math.isnan(d):
        return "pending"
    return "reproduced" if d <= 1 else ("qualitatively" if d <= 2 else "not")


def evaluate(config, fidelity):
    """Synthetic claim scores: columns id, figure, verdict, discrepancy, project_value."""
    rows = [{"id": i, "figure": f, "verdict": _verdict(x), "discrepancy": _bounded(x), "project_value": f"{x:.3f}"}
            for i, f, level, x in _claims(config) if fidelity == "full" or level == "screen"]
    return pd.DataFrame(rows)


evaluate.claim_ids = CLAIM_IDS
