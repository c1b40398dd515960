"""Tests of aeroservo.linalg.riccati (checked solves, fallbacks, diagnosis, PBH) and aeroservo.linalg.cost_grid_kernel."""

import re
from pathlib import Path

import numpy as np
import pytest
import scipy.linalg as sla
from scipy.integrate import solve_ivp
from scipy.signal import place_poles

from aeroservo.linalg import riccati
from aeroservo.linalg.cost_grid_kernel import cost_grid_from_coefficients, solve_riccati_batch
from aeroservo.linalg.lqr_status import LQR_STATUSES, LQR_USABLE_STATUSES, is_usable_lqr_status
from aeroservo.linalg.riccati import pbh_uncontrollable_modes, solve_riccati
from spectra import assert_same_spectrum


def stabilisable_system(seed=0, n=8, ny=5):
    """Random single-input system with unstable modes; controllable and observable."""
    rng = np.random.default_rng(seed)
    A = 0.6 * rng.standard_normal((n, n))
    B = rng.standard_normal((n, 1))
    C = rng.standard_normal((ny, n))
    Q = np.diag(rng.uniform(0.5, 2.0, ny))
    R = 0.7
    return A, B, C, Q, R


def polynomial_family(seed=1, M=5, n=6):
    """A(U) = A0 + U A1 + U^2 A2 families, one B per design."""
    rng = np.random.default_rng(seed)
    base = rng.standard_normal((n, n)) - 1.5 * np.eye(n)
    A0 = base + 0.2 * rng.standard_normal((M, n, n))
    A1 = 0.3 * rng.standard_normal((M, n, n))
    A2 = 0.05 * rng.standard_normal((M, n, n))
    B = rng.standard_normal((M, n, 1))
    C = np.eye(n)[:4]
    Q = np.diag([2.0, 1.0, 1.0, 0.5])
    return A0, A1, A2, B, C, Q, 0.5


def test_riccati_residual_is_small_for_random_stabilisable_system():
    A, B, C, Q, R = stabilisable_system()
    assert np.max(np.linalg.eigvals(A).real) > 0  # the test needs an unstable plant
    res = solve_riccati(A, B, C, Q, R)
    assert res.status == "ok" and res.ok
    P, G = res.P, res.G
    riccati = P @ A + A.T @ P + C.T @ Q @ C - P @ B @ B.T @ P / R
    assert np.linalg.norm(riccati) <= 1e-10 * np.linalg.norm(P @ A)
    assert res.residual <= 1e-10
    np.testing.assert_allclose(G, -B.T @ P / R, rtol=1e-12)
    assert res.closed_loop_abscissa == pytest.approx(np.max(np.linalg.eigvals(A + B @ G).real))
    assert res.closed_loop_abscissa < 0


def test_cost_equals_time_integral_of_weighted_output_and_input_along_closed_loop():
    A, B, C, Q, R = stabilisable_system(seed=3)
    res = solve_riccati(A, B, C, Q, R)
    x0 = np.linspace(1.0, -0.5, A.shape[0])
    Acl = A + B @ res.G

    def rhs(_t, z):
        x = z[:-1]
        y, u = C @ x, res.G @ x
        return np.concatenate([Acl @ x, [y @ Q @ y + R * (u @ u)]])

    # Integrate until the state has decayed below 1e-10, so the tail is negligible.
    t_end = 35.0 / -res.closed_loop_abscissa
    sol = solve_ivp(rhs, (0.0, t_end), np.concatenate([x0, [0.0]]), method="DOP853", rtol=1e-10, atol=1e-12)
    assert sol.success
    assert np.linalg.norm(sol.y[:-1, -1]) < 1e-10 * np.linalg.norm(x0)
    assert res.cost(x0) == pytest.approx(sol.y[-1, -1], rel=1e-6)


def test_gain_matches_independent_kleinman_iteration_from_pole_placement():
    A, B, C, Q, R = stabilisable_system(seed=5)
    n = A.shape[0]
    Qc = C.T @ Q @ C
    # Stabilising start from pole placement, then Newton-Kleinman with
    # Lyapunov equations solved as Kronecker-product linear systems.
    G = -place_poles(A, B, -np.arange(1.0, n + 1)).gain_matrix
    eye = np.eye(n)
    for _ in range(60):
        Acl = A + B @ G
        lyap = np.kron(eye, Acl.T) + np.kron(Acl.T, eye)
        P = np.linalg.solve(lyap, -(Qc + R * G.T @ G).reshape(-1, order="F")).reshape(n, n, order="F")
        G_next = -B.T @ P / R
        if np.linalg.norm(G_next - G) <= 1e-14 * np.linalg.norm(G_next):
            break
        G = G_next
    res = solve_riccati(A, B, C, Q, R)
    np.testing.assert_allclose(res.G, G_next, rtol=1e-8)
    np.testing.assert_allclose(res.P, 0.5 * (P + P.T), rtol=1e-8)


def test_uncontrollable_unstable_block_gives_status_and_nan_gain_not_a_gain():
    # Stable controllable oscillator plus an unstable oscillator B cannot reach.
    A = sla.block_diag([[0.0, 1.0], [-4.0, -0.2]], [[0.3, 2.0], [-2.0, 0.3]])
    B = np.array([[0.0], [1.0], [0.0], [0.0]])
    res = solve_riccati(A, B, np.eye(4), np.eye(4), 1.0)
    assert res.status == "uncontrollable_unstable_mode"
    assert not res.ok
    assert res.G.shape == (1, 4) and np.all(np.isnan(res.G))
    assert res.P.shape == (4, 4) and np.all(np.isnan(res.P))
    assert np.isnan(res.cost(np.ones(4)))
    assert "0.3+2j" in res.message


def test_pbh_returns_the_unreachable_mode_and_its_left_eigenvector():
    A = sla.block_diag([[0.0, 1.0], [-4.0, -0.2]], [[0.3, 2.0], [-2.0, 0.3]])
    B = np.array([[0.0], [1.0], [0.0], [0.0]])
    eigs, W = pbh_uncontrollable_modes(A, B)
    assert_same_spectrum(eigs, [0.3 - 2j, 0.3 + 2j], atol=1e-12)
    for lam, w in zip(eigs, W.T):
        np.testing.assert_allclose(w.conj() @ A, lam * w.conj(), atol=1e-12)
        assert abs(w.conj() @ B[:, 0]) < 1e-12
    controllable_eigs, _ = pbh_uncontrollable_modes(A, np.ones((4, 1)))
    assert controllable_eigs.size == 0


def test_pbh_flags_one_copy_of_a_repeated_eigenvalue_for_a_single_input():
    # A single input can never reach a two-dimensional eigenspace.
    A = np.diag([-1.0, -1.0, 2.0])
    eigs, W = pbh_uncontrollable_modes(A, np.ones((3, 1)))
    np.testing.assert_allclose(eigs, [-1.0], atol=1e-12)
    assert W.shape == (3, 1)


def test_unobservable_imaginary_axis_mode_gives_no_stabilising_solution():
    # Undamped oscillator that the cost does not see: the Hamiltonian has
    # imaginary eigenvalues and no stabilising solution exists.
    A = np.array([[0.0, 1.0], [-1.0, 0.0]])
    B = np.array([[0.0], [1.0]])
    res = solve_riccati(A, B, np.zeros((1, 2)), np.eye(1), 1.0)
    assert res.status == "no_stabilising_solution"
    assert "imaginary axis" in res.message
    assert np.all(np.isnan(res.G))


def test_fallback_recovers_when_scipy_raises(monkeypatch):
    A, B, C, Q, R = stabilisable_system(seed=7)
    reference = solve_riccati(A, B, C, Q, R)

    def broken(*args, **kwargs):
        raise np.linalg.LinAlgError("simulated failure")

    monkeypatch.setattr(riccati.sla, "solve_continuous_are", broken)
    res = solve_riccati(A, B, C, Q, R)
    assert res.status == "ok_fallback"
    assert res.method == "hamiltonian_schur"
    np.testing.assert_allclose(res.P, reference.P, rtol=1e-8)


def test_fallback_rejects_a_silently_wrong_scipy_solution(monkeypatch):
    A, B, C, Q, R = stabilisable_system(seed=8)
    reference = solve_riccati(A, B, C, Q, R)
    genuine = sla.solve_continuous_are
    monkeypatch.setattr(riccati.sla, "solve_continuous_are", lambda *a, **k: 1.3 * genuine(*a, **k))
    res = solve_riccati(A, B, C, Q, R)
    assert res.status == "ok_fallback"
    np.testing.assert_allclose(res.P, reference.P, rtol=1e-8)


def test_batch_kernel_equals_loop_over_scipy_care():
    A0, A1, A2, B, C, Q, R = polynomial_family(M=8)
    U = np.linspace(0.0, 2.0, 7)
    A_stack = (A0[:, None] + U[None, :, None, None] * A1[:, None] + U[None, :, None, None] ** 2 * A2[:, None]).reshape(
        -1, 6, 6
    )
    B_stack = np.repeat(B, U.size, axis=0)
    res = solve_riccati_batch(A_stack, B_stack, C, Q, R)
    assert np.all(res.status == "ok")
    assert np.count_nonzero(res.method == "hamiltonian_eig_batch") == A_stack.shape[0]
    x0 = np.arange(1.0, 7.0)
    J = res.cost(x0)
    J_loop = np.array(
        [x0 @ sla.solve_continuous_are(a, bk, C.T @ Q @ C, [[R]]) @ x0 for a, bk in zip(A_stack, B_stack)]
    )
    np.testing.assert_allclose(J, J_loop, rtol=1e-8)
    assert res.G.shape == (A_stack.shape[0], 1, 6)


def test_batch_hands_an_unsolvable_point_to_the_diagnosis_and_keeps_the_others():
    A, B, C, Q, R = stabilisable_system(seed=9, n=4, ny=4)
    bad = sla.block_diag([[0.0, 1.0], [-4.0, -0.2]], [[0.3, 2.0], [-2.0, 0.3]])
    B = np.array([[0.0], [1.0], [0.0], [0.0]])
    stack = np.stack([A, bad, A - np.eye(4)])
    res = solve_riccati_batch(stack, B, np.eye(4), np.eye(4), R)
    assert list(res.status) == ["ok", "uncontrollable_unstable_mode", "ok"]
    assert np.all(np.isnan(res.G[1])) and np.all(np.isfinite(res.G[[0, 2]]))
    cost = res.cost(np.ones(4))
    assert np.isnan(cost[1]) and np.all(np.isfinite(cost[[0, 2]]))
    assert set(res.status) <= set(LQR_STATUSES)


def test_cost_grid_matches_pointwise_solve_riccati():
    A0, A1, A2, B, C, Q, R = polynomial_family(M=3)
    U = np.array([0.0, 0.7, 1.9])
    x0 = np.ones(6)
    J, status = cost_grid_from_coefficients(A0, A1, A2, B, C, Q, R, U, x0)
    assert J.shape == status.shape == (3, 3)
    for i in range(3):
        for k, u in enumerate(U):
            single = solve_riccati(A0[i] + u * A1[i] + u**2 * A2[i], B[i], C, Q, R)
            assert status[i, k] == "ok"
            assert J[i, k] == pytest.approx(single.cost(x0), rel=1e-9)


def test_cost_grid_is_bitwise_identical_for_two_workers_and_any_chunking():
    A0, A1, A2, B, C, Q, R = polynomial_family(M=7)
    U = np.linspace(0.0, 2.5, 9)
    x0 = np.linspace(1.0, 2.0, 6)
    J1, s1 = cost_grid_from_coefficients(A0, A1, A2, B, C, Q, R, U, x0, workers=1)
    J2, s2 = cost_grid_from_coefficients(A0, A1, A2, B, C, Q, R, U, x0, workers=2)
    # the design axis split into chunks run separately (as grid chunks in separate jobs)
    parts = [cost_grid_from_coefficients(A0[i:i + 3], A1[i:i + 3], A2[i:i + 3], B[i:i + 3], C, Q, R, U, x0)
             for i in range(0, 7, 3)]
    J3, s3 = np.vstack([p[0] for p in parts]), np.vstack([p[1] for p in parts])
    assert np.all(np.isfinite(J1))
    assert np.array_equal(J1, J2) and np.array_equal(s1, s2)
    assert np.array_equal(J1, J3) and np.array_equal(s1, s3)
    # speed blocks of another size may differ in the last bit only
    J4, _ = cost_grid_from_coefficients(A0, A1, A2, B, C, Q, R, U, x0, max_batch_points=1)
    np.testing.assert_allclose(J4, J1, rtol=1e-13)


GOOD = stabilisable_system(n=3, ny=2)


@pytest.mark.parametrize(
    ("call", "argument"),
    [
        (lambda A, B, C, Q, R: solve_riccati(A[:2], B, C, Q, R), "A"),
        (lambda A, B, C, Q, R: solve_riccati(np.where(A > 0, np.nan, A), B, C, Q, R), "A"),
        (lambda A, B, C, Q, R: solve_riccati(A, B[:2], C, Q, R), "B"),
        (lambda A, B, C, Q, R: solve_riccati(A, B, C[:, :2], Q, R), "C"),
        (lambda A, B, C, Q, R: solve_riccati(A, B, C, Q + np.triu(np.ones(2), 1), R), "Q"),
        (lambda A, B, C, Q, R: solve_riccati(A, B, C, -Q, R), "Q"),
        (lambda A, B, C, Q, R: solve_riccati(A, B, C, Q, 0.0), "R"),
        (lambda A, B, C, Q, R: solve_riccati(A, B, C, Q, -1.0), "R"),
        (lambda A, B, C, Q, R: solve_riccati_batch(A, B, C, Q, R), "A_stack"),
        (lambda A, B, C, Q, R: solve_riccati(A, B, C, Q, R).cost(np.ones(2)), "X0"),
        (
            lambda A, B, C, Q, R: cost_grid_from_coefficients(
                A[None], A[None], A[None], B[None], C, Q, R, np.ones((2, 2)), np.ones(3)
            ),
            "U_values",
        ),
        (
            lambda A, B, C, Q, R: cost_grid_from_coefficients(
                A[None], A[None, :2], A[None], B[None], C, Q, R, np.ones(2), np.ones(3)
            ),
            "A1_stack",
        ),
    ],
)
def test_bad_input_raises_value_error_naming_the_argument(call, argument):
    with pytest.raises(ValueError, match=rf"^{argument}\b"):
        call(*GOOD)


def test_usable_status_is_ok_or_ok_fallback_for_strings_and_columns():
    assert LQR_USABLE_STATUSES == ("ok", "ok_fallback") and set(LQR_USABLE_STATUSES) <= set(LQR_STATUSES)
    assert is_usable_lqr_status("ok_fallback") is True and is_usable_lqr_status("ill_conditioned") is False
    assert is_usable_lqr_status("okay") is False  # not a status, so not usable
    column = np.array([LQR_STATUSES, LQR_STATUSES])
    np.testing.assert_array_equal(is_usable_lqr_status(column), np.isin(column, ("ok", "ok_fallback")))


def test_the_usable_status_set_is_spelled_only_in_lqr_status():
    """Every other module asks is_usable_lqr_status (claims, plots, the law types did not)."""
    spellings = re.compile(r"""["']ok["']\s*,\s*["']ok_fallback["']|startswith\(["']ok["']\)""")
    src = Path(riccati.__file__).parent
    found = [p.name for p in src.glob("*.py") if p.name != "lqr_status.py" and spellings.search(p.read_text())]
    assert found == []
