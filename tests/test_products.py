"""The data tables in-process from a config (aeroservo.pipeline.products) against the committed references."""
from __future__ import annotations

import copy
import io
from pathlib import Path

import numpy as np
import pandas as pd
import pytest
import yaml

from aeroservo.workflow import adapter
from aeroservo.paper import claims
from aeroservo.pipeline import evaluation, products
from aeroservo.pipeline.cases import Case, Grid
from aeroservo.tools.verify import compare_table, report_passed, validate_tolerances

ROOT = Path(__file__).resolve().parents[1]
REFERENCE = ROOT / "results" / "reference"
CONFIG = yaml.safe_load((ROOT / "workflow" / "config" / "config.yaml").read_text())
CASE = Case.from_config(CONFIG)
TOLERANCES = validate_tolerances(pd.read_csv(REFERENCE / "tolerances.csv"))


def _as_written(frame: pd.DataFrame) -> pd.DataFrame:
    """The table as the pipeline writes and reads it (15 significant digits)."""
    buffer = io.StringIO()
    frame.to_csv(buffer, index=False, float_format="%.15g")
    buffer.seek(0)
    return pd.read_csv(buffer, float_precision="round_trip")


def _reference(table: str) -> pd.DataFrame:
    return pd.read_csv(adapter.data_path(REFERENCE, table), float_precision="round_trip")


def _assert_matches(table: str, rebuilt: pd.DataFrame, reference: pd.DataFrame) -> None:
    file = Path(adapter.data_path(REFERENCE, table)).name  # the tolerance table names files
    report = compare_table(file, _as_written(rebuilt), reference.reset_index(drop=True), TOLERANCES)
    assert report_passed(report), report[report["status"] != "pass"].to_string()


def _coarse(points: int = 11) -> dict:
    config = copy.deepcopy(CONFIG)

    def walk(node):
        if isinstance(node, dict):
            if {"start", "stop", "num"} <= set(node):
                node["num"] = min(node["num"], points)
            for value in node.values():
                walk(value)

    walk(config)
    config["open_loop"]["aircraft"]["tail_ratio"] = [0.0, 3.0]
    return config


@pytest.fixture(scope="module")
def screen():
    return evaluation.claim_tables(Case.from_config(_coarse()), "screen")


def test_screen_makes_the_screen_tables_only(screen):
    assert tuple(sorted(screen)) == evaluation.tables_at(Case.from_config(_coarse()), "screen")
    assert not set(screen) & set(evaluation.FINAL_DESIGN_TABLES)
    for name in evaluation.HISTORY_TABLES.values():
        assert list(screen[name]["cycle"]) == [0] and screen[name]["stop_reason"].iloc[0] == "max_cycles"
    assert len(screen["fig03_cost"]) == 11 * 11  # grid sizes come from the config


def test_screen_decides_every_screen_claim(screen):
    scores = claims.score_claims(screen, claims.claim_context(CASE), claims.claims_at("screen"))
    assert not (scores["verdict"] == "pending").any()
    assert scores["discrepancy [-]"].notna().all()


def test_cost_grid_rows_match_the_reference():
    rows = [0, 40, 80]
    frame = products.cost_grid_table(CASE.airfoil, CASE.grids["cost_grid.airfoil"], rows=rows)
    reference = _reference("fig05_cost")
    a_e = CASE.grids["cost_grid.airfoil"].values("a_e")[rows]
    _assert_matches("fig05_cost", frame, reference[np.isin(reference["a_e [-]"], a_e)])


def test_initial_design_row_matches_the_reference_history():
    name = evaluation.HISTORY_TABLES["airfoil"]
    first = evaluation.tailoring_history(CASE.airfoil, max_cycles=0)
    reference = _reference(name).iloc[[0]]
    # achieved_* is measured at the next cycle, which a run of max_cycles = 0 does not have
    numeric = [c for c in reference.columns if pd.api.types.is_float_dtype(reference[c])
               and not c.startswith("achieved") and reference[c].notna().all()]
    _assert_matches(name, first[numeric], reference[numeric])


def test_open_loop_airfoil_matches_the_reference():
    crossings, boundaries = products.open_loop_tables(CASE.airfoil, Grid.from_config(CONFIG["open_loop"]["airfoil"]))
    _assert_matches("fig06_open_loop_crossings", crossings, _reference("fig06_open_loop_crossings"))
    _assert_matches("fig06_open_loop_boundaries", boundaries, _reference("fig06_open_loop_boundaries"))


def test_bad_fidelity_is_named():
    with pytest.raises(ValueError, match="fidelity = 'medium'"):
        evaluation.claim_tables(CASE, "medium")


@pytest.mark.slow
def test_full_tables_reproduce_the_references():
    tables = evaluation.claim_tables(CASE, "full")
    assert set(tables) == set(evaluation.tables_at(CASE, "full")) >= set(claims.source_tables())
    for name, frame in tables.items():
        _assert_matches(name, frame, _reference(name))
