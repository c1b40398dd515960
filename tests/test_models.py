"""The airfoil and aircraft models: structure, invariances and validation."""
import re

import numpy as np
import pytest

from aeroservo import Aircraft, Airfoil
from aeroservo.physics.theodorsen import JONES_WAGNER, section_loads
from spectra import assert_same_spectrum


def test_state_order_is_documented():
    assert Airfoil().state_names == ("h", "alpha_e", "beta", "h_dot", "alpha_e_dot", "beta_dot",
                                     "lag_wing_1", "lag_wing_2")
    names = Aircraft(tail_ratio=1.0).state_names
    assert names[:8] == ("theta", "h", "alpha_e", "beta", "theta_dot", "h_dot", "alpha_e_dot", "beta_dot")
    assert names[8:] == ("lag_wing_1", "lag_wing_2", "lag_tail_1", "lag_tail_2")
    assert len(Aircraft(tail_ratio=0.0).state_names) == 10


def test_state_space_is_the_quadratic_polynomial_in_airspeed():
    model = Aircraft(tail_ratio=0.7)
    cs = model.coefficients()
    A, B, C = model.state_space(6.3)
    np.testing.assert_allclose(A, cs.A0 + 6.3 * cs.A1 + 6.3**2 * cs.A2, rtol=1e-13, atol=1e-9)
    np.testing.assert_allclose(cs.A([1.0, 6.3])[1], A, rtol=1e-13)
    assert B.shape == (12, 1) and C.shape == (8, 12)
    np.testing.assert_array_equal(C, np.eye(12)[:8])  # identity on all but the lag states


def test_mass_properties_fixed_about_mid_chord_as_shear_centre_moves():
    ref = Airfoil()
    moved = Airfoil(a_e=-0.1)
    assert moved.x_cg == ref.x_cg == pytest.approx(-0.2)
    assert moved.x_alpha_e == pytest.approx(-0.1)
    # parallel-axis theorem about the new shear centre
    assert moved.r_alpha_sq_e == pytest.approx(0.25 - 0.04 + 0.1**2)
    assert moved.pitch_stiffness == ref.pitch_stiffness == pytest.approx(0.25 * 100.0**2)
    freq = Airfoil(a_e=-0.1, stiffness_convention="fixed_frequency")
    assert freq.pitch_stiffness == pytest.approx(freq.r_alpha_sq_e * 100.0**2)


@pytest.mark.parametrize("model", [Airfoil(), Airfoil(a_e=0.1), Aircraft(), Aircraft(tail_ratio=2.0, x_bar=3.0)])
def test_mass_matrices_are_symmetric_positive_definite(model):
    M = model.mass_matrix()
    np.testing.assert_allclose(M, M.T, atol=1e-14)
    assert np.all(np.linalg.eigvalsh(M) > 0)


def test_wind_off_frequencies_of_uncoupled_section_are_the_given_ones():
    # with the c.g. on the elastic axis, no flap coupling and no air the modes decouple
    af = Airfoil(x_alpha=0.0, x_beta=0.0, mu=1e12)
    ev = np.linalg.eigvals(af.state_space(1e-9)[0])
    freqs = np.sort(np.abs(ev.imag[ev.imag > 1]))
    np.testing.assert_allclose(freqs[:2], [50.0, 100.0], rtol=1e-6)
    # actuator: omega_beta = 300 rad/s, damping ratio 0.7
    act = ev[np.argmin(np.abs(np.abs(ev) - 300.0))]
    assert abs(act) == pytest.approx(300.0, rel=1e-6) and -act.real / abs(act) == pytest.approx(0.7, rel=1e-6)


def test_aircraft_with_pitch_locked_reproduces_airfoil_eigenvalues():
    # lock theta physically with an enormous body inertia: the wing then sees a fixed fuselage
    for a_e, U in [(-0.4, 5.0), (-0.2, 7.5), (0.1, 3.0)]:
        af = Airfoil(a_e=a_e)
        want = np.linalg.eigvals(af.state_space(U)[0])
        ac = Aircraft(airfoil=af, tail_ratio=0.0, body_mass_ratio=1e14)
        got = np.linalg.eigvals(ac.state_space(U)[0])
        assert len(got) == len(want) + 2
        for lam in want:
            assert np.min(np.abs(got - lam)) < 1e-8 * abs(lam)
        # the two extra eigenvalues are the (now immobile) body pitch, at the origin
        extra = sorted(got, key=lambda z: abs(z))[:2]
        assert max(abs(z) for z in extra) < 1e-4
    # and the same structural input column
    np.testing.assert_allclose(ac.state_space(U)[1][[1, 2, 3, 5, 6, 7, 8, 9]], af.state_space(U)[1], rtol=1e-10)


def test_time_domain_lag_states_reproduce_frequency_domain_loads():
    """The lag realisation equals Theodorsen's loads with the Jones C(s) at any complex s."""
    af = Airfoil(a_e=-0.3)
    U = 4.0
    A, B, _ = af.state_space(U)
    n = A.shape[0]
    s = 3.0 + 70.0j
    # response to a commanded flap input: x = (sI - A)^-1 B
    x = np.linalg.solve(s * np.eye(n) - A, B[:, 0])
    q = x[:3]
    Omega = U * af.omega_h
    loads = section_loads(af.a_e, af.c)
    C = JONES_WAGNER.lift_deficiency(s / Omega)
    Q = Omega * loads.e_d @ q + s * loads.e_v @ q
    F = (-(s**2) * loads.M_nc @ q - Omega * s * loads.D_nc @ q - Omega**2 * loads.K_nc @ q
         + 2 * Omega * loads.w * C * Q) / (np.pi * af.mu)
    M = af.mass_matrix()
    K = np.diag([af.omega_h**2, af.pitch_stiffness, 0.0])
    residual = (s**2 * M @ q + K @ q - F)[:2]  # plunge and pitch equations (flap is actuated)
    assert np.abs(residual).max() < 1e-10 * np.abs(s**2 * M @ q).max()


def test_roger_realisation_has_the_same_aeroelastic_poles_plus_lag_poles():
    U = 5.0
    minimal = np.linalg.eigvals(Airfoil().state_space(U)[0])
    roger_model = Airfoil(lag_realisation="roger")
    roger = np.linalg.eigvals(roger_model.state_space(U)[0])
    assert len(roger) == len(minimal) + 4
    for lam in minimal:
        assert np.min(np.abs(roger - lam)) < 1e-8 * max(1, abs(lam))
    Omega = U * 50.0
    for b in JONES_WAGNER.lags:
        assert np.sum(np.abs(roger - (-b * Omega)) < 1e-8) >= 2


@pytest.mark.parametrize("model", [
    Airfoil(lag_realisation="roger"),
    Airfoil(lag_realisation="roger", plunge_reference="mid_chord", a_e=-0.2),
    Aircraft(airfoil=Airfoil(lag_realisation="roger"), tail_ratio=0.5),
])
def test_roger_s_unseen_lag_states_are_an_orthonormal_invariant_basis(model):
    # (n_xi - 1) directions per lag vector that the loads do not read: each coefficient maps
    # them into themselves (so A(U) is block triangular), C is zero on them, and their
    # eigenvalues are Roger's extra lag poles -b_i U/b_s
    cs = model.coefficients()
    W = cs.unobservable
    lag_states = sum(name.startswith("lag_") for name in cs.state_names)
    surfaces = 1 if isinstance(model, Airfoil) else 2
    assert W.shape == (cs.A0.shape[0], lag_states - surfaces * len(JONES_WAGNER.lags))
    assert np.allclose(W.T @ W, np.eye(W.shape[1]), rtol=0, atol=1e-14)
    assert not np.any(cs.C @ W)
    U = 5.0
    A = cs.A(U)
    assert np.linalg.norm(A @ W - W @ (W.T @ A @ W)) < 1e-14 * np.linalg.norm(A)
    block = np.sort(np.linalg.eigvals(W.T @ A @ W).real)
    assert np.allclose(block[-2:], -JONES_WAGNER.lags[0] * U * 50.0, rtol=1e-12)
    assert not W.flags.writeable


def test_only_roger_s_real_state_spaces_declare_unseen_states():
    assert Airfoil().coefficients().unobservable is None
    assert Aircraft().coefficients().unobservable is None
    assert Airfoil(lag_realisation="roger").coefficients(a_e=-0.4 + 1e-30j).unobservable is None


def test_divergence_speed_formula():
    af = Airfoil(a_e=-0.3)
    assert af.divergence_speed == pytest.approx(2.0 * 0.5 * np.sqrt(40 / 0.4))
    assert Airfoil(a_e=-0.5).divergence_speed == np.inf


def test_complex_step_safe_assembly():
    h = 1e-30
    d = Airfoil().coefficients(a_e=-0.4 + 1j * h).A2.imag / h
    fd = (Airfoil(a_e=-0.4 + 1e-6).coefficients().A2 - Airfoil(a_e=-0.4 - 1e-6).coefficients().A2) / 2e-6
    np.testing.assert_allclose(d, fd, rtol=1e-5, atol=1e-6 * np.abs(fd).max())


@pytest.mark.parametrize("kwargs, key", [
    (dict(mu=0.0), "mu"),
    (dict(mu=-5.0), "mu"),
    (dict(a=1.0), "a"),
    (dict(a=-1.2), "a"),
    (dict(a_e=1.0), "a_e"),
    (dict(c=1.0), "c"),
    (dict(r_alpha_sq=0.04), "r_alpha_sq"),  # = x_alpha**2
    (dict(r_alpha_sq=0.01), "r_alpha_sq"),
    (dict(r_beta_sq=0.0006), "r_beta_sq"),
    (dict(omega_h=0.0), "omega_h"),
    (dict(omega_beta=-1.0), "omega_beta"),
    (dict(actuator_damping=0.0), "actuator_damping"),
    (dict(stiffness_convention="soft"), "stiffness_convention"),
    (dict(lag_realisation="pade"), "lag_realisation"),
    (dict(plunge_reference="leading_edge"), "plunge_reference"),
    (dict(mu=float("nan")), "mu"),
    (dict(x_alpha="0.2"), "x_alpha"),
    (dict(a_e=0.9), "a_e"),  # aft of the flap hinge c = 0.6
    (dict(a_e=0.3, c=0.2), "a_e"),
    (dict(a=0.7, x_alpha=0.1), "a_e"),  # a_e defaults to a, aft of the hinge
    (dict(mu=True), "mu"),
    (dict(omega_beta=np.bool_(True)), "omega_beta"),
    (dict(x_beta=1j), "x_beta"),
])
def test_invalid_airfoil_rejected_naming_the_field(kwargs, key):
    with pytest.raises(ValueError, match=rf"invalid {key} ="):
        Airfoil(**kwargs)


@pytest.mark.parametrize("kwargs, key", [
    (dict(x_bar=0.5), "x_bar"),
    (dict(tail_ratio=-0.1), "tail_ratio"),
    (dict(x_tail=6.0, tail_ratio=1.0), "x_tail"),
    (dict(body_gyration=0.0), "body_gyration"),
    (dict(body_mass_ratio=0.0), "body_mass_ratio"),
    (dict(tail_aerodynamics="vortex"), "tail_aerodynamics"),
    (dict(body_mass_ratio=True), "body_mass_ratio"),
    (dict(x_bar=None), "x_bar"),
])
def test_invalid_aircraft_rejected_naming_the_field(kwargs, key):
    with pytest.raises(ValueError, match=rf"invalid {key} ="):
        Aircraft(**kwargs)


def test_unknown_field_rejected_naming_it():
    with pytest.raises(TypeError, match="omega_theta"):
        Airfoil(omega_theta=10.0)


def test_with_routes_airfoil_fields_to_the_wing():
    ac = Aircraft().with_(a_e=-0.2, x_bar=4.5)
    assert ac.airfoil.a_e == -0.2 and ac.x_bar == 4.5


def test_shear_centre_range_message_names_the_hinge():
    with pytest.raises(ValueError, match=r"a_e = 0.9: must be in \(-1, c\) = \(-1, 0.6\)"):
        Airfoil(a_e=0.9)
    assert Airfoil(a_e=0.55).a_e == 0.55


@pytest.mark.parametrize("U", [-1.0, float("nan"), float("inf")])
def test_state_space_rejects_a_negative_or_non_finite_airspeed(U):
    with pytest.raises(ValueError, match="invalid U ="):
        Airfoil().state_space(U)


@pytest.mark.parametrize("U, what", [("6", "text"), (b"6", "text"), (True, "bool"), (np.bool_(False), "bool"),
                                     (None, "NoneType")])
@pytest.mark.parametrize("model", [Airfoil(), Aircraft(tail_ratio=0.5)])
def test_state_space_rejects_text_or_bool_airspeeds_numpy_would_convert(model, U, what):
    """float('6') is 6.0 and float(True) 1.0: both built a model at a speed nobody gave (issue 17)."""
    with pytest.raises(ValueError, match=re.escape(f"invalid U = {U!r}: must be a nondimensional airspeed, a real "
                                                   f"number (not {what})")):
        model.state_space(U)


def test_state_space_takes_one_airspeed():
    with pytest.raises(ValueError, match=r"invalid U = \[6.0, 5.0\]: state_space takes one airspeed"):
        Airfoil().state_space([6.0, 5.0])
    for U in (6, np.float64(6.0), np.array(6.0), np.array([6.0])):
        assert np.array_equal(Airfoil().state_space(U)[0], Airfoil().state_space(6.0)[0])


@pytest.mark.parametrize("model", [Airfoil(), Aircraft(tail_ratio=0.5)])
def test_own_state_space_is_assembled_once_and_read_only(model, monkeypatch):
    import aeroservo.physics.models as models
    from aeroservo.design.control import lqr_design

    calls = []
    assemble = models._assemble
    monkeypatch.setattr(models, "_assemble", lambda *a, **k: calls.append(1) or assemble(*a, **k))
    monkeypatch.setattr(models, "_STATE_SPACES", type(models._STATE_SPACES)())  # none shared yet
    fresh = model.with_(a_e=-0.3)
    lqr_design(fresh, 6.0, X0={"alpha_e": 0.1})
    assert fresh.state_names and len(calls) == 1  # law, weighting, Q, X0 and the names share one
    assert fresh.coefficients() is fresh.coefficients()
    with pytest.raises(ValueError, match="read-only"):
        fresh.coefficients().A0[0, 0] = 1.0
    # another a_e is another model, never the cached one
    np.testing.assert_array_equal(fresh.coefficients().A0, fresh.coefficients(a_e=-0.3).A0)
    assert not np.array_equal(fresh.with_(a_e=-0.2).coefficients().A0, fresh.coefficients().A0)


# ------------------------------------------------------------------------------------------
# plunge_reference: h at the shear centre or at mid-chord (paper/model.md §3, §16.16)
# ------------------------------------------------------------------------------------------

def _plunge_pair(kind, a_e, x_bar=5.0, lag="minimal"):
    def make(reference):
        wing = Airfoil(a_e=a_e, plunge_reference=reference, lag_realisation=lag)
        return wing if kind == "airfoil" else Aircraft(airfoil=wing, x_bar=x_bar, tail_ratio=1.0)
    return make("shear_centre"), make("mid_chord")


@pytest.mark.parametrize("lag", ["minimal", "roger"])
@pytest.mark.parametrize("kind, h, alpha", [("airfoil", 0, 1), ("aircraft", 1, 2)])
@pytest.mark.parametrize("a_e", [-0.6, -0.4, 0.15])
def test_mid_chord_plunge_is_a_change_of_coordinates(kind, h, alpha, a_e, lag):
    """h_sc = h_mid + a_e alpha_e: the state space is the similarity diag(T, T, I) of today's, so the
    open-loop eigenvalues agree to 1e-12 at every airspeed, and only B's plunge row changes."""
    sc, mid = _plunge_pair(kind, a_e, lag=lag)
    n_q = len(sc.coordinate_names())
    for U in (0.5, 3.0, 6.0, 9.0, 12.0):
        A_sc, A_mid = sc.state_space(U)[0], mid.state_space(U)[0]
        assert_same_spectrum(np.linalg.eigvals(A_mid), np.linalg.eigvals(A_sc), rtol=1e-12)
        Tx = np.eye(A_sc.shape[0])
        Tx[h, alpha] = Tx[n_q + h, n_q + alpha] = a_e
        np.testing.assert_allclose(Tx @ A_mid, A_sc @ Tx, rtol=1e-12, atol=1e-12 * np.abs(A_sc).max())
    B_sc, B_mid = sc.coefficients().B, mid.coefficients().B
    np.testing.assert_allclose(Tx @ B_mid, B_sc, rtol=1e-12, atol=1e-12 * np.abs(B_sc).max())
    Tq = Tx[:n_q, :n_q]
    np.testing.assert_allclose(mid.mass_matrix(), Tq.T @ sc.mass_matrix() @ Tq, rtol=1e-12, atol=1e-14)
    assert mid.state_names == sc.state_names


@pytest.mark.parametrize("kind", ["airfoil", "aircraft"])
def test_mid_chord_plunge_makes_b_independent_of_the_structural_design(kind):
    """The paper (its Eq. 23) has B independent of p. With h at the shear centre B's h_dot entry
    moves with a_e (443, 1001, 3233 at a_e = -0.5, -0.4, 0); measured at mid-chord it does not,
    nor with x_bar."""
    designs = [(-0.5, 5.0), (-0.4, 5.0), (0.0, 5.0), (0.15, 3.0), (-0.4, 7.0)]
    B = {ref: [(_plunge_pair(kind, a_e, x_bar)[i]).coefficients().B for a_e, x_bar in designs]
         for i, ref in enumerate(("shear_centre", "mid_chord"))}
    scale = np.abs(B["mid_chord"][0]).max()
    for other in B["mid_chord"][1:]:
        np.testing.assert_allclose(other, B["mid_chord"][0], rtol=1e-12, atol=1e-12 * scale)
    h_dot = 3 if kind == "airfoil" else 5
    moving = [b[h_dot, 0] for b in B["shear_centre"][:3]]
    np.testing.assert_allclose(moving, [443.0136, 1000.9848, 3232.8697], rtol=1e-6)


@pytest.mark.parametrize("model", [Airfoil(), Aircraft(tail_ratio=0.5)])
def test_equal_models_share_one_assembly(model, monkeypatch):
    import aeroservo.physics.models as models

    calls = []
    assemble = models._assemble
    monkeypatch.setattr(models, "_assemble", lambda *a, **k: calls.append(1) or assemble(*a, **k))
    monkeypatch.setattr(models, "_STATE_SPACES", type(models._STATE_SPACES)())
    first, again = model.with_(a_e=-0.3), model.with_(a_e=-0.3)
    assert first is not again and first.coefficients() is again.coefficients() and len(calls) == 1
    stepped = first.coefficients(a_e=-0.3 + 1e-30j)  # a complex step, shared among equal models too
    assert again.coefficients(a_e=-0.3 + 1e-30j) is stepped and len(calls) == 2
    # exact values: another a_e, or a zero of the other sign, is never the cached one
    assert model.with_(a_e=-0.2999999999999999).coefficients() is not first.coefficients()
    key = models._state_space_key
    assert key(model.with_(a_e=0.0), ()) != key(model.with_(a_e=-0.0), ()) != key(model.with_(a_e=-0.0), (-0.0,))
    assert key(object(), ()) is None and key(model, (np.array(0.3),)) is None  # not exact: not shared
