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
    hub, rates, *coords, drift = fig.axes
    assert len(hub.lines) == 3 and len(rates.lines) == 3
    assert [len(ax.lines) for ax in coords] == [10, 10]  # 10 hinged panels, 10 slosh masses
    assert [ax.get_title() for ax in coords] == ["hinged_rigid_bodies coordinates (10)",
                                                 "linear_spring_mass_dampers coordinates (10)"]
    assert drift.get_yscale() == "log" and len(drift.lines) == 4
    # The drift plotted is |E - E0| / |E0| of the run's own energy column.
    e = result["total_energy"]
    y = drift.lines[0].get_ydata()
    np.testing.assert_allclose(y[1:][np.isfinite(y[1:])],
                               (np.abs(e - e[0]) / abs(e[0]))[1:][np.isfinite(y[1:])], rtol=0)


def test_bad_csv_is_one_line_and_exit_code_2(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("t,a\n1,2,3\n")
    p = subprocess.run([sys.executable, "-m", "backsub", "plot", str(bad), "-o", str(tmp_path / "x.png")],
                       capture_output=True, text=True, timeout=60)
    assert p.returncode == 2 and p.stderr.startswith("backsub: ") and p.stderr.count("\n") == 1, p.stderr
    assert not (tmp_path / "x.png").exists()
