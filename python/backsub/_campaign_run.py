"""Running a campaign: batches of runs through the C++ batch rollout (GIL released), in-process or
on Dask; results append-only, one NetCDF-4 piece per batch plus a manifest (docs/campaign-format.md).
"""

from __future__ import annotations

import functools
import json
import logging
import os
import sys

import numpy as np

from . import _core
from ._core import InputError
from .campaign import Campaign, flatten

FORMAT = "backsub-campaign 1"
MANIFEST = "manifest.json"


@functools.lru_cache(maxsize=4)
def _worker_campaign(worker_doc_text):
    # A worker rebuilds the campaign once per process from the self-contained document.
    return Campaign(json.loads(worker_doc_text), "<campaign>")


def compute_batch(worker_doc_text, runs, threads=1):
    """The summaries of `runs` (a list of run indices): a dict of NumPy arrays. One thread: a
    Dask worker process is one core."""
    c = _worker_campaign(worker_doc_text)
    systems, drawn = zip(*(c.system(r) for r in runs))
    out = _core.batch_rollout(list(systems), threads=threads, histories=True)
    return summarize(c, list(runs), drawn, out)


def summarize(c, runs, drawn, out):
    names = [n for p, v in drawn[0].items() for n, _ in flatten(p, v)]
    # The #1164 lesson: every dispersed value is read back from the batch model and compared.
    model_names = out["parameter_names"] + out["state_names"]
    model_values = np.concatenate([out["parameters"], out["initial_states"]], axis=1)
    column = {n: k for k, n in enumerate(model_names)}
    for n in names:
        if n not in column:
            raise InputError(f"dispersions: '{n}' is not a model parameter or initial state")
    applied = model_values[:, [column[n] for n in names]]
    for i, (run, values) in enumerate(zip(runs, drawn)):
        want = [v for p, x in values.items() for _, v in flatten(p, x)]
        for n, a, w in zip(names, applied[i], want):
            if a != w:
                raise RuntimeError(f"runs[{run}]: {n}: drawn {w!r} but the model has {a!r}")
    states, diags = out["states"], out["diagnostics"]
    coords = [k for k, n in enumerate(out["state_names"]) if not n.startswith("hub.") and not n.endswith("_dot")]
    dn = _core.diagnostic_names()
    energy = diags[:, :, dn.index("total_energy")]
    h = diags[:, :, [dn.index(f"H_N_{j}") for j in range(3)]]
    with np.errstate(invalid="ignore"):
        result = {
            "run": np.asarray(runs, np.int64),
            "parameter": np.asarray(names, object),
            "state": np.asarray(out["state_names"], object),
            "coordinate": np.asarray([out["state_names"][k] for k in coords], object),
            "parameters": applied,
            "final_state": out["final_states"],
            "max_abs_coordinate": np.nanmax(np.abs(states[:, :, coords]), axis=1) if coords else
                                  np.zeros((len(runs), 0)),
            "energy_drift": np.nanmax(np.abs(energy - energy[:, :1]), axis=1),
            "momentum_drift": np.nanmax(np.linalg.norm(h - h[:, :1, :], axis=2), axis=1),
            "failed_step": out["failed_step"],
        }
    if c.retain_every:
        result["time"] = np.asarray(out["t"])[::c.retain_every]
        result["states"] = states[:, ::c.retain_every, :]
    return result


def to_dataset(piece, attrs):
    import xarray as xr
    ds = xr.Dataset(
        {"parameters": (("run", "parameter"), piece["parameters"]),
         "final_state": (("run", "state"), piece["final_state"]),
         "max_abs_coordinate": (("run", "coordinate"), piece["max_abs_coordinate"]),
         "energy_drift": (("run",), piece["energy_drift"], {"units": "J"}),
         "momentum_drift": (("run",), piece["momentum_drift"], {"units": "kg m2 s-1"}),
         "failed_step": (("run",), piece["failed_step"]),
         "status": (("run",), np.where(piece["failed_step"] > 0, "failed", "ok").astype(object))},
        coords={"run": piece["run"], "parameter": piece["parameter"].astype(str),
                "state": piece["state"].astype(str), "coordinate": piece["coordinate"].astype(str)},
        attrs=attrs)
    if "states" in piece:
        ds["states"] = (("run", "output", "state"), piece["states"])
        ds = ds.assign_coords(time=("output", piece["time"]))
    return ds


def _write_atomic(path, write):
    tmp = f"{path}.tmp{os.getpid()}"
    try:
        write(tmp)
        os.replace(tmp, path)
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


class Store:
    """RESULTS/pieces/*.nc, one per batch, and RESULTS/manifest.json listing the complete ones."""

    def __init__(self, root, campaign):
        self.root, self.c = root, campaign
        os.makedirs(os.path.join(root, "pieces"), exist_ok=True)
        path = os.path.join(root, MANIFEST)
        self.manifest = {"format": FORMAT, "campaign": campaign.digest, "runs": campaign.runs, "pieces": []}
        if os.path.exists(path):
            with open(path, encoding="utf-8") as f:
                old = json.load(f)
            if old.get("campaign") != campaign.digest:
                raise InputError(f"--out: {root} holds the results of another campaign "
                                 "(remove it or choose another directory)")
            self.manifest = old

    def done(self):
        return {r for p in self.manifest["pieces"] for r in p["runs"]}

    def add(self, piece):
        runs = [int(r) for r in piece["run"]]
        name = f"pieces/runs_{runs[0]:07d}_{len(runs)}.nc"
        ds = to_dataset(piece, {"format": FORMAT, "campaign": self.c.digest})
        _write_atomic(os.path.join(self.root, name), lambda tmp: ds.to_netcdf(tmp, engine="netcdf4"))
        self.manifest["pieces"].append({"file": name, "runs": runs})
        _write_atomic(os.path.join(self.root, MANIFEST), self._write_manifest)

    def _write_manifest(self, path):
        with open(path, "w", encoding="utf-8") as f:
            json.dump(self.manifest, f, indent=1)


def open_results(root):
    """Every complete piece of RESULTS as one xarray Dataset along `run`, sorted by run."""
    import xarray as xr
    with open(os.path.join(root, MANIFEST), encoding="utf-8") as f:
        manifest = json.load(f)
    parts = [xr.load_dataset(os.path.join(root, p["file"]), engine="netcdf4") for p in manifest["pieces"]]
    return xr.concat(parts, dim="run").sortby("run")


def worker_document(c):
    """The campaign with the base scenario inline, so that a remote worker needs no file."""
    doc = dict(c.doc)
    doc["scenario"] = json.loads(c.base_json)
    doc.pop("overrides", None)
    return json.dumps(doc, sort_keys=True)


def run_campaign(c, out, scheduler=None, workers=None, batch_size=None, progress=True):
    """Computes every run not yet in `out`; returns the combined results Dataset."""
    from tqdm import tqdm
    store = Store(out, c)
    done = store.done()
    todo = [r for r in range(c.runs) if r not in done]
    b = batch_size or c.batch_size
    batches = [todo[i:i + b] for i in range(0, len(todo), b)]
    doc = worker_document(c)
    bar = tqdm(total=c.runs, initial=len(done), unit="run", file=sys.stderr, disable=not progress,
               smoothing=0.1)
    if batches and workers == 0 and scheduler is None:
        for runs in batches:  # in-process, no Dask: the reference the distributed runs must equal
            store.add(compute_batch(doc, runs))
            bar.update(len(runs))
    elif batches:
        from distributed import Client, LocalCluster, as_completed
        cluster = None
        if scheduler is None:
            cluster = LocalCluster(n_workers=workers or os.cpu_count() or 1, threads_per_worker=1,
                                   processes=True, host="127.0.0.1", dashboard_address=None,
                                   silence_logs=logging.ERROR)
        client = Client(scheduler or cluster)
        try:
            futures = [client.submit(compute_batch, doc, runs, pure=False) for runs in batches]
            for future in as_completed(futures):
                piece = future.result()
                store.add(piece)
                bar.update(len(piece["run"]))
                future.release()
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
    bar.close()
    results = open_results(out)
    _write_atomic(os.path.join(out, "results.nc"), lambda tmp: results.to_netcdf(tmp, engine="netcdf4"))
    return results
