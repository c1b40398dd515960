"""Theodorsen's aerodynamics against tabulated values, identities and limits."""
import numpy as np
import pytest

from aeroservo.physics.theodorsen import JONES_WAGNER, WagnerApproximation, section_loads, t_functions, theodorsen_function

# Values at c = 0.6, a = -0.4 (paper/model.md §17, from Theodorsen's formulas).
TABULATED = dict(T1=-0.072956, T2=-0.108971, T3=-0.021994, T4=-0.447295, T5=-0.609673, T7=0.013462,
                 T8=0.097710, T9=0.174792, T10=1.727295, T11=0.934541, T12=0.039951, T13=0.029747,
                 T14=-0.0575)


@pytest.mark.parametrize("name", sorted(TABULATED))
def test_t_functions_match_tabulated_values(name):
    assert getattr(t_functions(0.6, -0.4), name) == pytest.approx(TABULATED[name], abs=1e-6)


@pytest.mark.parametrize("c", [-0.5, 0.0, 0.3, 0.6, 0.9])
def test_t_function_identities(c):
    t = t_functions(c, -0.4)
    s = np.sqrt(1 - c * c)
    # steady flap lift slope 2 T10 and the quarter-chord moment -(T4 + T10)/2 = -(1 + c) s / 2
    assert -(t.T4 + t.T10) / 2 == pytest.approx(-(1 + c) * s / 2, rel=1e-12)
    # T9 carries s^3 (the copied-homework bug has s^1)
    assert t.T9 == pytest.approx(0.5 * (s**3 / 3 + (-0.4) * t.T4), rel=1e-12)
    # the apparent-mass matrix is symmetric (2 T13 = -(T7 + (c - a) T1)) and positive definite
    M = section_loads(-0.4, c).M_nc
    np.testing.assert_allclose(M, M.T, atol=1e-14)
    assert np.all(np.linalg.eigvalsh(M) > 0)


def test_flap_at_trailing_edge_limit_vanishes():
    t = t_functions(1 - 1e-12, 0.0)
    assert abs(t.T10) < 1e-5 and abs(t.T4) < 1e-5


def test_theodorsen_function_limits_and_known_value():
    assert theodorsen_function(1e-6) == pytest.approx(1.0, abs=1e-4)
    assert theodorsen_function(1e4) == pytest.approx(0.5, abs=1e-4)
    # Bisplinghoff, Ashley & Halfman table: C(0.5) = 0.5979 - 0.1507 i
    assert theodorsen_function(0.5) == pytest.approx(0.5979 - 0.1507j, abs=2e-4)
    # F decreases monotonically from 1 to 1/2 and G stays negative
    C = theodorsen_function(np.geomspace(1e-3, 1e2, 200))
    assert np.all(np.diff(C.real) < 0) and np.all(C.imag < 0)


def test_theodorsen_function_rejects_non_positive_k():
    with pytest.raises(ValueError, match="reduced frequency"):
        theodorsen_function([0.1, 0.0])


def test_jones_approximation_is_close_to_exact_c_of_k():
    k = np.geomspace(0.01, 5, 100)
    err = np.abs(JONES_WAGNER.lift_deficiency(1j * k) - theodorsen_function(k))
    assert err.max() < 0.02
    assert JONES_WAGNER.wagner(0.0) == pytest.approx(0.5)
    assert JONES_WAGNER.wagner(1e6) == pytest.approx(1.0)


@pytest.mark.parametrize("kwargs, key", [
    (dict(amplitudes=(0.5,), lags=(0.1, 0.2)), "as many"),
    (dict(amplitudes=(0.5,), lags=(-0.1,)), "lags must be > 0"),
    (dict(amplitudes=(0.7, 0.6), lags=(0.1, 0.2)), "sum"),
])
def test_invalid_wagner_approximation_rejected(kwargs, key):
    with pytest.raises(ValueError, match=key):
        WagnerApproximation(**kwargs)


@pytest.mark.parametrize("c, a", [(1.0, 0.0), (0.5, -1.0), (0.5, 1.2)])
def test_invalid_geometry_rejected_naming_it(c, a):
    with pytest.raises(ValueError, match="must satisfy -1"):
        t_functions(c, a)
