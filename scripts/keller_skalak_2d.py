#!/usr/bin/python3
"""The 2D Keller-Skalak-type prediction for a cell of fixed elliptical shape in shear flow.

Keller & Skalak (J. Fluid Mech. 120, 1982) treat the cell as an ellipse (here in 2D: semi-axes
a1 >= a2, a cylinder per unit depth) of fixed shape whose inextensible membrane tank-treads: in
the cell's frame the membrane and the inner fluid (viscosity lambda mu) move with the linear
field u_t = omega (-(a1/a2) y, (a2/a1) x), which maps the ellipse onto itself, while the ellipse
turns at Omega. Two balances fix omega and Omega for a given inclination theta in the shear
u = gamma_dot y x_hat (outer viscosity mu):

  torque:  the outer fluid's torque on the cell is zero,
  energy:  the outer fluid's power on the tank-treading membrane equals the inner dissipation
           4 pi lambda mu a1 a2 e^2,  e = (omega/2)(a2/a1 - a1/a2).

The outer flow is 2D Stokes flow with the cell's boundary velocity, solved here by the method of
fundamental solutions (Stokeslets on a confocal ellipse inside the cell, least squares on the
boundary; the Stokeslet's stress gives the traction). The inclination then follows
d theta/dt = Omega(theta): tank-treading where Omega(theta) = 0 has a stable root (omega there is
the tank-treading rate, the rate of the tagged particle's ellipse angle), tumbling where Omega < 0
for every theta. Checked: a rigid ellipse (omega = 0) turns at Jeffery's 2D rate
-gamma_dot (a1^2 sin^2 theta + a2^2 cos^2 theta)/(a1^2 + a2^2) (test below, to 1e-6).

    /usr/bin/python3 scripts/keller_skalak_2d.py A1 A2 LAMBDA [GAMMA_DOT]   -> theta (deg), rate (rad/s)
    /usr/bin/python3 scripts/keller_skalak_2d.py --test
"""
import sys

import numpy as np


class Ellipse:
    def __init__(self, a1, a2, m=480, n=240, depth=0.6):
        self.a1, self.a2 = a1, a2
        t = 2 * np.pi * (np.arange(m) + 0.5) / m
        self.x = np.stack([a1 * np.cos(t), a2 * np.sin(t)], axis=1)
        tang = np.stack([-a1 * np.sin(t), a2 * np.cos(t)], axis=1)
        self.ds = np.linalg.norm(tang, axis=1) * 2 * np.pi / m
        self.nrm = np.stack([tang[:, 1], -tang[:, 0]], axis=1) / np.linalg.norm(tang, axis=1)[:, None]  # outward
        # Sources on a confocal ellipse inside: a = c cosh xi, b = c sinh xi, at xi0 (1 - depth).
        c = np.sqrt(a1 * a1 - a2 * a2) if a1 > a2 else 0.0
        if c > 0:
            xi = np.arctanh(a2 / a1) * (1 - depth)
            s1, s2 = c * np.cosh(xi), c * np.sinh(xi)
        else:
            s1 = s2 = a1 * (1 - depth)
        ts = 2 * np.pi * np.arange(n) / n
        self.y = np.stack([s1 * np.cos(ts), s2 * np.sin(ts)], axis=1)

    def solve(self, ub, mu=1.0):
        """Outer flow with boundary velocity ub (m x 2) decaying at infinity (zero net force):
        returns the traction sigma.n on the boundary (m x 2)."""
        d = self.x[:, None, :] - self.y[None, :, :]
        r2 = (d ** 2).sum(-1)
        # u_i = (1/(4 pi mu)) (-delta_ij ln r + d_i d_j / r^2) F_j
        g = np.empty((len(self.x), 2, len(self.y), 2))
        for i in range(2):
            for j in range(2):
                g[:, i, :, j] = ((-0.5 * np.log(r2)) * (i == j) + d[..., i] * d[..., j] / r2) / (4 * np.pi * mu)
        a = g.reshape(2 * len(self.x), 2 * len(self.y))
        # Zero net force (both components), weighted like the boundary rows.
        w = np.sqrt(self.ds).repeat(2)
        rows = [a * w[:, None]]
        cons = np.zeros((2, 2 * len(self.y)))
        cons[0, 0::2] = cons[1, 1::2] = 1.0 / (4 * np.pi * mu) * np.sqrt(self.ds.sum())
        f, *_ = np.linalg.lstsq(np.vstack(rows + [cons]), np.concatenate([ub.reshape(-1) * w, [0, 0]]), rcond=1e-13)
        F = f.reshape(len(self.y), 2)
        # sigma_ik = -(1/pi) d_i d_j d_k F_j / r^4
        dF = (d * F[None, :, :]).sum(-1)
        sig = -(1 / np.pi) * d[..., :, None] * d[..., None, :] * (dF / r2 ** 2)[..., None, None]
        sig = sig.sum(1)
        return np.einsum("mik,mk->mi", sig, self.nrm)

    def torque(self, t):
        return (self.ds * (self.x[:, 0] * t[:, 1] - self.x[:, 1] * t[:, 0])).sum()

    def power(self, t, u):
        return (self.ds * (t * u).sum(1)).sum()


class Model:
    """The outer flows of the four boundary fields the balances need (rotation, tank-treading,
    the off-diagonal and the diagonal strain of the cell's frame), solved once per shape: the
    shear in the cell's frame at inclination theta is a combination of them."""

    def __init__(self, a1, a2, mu=1.0):
        self.a1, self.a2, self.mu = a1, a2, mu
        e = self.e = Ellipse(a1, a2)
        x = e.x
        self.phi = {
            "rot": np.stack([-x[:, 1], x[:, 0]], axis=1),
            "tt": np.stack([-(a1 / a2) * x[:, 1], (a2 / a1) * x[:, 0]], axis=1),
            "off": np.stack([x[:, 1], x[:, 0]], axis=1),    # e_xy = 1
            "diag": np.stack([x[:, 0], -x[:, 1]], axis=1),  # e_xx = -e_yy = 1
        }
        self.t = {k: e.solve(v, mu) for k, v in self.phi.items()}
        self.tinf = {"off": np.einsum("ik,mk->mi", 2 * mu * np.array([[0, 1], [1, 0]]), e.nrm),
                     "diag": np.einsum("ik,mk->mi", 2 * mu * np.array([[1, 0], [0, -1]]), e.nrm)}

    def rates(self, lam, theta, gamma_dot=1.0):
        """(Omega, omega) at inclination theta (rad): u = gamma_dot y x_hat in the lab frame is,
        in the cell's frame, the rotation -gamma_dot/2 plus the strain gamma_dot/2 with e_xy =
        cos 2 theta, e_xx = -sin 2 theta."""
        e, t, phi, mu = self.e, self.t, self.phi, self.mu
        w = {"rot": -0.5 * gamma_dot, "off": 0.5 * gamma_dot * np.cos(2 * theta),
             "diag": -0.5 * gamma_dot * np.sin(2 * theta)}
        t3 = sum(w[k] * t[k] for k in w)
        tinf = w["off"] * self.tinf["off"] + w["diag"] * self.tinf["diag"]
        e1 = 0.5 * (self.a2 / self.a1 - self.a1 / self.a2)
        # torque:  Omega T_rot + omega T_tt - T_3 = 0
        # energy:  P_inf + Omega P_rot,tt + omega P_tt,tt - P_3,tt = 4 pi lam mu a1 a2 e1^2 omega
        m = np.array([[e.torque(t["rot"]), e.torque(t["tt"])],
                      [e.power(t["rot"], phi["tt"]),
                       e.power(t["tt"], phi["tt"]) - 4 * np.pi * lam * mu * self.a1 * self.a2 * e1 ** 2]])
        rhs = np.array([e.torque(t3), e.power(t3, phi["tt"]) - e.power(tinf, phi["tt"])])
        return np.linalg.solve(m, rhs)


def predict(a1, a2, lam, gamma_dot, model=None):
    """Tank-treading: (True, inclination rad, rate rad/s); tumbling: (False, None, mean turn rate)."""
    md = model or Model(a1, a2)
    thetas = np.linspace(-np.pi / 2, np.pi / 2, 721)
    om = np.array([md.rates(lam, t, gamma_dot)[0] for t in thetas])
    # A stable root: Omega crosses zero from + to - with increasing theta.
    for k in range(len(thetas) - 1):
        if om[k] > 0 >= om[k + 1]:
            lo, hi = thetas[k], thetas[k + 1]
            for _ in range(60):
                mid = 0.5 * (lo + hi)
                if md.rates(lam, mid, gamma_dot)[0] > 0:
                    lo = mid
                else:
                    hi = mid
            th = 0.5 * (lo + hi)
            return True, th, md.rates(lam, th, gamma_dot)[1]
    # Tumbling: the period of d theta/dt = Omega(theta) over half a turn (pi).
    period = np.trapz(1 / np.abs(om), thetas) * 2
    return False, None, -2 * np.pi / period


def critical_ratio(a1, a2, model=None):
    """The smallest viscosity ratio at which the cell tumbles (bisection)."""
    md = model or Model(a1, a2)
    lo, hi = 0.0, 1000.0
    if predict(a1, a2, hi, 1.0, md)[0]:
        return float("inf")
    for _ in range(40):
        mid = 0.5 * (lo + hi)
        if predict(a1, a2, mid, 1.0, md)[0]:
            lo = mid
        else:
            hi = mid
    return 0.5 * (lo + hi)


def test():
    a1, a2, g = 4.0, 1.0, 1.0
    md = Model(a1, a2)
    e = md.e
    for th in (0.0, 0.4, 1.1):
        w = {"rot": -0.5 * g, "off": 0.5 * g * np.cos(2 * th), "diag": -0.5 * g * np.sin(2 * th)}
        t3 = sum(w[k] * md.t[k] for k in w)
        om = e.torque(t3) / e.torque(md.t["rot"])  # a rigid ellipse: torque-free rotation only
        jeffery = -g * (a1 ** 2 * np.sin(th) ** 2 + a2 ** 2 * np.cos(th) ** 2) / (a1 ** 2 + a2 ** 2)
        assert abs(om - jeffery) < 1e-6, (th, om, jeffery)
    circle = Model(1.0, 1.0 - 1e-9)
    assert abs(circle.e.torque(circle.t["rot"]) + 4 * np.pi) < 1e-5, circle.e.torque(circle.t["rot"])
    print("ok: Jeffery's 2D rate and the rotating cylinder's torque (-4 pi mu R^2 Omega) reproduced")


if __name__ == "__main__":
    if sys.argv[1:] == ["--test"]:
        test()
    elif len(sys.argv) in (4, 5):
        a1, a2, lam = map(float, sys.argv[1:4])
        gd = float(sys.argv[4]) if len(sys.argv) == 5 else 1.0
        md = Model(a1, a2)
        tt, th, rate = predict(a1, a2, lam, gd, md)
        print(("tank-treading" if tt else "tumbling"), "inclination_deg", None if th is None else np.degrees(th),
              "rate_rad_per_s", rate, "critical_ratio", critical_ratio(a1, a2, md))
    else:
        sys.exit(__doc__)
