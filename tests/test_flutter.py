"""Tests of the exact-Theodorsen flutter oracle (aeroservo.physics.flutter)."""
import numpy as np
import pandas as pd
import pytest
from scipy import optimize, special

import aeroservo
from aeroservo import JONES_WAGNER, Airfoil
from aeroservo.physics import flutter
from aeroservo.physics.flutter import (
    ExactFlutterResult,
    aerodynamic_matrices,
    aerodynamic_matrix,
    exact_flutter,
    exact_flutter_speeds,
    exact_flutter_table,
    flutter_matrix,
    kmethod_sweep,
    structural_matrices,
)
from aeroservo.physics.stability import boundaries_table
from spectra import assert_same_spectrum

# Hodges & Pierce's section (Introduction to Structural Dynamics and Aeroelasticity, ch. 5):
# mu = 20, a = -1/5, c.g. at e = -1/10 (x_alpha = 0.1), r^2 = 6/25, omega_h/omega_theta = 2/5.
HP_OMEGA_THETA = 100.0
HP = Airfoil(mu=20.0, a=-0.2, c=0.9, x_alpha=0.1, r_alpha_sq=0.24, x_beta=0.0, r_beta_sq=0.00625,
             omega_h=0.4 * HP_OMEGA_THETA, omega_alpha=HP_OMEGA_THETA)


# ------------------------------------------------------------------------------------------
# The paper's airfoil (Edwards / Karpel), paper/model.md §17
# ------------------------------------------------------------------------------------------

#: Exact-Theodorsen flutter of the paper's section at a_e = -0.4, flap held (paper/model.md
#: section 7; with the flap free, 6.03, the published 301.5 m/s at b = 1 m, omega_h = 50 rad/s).
EDWARDS_HELD_FLUTTER = 6.06
EDWARDS_HELD_REL = 3e-3


def test_default_airfoil_flap_held():
    af = Airfoil(a_e=-0.4)
    r = exact_flutter(af, flap="held")
    assert isinstance(r, ExactFlutterResult)
    assert r.speed == pytest.approx(EDWARDS_HELD_FLUTTER, rel=EDWARDS_HELD_REL)
    assert r.frequency / af.omega_h == pytest.approx(1.41, abs=0.03)
    assert r.reduced_frequency == pytest.approx(r.frequency / (r.speed * af.omega_h), rel=1e-12)
    assert r.residual <= 1e-8
    assert r.flap == "held"


def test_default_airfoil_flap_free():
    r = exact_flutter(Airfoil(a_e=-0.4), flap="free")
    assert r.speed == pytest.approx(6.03, rel=5e-3)
    assert r.residual <= 1e-8
    # the reversible flap lowers the flutter speed a little at this design
    assert r.speed < exact_flutter(Airfoil(a_e=-0.4), flap="held").speed


@pytest.mark.parametrize("flap", ["held", "free"])
def test_flutter_matrix_singular_and_neighbours_not(flap):
    af = Airfoil(a_e=-0.4)
    r = exact_flutter(af, flap=flap)

    def ratio(U, w):
        s = np.linalg.svd(flutter_matrix(af, U, w, flap), compute_uv=False)
        return s[-1] / s[0]

    assert ratio(r.speed, r.frequency) <= 1e-8
    assert ratio(r.speed * 1.01, r.frequency) > 1e-4
    assert ratio(r.speed, r.frequency * 1.01) > 1e-4


def test_branches_frame_describes_the_sweep():
    r = exact_flutter(Airfoil(a_e=-0.4))
    b = r.branches
    assert {"k", "branch", "g", "U", "frequency"} <= set(b.columns)
    assert sorted(b["branch"].unique()) == [0, 1]
    assert b["k"].min() == pytest.approx(0.02) and b["k"].max() == pytest.approx(3.0)
    assert b["k"].nunique() == 400
    # the flutter point lies on the branch where g changes sign from - to + as U rises
    fl = b[b["branch"] == r.crossings.iloc[0]["branch"]].sort_values("U")
    assert (fl[fl["U"] < 0.98 * r.speed]["g"] < 0).all()
    assert (fl[(fl["U"] > 1.02 * r.speed) & (fl["U"] < 1.2 * r.speed)]["g"] > 0).all()


def test_no_flutter_below_U_max_gives_inf():
    r = exact_flutter(Airfoil(a_e=-0.4), U_max=5.0)
    assert r.speed == np.inf and np.isnan(r.frequency) and np.isnan(r.reduced_frequency)
    assert not r.branches.empty


def test_all_crossings_listed():
    cross = exact_flutter_speeds(Airfoil(a_e=-0.4), U_max=20.0)
    assert {"U", "frequency", "direction", "kind"} <= set(cross.columns)
    assert cross["U"].is_monotonic_increasing
    first = cross[(cross["direction"] == "onset") & (cross["kind"] == "flutter")].iloc[0]
    assert first["U"] == pytest.approx(exact_flutter(Airfoil(a_e=-0.4)).speed, rel=1e-8)
    assert (cross["U"] <= 20.0).all()


@pytest.mark.parametrize("bad", ["locked", "", None, "HELD"])
def test_invalid_flap_raises(bad):
    with pytest.raises(ValueError, match="flap"):
        exact_flutter(Airfoil(), flap=bad)
    with pytest.raises(ValueError, match="flap"):
        exact_flutter_speeds(Airfoil(), flap=bad)


def test_aerodynamic_matrix_agrees_with_section_loads():
    """Two implementations of paper/model.md §4: ours (written out) and the models' load matrices."""
    for a, c, k in [(-0.4, 0.6, 0.23), (0.1, 0.8, 1.3), (-0.7, 0.3, 0.05)]:
        s = aeroservo.section_loads(a, c)
        C = aeroservo.theodorsen_function(k)
        theirs = k * k * s.M_nc - 1j * k * s.D_nc - s.K_nc + 2 * np.outer(s.w, C * (s.e_d + 1j * k * s.e_v))
        np.testing.assert_allclose(aerodynamic_matrix(k, a, c), theirs, rtol=0, atol=1e-12)


def test_aerodynamic_mass_is_symmetric():
    """The apparent-mass part (k**2 term) derives from a kinetic energy, so it is symmetric."""
    a, c = -0.3, 0.55
    def nc(k):
        A = aerodynamic_matrix(k, a, c)
        C = aeroservo.theodorsen_function(k)
        t = aeroservo.t_functions(c, a)
        q3 = np.array([1j * k, 1 + (0.5 - a) * 1j * k, t.T10 / np.pi + t.T11 / (2 * np.pi) * 1j * k])
        w = np.array([-np.pi, np.pi * (a + 0.5), -0.5 * t.T12])
        return A - 2 * np.outer(w, C * q3)
    # Re nc(k) = k^2 M_nc - K_nc: M_nc from a second difference in k
    ks = np.array([0.5, 1.0, 1.5])
    vals = np.array([nc(kk).real for kk in ks])
    M = (vals[2] - 2 * vals[1] + vals[0]) / (2 * 0.5**2)
    np.testing.assert_allclose(M, M.T, atol=1e-12)
    assert np.all(np.linalg.eigvalsh(M) > 0)


# ------------------------------------------------------------------------------------------
# Hodges & Pierce's section against an independent brute-force determinant search
# ------------------------------------------------------------------------------------------

def _hp_sigma_ratio(k, U):
    """sigma_min/sigma_max of the 2-DOF flutter matrix, textbook form, b = m = 1.

    Written from scratch (Hodges & Pierce Eqs. 5.x / Bisplinghoff-Ashley-Halfman): lift
    L = pi rho b^2 (h'' + U th' - b a th'') + 2 pi rho U b C (h' + U th + b (1/2 - a) th'),
    M = pi rho b^2 (b a h'' - U b (1/2 - a) th' - b^2 (1/8 + a^2) th'')
        + 2 pi rho U b^2 (a + 1/2) C (h' + U th + b (1/2 - a) th').
    """
    mu, a, xt, r2 = 20.0, -0.2, 0.1, 0.24
    wt = HP_OMEGA_THETA
    wh = 0.4 * wt
    rho = 1.0 / (np.pi * mu)
    Ud = U * wh  # U/(b omega_h) -> dimensional with b = 1
    w = k * Ud
    s = 1j * w
    h1, h0 = special.hankel2(1, k), special.hankel2(0, k)
    C = h1 / (h1 + 1j * h0)
    # columns: h, theta; L and M per unit amplitude
    L = np.array([np.pi * rho * s * s + 2 * np.pi * rho * Ud * C * s,
                  np.pi * rho * (Ud * s - a * s * s) + 2 * np.pi * rho * Ud * C * (Ud + (0.5 - a) * s)])
    M = np.array([np.pi * rho * a * s * s + 2 * np.pi * rho * Ud * (a + 0.5) * C * s,
                  np.pi * rho * (-Ud * (0.5 - a) * s - (0.125 + a * a) * s * s)
                  + 2 * np.pi * rho * Ud * (a + 0.5) * C * (Ud + (0.5 - a) * s)])
    F = np.array([
        [s * s + wh**2 + L[0], xt * s * s + L[1]],
        [xt * s * s - M[0], r2 * s * s + r2 * wt**2 - M[1]],
    ])
    sv = np.linalg.svd(F, compute_uv=False)
    return sv[-1] / sv[0]


def _brute_force_flutter(k_range, U_range, n=61, zooms=14):
    f = np.vectorize(_hp_sigma_ratio)
    (k0, k1), (U0, U1) = k_range, U_range
    ks, Us = np.linspace(k0, k1, n), np.linspace(U0, U1, n)
    Kg, Ug = np.meshgrid(ks, Us, indexing="ij")
    vals = f(Kg, Ug)
    # the lowest-speed grid cell where the matrix is nearly singular
    i, j = np.unravel_index(np.argmin(vals), vals.shape)
    kc, Uc = ks[i], Us[j]
    dk, dU = (k1 - k0) / (n - 1), (U1 - U0) / (n - 1)
    for _ in range(zooms):
        ks = np.linspace(kc - 2 * dk, kc + 2 * dk, 21)
        Us = np.linspace(Uc - 2 * dU, Uc + 2 * dU, 21)
        Kg, Ug = np.meshgrid(ks, Us, indexing="ij")
        vals = f(Kg, Ug)
        i, j = np.unravel_index(np.argmin(vals), vals.shape)
        kc, Uc, dk, dU = ks[i], Us[j], dk / 5, dU / 5
    return kc, Uc, vals.min()


def test_hodges_pierce_section_against_brute_force():
    r = exact_flutter(HP, flap="held")
    assert np.isfinite(r.speed)
    k_bf, U_bf, smin = _brute_force_flutter((0.05, 1.0), (1.0, 10.0))
    assert smin < 1e-6  # the brute force really found a singular point
    assert r.speed == pytest.approx(U_bf, rel=1e-5)
    assert r.reduced_frequency == pytest.approx(k_bf, rel=1e-5)
    # and the divergence speed of this section is sqrt(8) omega_theta b (paper/model.md §17)
    assert HP.divergence_speed * HP.omega_h / HP_OMEGA_THETA == pytest.approx(np.sqrt(8.0), rel=1e-12)
    # the flutter found lies below divergence, at ~0.65 omega_theta
    assert r.speed < HP.divergence_speed
    assert 0.5 < r.frequency / HP_OMEGA_THETA < 0.8


def test_hodges_pierce_matrix_equals_ours():
    """Our flutter matrix and the textbook one are singular at the same points (same equation)."""
    r = exact_flutter(HP, flap="held")
    assert _hp_sigma_ratio(r.reduced_frequency, r.speed) <= 1e-8


# ------------------------------------------------------------------------------------------
# The Jones-lag state-space model against the exact oracle
# ------------------------------------------------------------------------------------------

def _state_space_flutter(airfoil, U_lo=0.25, U_hi=20.0, n=800):
    """First U where the largest real part of eig(A(U)) rises through 0 (all poles included)."""
    coeffs = airfoil.coefficients()

    def sigma(U):
        return np.linalg.eigvals(coeffs.A(U)).real.max()

    Us = np.linspace(U_lo, U_hi, n)
    s = np.array([sigma(U) for U in Us])
    idx = np.nonzero((s[:-1] < 0) & (s[1:] >= 0))[0]
    if idx.size == 0:
        return np.inf
    i = idx[0]
    return optimize.brentq(sigma, Us[i], Us[i + 1], xtol=1e-12)


@pytest.mark.parametrize("a_e", [-0.5, -0.4, -0.3, -0.2])
def test_state_space_model_close_to_exact(a_e):
    af = Airfoil(a_e=a_e)
    exact = exact_flutter(af, flap="held").speed
    approx = _state_space_flutter(af)
    assert np.isfinite(exact) and np.isfinite(approx)
    assert approx == pytest.approx(exact, rel=1e-2)


def test_sweep_extends_below_k_min_for_fast_flutter():
    """a_e = +0.1, flap held: flutter at k ~ 0.072 is found even when the sweep starts at 0.2."""
    af = Airfoil(a_e=0.1)
    reference = exact_flutter(af, U_max=30.0)
    assert reference.speed == pytest.approx(20.56, rel=2e-3)
    r = exact_flutter(af, U_max=30.0, k_min=0.2)
    assert r.branches["k"].min() < reference.reduced_frequency
    assert r.speed == pytest.approx(reference.speed, rel=1e-9)


@pytest.mark.parametrize("a_e", [-0.5, -0.4, -0.3, -0.2])
def test_state_space_model_equals_its_frequency_domain_twin(a_e):
    """With Jones' C(ik) in the oracle, the lag-state model's crossing must agree to round-off.

    This checks the models' assembly far more sharply than the 1% Jones-vs-exact comparison.
    """
    af = Airfoil(a_e=a_e)
    twin = exact_flutter(af, flap="held", lift_deficiency=lambda k: af.wagner.lift_deficiency(1j * k))
    assert "custom C" in twin.method
    approx = _state_space_flutter(af)
    assert approx == pytest.approx(twin.speed, rel=1e-7)
    ev = np.linalg.eigvals(af.coefficients().A(approx))
    assert np.abs(ev.imag).max() > 0
    # the neutral pole oscillates at the twin's flutter frequency
    neutral = ev[np.argmin(np.abs(ev.real) + np.abs(np.abs(ev.imag) - twin.frequency))]
    assert abs(neutral.real) < 1e-6 and abs(abs(neutral.imag) - twin.frequency) < 1e-6 * twin.frequency


# ------------------------------------------------------------------------------------------
# The Jones approximation's own error over a_e (Fig. 6 data) and the k-method sweep
# ------------------------------------------------------------------------------------------

def _jones_summary(a_e, U_max):
    return boundaries_table([Airfoil(a_e=x) for x in a_e], [{"a_e [-]": x} for x in a_e], U_max)[1]


def test_exact_flutter_table_against_the_textbook_value_and_the_oracle():
    a_e = [-0.4, -0.2, 0.1]
    table = exact_flutter_table(Airfoil(), _jones_summary(a_e, 15.0), 15.0)
    assert list(table.columns) == ["a_e [-]", "U_flutter_exact [-]", "omega_flutter_exact/omega_h [-]",
                                   "U_flutter_jones [-]", "difference [-]", "status"]
    row = table.set_index("a_e [-]").loc[-0.4]
    assert row["U_flutter_exact [-]"] == pytest.approx(EDWARDS_HELD_FLUTTER, rel=EDWARDS_HELD_REL)
    assert row["U_flutter_exact [-]"] == exact_flutter(Airfoil(a_e=-0.4), 15.0).speed
    assert row["U_flutter_jones [-]"] == pytest.approx(6.0068, abs=1e-4)  # the Fig. 6 open-loop curve
    assert row["difference [-]"] == row["U_flutter_jones [-]"] - row["U_flutter_exact [-]"]
    assert row["status"] == "ok" and abs(row["difference [-]"]) < 0.01 * row["U_flutter_exact [-]"]
    # a_e = +0.1: exact flutter at 20.56 (above), so neither flutters below 15
    far = table.set_index("a_e [-]").loc[0.1]
    assert far["status"] == "no_flutter" and np.isnan(far["difference [-]"])
    assert far["U_flutter_exact [-]"] == np.inf


def test_exact_flutter_table_statuses_and_bad_input():
    jones = pd.DataFrame({"a_e [-]": [-0.4, -0.4], "U_flutter [-]": [np.inf, 6.0]})
    table = exact_flutter_table(Airfoil(), jones, 5.0)  # the oracle finds no flutter below 5
    assert list(table["status"]) == ["no_flutter", "no_exact_flutter"]
    assert table["difference [-]"].isna().all()
    with pytest.raises(ValueError, match=r"missing columns \['U_flutter \[-\]'\]"):
        exact_flutter_table(Airfoil(), jones.drop(columns="U_flutter [-]"), 15.0)
    with pytest.raises(ValueError, match="flap"):
        exact_flutter_table(Airfoil(), jones, 15.0, flap="locked")


def test_kmethod_sweep_is_the_oracles_sweep_and_brackets_its_flutter_point():
    af = Airfoil(a_e=-0.4)
    k, Z = kmethod_sweep(af, n_k=400)
    assert k.shape == (400,) and Z.shape == (400, 2) and np.all(np.diff(k) > 0)
    r = exact_flutter(af)
    branches = r.branches
    np.testing.assert_array_equal(branches["Z_real"].to_numpy().reshape(400, 2), Z.real)
    # g = Im Z / Re Z changes sign on the flutter branch between the two k that bracket k_F
    g = Z.imag / Z.real
    j = np.searchsorted(k, r.reduced_frequency)
    branch = int(r.crossings.iloc[0]["branch"])
    assert g[j - 1, branch] * g[j, branch] < 0
    with pytest.raises(ValueError, match="k range"):
        kmethod_sweep(af, k_min=3.0, k_max=0.02)


# ------------------------------------------------------------------------------------------
# The batched k sweep against the scalar functions
# ------------------------------------------------------------------------------------------


@pytest.mark.parametrize("a, c", [(-0.4, 0.6), (0.1, 0.8), (-0.7, 0.3)])
def test_aerodynamic_matrices_equal_the_scalar_matrix_at_every_k(a, c):
    k = np.geomspace(1e-3, 5.0, 57)
    batched = aerodynamic_matrices(k, a, c)
    assert batched.shape == (57, 3, 3)
    for kk, A in zip(k, batched):
        scalar = aerodynamic_matrix(kk, a, c)
        np.testing.assert_allclose(A, scalar, rtol=0, atol=1e-15 * np.abs(scalar).max())
    jones = lambda kk: JONES_WAGNER.lift_deficiency(1j * kk)  # noqa: E731
    np.testing.assert_allclose(aerodynamic_matrices(k, a, c, jones)[7], aerodynamic_matrix(k[7], a, c, jones),
                               rtol=0, atol=1e-15 * np.abs(batched[7]).max())


def test_aerodynamic_matrices_bad_input_and_constant_lift_deficiency():
    k = np.array([0.1, 0.5])
    quasi_steady = aerodynamic_matrices(k, -0.4, 0.6, lambda kk: 1.0)  # a constant C is broadcast
    np.testing.assert_array_equal(quasi_steady[1], aerodynamic_matrix(0.5, -0.4, 0.6, lambda kk: 1.0))
    for bad in ([0.1, 0.0], [0.1, np.nan], [[0.1, 0.2]], [-1.0]):
        with pytest.raises(ValueError, match="invalid k"):
            aerodynamic_matrices(bad, -0.4, 0.6)
    with pytest.raises(ValueError, match="invalid k.*scalar"):
        aerodynamic_matrix(k, -0.4, 0.6)
    with pytest.raises(ValueError, match="invalid lift_deficiency: returned shape"):
        aerodynamic_matrices(k, -0.4, 0.6, lambda kk: np.ones(3))


@pytest.mark.parametrize("flap", ["held", "free"])
def test_kmethod_sweep_equals_the_scalar_eigenproblem_at_every_k(flap):
    """Each sweep row holds the eigenvalues of K^-1 [M + A(k)/(pi mu k^2)] built from the scalar functions."""
    af = Airfoil(a_e=-0.3)
    k, Z = kmethod_sweep(af, flap, n_k=60)
    M, K = structural_matrices(af, flap)
    n = M.shape[0]
    for kk, row in zip(k, Z):
        inertia = M + aerodynamic_matrix(kk, af.a_e, af.c)[:n, :n] / (np.pi * af.mu * kk * kk)
        scalar = np.linalg.eigvals(np.linalg.inv(K) @ inertia)
        # the same set; the sweep orders it by branch (and a batched LAPACK call may round differently)
        assert_same_spectrum(row, scalar, rtol=1e-12)


@pytest.mark.parametrize("n", [2, 3])
def test_track_follows_branches_through_shuffled_columns(n):
    """Branches whose real parts cross (all at k = 0.5) come out one per column, however shuffled."""
    k = np.linspace(0.0, 1.0, 200)
    truth = np.stack([(1.0 + m) * (1 - k) + (2.5 - m) * k + 1j * (0.2 * m + 0.1) for m in range(n)], axis=1)
    shuffled = np.array([row[np.random.default_rng(j).permutation(n)] for j, row in enumerate(truth)])
    shuffled[0] = truth[0]  # the first row fixes the branch numbering
    np.testing.assert_array_equal(flutter._track(shuffled), truth)


def test_sign_changes_are_the_intervals_of_the_scalar_rule():
    rng = np.random.default_rng(3)
    g = rng.choice([-1.0, -0.5, 0.0, 0.5, 1.0, np.nan], size=(40, 3))
    g[-1, 0], g[-2, 0] = 0.0, 1.0  # an interval that ends on an exact zero at the last point
    expected = []
    for br in range(g.shape[1]):
        for j in range(len(g) - 1):
            g0, g1 = g[j, br], g[j + 1, br]
            if not (np.isfinite(g0) and np.isfinite(g1)) or g0 * g1 > 0 or (g0 == 0 and g1 == 0):
                continue
            if g1 == 0 and j + 2 < len(g):
                continue
            expected.append((br, j))
    assert flutter._sign_changes(g) == expected
    assert (0, len(g) - 2) in expected
