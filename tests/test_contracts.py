"""Tests for the data contracts (aeroservo.contracts): each builder read back by its parser."""
import dataclasses
from pathlib import Path

import pytest
import yaml

from aeroservo import claims, evaluation
from aeroservo.cases import Case
from aeroservo.catalogue import CLOSED_LOOP_TABLES, TABLE_IDS, check_table_id, closed_loop_table_id, udes_label
from aeroservo.contracts import (find_speed_column, format_crossings, parse_crossings, speed_column, speed_columns,
                                 unstable_step)
from aeroservo.stability import Crossing

CONFIG = yaml.safe_load((Path(__file__).resolve().parents[1] / "workflow" / "config" / "config.yaml").read_text())

HISTORY_COLUMNS = ["cycle", "a_e", "F_s(U=4) [-]", "F_s(U=10) [-]", "F_s(U=4.5) [-]", "sigma_max(U=4) [1/s]",
                   "state(U=4)", "dF_s(U=4)/da_e", "dF_s(U=4)/dU_des", "dF_s(U=10)/da_e", "objective_U [-]"]


def test_speed_column_names():
    assert speed_column("F_s", 7.0) == "F_s(U=7) [-]"
    assert speed_column("sigma_max", 6.5) == "sigma_max(U=6.5) [1/s]"
    assert speed_column("state", 5) == "state(U=5)"
    assert speed_column("dF_s", 7.0, "Q_theta") == "dF_s(U=7)/dQ_theta"


@pytest.mark.parametrize("quantity, parameter", [("F_S", None), ("dF_s", None), ("F_s", "a_e")])
def test_speed_column_rejects_bad_input(quantity, parameter):
    with pytest.raises(ValueError, match="quantity|parameter"):
        speed_column(quantity, 7.0, parameter)


def test_speed_columns_sorted_by_speed_and_selective():
    assert speed_columns(HISTORY_COLUMNS, "F_s") == {4.0: "F_s(U=4) [-]", 4.5: "F_s(U=4.5) [-]",
                                                     10.0: "F_s(U=10) [-]"}
    assert speed_columns(HISTORY_COLUMNS, "dF_s", "a_e") == {4.0: "dF_s(U=4)/da_e", 10.0: "dF_s(U=10)/da_e"}
    assert speed_columns(HISTORY_COLUMNS, "sigma_max") == {4.0: "sigma_max(U=4) [1/s]"}


@pytest.mark.parametrize("U", [4.0, 4.5, 10.0, 6.25])
def test_builder_read_back(U):
    columns = [speed_column(q, U) for q in ("F_s", "sigma_max", "state")] + [speed_column("dF_s", U, "x_bar")]
    assert find_speed_column(columns, "F_s", U) == columns[0]
    assert find_speed_column(columns, "dF_s", U, "x_bar") == columns[3]


def test_find_speed_column_missing():
    with pytest.raises(KeyError, match=r"F_s\(U=9\) \[-\]"):
        find_speed_column(HISTORY_COLUMNS, "F_s", 9.0)


def test_crossings_text_round_trip():
    cross = [Crossing(7.04, "flutter", "onset", 1.3), Crossing(8.1, "divergence", "recovery", 0.0)]
    text = format_crossings(cross)
    assert text == "flutter onset 7.0400; divergence recovery 8.1000"
    assert parse_crossings(text) == [("flutter", "onset", 7.04), ("divergence", "recovery", 8.1)]
    assert format_crossings([]) == "" and parse_crossings("") == [] and parse_crossings(float("nan")) == []


def test_parse_crossings_rejects_malformed():
    with pytest.raises(ValueError, match="crossings item"):
        parse_crossings("flutter onset")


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


# --- the catalogue of tables (aeroservo.catalogue) -----------------------------------------------

from aeroservo import catalogue  # noqa: E402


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
