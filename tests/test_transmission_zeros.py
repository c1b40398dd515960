"""Tests of aeroservo.linalg.transmission_zeros: verified SISO channel zeros."""

import numpy as np
import pytest
import scipy.linalg as sla

import aeroservo.linalg.transmission_zeros as tz
from aeroservo.linalg.transmission_zeros import output_zeros, siso_zeros
from spectra import assert_same_spectrum


def companion_realisation(num, den):
    """Controllable canonical form of num(s)/den(s), den monic."""
    den = np.asarray(den, float) / den[0]
    n = den.size - 1
    A = np.zeros((n, n))
    A[0, :] = -den[1:]
    A[1:, :-1] = np.eye(n - 1)
    b = np.zeros(n)
    b[0] = 1.0
    c = np.zeros(n)
    c[n - num.size :] = num
    return A, b, c


def test_zeros_of_relative_degree_3_channel_match_numerator_roots_without_spurious_ones():
    true_zeros = np.array([-1.0, -2 + 3j, -2 - 3j, 0.5])
    poles = np.array([-0.5 + 2j, -0.5 - 2j, -1 + 4j, -1 - 4j, -3.0, -0.2 + 6j, -0.2 - 6j])
    A, b, c = companion_realisation(2.5 * np.real(np.poly(true_zeros)), np.real(np.poly(poles)))
    # A dense, orthogonally equivalent realisation: QZ sees no structure.
    T, _ = np.linalg.qr(np.random.default_rng(2).standard_normal((7, 7)))
    out = siso_zeros(T.T @ A @ T, T.T @ b, c @ T)
    assert out.relative_degree == 3
    assert out.zeros.size == true_zeros.size
    assert np.all(out.verified)
    assert np.max(np.abs(out.zeros)) < 10 * np.max(np.abs(true_zeros))
    for z in true_zeros:
        assert np.min(np.abs(out.zeros - z)) <= 1e-6 * abs(z)
    # Whatever QZ returned for the defective infinite eigenvalue was huge.
    assert np.all(np.abs(out.dropped) > 1e3 * np.max(np.abs(true_zeros)))
    assert out.n_removed_states == 0


def test_zeros_exclude_uncontrollable_mode_after_minimal_reduction():
    true_zeros = np.array([-2.0, -0.5 + 1j, -0.5 - 1j])
    poles = np.array([-1.0, -3.0, -1 + 5j, -1 - 5j, -4.0])
    A, b, c = companion_realisation(np.real(np.poly(true_zeros)), np.real(np.poly(poles)))
    # Append a mode at -7 that drives the others but that the input cannot
    # reach: an input-decoupling zero.
    A = sla.block_diag(A, [[-7.0]])
    A[0, -1] = 1.0
    b, c = np.append(b, 0.0), np.append(c, 1.0)
    reduced = siso_zeros(A, b, c)
    assert reduced.n_removed_states == 1
    assert_same_spectrum(reduced.zeros, true_zeros, rtol=1e-8)
    assert np.all(reduced.verified)
    full = siso_zeros(A, b, c, minimal=False)
    decoupling = np.abs(full.zeros + 7.0) < 1e-6
    assert np.count_nonzero(decoupling) == 1
    assert not full.verified[decoupling][0]  # G(-7) does not vanish


def test_zeros_with_feedthrough_are_eigenvalues_of_inverse_system():
    rng = np.random.default_rng(4)
    A = rng.standard_normal((5, 5)) - 2 * np.eye(5)
    b, c, d = rng.standard_normal(5), rng.standard_normal(5), 0.8
    out = siso_zeros(A, b, c, d)
    assert out.relative_degree == 0 and np.all(out.verified)
    expected = np.linalg.eigvals(A - np.outer(b, c) / d)
    assert_same_spectrum(out.zeros, expected, rtol=1e-9)


@pytest.mark.parametrize(
    ("call", "argument"),
    [
        (lambda A, b, c: siso_zeros(A[:2], b, c), "A"),
        (lambda A, b, c: siso_zeros(A, b[:2], c), "b"),
        (lambda A, b, c: siso_zeros(A, b, c[:2]), "c"),
        (lambda A, b, c: siso_zeros(A, b, c, np.ones(2)), "d"),
    ],
)
def test_bad_input_raises_value_error_naming_the_argument(call, argument):
    A, b, c = companion_realisation(np.array([1.0, 2.0]), np.array([1.0, 3.0, 2.0, 1.0]))
    with pytest.raises(ValueError, match=rf"^{argument}\b"):
        call(A, b, c)


def _same_channel(a, b):
    """Two ChannelZeros equal field by field, bit for bit (same machine, two code paths)."""
    for name in ("zeros", "verified", "residual", "cross_check_error", "dropped"):
        assert np.array_equal(getattr(a, name), getattr(b, name)), name
    assert (a.relative_degree, a.n_dropped, a.n_removed_states) == (b.relative_degree, b.n_dropped, b.n_removed_states)


def test_output_zeros_are_each_channels_siso_zeros_exactly():
    # three outputs of one input, one of them (the uncontrollable mode's state) decoupled
    true_zeros = np.array([-2.0, -0.5 + 1j, -0.5 - 1j])
    A, b, c = companion_realisation(np.real(np.poly(true_zeros)), np.real(np.poly([-1.0, -3.0, -1 + 5j, -1 - 5j, -4.0])))
    A = sla.block_diag(A, [[-7.0]])
    A[0, -1] = 1.0
    b = np.append(b, 0.0)
    C = np.vstack([np.append(c, 1.0), np.eye(6)[0], np.eye(6)[2]])
    for minimal in (True, False):
        shared = output_zeros(A, b, C, minimal=minimal)
        assert len(shared) == 3
        for row, got in zip(C, shared):
            _same_channel(got, siso_zeros(A, b, row, minimal=minimal))
    assert_same_spectrum(output_zeros(A, b, C)[0].zeros, true_zeros, rtol=1e-8)
    with pytest.raises(ValueError, match="C must have shape"):
        output_zeros(A, b, C[:, :5])


def test_stacked_transfer_functions_equal_the_point_by_point_loop():
    rng = np.random.default_rng(7)
    A = rng.standard_normal((6, 6)) - 2 * np.eye(6)
    b, c = rng.standard_normal(6), rng.standard_normal(6)
    points = [complex(p) for p in rng.standard_normal(9) + 1j * rng.standard_normal(9)]
    assert tz._transfer_functions(A, b, c, 0.3, points) == [tz._transfer_function(A, b, c, 0.3, s) for s in points]
    # a point exactly at a pole makes the stack singular: point by point, G infinite there
    pole = complex(np.linalg.eigvals(np.diag([1.0, 2.0]))[0])
    got = tz._transfer_functions(np.diag([1.0, 2.0]), np.ones(2), np.ones(2), 0.0, [pole, 3.0 + 0j])
    assert got[0] == (complex(np.inf), 0.0) and got[1] == tz._transfer_function(np.diag([1.0, 2.0]), np.ones(2), np.ones(2), 0.0, 3.0 + 0j)
    assert tz._transfer_function(np.diag([1.0, 2.0]), np.ones(2), np.ones(2), 0.0, 3.0 + 0j)[0] == pytest.approx(0.5 + 1.0)
