"""LQR laws on the models: cost against simulation, weighting units, grids, zeros, failures."""
import numpy as np
import pytest
from scipy.integrate import solve_ivp

from aeroservo import Aircraft, Airfoil, PolynomialStateSpace
from aeroservo.design.control import (channel_zeros, closed_loop_boundaries, closed_loop_root_locus, cost_grid, design_law,
                               design_weights, initial_state, lqr_design, output_weights, pole_zero_migration,
                               weighting_time_scale)
from aeroservo.physics.stability import stability_boundaries

X0 = {"alpha_e": 0.1745, "alpha_e_dot": -0.07635}


@pytest.mark.parametrize("weighting", ["omega_h", "seconds", 10.0])
def test_cost_equals_simulated_quadratic_cost_in_the_weighting_units(weighting):
    af = Airfoil()
    design = lqr_design(af, 6.0, X0=X0, weighting=weighting)
    assert design.ok and design.closed_loop_abscissa < 0
    A, B, C = af.state_space(6.0)
    scale = {"omega_h": af.omega_h, "seconds": 1.0}.get(weighting, weighting)
    # X0 is given in the weighting's units: rates per unit of its time
    S = np.array([1 / scale if n.endswith("_dot") else 1.0 for n in af.state_names])
    x0 = initial_state(af, X0) / S
    Acl = A + B @ design.G

    def rhs(t, z):
        x = z[:-1]
        y = C @ (S * x)
        u = design.G @ x
        return np.concatenate([Acl @ x, [(y @ y + u @ u) * scale]])  # d/dt of the tau-integral

    sol = solve_ivp(rhs, (0, 40.0), np.concatenate([x0, [0.0]]), method="LSODA", rtol=1e-10, atol=1e-12)
    assert sol.y[-1, -1] == pytest.approx(design.J, rel=1e-5)


@pytest.mark.parametrize("model", [Airfoil(), Aircraft()], ids=["airfoil", "aircraft"])
def test_named_weightings_are_time_scales(model):
    """"seconds" is omega_ref = 1 rad/s and "omega_h" the model's omega_h, bit for bit."""
    for name, omega_ref in (("seconds", 1.0), ("omega_h", model.time_scale)):
        named = lqr_design(model, 5.0, X0=X0, weighting=name)
        number = lqr_design(model, 5.0, X0=X0, weighting=omega_ref)
        assert np.array_equal(named.G, number.G) and named.J == number.J
        assert weighting_time_scale(model, name) == omega_ref


@pytest.mark.parametrize("bad", [0.0, -5.0, float("nan"), float("inf"), True, "minutes"])
def test_bad_weighting_is_named(bad):
    with pytest.raises(ValueError, match="invalid weighting"):
        lqr_design(Airfoil(), 5.0, weighting=bad)


def test_x0_rates_in_rad_per_s_are_divided_by_omega_ref():
    af = Airfoil()
    literal = lqr_design(af, 6.0, X0=X0, weighting=10.0, x0_rates="rad_per_s")
    converted = lqr_design(af, 6.0, X0={**X0, "alpha_e_dot": X0["alpha_e_dot"] / 10.0}, weighting=10.0)
    assert literal.J == pytest.approx(converted.J, rel=1e-14)
    assert lqr_design(af, 6.0, X0=X0, weighting="seconds", x0_rates="rad_per_s").J == \
        lqr_design(af, 6.0, X0=X0, weighting="seconds").J  # omega_ref = 1: the same reading
    with pytest.raises(ValueError, match="x0_rates"):
        initial_state(af, X0, x0_rates="per_hour")


def test_weighting_convention_changes_the_law():
    a = lqr_design(Airfoil(), 6.0, weighting="omega_h").G
    b = lqr_design(Airfoil(), 6.0, weighting="seconds").G
    assert not np.allclose(a, b, rtol=0.1)


def test_gain_matches_an_independent_riccati_solver():
    from scipy.linalg import solve_continuous_are
    af = Airfoil(a_e=-0.3)
    A, B, C = af.state_space(5.0)
    P = solve_continuous_are(A, B, C.T @ C, np.eye(1))
    np.testing.assert_allclose(lqr_design(af, 5.0, weighting="seconds").G, -B.T @ P, rtol=1e-7)


def test_q_weights_by_output_name():
    ac = Aircraft()
    Q = output_weights(ac, {"theta": 3.0})
    assert Q[0, 0] == 3.0 and np.all(np.diag(Q)[1:] == 1.0)
    assert not np.allclose(lqr_design(ac, 5.0, Q={"theta": 3.0}).G, lqr_design(ac, 5.0).G)
    with pytest.raises(ValueError, match="theta_ddot"):
        output_weights(ac, {"theta_ddot": 1.0})
    with pytest.raises(ValueError, match="lag_wing_1"):
        output_weights(ac, {"lag_wing_1": 1.0})  # lag states are not outputs
    with pytest.raises(ValueError, match="alpha"):
        initial_state(ac, {"alpha": 1.0})
    with pytest.raises(ValueError, match="weighting"):
        lqr_design(ac, 5.0, weighting="minutes")


def test_design_weights_put_q_theta_on_theta_and_give_its_derivative():
    ac = Aircraft()
    Q, dQ = design_weights(ac, {"a_e": -0.3, "Q_theta": 2.5}, {"h": 4.0})
    names = list(ac.coefficients().output_names)
    i, j = names.index("theta"), names.index("h")
    assert Q[i, i] == 2.5 and Q[j, j] == 4.0 and np.count_nonzero(Q - np.diag(np.diag(Q))) == 0
    assert list(dQ) == ["Q_theta"] and dQ["Q_theta"][i, i] == 1.0 and np.count_nonzero(dQ["Q_theta"]) == 1
    assert design_weights(ac, {"a_e": -0.3})[1] == {}
    _, law = design_law(ac, {"a_e": -0.3, "x_bar": 4.5, "U_des": 5.5, "Q_theta": 2.5})
    reference = lqr_design(ac.with_(a_e=-0.3, x_bar=4.5), 5.5, Q={"theta": 2.5})
    np.testing.assert_array_equal(law.G, reference.G)
    with pytest.raises(ValueError, match="Q_theta.*no output 'theta'"):
        design_weights(Airfoil(), {"a_e": -0.3, "Q_theta": 2.0})


def test_cost_grid_equals_pointwise_designs_and_is_worker_independent():
    a_e, U = np.array([-0.5, -0.4, -0.1]), np.array([3.0, 6.0, 8.5])
    grid = cost_grid(Aircraft(), a_e, U, X0=X0)
    for i, x in enumerate(a_e):
        for k, u in enumerate(U):
            J = lqr_design(Aircraft().with_(a_e=x), u, X0=X0).J
            assert grid.J[i, k] == pytest.approx(J, rel=1e-8)
    assert set(grid.status.ravel()) <= {"ok", "ok_fallback"}
    frame = grid.frame()
    assert list(frame.columns) == ["a_e [-]", "U_des [-]", "J [-]", "status"] and len(frame) == 9


@pytest.mark.parametrize("output", ["theta", "h", "alpha_e"])
def test_channel_zeros_make_the_transfer_function_vanish(output):
    ac = Aircraft()
    A, B, _ = ac.state_space(6.0)
    c = np.eye(A.shape[0])[ac.state_names.index(output)]
    z = channel_zeros(ac, 6.0, output)
    assert z.verified.all() and len(z.zeros) == A.shape[0] - z.relative_degree
    for s in z.zeros:
        G = c @ np.linalg.solve(s * np.eye(A.shape[0]) - A, B[:, 0])
        G_near = c @ np.linalg.solve(s * (1 + 1e-3) * np.eye(A.shape[0]) - A, B[:, 0])
        assert abs(G) < 1e-4 * abs(G_near)  # relative accuracy of the zero better than 1e-7
    # no spurious huge roots
    assert np.abs(z.zeros).max() < 1e3 * np.linalg.norm(A, 2)
    with pytest.raises(ValueError, match="output"):
        channel_zeros(ac, 6.0, "lift")


def test_channels_zeros_are_each_outputs_channel_zeros_exactly():
    # the pole-zero tables take all outputs of one airspeed together (shared balancing and
    # controllable part): each channel bit for bit as from its own call, on this machine
    from aeroservo.design.control import channels_zeros
    from aeroservo.linalg.transmission_zeros import siso_zeros

    ac = Aircraft(tail_ratio=0.5)
    outputs = ["theta", "h", "alpha_e"]
    A, B, _ = ac.state_space(4.5)
    for out, got in zip(outputs, channels_zeros(ac, 4.5, outputs)):
        alone = siso_zeros(A, B, np.eye(A.shape[0])[ac.state_names.index(out)])
        for name in ("zeros", "verified", "residual", "cross_check_error", "dropped"):
            assert np.array_equal(getattr(got, name), getattr(alone, name)), (out, name)
    with pytest.raises(ValueError, match="'lift'"):
        channels_zeros(ac, 4.5, ["theta", "lift"])


def test_pole_zero_migration_table():
    frame = pole_zero_migration(Airfoil(), [4.0, 6.0], ["h", "alpha_e"])
    assert set(frame["kind"]) == {"pole", "zero"}
    assert (frame[frame["kind"] == "pole"].groupby("U [-]").size() == 8).all()
    assert list(frame.columns) == ["U [-]", "kind", "channel", "real [1/s]", "imag [1/s]", "verified"]


class _UncontrollableModel:
    """An unstable mode that the input cannot reach, at every airspeed."""
    time_scale = 1.0

    def coefficients(self):
        A0 = np.array([[0.5, 0.0], [0.0, -1.0]])
        Z = np.zeros((2, 2))
        return PolynomialStateSpace(A0, Z, Z, np.array([[0.0], [1.0]]), np.eye(2), ("x", "x_dot"), ("x", "x_dot"))

    def with_(self, **_):
        return self


def test_failed_synthesis_is_reported_and_kept_in_the_tables():
    design = lqr_design(_UncontrollableModel(), 6.0, X0={"x": 1.0})
    assert design.status == "uncontrollable_unstable_mode" and not design.ok
    assert np.isnan(design.G).all() and np.isnan(design.J)
    crossings, summary = closed_loop_boundaries([_UncontrollableModel(), Airfoil()], [{"a_e [-]": 0.0}, {"a_e [-]": -0.4}],
                                                6.0, 10.0)
    assert list(summary["lqr_status"]) == ["uncontrollable_unstable_mode", "ok"]
    assert np.isnan(summary.loc[0, "U_flutter [-]"]) and np.isfinite(summary.loc[1, "stable_up_to [-]"])
    grid = cost_grid(_UncontrollableModel(), [0.0], [1.0, 2.0], X0={"x": 1.0})
    assert (grid.status == "uncontrollable_unstable_mode").all() and np.isnan(grid.J).all()


def test_closed_loop_root_locus_is_stable_at_the_design_speed():
    af = Airfoil()
    G = lqr_design(af, 6.0).G
    locus = closed_loop_root_locus(af, G, [5.0, 6.0, 7.0])
    at6 = locus[locus["U [-]"] == 6.0]
    assert len(at6) == 8 and (at6["real [1/s]"] < 0).all()


@pytest.mark.parametrize("call, argument", [
    (lambda m: lqr_design(m, -1.0), "U_des"),
    (lambda m: lqr_design(m, float("nan")), "U_des"),
    (lambda m: cost_grid(m, [-0.4], [-6.0], X0={"alpha_e": 0.1}), "U_des"),
    (lambda m: cost_grid(m, [-0.4], [6.0, float("nan")], X0={"alpha_e": 0.1}), "U_des"),
    (lambda m: channel_zeros(m, -1.0, "h"), "U"),
    (lambda m: pole_zero_migration(m, [1.0, -2.0], ["h"]), "U_values"),
    (lambda m: closed_loop_root_locus(m, np.zeros((1, 8)), [-1.0]), "U_values"),
])
def test_negative_or_nan_airspeed_rejected_naming_the_argument(call, argument):
    with pytest.raises(ValueError, match=rf"invalid {argument} = .*finite nondimensional airspeed >= 0"):
        call(Airfoil())


@pytest.mark.parametrize("call, argument", [
    (lambda m: lqr_design(m, "6"), "U_des"),
    (lambda m: lqr_design(m, True), "U_des"),
    (lambda m: cost_grid(m, [-0.4], ["6.0"], X0={"alpha_e": 0.1}), "U_des"),
    (lambda m: channel_zeros(m, True, "h"), "U"),
    (lambda m: pole_zero_migration(m, [True, False], ["h"]), "U_values"),
])
def test_text_or_bool_airspeed_rejected_naming_the_argument(call, argument):
    with pytest.raises(ValueError, match=rf"invalid {argument} = .*a real number \(not (text|bool)\)"):
        call(Airfoil())


@pytest.mark.parametrize("call", [
    lambda m: lqr_design(m, 6.0),
    lambda m: cost_grid(m, [-0.4], [6.0], X0={"alpha_e": 0.1}),
    lambda m: channel_zeros(m, 6.0, "h"),
    lambda m: output_weights(m),
    lambda m: stability_boundaries(m, 10.0),
    lambda m: closed_loop_boundaries([Airfoil(), m], [{}, {}], 6.0, 10.0),
])
@pytest.mark.parametrize("not_a_model", ["airfoil", None, [Airfoil()]])
def test_non_model_first_argument_is_a_type_error_naming_it(call, not_a_model):
    with pytest.raises(TypeError, match=r"invalid models?(\[1\])?: got .*must be an Airfoil or an Aircraft"):
        call(not_a_model)
