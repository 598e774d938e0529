"""Closed-loop campaigns judged against requirements: pass counts and Clopper-Pearson intervals
against scipy's binomial test, metrics passed through from the batch rollout of the same drawn
systems, a LocalCluster equal to the serial run, controller dispersions read back, refusals
before any run naming the field."""

import json
import os
import subprocess
import sys

import numpy as np
import pytest
from scipy.stats import binomtest

from backsub import InputError, _core
from backsub._campaign_report import plot_metrics, requirement_rows
from backsub._campaign_run import run_campaign
from backsub.campaign import Campaign
from conftest import run_cli, write_json
from test_campaign import assert_same

SLEW = os.path.join(os.environ["BACKSUB_SCENARIOS"], "..", "examples", "slew.json")
# A rigid hub spinning about a principal axis: omega stays exactly [0, 0, w] (omega x I omega = 0),
# so the peak body rate is the drawn |w| itself.
SPINNER = {"hub": {"mass": 100.0, "r_BcB_B": [0, 0, 0], "I_Bc_B": [[30, 0, 0], [0, 20, 0], [0, 0, 10]],
                   "r_BN_N": [0, 0, 0], "v_BN_N": [0, 0, 0], "sigma_BN": [0, 0, 0], "omega_BN_B": [0, 0, 0.1]},
           "simulation": {"integrator": "rk4", "dt": 0.1, "duration": 1.0, "output_every": 1}}
SLEW_METRICS = {
    "settle": {"kind": "settling_time", "band_deg": 0.5, "requirement": "<= 30"},
    "final_error": {"kind": "final_pointing_error", "requirement": "<= 0.2"},
    "peak_error": {"kind": "peak_pointing_error"},
    "peak_rate": {"kind": "peak_body_rate"},
    "peak_torque_z": {"kind": "peak_input", "input": "torque_B[2]"},
    "rms_torque_z": {"kind": "rms_input", "input": "torque_B[2]"},
    "saturated_z": {"kind": "saturated_time", "input": "torque_B[2]", "requirement": "<= 5"},
    "panel": {"kind": "peak_deflection", "coordinate": "hinged_rigid_bodies[0].theta"},
}
SLEW_DISPERSIONS = [
    {"path": "control.K[2][2]", "distribution": "normal", "sigma": 0.2, "relative": True},
    {"path": "control.K[2][5]", "distribution": "uniform", "half_width": 0.2, "relative": True},
    {"path": "control.limits[*]", "distribution": "uniform", "half_width": 1.0},
    {"path": "hinged_rigid_bodies[0].k", "distribution": "normal", "sigma": 0.2, "relative": True},
]


def slew_doc(runs=10, **extra):
    doc = {"scenario": os.path.abspath(SLEW), "runs": runs, "seed": 5, "batch_size": 4,
           "overrides": {"simulation.duration": 40}, "dispersions": SLEW_DISPERSIONS,
           "metrics": SLEW_METRICS}
    doc.update(extra)
    return doc


def spinner_doc(threshold):
    return {"scenario": SPINNER, "runs": 100, "seed": 2, "batch_size": 25,
            "dispersions": [{"path": "hub.omega_BN_B[2]", "distribution": "uniform", "half_width": 0.05}],
            "metrics": {"rate": {"kind": "peak_body_rate", "requirement": f"<= {threshold!r}"}}}


def test_thirty_of_a_hundred_violate_by_construction(tmp_path):
    drawn = Campaign(spinner_doc(1.0), "c.json")
    rates = np.array([abs(drawn.draw(r)["hub.omega_BN_B[2]"]) * 180 / np.pi for r in range(100)])
    ordered = np.sort(rates)
    threshold = (ordered[69] + ordered[70]) / 2  # 70 runs below it, 30 above
    c = Campaign(spinner_doc(threshold), "c.json")
    ds = run_campaign(c, str(tmp_path / "r"), workers=0, progress=False)
    # The closed form first: the peak rate of a principal-axis spin is the drawn rate.
    assert np.allclose(ds.rate.values, rates, rtol=1e-13, atol=0)
    [row] = requirement_rows(ds, c.metrics)
    assert (row["passing"], row["runs"], row["fraction"]) == (70, 100, 0.7)
    ci = binomtest(70, 100).proportion_ci(confidence_level=0.95, method="exact")
    # scipy finds the bounds as roots of the binomial tails (brentq, xtol 2e-12), not from the
    # beta quantiles: equal to that solver's precision.
    assert row["interval"] == pytest.approx((ci.low, ci.high), abs=2e-12)
    worst = [run for run, _, _ in row["worst"]]
    assert worst == list(np.argsort(-rates, kind="stable")[:3])  # the fastest spins
    assert ds.rate.attrs == {"units": "deg/s", "kind": "peak_body_rate", "requirement": f"<= {threshold!r}"}
    # The command prints the same table from the finished folder (nothing left to compute).
    path = write_json(tmp_path / "c.json", spinner_doc(threshold))
    p = subprocess.run([sys.executable, "-m", "backsub", "campaign", path, "--out", str(tmp_path / "r"),
                        "--workers", "0", "--no-progress", "--report"], capture_output=True, text=True,
                       timeout=120)
    assert p.returncode == 0, p.stderr
    [line] = [l for l in p.stdout.splitlines() if l.startswith("rate ") and "<=" in l]  # not the statistics row
    assert "70 / 100" in line and f"[{ci.low:.4f}, {ci.high:.4f}]" in line, line


def test_metrics_are_the_batch_rollouts_of_the_drawn_systems(tmp_path):
    c = Campaign(slew_doc(runs=6), "c.json")
    ds = run_campaign(c, str(tmp_path / "r"), workers=0, progress=False)
    systems = [c.system(r)[0] for r in range(6)]
    out = _core.batch_rollout(systems, metrics=[m.request for m in c.metrics.values()])
    for k, name in enumerate(c.metrics):
        assert np.array_equal(ds[name].values, out["metrics"][:, k]), name
    assert np.isfinite(out["metrics"]).all() and out["controlled"] == 6
    # The clip bounds the held torque: its peak is at most the drawn limit (and reaches it when
    # the input saturated at all).
    limits = ds.parameters.sel(parameter="control.limits[2]").values
    assert np.all(ds.peak_torque_z.values <= limits)
    assert np.array_equal(ds.peak_torque_z.values[ds.saturated_z.values > 0], limits[ds.saturated_z.values > 0])
    # Every step, outputs included: the full-rate peak deflection is at least the outputs' peak.
    outputs_peak = ds.max_abs_coordinate.sel(coordinate="hinged_rigid_bodies[0].theta").values
    assert np.all(ds.panel.values >= outputs_peak) and np.all(ds.panel.values > 0)
    # The kept pointing history is a subset of the rollout's, at most 200 times.
    t = list(out["t"])
    keep = [t.index(x) for x in ds.pointing_time.values]
    assert 0 < len(keep) <= 200 and np.array_equal(ds.pointing_error.values, out["pointing_error"][:, keep])
    # Controller values read back from the scenario each run ran, equal to the draws.
    for r, s in enumerate(systems):
        control = json.loads(s.to_json())["control"]
        d = c.draw(r)
        for name, (i, j) in (("control.K[2][2]", (2, 2)), ("control.K[2][5]", (2, 5))):
            assert float(ds.parameters.sel(run=r, parameter=name)) == float(d[name]) == control["K"][i][j]
        for i in range(3):  # [*] over the limits: one draw each
            name = f"control.limits[{i}]"
            assert float(ds.parameters.sel(run=r, parameter=name)) == float(d[name]) == control["limits"][i]
    assert np.ptp(ds.parameters.sel(parameter="control.K[2][2]").values) > 0  # dispersed
    plot_metrics(ds, tmp_path / "m.png", c.metrics)
    with open(tmp_path / "m.png", "rb") as f:
        assert f.read(8) == b"\x89PNG\r\n\x1a\n"


def test_closed_loop_runs_equal_single_runs_and_the_pointing_error_scipys_angle(tmp_path):
    from scipy.spatial.transform import Rotation
    c = Campaign(slew_doc(runs=3), "c.json")
    ds = run_campaign(c, str(tmp_path / "r"), workers=0, progress=False)
    reference = Rotation.from_mrp(json.loads(c.base_json)["control"]["x_ref"][:3])
    for r in range(3):
        alone = c.system(r)[0].simulate()  # the scenario's controller, one run through integrate()
        assert np.ptp(alone.inputs[:, 5]) > 0  # closed loop: the torque moved
        final = ds.final_state.sel(run=r).values
        assert np.abs(final - alone.states[-1]).max() <= 1e-12 * np.abs(alone.states[-1]).max()
        # The angle of the final attitude from x_ref's, by scipy's rotation algebra (the MRP
        # convention is the same on both sides, so the relative angle does not depend on it).
        sigma = ds.final_state.sel(run=r, state=[f"hub.sigma_BN[{i}]" for i in range(3)]).values
        angle = np.degrees((Rotation.from_mrp(sigma).inv() * reference).magnitude())
        assert float(ds.final_error.sel(run=r)) == pytest.approx(angle, abs=1e-12)


def test_closed_loop_local_cluster_equals_the_serial_run(tmp_path):
    c = Campaign(slew_doc(runs=10), "c.json")
    serial = run_campaign(c, str(tmp_path / "serial"), workers=0, progress=False)
    dask = run_campaign(c, str(tmp_path / "dask"), workers=2, batch_size=3, progress=False)
    assert_same(serial, dask)
    assert set(SLEW_METRICS) <= set(serial.data_vars)


@pytest.mark.parametrize("metrics, message", [
    ({"p": {"kind": "peak_deflection", "coordinate": "hinged_rigid_bodies[1].theta"}},
     "c.json: metrics.p.coordinate: 'hinged_rigid_bodies[1].theta' is not an effector coordinate"),
    ({"p": {"kind": "peak_deflection", "coordinate": "hub.omega_BN_B[0]"}}, "metrics.p.coordinate:"),
    ({"p": {"kind": "peak_input", "input": "torque_B[3]"}}, "c.json: metrics.p.input: unknown input 'torque_B[3]'"),
    ({"p": {"kind": "rms_input"}}, "c.json: metrics.p.input: required"),
    ({"p": {"kind": "peak_torque"}}, "c.json: metrics.p.kind: must be one of"),
    ({"p": {"requirement": "<= 1"}}, "c.json: metrics.p.kind: required"),
    ({"p": {"kind": "peak_body_rate", "requirement": "< 1"}}, "c.json: metrics.p.requirement: must be a string"),
    ({"p": {"kind": "peak_body_rate", "requirement": "<= fast"}}, "metrics.p.requirement:"),
    ({"p": {"kind": "peak_body_rate", "requirement": 3}}, "metrics.p.requirement:"),
    ({"p": {"kind": "settling_time"}}, "c.json: metrics.p.band_deg: settling_time needs a band"),
    ({"p": {"kind": "peak_body_rate", "band_deg": 1}}, "c.json: metrics.p.band_deg: peak_body_rate takes no band"),
    ({"p": {"kind": "peak_body_rate", "threshold": 1}}, "c.json: metrics.p.threshold: unknown member"),
    ({"energy_drift": {"kind": "peak_body_rate"}}, "c.json: metrics.energy_drift: the results already have"),
    ({"a b": {"kind": "peak_body_rate"}}, "c.json: metrics.a b: a metric's name must be"),
])
def test_bad_metrics_are_refused_when_the_file_loads(metrics, message):
    with pytest.raises(InputError) as e:
        Campaign(slew_doc(metrics=metrics), "c.json")
    assert message in str(e.value)


@pytest.mark.parametrize("extra, message", [
    # A dispersion keeps the shape it draws into: a row that is not there reaches nothing.
    ({"dispersions": [{"path": "control.K[3]", "distribution": "normal", "sigma": 1}]},
     "'control.K[3]': no such field in the scenario"),
    ({"dispersions": [{"path": "control.type", "distribution": "normal", "sigma": 1}]},
     "'control.type': not a number, vector or matrix"),
    # A gain of the wrong shape can only come from overrides: the scenario rules name it.
    ({"overrides": {"control.K": [[1, 2]]}}, "control.K: K is 1x2"),
])
def test_bad_controller_dispersions_are_refused_when_the_file_loads(extra, message):
    with pytest.raises(InputError) as e:
        Campaign(slew_doc(**extra), "c.json")
    assert message in str(e.value)


def test_a_drawn_period_off_the_step_grid_is_refused_before_any_run(tmp_path):
    # slew.json: dt = 0.01 s, period 0.1 s; a continuous draw is almost never a whole number of steps.
    doc = slew_doc(dispersions=[{"path": "control.period", "distribution": "uniform", "half_width": 0.02}])
    c = Campaign(doc, "c.json")
    with pytest.raises(InputError, match=r"^runs\[0\]: control.period: .* is not a whole number of RK4 steps"):
        run_campaign(c, str(tmp_path / "r"), workers=0, progress=False)
    assert not os.path.exists(tmp_path / "r")  # nothing was started, not even the folder


@pytest.mark.parametrize("overrides,refused", [
    ({"control.period": 0.2, "control.limits[1]": 2.5, "control.K[0][3]": 650.0}, False),
    ({"control.period": 0.105}, True),  # not a whole number of RK4 steps
    ({"control.period": -0.1}, True),
    ({"control.limits": [5, -1, 5]}, True),
    ({"control.limits": [5, 5]}, True),  # one limit short of the inputs
    ({"control.K": [[400, 0, 0, 600, 0, 0]]}, True),  # a gain of the wrong shape
    ({"control.K[3]": [0, 0, 0, 0, 0, 0]}, True),  # no such row
    ({"control.x_ref[2]": "a"}, True),
])
def test_the_check_of_every_runs_controller_refuses_what_with_overrides_refuses(overrides, refused):
    """check_runs reads only the control section (no System built): the same verdict and the same
    message as building the run's scenario."""
    base, text = Campaign(slew_doc(), "c.json").base, json.dumps(overrides)
    try:
        _core.with_overrides(base, text, "runs[3]")
        built = None
    except InputError as e:
        built = str(e)
    assert (built is not None) == refused, built
    if built is None:
        _core.check_control_overrides(base, text, "runs[3]")
    else:
        with pytest.raises(InputError) as e:
            _core.check_control_overrides(base, text, "runs[3]")
        assert str(e.value) == built


def test_a_changed_requirement_keeps_the_runs_a_changed_metric_does_not(tmp_path):
    from backsub.campaign import report
    out = str(tmp_path / "r")
    run_campaign(Campaign(slew_doc(runs=4), "c.json"), out, workers=0, progress=False)
    stricter = slew_doc(runs=4, metrics={**SLEW_METRICS, "settle": {**SLEW_METRICS["settle"], "requirement": "<= 1"}})
    # A requirement judges, it does not compute: the same folder, judged again, nothing rerun.
    text = report(stricter, out)
    [line] = [l for l in text.splitlines() if l.startswith("settle ")]
    assert "<= 1 s" in line and " 0 / 4 " in line, line
    ds = run_campaign(Campaign(stricter, "c.json"), out, workers=0, progress=False)
    assert ds.settle.attrs["requirement"] == "<= 1" and ds.peak_error.attrs["requirement"] == "none"
    other = slew_doc(runs=4, metrics={**SLEW_METRICS, "settle": {"kind": "settling_time", "band_deg": 2.0}})
    with pytest.raises(InputError, match="holds the results of another campaign"):
        run_campaign(Campaign(other, "c.json"), out, workers=0, progress=False)


def test_the_command_refuses_a_bad_metric_in_one_line(tmp_path):
    path = write_json(tmp_path / "c.json", slew_doc(metrics={"p": {"kind": "peak_input", "input": "torque"}}))
    p = subprocess.run([sys.executable, "-m", "backsub", "campaign", path, "--out", str(tmp_path / "r"),
                        "--workers", "0", "--no-progress"], capture_output=True, text=True, timeout=120)
    assert p.returncode == 2 and p.stderr.startswith(f"backsub: {path}: metrics.p.input: unknown input 'torque'")
    assert len(p.stderr.strip().splitlines()) == 1 and not os.path.exists(tmp_path / "r")


def test_a_coordinate_by_state_name_and_a_metric_in_the_plots():
    c = Campaign(slew_doc(metrics={"p": {"kind": "peak_deflection", "coordinate": "hinged_rigid_bodies_0_theta"}},
                          plots={"histograms": ["p", "energy_drift"]}), "c.json")
    assert c.metric_requests() == [{"kind": "peak_deflection", "coordinate": "hinged_rigid_bodies[0].theta"}]
    assert c.metrics["p"].attrs()["units"] == "rad"  # the panel angle's declared units (model file)
    with pytest.raises(InputError, match=r"c.json: plots.histograms: 'q' is not a summary"):
        Campaign(slew_doc(plots={"histograms": ["q"]}), "c.json")


def test_a_batch_refusal_names_the_run_not_the_lane(monkeypatch):
    from backsub._campaign_run import compute_batch, worker_document

    def refuse(systems, **kw):  # as the C++ words it, for the second instance of the batch
        raise InputError("instances[1].control.period: 0.105 s is not a whole number of RK4 steps")

    c = Campaign(slew_doc(runs=8), "c.json")
    monkeypatch.setattr(_core, "batch_rollout", refuse)
    with pytest.raises(InputError, match=r"^runs\[6\]\.control\.period: 0.105 s"):
        compute_batch(worker_document(c), [5, 6, 7])


def csv_energy_residual(tmp_path, system, name):
    """max |total_energy - E0 - input_work - damper_work| over every step of the single
    closed-loop run (`backsub simulate`, output every step) of a System, and its largest |E|."""
    from backsub.plot import read_csv
    doc = json.loads(system.to_json())
    doc["simulation"]["output_every"] = 1
    path = write_json(tmp_path / f"{name}.json", doc)
    csv = tmp_path / f"{name}.csv"
    run_cli("simulate", path, "--out", str(csv))
    c = read_csv(csv)
    e = c["total_energy"]
    residual = np.abs(e - e[0] - c["input_work"] - c["damper_work"])
    return residual.max(), np.abs(e).max(), c["input_work"][-1], c["damper_work"][-1]


def test_energy_balance_residual_is_the_single_runs_csv_and_a_requirement(tmp_path):
    """The batch's energy_balance_residual against the CSV of each run's own `backsub simulate`
    (a different program path: the single run's integrator and InputWork, written and read back as
    text), through batch_rollout and through a campaign metric with a requirement that half the
    runs meet."""
    assert _core.metric_kinds()["energy_balance_residual"] == (None, "J")
    # dt = 0.1 s (the sample period): an RK4 energy error of about 5e-11 J, far above roundoff.
    doc = slew_doc(runs=4, overrides={"simulation.duration": 20, "simulation.dt": 0.1},
                   metrics={"energy": {"kind": "energy_balance_residual"}})
    systems = [Campaign(doc, "c.json").system(r)[0] for r in range(4)]
    refs = [csv_energy_residual(tmp_path, s, f"run{r}") for r, s in enumerate(systems)]
    residual = np.array([r[0] for r in refs])
    scale = max(r[1] for r in refs)
    # The works are real (the feedback's about 2e-2 J, the lightly excited panel's damper about
    # -1e-6 J) and the residual (RK4's energy error, about 1e-10 J) is far below both.
    for (res, _, w_in, w_damp) in refs:
        assert w_damp < 0 and res < 1e-6 * abs(w_in) and res < 1e-3 * -w_damp
    out = _core.batch_rollout(systems, metrics=[{"kind": "energy_balance_residual"}, {"kind": "peak_body_rate"}])
    # A difference of energies: known to a few ulps of the largest |E| (1e-14 of it, well below
    # the residual itself).
    assert residual.min() > 100 * 1e-14 * scale
    np.testing.assert_allclose(out["metrics"][:, 0], residual, rtol=0, atol=1e-14 * scale)
    # As a campaign metric: units J, judged against a threshold between the second and third.
    ordered = np.sort(residual)
    threshold = (ordered[1] + ordered[2]) / 2
    doc["metrics"]["energy"]["requirement"] = f"<= {threshold!r}"
    c = Campaign(doc, "c.json")
    ds = run_campaign(c, str(tmp_path / "r"), workers=0, progress=False)
    np.testing.assert_allclose(ds.energy.values, residual, rtol=0, atol=1e-14 * scale)
    assert ds.energy.attrs == {"units": "J", "kind": "energy_balance_residual", "requirement": f"<= {threshold!r}"}
    [row] = requirement_rows(ds, c.metrics)
    assert (row["passing"], row["runs"]) == (2, 4)
    assert sorted(run for run, _, _ in row["worst"][:2]) == sorted(np.argsort(-residual)[:2])



def test_energy_balance_residual_open_loop_is_the_energy_drift_of_a_tumbling_hub():
    """Open loop, no inputs and no dampers: the residual is max |E(t) - E(0)| over every step, E
    computed here from the state history (1/2 omega . I omega of a rigid hub at rest in N), on a
    tumble whose RK4 energy error a coarse step makes visible."""
    import backsub
    doc = json.loads(json.dumps(SPINNER))
    doc["hub"]["omega_BN_B"] = [0.3, 0.02, 0.3]  # near the intermediate axis: not a steady spin
    doc["simulation"].update(dt=0.5, duration=20.0, output_every=1)
    out = _core.batch_rollout([backsub.from_dict(doc)._system], metrics=[{"kind": "energy_balance_residual"}])
    names = list(out["state_names"])
    omega = out["states"][0][:, [names.index(f"hub.omega_BN_B[{i}]") for i in range(3)]]
    I = np.array(doc["hub"]["I_Bc_B"])
    e = 0.5 * np.einsum("ti,ij,tj->t", omega, I, omega)
    drift = np.abs(e - e[0]).max()
    assert drift > 1e-8 * e[0]  # RK4's error, far above roundoff
    assert out["metrics"][0, 0] == pytest.approx(drift, rel=1e-9)


def test_the_most_explaining_dispersion_is_scipys_spearman_search():
    """_most_explaining ranks each parameter once for all metrics: the same parameter and the same
    rho, to the bit, as scipy.stats.spearmanr called pair by pair (ties, a constant column, runs
    without a finite value)."""
    import xarray as xr
    from scipy.stats import spearmanr
    from backsub._campaign_report import _most_explaining
    rng = np.random.default_rng(4)
    x = np.column_stack([rng.normal(size=500), np.round(rng.normal(size=500), 1), np.full(500, 2.0),
                         rng.uniform(size=500)])
    ds = xr.Dataset({"parameters": (("run", "parameter"), x)}, coords={"parameter": ["a", "b", "c", "d"]})
    metrics = [x[:, 1] * 3 + rng.normal(scale=0.5, size=500), -x[:, 0] ** 3, rng.normal(size=500)]
    metrics[0][::7] = np.nan
    ranks = {}
    for v in metrics:
        keep = np.isfinite(v)
        rhos = {p: spearmanr(x[keep, j], v[keep]).correlation for j, p in enumerate("abd")}
        best = max(rhos, key=lambda p: abs(rhos[p]))
        assert _most_explaining(ds, v, ranks) == (best, rhos[best])
    assert _most_explaining(ds, np.full(500, 1.0))[0] is None  # a constant metric explains nothing
