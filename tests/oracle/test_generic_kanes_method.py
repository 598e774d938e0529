"""Independent KanesMethod derivation for EVERY registered effector type, with no per-type code.

Systems: for each type registered in the runtime (oracle_dump --list-types, i.e. gen::EffectorTypes
as compiled), the hub plus two effectors of that type; and "mixed", the hub plus one effector of
every type.  model_bridge.py builds each system in sympy.physics.mechanics from the model files'
declarations (generator/models/*.py: bodies, frames, positions, inertias, potential, generalized
forces) and derives velocities, angular velocities and Kane's equations itself; random valid
parameters come from each parameter's shape and rule.  The runtime's M, f, accelerations (all five
methods) and diagnostics must match to 1e-12 relative: the comparisons of oracle_common.py, the
same as test_kanes_method.py's.

Selection: BACKSUB_ORACLE_SYSTEM=<type_name>|mixed runs one system (ctest runs one per type, so the
listing shows oracle.kanes_method.<type_name>); unset, every system runs.
"""

import json
import os
import subprocess
import zlib
from functools import cached_property, lru_cache

import numpy as np
import pytest

import model_bridge as mb
from oracle_common import *  # noqa: F401,F403  the shared comparisons, collected here
from oracle_common import Case, nonzero, random_unit, to_list

SEEDS = [1, 2, 3]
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
    sigma = random_unit(rng) * rng.uniform(0.2, 0.8)
    hub = mb.random_params(rng, hub_model, mb.HUB_RANGES)
    hub.update({
        "r_BN_N": to_list(rng.uniform(-30, 30, size=3)),
        "v_BN_N": to_list(rng.uniform(-2, 2, size=3)),
        "sigma_BN": to_list(sigma),
        "omega_BN_B": [nonzero(rng, 0.05, 0.3) for _ in range(3)],
    })
    desc = {
        "hub": hub,
        "external": {
            "force_B": [nonzero(rng, 1, 20) for _ in range(3)],
            "torque_B": [nonzero(rng, 0.5, 10) for _ in range(3)],
        },
    }
    for t in system.members:
        model = system.builders[t]()
        entry = mb.random_params(rng, model)
        entry.update(mb.random_coordinates(rng, model))
        desc.setdefault(model.list_name, []).append(entry)
    return desc


_cases = {}


@pytest.fixture(params=SEEDS, ids=[f"seed{s}" for s in SEEDS])
def case(request, system, dump_exe):
    """Rotation parameters given in double: the reference M is symmetric only to about 1e-16 (SymPy's
    inertia transformations assume them orthonormal), not 1e-30."""
    key = (system.name, request.param)
    if key not in _cases:
        layout = [(t["list_name"], t["coords"]) for t in registry()["types"]]
        _cases[key] = Case(system.name, request.param, random_description(system, request.param),
                           dump_exe, system.kane.evaluate, layout, system.blocks, "1e-14")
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
    configuration, or a manifest (generated/manifest.json) out of step with the compiled registry,
    must not drop a type."""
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
def test_description_is_valid(case, system):
    """The random parameters satisfy their rules (so the comparison is meaningful)."""
    sysm = system
    for p in sysm.hub_builder().params:
        mb.check_param_value(p, case.desc["hub"][p.name])
    for t in dict.fromkeys(sysm.members):
        model = sysm.builders[t]()
        for entry in case.desc[model.list_name]:
            for p in model.params:
                mb.check_param_value(p, entry[p.name])
