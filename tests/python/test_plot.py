"""Plots of a run render to a non-trivial image, from the CLI's CSV and from a Result."""

import subprocess
import sys

import numpy as np

import backsub
from conftest import SCENARIOS, run_cli


def assert_nontrivial_png(path):
    import matplotlib.image
    img = matplotlib.image.imread(str(path))
    assert img.shape[0] >= 800 and img.shape[1] >= 600, img.shape
    rgb = img[..., :3].reshape(-1, 3)
    colours = np.unique((rgb * 255).astype(np.uint8), axis=0)
    background = (rgb.min(axis=1) > 0.98).mean()
    assert len(colours) > 100, len(colours)          # lines in several colours, text, anti-aliasing
    assert 0.3 < background < 0.99, background        # mostly white, but plenty drawn


def test_cli_history_renders_with_every_panel(tmp_path):
    csv, png = tmp_path / "history.csv", tmp_path / "run.png"
    scenario = [p for p in SCENARIOS if p.endswith("every_type.json")][0]
    run_cli("simulate", scenario, "--out", str(csv))
    p = subprocess.run([sys.executable, "-m", "backsub", "plot", str(csv), "-o", str(png)],
                       capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    assert_nontrivial_png(png)
    assert not list(tmp_path.glob("*.tmp*"))


def test_result_plot_draws_hub_effector_and_drift_axes(tmp_path):
    result = backsub.load([p for p in SCENARIOS if p.endswith("default.json")][0]).simulate(duration=5)
    fig = result.plot(tmp_path / "run.png")
    assert_nontrivial_png(tmp_path / "run.png")
    hub, rates, *effectors, drift = fig.axes
    assert len(hub.lines) == 3 and len(rates.lines) == 3
    assert [len(ax.lines) for ax in effectors] == [10, 10, 10, 10]  # 10 panels, 10 slosh masses: q and q_dot
    assert [ax.get_title() for ax in effectors] == [
        "hinged_rigid_bodies coordinates (10)", "hinged_rigid_bodies rates (10)",
        "linear_spring_mass_dampers coordinates (10)", "linear_spring_mass_dampers rates (10)"]
    # Every axis says what it shows and in which units; legends use the scenario's names.
    assert [ax.get_ylabel() for ax in (hub, rates, effectors[0], effectors[1], drift)] == [
        "sigma_BN, 1", "omega_BN_B, rad/s", "coordinates, rad", "rates, rad/s", "relative drift, 1"]
    # Each type's panels carry its own coordinates' declared units (the slosh masses translate).
    assert [ax.get_ylabel() for ax in effectors[2:]] == ["coordinates, m", "rates, m/s"]
    assert [line.get_label() for line in effectors[0].lines][:2] == ["hinged_rigid_bodies[0].theta",
                                                                   "hinged_rigid_bodies[1].theta"]
    assert effectors[3].lines[0].get_label() == "linear_spring_mass_dampers[0].rho_dot"
    np.testing.assert_array_equal(effectors[1].lines[0].get_ydata(), result["hinged_rigid_bodies_0_theta_dot"])
    assert drift.get_yscale() == "log" and len(drift.lines) == 4
    # The drift plotted is |E - E0| / |E0| of the run's own energy column.
    e = result["total_energy"]
    y = drift.lines[0].get_ydata()
    np.testing.assert_allclose(y[1:][np.isfinite(y[1:])],
                               (np.abs(e - e[0]) / abs(e[0]))[1:][np.isfinite(y[1:])], rtol=0)


def test_closed_loop_drift_is_what_the_work_leaves_and_a_hub_at_rest_does_not_overflow(tmp_path):
    """A slew from rest under control: E(0) = 0 and |H_N(0)| = 0 (relative to the run's largest
    values instead of dividing by zero), and the energy line is E - E0 minus the inputs' and
    dampers' work."""
    import os
    slew = os.path.join(os.path.dirname(os.environ["BACKSUB_SCENARIOS"]), "examples", "slew.json")
    csv = tmp_path / "slew.csv"
    run_cli("simulate", slew, "--out", str(csv))
    from backsub.plot import plot_columns, read_csv
    columns = read_csv(csv)
    assert np.linalg.norm([columns[f"H_N_{i}"][0] for i in range(3)]) == 0
    with np.errstate(all="raise"):  # no overflow, no division by zero
        fig = plot_columns(columns)
    drift = fig.axes[-1]
    numerical = drift.lines[0]
    assert "numerical" in numerical.get_label()
    e, w = columns["total_energy"], columns["input_work"] + columns["damper_work"]
    assert e[0] == 0  # at rest, no potential: relative to the run's largest |E|
    expected = np.abs((e - w) - (e[0] - w[0])) / np.abs(e).max()
    y = numerical.get_ydata()
    np.testing.assert_allclose(y[np.isfinite(y)], expected[np.isfinite(y)], rtol=1e-15)
    # The work itself is drawn apart and is many orders above the numerical part.
    assert np.nanmax(drift.lines[1].get_ydata()) > 1e3 * np.nanmax(y)
    for line in drift.lines:
        assert np.all(np.isfinite(line.get_ydata()) | np.isnan(line.get_ydata()))


def test_bad_csv_is_one_line_and_exit_code_2(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("t,a\n1,2,3\n")
    p = subprocess.run([sys.executable, "-m", "backsub", "plot", str(bad), "-o", str(tmp_path / "x.png")],
                       capture_output=True, text=True, timeout=60)
    assert p.returncode == 2 and p.stderr.startswith("backsub: ") and p.stderr.count("\n") == 1, p.stderr
    assert not (tmp_path / "x.png").exists()
