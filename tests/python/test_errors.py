"""Bad input raises backsub.InputError (a ValueError) with exactly the CLI's one-line message."""

import copy
import inspect
import json

import numpy as np
import pytest

import backsub
from conftest import SCENARIOS, cli_error, write_json

DEFAULT = [s for s in SCENARIOS if s.endswith("default.json")][0]

GOOD = json.load(open([p for p in SCENARIOS if p.endswith("every_type.json")][0]))


def broken(edit):
    scenario = copy.deepcopy(GOOD)
    edit(scenario)
    return scenario


CASES = {
    "negative_mass": lambda s: s["hinged_rigid_bodies"][1].update(mass=-1),
    "not_a_rotation": lambda s: s["dual_hinged_rigid_bodies"][0].update(dcm_HB=[[1, 0, 0], [0, 1, 0], [0, 0, 2]]),
    "unknown_field": lambda s: s["spinning_bodies"][0].update(spin=1),
    "missing_field": lambda s: s["translating_bodies"][1].pop("k"),
    "bad_hub_inertia": lambda s: s["hub"].update(I_Bc_B=[[1, 0, 0], [0, 1, 0], [0, 0, 5]]),
    "vector_of_two": lambda s: s["hub"].update(r_BcB_B=[1, 2]),
    "negative_dt": lambda s: s["simulation"].update(dt=-0.1),
    "unknown_section": lambda s: s.update(solar_sails=[]),
}


@pytest.mark.parametrize("case", sorted(CASES))
def test_from_dict_and_load_raise_the_cli_message(case, tmp_path):
    scenario = broken(CASES[case])
    path = write_json(tmp_path / "bad.json", scenario)
    expected = cli_error("validate", path) if case != "negative_dt" else cli_error("simulate", path)
    with pytest.raises(backsub.InputError) as from_file:
        sc = backsub.load(path)
        sc.simulate()  # settings are checked when a run starts, as in the CLI
    assert str(from_file.value) == expected
    with pytest.raises(ValueError) as from_dict:  # InputError is a ValueError
        backsub.from_dict(scenario).simulate()
    assert str(from_dict.value) == expected
    assert isinstance(from_dict.value, backsub.InputError)


def test_add_raises_the_message_of_the_equivalent_file_and_changes_nothing(tmp_path):
    sc = backsub.Spacecraft(**GOOD["hub"])
    sc.add("hinged_rigid_body", **GOOD["hinged_rigid_bodies"][0])
    before = sc.to_dict()
    bad = dict(GOOD["hinged_rigid_bodies"][1], d=0)
    with pytest.raises(backsub.InputError) as e:
        sc.add("hinged_rigid_body", **bad)
    file = dict(before, hinged_rigid_bodies=before["hinged_rigid_bodies"] + [bad])
    assert str(e.value) == cli_error("validate", write_json(tmp_path / "bad.json", file))
    assert str(e.value).startswith("hinged_rigid_bodies[1].d: ")
    assert sc.to_dict() == before and sc.state_size == backsub.from_dict(before).state_size


def test_unknown_type_method_and_state_shape_name_the_argument():
    sc = backsub.load([p for p in SCENARIOS if p.endswith("one_panel.json")][0])
    with pytest.raises(backsub.InputError, match=r"^add: unknown effector type 'solar_sail' \(expected one of: "):
        sc.add("solar_sail", mass=1)
    with pytest.raises(backsub.InputError, match=r"^method: unknown method 'qr' \(expected backsub, "):
        sc.derivatives(method="qr")
    with pytest.raises(backsub.InputError, match=rf"^x: must have shape \({sc.state_size},\), has \(3\)$"):
        sc.derivatives(np.zeros(3))
    with pytest.raises(backsub.InputError, match=r'^simulation\.integrator: unknown integrator "euler" \(expected'):
        sc.simulate(integrator="euler")
    with pytest.raises(backsub.InputError, match=r"^simulation.duration: must be >= 0, is -1$"):
        sc.simulate(duration=-1)


def test_simulate_takes_the_simulation_sections_fields_as_a_file_does(tmp_path):
    """The keywords are the file's fields, read and refused by the file's reader: the same
    message as `backsub validate` of the file with that value."""
    sc = backsub.load([p for p in SCENARIOS if p.endswith("one_panel.json")][0])
    params = inspect.signature(sc.simulate).parameters
    assert [n for n in params][:6] == ["integrator", "dt", "duration", "output_every", "rel_tol", "abs_tol"]
    assert all(params[n].kind is inspect.Parameter.KEYWORD_ONLY for n in params)
    assert "output_every: rk4: record every n-th step" in sc.simulate.__doc__
    for field, value in [("dt", 0), ("output_every", 0), ("output_every", 2.5), ("rel_tol", -1), ("integrator", 4)]:
        doc = sc.to_dict()
        doc["simulation"][field] = value
        with pytest.raises(backsub.InputError) as e:
            sc.simulate(**{field: value})
        assert str(e.value) == cli_error("validate", write_json(tmp_path / "bad.json", doc)), field
    with pytest.raises(TypeError, match=r"unexpected keyword argument 'step'"):
        sc.simulate(step=0.1)
    r = sc.simulate(duration=np.float64(0.5), dt=0.01, output_every=np.int64(10))
    assert r.t.tolist() == pytest.approx([0.0, 0.1, 0.2, 0.3, 0.4, 0.5], abs=1e-12)


def test_missing_file_raises_the_cli_message(tmp_path):
    path = str(tmp_path / "none.json")
    with pytest.raises(backsub.InputError) as e:
        backsub.load(path)
    assert str(e.value) == cli_error("validate", path)


def _survives(code):
    """Runs `code` in a fresh interpreter: (exit code, stderr). A crash is a negative code."""
    import subprocess
    import sys
    p = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    return p.returncode, p.stderr


@pytest.mark.parametrize("call,words", [
    ("_core.batch_rollout([None])", ["systems[0]", "None"]),
    ("_core.batch_rollout([s, None])", ["systems[1]", "None"]),
    ("_core.with_overrides(s, '[' * 100000 + ']' * 100000, 'w')", ["w: overrides", "deep"]),
    ("_core.with_overrides(s, '{\"hub.mass\": 1e999}', 'w')", ["hub.mass", "finite"]),
    ("_core.with_overrides(s, '{\"hinged_rigid_bodies[99999999999999999999].k\": 1}', 'w')", ["no such"]),
])
def test_no_input_crashes_the_interpreter(call, words):
    code = (f"import backsub\nfrom backsub import _core\ns = _core.System.load({DEFAULT!r})\n"
            f"try:\n    {call}\nexcept backsub.InputError as e:\n    print(e, file=__import__('sys').stderr)\n"
            "    raise SystemExit(7)\n")
    returncode, err = _survives(code)
    assert returncode == 7, (returncode, err)
    for w in words:
        assert w in err, err


def test_a_history_too_large_for_memory_is_refused_up_front():
    sc = backsub.load(DEFAULT)
    with pytest.raises(backsub.InputError, match="BACKSUB_MAX_RESULT_BYTES") as e:
        sc.simulate(duration=1e6, dt=1e-3, output_every=1)
    assert "1000000001 outputs" in str(e.value)


def test_backsub_simd_is_read_at_each_call_and_a_bad_value_names_the_variable(monkeypatch):
    """The module reads BACKSUB_SIMD where it is called (the library takes the target as an
    argument); batch_rollout's simd= argument wins over it."""
    from backsub import _core
    sc = backsub.load([p for p in SCENARIOS if p.endswith("one_panel.json")][0])
    monkeypatch.setenv("BACKSUB_SIMD", "neon")
    for call in (sc.derivatives, lambda: sc.simulate(duration=0.1)):
        with pytest.raises(backsub.InputError, match=r"^BACKSUB_SIMD: must be scalar, sse2, avx2 or avx512, is 'neon'$"):
            call()
    assert _core.batch_rollout([sc._system], simd="sse2", histories=False)["simd"] == "sse2"
    monkeypatch.setenv("BACKSUB_SIMD", "scalar")  # the derivative path has a scalar one, the batch none
    assert np.all(np.isfinite(sc.derivatives()))
    with pytest.raises(backsub.InputError, match=r"^BACKSUB_SIMD: must be sse2, avx2 or avx512, is 'scalar'$"):
        _core.batch_rollout([sc._system])


# The instruction sets each batch target needs, as Linux lists them (it drops a flag whose
# registers the kernel does not save).
CPU_FLAGS = {"sse2": ["sse2"], "avx2": ["avx2"],
             "avx512": ["avx512f", "avx512cd", "avx512dq", "avx512bw", "avx2", "fma"]}


@pytest.mark.parametrize("target", sorted(CPU_FLAGS))
def test_backsub_simd_and_simd_choose_the_batch_target(monkeypatch, target):
    """Every batch target is taken by name from BACKSUB_SIMD and from simd=, or refused naming the
    CPU on one that lacks it."""
    from backsub import _core
    sc = backsub.load([p for p in SCENARIOS if p.endswith("one_panel.json")][0])
    with open("/proc/cpuinfo") as f:
        flags = set(next(line for line in f if line.startswith("flags")).split(":", 1)[1].split())
    if not set(CPU_FLAGS[target]) <= flags:
        with pytest.raises(backsub.InputError, match=f"^simd: this CPU does not support {target}$"):
            _core.batch_rollout([sc._system], simd=target, histories=False)
        pytest.skip(f"this CPU does not run {target}")
    monkeypatch.setenv("BACKSUB_SIMD", target)
    assert _core.batch_rollout([sc._system], histories=False)["simd"] == target
    monkeypatch.delenv("BACKSUB_SIMD")
    assert _core.batch_rollout([sc._system], simd=target, histories=False)["simd"] == target

