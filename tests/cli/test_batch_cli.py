"""`backsub batch`: the NetCDF-4 file opened with xarray (named dimensions, units), every instance
against its own `backsub simulate --out` history (an independent run of the same scenario with
that instance's overrides), and refusals: exit 2, one stderr line naming the field, no file."""
import json
import os
import subprocess

import numpy as np
import pandas as pd
import pytest
import xarray as xr

EXE = os.environ.get("BACKSUB_EXE", "")
SCENARIO = os.path.join(os.environ.get("BACKSUB_SOURCE_DIR", ""), "scenarios", "default.json")


def backsub(*args, cwd=None):
    return subprocess.run([EXE, *args], capture_output=True, text=True, timeout=120, cwd=cwd)


@pytest.fixture()
def short_scenario(tmp_path):
    """The default scenario shortened to 20 s with outputs every 1 s."""
    with open(SCENARIO) as f:
        doc = json.load(f)
    doc["simulation"].update({"duration": 20.0, "dt": 0.01, "output_every": 100})
    path = tmp_path / "short.json"
    path.write_text(json.dumps(doc))
    return path, doc


OVERRIDES = [{}, {"hub.mass": 800.0, "hinged_rigid_bodies[1].k": 60.0},
             {"hub.omega_BN_B": [0.02, 0.0, -0.01], "linear_spring_mass_dampers[0].rho": 0.05}]


def test_file_opens_in_xarray_and_matches_single_runs(tmp_path, short_scenario):
    path, doc = short_scenario
    overrides = tmp_path / "overrides.json"
    overrides.write_text(json.dumps({"instances": OVERRIDES}))
    out = tmp_path / "batch.nc"
    proc = backsub("batch", str(path), "--overrides", str(overrides), "--out", str(out), "--threads", "2")
    assert proc.returncode == 0, proc.stderr
    ds = xr.open_dataset(out)
    assert ds.states.dims == ("instance", "time", "state")
    assert ds.sizes == {"instance": 3, "time": 21, "state": len(ds.state), "input": len(ds.input), "parameter": 6}
    assert "time" in ds.indexes  # select by time, as xarray users do
    assert float(ds.total_energy.sel(time=5.0).isel(instance=0)) == float(ds.total_energy.values[0, 5])
    assert ds.time.units == "s" and ds.total_energy.units == "J"
    assert ds.H_N_0.units == "kg m2 s-1"
    assert list(ds.state_units.sel(state=["r_BN_N_0", "v_BN_N_0", "omega_BN_B_2"]).values) == \
        ["m", "m s-1", "rad s-1"]
    np.testing.assert_array_equal(ds.time.values, np.arange(21.0))
    # In order of first appearance; an instance's own fields in sorted order.
    assert list(ds.parameter.values) == ["hinged_rigid_bodies[1].k", "hub.mass", "hub.omega_BN_B[0]",
                                         "hub.omega_BN_B[1]", "hub.omega_BN_B[2]",
                                         "linear_spring_mass_dampers[0].rho"]
    assert float(ds.parameters.sel(instance=1, parameter="hub.mass")) == 800.0
    assert np.isnan(float(ds.parameters.sel(instance=0, parameter="hub.mass")))  # not varied there
    assert (ds.failed_step.values == 0).all() and np.isnan(ds.failure_time.values).all()

    for i, o in enumerate(OVERRIDES):
        single = json.loads(json.dumps(doc))
        for key, value in o.items():
            if key == "hub.mass":
                single["hub"]["mass"] = value
            elif key == "hub.omega_BN_B":
                single["hub"]["omega_BN_B"] = value
            elif key == "hinged_rigid_bodies[1].k":
                single["hinged_rigid_bodies"][1]["k"] = value
            elif key == "linear_spring_mass_dampers[0].rho":
                single["linear_spring_mass_dampers"][0]["rho"] = value
        sp = tmp_path / f"single{i}.json"
        sp.write_text(json.dumps(single))
        csv = tmp_path / f"single{i}.csv"
        proc = backsub("simulate", str(sp), "--out", str(csv))
        assert proc.returncode == 0, proc.stderr
        history = pd.read_csv(csv)
        names = list(ds.state.values)
        alone = history[names].to_numpy()
        batch = ds.states.sel(instance=i).values
        scale = np.abs(alone).max()
        # docs/batch.md: the batch sums some reductions in another order and uses xsimd's sin/cos.
        assert np.all(np.abs(batch - alone) <= 1e-12 * (np.abs(alone) + scale))
        energy = history["total_energy"].to_numpy()
        assert np.all(np.abs(ds.total_energy.sel(instance=i).values - energy) <= 1e-12 * np.abs(energy).max())
        np.testing.assert_array_equal(ds.final_state.sel(instance=i).values, batch[-1])


def test_dispersions_are_reproducible_and_instance_0_is_nominal(tmp_path, short_scenario):
    path, _ = short_scenario
    a, b, c = (tmp_path / n for n in ("a.nc", "b.nc", "c.nc"))
    for out, seed in ((a, "5"), (b, "5"), (c, "6")):
        proc = backsub("batch", str(path), "--count", "5", "--seed", seed, "--out", str(out))
        assert proc.returncode == 0, proc.stderr
    da, db, dc = (xr.open_dataset(p) for p in (a, b, c))
    np.testing.assert_array_equal(da.states.values, db.states.values)
    assert not np.array_equal(da.parameters.values[1:], dc.parameters.values[1:])
    np.testing.assert_array_equal(da.states.values[0], dc.states.values[0])  # nominal either way
    assert float(da.parameters.sel(instance=0, parameter="hub.mass")) == 750.0


@pytest.mark.parametrize("args, overrides, message", [
    ([], None, "batch: give either --overrides FILE.json or --count N"),
    (["--count", "0"], None, "--count: must be a whole number from 1"),
    (["--count", "3", "--simd", "neon"], None, "--simd: must be sse2, avx2 or avx512, is 'neon'"),
    (["--overrides", "@O@"], {"instances": [{}, {"hub.mass": -1}]}, "@O@: instances[1]: hub.mass: must be > 0"),
    (["--overrides", "@O@"], {"instances": [{"hub.nope": 1}]}, "@O@: instances[0]: hub.nope: unknown field"),
    (["--overrides", "@O@"], {"instances": [{"hinged_rigid_bodies[99].k": 1}]},
     "@O@: instances[0]: 'hinged_rigid_bodies[99].k': no such object in the scenario"),
    (["--overrides", "@O@"], {"instances": [{}, {"hinged_rigid_bodies": []}]},
     "@O@: instances[1]: has 0 hinged_rigid_bodies"),
    (["--overrides", "@O@"], {"instances": []}, "@O@: instances: must be a non-empty array"),
])
def test_refusals_exit_2_and_write_nothing(tmp_path, short_scenario, args, overrides, message):
    path, _ = short_scenario
    opath = str(tmp_path / "o.json")
    if overrides is not None:
        with open(opath, "w") as f:
            json.dump(overrides, f)
    before = sorted(os.listdir(tmp_path))
    args = [a.replace("@O@", opath) for a in args]
    proc = backsub("batch", str(path), *args, "--out", str(tmp_path / "out.nc"))
    assert proc.returncode == 2, proc.stderr
    lines = proc.stderr.splitlines()
    assert len(lines) == 1 and lines[0].startswith("backsub: " + message.replace("@O@", opath)), proc.stderr
    assert sorted(os.listdir(tmp_path)) == before


def test_rkf45_scenarios_are_refused(tmp_path, short_scenario):
    _, doc = short_scenario
    doc["simulation"]["integrator"] = "rkf45"
    path = tmp_path / "rkf45.json"
    path.write_text(json.dumps(doc))
    proc = backsub("batch", str(path), "--count", "2", "--out", str(tmp_path / "out.nc"))
    assert proc.returncode == 2 and "simulation.integrator: batch runs rk4 only" in proc.stderr
    assert not (tmp_path / "out.nc").exists()


SLEW = os.path.join(os.environ.get("BACKSUB_SOURCE_DIR", ""), "examples", "slew.json")
CONTROL_OVERRIDES = [{}, {"control.K[2][2]": 250.0, "control.period": 0.05},
                     {"control.limits": [1.0, 1.0, 1.0], "hub.mass": 700.0}]


def apply_path(doc, path, value):
    """Sets one field path of this test's overrides ("a.b[i][j]") in a scenario document."""
    keys = []
    for part in path.split("."):
        name, *indices = part.replace("]", "").split("[")
        keys += [name] + [int(i) for i in indices]
    target = doc
    for key in keys[:-1]:
        target = target[key]
    target[keys[-1]] = value


def shortened_slew(tmp_path, duration):
    """examples/slew.json (a closed loop) run for `duration` s: its path and document."""
    with open(SLEW) as f:
        doc = json.load(f)
    doc["simulation"]["duration"] = duration
    path = tmp_path / "slew.json"
    path.write_text(json.dumps(doc))
    return path, doc


def test_closed_loop_instances_match_closed_loop_simulate_runs(tmp_path):
    """Each instance under its own controller (gain, period, limits dispersed) against
    `backsub simulate --out` of the same scenario: the states and the u_ columns."""
    path, doc = shortened_slew(tmp_path, 20.0)
    overrides = tmp_path / "o.json"
    overrides.write_text(json.dumps({"instances": CONTROL_OVERRIDES}))
    out = tmp_path / "batch.nc"
    proc = backsub("batch", str(path), "--overrides", str(overrides), "--out", str(out))
    assert proc.returncode == 0, proc.stderr
    assert "control     3 instances closed loop" in proc.stdout
    ds = xr.open_dataset(out)
    assert ds.inputs.dims == ("instance", "time", "input")
    assert list(ds.input.values[:6]) == ["force_B[0]", "force_B[1]", "force_B[2]",
                                         "torque_B[0]", "torque_B[1]", "torque_B[2]"]
    assert ds.saturated_time.units == "s"
    assert "control.period" in list(ds.parameter.values)
    for i, o in enumerate(CONTROL_OVERRIDES):
        single = json.loads(json.dumps(doc))
        for key, value in o.items():
            apply_path(single, key, value)
        sp = tmp_path / f"single{i}.json"
        sp.write_text(json.dumps(single))
        csv = tmp_path / f"single{i}.csv"
        proc = backsub("simulate", str(sp), "--out", str(csv), "--json")
        assert proc.returncode == 0, proc.stderr
        history = pd.read_csv(csv)
        alone = history[list(ds.state.values)].to_numpy()
        batch = ds.states.sel(instance=i).values
        assert np.all(np.abs(batch - alone) <= 1e-12 * np.abs(alone).max()), i
        commanded = [c[2:] for c in history.columns if c.startswith("u_")]  # the CSV has control.inputs
        assert commanded == doc["control"]["inputs"]
        u_alone = history[["u_" + n for n in commanded]].to_numpy()
        u_batch = ds.inputs.sel(instance=i, input=commanded).values
        assert np.all(np.abs(u_batch - u_alone) <= 1e-12 * np.abs(u_alone).max()), i
        saturated = json.loads(proc.stdout)["control"]["saturated_time_s"]
        for name in ds.input.values:
            assert float(ds.saturated_time.sel(instance=i, input=name)) == saturated.get(name, 0.0), (i, name)
    # The 1 N m limits of instance 2 hold the slew's torque longer than the nominal 5 N m.
    assert float(ds.saturated_time.sel(instance=2).max()) > float(ds.saturated_time.sel(instance=0).max())


def test_a_bad_instance_controller_is_refused_before_the_run(tmp_path):
    path, _ = shortened_slew(tmp_path, 1.0)
    opath = tmp_path / "o.json"
    for instance, message in (({"control.period": 0.015}, "instances[1]: control.period: 0.015 s is not a whole"),
                              ({"control.K": [[1, 2], [3, 4], [5, 6]]}, "instances[1]: control.K: K is 3x2, expected 3x6")):
        opath.write_text(json.dumps({"instances": [{}, instance]}))
        before = sorted(os.listdir(tmp_path))
        proc = backsub("batch", str(path), "--overrides", str(opath), "--out", str(tmp_path / "out.nc"))
        assert proc.returncode == 2, proc.stderr
        lines = proc.stderr.splitlines()
        assert len(lines) == 1 and lines[0].startswith(f"backsub: {opath}: {message}"), proc.stderr
        assert sorted(os.listdir(tmp_path)) == before
