"""Independent-derivation test: Kane's method in sympy.physics.mechanics versus the runtime.

The system is a hub with two hinged rigid bodies and two linear spring-mass-dampers, with external
force and torque, at random valid parameters and a random state (nonzero attitude, rates, effector
coordinates and rates, r_BcB_B, r_BN_N).  kane_model.py derives it the textbook way (no code shared
with generator/) and evaluates it in 40-digit mpmath arithmetic, so the reference is exact to well
below double round-off and every difference seen is the runtime's.

oracle_dump (path in BACKSUB_ORACLE_DUMP, set by ctest) prints the runtime's M, f, accelerations
per method and diagnostics for the same description; oracle_common.py compares them (the frame
change from Kane's equations to the runtime's and the tolerances are documented there).
"""

import numpy as np
import pytest

import kane_model
from oracle_common import *  # noqa: F401,F403  the shared comparisons, collected here
from oracle_common import Case, nonzero, random_inertia, random_rotation, random_unit

SEEDS = [1, 2, 3]
N_HINGED, N_SLOSH = 2, 2
LAYOUT = [("hinged_rigid_bodies", ["theta"]), ("linear_spring_mass_dampers", ["rho"])]
BLOCKS = [range(6 + i, 7 + i) for i in range(N_HINGED + N_SLOSH)]  # one coordinate each


# ------------------------------------------------------------------ random valid descriptions
def _inertia(rng, lo, hi):
    """Principal second moments uniform in [lo, hi] (random_inertia halves its bounds)."""
    return random_inertia(rng, 2 * lo, 2 * hi)


def random_description(seed):
    rng = np.random.default_rng(seed)
    lst = lambda a: [float(x) for x in np.ravel(a)] if np.ndim(a) == 1 else [lst(r) for r in a]
    sigma = random_unit(rng) * rng.uniform(0.2, 0.8)
    desc = {
        "hub": {
            "mass": float(rng.uniform(500, 1000)),
            "r_BcB_B": lst(rng.uniform(-0.4, 0.4, size=3)),
            "I_Bc_B": lst(_inertia(rng, 100, 500)),
            "r_BN_N": lst(rng.uniform(-30, 30, size=3)),
            "v_BN_N": lst(rng.uniform(-2, 2, size=3)),
            "sigma_BN": lst(sigma),
            "omega_BN_B": [nonzero(rng, 0.05, 0.3) for _ in range(3)],
        },
        "hinged_rigid_bodies": [],
        "linear_spring_mass_dampers": [],
        "external": {
            "force_B": [nonzero(rng, 1, 20) for _ in range(3)],
            "torque_B": [nonzero(rng, 0.5, 10) for _ in range(3)],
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
            "dcm_HB": lst(random_rotation(rng)),
            "theta": nonzero(rng, 0.05, 0.6),
            "theta_dot": nonzero(rng, 0.02, 0.3),
        })
    for _ in range(N_SLOSH):
        desc["linear_spring_mass_dampers"].append({
            "mass": float(rng.uniform(5, 30)),
            "k": float(rng.uniform(50, 300)),
            "c": float(rng.uniform(1, 10)),
            "r_PB_B": lst(rng.uniform(-1, 1, size=3)),
            "p_hat_B": lst(random_unit(rng)),
            "rho": nonzero(rng, 0.02, 0.2),
            "rho_dot": nonzero(rng, 0.02, 0.2),
        })
    return desc


@pytest.fixture(scope="module")
def model():
    kane_model.check_sympy_conventions()
    return kane_model.KaneModel(N_HINGED, N_SLOSH)


_cases = {}


@pytest.fixture(params=SEEDS, ids=[f"seed{s}" for s in SEEDS])
def case(request, model, dump_exe):
    """Exact parameters and SymPy's symbolic rotations: the reference M is symmetric to 1e-30."""
    seed = request.param
    if seed not in _cases:
        _cases[seed] = Case("spec_hinged_slosh", seed, random_description(seed), dump_exe,
                            model.evaluate, LAYOUT, BLOCKS, "1e-30")
    return _cases[seed]


# ------------------------------------------------------------------ tests

def test_description_is_valid(case):
    """The random parameters satisfy the documented validity rules (docs/scenario-format.md) (so the comparison is meaningful)."""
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
