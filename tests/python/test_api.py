"""The Python package against the CLI, bit for bit, and against closed forms."""

import json
import os
import re
import subprocess

import numpy as np
import pytest

import backsub
from conftest import SCENARIOS, run_cli


def test_every_scenario_file_is_tested():
    assert len(SCENARIOS) >= 10


@pytest.mark.parametrize("method", backsub.methods())
def test_derivatives_equal_the_cli_to_the_bit(scenario_path, method):
    _, out, _ = run_cli("derivatives", scenario_path, "--method", method)
    cli = json.loads(out)  # %.17g: every double read back exactly
    sc = backsub.load(scenario_path)
    xdot = sc.derivatives(sc.initial_state(), method=method)
    names = sc.state_names
    expected = {"v_BN_N": cli["hub"]["rDDot_BN_N"], "omega_BN_B": cli["hub"]["omegaDot_BN_B"]}
    for key, value in expected.items():
        assert xdot[sc.layout[key]].tolist() == value, key
    compared = 6
    for t in backsub.effector_types():
        for i, effector in enumerate(cli[t["list_name"]]):
            for c in t["coordinates"]:
                rate = f"{t['list_name']}_{i}_{c}_dot"
                assert xdot[sc.layout[rate]].tolist() == [effector[c + "_ddot"]], rate
                compared += 1
    assert compared == 6 + sum(n.endswith("_dot") for n in names)


def read_history(path):
    with open(path) as f:
        header = f.readline().strip().split(",")
        rows = [[float(v) for v in line.split(",")] for line in f]
    return header, np.array(rows)


def test_simulate_equals_the_cli_history(scenario_path, tmp_path):
    csv = tmp_path / "history.csv"
    run_cli("simulate", scenario_path, "--out", str(csv))
    header, cli = read_history(csv)
    result = backsub.load(scenario_path).simulate()
    assert result.columns == header
    mine = np.column_stack([result.t, result.states, result.diagnostics])
    assert mine.shape == cli.shape
    assert np.array_equal(mine, cli)  # shortest round-trip CSV: exact


def test_result_arrays_are_read_only_views_that_keep_the_buffers_alive():
    result = backsub.load(SCENARIOS[0]).simulate(duration=0.5)
    states, t = result.states, result.t
    expected = states.copy()
    assert not states.flags.owndata and not states.flags.writeable and states.base is not None
    del result
    import gc
    gc.collect()
    _ = [np.ones(1000) for _ in range(100)]  # reuse freed memory, if any had been freed
    assert np.array_equal(states, expected) and t[0] == 0
    with pytest.raises(ValueError):
        states[0, 0] = 1.0


def test_to_pandas_has_the_csv_columns_indexed_by_time():
    result = backsub.load(SCENARIOS[0]).simulate(duration=0.2)
    df = result.to_pandas()
    assert list(df.columns) == result.columns[1:]
    assert np.array_equal(df.index.to_numpy(), result.t)
    assert np.array_equal(df["total_energy"].to_numpy(), result["total_energy"])
    assert np.array_equal(df["omega_BN_B_1"].to_numpy(), result.states[:, 10])


HUB = dict(mass=750.0, r_BcB_B=[0.2, -0.1, 0.3], I_Bc_B=[[900, 12, -8], [12, 800, 15], [-8, 15, 600]])


def cross(v):
    return np.array([[0, -v[2], v[1]], [v[2], 0, -v[0]], [-v[1], v[0], 0]])


def test_hub_only_mass_matrix_and_diagnostics_match_the_rigid_body_closed_form():
    omega = np.array([0.05, -0.04, 0.03])
    sc = backsub.Spacecraft(**HUB, omega_BN_B=omega)
    m, c, I_c = HUB["mass"], np.array(HUB["r_BcB_B"]), np.array(HUB["I_Bc_B"], float)
    I_B = I_c + m * (c @ c * np.eye(3) - np.outer(c, c))  # parallel axis
    M, f = sc.mass_matrix()
    expected = np.block([[m * np.eye(3), -m * cross(c)], [m * cross(c), I_B]])
    np.testing.assert_allclose(M, expected, rtol=1e-14, atol=1e-12)
    # f: the centripetal and gyroscopic terms -m w x (w x c) and -w x I_B w.
    np.testing.assert_allclose(f, np.concatenate([-m * np.cross(omega, np.cross(omega, c)),
                                                   -np.cross(omega, I_B @ omega)]), rtol=1e-13, atol=1e-15)
    d = sc.diagnostics()
    assert d["mass"] == m
    assert d["total_energy"] == pytest.approx(0.5 * omega @ I_B @ omega, rel=1e-14)
    np.testing.assert_allclose(d["angular_momentum_N"], I_B @ omega, rtol=1e-14)  # sigma = 0: N = B


def test_add_builds_the_same_system_as_the_scenario_file():
    """Every type's parameters go through add() by their scenario-file names."""
    path = [p for p in SCENARIOS if p.endswith("every_type.json")][0]
    scenario = json.load(open(path))
    hub = scenario["hub"]
    sc = backsub.Spacecraft(**hub)
    added = 0
    for t in backsub.effector_types():
        for i, entry in enumerate(scenario.get(t["list_name"], [])):
            assert sc.add(t["type_name"], **entry) == i
            added += 1
    assert added >= len(backsub.effector_types())
    for key in ("external", "gravity"):
        if key in scenario:
            getattr(sc, "set_" + key)(**scenario[key])
    reference = backsub.load(path)
    x = reference.initial_state()
    assert np.array_equal(sc.initial_state(), x)
    assert np.array_equal(sc.derivatives(x), reference.derivatives(x))


def test_layout_names_every_state_entry_once():
    sc = backsub.load([p for p in SCENARIOS if p.endswith("every_type.json")][0])
    covered = np.zeros(sc.state_size, int)
    for s in sc.layout.values():
        covered[s] += 1
    assert covered.tolist() == [1] * sc.state_size
    for name, s in sc.layout.items():
        if s.stop - s.start == 1:
            assert sc.state_names[s.start] == name


def test_numpy_input_of_other_dtypes_and_layouts():
    sc = backsub.load(SCENARIOS[0])
    x = sc.initial_state()
    strided = np.repeat(x, 2)[::2]
    assert np.array_equal(sc.derivatives(strided), sc.derivatives(x))
    assert np.array_equal(sc.derivatives(x.tolist()), sc.derivatives(x))


def test_the_readme_example_runs(tmp_path):
    import os
    import re
    import subprocess
    import sys
    # The example of docs/python.md (the README points there).
    page = open(os.path.join(os.environ["BACKSUB_SCENARIOS"], "..", "docs", "python.md")).read()
    block = re.search(r"# Using backsub from Python.*?```python\n(.*?)```", page, re.S).group(1)
    p = subprocess.run([sys.executable, "-c", block], cwd=tmp_path, capture_output=True, text=True,
                       timeout=120)
    assert p.returncode == 0, p.stderr
    assert p.stdout.strip().splitlines()[-1] == "hinged_rigid_bodies[1].mass: must be > 0, is -1"
    assert (tmp_path / "run.png").stat().st_size > 10_000


def test_the_module_docstring_example_runs(tmp_path, monkeypatch):
    # help(backsub) is where a Python user starts: its example must work as printed.
    import re
    code = "\n".join(line[4:] for line in backsub.__doc__.splitlines() if line.startswith("    "))
    assert "Spacecraft(" in code and "simulate(" in code
    os.symlink(os.environ["BACKSUB_SCENARIOS"], tmp_path / "scenarios")
    monkeypatch.chdir(tmp_path)
    exec(compile(code, "backsub.__doc__", "exec"), {})
    assert (tmp_path / "run.png").stat().st_size > 1000


def test_unknown_attributes_are_refused_not_ignored():
    sc = backsub.load(os.path.join(os.environ["BACKSUB_SCENARIOS"], "default.json"))
    with pytest.raises(AttributeError):
        sc.omega_BN_B = [0, 0, 1]  # would otherwise do nothing
    assert repr(sc) == ("<backsub.Spacecraft: hub 750 kg, 10 hinged_rigid_bodies, "
                        "10 linear_spring_mass_dampers; 52 states>")
    result = sc.simulate(duration=0.1, dt=0.01)
    assert repr(result) == "<backsub.Result: 2 outputs, t 0 to 0.1 s, 52 states, 10 steps>"


def test_version_is_the_projects():
    with open(os.path.join(os.environ["BACKSUB_SCENARIOS"], "..", "CMakeLists.txt")) as f:
        assert f"project(backsub VERSION {backsub.__version__} " in f.read()
    cli = subprocess.run([os.environ["BACKSUB_CLI"], "--version"], capture_output=True, text=True)
    assert cli.returncode == 0 and cli.stdout == f"backsub {backsub.__version__}\n"


def test_linearize_gives_the_numbers_of_the_cli():
    for path in SCENARIOS:
        sc = backsub.load(path)
        lin = sc.linearize()
        _, out, _ = run_cli("linearize", path, "--json")
        cli = json.loads(out)
        assert lin.states == cli["states"] and lin.inputs == cli["inputs"]
        assert np.array_equal(lin.A, np.array(cli["A"])) and np.array_equal(lin.B, np.array(cli["B"]))
        assert lin.shape_coordinates == cli["shape_coordinates"]
        assert lin.rigid_body_modes == cli["rigid_body_modes"]
        assert len(lin.modes) == len(cli["modes"])
        for ours, theirs in zip(lin.modes, cli["modes"]):
            for key in ("frequency_hz", "damping_ratio", "frequency_rad_s", "damped_frequency_rad_s",
                        "hub_rotation_energy_share"):
                assert ours[key] == theirs[key], (path, key)
            assert ours["eigenvalue"] == complex(*theirs["eigenvalue"])
            assert np.array_equal(ours["shape"], np.array(theirs["shape_real"]) + 1j * np.array(theirs["shape_imag"]))
    assert list(lin.frame("B").columns) == lin.inputs and len(lin.modes_table()) == len(lin.modes)
    with pytest.raises(backsub.InputError, match="x: must have"):
        sc.linearize(np.zeros(3))


def test_effector_types_carry_the_model_files_meanings_and_units():
    types = {t["type_name"]: t for t in backsub.effector_types()}
    hinged = types["hinged_rigid_body"]
    params = {p["name"]: p for p in hinged["params"]}
    assert params["k"]["units"] == "N m/rad" and params["k"]["meaning"] == "torsional spring"
    assert (params["c"]["role"], params["c"]["units"]) == ("damper", "N m s/rad")
    assert (params["mass"]["rule"], params["mass"]["units"]) == ("> 0", "kg")
    assert params["I_Sc_S"]["units"] == "kg m^2" and params["dcm_HB"]["units"] == "1"
    assert hinged["coordinates"] == ["theta"]
    assert hinged["coordinate_fields"] == [{"name": "theta", "meaning": "rotation about h2 from the hinge frame",
                                            "units": "rad", "rate_units": "rad/s"}]
    assert hinged["doc"].startswith("Rigid panel hinged to the hub")
    for t in types.values():
        assert [c["name"] for c in t["coordinate_fields"]] == t["coordinates"]
        for field in t["params"] + t["coordinate_fields"]:
            assert field["units"] and field["meaning"], (t["type_name"], field["name"])
    hub = {p["name"]: p for p in backsub.hub_fields()["params"]}
    assert [hub[n]["units"] for n in ("mass", "r_BcB_B", "I_Bc_B")] == ["kg", "m", "kg m^2"]
    assert backsub.hub_fields()["states"] == ["r_BN_N", "v_BN_N", "sigma_BN", "omega_BN_B"]


def test_the_manifest_lists_the_compiled_registry():
    """manifest.json (the generator's) and _core (the compiled headers') name the same types, in
    the same order, with the same parameters (shape, rule, role) and coordinates; effector_types()
    adds to _core's entries, changes none."""
    from backsub import _core, _types
    m = _types.manifest()
    compiled = _core.effector_types()
    assert [t["type_name"] for t in m["effectors"]] == [t["type_name"] for t in compiled]
    for declared, ours, joined in zip(m["effectors"], compiled, backsub.effector_types()):
        assert [p["name"] for p in declared["params"]] == [p["name"] for p in ours["params"]]
        assert [c["name"] for c in declared["coordinates"]] == list(ours["coordinates"])
        assert declared["list_name"] == ours["list_name"]
        for mine, theirs in zip(joined["params"], ours["params"]):
            assert {k: mine[k] for k in theirs} == theirs
    assert [p["name"] for p in m["hub"]["params"]] == [p["name"] for p in _core.hub_fields()["params"]]


def _edited_manifest(monkeypatch, edit):
    from backsub import _types
    m = _types.manifest()
    edit(m)
    monkeypatch.setattr(_types, "_manifest_text", lambda: json.dumps(m))


@pytest.mark.parametrize("edit,message", [
    (lambda m: m["effectors"].pop(), "disagree: the types are"),
    (lambda m: m["effectors"].reverse(), "disagree: the types are"),
    (lambda m: m["effectors"][0]["params"].pop(), "parameters are"),
    (lambda m: m["effectors"][0]["params"][0].update(name="heft"), "parameters are"),
    (lambda m: m["effectors"][0]["params"][0].update(shape=[3]), "(shape, rule, role)"),
    (lambda m: m["effectors"][0]["params"][0].update(rule="kAny"), "(shape, rule, role)"),
    (lambda m: m["effectors"][0]["coordinates"].append({"name": "phi"}), "coordinates are"),
    (lambda m: m["effectors"][0].update(list_name="panels"), "list is"),
])
def test_a_manifest_that_disagrees_with_the_module_is_refused(monkeypatch, edit, message):
    _edited_manifest(monkeypatch, edit)
    with pytest.raises(RuntimeError, match=re.escape(message)):
        backsub.effector_types()


def test_a_hub_manifest_that_disagrees_and_a_missing_manifest_are_refused(monkeypatch, tmp_path):
    from backsub import _types
    _edited_manifest(monkeypatch, lambda m: m["hub"]["params"].pop())
    with pytest.raises(RuntimeError, match="the hub's parameters are"):
        backsub.hub_fields()
    monkeypatch.undo()
    monkeypatch.setattr(_types, "MANIFEST", str(tmp_path / "manifest.json"))
    with pytest.raises(RuntimeError, match="No such file"):
        _types._manifest_text.__wrapped__()
