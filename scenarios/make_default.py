#!/usr/bin/env python3
"""Writes scenarios/default.json, the scenario `backsub simulate` runs without a file.

Ten hinged panels around a 750 kg hub and ten fuel-slosh particles inside it, no damping (so
energy and angular momentum are conserved and their drift measures the integration), RK4 with
dt = 0.01 s for 100 s. Panel and slosh frequencies (hub held fixed) spread over 0.5-3 rad/s.
The binary embeds the file at build time; rerun this script after changing it (it writes through
the library's own scenario writer, so it needs the Python module built in build/python):
    PYTHONPATH=build/python /usr/bin/python3 scenarios/make_default.py > scenarios/default.json
The python.default_scenario test checks that default.json is what this script writes.
"""
import math

import backsub


def panel(i):
    phi = 2 * math.pi * i / 10
    c, s = math.cos(phi), math.sin(phi)
    mass = 50 + 5 * i                     # 50 ... 95 kg
    d = 1.0 + 0.1 * i                     # 1.0 ... 1.9 m, hinge to center of mass
    length, width, thick = 2 * d, 1.0 + 0.05 * i, 0.03
    inertia = [[mass * (width**2 + thick**2) / 12, 0, 0],
               [0, mass * (length**2 + thick**2) / 12, 0],
               [0, 0, mass * (length**2 + width**2) / 12]]
    omega = 0.5 + 2.5 * i / 9             # 0.5 ... 3 rad/s about the hinge, hub held fixed
    k = round((inertia[1][1] + mass * d * d) * omega**2, 3)
    # The panel extends outward along n from a hinge on the hub's side (r_ScB = r_HB - d h1 with
    # h1 = -n). Even panels flap out of the hub's xy plane, odd ones swing in it.
    c, s = (0.0 if abs(x) < 1e-15 else x for x in (c, s))  # sin(pi) is 1.2e-16, not 0
    h1 = [-c, -s, 0.0]
    if i % 2 == 0:
        h2, h3 = [s, -c, 0.0], [0.0, 0.0, 1.0]
    else:
        h2, h3 = [0.0, 0.0, 1.0], [-s, c, 0.0]
    return {"mass": mass, "I_Sc_S": inertia, "d": round(d, 10), "k": k, "c": 0,
            "r_HB_B": [round(1.2 * c, 15), round(1.2 * s, 15), 0.4 if i % 2 else -0.4],
            "dcm_HB": [h1, h2, h3],
            "theta": round(0.02 + 0.01 * i, 10) * (-1) ** i, "theta_dot": 0}


DIRECTIONS = [(1, 0, 0), (0, 1, 0), (0, 0, 1), (1, 1, 1), (1, -2, 0.5), (-0.3, 0.4, 1),
              (2, 1, -1), (0, -1, 3), (1, 1, 0), (-1, 0.2, 0.7)]


def slosh(i):
    phi = 2 * math.pi * i / 10 + 0.3
    mass = 5 + round(15 * i / 9, 6)       # 5 ... 20 kg
    omega = 3.0 - 2.5 * i / 9             # 3 ... 0.5 rad/s
    p = DIRECTIONS[i]
    n = math.sqrt(sum(x * x for x in p))
    p_hat = [x / n for x in p]
    assert abs(math.sqrt(sum(x * x for x in p_hat)) - 1) < 1e-15
    return {"mass": mass, "k": round(mass * omega**2, 4), "c": 0,
            "r_PB_B": [round(0.3 * math.cos(phi), 12), round(0.3 * math.sin(phi), 12), 0.2 if i % 2 else -0.2],
            "p_hat_B": p_hat,
            "rho": round(0.01 + 0.004 * i, 10), "rho_dot": 0}


def scenario():
    return {
        "hub": {"mass": 750, "r_BcB_B": [0.02, -0.01, 0.05],
                "I_Bc_B": [[900, 12, -8], [12, 800, 15], [-8, 15, 600]],
                "r_BN_N": [0, 0, 0], "v_BN_N": [0, 0, 0], "sigma_BN": [0, 0, 0],
                "omega_BN_B": [0.05, -0.04, 0.03]},
        "hinged_rigid_bodies": [panel(i) for i in range(10)],
        "linear_spring_mass_dampers": [slosh(i) for i in range(10)],
        "simulation": {"integrator": "rk4", "dt": 0.01, "duration": 100, "output_every": 10},
    }


def main():
    print(backsub.from_dict(scenario()).to_json(), end="")


if __name__ == "__main__":
    main()
