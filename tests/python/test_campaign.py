"""Campaigns: the batch binding against `backsub batch` and single runs, dispersions read back from
the model, a 2-worker LocalCluster against the serial in-process run, refusals naming the field."""

import json
import os

import numpy as np
import pytest
import xarray as xr
from scipy.spatial.transform import Rotation

from backsub import InputError, _core
from backsub._campaign_run import compute_batch, run_campaign, split_runs, worker_document
from backsub.campaign import Campaign, _get, dcm_to_mrp, flatten, mrp_to_dcm
from conftest import run_cli, write_json

DEFAULT = os.path.join(os.environ["BACKSUB_SCENARIOS"], "default.json")
DISPERSIONS = [
    {"path": "hub.mass", "distribution": "normal", "sigma": 0.01, "relative": True},
    {"path": "hub.I_Bc_B", "distribution": "inertia", "sigma": 0.02, "relative": True, "angle": 0.05},
    {"path": "hub.sigma_BN", "distribution": "rotation", "angle": 0.2},
    {"path": "hub.omega_BN_B", "distribution": "uniform", "half_width": 0.002},
    {"path": "hinged_rigid_bodies[*].k", "distribution": "normal", "sigma": 0.05, "relative": True},
    {"path": "hinged_rigid_bodies[3].dcm_HB", "distribution": "rotation", "angle": 0.01},
    {"path": "linear_spring_mass_dampers[*].rho", "distribution": "uniform", "half_width": 0.01},
]


def campaign_doc(runs=12, duration=2.0, **extra):
    doc = {"scenario": DEFAULT, "runs": runs, "seed": 7, "batch_size": 4,
           "overrides": {"simulation.duration": duration}, "dispersions": DISPERSIONS,
           "retain": {"every": 5}}
    doc.update(extra)
    return doc


def assert_same(a, b):
    """Every variable and coordinate equal to the bit (NaN where NaN)."""
    assert set(a.variables) == set(b.variables)
    for name in a.variables:
        x, y = a[name].values, b[name].values
        if x.dtype.kind == "f":
            assert np.array_equal(x, y, equal_nan=True), name
        else:
            assert (x == y).all(), name


def test_batch_binding_equals_backsub_batch_and_single_runs(tmp_path):
    overrides = [{}, {"hub.mass": 700, "hinged_rigid_bodies[0].k": 20},
                 {"hub.omega_BN_B": [0.01, 0.02, -0.03], "linear_spring_mass_dampers[2].rho": 0.05}]
    nominal = _core.with_overrides(_core.System.load(DEFAULT), '{"simulation.duration": 3}', "test")
    scenario = tmp_path / "s.json"
    scenario.write_text(nominal.to_json())
    run_cli("batch", str(scenario), "--overrides", write_json(tmp_path / "o.json", {"instances": overrides}),
            "--out", str(tmp_path / "b.nc"))
    systems = [_core.with_overrides(nominal, json.dumps(o), f"instances[{i}]") for i, o in enumerate(overrides)]
    out = _core.batch_rollout(systems)
    cli = xr.load_dataset(tmp_path / "b.nc")
    assert np.array_equal(out["states"], cli.states.values)  # the same rollout: the same bits
    assert np.array_equal(out["final_states"], cli.final_state.values)
    assert np.array_equal(out["t"], cli.time.values)
    for i, s in enumerate(systems):  # each alone through integrate(): equal to rounding (docs/batch.md)
        alone = s.simulate()
        scale = np.abs(alone.states).max()
        assert np.all(np.abs(out["states"][i] - alone.states) <= 1e-12 * (np.abs(alone.states) + scale))


@pytest.mark.parametrize("scenario,overrides", [
    ("default.json", [{}, {"hub.omega_BN_B": [0.02, -0.03, 0.05]}, {"hinged_rigid_bodies[1].theta": 0.2}]),
    ("orbit.json", [{}, {"hub.omega_BN_B": [0.01, 0.02, -0.01]}]),  # gravity: its potential and C
])
def test_the_rollouts_summaries_are_those_of_its_histories(scenario, overrides):
    """Without histories a batch still reports, over its outputs, each state's largest |value|
    (the same bits as from the histories) and the largest energy and angular momentum drifts, from
    E and H_N computed in the lanes: the histories' (the double path) to their rounding."""
    path = os.path.join(os.environ["BACKSUB_SCENARIOS"], scenario)
    nominal = _core.with_overrides(_core.System.load(path), '{"simulation.duration": 3, "simulation.output_every": 10}',
                                   "test")
    systems = [_core.with_overrides(nominal, json.dumps(o), f"instances[{i}]") for i, o in enumerate(overrides)]
    full = _core.batch_rollout(systems, histories=True, summaries=True)
    alone = _core.batch_rollout(systems, histories=False, summaries=True)
    for key in ("peak_abs_states", "energy_drift", "momentum_drift"):  # whatever else the batch keeps
        assert np.array_equal(full[key], alone[key]), key
    assert "states" not in alone and "diagnostics" not in alone
    x, d = full["states"], full["diagnostics"]
    names = _core.diagnostic_names()
    energy = d[:, :, names.index("total_energy")]
    h_columns = [names.index(f"H_N_{j}") for j in range(3)]
    h = d[:, :, h_columns] - d[:, :1, h_columns]
    assert np.array_equal(alone["peak_abs_states"], np.abs(x).max(axis=1))
    # The lanes' sin, cos and sums differ from the double path's in the last bits (docs/batch.md,
    # How exact): a bound of 64 ulps of the largest |E| and |H_N|, where a drift taken from another
    # instance or output would miss by the drift itself (1e-9 of |H_N| and more here, without gravity).
    eps = np.finfo(float).eps
    e_scale = np.abs(energy).max(axis=1)
    h_scale = np.linalg.norm(d[:, :, h_columns], axis=2).max(axis=1)
    assert np.all(np.abs(alone["energy_drift"] - np.abs(energy - energy[:, :1]).max(axis=1)) <= 64 * eps * e_scale)
    momentum = np.sqrt((h[..., 0] ** 2 + h[..., 1] ** 2) + h[..., 2] ** 2).max(axis=1)
    assert np.all(np.abs(alone["momentum_drift"] - momentum) <= 64 * eps * h_scale)
    assert (alone["energy_drift"] > 0).all() and (alone["momentum_drift"] > 0).all()
    assert np.array_equal(alone["pointing_error"], full["pointing_error"])
    assert np.array_equal(alone["final_states"], full["final_states"])


def test_every_dispersed_field_is_read_back_from_the_model(tmp_path):
    c = Campaign(campaign_doc(runs=5), "c.json")
    piece = compute_batch(worker_document(c), [0, 3, 4])
    names = list(piece["parameter"])
    # Every [*] expanded: 10 panels' k, 10 slosh rho, and every matrix and vector entry.
    assert sum(n.startswith("hinged_rigid_bodies[") and n.endswith("].k") for n in names) == 10
    assert "hub.I_Bc_B[0][1]" in names and "hinged_rigid_bodies[3].dcm_HB[2][1]" in names
    for row, run in enumerate([0, 3, 4]):
        drawn = dict(kv for p, v in c.draw(run).items() for kv in flatten(p, v))
        scenario = json.loads(c.system(run)[0].to_json())  # what the library parsed
        for k, n in enumerate(names):
            assert piece["parameters"][row, k] == drawn[n], (run, n)
            node = scenario
            for part in n.replace("]", "").replace("[", ".").split("."):
                node = node[int(part)] if part.isdigit() else node[part]
            assert node == drawn[n], (run, n)
        assert drawn["hub.mass"] != 750  # dispersed, not the nominal value


def test_draws_depend_only_on_seed_and_run_and_stay_physical():
    c = Campaign(campaign_doc(runs=100), "c.json")
    again = Campaign(campaign_doc(runs=3), "c.json")  # another run count: the same draws
    for run in (0, 1, 2):
        a, b = c.draw(run), again.draw(run)
        assert all(np.array_equal(a[p], b[p]) for p in a)
    assert not np.array_equal(c.draw(0)["hub.omega_BN_B"], c.draw(1)["hub.omega_BN_B"])
    nominal = json.loads(c.base_json)
    for run in range(20):
        d = c.draw(run)
        r0 = np.array(nominal["hinged_rigid_bodies"][3]["dcm_HB"])
        r = d["hinged_rigid_bodies[3].dcm_HB"]
        assert np.allclose(r @ r.T, np.eye(3), atol=1e-14)
        angle = np.arccos(np.clip((np.trace(r @ r0.T) - 1) / 2, -1, 1))
        assert angle <= 0.01 + 1e-12
        inertia = d["hub.I_Bc_B"]
        assert np.array_equal(inertia, inertia.T) and np.linalg.eigvalsh(inertia).min() > 0
        assert np.all(np.abs(d["hub.omega_BN_B"] - nominal["hub"]["omega_BN_B"]) <= 0.002)


def test_a_runs_values_follow_the_documented_stream():
    # docs/campaign-format.md, Reproducibility: dispersion by dispersion, path by path, in file
    # order, one generator per (seed, run); here computed path by path, one variate call each.
    scalar = [d for d in DISPERSIONS if d["distribution"] in ("normal", "uniform")]
    c = Campaign(campaign_doc(dispersions=scalar), "c.json")
    nominal = json.loads(c.base_json)
    for run in (0, 5):
        rng = np.random.default_rng(np.random.SeedSequence(7, spawn_key=(run, 0)))
        want = {}
        for d in scalar:
            for p in _core.expand_path(c.base_json, d["path"], "test"):
                x0 = np.asarray(_get(nominal, p, "test"), float)
                if d["distribution"] == "normal":
                    z, size = rng.standard_normal(x0.shape), d["sigma"]
                else:
                    z, size = rng.uniform(-1.0, 1.0, x0.shape), d["half_width"]
                want[p] = x0 * (1 + size * z) if d.get("relative") else x0 + size * z
        got = c.draw(run)
        assert list(got) == list(want) and len(want) > 4  # [*] expanded
        for p in want:
            assert np.shape(got[p]) == np.shape(want[p]) and np.asarray(got[p]).tobytes() == np.asarray(want[p]).tobytes(), p


def test_mrp_conversions_match_scipy():
    rng = np.random.default_rng(3)
    for _ in range(50):
        rotvec = rng.normal(size=3)
        rotvec *= rng.uniform(0, np.pi) / np.linalg.norm(rotvec)
        phi = np.linalg.norm(rotvec)
        sigma = np.tan(phi / 4) * rotvec / phi
        # [BN] maps N components to B components: the passive form of the rotation N -> B.
        dcm = Rotation.from_rotvec(rotvec).as_matrix().T
        assert np.allclose(mrp_to_dcm(sigma), dcm, atol=1e-14)
        assert np.allclose(dcm_to_mrp(dcm), sigma, atol=1e-14)


def test_two_worker_local_cluster_equals_the_serial_run(tmp_path):
    path = write_json(tmp_path / "c.json", campaign_doc())
    c = Campaign(json.load(open(path)), path)
    serial = run_campaign(c, str(tmp_path / "serial"), workers=0, progress=False)
    dask = run_campaign(c, str(tmp_path / "dask"), workers=2, batch_size=5, progress=False)
    assert serial.sizes["run"] == 12 and (serial.run.values == np.arange(12)).all()
    assert_same(serial, dask)
    # ...and one batch of every run, in this process, in another grouping of lanes.
    whole = compute_batch(worker_document(c), list(range(12)))
    assert np.array_equal(whole["final_state"], serial.final_state.values)
    assert_same(xr.load_dataset(tmp_path / "dask" / "results.nc"), serial)
    # 12 runs in batches of at most 5 on two workers: 4 of 3, not 5, 5 and 2.
    manifest = json.load(open(tmp_path / "dask" / "manifest.json"))
    assert sorted(len(p["runs"]) for p in manifest["pieces"]) == [3, 3, 3, 3]


def test_results_from_memory_equal_those_read_back(tmp_path):
    """run_campaign combines the pieces it wrote from memory and reads back only those of an
    earlier invocation: the same dataset (values, types, attributes) as reading every piece."""
    from backsub._campaign_run import open_results, with_requirements
    c = Campaign(campaign_doc(), "c.json")
    out = str(tmp_path / "r")
    partial = run_campaign(c, out, workers=0, batch_size=4, progress=False)
    read = with_requirements(open_results(out), c)
    assert partial.identical(read)
    assert xr.load_dataset(os.path.join(out, "results.nc")).identical(read)
    # Resumed with pieces of both kinds: 4 of the 12 runs' pieces read back, the rest from memory.
    manifest = json.load(open(os.path.join(out, "manifest.json")))
    manifest["pieces"] = manifest["pieces"][:1]
    with open(os.path.join(out, "manifest.json"), "w") as f:
        json.dump(manifest, f)
    resumed = run_campaign(c, out, workers=0, batch_size=4, progress=False)
    assert resumed.identical(read) and resumed.identical(with_requirements(open_results(out), c))


def test_runs_are_split_evenly_into_a_multiple_of_the_workers():
    lanes = _core.BATCH_LANES_MAX
    for runs, size, slots in [(10000, 256, 2), (10000, 256, 1), (12, 5, 2), (3, 64, 2), (5, 2, 4),
                              (7, 3, 2), (1, 9, 8), (1000, 64, 2), (2049, 65, 3)]:
        todo = list(range(100, 100 + runs))
        batches = split_runs(todo, size, slots)
        lengths = [len(b) for b in batches]
        grain = lanes if size >= lanes else 1
        groups = -(-runs // grain)
        assert sum(batches, []) == todo and max(lengths) <= size
        assert all(n % grain == 0 for n in lengths[:-1]) and max(lengths) - min(lengths[:-1] or lengths) <= grain
        assert len(batches) % slots == 0 or len(batches) == groups  # too few runs: a lane group each
        assert len(batches) < -(-groups // (size // grain)) + slots  # no more batches than that needs
    assert len(split_runs(list(range(10000)), 256, 2)) == 40
    assert split_runs([], 4, 2) == []


@pytest.mark.parametrize("dispersion, message", [
    ({"path": "hub.mas", "distribution": "normal", "sigma": 1},
     "dispersions[0] (hub.mas): 'hub.mas': no such field in the scenario"),
    ({"path": "hinged_rigid_bodies[*].kk", "distribution": "normal", "sigma": 1},
     "'hinged_rigid_bodies[0].kk': no such field"),
    ({"path": "hub..mass", "distribution": "normal", "sigma": 1},
     "dispersions[0] (hub..mass).path: 'hub..mass' is not a field path like hinged_rigid_bodies[0].k"),
    ({"path": "hub.mass[*]", "distribution": "normal", "sigma": 1},
     "dispersions[0] (hub.mass[*]): 'hub.mass[*]': hub.mass is not a list"),
    ({"path": "hub.omega_BN_B[3]", "distribution": "normal", "sigma": 1},
     "'hub.omega_BN_B[3]': no such field in the scenario"),
    ({"path": "hub.mass", "distribution": "gaussian", "sigma": 1},
     "dispersions[0] (hub.mass).distribution: must be one of normal, uniform, inertia, rotation, is 'gaussian'"),
    ({"path": "hub.mass", "distribution": "normal", "sigma": -1}, "dispersions[0] (hub.mass).sigma: must be a number >= 0"),
    ({"path": "hub.mass", "distribution": "normal", "half_width": 1}, "dispersions[0] (hub.mass).half_width: not a parameter"),
    ({"path": "hub.mass", "distribution": "rotation", "angle": 1}, "a rotation dispersion needs a field of shape"),
])
def test_bad_dispersions_are_refused_naming_the_field(dispersion, message):
    with pytest.raises(InputError) as e:
        Campaign(campaign_doc(dispersions=[dispersion]), "c.json")
    assert message in str(e.value)


def test_a_simulation_setting_is_refused_when_the_file_loads():
    # The batch runs one simulation section: a dispersed dt would be drawn and never used.
    with pytest.raises(InputError, match=r"dispersions\[0\] \(simulation.dt\).path: the simulation settings"):
        Campaign(campaign_doc(dispersions=[{"path": "simulation.dt", "distribution": "uniform",
                                            "half_width": 0}]), "c.json")


def test_an_invalid_dispersed_run_is_an_error_or_redrawn():
    wide = [{"path": "hub.mass", "distribution": "normal", "sigma": 700}]  # often negative
    c = Campaign(campaign_doc(dispersions=wide), "c.json")
    bad = next(r for r in range(50) if c.draw(r)["hub.mass"] <= 0)
    with pytest.raises(InputError, match=rf"^runs\[{bad}\]: hub.mass: must be > 0"):
        c.system(bad)
    redraw = Campaign(campaign_doc(dispersions=wide, on_invalid="redraw"), "c.json")
    system, values = redraw.system(bad)
    assert values["hub.mass"] > 0 and json.loads(system.to_json())["hub"]["mass"] == values["hub.mass"]


def test_a_dispersion_that_never_reaches_the_model_stops_the_campaign(monkeypatch):
    # Basilisk #1164: nested dispersions drawn but never applied. Drop one on the way to the model.
    applied = _core.with_overrides

    def lossy(system, overrides, where):
        o = json.loads(overrides)
        o.pop("hinged_rigid_bodies[3].dcm_HB", None)
        return applied(system, json.dumps(o), where)

    c = Campaign(campaign_doc(runs=3), "c.json")
    monkeypatch.setattr(_core, "with_overrides", lossy)
    with pytest.raises(RuntimeError, match=r"runs\[1\]: hinged_rigid_bodies\[3\].dcm_HB\[0\]\[0\]: drawn .* but the model has"):
        compute_batch(worker_document(c), [1])


def campaign_cli(*args):
    import subprocess
    import sys
    p = subprocess.run([sys.executable, "-m", "backsub", "campaign", *args, "--no-progress"],
                       capture_output=True, text=True, timeout=120)
    return p.returncode, p.stdout, p.stderr


def test_the_command_refuses_bad_input_in_one_line_naming_the_field(tmp_path):
    bad = write_json(tmp_path / "bad.json", campaign_doc(runs=0))
    code, _, err = campaign_cli(bad, "--out", str(tmp_path / "r"), "--workers", "0")
    assert (code, err) == (2, f"backsub: {bad}: runs: must be an integer >= 1, is 0\n")
    one = write_json(tmp_path / "one.json", campaign_doc(runs=2))
    other = write_json(tmp_path / "other.json", campaign_doc(runs=3))
    assert campaign_cli(one, "--out", str(tmp_path / "r"), "--workers", "0")[0] == 0
    code, _, err = campaign_cli(other, "--out", str(tmp_path / "r"), "--workers", "0")
    assert code == 2 and "--out: " in err and "holds the results of another campaign" in err


def test_statistics_table_and_plots(tmp_path):
    from backsub._campaign_report import plot_campaign, statistics_table
    c = Campaign(campaign_doc(runs=6), "c.json")
    ds = run_campaign(c, str(tmp_path / "r"), workers=0, progress=False)
    assert "time" in ds.indexes  # retained histories select by time
    rows = {line.split()[1]: line.split()[2:] for line in statistics_table(ds).splitlines()
            if line.startswith("parameters ")}
    masses = ds.parameters.sel(parameter="hub.mass").values
    assert rows["hub.mass"][0] == "6"  # runs the row covers
    assert float(rows["hub.mass"][1]) == pytest.approx(masses.mean(), rel=1e-5)  # printed to 6 digits
    assert float(rows["hub.mass"][4]) == pytest.approx(np.median(masses), rel=1e-5)
    plot_campaign(ds, tmp_path / "p.png", envelopes=["hub.omega_BN_B[0]"], histograms=["energy_drift"])
    with open(tmp_path / "p.png", "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n"
    with pytest.raises(ValueError, match="plots.histograms: 'nope' is not a summary"):
        plot_campaign(ds, tmp_path / "q.png", histograms=["nope"])


@pytest.mark.parametrize("member, message", [
    ({"plots": {"envelope": []}}, "c.json: plots.envelope: must be an object of envelopes and histograms"),
    ({"plots": {"histograms": "energy_drift"}}, "c.json: plots.histograms: must be an object"),
    ({"retain": {"every": -1}}, "c.json: retain.every: must be an integer >= 0"),
    ({"on_invalid": "skip"}, "c.json: on_invalid: must be \"error\" or \"redraw\", is 'skip'"),
    ({"runz": 3}, "c.json: runz: unknown member"),
])
def test_bad_campaign_members_are_refused_naming_the_field(member, message):
    with pytest.raises(InputError) as e:
        Campaign(campaign_doc(**member), "c.json")
    assert message in str(e.value)


def test_campaign_run_in_python_equals_the_command(tmp_path):
    import backsub.campaign
    doc = campaign_doc(runs=4)
    path = write_json(tmp_path / "c.json", doc)
    run_cli_code = __import__("subprocess").run(
        [__import__("sys").executable, "-m", "backsub", "campaign", path, "--out", str(tmp_path / "cli"),
         "--workers", "0", "--no-progress"], capture_output=True, text=True, timeout=240)
    assert run_cli_code.returncode == 0, run_cli_code.stderr
    ds = backsub.campaign.run(path, tmp_path / "py", workers=0)
    assert_same(ds, xr.load_dataset(tmp_path / "cli" / "results.nc"))
    assert_same(backsub.campaign.run(doc, tmp_path / "py-dict", workers=0), ds)


def test_the_default_batch_size_grows_with_the_runs_within_memory(monkeypatch):
    base = {"scenario": DEFAULT, "seed": 1}
    sizes = {r: Campaign(dict(base, runs=r)).batch_size for r in (1, 2048, 2049, 10000, 100000)}
    assert sizes == {1: 64, 2048: 64, 2049: 65, 10000: 256, 100000: 256}
    assert Campaign(dict(base, runs=10000, batch_size=8)).batch_size == 8  # the file's own wins
    # A memory limit that a batch of 256 exceeds and one of 128 does not: the default is halved.
    import backsub.campaign as campaign

    real = campaign._core.check_batch_memory

    def limited(system, instances, histories=True, summaries=False):
        if instances > 128:
            raise InputError(f"runs: a batch of {instances} would not fit")
        return real(system, instances, histories=histories, summaries=summaries)

    monkeypatch.setattr(campaign._core, "check_batch_memory", limited)
    assert Campaign(dict(base, runs=10000)).batch_size == 128
