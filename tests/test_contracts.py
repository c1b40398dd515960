"""Tests for the names one module writes and another reads: the catalogue's table ids
(aeroservo.pipeline.catalogue) and what a crossing means for the unstable count (aeroservo.physics.stability);
a tailoring history's columns: tests/test_tailoring_history.py."""
import dataclasses
from pathlib import Path

import pytest
import yaml

from aeroservo.paper import claims
from aeroservo.pipeline import evaluation
from aeroservo.pipeline.cases import Case
from aeroservo.pipeline.catalogue import CLOSED_LOOP_TABLES, TABLE_IDS, check_table_id, closed_loop_table_id, udes_label
from aeroservo.physics.stability import unstable_step

CONFIG = yaml.safe_load((Path(__file__).resolve().parents[1] / "workflow" / "config" / "config.yaml").read_text())


def test_unstable_step():
    assert [unstable_step(k, d) for k in ("flutter", "divergence") for d in ("onset", "recovery")] == [2, -2, 1, -1]
    with pytest.raises(ValueError, match="kind"):
        unstable_step("static", "onset")
    with pytest.raises(ValueError, match="direction"):
        unstable_step("flutter", "up")


def test_check_table_id():
    assert check_table_id("fig02_crossings") == "fig02_crossings"
    assert check_table_id("fig06_closed_loop_udes6.25_boundaries")
    for bad in ("fig02_crossing", "fig06_closed_loop_udes_boundaries", "fig02_crossings.csv"):
        with pytest.raises(ValueError, match="table id"):
            check_table_id(bad)
    assert len(set(TABLE_IDS)) == len(TABLE_IDS)


def test_closed_loop_table_ids_carry_the_design_speed_label():
    assert closed_loop_table_id(6, "crossings") == "fig06_closed_loop_udes6.0_crossings"
    assert closed_loop_table_id(6.25, "boundaries") == "fig06_closed_loop_udes6.25_boundaries"
    for U in (5.5, 6.0, 6.25, 1e-3):
        for table in CLOSED_LOOP_TABLES:
            check_table_id(closed_loop_table_id(U, table))
    assert udes_label(6) == "6.0" and udes_label(0.1 + 0.2) == "0.30000000000000004"
    with pytest.raises(ValueError, match="closed-loop table = 'poles'"):
        closed_loop_table_id(6.0, "poles")


def test_every_claim_reads_a_declared_table():
    for name in claims.source_tables():
        check_table_id(name)


def test_the_in_process_tables_are_declared_tables():
    for name in evaluation.tables_at(Case.from_config(CONFIG), "full"):
        check_table_id(name)


def test_a_claim_on_an_undeclared_table_is_refused():
    record = claims.CLAIMS["fig02_bff_suppressed"]
    with pytest.raises(ValueError, match="fig02_crossing'"):
        dataclasses.replace(record, id="test_typo", sources=("fig02_crossing",))


# --- the catalogue of tables (aeroservo.pipeline.catalogue) -----------------------------------------------

from aeroservo.pipeline import catalogue  # noqa: E402


def test_every_table_record_is_consistent():
    for table in catalogue.TABLES:
        assert table.figure is None or table.id.startswith(table.figure + "_"), table.id
        assert (table.builder is None) == (table.fidelity is None), table.id
        assert table.builder is None or table.builder in evaluation.BUILDERS, table.id
        # a table is made after the ones it reads (claim_tables builds in catalogue order)
        assert all(catalogue.TABLE_IDS.index(r) < catalogue.TABLE_IDS.index(table.id) for r in table.reads), table.id


def test_a_study_writes_its_figures_tables_what_they_read_and_their_jobs_siblings():
    assert catalogue.study_tables({"fig08"}) == ("fig07_airfoil_history", "fig08_poles_zeros", "fig09_root_locus")
    assert catalogue.study_tables({"fig03"}) == ("fig03_cost", "fig03_open_loop_boundaries")  # not fig05's grid
    assert catalogue.study_tables({"fig01"}, every=True) == catalogue.TABLE_IDS
    assert set(catalogue.study_tables({"fig06"})) == {t.id for t in catalogue.TABLES if t.figure == "fig06"}


def test_the_builders_make_the_catalogues_tables_at_each_fidelity():
    case = Case.from_config(CONFIG)
    screen, full = evaluation.tables_at(case, "screen"), evaluation.tables_at(case, "full")
    assert set(full) - set(screen) == set(catalogue.FINAL_DESIGN_TABLES)
    assert set(catalogue.HISTORY_TABLES.values()) <= set(screen)
    assert {check_table_id(name) for name in full} == set(full)
    with pytest.raises(ValueError, match="fidelity = 'medium'"):
        catalogue.builder_groups("medium")
