"""Benchmark: batched LQR cost grid versus a plain loop over scipy's CARE solver.

Builds a family of random 12-state typical sections (plunge, pitch, flap, a
second-order flap actuator and four Jones-type aerodynamic lag states) whose
state matrix is exactly ``A(U) = A0 + U A1 + U**2 A2``, then computes the LQR
cost ``J = X0' P X0`` on a (designs x airspeeds) grid three ways in this
process:

* ``cost_grid_from_coefficients(..., workers=1)``,
* ``cost_grid_from_coefficients(..., workers=2)``,
* a Python loop calling ``scipy.linalg.solve_continuous_are`` per point,

prints grid points per second, the speed ratios and the largest relative
difference in ``J`` (must be <= 1e-8), and exits non-zero when a check fails.

Run from the repository root::

    PYTHONPATH=src .venv/bin/python tests/benchmarks/bench_cost_grid.py --designs 81 --speeds 81

``--system aircraft`` (the default) uses the pipeline's own Fig. 3 grid; ``--system random``
a synthetic family.
"""

from __future__ import annotations

import argparse
import sys
import time

import numpy as np
import scipy.linalg as sla

from aeroservo import Aircraft, Airfoil
from aeroservo.design.control import initial_state, output_weights, weighted_coefficients
from aeroservo.linalg.cost_grid_kernel import cost_grid_from_coefficients
from aeroservo.linalg.lqr_status import is_usable_lqr_status

# the paper's initial condition (weighting units) for the real models
PAPER_X0 = {"alpha_e": 0.1745, "alpha_e_dot": -0.07635}

RHO = 1.225  # air density [kg/m^3]
SEMICHORD = 0.5  # b [m]
JONES_LAGS = (0.0455, 0.3)  # Jones' Wagner-function poles [-], times U/b
JONES_WEIGHTS = (0.165 * 0.0455, 0.335 * 0.3)


def typical_section_family(n_designs: int, seed: int = 0):
    """Random typical sections with a flap actuator, as A(U) coefficients.

    States: ``[h, alpha, beta, h', alpha', beta', xi, xi', z1, z2, z3, z4]``
    with plunge ``h`` [m] (down positive), pitch ``alpha`` and flap ``beta``
    [rad], commanded-flap actuator state ``xi`` [rad] and lag states ``z``.
    Input: flap command [rad].

    Returns
    -------
    A0, A1, A2 : ndarray, shape (M, 12, 12)
        ``A(U) = A0 + U A1 + U**2 A2`` [1/s], [1/m], [s/m^2].
    B : ndarray, shape (M, 12, 1)
    """
    rng = np.random.default_rng(seed)
    n = 12
    A0 = np.zeros((n_designs, n, n))
    A1 = np.zeros((n_designs, n, n))
    A2 = np.zeros((n_designs, n, n))
    B = np.zeros((n_designs, n, 1))
    b = SEMICHORD
    q, qd = slice(0, 3), slice(3, 6)  # structure; actuator states 6-7, lag states 8-11
    for i in range(n_designs):
        m = rng.uniform(40.0, 60.0)  # mass per span [kg/m]
        a = rng.uniform(-0.5, -0.2)  # elastic axis [semichords aft of mid-chord]
        x_a, r2_a = rng.uniform(0.1, 0.3), rng.uniform(0.2, 0.3)
        x_b, r2_b = rng.uniform(0.005, 0.02), rng.uniform(0.004, 0.01)
        w_h, w_a, w_b = 2 * np.pi * rng.uniform(1.5, 2.5), 2 * np.pi * rng.uniform(4, 6), 2 * np.pi * rng.uniform(8, 12)
        w_act, z_act = rng.uniform(120.0, 180.0), 0.7
        c_off = 0.6  # hinge line [semichords aft of mid-chord]
        S_a, S_b = m * x_a * b, m * x_b * b
        I_a, I_b = m * r2_a * b**2, m * r2_b * b**2
        I_ab = I_b + (c_off - a) * b * S_b
        Mq = np.array([[m, S_a, S_b], [S_a, I_a, I_ab], [S_b, I_ab, I_b]])
        k_b = I_b * w_b**2  # flap spring = actuator stiffness to the command
        Kq = np.diag([m * w_h**2, I_a * w_a**2, k_b])
        Dq = 2 * 0.01 * np.sqrt(np.diag(Kq) * np.diag(Mq)) * np.eye(3)
        Minv = np.linalg.inv(Mq)

        # Lift from the 3/4-chord downwash w = r1 . q' + U s1 . q; flap hinge
        # moment from its own downwash w2 = r2 . q' + U s2 . q.
        t_b = rng.uniform(0.4, 0.6)
        r1 = np.array([1.0, b * (0.5 - a), rng.uniform(0.1, 0.2) * b])
        s1 = np.array([0.0, 1.0, t_b])
        e1 = np.array([-1.0, b * (0.5 + a), -0.05 * b])  # lift -> generalised forces
        r2 = np.array([0.0, 0.0, rng.uniform(0.02, 0.05) * b])
        s2 = np.array([0.0, 0.0, rng.uniform(0.05, 0.1)])
        e2 = np.array([0.0, 0.0, -rng.uniform(0.05, 0.1) * b**2])
        lift = 2 * np.pi * RHO * b

        A0[i, q, qd] = np.eye(3)
        A0[i, qd, q] = -Minv @ Kq
        A0[i, qd, qd] = -Minv @ Dq
        A0[i, qd, 6] = Minv @ np.array([0.0, 0.0, k_b])
        A0[i, 6, 7] = 1.0
        A0[i, 7, 6] = -(w_act**2)
        A0[i, 7, 7] = -2 * z_act * w_act
        B[i, 7, 0] = w_act**2
        for r, s, e, z in ((r1, s1, e1, (8, 9)), (r2, s2, e2, (10, 11))):
            # circulatory force 2 pi rho b U [w/2 + (U/b) sum c_j z_j]
            A1[i, qd, qd] += 0.5 * lift * Minv @ np.outer(e, r)
            A2[i, qd, q] += 0.5 * lift * Minv @ np.outer(e, s)
            for zj, lag_pole, weight in zip(z, JONES_LAGS, JONES_WEIGHTS):
                A2[i, qd, zj] += lift / b * weight * (Minv @ e)
                A0[i, zj, qd] = r  # z_j' = -lag (U/b) z_j + w
                A1[i, zj, q] = s
                A1[i, zj, zj] = -lag_pole / b
    return A0, A1, A2, B


def loop_reference(A0, A1, A2, B, C, Q, R, U, X0):
    """The plain approach: one scipy CARE per grid point."""
    Qc = C.T @ Q @ C
    Rm = np.array([[R]])
    J = np.empty((A0.shape[0], U.size))
    for i in range(A0.shape[0]):
        for k, u in enumerate(U):
            P = sla.solve_continuous_are(A0[i] + u * A1[i] + u * u * A2[i], B[i], Qc, Rm)
            J[i, k] = X0 @ P @ X0
    return J


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--designs", type=int, default=81, help="number of structural designs M")
    parser.add_argument("--speeds", type=int, default=81, help="number of airspeeds K")
    parser.add_argument("--u-min", type=float, default=5.0, help="lowest airspeed [m/s]")
    parser.add_argument("--u-max", type=float, default=80.0, help="highest airspeed [m/s]")
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--repeats", type=int, default=1, help="timing repeats (best is kept)")
    parser.add_argument("--system", choices=("aircraft", "airfoil", "random"), default="aircraft",
                        help="the project's Fig. 3 aircraft (default), the Fig. 5 airfoil, or a random family")
    args = parser.parse_args(argv)

    if args.system == "random":
        A0, A1, A2, B = typical_section_family(args.designs, args.seed)
        n = A0.shape[1]
        C = np.eye(n)[:8]  # the non-aerodynamic states
        Q = np.diag([100.0, 100.0, 1.0, 1.0, 1.0, 0.1, 1.0, 0.01])
        U = np.linspace(args.u_min, args.u_max, args.speeds)
        X0 = np.zeros(n)
        X0[:3] = [0.01, 0.02, 0.0]  # plunge [m] and pitch [rad] disturbance
    else:
        # the pipeline's own grid: a_e over [-0.6, 0.2], U_des over [1, 10], omega_h weighting
        model = Aircraft() if args.system == "aircraft" else Airfoil()
        A0, A1, A2, B, C = weighted_coefficients(model, np.linspace(-0.6, 0.2, args.designs), "omega_h")
        n = A0.shape[1]
        Q = output_weights(model)
        U = np.linspace(1.0, 10.0, args.speeds)
        X0 = initial_state(model, PAPER_X0)
    R = 1.0
    points = args.designs * args.speeds

    def timed(fn):
        best, out = np.inf, None
        for _ in range(args.repeats):
            t0 = time.perf_counter()
            out = fn()
            best = min(best, time.perf_counter() - t0)
        return out, best

    (J1, status1), t1 = timed(lambda: cost_grid_from_coefficients(A0, A1, A2, B, C, Q, R, U, X0, workers=1))
    (J2, status2), t2 = timed(lambda: cost_grid_from_coefficients(A0, A1, A2, B, C, Q, R, U, X0, workers=2))
    J_loop, t_loop = timed(lambda: loop_reference(A0, A1, A2, B, C, Q, R, U, X0))

    statuses, counts = np.unique(status1, return_counts=True)
    ok = is_usable_lqr_status(status1)
    rel = np.abs(J1[ok] - J_loop[ok]) / np.abs(J_loop[ok])
    max_rel = float(rel.max()) if rel.size else np.nan
    identical = np.array_equal(J1, J2, equal_nan=True) and np.array_equal(status1, status2)

    print(f"system: {args.system}; grid: {args.designs} designs x {args.speeds} speeds = {points} points, n = {n}")
    print("status counts:", dict(zip(statuses.tolist(), counts.tolist())))
    print(f"cost_grid workers=1 : {t1:8.3f} s  {points / t1:10.0f} points/s")
    print(f"cost_grid workers=2 : {t2:8.3f} s  {points / t2:10.0f} points/s")
    print(f"scipy CARE loop     : {t_loop:8.3f} s  {points / t_loop:10.0f} points/s")
    print(f"speed-up vs loop    : workers=1 {t_loop / t1:5.2f}x, workers=2 {t_loop / t2:5.2f}x")
    print(f"max relative |J - J_loop| over ok points: {max_rel:.2e}")
    print(f"workers=1 and workers=2 bitwise identical: {identical}")

    failures = []
    if not ok.all():
        failures.append(f"{np.count_nonzero(~ok)} grid points not ok")
    if not max_rel <= 1e-8:
        failures.append(f"max relative difference {max_rel:.2e} > 1e-8")
    if not identical:
        failures.append("workers=2 result differs from workers=1")
    for failure in failures:
        print("FAIL:", failure)
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())
