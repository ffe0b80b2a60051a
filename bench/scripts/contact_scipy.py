#!/usr/bin/env python3
"""The contact model (a) of docs/performance.md in Python/SciPy: solve_ivp RK45 at rtol = atol = 1e-6,
100 s simulated, output every 1 ms (t_eval). Same equations and parameters as bench/models.h
(span_params) and bench/hand_models.h (ModalContactRhs). Prints wall time, steps and RHS evaluations.

  python3 bench/scripts/contact_scipy.py [--t-end 100] [--modes 5] [--json out.json]
"""
import argparse
import json
import math
import time

import numpy as np
from scipy.integrate import solve_ivp


def params(modes=5, points=(4.3,), L=10.0, E=2.1e11, rho=7850.0, Do=0.1714, Di=0.0714, P=5e4, zeta=5e-4,
           clearance=0.01, K=1e9, eta0=0.03):
    A = math.pi * (Do**2 - Di**2) / 4
    I = math.pi * (Do**4 - Di**4) / 64
    EI, mu = E * I, rho * A
    n = np.arange(1, modes + 1)
    b = n * math.pi / L
    m = np.full(modes, mu * L / 2)
    k0 = L / 2 * EI * b**4
    k = L / 2 * (EI * b**4 - P * b**2)
    c = 2 * zeta * m * np.sqrt(k0 / m)
    phi = np.array([np.sin(n * math.pi * x / L) for x in points])  # contacts x modes
    x0 = np.zeros(2 * modes + len(points))
    x0[0] = eta0
    x0[2 * modes:] = phi[:, 0] * eta0
    return dict(m=m, k=k, c=c, phi=phi, clearance=clearance, K=K, x0=x0, modes=modes)


def make_rhs(p):
    N, inv_m, k, c, phi, cl, K = p["modes"], 1.0 / p["m"], p["k"], p["c"], p["phi"], p["clearance"], p["K"]
    counter = [0]

    def rhs(t, x):
        counter[0] += 1
        q, pm, w = x[:N], x[N:2 * N], x[2 * N:]
        v = pm * inv_m
        d = np.abs(w) - cl
        F = np.where(d > 0, K * np.sign(w) * np.maximum(d, 0.0) ** 1.5, 0.0)
        dx = np.empty_like(x)
        dx[:N] = v
        dx[N:2 * N] = -k * q - c * v - phi.T @ F
        dx[2 * N:] = phi @ v
        return dx

    return rhs, counter


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--t-end", type=float, default=100.0)
    ap.add_argument("--modes", type=int, default=5)
    ap.add_argument("--json", default="")
    a = ap.parse_args()
    p = params(modes=a.modes)
    rhs, counter = make_rhs(p)
    t_eval = np.linspace(0.0, a.t_end, int(round(a.t_end / 1e-3)) + 1)
    t0 = time.perf_counter()
    sol = solve_ivp(rhs, (0.0, a.t_end), p["x0"], method="RK45", rtol=1e-6, atol=1e-6, t_eval=t_eval)
    wall = time.perf_counter() - t0
    steps = (counter[0] - 2) // 6  # RK45 (FSAL): 6 evaluations per step attempt + 2 for the initial step
    res = dict(t_end=a.t_end, wall_seconds=wall, rhs_evaluations=counter[0], step_attempts_est=steps,
               status=int(sol.status), w_end=float(sol.y[2 * a.modes, -1]), samples=int(sol.t.size),
               ns_per_rhs=1e9 * wall / counter[0])
    print(json.dumps(res, indent=2))
    if a.json:
        with open(a.json, "w") as f:
            json.dump(res, f, indent=2)


if __name__ == "__main__":
    main()
