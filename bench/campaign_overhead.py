"""Scheduling overhead of a campaign: N default-sized runs (scenarios/default.json, 100 s) through
`run_campaign` on a running 2-worker LocalCluster (started first: its start-up is reported
apart), against the same runs in-process on 2 threads: compute_batch (draws, scenario builds, rollout,
summaries: what a task does) and the bare batch_rollout of the pre-built systems. Usage: PYTHONPATH=build/python python3 bench/campaign_overhead.py [RUNS] [BATCH]"""

import json
import logging
import os
import sys
import tempfile
import time

from distributed import LocalCluster

from backsub import _core
from backsub._campaign_run import compute_batch, run_campaign, worker_document
from backsub.campaign import Campaign


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    runs = int(sys.argv[1]) if len(sys.argv) > 1 else 512
    batch = int(sys.argv[2]) if len(sys.argv) > 2 else 64
    doc = {"scenario": os.path.join(here, "..", "scenarios", "default.json"), "runs": runs, "seed": 1,
           "batch_size": batch,
           "dispersions": [{"path": "hub.mass", "distribution": "normal", "sigma": 0.01, "relative": True},
                           {"path": "hinged_rigid_bodies[*].k", "distribution": "normal", "sigma": 0.05, "relative": True},
                           {"path": "hub.sigma_BN", "distribution": "rotation", "angle": 0.1}]}
    c = Campaign(doc, "bench")
    t0 = time.perf_counter()
    compute_batch(worker_document(c), list(range(runs)), threads=2)
    inproc = time.perf_counter() - t0
    systems = [c.system(r)[0] for r in range(runs)]
    t0 = time.perf_counter()
    _core.batch_rollout(systems, threads=2)
    rollout = time.perf_counter() - t0
    t0 = time.perf_counter()
    cluster = LocalCluster(n_workers=2, threads_per_worker=1, host="127.0.0.1", dashboard_address=None,
                           silence_logs=logging.ERROR)
    startup = time.perf_counter() - t0
    with tempfile.TemporaryDirectory() as out:
        t0 = time.perf_counter()
        run_campaign(c, out, scheduler=cluster.scheduler_address, batch_size=batch, progress=False)
        dask = time.perf_counter() - t0
    cluster.close()
    print(json.dumps({"runs": runs, "batch_size": batch, "in_process_s": round(inproc, 3),
                      "rollout_only_s": round(rollout, 3),
                      "campaign_s": round(dask, 3), "overhead": round(dask / inproc - 1, 4),
                      "overhead_vs_rollout_only": round(dask / rollout - 1, 4),
                      "cluster_startup_s": round(startup, 3), "load": os.getloadavg()}))


if __name__ == "__main__":  # the workers are spawned: they import this file
    main()
