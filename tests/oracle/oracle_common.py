"""The runner both oracle suites share: random valid values, running oracle_dump, the frame change
from Kane's equations to the runtime's, and the comparisons themselves.

A suite provides a `case` fixture whose object is a `Case`; `from oracle_common import *` then
collects the comparisons below into it. The tolerances (normwise, ||a - b|| <= tol ||b||):
- M, f, diagnostics: 1e-12. They are sums of products of O(1) terms: expected error a few 1e-16.
- accelerations: 1e-12, and the test asserts that 1e-12 is above the first-order error bound of
  a backward-stable solve, cond2(M) * 1e-15, so that the tolerance is justified, not loose.

Kane's speeds are u = [v_BN_N (N components); omega_BN_B; qDot], so Kane's M_k u' = f_k has
u' = [rDDot_BN_N; omegaDot_BN_B; qDDot]. The runtime's unknowns are x = [rDDot_BN_B; ...], i.e.
u' = T x with T = blockdiag(dcm_NB, I3, I_n). Its equations take the B-frame unit vectors as the
translational partial velocities, b_i = sum_j dcm_BN[i, j] n_j, so its rows are T^T times Kane's:
    M = T^T M_k T,   f = T^T f_k.
(This keeps M symmetric, and M_11 = m_total I3 in either frame.)
"""
import json
import os
import subprocess

import mpmath
import numpy as np
import pytest

__all__ = ["dump_exe", "test_state_layout", "test_mass_matrix_matches_kane",
           "test_forcing_matches_kane", "test_accelerations_match_kane",
           "test_effector_blocks_are_zero", "test_mass_matrix_symmetric_positive_definite",
           "test_diagnostics_match_sympy"]

TOL = 1e-12  # normwise relative agreement required everywhere
METHODS = ["backsub", "householder-qr", "col-piv-qr", "lu", "ldlt"]

# (field of oracle_dump's "diagnostics", key of the SymPy reference)
DIAG_KEYS = [
    ("totalEnergy", "T"),
    ("angularMomentum_N", "H_N"),
    ("rotationalEnergy", "Trot"),
    ("rotationalAngularMomentum_N", "Hrot_N"),
    ("orbitalEnergy", "Torb"),
    ("orbitalAngularMomentum_N", "Horb_N"),
    ("mass", "mass"),
    ("r_CN_N", "r_CN_N"),
]

# (system, quantity) -> largest relative difference seen; conftest.py prints it after the run.
REPORT = {}


# ------------------------------------------------------------------ random valid values
def random_rotation(rng):
    """Random proper rotation (QR of a Gaussian matrix, det fixed to +1)."""
    q, r = np.linalg.qr(rng.normal(size=(3, 3)))
    q = q @ np.diag(np.sign(np.diag(r)))
    if np.linalg.det(q) < 0:
        q[:, 0] = -q[:, 0]
    return q


def random_inertia(rng, lo, hi):
    """SPD inertia satisfying the triangle inequality strictly: principal moments from positive
    second moments (Ixx = Syy + Szz, ...) in [lo/2, hi/2], rotated to a random frame; exactly
    symmetric."""
    s = rng.uniform(lo / 2, hi / 2, size=3)
    principal = np.array([s[1] + s[2], s[0] + s[2], s[0] + s[1]])
    R = random_rotation(rng)
    I = R @ np.diag(principal) @ R.T
    return (I + I.T) / 2


def nonzero(rng, lo, hi):
    """Uniform in [-hi, -lo] U [lo, hi]."""
    return float(rng.choice([-1.0, 1.0]) * rng.uniform(lo, hi))


def random_unit(rng):
    v = rng.normal(size=3)
    return v / np.linalg.norm(v)


def to_list(a):
    a = np.asarray(a, dtype=float)
    return float(a) if a.ndim == 0 else [to_list(x) for x in a]


# ------------------------------------------------------------------ comparing
def rel_err(a, b):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    nb = np.linalg.norm(b)
    return float(np.linalg.norm(a - b) / nb) if nb > 0 else float(np.linalg.norm(a - b))


def to_np(m):
    return np.array(m.tolist(), dtype=float)


def block_report(a, b):
    """Largest entrywise differences, for failure messages."""
    a, b = np.atleast_2d(np.asarray(a, float)), np.atleast_2d(np.asarray(b, float))
    d = np.abs(a - b)
    idx = np.dstack(np.unravel_index(np.argsort(-d, axis=None)[:6], d.shape))[0]
    return "; ".join(f"[{i},{j}] ours={a[i, j]:.17g} kane={b[i, j]:.17g}" for i, j in idx)


def run_dump(exe, desc):
    proc = subprocess.run([exe], input=json.dumps(desc), capture_output=True, text=True,
                          timeout=60)
    assert proc.returncode == 0, f"oracle_dump failed ({proc.returncode}): {proc.stderr}"
    return json.loads(proc.stdout)


@pytest.fixture(scope="session")
def dump_exe():
    exe = os.environ.get("BACKSUB_ORACLE_DUMP")
    if not exe:
        pytest.fail("BACKSUB_ORACLE_DUMP is not set (ctest sets it to the oracle_dump executable)")
    assert os.access(exe, os.X_OK), f"BACKSUB_ORACLE_DUMP={exe} is not executable"
    return exe


class Case:
    """One system at one seed: the runtime's dump and the Kane reference in the runtime's frame.

    layout: [(list name, coordinate names)] in state order; blocks: each effector's speed indices;
    kane_symmetry: how symmetric the reference M must be (exact parameters give 1e-30; rotation
    parameters given in double only about 1e-16, since SymPy assumes them orthonormal)."""

    def __init__(self, name, seed, desc, exe, reference, layout, blocks, kane_symmetry):
        self.name, self.seed, self.desc = name, seed, desc
        self.layout, self.blocks, self.kane_symmetry = layout, blocks, kane_symmetry
        self.n_dof = 6 + sum(len(r) for r in blocks)
        self.dump = run_dump(exe, desc)
        self.ref = reference(desc)
        dcm_NB = self.ref["dcm_BN"].T
        T = mpmath.eye(self.n_dof)
        for i in range(3):
            for j in range(3):
                T[i, j] = dcm_NB[i, j]
        self.Mk, self.fk = self.ref["M"], self.ref["f"]
        self.M_ref = T.T * self.Mk * T
        self.f_ref = T.T * self.fk
        self.acc_ref = mpmath.lu_solve(self.Mk, self.fk)  # u' = [rDDot_BN_N; omegaDot; qDDot]
        self.M = np.array(self.dump["M"], dtype=float)
        self.f = np.array(self.dump["f"], dtype=float)

    def label(self):
        return f"{self.name} seed {self.seed}"

    def record(self, quantity, err):
        """Largest relative difference per system and quantity (printed by conftest at the end)."""
        key = (self.name, quantity)
        REPORT[key] = max(REPORT.get(key, 0.0), err)


# ------------------------------------------------------------------ the comparisons
def test_state_layout(case):
    """oracle_dump packed the state as spacecraft.h documents (hub, then per type in registry
    order, per effector its coordinates then their rates)."""
    d = case.desc
    expect = d["hub"]["r_BN_N"] + d["hub"]["v_BN_N"] + d["hub"]["sigma_BN"] + d["hub"]["omega_BN_B"]
    for list_name, coords in case.layout:
        for e in d.get(list_name, []):
            expect += [e[c] for c in coords] + [e[c + "_dot"] for c in coords]
    assert case.dump["state"] == expect


def test_mass_matrix_matches_kane(case):
    M_ref = to_np(case.M_ref)
    assert case.M.shape == (case.n_dof, case.n_dof)
    err = rel_err(case.M, M_ref)
    case.record("M", err)
    print(f"{case.label()}: rel err M = {err:.3e}")
    assert err <= TOL, f"M differs from T^T M_kane T: rel {err:.3e}; {block_report(case.M, M_ref)}"


def test_forcing_matches_kane(case):
    f_ref = to_np(case.f_ref).ravel()
    assert case.f.shape == (case.n_dof,)
    err = rel_err(case.f, f_ref)
    case.record("f", err)
    print(f"{case.label()}: rel err f = {err:.3e}")
    assert err <= TOL, (f"f differs from T^T f_kane: rel {err:.3e}; "
                        f"{block_report(case.f[:, None], f_ref[:, None])}")


@pytest.mark.parametrize("method", METHODS)
def test_accelerations_match_kane(case, method):
    acc_ref = to_np(case.acc_ref).ravel()
    cond = np.linalg.cond(to_np(case.M_ref))
    # A backward-stable solve in double has relative error about cond * eps (eps = 1.1e-16) to
    # first order; 1e-12 must sit above a generous 10x of that, or the tolerance means nothing.
    assert cond * 1e-15 < TOL, f"cond(M) = {cond:.3e} too large for a 1e-12 comparison"
    acc = np.array(case.dump["acc"][method], dtype=float)
    assert acc.shape == (case.n_dof,)
    err = rel_err(acc, acc_ref)
    case.record(f"acc[{method}]", err)
    case.record("cond(M)", cond)
    print(f"{case.label()}: {method}: rel err acc = {err:.3e} (cond(M) = {cond:.2e})")
    assert err <= TOL, (f"{method} accelerations differ from Kane: rel {err:.3e}; "
                        f"{block_report(acc[:, None], acc_ref[:, None])}")


def test_effector_blocks_are_zero(case):
    """Effectors couple only through the hub: blocks between different effectors vanish exactly
    (a multi-coordinate effector's own block need not)."""
    for a, ra in enumerate(case.blocks):
        for b, rb in enumerate(case.blocks):
            if a == b:
                continue
            for i in ra:
                for j in rb:
                    assert case.M[i, j] == 0.0, (i, j, case.M[i, j])
                    assert case.Mk[i, j] == 0, (i, j)


def test_mass_matrix_symmetric_positive_definite(case):
    M = case.M
    asym = np.linalg.norm(M - M.T) / np.linalg.norm(M)
    assert asym <= 1e-15, f"runtime M not symmetric: {asym:.3e}"
    Mk = case.Mk
    kasym = mpmath.mnorm(Mk - Mk.T, "F") / mpmath.mnorm(Mk, "F")
    assert kasym < mpmath.mpf(case.kane_symmetry), f"Kane M not symmetric: {kasym}"
    np.linalg.cholesky((M + M.T) / 2)  # raises LinAlgError unless positive definite
    assert np.linalg.eigvalsh((M + M.T) / 2).min() > 0


@pytest.mark.parametrize("ours,theirs", DIAG_KEYS, ids=[k for k, _ in DIAG_KEYS])
def test_diagnostics_match_sympy(case, ours, theirs):
    """Energy and momentum from sympy.physics.mechanics (kinetic_energy, angular_momentum)."""
    ref = to_np(case.ref[theirs]).ravel()
    got = np.atleast_1d(np.array(case.dump["diagnostics"][ours], dtype=float))
    assert got.shape == ref.shape, (got.shape, ref.shape)
    err = rel_err(got, ref)
    case.record(ours, err)
    print(f"{case.label()}: {ours}: rel err {err:.3e}")
    assert err <= TOL, f"{ours}: rel {err:.3e}; ours {got.tolist()} sympy {ref.tolist()}"
