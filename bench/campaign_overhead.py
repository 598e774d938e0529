"""Scheduling overhead of a campaign: N default-sized runs (scenarios/default.json, 100 s) through
`run_campaign` on a running 2-worker LocalCluster (started first: its start-up is reported
apart), against the same runs in-process on 2 threads: compute_batch (draws, scenario builds, rollout,
summaries: what a task does) and the bare batch_rollout of the pre-built systems. Usage: PYTHONPATH=build/python python3 bench/campaign_overhead.py [RUNS] [BATCH]

--closed-loop: the closed-loop campaign of bench/closed_loop_campaign.json (RUNS of them, default
the file's 10,000) measured the same way, against the bare rollout with the metrics (no histories:
a campaign without retain.every keeps none) on one thread in one process (SAMPLE runs, default 512, scaled to RUNS on two cores; and on two
threads, scaled to RUNS: the floor with both cores busy): what a task
does on one thread (compute_batch), the campaign on a running 2-worker LocalCluster, and the whole
command (`python3 -m backsub campaign FILE --out DIR --workers 2 --report`, cluster, plots and
report included). Wall and CPU seconds (this process, the workers, the command's children) and the
load average before each. Usage: ... campaign_overhead.py --closed-loop [RUNS] [SAMPLE]
[--no-end-to-end]

--bracketed [RUNS]: the whole command between two floors of every run (bracketed() below).
Usage: ... campaign_overhead.py --bracketed [RUNS]"""

import json
import logging
import os
import resource
import subprocess
import sys
import tempfile
import time

from distributed import LocalCluster

from backsub import _core
from backsub._campaign_run import compute_batch, local_cluster, run_campaign, split_runs, worker_document
from backsub.campaign import Campaign


def _cpu_of(processes):
    return sum(sum(p.cpu_times()[:2]) for p in processes)


def _closed_loop_doc():
    """bench/closed_loop_campaign.json, its scenario path made absolute."""
    here = os.path.dirname(os.path.abspath(__file__))
    with open(os.path.join(here, "closed_loop_campaign.json"), encoding="utf-8") as f:
        doc = json.load(f)
    doc["scenario"] = os.path.join(here, doc["scenario"])
    return doc


def _end_to_end(doc):
    """`python3 -m backsub campaign` on `doc` with two workers, the report included: wall and CPU
    seconds (the command and its workers) and the load average before it."""
    with tempfile.TemporaryDirectory() as folder:
        path = os.path.join(folder, "campaign.json")
        with open(path, "w", encoding="utf-8") as f:
            json.dump(doc, f)
        command = [sys.executable, "-m", "backsub", "campaign", path, "--out", os.path.join(folder, "RESULTS"),
                   "--workers", "2", "--report", "--no-progress"]
        load = os.getloadavg()[0]
        r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
        t0 = time.perf_counter()
        subprocess.run(command, check=True, stdout=subprocess.DEVNULL)
        wall = time.perf_counter() - t0
        r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    return {"wall_s": round(wall, 3), "cpu_s": round(r1.ru_utime + r1.ru_stime - r0.ru_utime - r0.ru_stime, 3),
            "load": round(load, 2)}


def closed_loop(args):
    import psutil
    end_to_end = "--no-end-to-end" not in args
    args = [a for a in args if a != "--no-end-to-end"]
    doc = _closed_loop_doc()
    runs = int(args[0]) if args else doc["runs"]
    sample = min(int(args[1]) if len(args) > 1 else 512, runs)
    doc["runs"] = runs
    c = Campaign(doc, "bench")
    out = {"runs": runs, "sample": sample, "batch_size": c.batch_size}

    def timed(name, f):
        load = os.getloadavg()[0]
        t0, c0 = time.perf_counter(), time.process_time()
        r = f()
        out[name] = {"wall_s": round(time.perf_counter() - t0, 3), "cpu_s": round(time.process_time() - c0, 3),
                     "load": round(load, 2)}
        return r

    wdoc = worker_document(c)
    compute_batch(wdoc, [0])  # the worker's campaign built once, as in a worker
    timed("task_1_thread", lambda: compute_batch(wdoc, list(range(sample)), threads=1))
    systems = [c.system(r)[0] for r in range(sample)]
    # The floor: the rollout with the campaign's metrics and nothing kept per output (a task asks
    # for histories only with retain.every); and, beside it, without the metrics (their cost).
    timed("rollout_bare_1_thread", lambda: _core.batch_rollout(systems, threads=1, histories=False))
    timed("rollout_with_metrics_1_thread",
          lambda: _core.batch_rollout(systems, threads=1, histories=False, metrics=c.metric_requests()))
    # Two threads on the two cores: what the machine gives two lanes of work at once (shared
    # caches, memory, and whatever else runs), the fairer floor under load.
    timed("rollout_with_metrics_2_threads",
          lambda: _core.batch_rollout(systems, threads=2, histories=False, metrics=c.metric_requests()))
    del systems
    rollout = out["rollout_with_metrics_1_thread"]
    two = out["rollout_with_metrics_2_threads"]
    out["floor_2_threads_s"] = round(runs / sample * two["wall_s"], 2)
    out["floor_2_threads_cpu_s"] = round(runs / sample * two["cpu_s"], 2)
    # The bare rollout of every run on two cores: the floor the campaign is measured against.
    floor_wall = runs / sample * rollout["wall_s"] / 2
    floor_cpu = runs / sample * rollout["cpu_s"]
    out["floor_2_cores_s"] = round(floor_wall, 2)
    out["task_overhead"] = round(out["task_1_thread"]["wall_s"] / rollout["wall_s"] - 1, 4)
    out["metrics_overhead"] = round(rollout["cpu_s"] / out["rollout_bare_1_thread"]["cpu_s"] - 1, 4)
    cluster = timed("cluster_startup", lambda: local_cluster(2))
    workers = psutil.Process().children(recursive=True)
    w0 = _cpu_of(workers)
    with tempfile.TemporaryDirectory() as folder:
        timed("campaign_2_workers", lambda: run_campaign(c, folder, scheduler=cluster.scheduler_address,
                                                           progress=False))
    out["campaign_2_workers"]["worker_cpu_s"] = round(_cpu_of(workers) - w0, 3)
    cluster.close()
    camp = out["campaign_2_workers"]
    out["campaign_overhead"] = round(camp["wall_s"] / floor_wall - 1, 4)
    out["campaign_cpu_overhead"] = round((camp["cpu_s"] + camp["worker_cpu_s"]) / floor_cpu - 1, 4)
    out["campaign_overhead_vs_2_threads"] = round(camp["wall_s"] / out["floor_2_threads_s"] - 1, 4)
    if end_to_end:
        e = out["end_to_end"] = _end_to_end(doc)
        out["end_to_end_overhead"] = round(e["wall_s"] / floor_wall - 1, 4)
        out["end_to_end_cpu_overhead"] = round(e["cpu_s"] / floor_cpu - 1, 4)
        out["end_to_end_overhead_vs_2_threads"] = round(e["wall_s"] / out["floor_2_threads_s"] - 1, 4)
        out["end_to_end_cpu_overhead_vs_2_threads"] = round(e["cpu_s"] / out["floor_2_threads_cpu_s"] - 1, 4)
    out["load_after"] = [round(x, 2) for x in os.getloadavg()]
    print(json.dumps(out))


def bracketed(args):
    """The whole command between two full floors: every run's bare rollout with the metrics, on
    two threads in this process, in the campaign's batches (what the two workers' rollouts cost
    with both cores busy, nothing else), before and after the command, so that a drift of the
    shared machine's speed shows as a difference between the two floors."""
    doc = _closed_loop_doc()
    if args:
        doc["runs"] = int(args[0])
    c = Campaign(doc, "bench")
    out = {"runs": c.runs, "batch_size": c.batch_size}

    def floor():
        load = os.getloadavg()[0]
        wall = cpu = 0.0
        for runs in split_runs(list(range(c.runs)), c.batch_size, 2):
            systems = [c.system(r)[0] for r in runs]
            t0, c0 = time.perf_counter(), time.process_time()
            _core.batch_rollout(systems, threads=2, histories=False, metrics=c.metric_requests())
            wall += time.perf_counter() - t0
            cpu += time.process_time() - c0
        return {"wall_s": round(wall, 2), "cpu_s": round(cpu, 2), "load": round(load, 2)}

    out["floor_before"] = floor()
    out["end_to_end"] = _end_to_end(doc)
    out["floor_after"] = floor()
    for key in ("wall_s", "cpu_s"):
        mean = (out["floor_before"][key] + out["floor_after"][key]) / 2
        out[f"end_to_end_overhead_{key[:-2]}"] = round(out["end_to_end"][key] / mean - 1, 4)
    out["load_after"] = [round(x, 2) for x in os.getloadavg()]
    print(json.dumps(out))


def main():
    if "--bracketed" in sys.argv[1:]:
        return bracketed([a for a in sys.argv[1:] if a != "--bracketed"])
    if "--closed-loop" in sys.argv[1:]:
        return closed_loop([a for a in sys.argv[1:] if a != "--closed-loop"])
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
