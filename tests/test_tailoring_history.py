"""The typed tailoring history (aeroservo.design.tailoring_history): its table form, read back, and its accessors."""
import io
from pathlib import Path

import numpy as np
import pandas as pd
import pytest

from aeroservo import Airfoil
from aeroservo.physics.stability import Crossing
from aeroservo.design.tailoring import tailor
from aeroservo.design.tailoring_history import RECORD_COLUMNS, SPEED_QUANTITIES, CycleCrossing, TailoringHistory
from aeroservo.workflow.adapter import FLOAT_FORMAT

ROOT = Path(__file__).resolve().parents[1]
REFERENCE = ROOT / "results" / "reference" / "data"
START = {"a_e": -0.4, "U_des": 6.0}
SETTINGS = {"speeds": list(range(2, 11)), "parameters": ["a_e", "U_des"],
            "bounds": {"a_e": [-0.6, 0.2], "U_des": [3.0, 9.0]}, "move_limits": {"a_e": 0.02, "U_des": 0.25},
            "max_cycles": 2, "weighting": "omega_h", "time_unit": "seconds"}


@pytest.fixture(scope="module")
def run():
    return tailor(Airfoil(), START, SETTINGS)


def _written(frame: pd.DataFrame) -> str:
    return frame.to_csv(index=False, float_format=FLOAT_FORMAT)


def test_a_runs_table_form_reads_back_to_itself(run):
    frame = run.history
    pd.testing.assert_frame_equal(TailoringHistory.from_frame(frame).frame(), frame, check_exact=True)
    assert run.tailoring_history.frame().equals(frame)
    stopped = run.tailoring_history.with_stop_reason(run.stop_reason).frame()
    assert list(stopped.columns) == [*frame.columns, "stop_reason"]
    assert list(stopped["stop_reason"]) == ["", "", "max_cycles"]
    pd.testing.assert_frame_equal(TailoringHistory.from_frame(stopped).frame(), stopped, check_exact=True)


def test_a_runs_csv_reads_back_to_itself(run):
    text = _written(run.tailoring_history.with_stop_reason(run.stop_reason).frame())
    read = pd.read_csv(io.StringIO(text))
    assert read["note"].isna().all() and read["stop_reason"].isna().sum() == 2  # empty text reads back as NaN
    back = TailoringHistory.from_frame(read)
    pd.testing.assert_frame_equal(back.frame(), read, check_exact=True)
    assert _written(back.frame()) == text
    assert back.text("note") == ("", "", "") and back.stop_reason == "max_cycles"


@pytest.mark.parametrize("name", ["fig07_airfoil_history", "fig10_aircraft_history"])
@pytest.mark.parametrize("read_csv", [{}, {"float_precision": "round_trip"}])
def test_the_reference_histories_read_back_to_themselves(name, read_csv):
    path = REFERENCE / f"{name}.csv"
    read = pd.read_csv(path, **read_csv)
    back = TailoringHistory.from_frame(read)
    pd.testing.assert_frame_equal(back.frame(), read, check_exact=True)
    if read_csv:  # pandas' default parser is off by a few ulps in the 15th digit: it cannot write the same text
        assert _written(back.frame()) == path.read_text()
    assert back.speeds == tuple(float(u) for u in range(2, 11))
    assert back.parameters == (("a_e", "U_des") if name.startswith("fig07") else ("a_e", "x_bar", "U_des", "Q_theta"))
    assert back.stop_reason == read["stop_reason"].iloc[-1]


def test_the_accessors_read_the_runs_values(run):
    h, frame = run.tailoring_history, run.history
    np.testing.assert_array_equal(h.F_s(7), frame["F_s(U=7) [-]"].to_numpy())
    np.testing.assert_array_equal(h.sigma_max(7.0), frame["sigma_max(U=7) [1/s]"].to_numpy())
    critical = h.critical(9)
    np.testing.assert_array_equal(critical.imag, frame["critical_imag(U=9) [1/s]"].to_numpy())
    assert critical.kind == tuple(frame["critical_kind(U=9)"])
    assert h.state(9) == tuple(frame["state(U=9)"])
    np.testing.assert_array_equal(h.dF_s(5, "U_des"), frame["dF_s(U=5)/dU_des"].to_numpy())
    np.testing.assert_array_equal(h.objective_U, frame["objective_U [-]"].to_numpy())
    np.testing.assert_array_equal(h.values("a_e"), frame["a_e"].to_numpy())
    assert h.final_design == run.final_design and h.parameters == ("a_e", "U_des")
    assert h.text("lp_status") == tuple(frame["lp_status"])
    assert all(isinstance(c, CycleCrossing) for c in h.crossings(2))
    assert "; ".join(f"{c.kind} {c.direction} {c.U:.4f}" for c in h.crossings(2)) == frame["crossings"].iloc[2]


def test_a_speed_not_in_the_run_is_refused_naming_the_run_speeds(run):
    h = run.tailoring_history
    for read in (h.F_s, h.sigma_max, h.critical, h.state, lambda U: h.dF_s(U, "a_e")):
        with pytest.raises(KeyError, match=r"no speed U = 9\.5: its speeds are \[2\.0, 3\.0, .*, 10\.0\]"):
            read(9.5)
    with pytest.raises(KeyError, match=r"no sensitivities to 'Q_theta'"):
        h.dF_s(7, "Q_theta")
    with pytest.raises(KeyError, match=r"no design parameter 'x_bar': its design keys are \['a_e', 'U_des'\]"):
        h.values("x_bar")
    with pytest.raises(KeyError, match="no cycle 7"):
        h.crossings(7)


def test_crossings_are_written_as_text_and_parsed_back():
    rows = [{"cycle": 0, "design": {"a_e": -0.4}, "per_speed": {}, "dF_s": {}, "steps": {},
             "crossings": [Crossing(7.04, "flutter", "onset", 1.3), Crossing(8.1, "divergence", "recovery", 0.0)]},
            {"cycle": 1, "design": {"a_e": -0.38}, "per_speed": {}, "dF_s": {}, "steps": {}, "crossings": []}]
    h = TailoringHistory.from_cycles([], [], rows)
    frame = h.frame()
    assert list(frame["crossings"]) == ["flutter onset 7.0400; divergence recovery 8.1000", ""]
    back = TailoringHistory.from_frame(frame)
    assert back.crossings(0) == (("flutter", "onset", 7.04), ("divergence", "recovery", 8.1)) and back.crossings(1) == ()
    missing = TailoringHistory.from_frame(pd.DataFrame({"cycle": [0], "crossings": [np.nan]}))
    assert missing.crossings(0) == () and missing.frame()["crossings"].isna().all()
    with pytest.raises(ValueError, match="crossings item"):
        TailoringHistory.from_frame(pd.DataFrame({"cycle": [0], "crossings": ["flutter onset"]}))


def test_a_partial_table_reads_back_and_names_what_it_lacks():
    frame = pd.DataFrame({"cycle": [0, 1], "a_e": [-0.4, -0.38], "F_s(U=7) [-]": [0.3, -0.1],
                          "F_s(U=8) [-]": [0.5, 0.2], "objective_U [-]": [7.0, 8.0]})
    h = TailoringHistory.from_frame(frame)
    pd.testing.assert_frame_equal(h.frame(), frame)
    assert h.speeds == (7.0, 8.0) and h.parameters == () and list(h.design) == ["a_e"]
    with pytest.raises(KeyError, match="no sigma_max columns"):
        h.sigma_max(7)
    with pytest.raises(KeyError, match="'stable_up_to \\[-\\]'"):
        h.stable_up_to


@pytest.mark.parametrize("frame, message", [
    (pd.DataFrame({"a_e": [0.0]}), "'cycle' column"),
    (pd.DataFrame({"cycle": [0], "F_s(U=7)": [0.1]}), r"must be 'F_s\(U=<u>\) \[-\]'"),
    (pd.DataFrame({"cycle": [0], "F_s(U=7.0) [-]": [0.1]}), "written as"),
    (pd.DataFrame({"cycle": [0], "F_s(U=7) [-]": [0.1], "F_s(U=8) [-]": [0.1], "sigma_max(U=7) [1/s]": [0.1]}),
     "not at"),
])
def test_a_malformed_table_is_refused(frame, message):
    with pytest.raises(ValueError, match=message):
        TailoringHistory.from_frame(frame)


def test_the_column_spec():
    assert list(SPEED_QUANTITIES) == ["F_s", "sigma_max", "critical_imag", "critical_kind", "state", "dF_s"]
    assert RECORD_COLUMNS["objective_U"] == "objective_U [-]" and RECORD_COLUMNS["stop_reason"] == "stop_reason"
