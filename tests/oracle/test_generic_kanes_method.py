"""Independent KanesMethod derivation for EVERY registered effector type, with no per-type code.

Systems: for each type registered in the runtime (oracle_dump --list-types, i.e. gen::EffectorTypes
as compiled), the hub plus two effectors of that type; and "mixed", the hub plus one effector of
every type.  model_bridge.py builds each system in sympy.physics.mechanics from the model files'
declarations (generator/models/*.py: bodies, frames, positions, inertias, potential, generalized
forces) and derives velocities, angular velocities and Kane's equations itself; random valid
parameters come from each parameter's shape and rule.  The runtime's M, f, accelerations (all five
methods) and diagnostics must match to 1e-12 relative, exactly like test_kanes_method.py (see its
docstring for the frame transformation M = T^T M_kane T, f = T^T f_kane and the tolerances).

Selection: BACKSUB_ORACLE_SYSTEM=<type_name>|mixed runs one system (ctest runs one per type, so the
listing shows oracle.kanes_method.<type_name>); unset, every system runs.
"""

import json
import os
import subprocess
import zlib
from functools import cached_property, lru_cache

import mpmath
import numpy as np
import pytest

from oracle_common import DIAG_KEYS, TOL, block_report, rel_err, run_dump, to_np

import model_bridge as mb

SEEDS = [1, 2, 3]
METHODS = ["backsub", "householder-qr", "col-piv-qr", "lu", "ldlt"]
MIXED = "mixed"
PER_TYPE_COUNT = 2


# ------------------------------------------------------------------ registry and selection
def _dump_exe():
    return os.environ.get("BACKSUB_ORACLE_DUMP")


@lru_cache(maxsize=None)
def registry():
    """oracle_dump --list-types: what the runtime was compiled with, in state order."""
    exe = _dump_exe()
    if not exe:
        return None
    proc = subprocess.run([exe, "--list-types"], capture_output=True, text=True, timeout=60)
    if proc.returncode != 0:
        raise RuntimeError(f"oracle_dump --list-types failed: {proc.stderr}")
    return json.loads(proc.stdout)


def _all_systems():
    reg = registry()
    names = [t["type_name"] for t in reg["types"]] if reg else []
    return names + [MIXED] if names else []


def _selected_systems():
    wanted = os.environ.get("BACKSUB_ORACLE_SYSTEM")
    return [wanted] if wanted else _all_systems()


SYSTEMS = _selected_systems()


def pytest_generate_tests(metafunc):
    if "system" in metafunc.fixturenames:
        metafunc.parametrize("system", SYSTEMS, indirect=True, scope="module")


@pytest.fixture(scope="session")
def builders():
    mb.check_sympy_conventions()
    return mb.load_models()


@pytest.fixture(scope="session")
def dump_exe():
    exe = _dump_exe()
    if not exe:
        pytest.fail("BACKSUB_ORACLE_DUMP is not set (ctest sets it to the oracle_dump executable)")
    assert os.access(exe, os.X_OK), f"BACKSUB_ORACLE_DUMP={exe} is not executable"
    return exe


class System:
    """A system of effector types (type names in state order) and its Kane derivation."""

    def __init__(self, name, builders):
        reg = registry()
        self.name = name
        self.types = {t["type_name"]: t for t in reg["types"]}
        order = [t["type_name"] for t in reg["types"]]
        if name == MIXED:
            self.members = list(order)
        else:
            if name not in self.types:
                pytest.fail(f"{name} is not a type registered in oracle_dump (registered: {order}); "
                            "reconfigure (cmake) after regenerating generated/")
            self.members = [name] * PER_TYPE_COUNT
        missing = [t for t in self.members if t not in builders]
        if missing:
            pytest.fail(f"registered type(s) {missing} have no model file in generator/models")
        self.hub_builder = next(b for t, b in builders.items() if b().is_hub)
        self.builders = builders
        self.specs = [(builders[t], self.types[t]["list_name"]) for t in self.members]
        self.n_dof = 6 + sum(len(self.types[t]["coords"]) for t in self.members)
        # speed index ranges of each effector instance, for the block test
        self.blocks, k = [], 6
        for t in self.members:
            n = len(self.types[t]["coords"])
            self.blocks.append(range(k, k + n))
            k += n

    @cached_property
    def kane(self):
        """The SymPy derivation (the expensive part), done once, when first needed."""
        return mb.KaneSystem(self.hub_builder, self.specs)


_systems = {}


@pytest.fixture(scope="module")
def system(request, builders, dump_exe):
    name = request.param
    if name not in _systems:
        _systems[name] = System(name, builders)
    return _systems[name]


# ------------------------------------------------------------------ random valid descriptions
def random_description(system, seed):
    rng = np.random.default_rng([seed, zlib.crc32(system.name.encode())])
    hub_model = system.hub_builder()
    sigma = mb.random_unit(rng) * rng.uniform(0.2, 0.8)
    hub = mb.random_params(rng, hub_model, mb.HUB_RANGES)
    hub.update({
        "r_BN_N": mb.to_list(rng.uniform(-30, 30, size=3)),
        "v_BN_N": mb.to_list(rng.uniform(-2, 2, size=3)),
        "sigma_BN": mb.to_list(sigma),
        "omega_BN_B": [mb.nonzero(rng, 0.05, 0.3) for _ in range(3)],
    })
    desc = {
        "hub": hub,
        "external": {
            "force_B": [mb.nonzero(rng, 1, 20) for _ in range(3)],
            "torque_B": [mb.nonzero(rng, 0.5, 10) for _ in range(3)],
        },
    }
    for t in system.members:
        model = system.builders[t]()
        entry = mb.random_params(rng, model)
        entry.update(mb.random_coordinates(rng, model))
        desc.setdefault(model.list_name, []).append(entry)
    return desc


def record(system, quantity, err):
    """Largest relative difference per system and quantity (printed by conftest at the end)."""
    key = (system.name, quantity)
    mb.REPORT[key] = max(mb.REPORT.get(key, 0.0), err)


class Case:
    """Kane reference and runtime dump for one system and seed."""

    def __init__(self, system, exe, seed):
        self.system, self.seed = system, seed
        self.desc = random_description(system, seed)
        self.dump = run_dump(exe, self.desc)
        ref = system.kane.evaluate(self.desc)
        self.ref = ref
        n = system.n_dof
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

    def label(self):
        return f"{self.system.name} seed {self.seed}"


_cases = {}


@pytest.fixture(params=SEEDS, ids=[f"seed{s}" for s in SEEDS])
def case(request, system, dump_exe):
    key = (system.name, request.param)
    if key not in _cases:
        _cases[key] = Case(system, dump_exe, request.param)
    return _cases[key]


# ------------------------------------------------------------------ registry / model-file checks
def _global_check():
    """Checks about all types run with the mixed system (or everything), not once per type."""
    if os.environ.get("BACKSUB_ORACLE_SYSTEM") not in (None, "", MIXED):
        pytest.skip("runs with the mixed system")


def test_oracle_dump_lists_types(dump_exe):
    reg = registry()
    assert reg is not None and reg["types"], "oracle_dump --list-types lists no effector type"


def test_ctest_lists_every_type(dump_exe):
    """CMake discovered the types at configure time (BACKSUB_ORACLE_CTEST_TYPES); a stale
    configuration, or a header layout its parser no longer understands, must not drop a type."""
    _global_check()
    configured = os.environ.get("BACKSUB_ORACLE_CTEST_TYPES")
    if configured is None:
        pytest.skip("not run by ctest")
    registered = sorted(t["type_name"] for t in registry()["types"])
    assert sorted(x for x in configured.split(",") if x) == registered


def test_every_model_file_is_registered(builders, dump_exe):
    """Every effector model file is compiled into the runtime, and nothing else is."""
    _global_check()
    files = sorted(t for t, b in builders.items() if not b().is_hub)
    registered = sorted(t["type_name"] for t in registry()["types"])
    assert files == registered, ("generator/models and the compiled registry differ: regenerate "
                                 "generated/ and rebuild")


def test_registry_matches_model_file(system):
    """The compiled types' parameters and coordinates are the model files' (order included)."""
    reg = registry()
    entries = [("hub", reg["hub"], system.hub_builder())]
    entries += [(t, system.types[t], system.builders[t]()) for t in dict.fromkeys(system.members)]
    for name, compiled, model in entries:
        assert compiled["type_name"] == model.type_name, name
        assert compiled["list_name"] == model.list_name, name
        assert compiled["coords"] == [c.name for c in model.coordinates], name
        assert compiled["params"] == [{"name": p.name, "rule": p.rule, "shape": p.shape}
                                      for p in model.params], name


def test_model_angular_velocity_matches_its_orientation(system):
    """Each body's declared omega_FB_B (which the generator's engine uses) equals the angular
    velocity SymPy derives from the body's dcm_FB (which the oracle uses)."""
    rng = np.random.default_rng(zlib.crc32(system.name.encode()))
    for t in dict.fromkeys(system.members):
        for body, err in mb.omega_discrepancies(system.builders[t](), rng).items():
            assert err < 1e-13, f"{t}.{body}: omega_FB_B differs from d/dt dcm_FB by {err:.3e}"


# ------------------------------------------------------------------ comparisons
def test_description_is_valid(case):
    """The random parameters satisfy their rules (so the comparison is meaningful)."""
    sysm = case.system
    for p in sysm.hub_builder().params:
        mb.check_param_value(p, case.desc["hub"][p.name])
    for t in dict.fromkeys(sysm.members):
        model = sysm.builders[t]()
        for entry in case.desc[model.list_name]:
            for p in model.params:
                mb.check_param_value(p, entry[p.name])


def test_state_layout(case):
    """oracle_dump packed the state as spacecraft.h documents (hub, then per type in registry
    order, per effector its coordinates then their rates)."""
    d = case.desc
    expect = d["hub"]["r_BN_N"] + d["hub"]["v_BN_N"] + d["hub"]["sigma_BN"] + d["hub"]["omega_BN_B"]
    for t in registry()["types"]:
        for e in d.get(t["list_name"], []):
            expect += [e[c] for c in t["coords"]] + [e[c + "_dot"] for c in t["coords"]]
    assert case.dump["state"] == expect


def test_mass_matrix_matches_kane(case):
    M_ref = to_np(case.M_ref)
    assert case.M.shape == (case.system.n_dof, case.system.n_dof)
    err = rel_err(case.M, M_ref)
    record(case.system, "M", err)
    print(f"{case.label()}: rel err M = {err:.3e}")
    assert err <= TOL, f"M differs from T^T M_kane T: rel {err:.3e}; {block_report(case.M, M_ref)}"


def test_forcing_matches_kane(case):
    f_ref = to_np(case.f_ref).ravel()
    assert case.f.shape == (case.system.n_dof,)
    err = rel_err(case.f, f_ref)
    record(case.system, "f", err)
    print(f"{case.label()}: rel err f = {err:.3e}")
    assert err <= TOL, (f"f differs from T^T f_kane: rel {err:.3e}; "
                        f"{block_report(case.f[:, None], f_ref[:, None])}")


@pytest.mark.parametrize("method", METHODS)
def test_accelerations_match_kane(case, method):
    acc_ref = to_np(case.acc_ref).ravel()
    cond = np.linalg.cond(to_np(case.M_ref))
    # A backward-stable solve has relative error about cond * 1.1e-16 to first order; 1e-12 must
    # sit above a generous 10x of that, or the tolerance means nothing.
    assert cond * 1e-15 < TOL, f"cond(M) = {cond:.3e} too large for a 1e-12 comparison"
    acc = np.array(case.dump["acc"][method], dtype=float)
    assert acc.shape == (case.system.n_dof,)
    err = rel_err(acc, acc_ref)
    record(case.system, f"acc[{method}]", err)
    record(case.system, "cond(M)", cond)
    print(f"{case.label()}: {method}: rel err acc = {err:.3e} (cond(M) = {cond:.2e})")
    assert err <= TOL, (f"{method} accelerations differ from Kane: rel {err:.3e}; "
                        f"{block_report(acc[:, None], acc_ref[:, None])}")


def test_effector_blocks_are_zero(case):
    """Effectors couple only through the hub: blocks between different effectors vanish exactly
    (a multi-coordinate effector's own block need not)."""
    blocks = case.system.blocks
    for a, ra in enumerate(blocks):
        for b, rb in enumerate(blocks):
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
    # Kane's M is symmetric up to the orthonormality of rotation parameters given in double
    # (SymPy's inertia transformations assume it): about 1e-16, not 1e-30.
    assert kasym < mpmath.mpf("1e-14"), f"Kane M not symmetric: {kasym}"
    np.linalg.cholesky((M + M.T) / 2)  # raises LinAlgError unless positive definite
    assert np.linalg.eigvalsh((M + M.T) / 2).min() > 0


@pytest.mark.parametrize("ours,theirs", DIAG_KEYS, ids=[k for k, _ in DIAG_KEYS])
def test_diagnostics_match_sympy(case, ours, theirs):
    """Energy and momentum from sympy.physics.mechanics (per-body kinetic_energy and
    angular_momentum, summed as model_bridge documents)."""
    ref = to_np(case.ref[theirs]).ravel()
    got = np.atleast_1d(np.array(case.dump["diagnostics"][ours], dtype=float))
    assert got.shape == ref.shape, (got.shape, ref.shape)
    err = rel_err(got, ref)
    record(case.system, ours, err)
    print(f"{case.label()}: {ours}: rel err {err:.3e}")
    assert err <= TOL, f"{ours}: rel {err:.3e}; ours {got.tolist()} sympy {ref.tolist()}"
