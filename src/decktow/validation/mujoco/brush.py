"""The brush tire of the MuJoCo check (``tire.model = "brush"``), written again from docs/guides/tire-models.md.

Pacejka's brush model of the contact patch (parabolic pressure, combined slip) with a first-order relaxation
in travelled distance and load-dependent slip stiffness and friction, on the tire's two deflection states
(the paper tire's, ``deflection_x`` and ``deflection_y``: activations of :mod:`.plant`, integrated by
MuJoCo's RK4). Plain Python, as :mod:`.laws`; nothing is imported from ``decktow.physics``. The equations are
those of the guide, section "The brush model".
"""

from __future__ import annotations

import math

LOAD_FACTOR_FLOOR = 0.05  # g_C and g_mu are at least this (docs/guides/tire-models.md, "Load dependence")
# A friction coefficient below this is taken as it (a frictionless direction or deck zone, mu = 0, would make
# theta = C / (3 mu Fz) infinite): that direction carries about 1e-6 Fz at most (the guide, "Load dependence")
MIN_FRICTION = 1e-6


def load_factors(fz, nominal_load, q_c, q_mu):
    """``(g_C, g_mu)`` at the load Fz [N]: ``g = max(1 + q dfz, 0.05)`` with ``dfz = (Fz - Fz0) / Fz0``.

    ``C(Fz) = C0 (Fz / Fz0) g_C`` and ``mu(Fz) = mu0 g_mu``.

    References
    ----------
    docs/guides/tire-models.md, "Load dependence" (Pacejka, Tire and Vehicle Dynamics, 3rd ed. 2012, ch. 4:
    the Magic Formula's ``mu = p_D1 (1 + p_D2 dfz)``).
    """
    dfz = (fz - nominal_load) / nominal_load
    return max(1.0 + q_c * dfz, LOAD_FACTOR_FLOOR), max(1.0 + q_mu * dfz, LOAD_FACTOR_FLOOR)


def steady_force(a_x, a_y, cap_x, cap_y):
    """The steady brush force of the normalised slips ``a_i = theta_i s_i`` [N], and lambda = |a|.

    ``F_i = -mu_i Fz a_i (3 - 3 lambda + lambda^2)`` below full sliding (lambda < 1), ``-mu_i Fz a_i / lambda``
    at and beyond it (on the friction ellipse); ``cap_i = mu_i(Fz) Fz``. Returns (F_x, F_y, lambda).

    References
    ----------
    docs/guides/tire-models.md, "Steady state" (Pacejka, ch. 3: the parabolic-pressure brush model and
    its combined slip).
    """
    lam = math.hypot(a_x, a_y)
    shape = 3.0 - 3.0 * lam + lam * lam if lam < 1.0 else 1.0 / lam
    return -cap_x * a_x * shape, -cap_y * a_y * shape, lam


class BrushLaw:
    """One tire's brush law: its parameters and :meth:`forces`.

    ``C_x0 = longitudinal_stiffness_coefficient Fz0`` [N], ``C_y0 = cornering_stiffness_coefficient Fz0``
    [N/rad]; the relaxation lengths sigma_x, sigma_y [m] (default: the tire's radius); the nominal load Fz0
    [N] (default: the tire's static load in the parked configuration, ``static_load``, which :mod:`.plant`
    derives again with :func:`.laws.static_tire_loads`); the load sensitivities q_C, q_mu; the tread
    dampings c_x, c_y [N s/m] (the tire's ``longitudinal_damping``, ``lateral_damping``).

    References
    ----------
    docs/guides/tire-models.md, "Parameters and defaults".
    """

    def __init__(self, tire, static_load):
        b = tire.brush
        self.fz0 = float(static_load) if b.nominal_load is None else b.nominal_load
        self.c0 = (b.longitudinal_stiffness_coefficient * self.fz0, b.cornering_stiffness_coefficient * self.fz0)
        sx, sy = b.relaxation_length_longitudinal, b.relaxation_length_lateral
        self.sigma = (tire.radius if sx is None else sx, tire.radius if sy is None else sy)
        self.q_c, self.q_mu = b.stiffness_load_sensitivity, b.friction_load_sensitivity
        self.damping = (tire.longitudinal_damping, tire.lateral_damping)

    def forces(self, deflection, slip, speed, fz, mu):
        """The deck's force on the tire [N] and the deflection rates [m/s]: (F_x, F_y, du/dt, dv/dt).

        ``deflection`` (u, v) [m]; ``slip`` (V_sx, V_sy) [m/s], the slip velocity of the contact material
        point along the rolling direction and laterally; ``speed`` V_x [m/s], the velocity of the contact
        point (the wheel's material point there without its spin) relative to the deck along the rolling
        direction, either sign: the guide's "rolling speed along the wheel's heading" (it is not the wheel's
        spin times its radius; ``V_sx = V_x - h Omega``); ``fz`` the normal force [N]; ``mu`` (mu_x0, mu_y0),
        the friction coefficients at the contact point at the nominal load.

        - Transient: ``du/dt = V_sx - |V_x| u / sigma_x`` (v alike), the transient slips ``s_i = u_i /
          sigma_i``;
        - sliding relaxation: with ``lambda_s = |(theta_x s_x, theta_y s_y)| > 1`` each rate loses
          ``beta_i (1 - 1 / lambda_s) u_i``, ``beta_i = C_i(Fz) / (sigma_i c_i)``;
        - damping: the force is the steady law (:func:`steady_force`) of the demand ``s_d,i = s_i + c_i r_i /
          C_i(Fz)``, r_i the deflection rate, with ``theta_i = C_i(Fz) / (3 mu_i(Fz) Fz)``;
        - off the deck (Fz <= 0): no force, ``du/dt = -C_x0 u / (sigma_x c_x)`` (v alike).

        References
        ----------
        docs/guides/tire-models.md, "Transient", "Damping", "Sliding" (Pacejka, ch. 7: the
        single-contact-point transient model with its relaxation length).
        """
        (u, v), (c_x0, c_y0), (sig_x, sig_y), (c_x, c_y) = deflection, self.c0, self.sigma, self.damping
        if fz <= 0.0:
            return 0.0, 0.0, -c_x0 * u / (sig_x * c_x), -c_y0 * v / (sig_y * c_y)
        g_c, g_mu = load_factors(fz, self.fz0, self.q_c, self.q_mu)
        stiff_x, stiff_y = c_x0 * fz / self.fz0 * g_c, c_y0 * fz / self.fz0 * g_c  # C(Fz)
        mu_x, mu_y = max(mu[0], MIN_FRICTION) * g_mu, max(mu[1], MIN_FRICTION) * g_mu  # mu(Fz)
        th_x, th_y = stiff_x / (3.0 * mu_x * fz), stiff_y / (3.0 * mu_y * fz)
        s_x, s_y = u / sig_x, v / sig_y
        rolling = abs(speed)
        r_x, r_y = slip[0] - rolling * s_x, slip[1] - rolling * s_y
        lam_s = math.hypot(th_x * s_x, th_y * s_y)
        if lam_s > 1.0:  # beyond full sliding the deflection relaxes back to the sliding surface
            back = 1.0 - 1.0 / lam_s
            r_x -= stiff_x / (sig_x * c_x) * back * u
            r_y -= stiff_y / (sig_y * c_y) * back * v
        a_x = th_x * (s_x + c_x * r_x / stiff_x)
        a_y = th_y * (s_y + c_y * r_y / stiff_y)
        f_x, f_y, _ = steady_force(a_x, a_y, mu_x * fz, mu_y * fz)
        return f_x, f_y, r_x, r_y
