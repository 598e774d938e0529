"""Independent-derivation test: Kane's method in sympy.physics.mechanics versus the runtime.

The system is a hub with two hinged rigid bodies and two linear spring-mass-dampers, with external
force and torque, at random valid parameters and a random state (nonzero attitude, rates, effector
coordinates and rates, r_BcB_B, r_BN_N).  kane_model.py derives it the textbook way (no code shared
with generator/) and evaluates it in 40-digit mpmath arithmetic, so the reference is exact to well
below double round-off and every difference seen is the runtime's.

Kane's speeds are u = [v_BN_N (N components); omega_BN_B; qDot], so Kane's M_k u' = f_k has
u' = [rDDot_BN_N; omegaDot_BN_B; qDDot].  The runtime's unknowns are x = [rDDot_BN_B; ...], i.e.
u' = T x with T = blockdiag(dcm_NB, I3, I_n).  Its equations take the B-frame unit vectors as the
translational partial velocities, b_i = sum_j dcm_BN[i, j] n_j, so its rows are T^T times Kane's:
    M = T^T M_k T,   f = T^T f_k.
(This keeps M symmetric, and M_11 = m_total I3 in either frame.)

oracle_dump (path in BACKSUB_ORACLE_DUMP, set by ctest) prints the runtime's M, f, accelerations
per method and diagnostics for the same description.

Tolerances (normwise, ||a - b|| <= tol ||b||, Frobenius/2-norm):
- M, f, diagnostics: 1e-12.  They are sums of products of O(1) terms: expected error a few 1e-16.
- accelerations: 1e-12, and the test also asserts that 1e-12 is above the first-order error bound
  of a backward-stable solve, cond2(M) * 1e-15, so that the tolerance is justified, not loose.
"""

import os

import mpmath
import numpy as np
import pytest

from oracle_common import DIAG_KEYS, TOL, block_report, rel_err, run_dump, to_np

import kane_model

SEEDS = [1, 2, 3]
N_HINGED, N_SLOSH = 2, 2
N_DOF = 6 + N_HINGED + N_SLOSH


# ------------------------------------------------------------------ random valid descriptions
def _rotation(rng):
    """Uniform-ish random proper rotation (QR of a Gaussian matrix, det fixed to +1)."""
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q = q @ np.diag(np.sign(np.diag(r)))
    if np.linalg.det(q) < 0:
        q[:, 0] = -q[:, 0]
    return q


def _inertia(rng, lo, hi):
    """SPD inertia satisfying the triangle inequality strictly: principal moments from positive
    second moments (Ixx = Syy + Szz, ...), rotated to a random frame."""
    s = rng.uniform(lo, hi, size=3)
    principal = np.array([s[1] + s[2], s[0] + s[2], s[0] + s[1]])
    R = _rotation(rng)
    I = R @ np.diag(principal) @ R.T
    return (I + I.T) / 2


def _nonzero(rng, lo, hi):
    """Uniform in [-hi, -lo] U [lo, hi]."""
    return float(rng.choice([-1.0, 1.0]) * rng.uniform(lo, hi))


def _unit(rng):
    v = rng.normal(size=3)
    return v / np.linalg.norm(v)


def random_description(seed):
    rng = np.random.default_rng(seed)
    lst = lambda a: [float(x) for x in np.ravel(a)] if np.ndim(a) == 1 else [lst(r) for r in a]
    sigma = _unit(rng) * rng.uniform(0.2, 0.8)
    desc = {
        "hub": {
            "mass": float(rng.uniform(500, 1000)),
            "r_BcB_B": lst(rng.uniform(-0.4, 0.4, size=3)),
            "I_Bc_B": lst(_inertia(rng, 100, 500)),
            "r_BN_N": lst(rng.uniform(-30, 30, size=3)),
            "v_BN_N": lst(rng.uniform(-2, 2, size=3)),
            "sigma_BN": lst(sigma),
            "omega_BN_B": [_nonzero(rng, 0.05, 0.3) for _ in range(3)],
        },
        "hinged_rigid_bodies": [],
        "linear_spring_mass_dampers": [],
        "external": {
            "force_B": [_nonzero(rng, 1, 20) for _ in range(3)],
            "torque_B": [_nonzero(rng, 0.5, 10) for _ in range(3)],
        },
    }
    for _ in range(N_HINGED):
        desc["hinged_rigid_bodies"].append({
            "mass": float(rng.uniform(20, 80)),
            "I_Sc_S": lst(_inertia(rng, 5, 50)),
            "d": float(rng.uniform(0.5, 2.0)),
            "k": float(rng.uniform(10, 200)),
            "c": float(rng.uniform(0.5, 20)),
            "r_HB_B": lst(rng.uniform(-1.5, 1.5, size=3)),
            "dcm_HB": lst(_rotation(rng)),
            "theta": _nonzero(rng, 0.05, 0.6),
            "theta_dot": _nonzero(rng, 0.02, 0.3),
        })
    for _ in range(N_SLOSH):
        desc["linear_spring_mass_dampers"].append({
            "mass": float(rng.uniform(5, 30)),
            "k": float(rng.uniform(50, 300)),
            "c": float(rng.uniform(1, 10)),
            "r_PB_B": lst(rng.uniform(-1, 1, size=3)),
            "p_hat_B": lst(_unit(rng)),
            "rho": _nonzero(rng, 0.02, 0.2),
            "rho_dot": _nonzero(rng, 0.02, 0.2),
        })
    return desc


@pytest.fixture(scope="module")
def model():
    kane_model.check_sympy_conventions()
    return kane_model.KaneModel(N_HINGED, N_SLOSH)


@pytest.fixture(scope="module")
def dump_exe():
    exe = os.environ.get("BACKSUB_ORACLE_DUMP")
    if not exe:
        pytest.fail("BACKSUB_ORACLE_DUMP is not set (ctest sets it to the oracle_dump executable)")
    assert os.access(exe, os.X_OK), f"BACKSUB_ORACLE_DUMP={exe} is not executable"
    return exe


class Case:
    """Kane reference and runtime dump for one seed."""

    def __init__(self, model, exe, seed):
        self.seed = seed
        self.desc = random_description(seed)
        self.dump = run_dump(exe, self.desc)
        ref = model.evaluate(self.desc)
        self.ref = ref
        n = N_DOF
        dcm_NB = ref["dcm_BN"].T
        T = mpmath.eye(n)
        for i in range(3):
            for j in range(3):
                T[i, j] = dcm_NB[i, j]
        self.Mk, self.fk = ref["M"], ref["f"]
        self.M_ref = T.T * self.Mk * T
        self.f_ref = T.T * self.fk
        self.acc_ref = mpmath.lu_solve(self.Mk, self.fk)  # u' = [rDDot_BN_N; omegaDot; qDDot]
        self.M = np.array(self.dump["M"], dtype=float)
        self.f = np.array(self.dump["f"], dtype=float)


_cases = {}


@pytest.fixture(params=SEEDS, ids=[f"seed{s}" for s in SEEDS])
def case(request, model, dump_exe):
    seed = request.param
    if seed not in _cases:
        _cases[seed] = Case(model, dump_exe, seed)
    return _cases[seed]


# ------------------------------------------------------------------ tests

def test_description_is_valid(case):
    """The random parameters satisfy SPEC's validity rules (so the comparison is meaningful)."""
    d = case.desc
    inertias = [np.array(d["hub"]["I_Bc_B"])] + [np.array(h["I_Sc_S"]) for h in d["hinged_rigid_bodies"]]
    for I in inertias:
        assert np.allclose(I, I.T, rtol=0, atol=1e-12)
        p = np.linalg.eigvalsh(I)
        assert p.min() > 0 and p[0] + p[1] > p[2]
    for h in d["hinged_rigid_bodies"]:
        R = np.array(h["dcm_HB"])
        assert np.allclose(R @ R.T, np.eye(3), atol=1e-12) and abs(np.linalg.det(R) - 1) < 1e-12
    for p in d["linear_spring_mass_dampers"]:
        assert abs(np.linalg.norm(p["p_hat_B"]) - 1) < 1e-12


def test_state_layout(case):
    """oracle_dump packed the state as spacecraft.h documents (hub, then per type, q then qDot)."""
    d = case.desc
    expect = d["hub"]["r_BN_N"] + d["hub"]["v_BN_N"] + d["hub"]["sigma_BN"] + d["hub"]["omega_BN_B"]
    for h in d["hinged_rigid_bodies"]:
        expect += [h["theta"], h["theta_dot"]]
    for p in d["linear_spring_mass_dampers"]:
        expect += [p["rho"], p["rho_dot"]]
    assert case.dump["state"] == expect


def test_mass_matrix_matches_kane(case):
    M_ref = to_np(case.M_ref)
    assert case.M.shape == (N_DOF, N_DOF)
    err = rel_err(case.M, M_ref)
    print(f"seed {case.seed}: rel err M = {err:.3e}")
    assert err <= TOL, f"M differs from T^T M_kane T: rel {err:.3e}; {block_report(case.M, M_ref)}"


def test_forcing_matches_kane(case):
    f_ref = to_np(case.f_ref).ravel()
    assert case.f.shape == (N_DOF,)
    err = rel_err(case.f, f_ref)
    print(f"seed {case.seed}: rel err f = {err:.3e}")
    assert err <= TOL, (f"f differs from T^T f_kane: rel {err:.3e}; "
                        f"{block_report(case.f[:, None], f_ref[:, None])}")


# backsub and householder-qr are the two the project compares; the other solvers are cheap to add.
@pytest.mark.parametrize("method", ["backsub", "householder-qr", "col-piv-qr", "lu", "ldlt"])
def test_accelerations_match_kane(case, method):
    acc_ref = to_np(case.acc_ref).ravel()
    cond = np.linalg.cond(to_np(case.M_ref))
    # A backward-stable solve in double has relative error about cond * eps (eps = 1.1e-16) to
    # first order; 1e-12 must sit above a generous 10x of that, or the tolerance means nothing.
    assert cond * 1e-15 < TOL, f"cond(M) = {cond:.3e} too large for a 1e-12 comparison"
    acc = np.array(case.dump["acc"][method], dtype=float)
    assert acc.shape == (N_DOF,)
    err = rel_err(acc, acc_ref)
    print(f"seed {case.seed}: {method}: rel err acc = {err:.3e} (cond(M) = {cond:.2e})")
    assert err <= TOL, (f"{method} accelerations differ from Kane: rel {err:.3e}; "
                        f"{block_report(acc[:, None], acc_ref[:, None])}")


def test_effector_blocks_are_zero(case):
    """Effectors couple only through the hub: effector-to-effector blocks vanish exactly."""
    n_eff = N_HINGED + N_SLOSH
    for i in range(n_eff):
        for j in range(n_eff):
            if i != j:
                assert case.M[6 + i, 6 + j] == 0.0, (i, j, case.M[6 + i, 6 + j])
                assert case.Mk[6 + i, 6 + j] == 0, (i, j)


def test_mass_matrix_symmetric_positive_definite(case):
    M = case.M
    asym = np.linalg.norm(M - M.T) / np.linalg.norm(M)
    assert asym <= 1e-15, f"runtime M not symmetric: {asym:.3e}"
    Mk = case.Mk
    kasym = mpmath.mnorm(Mk - Mk.T, "F") / mpmath.mnorm(Mk, "F")
    assert kasym < mpmath.mpf("1e-30"), f"Kane M not symmetric: {kasym}"
    np.linalg.cholesky((M + M.T) / 2)  # raises LinAlgError unless positive definite
    assert np.linalg.eigvalsh((M + M.T) / 2).min() > 0


@pytest.mark.parametrize("ours,theirs", DIAG_KEYS, ids=[k for k, _ in DIAG_KEYS])
def test_diagnostics_match_sympy(case, ours, theirs):
    """Energy and momentum from sympy.physics.mechanics (kinetic_energy, angular_momentum)."""
    ref = to_np(case.ref[theirs]).ravel()
    got = np.atleast_1d(np.array(case.dump["diagnostics"][ours], dtype=float))
    assert got.shape == ref.shape, (got.shape, ref.shape)
    err = rel_err(got, ref)
    print(f"seed {case.seed}: {ours}: rel err {err:.3e}")
    assert err <= TOL, f"{ours}: rel {err:.3e}; ours {got.tolist()} sympy {ref.tolist()}"
