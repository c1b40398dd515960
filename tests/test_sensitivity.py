"""Optimal sensitivity derivatives of the stability index against finite differences (Eqs. 15-23)."""
import dataclasses

import numpy as np
import pytest

from aeroservo import Aircraft, Airfoil, PolynomialStateSpace
from aeroservo.design.control import lqr_design
from aeroservo.design.sensitivity import (IndexGradient, index_and_gradient, indices_and_gradients, ks_sensitivity,
                                   law_sensitivity)

AIRFOIL_DESIGN = {"a_e": -0.4, "U_des": 6.0}
AIRCRAFT_DESIGN = {"a_e": -0.4, "x_bar": 5.0, "U_des": 6.0, "Q_theta": 1.0}
CASES = ([(Airfoil(), AIRFOIL_DESIGN, U) for U in (5.0, 7.0, 8.0)]
         + [(Aircraft(), AIRCRAFT_DESIGN, U) for U in (4.0, 5.0, 6.0)])
IDS = [f"{type(m).__name__}-U{U:g}" for m, _, U in CASES]


def _shifted(design, p, h):
    d = dict(design)
    d[p] += h
    return d


def _richardson(f, x_design, p, rel=1e-4):
    """Central difference with one Richardson step (error O(h^4)); every f call re-synthesises the law."""
    h = rel * max(1.0, abs(x_design[p]))

    def central(step):
        return (f(_shifted(x_design, p, step)) - f(_shifted(x_design, p, -step))) / (2 * step)

    return (4 * central(h / 2) - central(h)) / 3


@pytest.mark.parametrize("model, design, U", CASES, ids=IDS)
def test_index_gradient_matches_finite_differences(model, design, U):
    r = index_and_gradient(model, design, U)
    assert r.status == "ok", r.message
    assert set(r.gradient) == set(design)
    for p in design:
        fd = _richardson(lambda d: index_and_gradient(model, d, U).F, design, p)
        assert r.gradient[p] == pytest.approx(fd, rel=1e-5), p


@pytest.mark.parametrize("model, design, U", [CASES[1], CASES[4]], ids=[IDS[1], IDS[4]])
def test_index_gradient_with_a_numeric_time_scale_matches_finite_differences(model, design, U):
    """The weighting transform with omega_ref = 10 rad/s (neither named convention)."""
    r = index_and_gradient(model, design, U, weighting=10.0)
    assert r.status == "ok", r.message
    for p in design:
        fd = _richardson(lambda d: index_and_gradient(model, d, U, weighting=10.0).F, design, p)
        assert r.gradient[p] == pytest.approx(fd, rel=1e-5), p


@pytest.mark.parametrize("model, design, U", CASES, ids=IDS)
def test_dominant_eigenvalue_derivative_matches_finite_differences(model, design, U):
    r = index_and_gradient(model, design, U)
    i = int(np.argmax(r.weights))
    lam0 = r.eigenvalues[i]

    def tracked(d):
        ev = index_and_gradient(model, d, U).eigenvalues
        return ev[np.argmin(np.abs(ev - lam0))]

    for p in design:
        fd = _richardson(tracked, design, p)
        # absolute floor: the eigenvalues of ||A|| ~ 1e5 1/s matrices carry ~1e-11 of roundoff,
        # which the difference quotient (h ~ 1e-4) turns into ~1e-7 1/s per unit
        assert abs(r.eigenvalue_gradient[p][i] - fd) <= 1e-5 * abs(fd) + 1e-7, (p, r.eigenvalue_gradient[p][i], fd)


@pytest.mark.parametrize("weighting", ["omega_h", "seconds", 10.0])
def test_law_is_the_control_modules_law(weighting):
    ac = Aircraft()
    design = {"a_e": -0.3, "x_bar": 4.5, "U_des": 5.5, "Q_theta": 2.0}
    law = law_sensitivity(ac, design, weighting=weighting)
    ref = lqr_design(ac.with_(a_e=-0.3, x_bar=4.5), 5.5, Q={"theta": 2.0}, weighting=weighting)
    assert law.ok and ref.ok
    np.testing.assert_allclose(law.G, ref.G, rtol=1e-9, atol=1e-12 * np.abs(ref.G).max())


def test_b_depends_on_structure_and_is_used():
    """The paper assumed B != B(p); with h at the shear centre (the default) dB/da_e and dB/dx_bar are not zero."""
    law = law_sensitivity(Aircraft(), AIRCRAFT_DESIGN)
    assert np.abs(law.dB["a_e"]).max() > 0 and np.abs(law.dB["x_bar"]).max() > 0
    assert np.abs(law.dB["U_des"]).max() == 0 and np.abs(law.dB["Q_theta"]).max() == 0


@pytest.mark.parametrize("model, design", [(Airfoil(), AIRFOIL_DESIGN), (Aircraft(), AIRCRAFT_DESIGN),
                                           (Airfoil(), {"a_e": -0.2, "U_des": 5.5})])
@pytest.mark.parametrize("rho", [0.5, 1.0, 4.0])
def test_index_bounds_eq16(model, design, rho):
    for r in indices_and_gradients(model, design, range(1, 11), rho=rho):
        n = r.eigenvalues.size
        assert r.sigma_max <= r.F <= r.sigma_max + np.log(n) / rho + 1e-12
        assert r.sigma_max == pytest.approx(r.eigenvalues.real.max())
        assert r.weights.sum() == pytest.approx(1.0)


def test_many_speeds_equal_single_calls():
    many = indices_and_gradients(Airfoil(), AIRFOIL_DESIGN, [2.0, 6.0, 9.0])
    for r in many:
        one = index_and_gradient(Airfoil(), AIRFOIL_DESIGN, r.U)
        assert one.F == r.F and one.gradient == r.gradient


def test_time_unit_omega_h_is_a_rescaling():
    """F in omega_h t with rho equals F in seconds with rho/omega_h, divided by omega_h."""
    af = Airfoil()
    w = af.time_scale
    a = index_and_gradient(af, AIRFOIL_DESIGN, 7.0, time_unit="omega_h", rho=1.0)
    b = index_and_gradient(af, AIRFOIL_DESIGN, 7.0, time_unit="seconds", rho=1.0 / w)
    assert a.F == pytest.approx(b.F / w, rel=1e-12)
    for p in AIRFOIL_DESIGN:
        assert a.gradient[p] == pytest.approx(b.gradient[p] / w, rel=1e-10)
    np.testing.assert_allclose(a.eigenvalues, b.eigenvalues / w)


@pytest.mark.parametrize("c", [0.01, 25.0])
def test_control_effort_scale_r_to_cr_is_q_to_q_over_c_for_the_index_and_its_gradient(c):
    """R -> c R and Q -> Q/c give the same law (Eqs. 7-9), so the same F_s and dF_s/dp (Eqs. 21-23)."""
    af = Airfoil()
    n = len(af.coefficients().output_names)
    scaled = index_and_gradient(af, AIRFOIL_DESIGN, 7.0, R=c)
    same = index_and_gradient(af, AIRFOIL_DESIGN, 7.0, Q=np.eye(n) / c, R=1.0)
    plain = index_and_gradient(af, AIRFOIL_DESIGN, 7.0)
    assert scaled.status == same.status == "ok"
    assert scaled.F == pytest.approx(same.F, abs=1e-9) and abs(scaled.F - plain.F) > 1e-3
    for p in AIRFOIL_DESIGN:
        assert scaled.gradient[p] == pytest.approx(same.gradient[p], rel=1e-6, abs=1e-9), p


def test_overflow_free_index():
    ev = np.array([800.0 + 1j, 799.0, -5.0])
    r = ks_sensitivity(np.diag(ev.real), {}, rho=1.0)
    assert np.isfinite(r.F) and r.F == pytest.approx(800.0 + np.log(1 + np.exp(-1.0) + np.exp(-805.0)))


def _rotation_blocks(p):
    """Block-diagonal real matrix with eigenvalues p +- 2i, -1 +- 5i and -3 (a synthetic spectrum)."""
    A = np.zeros((5, 5))
    A[:2, :2] = [[p, 2.0], [-2.0, p]]
    A[2:4, 2:4] = [[-1.0, 5.0], [-5.0, -1.0]]
    A[4, 4] = -3.0
    return A


def test_pairs_once_index_and_gradient_on_a_synthetic_spectrum():
    """One term per mode: F = ln(e^p + e^-1 + e^-3) and dF/dp = e^p / (e^p + e^-1 + e^-3), where
    every eigenvalue gives ln(2 e^p + 2 e^-1 + e^-3); both gradients match finite differences."""
    p, h = -0.5, 1e-5
    dA = {"p": np.diag([1.0, 1.0, 0.0, 0.0, 0.0])}
    terms = {"pairs_once": (1.0, 1.0, 1.0), "all_eigenvalues": (2.0, 2.0, 1.0)}
    for ks_set, (a, b, c) in terms.items():
        r = ks_sensitivity(_rotation_blocks(p), dA, ks_set=ks_set)
        total = a * np.exp(p) + b * np.exp(-1.0) + c * np.exp(-3.0)
        assert r.status == "ok", r.message
        assert r.F == pytest.approx(np.log(total), abs=1e-12)
        assert r.gradient["p"] == pytest.approx(a * np.exp(p) / total, rel=1e-10)
        fd = (ks_sensitivity(_rotation_blocks(p + h), dA, ks_set=ks_set).F
              - ks_sensitivity(_rotation_blocks(p - h), dA, ks_set=ks_set).F) / (2 * h)
        assert r.gradient["p"] == pytest.approx(fd, rel=1e-8)
    assert ks_sensitivity(_rotation_blocks(p), dA, ks_set="pairs_once").weights.sum() == pytest.approx(1.0)


@pytest.mark.parametrize("model, design, U", [CASES[1], CASES[4], CASES[5]], ids=[IDS[1], IDS[4], IDS[5]])
def test_pairs_once_gradient_matches_finite_differences(model, design, U):
    r = index_and_gradient(model, design, U, ks_set="pairs_once")
    assert r.status == "ok", r.message
    # the two sets differ by the upper-half-plane terms: sum_all = sum_once + sum over Im > 0
    ev = r.eigenvalues
    once = np.exp(ev.real[ev.imag >= 0] - r.sigma_max).sum()
    upper = np.exp(ev.real[ev.imag > 0] - r.sigma_max).sum()
    F_all = index_and_gradient(model, design, U).F
    assert F_all - r.F == pytest.approx(np.log((once + upper) / once), abs=1e-12)
    for p in design:
        fd = _richardson(lambda d: index_and_gradient(model, d, U, ks_set="pairs_once").F, design, p)
        assert r.gradient[p] == pytest.approx(fd, rel=1e-5), p


# ------------------------------------------------------------------------------------------
# Trouble is reported, not raised
# ------------------------------------------------------------------------------------------


class _StubModel:
    """A two-state 'airfoil' whose matrices are given directly (for constructed cases)."""

    time_scale = 1.0

    def __init__(self, A0_of_ae, B):
        self._A0, self._B = A0_of_ae, np.asarray(B, dtype=float)

    def coefficients(self, a_e=0.0):
        A0 = self._A0(a_e)
        Z = np.zeros_like(A0, dtype=float)
        return PolynomialStateSpace(A0, Z, Z, self._B.astype(A0.dtype), np.eye(2), ("x1", "x2"), ("x1", "x2"))


def test_defective_eigenvalue_is_reported():
    # A(a_e) = [[-1, 1], [a_e, -1]]: a Jordan block at a_e = 0, eigenvalues -1 +- sqrt(a_e)
    stub = _StubModel(lambda a: np.array([[-1.0, 1.0], [a, -1.0]]), [[0.0], [1.0]])
    r = index_and_gradient(stub, {"a_e": 0.0, "U_des": 1.0}, 1.0, Q=np.zeros((2, 2)), weighting="seconds")
    assert r.status == "defective_eigenvalue"
    assert np.isfinite(r.F) and r.F == pytest.approx(-1.0 + np.log(2.0), abs=1e-6)
    assert all(np.isnan(v) for v in r.gradient.values())
    assert "lambda = -1" in r.message
    # away from the coalescence the same stub is fine, and matches FD
    ok = index_and_gradient(stub, {"a_e": 0.25, "U_des": 1.0}, 1.0, Q=np.zeros((2, 2)), weighting="seconds")
    assert ok.status == "ok"
    fd = _richardson(lambda d: index_and_gradient(stub, d, 1.0, Q=np.zeros((2, 2)), weighting="seconds").F,
                     {"a_e": 0.25, "U_des": 1.0}, "a_e")
    assert ok.gradient["a_e"] == pytest.approx(fd, rel=1e-6)


def test_defective_eigenvalue_without_weight_is_ignored():
    # Jordan block far in the left half-plane: weight exp(-200) in the KS sum
    A = np.diag([-1.0, -201.0, -201.0])
    A[1, 2] = 1.0
    dA = {"p": np.eye(3)}
    r = ks_sensitivity(A, dA)
    assert r.status == "ok" and r.gradient["p"] == pytest.approx(1.0)
    A[0, 0] = -201.0 + 1e-300  # now the defective pair carries the weight
    A[1, 1] = A[2, 2] = -1.0
    assert ks_sensitivity(A, dA).status == "defective_eigenvalue"


def test_lqr_failure_is_reported():
    # unstable mode x1 that the input cannot reach
    stub = _StubModel(lambda a: np.array([[1.0 + 0 * a, 0.0], [0.0, -1.0]]), [[0.0], [1.0]])
    r = index_and_gradient(stub, {"a_e": 0.0, "U_des": 1.0}, 1.0, weighting="seconds")
    assert r.status == "lqr_failed" and np.isnan(r.F)
    assert all(np.isnan(v) for v in r.gradient.values())
    assert "uncontrollable_unstable_mode" in r.message


@pytest.mark.parametrize("kwargs, key", [
    ({"design": {"a_e": -0.4}}, "U_des"),
    ({"design": {"a_e": -0.4, "U_des": 6.0, "x_bar": 5.0}}, "design keys"),
    ({"design": {"a_e": -1.2, "U_des": 6.0}}, "a_e"),
    ({"time_unit": "minutes"}, "time_unit"),
    ({"rho": 0.0}, "rho"),
    ({"U": -1.0}, "U"),
    ({"weighting": "hours"}, "weighting"),
    ({"ks_set": "pairs"}, "ks_set"),
])
def test_invalid_input_raises(kwargs, key):
    args = {"design": AIRFOIL_DESIGN, "U": 6.0, **kwargs}
    design, U = args.pop("design"), args.pop("U")
    with pytest.raises(ValueError, match=key):
        index_and_gradient(Airfoil(), design, U, **args)


def test_result_type():
    r = index_and_gradient(Airfoil(), AIRFOIL_DESIGN, 6.0)
    assert isinstance(r, IndexGradient) and r.ok
    with pytest.raises(dataclasses.FrozenInstanceError):
        r.F = 0.0  # frozen


# ------------------------------------------------------------------------------------------
# Semisimple repeated eigenvalues that no parameter moves (Roger's lag poles, paper/model.md §13)
# ------------------------------------------------------------------------------------------

@pytest.mark.parametrize("n, density", [(0, 0.0), (1, 0.0), (6, 0.1), (18, 0.05), (18, 0.15), (40, 0.03)])
def test_eigenvalue_clusters_are_the_graph_s_connected_components(n, density):
    # chains as long as the matrix must be joined whole; scipy's sparse graph is the truth
    from scipy.sparse.csgraph import connected_components

    from aeroservo.design import sensitivity

    rng = np.random.default_rng(n)
    close = rng.random((n, n)) < density
    close = close | close.T
    if n > 2:
        chain = rng.permutation(n)[: n // 2]
        close[chain[:-1], chain[1:]] = close[chain[1:], chain[:-1]] = True
    count, label = connected_components(close, directed=False) if n else (0, np.array([], int))
    want = [np.flatnonzero(label == k) for k in range(count)]
    want = [g for g in want if g.size > 1]
    got = sensitivity._clusters(close)
    assert [g.tolist() for g in got] == [g.tolist() for g in want]


_S0 = np.array([[1.0, 0.3, -0.2, 0.5], [0.1, 1.0, 0.4, -0.3], [-0.4, 0.2, 1.0, 0.1], [0.2, -0.5, 0.3, 1.0]])
_S1 = np.array([[0.0, 0.2, 0.1, 0.0], [0.3, 0.0, 0.0, 0.1], [0.0, -0.2, 0.0, 0.4], [0.1, 0.0, -0.3, 0.0]])


def _semisimple(p, moving=(-1.5, -3.0)):
    """``S(p) diag(-1, -1, m1 + 0.5 p, m2 - p) S(p)^-1``: a double eigenvalue -1 that stays put while
    its eigenvectors (``S(p) = S0 + p S1``) and the other two eigenvalues move with ``p``."""
    S = _S0 + p * _S1
    D = np.diag(np.array([-1.0, -1.0, moving[0] + 0.5 * p, moving[1] - p], dtype=np.result_type(p, float)))
    return S @ D @ np.linalg.inv(S)


def _complex_step(f, p, h=1e-30):
    return np.imag(f(p + 1j * h)) / h


@pytest.mark.parametrize("moving", [(-1.5, -3.0), (-1.0 - 3e-8, -3.0)], ids=["apart", "next_to_it"])
def test_constant_semisimple_repeated_eigenvalue_has_derivative_zero(moving):
    """Today the double eigenvalue stopped the KS gradient (``defective_eigenvalue``); it is
    semisimple and constant, so its derivative is zero and F_s's gradient is that of the others,
    as finite differences confirm. ``next_to_it``: a simple eigenvalue 3e-8 from the pair (closer
    than SEPARATION_RTOL ||A||) keeps its own derivative."""
    p0 = 0.1
    A = _semisimple(p0, moving)
    dA = {"p": _complex_step(lambda p: _semisimple(p, moving), p0)}
    r = ks_sensitivity(A, dA, rho=1.0)
    assert r.status == "ok", r.message
    assert r.constant_repeated == 2
    repeated = np.abs(r.eigenvalues + 1.0) < 1e-9
    assert repeated.sum() == 2 and r.weights[repeated].min() > 0.1  # the pair dominates the KS sum
    np.testing.assert_array_equal(r.eigenvalue_gradient["p"][repeated], 0.0)
    h = 1e-5
    fd = (ks_sensitivity(_semisimple(p0 + h, moving), {}).F - ks_sensitivity(_semisimple(p0 - h, moving), {}).F) / (2 * h)
    assert r.gradient["p"] == pytest.approx(fd, rel=1e-6, abs=1e-9)
    # the moving eigenvalues' derivatives are +0.5 and -1
    moved = r.eigenvalue_gradient["p"][~repeated]
    np.testing.assert_allclose(np.sort(moved.real), [-1.0, 0.5], atol=1e-7)


def test_repeated_eigenvalue_that_moves_is_still_defective():
    """diag(-1 + p, -1 - p, -3) at p = 0: semisimple but split by p, so not differentiable."""
    A = np.diag([-1.0, -1.0, -3.0])
    r = ks_sensitivity(A, {"p": np.diag([1.0, -1.0, 0.0])})
    assert r.status == "defective_eigenvalue" and r.constant_repeated == 0
    # the same double eigenvalue with a perturbation that leaves it alone is constant
    r = ks_sensitivity(A, {"p": np.diag([0.0, 0.0, 1.0])})
    assert r.status == "ok" and r.constant_repeated == 2 and r.gradient["p"] == pytest.approx(r.weights[2])


def test_constant_jordan_block_is_still_defective():
    """A Jordan block is not semisimple: flagged even when the perturbation does not touch it."""
    A = np.array([[-1.0, 1.0, 0.0], [0.0, -1.0, 0.0], [0.0, 0.0, -2.0]])
    r = ks_sensitivity(A, {"p": np.diag([0.0, 0.0, 1.0])})
    assert r.status == "defective_eigenvalue" and r.constant_repeated == 0


# ------------------------------------------------------------------------------------------
# plunge_reference = mid_chord: B independent of p, as the paper's Eq. 23 has it (paper/model.md §16.16)
# ------------------------------------------------------------------------------------------

MID = [(Airfoil(plunge_reference="mid_chord"), AIRFOIL_DESIGN, 7.0),
       (Aircraft(airfoil=Airfoil(plunge_reference="mid_chord")), AIRCRAFT_DESIGN, 5.0)]


@pytest.mark.parametrize("model, design, U", MID, ids=["airfoil", "aircraft"])
def test_mid_chord_plunge_drops_db_dp_and_still_matches_finite_differences(model, design, U):
    law = law_sensitivity(model, design)
    scale = np.abs(law.coefficients.B).max()
    for p in design:
        assert np.abs(law.dB[p]).max() <= 1e-12 * scale, p  # today 5580 for a_e (airfoil)
    r = index_and_gradient(model, design, U)
    assert r.status == "ok", r.message
    for p in design:
        fd = _richardson(lambda d: index_and_gradient(model, d, U).F, design, p)
        assert r.gradient[p] == pytest.approx(fd, rel=1e-5), p
