"""Stability boundaries and the stability index, against analytic values and brute force."""
import dataclasses

import numpy as np
import pytest
from scipy import linalg
from scipy.optimize import linear_sum_assignment

from aeroservo import Aircraft, Airfoil
from aeroservo.design.control import lqr_design
from aeroservo.physics.models import PolynomialStateSpace
import aeroservo.physics.stability as stability
from aeroservo.physics.flutter import exact_flutter
from aeroservo.physics.stability import bialternate_sum, boundaries_table, ks_members, stability_boundaries, stability_index


def test_bialternate_sum_eigenvalues_are_pairwise_sums():
    A = np.random.default_rng(1).normal(size=(7, 7))
    lam = np.linalg.eigvals(A)
    want = (lam[:, None] + lam[None, :])[np.triu_indices(7, 1)]
    got = np.linalg.eigvals(bialternate_sum(A))
    r, c = linear_sum_assignment(np.abs(got[:, None] - want[None, :]))
    assert np.abs(got[r] - want[c]).max() < 1e-10


def test_bialternate_sum_is_its_definition_entry_by_entry_and_stacks():
    # (2A o I)[(p,q),(r,s)] = a_pr d_qs + d_pr a_qs - a_ps d_qr - d_ps a_qr over p > q, r > s
    rng = np.random.default_rng(3)
    A = rng.normal(size=(5, 5))
    pairs = list(zip(*np.tril_indices(5, -1)))
    d = np.eye(5)
    want = np.array([[A[p, r] * d[q, s] + d[p, r] * A[q, s] - A[p, s] * d[q, r] - d[p, s] * A[q, r]
                      for r, s in pairs] for p, q in pairs])
    assert np.array_equal(bialternate_sum(A), want)
    stack = rng.normal(size=(3, 5, 5))
    assert np.array_equal(bialternate_sum(stack), np.stack([bialternate_sum(M) for M in stack]))
    assert bialternate_sum(np.ones((1, 1))).shape == (0, 0)


@pytest.mark.parametrize("nonzero", ["rows", "columns", "full"])
def test_linear_pencil_roots_are_the_quadratics_determinant_zeros(nonzero):
    # M2 with two nonzero rows (or columns, or none zero): the pencil is m + 2 (or 2m) wide,
    # and its finite eigenvalues are exactly the m + rank(M2) roots of det(M0 + U M1 + U^2 M2)
    rng = np.random.default_rng(11)
    m = 6
    M0, M1, M2 = rng.normal(size=(3, m, m))
    if nonzero == "rows":
        M2[2:] = 0.0
    elif nonzero == "columns":
        M2[:, 2:] = 0.0
    L, R = stability._linear_pencil(M0, M1, M2)
    assert L.shape[0] == (2 * m if nonzero == "full" else m + 2)
    roots = linalg.eigvals(L, R)
    roots = roots[np.isfinite(roots)]
    assert roots.size == m + np.linalg.matrix_rank(M2)
    for U in roots:
        P = M0 + U * M1 + U * U * M2
        smallest = np.linalg.svd(P, compute_uv=False)[-1]
        assert smallest < 1e-10 * np.linalg.norm(P, 2)


def test_polishing_never_moves_a_candidate_below_the_floor():
    # a real eigenvalue U - 3e-8 crosses far below the floor (1e-5 at U_max = 10); a candidate
    # just above the floor must not be polished into that root
    U_max = 10.0
    floor = stability._floor(U_max)
    assert floor > 3e-8
    assert stability._polish(lambda U: np.array([[U - 3e-8]]), 1.2 * floor, 0.0, U_max) is None
    root, _, direction = stability._polish(lambda U: np.array([[U - 2 * floor]]), 1.9 * floor, 0.0, U_max)
    assert root == pytest.approx(2 * floor, rel=1e-9) and direction == "onset"


def test_stacked_eigvals_and_norms_equal_one_call_per_matrix():
    # stability_boundaries screens its candidates with one stacked eigvals: that must be the
    # same LAPACK result per matrix as one call each, bit for bit, on this machine
    cs = Aircraft(tail_ratio=0.5).coefficients()
    speeds = [0.5, 3.0, 7.25, 11.0]
    stacked = np.linalg.eigvals(np.stack([cs.A0 + U * cs.A1 + U * U * cs.A2 for U in speeds]))
    for U, ev in zip(speeds, stacked):
        assert np.array_equal(ev, np.linalg.eigvals(cs.A0 + U * cs.A1 + U * U * cs.A2).astype(complex))
    # and the matrix scale's three 2-norms from one stacked SVD, as one norm each
    norms = np.linalg.norm(np.stack([cs.A0, cs.A1, cs.A2]), 2, axis=(1, 2))
    assert list(norms) == [np.linalg.norm(M, 2) for M in (cs.A0, cs.A1, cs.A2)]


def test_hodges_pierce_divergence_is_sqrt_8():
    # Hodges & Pierce, Introduction to Structural Dynamics and Aeroelasticity, sec. 5.2 example
    omega_theta = 100.0
    section = Airfoil(mu=20.0, a=-0.2, x_alpha=0.1, r_alpha_sq=6 / 25, omega_h=0.4 * omega_theta,
                      omega_alpha=omega_theta, c=0.9)
    sb = stability_boundaries(section, 10.0)
    U_D = sb.first("divergence") * section.omega_h / omega_theta
    assert U_D == pytest.approx(np.sqrt(8.0), abs=1e-9)


@pytest.mark.parametrize("a_e", [-0.4, -0.3])
def test_default_airfoil_flutter_within_1_percent_of_exact_theodorsen(a_e):
    af = Airfoil(a_e=a_e)
    U_F = stability_boundaries(af, 15.0).first("flutter")
    exact = exact_flutter(af, U_max=15.0, flap="held").speed
    assert abs(U_F / exact - 1) < 0.01


def test_default_airfoil_matches_the_reference_table():
    # paper/model.md §17 (computed independently when the project started)
    table = {-0.6: (6.01, np.inf), -0.5: (5.92, np.inf), -0.4: (6.01, 14.14), -0.3: (6.37, 10.00),
             -0.2: (7.23, 8.16), -0.1: (8.98, 7.07), 0.0: (12.56, 6.32)}
    for a_e, (flutter, divergence) in table.items():
        sb = stability_boundaries(Airfoil(a_e=a_e), 14.5)
        assert sb.first("flutter") == pytest.approx(flutter, abs=0.006)
        assert sb.first("divergence") == pytest.approx(divergence, abs=0.006)


def _tracked_sweep_crossings(model, U_max, n=6000):
    """Brute force: sign changes of the sorted-real-part spectrum on a fine sweep."""
    cs = model.coefficients()
    U = np.linspace(U_max / n, U_max, n)
    counts = (np.linalg.eigvals(cs.A(U)).real > 0).sum(axis=1)
    return U[1:][np.diff(counts) != 0], np.diff(counts)[np.diff(counts) != 0]


@pytest.mark.parametrize("model", [
    Aircraft(airfoil=Airfoil(a_e=0.1), tail_ratio=0.25),   # flutter hump: onset then recovery
    Aircraft(airfoil=Airfoil(a_e=-0.2), tail_ratio=2.0),
    Aircraft(airfoil=Airfoil(a_e=-0.45), tail_ratio=0.0),  # two flutter modes 0.07 apart
    Airfoil(a_e=-0.1),
])
def test_every_crossing_found_including_humps(model):
    sb = stability_boundaries(model, 15.0)
    assert sb.consistent, sb.message
    U_sweep, steps = _tracked_sweep_crossings(model, 15.0)
    assert len(sb.crossings) == len(U_sweep)
    for c, U, step in zip(sb.crossings, U_sweep, steps):
        assert abs(c.U - U) <= 15.0 / 6000 + 1e-9
        assert (step > 0) == (c.direction == "onset")
        assert abs(step) == (1 if c.kind == "divergence" else 2)


def test_hump_is_reported_as_onset_and_recovery():
    sb = stability_boundaries(Aircraft(airfoil=Airfoil(a_e=0.1), tail_ratio=0.25), 15.0)
    flutter = [c for c in sb.crossings if c.kind == "flutter"]
    assert [c.direction for c in flutter][:2] == ["onset", "recovery"]
    # both are the low-frequency body-freedom mode
    assert max(c.frequency for c in flutter[:2]) / 50.0 < 0.5


@pytest.mark.parametrize("model", [Airfoil(a_e=-0.4), Aircraft(tail_ratio=0.0)])
def test_crossings_are_located_to_1e_6(model):
    cs = model.coefficients()
    for c in stability_boundaries(model, 15.0).crossings:
        lo, hi = (np.linalg.eigvals(cs.A(u)).real.max() for u in (c.U - 1e-6, c.U + 1e-6))
        if c.direction == "onset":
            assert lo < 0 < hi or np.sort(np.linalg.eigvals(cs.A(c.U + 1e-6)).real)[-1] > 0
        target = 1j * c.frequency
        lam = np.linalg.eigvals(cs.A(c.U))
        assert np.min(np.abs(lam - target)) < 1e-6 * max(1.0, c.frequency)


def test_body_freedom_flutter_without_tail_comes_first_and_tail_suppresses_it():
    # paper/model.md §17: body-freedom flutter near 0.25 omega_h at 5.67 (a_e = -0.4)
    no_tail = stability_boundaries(Aircraft(tail_ratio=0.0), 15.0)
    first = no_tail.crossings[0]
    assert first.kind == "flutter" and first.U == pytest.approx(5.66, abs=0.02)
    assert first.frequency / 50.0 < 0.4
    big_tail = stability_boundaries(Aircraft(tail_ratio=3.0), 15.0)
    airfoil = stability_boundaries(Airfoil(), 15.0)
    assert big_tail.first("flutter") == pytest.approx(airfoil.first("flutter"), abs=0.05)
    assert big_tail.crossings[0].frequency / 50.0 > 1.0


def test_closed_loop_gain_moves_the_boundary():
    af = Airfoil()
    n = len(af.state_names)
    G = np.zeros((1, n))
    G[0, af.state_names.index("alpha_e_dot")] = -0.05  # flap TE down on nose-up pitch rate
    assert stability_boundaries(af, 15.0, gain=G).first("flutter") != pytest.approx(
        stability_boundaries(af, 15.0).first("flutter"), abs=1e-3)
    with pytest.raises(ValueError, match="gain shape"):
        stability_boundaries(af, 15.0, gain=np.zeros((1, n + 1)))


@pytest.mark.parametrize("U_max", [0.0, -1.0, np.inf, np.nan])
def test_invalid_speed_range_rejected(U_max):
    with pytest.raises(ValueError, match="U_max"):
        stability_boundaries(Airfoil(), U_max)


@pytest.mark.parametrize("model, U_max, onsets", [
    (Airfoil(a_e=-0.4), 1e6, {"flutter": 6.00684, "divergence": np.sqrt(200)}),
    (Aircraft(), 3000.0, {"flutter": 5.66172}),
])
def test_wide_speed_range_keeps_every_crossing(model, U_max, onsets):
    # tolerances taken from ||A(U_max)|| ~ U_max**2 once hid these low-speed onsets
    sb = stability_boundaries(model, U_max)
    for kind, U in onsets.items():
        assert sb.first(kind) == pytest.approx(U, rel=1e-5)


def test_cross_check_flags_a_crossing_missed_below_the_linear_sweep(monkeypatch):
    real_roots = stability._quadratic_real_roots
    # lose every flutter candidate (bialternate sums are larger than A itself)
    assert stability_boundaries(Aircraft(), 3000.0).consistent
    monkeypatch.setattr(stability, "_quadratic_real_roots",
                        lambda M0, *rest: real_roots(M0, *rest) if M0.shape[0] < 20 else np.array([]))
    sb = stability_boundaries(Aircraft(), 3000.0)  # both onsets lie below the linear sweep's 7.5
    assert sb.first("flutter") == np.inf
    assert not sb.consistent and "disagrees" in sb.message


def test_boundaries_table_columns_and_infinite_when_absent():
    crossings, summary = boundaries_table([Airfoil(a_e=-0.6), Airfoil(a_e=-0.4)],
                                          [{"a_e [-]": -0.6}, {"a_e [-]": -0.4}], 15.0)
    assert list(crossings.columns) == ["a_e [-]", "U [-]", "kind", "direction", "frequency [rad/s]"]
    assert summary.loc[0, "U_divergence [-]"] == np.inf
    assert summary.loc[1, "U_divergence [-]"] == pytest.approx(np.sqrt(200))


def test_stability_index_bounds_and_no_overflow():
    sigma = np.array([-3.0, -1.0, 2.0, 1.5])
    F = stability_index(sigma + 1j)
    assert sigma.max() <= F <= sigma.max() + np.log(len(sigma))
    assert stability_index([1000.0, 999.0]) == pytest.approx(1000 + np.log1p(np.exp(-1.0)))
    assert stability_index([-1e4, -2e4], rho=1.0) == pytest.approx(-1e4)
    with pytest.raises(ValueError, match="rho"):
        stability_index([0.0], rho=0.0)
    with pytest.raises(ValueError, match="finite"):
        stability_index([np.nan])


def test_stable_up_to_from_counts_from_the_envelope_s_lower_speed():
    """A pair unstable at start that recovers at 2.36 and a flutter onset at 6.19 (the default's
    most forward closed loop): stable up to 0 from U = 0, up to 6.19 from 3, and up to 2 (empty
    envelope) from 2; a divergence onset below U_low that recovers is passed over."""
    from types import SimpleNamespace as C

    from aeroservo.physics.stability import stable_up_to_from

    pair = [C(U=2.36, kind="flutter", direction="recovery"), C(U=6.19, kind="flutter", direction="onset")]
    assert stable_up_to_from(0.0, 2, pair) == 0.0
    assert stable_up_to_from(2.0, 2, pair) == 2.0
    assert stable_up_to_from(3.0, 2, pair) == 6.19
    hump = [C(U=0.5, kind="divergence", direction="onset"), C(U=1.2, kind="divergence", direction="recovery")]
    assert stable_up_to_from(0.0, 0, hump) == 0.5 and stable_up_to_from(2.0, 0, hump) == np.inf


def test_pairs_once_counts_each_conjugate_pair_once():
    """Eq. 15 over one term per mode: k pairs tied at sigma_max give sigma_max + ln(k)/rho, where
    summing every eigenvalue gives sigma_max + ln(2k)/rho; a real eigenvalue counts once either way."""
    tied = [-0.5 + 2j, -0.5 - 2j, -0.5 + 5j, -0.5 - 5j, -0.5 - 7j, -0.5 + 7j]
    far = [-300.0 + 10j, -300.0 - 10j, -200.0]  # weights exp(-199 rho) and less: below double precision
    rng = np.random.default_rng(3)
    spectrum = rng.permutation(np.array(tied + far))
    for rho in (1.0, 2.0):
        assert stability_index(spectrum, rho, "pairs_once") == pytest.approx(-0.5 + np.log(3) / rho, abs=1e-12)
        assert stability_index(spectrum, rho, "all_eigenvalues") == pytest.approx(-0.5 + np.log(6) / rho, abs=1e-12)
        assert stability_index(spectrum, rho) == stability_index(spectrum, rho, "all_eigenvalues")
    # a lone least-damped pair: the index is sigma_max itself (to exp(-199)), not sigma_max + ln 2
    lone = np.array([-0.46 + 3j, -0.46 - 3j, *far])
    assert stability_index(lone, 1.0, "pairs_once") == pytest.approx(-0.46, abs=1e-12)
    assert stability_index(lone, 1.0) == pytest.approx(-0.46 + np.log(2), abs=1e-12)
    # a real eigenvalue tied with a pair: two terms (one for the pair, one for the real root)
    mixed = np.array([-0.5, -0.5 + 1j, -0.5 - 1j])
    assert stability_index(mixed, 1.0, "pairs_once") == pytest.approx(-0.5 + np.log(2), abs=1e-12)
    assert ks_members(mixed, "pairs_once").tolist() == [True, True, False]
    assert ks_members(mixed).all()


def test_pairs_once_rejects_bad_input():
    with pytest.raises(ValueError, match="ks_set = 'pairs'"):
        stability_index([-1.0], 1.0, "pairs")
    with pytest.raises(ValueError, match="closed under conjugation"):
        stability_index([-1.0 + 1j, -2.0], 1.0, "pairs_once")


@pytest.mark.parametrize("sweep_points, low", [(400, 40), (40, 10), (5, 10), (1000, 100)])
def test_cross_check_sweep_has_its_low_speed_points_and_then_the_linear_ones(sweep_points, low):
    U = stability._cross_check_speeds(10.0, sweep_points)
    linear_start = 10.0 / sweep_points
    assert np.count_nonzero(U < linear_start * (1 - 1e-12)) == low
    assert U[0] == pytest.approx(10 * stability._floor(10.0)) and U[-1] == 10.0
    assert np.all(np.diff(U) > 0)


class _TwoBlocks:
    """A(U) with states 2, 3 that nothing else sees (a declared ``unobservable`` basis): state 0
    diverges at U = 3 and drives the pair, whose eigenvalues 0.5 U - 1 +- 2i flutter at U = 2.
    ``gain`` on state 2 (input into state 0) feeds the pair back into the rest."""

    time_scale = 1.0

    def coefficients(self):
        A0 = np.array([[-3.0, 0, 0, 0], [0, -1, 0, 0], [1, 0, -1, -2], [0, 0, 2, -1]])
        A1 = np.diag([1.0, 0, 0.5, 0.5])
        W = np.eye(4)[:, 2:]
        return PolynomialStateSpace(A0, A1, np.zeros((4, 4)), np.eye(4)[:, :1], np.eye(4)[:2],
                                    ("x0", "x1", "x2", "x3"), ("x0", "x1"), W)


def _without_basis(model):
    """The same model with its ``unobservable`` basis withheld: the crossings from the whole pencils."""
    class Whole:
        time_scale = model.time_scale

        def coefficients(self):
            return dataclasses.replace(model.coefficients(), unobservable=None)
    return Whole()


def _crossing_rows(sb):
    return [(c.kind, c.direction, round(c.U, 9), round(c.frequency, 9)) for c in sb.crossings]


def test_the_unseen_states_crossings_are_found_apart_from_the_rest():
    # each block's crossing: the pair's flutter exists only in the unseen block's pencils
    sb = stability_boundaries(_TwoBlocks(), 10.0)
    assert _crossing_rows(sb) == [("flutter", "onset", 2.0, 2.0), ("divergence", "onset", 3.0, 0.0)]
    assert sb.consistent
    assert _crossing_rows(stability_boundaries(_without_basis(_TwoBlocks()), 10.0)) == _crossing_rows(sb)


def test_a_gain_that_feeds_the_unseen_states_back_gets_the_whole_pencils():
    # with u = 4 x2 into state 0 the blocks couple: det A(U) = 0 moves from U = 3 to ~4.15 and the
    # deflated blocks would still say 3, which polishing on A(U) would then reject
    G = np.array([[0.0, 0.0, 4.0, 0.0]])
    whole = stability_boundaries(_without_basis(_TwoBlocks()), 10.0, gain=G)
    assert 3.5 < whole.first("divergence") < 5.0
    assert _crossing_rows(stability_boundaries(_TwoBlocks(), 10.0, gain=G)) == _crossing_rows(whole)


@pytest.mark.parametrize("model", [
    Airfoil(lag_realisation="roger"),
    Aircraft(airfoil=Airfoil(lag_realisation="roger", a_e=-0.2), tail_ratio=0.5),
])
def test_roger_crossings_from_the_deflated_pencils_equal_the_whole_ones(model, monkeypatch):
    # open loop and an LQR closed loop (whose gain leaves the unseen lag states alone); the
    # pencils are the minimal form's sizes plus the unseen block's
    cs = model.coefficients()
    gain = lqr_design(model, 6.0).G
    sizes = []
    real_roots = stability._quadratic_real_roots
    monkeypatch.setattr(stability, "_quadratic_real_roots",
                        lambda M0, *rest: sizes.append(M0.shape[0]) or real_roots(M0, *rest))
    n, k = cs.A0.shape[0], cs.unobservable.shape[1]
    for G in (None, gain):
        sizes.clear()
        sb = stability_boundaries(model, 15.0, gain=G)
        assert max(sizes) == (n - k) * (n - k - 1) // 2  # the complement's flutter pencil
        assert sb.crossings and sb.consistent
        whole = stability_boundaries(_without_basis(model), 15.0, gain=G)
        assert [(c.kind, c.direction) for c in sb.crossings] == [(c.kind, c.direction) for c in whole.crossings]
        assert np.allclose([c.U for c in sb.crossings], [c.U for c in whole.crossings], rtol=1e-12, atol=0)
