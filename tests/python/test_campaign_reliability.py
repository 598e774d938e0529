"""Campaigns against hostile or unlucky conditions: every socket on loopback, failed runs that
count as failed, files bounded and checked before the first run, damaged or foreign results
folders, two campaigns on one folder, a full disk. Each refusal is one stderr line."""

import fcntl
import json
import os
import subprocess
import sys
import time

import numpy as np
import psutil
import pytest
import xarray as xr

from backsub._campaign_run import read_manifest
from test_campaign import DEFAULT, assert_same
from conftest import write_json

PY = sys.executable
LOOPBACK = ("127.", "::1", "::ffff:127.")


def campaign(path, out, *args, **kw):
    return subprocess.run([PY, "-m", "backsub", "campaign", str(path), "--out", str(out), "--no-progress", *args],
                          capture_output=True, text=True, timeout=kw.get("timeout", 240))


def one_line_error(p, code=2, *words):
    assert p.returncode == code, (p.returncode, p.stderr)
    lines = p.stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("backsub: "), p.stderr
    for w in words:
        assert w in lines[0], lines[0]
    return lines[0]


def doc(runs=8, duration=1.0, **extra):
    d = {"scenario": DEFAULT, "runs": runs, "seed": 3, "batch_size": 2,
         "overrides": {"simulation.duration": duration, "simulation.output_every": 50},
         "dispersions": [{"path": "hub.mass", "distribution": "normal", "sigma": 0.01, "relative": True}]}
    d.update(extra)
    return d


def listening(pids):
    """Every (address, port, pid) that a process of `pids` listens on (TCP) or is bound to (UDP)."""
    out = []
    for pid in pids:
        try:
            for c in psutil.Process(pid).connections(kind="inet"):
                if c.status == psutil.CONN_LISTEN or (c.type == 2 and c.laddr):  # SOCK_DGRAM
                    out.append((c.laddr.ip, c.laddr.port, pid))
        except psutil.NoSuchProcess:
            pass
    return out


def test_a_local_cluster_campaign_listens_on_loopback_only(tmp_path):
    path = write_json(tmp_path / "c.json", doc(runs=64, duration=200.0))
    p = subprocess.Popen([PY, "-m", "backsub", "campaign", path, "--out", str(tmp_path / "out"),
                          "--no-progress", "--workers", "2"], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
    try:
        proc, seen, deadline = psutil.Process(p.pid), [], time.monotonic() + 60
        while time.monotonic() < deadline:  # until the scheduler and both workers listen
            tree = [p.pid] + [c.pid for c in proc.children(recursive=True)]
            seen = listening(tree)
            if len({pid for _, _, pid in seen}) >= 3:
                break
            assert p.poll() is None, p.stderr.read()
            time.sleep(0.1)
        assert len({pid for _, _, pid in seen}) >= 3, seen
        exposed = [s for s in seen if not s[0].startswith(LOOPBACK)]
        assert exposed == [], exposed
    finally:
        p.kill()
        p.wait()


def test_the_suites_own_scheduler_and_worker_listen_on_loopback_only(tmp_path):
    from test_campaign_dask import free_port, loopback_scheduler, loopback_worker
    port = free_port()
    procs = [loopback_scheduler(port)]
    try:
        procs.append(loopback_worker(f"tcp://127.0.0.1:{port}"))
        deadline, seen = time.monotonic() + 60, []
        while time.monotonic() < deadline:
            seen = listening([q.pid for q in procs])
            if len({pid for _, _, pid in seen}) == 2:
                break
            time.sleep(0.1)
        assert len({pid for _, _, pid in seen}) == 2, seen
        assert [s for s in seen if not s[0].startswith(LOOPBACK)] == []
    finally:
        for q in procs:
            q.kill()
            q.wait()


def diverging(tmp_path, **extra):
    # A panel far too stiff for the step: every run's state becomes non-finite.
    return write_json(tmp_path / "c.json", doc(runs=4, duration=5.0, **extra) | {
        "overrides": {"simulation.duration": 5.0, "simulation.dt": 0.05, "hinged_rigid_bodies[0].k": 1e9}})


def test_failed_runs_have_no_metrics_and_fail_the_campaign(tmp_path):
    p = campaign(diverging(tmp_path), tmp_path / "out", "--workers", "0")
    assert p.returncode == 1, p.stderr
    assert "4 of 4 runs failed" in p.stderr and "allow_failures" in p.stderr, p.stderr
    ds = xr.load_dataset(tmp_path / "out" / "results.nc")
    assert (ds.failed_step.values > 0).all()
    assert np.isnan(ds.energy_drift.values).all() and np.isnan(ds.momentum_drift.values).all()
    assert np.isnan(ds.max_abs_coordinate.values).all()
    rows = {line.split()[0]: line.split() for line in p.stdout.splitlines() if line}
    assert rows["energy_drift"][1] == "0" and "(no finite value)" in " ".join(rows["energy_drift"])
    assert rows["parameters"][2] == "4"  # the dispersed mass is known for every run


def test_expected_failures_let_the_campaign_succeed(tmp_path):
    # A requirement any finite run would meet: a failed run has no value and does not pass.
    metrics = {"rate": {"kind": "peak_body_rate", "requirement": "<= 1e300"}}
    p = campaign(diverging(tmp_path, allow_failures=True, metrics=metrics), tmp_path / "out", "--workers", "0",
                 "--report")
    assert p.returncode == 0, p.stderr
    assert "runs: 4, ok 0, failed 4" in p.stdout
    assert np.isnan(xr.load_dataset(tmp_path / "out" / "results.nc").rate.values).all()
    [row] = [line for line in p.stdout.splitlines() if line.startswith("rate ") and "<=" in line]
    assert " 0 / 4 " in row, row


@pytest.mark.parametrize("change,words", [
    ({"dispersions": [{"path": "simulation.dt", "distribution": "normal", "sigma": 1e-4}]},
     ["dispersions[0]", "simulation"]),
    ({"plots": {"histograms": ["energy_drfit"]}}, ["plots.histograms", "energy_drfit"]),
    ({"plots": {"envelopes": ["hub.omega_BN_B[0]"]}}, ["plots.envelopes", "retain.every"]),
    ({"runs": 10_000_000_000}, ["runs", "at most"]),
    ({"runs": 100_000_000}, ["runs", "GiB", "BACKSUB_MAX_RESULT_BYTES"]),
    ({"overrides": {"simulation.duration": 1e9, "simulation.output_every": 1}},
     ["instances", "BACKSUB_MAX_RESULT_BYTES"]),
], ids=["simulation-dispersion", "histogram-typo", "envelope-unretained", "runs-1e10", "runs-1e8", "outputs-1e11"])
def test_everything_is_checked_before_the_first_run(tmp_path, change, words):
    p = campaign(write_json(tmp_path / "c.json", doc(**change)), tmp_path / "out", "--workers", "0", timeout=60)
    one_line_error(p, 2, *words)
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("content,words", [
    ("[" * 100000 + "]" * 100000, ["c.json", "deep"]),
    ('{"runs": 1}\0garbage', ["c.json", "NUL"]),
    ('{"runs": 1, "runs": 2}', ["runs", "duplicate"]),
], ids=["deep", "nul", "duplicate"])
def test_campaign_files_have_the_loader_limits(tmp_path, content, words):
    path = tmp_path / "c.json"
    path.write_bytes(content.encode())
    one_line_error(campaign(path, tmp_path / "out", "--workers", "0"), 2, *words)


def test_plots_do_not_identify_the_results(tmp_path):
    out = tmp_path / "out"
    assert campaign(write_json(tmp_path / "c.json", doc()), out, "--workers", "0").returncode == 0
    again = doc(plots={"histograms": ["energy_drift"]})
    p = campaign(write_json(tmp_path / "c.json", again), out, "--workers", "0")
    assert p.returncode == 0, p.stderr
    assert (out / "plots.png").exists()


@pytest.fixture()
def finished(tmp_path):
    path = write_json(tmp_path / "c.json", doc())
    ref = tmp_path / "ref"
    assert campaign(path, ref, "--workers", "0").returncode == 0
    return path, ref, xr.load_dataset(ref / "results.nc")


@pytest.mark.parametrize("manifest,words", [
    ([], ["manifest.json"]),
    ({"format": "backsub-campaign 1", "campaign": "x", "pieces": 5}, ["manifest.json", "pieces"]),
    ("outside", ["manifest.json", "pieces[0].file", "not a piece"]),
], ids=["list", "pieces-number", "outside"])
def test_malformed_or_foreign_manifests_are_refused(tmp_path, finished, manifest, words):
    path, ref, _ = finished
    if manifest == "outside":
        manifest = json.loads((ref / "manifest.json").read_text())
        manifest["pieces"][0]["file"] = "../../c.json"
    (ref / "manifest.json").write_text(json.dumps(manifest))
    one_line_error(campaign(path, ref, "--workers", "0"), 2, *words)


def test_a_missing_or_truncated_piece_is_computed_again(finished):
    path, ref, expected = finished
    manifest = json.loads((ref / "manifest.json").read_text())
    os.remove(ref / manifest["pieces"][0]["file"])
    with open(ref / manifest["pieces"][1]["file"], "r+b") as f:
        f.truncate(100)
    (ref / "pieces" / "runs_0000000_2.nc.tmp4242").write_bytes(b"left by a killed run")
    p = campaign(path, ref, "--workers", "0")
    assert p.returncode == 0, p.stderr
    assert p.stderr.count("will be computed again") == 2, p.stderr
    assert not any(n.endswith(".tmp4242") for n in os.listdir(ref / "pieces"))
    assert_same(xr.load_dataset(ref / "results.nc"), expected)


def _killed_midway(ref, listed, journaled, cut):
    """ref as a campaign killed after `listed` pieces in manifest.json and `journaled` more in the
    journal, the next one's journal line cut short by the kill when `cut`."""
    from backsub._campaign_run import JOURNAL
    manifest = json.loads((ref / "manifest.json").read_text())
    pieces = manifest["pieces"]
    lines = [json.dumps(p) + "\n" for p in pieces[listed:listed + journaled]]
    if cut:
        lines.append(json.dumps(pieces[listed + journaled])[:20])
    manifest["pieces"] = pieces[:listed]
    (ref / "manifest.json").write_text(json.dumps(manifest))
    (ref / JOURNAL).write_text("".join(lines))
    os.remove(ref / "results.nc")
    return pieces


def test_each_piece_appends_one_journal_line_and_the_manifest_is_folded_at_the_end(tmp_path, monkeypatch):
    from backsub._campaign_run import JOURNAL, Store, read_manifest, run_campaign
    from backsub.campaign import Campaign
    seen, add = [], Store.add

    def recording(self, piece):
        add(self, piece)
        journal = (tmp_path / "r" / JOURNAL).read_text()
        seen.append(((tmp_path / "r" / "manifest.json").read_text(), journal.count("\n")))

    monkeypatch.setattr(Store, "add", recording)
    run_campaign(Campaign(doc(), "c.json"), str(tmp_path / "r"), workers=0, progress=False)
    # 8 runs in batches of 2: manifest.json as the campaign began it (no piece), one line a piece.
    assert [n for _, n in seen] == [1, 2, 3, 4]
    assert len({m for m, _ in seen}) == 1 and json.loads(seen[0][0])["pieces"] == []
    assert not (tmp_path / "r" / JOURNAL).exists()
    folded = json.loads((tmp_path / "r" / "manifest.json").read_text())
    assert sorted(r for p in folded["pieces"] for r in p["runs"]) == list(range(8))
    assert read_manifest(str(tmp_path / "r")) == folded


@pytest.mark.parametrize("cut", [False, True], ids=["whole-lines", "last-line-cut"])
def test_a_campaign_killed_with_a_journal_resumes_from_it(finished, cut):
    from backsub._campaign_run import JOURNAL, read_manifest
    path, ref, expected = finished
    pieces = _killed_midway(ref, 1, 2, cut)
    assert len(read_manifest(str(ref))["pieces"]) == 3  # a cut line is not a piece
    p = campaign(path, ref, "--workers", "0")
    assert p.returncode == 0 and p.stderr == "", p.stderr
    assert not (ref / JOURNAL).exists()
    runs = sorted(r for q in read_manifest(str(ref))["pieces"] for r in q["runs"])
    assert runs == sorted(r for q in pieces for r in q["runs"])  # each once
    assert_same(xr.load_dataset(ref / "results.nc"), expected)


def test_a_malformed_journal_line_is_refused_naming_it(finished):
    from backsub._campaign_run import JOURNAL
    path, ref, _ = finished
    _killed_midway(ref, 1, 2, False)
    lines = (ref / JOURNAL).read_text().splitlines(keepends=True)
    (ref / JOURNAL).write_text(lines[0] + '{"file": "../c.json", "runs": [0]}\n' + lines[1])
    one_line_error(campaign(path, ref, "--workers", "0"), 2, "manifest.log: line 2: file:", "not a piece")


def test_a_refused_folder_is_unlocked_for_the_next_campaign(finished):
    from backsub._campaign_run import Store
    from backsub.campaign import Campaign
    path, ref, _ = finished
    # `refused` keeps the traceback (and the Store in it) alive to the end, as an interactive
    # session keeps its last one (sys.last_traceback).
    with pytest.raises(ValueError, match="holds the results of another campaign") as refused:  # noqa: F841
        Store(str(ref), Campaign(doc(runs=3), "c.json"))
    p = campaign(path, ref, "--workers", "0")
    assert p.returncode == 0, p.stderr  # not "in use by another campaign"


def test_two_campaigns_cannot_share_a_folder(finished):
    path, ref, _ = finished
    with open(ref / ".lock", "a") as lock:
        fcntl.flock(lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        one_line_error(campaign(path, ref, "--workers", "0"), 2, "in use")


def test_a_full_disk_is_one_line_and_the_campaign_resumes(tmp_path, finished):
    path, _, expected = finished
    disk = tmp_path / "disk"
    disk.mkdir()
    if subprocess.run(["mount", "-t", "tmpfs", "-o", "size=120k", "tmpfs", str(disk)],
                      capture_output=True).returncode != 0:
        pytest.skip("mounting a small tmpfs needs root (the full-disk case is tested where it can be)")
    try:
        p = campaign(path, disk / "out", "--workers", "0")
        one_line_error(p, 1, "no space left on device writing")
        assert "Traceback" not in p.stderr
        pieces = read_manifest(str(disk / "out"))["pieces"]
        assert 0 < len(pieces) < 4  # stopped midway, what was written kept
        subprocess.run(["mount", "-o", "remount,size=64m", str(disk)], check=True)
        p = campaign(path, disk / "out", "--workers", "0")
        assert p.returncode == 0, p.stderr
        assert_same(xr.load_dataset(disk / "out" / "results.nc"), expected)
    finally:
        subprocess.run(["umount", str(disk)], check=False)


def test_the_campaigns_own_workers_keep_glibcs_trimming(monkeypatch):
    # Dask's nannies give their workers MALLOC_TRIM_THRESHOLD_=65536, with which a batch's
    # summaries took 3 times as long (docs/benchmarks.md): the campaign's LocalCluster leaves it
    # out and keeps the rest of Dask's list (one BLAS thread).
    from distributed import Client
    from backsub._campaign_run import local_cluster
    monkeypatch.delenv("MALLOC_TRIM_THRESHOLD_", raising=False)
    cluster = local_cluster(1)
    try:
        with Client(cluster) as client:
            env = client.run(lambda: {k: os.environ.get(k) for k in ("MALLOC_TRIM_THRESHOLD_", "OMP_NUM_THREADS")})
    finally:
        cluster.close()
    assert list(env.values()) == [{"MALLOC_TRIM_THRESHOLD_": None, "OMP_NUM_THREADS": "1"}]
