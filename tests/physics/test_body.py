"""decktow.physics.body: Newton-Euler of a rigid body with strut-guided point-mass wheels
(winch paper section 2.1.1, Eqs. 1-2), and its 6x6 LDL^T solver.

Closed forms: a wheel that moves with the body except along its unit strut axis ``a`` adds the
mass matrix ``m_w G^T (I - a a^T) G`` with ``G = [I, -[rho]x]`` (the wheel's acceleration is
``acc + alpha x rho``, less the free axial part), and moves ``(k, rho x k)``, ``k = a h + m_w bias``,
to the right-hand side.
"""

from __future__ import annotations

import numpy as np
from hypothesis import given, settings
from hypothesis import strategies as st
from hypothesis.extra.numpy import arrays

from decktow.physics.body import add_wheel, init_body_system, solve_spd6

SETTINGS = settings(deadline=None, max_examples=200)

MASS, INERTIA = 13_000.0, (18_000.0, 32_666.7, 50_666.7)  # Table 1

elem = st.floats(min_value=-10.0, max_value=10.0, allow_nan=False, allow_infinity=False)
coord = st.floats(min_value=-6.0, max_value=6.0, allow_nan=False)
vec3 = st.tuples(coord, coord, coord)
unit3 = (
    st.tuples(elem, elem, elem)
    .filter(lambda v: np.linalg.norm(v) > 1e-2)
    .map(lambda v: tuple(np.array(v) / np.linalg.norm(v)))
)
wheel_mass = st.floats(min_value=1.0, max_value=500.0)


def skew(r):
    return np.array([[0.0, -r[2], r[1]], [r[2], 0.0, -r[0]], [-r[1], r[0], 0.0]])


def full(M):
    """The symmetric matrix whose lower triangle the kernel stores (the strict upper is unused)."""
    return np.tril(M) + np.tril(M, -1).T


def bare_body(force=(0.0, 0.0, 0.0), moment=(0.0, 0.0, 0.0), omega=(0.0, 0.0, 0.0)):
    M = np.zeros((6, 6))
    rhs = np.zeros(6)
    init_body_system(M, rhs, MASS, *INERTIA, force, moment, omega)
    return M, rhs


# ----------------------------------------------------------------------------- solve_spd6


@SETTINGS
@given(arrays(np.float64, (6, 6), elements=elem), arrays(np.float64, (6,), elements=elem))
def test_solve_spd6_matches_numpy(B, b):
    A = B @ B.T + 0.5 * np.eye(6)  # symmetric positive definite, eigenvalues >= 0.5
    x_ref = np.linalg.solve(A, b)
    Mw, x = A.copy(), b.copy()
    assert solve_spd6(Mw, x)
    cond = np.linalg.cond(A)
    np.testing.assert_allclose(x, x_ref, atol=1e-13 * cond * (1 + np.abs(x_ref).max()))
    np.testing.assert_allclose(A @ x, b, atol=1e-11 * cond * (1 + np.abs(b).max()))


@SETTINGS
@given(arrays(np.float64, (6,), elements=st.floats(1.0, 1e5)), arrays(np.float64, (6,), elements=elem))
def test_solve_spd6_diagonal(d, b):
    Mw, x = np.diag(d), b.copy()
    assert solve_spd6(Mw, x)
    np.testing.assert_allclose(x, b / d, rtol=1e-14)


def test_solve_spd6_refuses_indefinite_matrices():
    A = np.eye(6)
    A[3, 3] = -1.0
    assert not solve_spd6(A.copy(), np.ones(6))
    assert not solve_spd6(np.zeros((6, 6)), np.ones(6))
    # symmetric but indefinite through an off-diagonal term: [[1, 2], [2, 1]] has eigenvalue -1
    A = np.eye(6)
    A[0, 1] = A[1, 0] = 2.0
    assert not solve_spd6(A, np.ones(6))


# ----------------------------------------------------------------------------- rigid body


@SETTINGS
@given(vec3, vec3, st.tuples(elem, elem, elem))
def test_init_body_system_newton_euler(f, mo, w):
    """diag(m, m, m, Ixx, Iyy, Izz) and rhs (F, M - omega x I omega) (Eqs. 1-2)."""
    M, rhs = bare_body(f, mo, w)
    M_used = np.full((6, 6), 7.0)
    init_body_system(M_used, np.zeros(6), MASS, *INERTIA, f, mo, w)  # a reused work array
    np.testing.assert_array_equal(np.tril(M_used), np.diag([MASS, MASS, MASS, *INERTIA]))
    np.testing.assert_array_equal(M, np.diag([MASS, MASS, MASS, *INERTIA]))
    Iw = np.array(INERTIA) * np.array(w)
    np.testing.assert_allclose(rhs, np.concatenate([f, np.array(mo) - np.cross(w, Iw)]), atol=1e-9)


def test_euler_equations_paper_form():
    """Eq. 2, x-component: dwx/dt = (Mx + (Iy - Iz) wy wz) / Ix."""
    w = (0.3, 0.5, -0.2)
    M, rhs = bare_body(moment=(100.0, -50.0, 20.0), omega=w)
    assert solve_spd6(M, rhs)
    Ix, Iy, Iz = INERTIA
    expected = (
        (100.0 + (Iy - Iz) * w[1] * w[2]) / Ix,
        (-50.0 + (Iz - Ix) * w[0] * w[2]) / Iy,
        (20.0 + (Ix - Iy) * w[0] * w[1]) / Iz,
    )
    np.testing.assert_allclose(rhs[3:], expected, rtol=1e-12)


# ----------------------------------------------------------------------------- strut-guided wheels


@SETTINGS
@given(st.lists(st.tuples(wheel_mass, vec3, unit3), min_size=1, max_size=4))
def test_add_wheel_keeps_the_matrix_symmetric_positive_definite(wheels):
    M, rhs = bare_body()
    for mw, rho, axis in wheels:
        add_wheel(M, rhs, mw, rho, axis, 0.0, (0.0, 0.0, 0.0))
    np.testing.assert_array_equal(np.triu(M, 1), 0.0)  # only the lower triangle is stored
    assert np.linalg.eigvalsh(full(M)).min() > 0.0
    assert solve_spd6(M.copy(), np.ones(6))


@SETTINGS
@given(wheel_mass, vec3, unit3, st.floats(-1e5, 1e5), vec3)
def test_add_wheel_closed_form(mw, rho, axis, h, bias):
    M0, rhs0 = bare_body()
    M, rhs = M0.copy(), rhs0.copy()
    add_wheel(M, rhs, mw, rho, axis, h, bias)
    a = np.array(axis)
    G = np.hstack([np.eye(3), -skew(rho)])
    P = np.eye(3) - np.outer(a, a)
    np.testing.assert_allclose(full(M) - full(M0), mw * G.T @ P @ G, atol=1e-9 * mw * (1 + np.dot(rho, rho)))
    k = a * h + mw * np.array(bias)
    np.testing.assert_allclose(rhs - rhs0, -np.concatenate([k, np.cross(rho, k)]), atol=1e-9 * (1 + np.abs(k).max()))


def test_wheel_adds_mass_only_across_its_strut():
    """Translational block: m along the strut axis (the wheel slides freely), m + m_w across it."""
    M, rhs = bare_body()
    add_wheel(M, rhs, 150.0, (0.0, 0.0, -2.5), (0.0, 0.0, 1.0), 0.0, (0.0, 0.0, 0.0))
    np.testing.assert_allclose(np.diag(M)[:3], [13_150.0, 13_150.0, 13_000.0])
    # the wheel 2.5 m below the CG adds m_w d^2 to roll and pitch inertia, nothing to yaw
    np.testing.assert_allclose(np.diag(M)[3:], [18_000.0 + 150 * 6.25, 32_666.7 + 150 * 6.25, 50_666.7])


def test_pendulum_wheel_dynamics():
    """Horizontal push F at the CG, one 150 kg wheel 2.5 m below it on a vertical strut, no gravity:
    hand-derived planar solution. Unknowns a (CG) and alpha (pitch); the wheel moves with
    a_w = a + alpha * d (x component, d = 2.5 m below):  F = m a + m_w (a + alpha d) and
    0 = Iy alpha + m_w d (a + alpha d)  (moments about the CG)."""
    m, mw, d, Iy, F = MASS, 150.0, 2.5, INERTIA[1], 1000.0
    M, rhs = bare_body(force=(F, 0.0, 0.0))
    add_wheel(M, rhs, mw, (0.0, 0.0, -d), (0.0, 0.0, 1.0), 0.0, (0.0, 0.0, 0.0))
    assert solve_spd6(M, rhs)
    A = np.array([[m + mw, mw * d], [mw * d, Iy + mw * d * d]])
    a, alpha = np.linalg.solve(A, [F, 0.0])
    # body-y rotation of a point below the CG: (alpha_y e_y) x (-d e_z) = -alpha_y d e_x, so alpha_y = -alpha
    np.testing.assert_allclose([rhs[0], rhs[4]], [a, -alpha], rtol=1e-12)
    np.testing.assert_allclose(rhs[[1, 2, 3, 5]], 0.0, atol=1e-15)
