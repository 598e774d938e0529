"""Campaigns against a real `dask scheduler` and two `dask worker` processes on 127.0.0.1 (one
killed midway), and a campaign process killed midway then resumed: both equal the serial run."""

import os
import signal
import socket
import subprocess
import sys
import time

import numpy as np
import pytest
import xarray as xr

from backsub import InputError
from backsub._campaign_run import read_manifest
from test_campaign import DEFAULT, assert_same
from conftest import write_json

PY = sys.executable
# Runs long enough (the default scenario over 200 s, ~0.1 s a batch) that most batches are still
# pending when we kill.
DOC = {"scenario": DEFAULT, "runs": 24, "seed": 11, "batch_size": 2, "overrides": {"simulation.duration": 200},
       "dispersions": [{"path": "hub.mass", "distribution": "normal", "sigma": 0.01, "relative": True},
                       {"path": "hinged_rigid_bodies[*].k", "distribution": "uniform", "half_width": 1},
                       {"path": "hub.sigma_BN", "distribution": "rotation", "angle": 0.1}],
       # Metrics ride along: assert_same compares them (and the kept pointing history) to the bit.
       "metrics": {"peak_rate": {"kind": "peak_body_rate", "requirement": "<= 20"},
                   "final_error": {"kind": "final_pointing_error"},
                   "panel0": {"kind": "peak_deflection", "coordinate": "hinged_rigid_bodies[0].theta"}}}


def free_port():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def loopback_scheduler(port):
    # Dask 2022.12 serves HTTP on every interface even with --no-dashboard: give it loopback.
    return subprocess.Popen([PY, "-m", "distributed.cli.dask_scheduler", "--host", "127.0.0.1", "--port",
                             str(port), "--dashboard-address", "127.0.0.1:0"], stderr=subprocess.DEVNULL)


def loopback_worker(address):  # no nanny: a killed worker stays dead
    return subprocess.Popen([PY, "-m", "distributed.cli.dask_worker", address, "--host", "127.0.0.1",
                             "--nthreads", "1", "--no-nanny", "--dashboard-address", "127.0.0.1:0"],
                            stderr=subprocess.DEVNULL)


def campaign(path, out, *args):
    return [PY, "-m", "backsub", "campaign", path, "--out", str(out), "--no-progress", *args]


def pieces(out):
    try:
        return len(read_manifest(str(out))["pieces"])
    except (OSError, ValueError, InputError):  # not yet written
        return 0


def wait_for_pieces(out, n, proc, timeout=120):
    deadline = time.monotonic() + timeout
    while pieces(out) < n:
        assert proc.poll() is None, "the campaign ended before it could be killed"
        assert time.monotonic() < deadline, "no progress"
        time.sleep(0.02)


@pytest.fixture(scope="module")
def reference(tmp_path_factory):
    d = tmp_path_factory.mktemp("ref")
    path = write_json(d / "c.json", DOC)
    subprocess.run(campaign(path, d / "out", "--workers", "0"), check=True, timeout=300)
    ref = xr.load_dataset(d / "out" / "results.nc")
    assert {"peak_rate", "final_error", "panel0", "pointing_error"} <= set(ref.data_vars)
    return path, ref


def test_killed_worker_on_a_real_cluster_loses_nothing(tmp_path, reference):
    path, ref = reference
    port = free_port()
    address = f"tcp://127.0.0.1:{port}"
    procs = [loopback_scheduler(port)]
    try:
        for _ in range(2):
            procs.append(loopback_worker(address))
        out = tmp_path / "out"
        run = subprocess.Popen(campaign(path, out, "--scheduler", address), stdout=subprocess.PIPE)
        wait_for_pieces(out, 2, run)
        procs[1].kill()
        assert pieces(out) < 12  # killed midway
        assert run.wait(timeout=300) == 0
        assert_same(xr.load_dataset(out / "results.nc"), ref)
        assert procs[2].poll() is None  # the other worker did the rest
    finally:
        for p in procs:
            p.kill()
            p.wait()


def test_a_killed_campaign_resumes_where_it_stopped(tmp_path, reference):
    path, ref = reference
    out = tmp_path / "out"
    run = subprocess.Popen(campaign(path, out, "--workers", "0"))
    wait_for_pieces(out, 3, run)
    run.send_signal(signal.SIGKILL)
    run.wait()
    done = pieces(out)
    assert 3 <= done < 12  # stopped midway
    assert not os.path.exists(out / "results.nc")
    # Resumed with another batch size: the completed runs are kept, the rest computed.
    subprocess.run(campaign(path, out, "--workers", "0", "--batch-size", "3"), check=True, timeout=300)
    runs = sorted(r for p in read_manifest(str(out))["pieces"] for r in p["runs"])
    assert runs == list(range(24))  # each exactly once
    assert_same(xr.load_dataset(out / "results.nc"), ref)
