"""`backsub linearize` against sympy.physics.mechanics' own KanesMethod.linearize.

The system is kane_model.py's independent derivation (no code shared with generator/) of a hub
with one hinged rigid body and one linear spring-mass-damper, with external force and torque, at
a random valid, non-equilibrium state (attitude, rates, deflections and their rates all nonzero).
The parameters are substituted as 40-digit Floats into the Linearizer's matrices, and the
operating point includes u' (from Kane's M u' = f at that state), which the linearisation of
M(q) u' about a moving state needs.

Kane's state is [q; u] = [r_BN_N, sigma_BN, theta, rho, v_BN_N (N components), omega_BN_B,
thetaDot, rhoDot]; backsub's is [r, v, sigma, omega, theta, thetaDot, rho, rhoDot]: the test
permutes. The external loads are constant symbols in kane_model.py, not dynamic inputs, so their
columns of B are M^{-1} df/dF_B and M^{-1} df/dL_B from the same Kane equations.

Tolerance: each column of A and B normwise, 1e-10 relative. The runtime's A is exact to rounding
(automatic differentiation of a back-stable solve): errors of order cond(M) eps = 1e-14 are
expected; 1e-10 leaves room and still rejects any wrong term (O(1) of some entry).
"""
import json
import os
import subprocess

import mpmath
import numpy as np
import pytest
import sympy as sp
from sympy.physics.mechanics import dynamicsymbols

import kane_model
from test_kanes_method import random_description

mpmath.mp.dps = 40
COLUMN_TOL = 1e-10


def one_panel_one_slosh(seed):
    desc = random_description(seed)
    desc["hinged_rigid_bodies"] = desc["hinged_rigid_bodies"][:1]
    desc["linear_spring_mass_dampers"] = desc["linear_spring_mass_dampers"][:1]
    return desc


def kane_linearization(desc):
    km = kane_model.KaneModel(1, 1, numeric=False)
    kane = km.kane
    params = {sym: sp.Float(repr(float(get(desc))), 40) for sym, get in km.params}
    hub = desc["hub"]
    (panel,), (slosh,) = desc["hinged_rigid_bodies"], desc["linear_spring_mass_dampers"]
    q_values = list(hub["r_BN_N"]) + list(hub["sigma_BN"]) + [panel["theta"], slosh["rho"]]
    u_values = list(hub["v_BN_N"]) + list(hub["omega_BN_B"]) + [panel["theta_dot"], slosh["rho_dot"]]
    op = {s: sp.Float(repr(float(v)), 40) for s, v in zip(km.q + km.u, q_values + u_values)}

    M = sp.Matrix(kane.mass_matrix).xreplace(params).xreplace(op)
    forcing = sp.Matrix(kane.forcing)
    f = forcing.xreplace(params)
    M_num = mpmath.matrix(M.evalf(40).tolist())
    u_dot = mpmath.lu_solve(M_num, mpmath.matrix(f.xreplace(op).evalf(40).tolist()))
    t = dynamicsymbols._t
    op_dot = {u.diff(t): sp.Float(mpmath.nstr(u_dot[i], 40), 40) for i, u in enumerate(km.u)}

    lin = kane.to_linearizer()
    for name in ["f_0", "f_1", "f_2", "f_3", "f_4", "f_c", "f_v", "f_a"]:
        setattr(lin, name, sp.Matrix(getattr(lin, name)).xreplace(params))
    A, _ = lin.linearize(op_point=[op, op_dot], A_and_B=True)
    A = np.array(sp.Matrix(A).evalf(40).tolist(), dtype=float)

    # Load columns: d u'/d load = M^{-1} df/d load (f is linear in the loads; M is free of them).
    loads = [next(s for s, _ in km.params if s.name == f"{kind}_{i}")
             for kind in ("F_B", "L_B") for i in range(3)]
    B = np.zeros((16, 6))
    for j, load in enumerate(loads):
        dfd = forcing.diff(load).xreplace(params).xreplace(op).evalf(40)
        column = mpmath.lu_solve(M_num, mpmath.matrix(dfd.tolist()))
        B[8:, j] = [float(c) for c in column]
    return A, B


# backsub state index -> Kane [q; u] index
PERM = [0, 1, 2, 8, 9, 10, 3, 4, 5, 11, 12, 13, 6, 14, 7, 15]


def worst_column_error(ours, ref):
    """Relative per column; a zero reference column must be matched exactly."""
    errs = [np.linalg.norm(ours[:, j] - ref[:, j]) / np.linalg.norm(ref[:, j])
            if np.linalg.norm(ref[:, j]) > 0 else (0.0 if not ours[:, j].any() else np.inf)
            for j in range(ref.shape[1])]
    return max(errs), int(np.argmax(errs))


@pytest.fixture(scope="module")
def exe():
    path = os.environ.get("BACKSUB_EXE")
    if not path:
        pytest.fail("BACKSUB_EXE is not set (ctest sets it to the backsub executable)")
    return path


def test_linearize_matches_kanes_method_linearize(exe, tmp_path):
    kane_model.check_sympy_conventions()
    desc = one_panel_one_slosh(seed=4)
    scenario = tmp_path / "scenario.json"
    scenario.write_text(json.dumps(desc))
    proc = subprocess.run([exe, "linearize", str(scenario), "--json"], capture_output=True,
                          text=True, timeout=60)
    assert proc.returncode == 0, proc.stderr
    ours = json.loads(proc.stdout)
    assert ours["states"][12:] == ["hinged_rigid_bodies_0_theta", "hinged_rigid_bodies_0_theta_dot",
                                   "linear_spring_mass_dampers_0_rho",
                                   "linear_spring_mass_dampers_0_rho_dot"]
    A_ours, B_ours = np.array(ours["A"]), np.array(ours["B"])

    A_kane, B_kane = kane_linearization(desc)
    A_ref = A_kane[np.ix_(PERM, PERM)]
    B_ref = B_kane[PERM, :]
    errA, colA = worst_column_error(A_ours, A_ref)
    errB, colB = worst_column_error(B_ours, B_ref)
    print(f"A: worst column error {errA:.3e} (column {ours['states'][colA]}); "
          f"B: {errB:.3e} (column {ours['inputs'][colB]})")
    assert errA <= COLUMN_TOL, f"A column {ours['states'][colA]}: {errA:.3e}"
    assert errB <= COLUMN_TOL, f"B column {ours['inputs'][colB]}: {errB:.3e}"
    # Same eigenvalues (the modal analysis works on the same A).
    lam_ours = np.linalg.eigvals(A_ours)
    for lam in np.linalg.eigvals(A_ref):
        if abs(lam) > 1e-6:  # the free hub's zero eigenvalues scatter by sqrt(eps)
            assert np.min(np.abs(lam_ours - lam)) <= 1e-8 * abs(lam), lam
