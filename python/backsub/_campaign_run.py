"""Running a campaign: batches of runs through the C++ batch rollout (GIL released), in-process or
on Dask; results append-only, one NetCDF-4 piece per batch plus a manifest (docs/campaign-format.md).
"""

from __future__ import annotations

import errno
import fcntl
import functools
import json
import logging
import os
import re
import sys
import threading

import numpy as np

from . import _core
from ._core import InputError
from .campaign import Campaign, _get, _section, coordinate_paths, flatten, read_json
from ._campaign_metrics import pointing_indices

FORMAT = "backsub-campaign 1"
MANIFEST = "manifest.json"
# The pieces completed since manifest.json was last written, one JSON object a line, appended: a
# piece costs one line whatever the campaign's size (rewriting the whole manifest after each piece
# wrote O(pieces x runs) bytes: about 23 GB and 16 minutes of CPU at a million runs). Folded into
# manifest.json when a campaign starts and when it completes.
JOURNAL = "manifest.log"


@functools.lru_cache(maxsize=4)
def _worker_campaign(worker_doc_text):
    # A worker rebuilds the campaign once per process from the self-contained document.
    return Campaign(json.loads(worker_doc_text), "<campaign>")


def compute_batch(worker_doc_text, runs, threads=1):
    """The summaries of `runs` (a list of run indices): a dict of NumPy arrays. One thread: a
    Dask worker process is one core."""
    c = _worker_campaign(worker_doc_text)
    systems, drawn = zip(*(c.system(r) for r in runs))
    try:
        out = _core.batch_rollout(list(systems), threads=threads, metrics=c.metric_requests(), **c.batch_outputs())
    except InputError as e:  # "instances[i]...": the i-th of this batch, named as the run it is
        m = re.match(r"instances\[(\d+)\](.*)", str(e), re.S)
        if m is None or int(m.group(1)) >= len(runs):
            raise
        raise InputError(f"runs[{runs[int(m.group(1))]}]{m.group(2)}") from None
    return summarize(c, list(runs), drawn, out, systems)


_CONTROL = '\n  "control": '  # how System.to_json() opens its top-level control section
_DECODER = json.JSONDecoder()


def _control_section(text):
    """{"control": ...} of a System.to_json() text: only that section parsed (the whole document
    of the default spacecraft took 0.08 ms a run to parse, its control section 0.003 ms)."""
    i = text.find(_CONTROL)
    if i < 0:
        return json.loads(text)
    return {"control": _DECODER.raw_decode(text, i + len(_CONTROL))[0]}


def _control_values(systems, names):
    """(runs, len(names)): each controller entry as the run's System carries it (its scenario
    JSON): the controller is not in the batch model's parameter rows."""
    docs = [_control_section(s.to_json()) for s in systems]
    values = np.empty((len(systems), len(names)))
    for i, doc in enumerate(docs):
        for k, n in enumerate(names):
            try:
                values[i, k] = float(_get(doc, n, "dispersions"))
            except (InputError, TypeError, ValueError):
                raise InputError(f"dispersions: '{n}' is not in the run's controller") from None
    return values


def summarize(c, runs, drawn, out, systems):
    names = [n for p, v in drawn[0].items() for n, _ in flatten(p, v)]
    # The #1164 lesson: every dispersed value is read back from the batch model (the controller's
    # from the System that ran) and compared.
    model_names = out["parameter_names"] + out["state_names"]
    model_values = np.concatenate([out["parameters"], out["initial_states"]], axis=1)
    column = {n: k for k, n in enumerate(model_names)}
    control = [n for n in names if _section(n, "dispersions") == "control"]
    for n in names:
        if n not in column and n not in control:
            raise InputError(f"dispersions: '{n}' is not a model parameter or initial state")
    applied = np.empty((len(runs), len(names)))
    model = [k for k, n in enumerate(names) if n not in control]
    applied[:, model] = model_values[:, [column[names[k]] for k in model]]
    if control:
        applied[:, [names.index(n) for n in control]] = _control_values(systems, control)
    # The drawn values in the order of `names` (flatten's: each value's entries in C order).
    want = np.array([np.concatenate([np.asarray(x, float).ravel() for x in values.values()] or [[]])
                     for values in drawn]).reshape(applied.shape)
    for i in np.flatnonzero((applied != want).any(axis=1))[:1]:
        for n, a, w in zip(names, applied[i], want[i]):
            if a != w:
                raise RuntimeError(f"runs[{runs[i]}]: {n}: drawn {float(w)!r} but the model has {a!r}")
    coord_names = coordinate_paths(out["state_names"])
    coords = [out["state_names"].index(n) for n in coord_names]
    # Over the outputs, by the rollout (C++), without their histories; NaN for a failed run, whose
    # summaries are unknown, not the maxima of the outputs before it failed.
    result = {
        "run": np.asarray(runs, np.int64),
        "parameter": np.asarray(names, object),
        "state": np.asarray(out["state_names"], object),
        "coordinate": np.asarray([out["state_names"][k] for k in coords], object),
        "parameters": applied,
        "final_state": out["final_states"],
        "max_abs_coordinate": out["peak_abs_states"][:, coords],
        "energy_drift": out["energy_drift"],
        "momentum_drift": out["momentum_drift"],
        "failed_step": out["failed_step"],
    }
    if c.retain_every:
        result["time"] = np.asarray(out["t"])[::c.retain_every]
        result["states"] = out["states"][:, ::c.retain_every, :]
    if c.metrics:
        # Passed through from the rollout (every step, C++), which gives a failed run NaN.
        result["metrics"] = out["metrics"]
        result["metric_names"] = list(c.metrics)  # the worker's order (its document is sorted)
        keep = pointing_indices(len(out["t"]))
        result["pointing_time"] = np.asarray(out["t"])[keep]
        result["pointing_error"] = out["pointing_error"][:, keep]
    return result


def to_dataset(piece, attrs, metrics=None):
    import xarray as xr
    metrics = metrics or {}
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
        ds["states"] = (("run", "time", "state"), piece["states"])
        ds = ds.assign_coords(time=("time", piece["time"]))  # an index: ds.sel(time=5.0)
    for k, name in enumerate(piece.get("metric_names", ())):
        ds[name] = (("run",), piece["metrics"][:, k], metrics[name].attrs())
    if metrics:
        ds["pointing_error"] = (("run", "pointing_time"), piece["pointing_error"], {"units": "deg"})
        ds = ds.assign_coords(pointing_time=("pointing_time", piece["pointing_time"], {"units": "s"}))
    return ds


class DiskFullError(OSError):
    """No space left where a result file is written: one line for the user, what was written
    before it stays (resumable)."""


# What a NetCDF-4 file takes beyond its data (HDF5's own structures: about 18 KiB for a piece).
_FILE_OVERHEAD = 64 << 10


def _free_bytes(folder):
    st = os.statvfs(folder)
    return st.f_bavail * st.f_frsize


def _disk_full(path):
    return DiskFullError(errno.ENOSPC, f"no space left on device writing {path}")


def _write_atomic(path, write, size=0):
    """write(tmp) then rename onto `path`. `size` (the data's bytes) is checked against the free
    space first: HDF5 is not trusted to fail cleanly when the disk fills mid-file."""
    folder = os.path.dirname(os.path.abspath(path))
    if size and _free_bytes(folder) < 2 * size + _FILE_OVERHEAD:
        raise _disk_full(path)
    tmp = f"{path}.tmp{os.getpid()}"
    try:
        write(tmp)
        os.replace(tmp, path)
    except Exception as e:
        if isinstance(e, OSError) and e.errno == errno.ENOSPC or _free_bytes(folder) < _FILE_OVERHEAD:
            raise _disk_full(path) from None
        raise
    finally:
        if os.path.exists(tmp):
            os.remove(tmp)


_PIECE = re.compile(r"pieces/runs_\d{7,}_\d+\.nc")


class Store:
    """RESULTS/pieces/*.nc, one per batch, and RESULTS/manifest.json with RESULTS/manifest.log
    listing the complete ones. Holds an exclusive lock on RESULTS/.lock while open, so that two
    campaigns never share a folder."""

    def __init__(self, root, campaign):
        self.root, self.c = root, campaign
        os.makedirs(os.path.join(root, "pieces"), exist_ok=True)
        self._lock = open(os.path.join(root, ".lock"), "a")
        try:
            fcntl.flock(self._lock, fcntl.LOCK_EX | fcntl.LOCK_NB)
        except BlockingIOError:
            self._lock.close()
            raise InputError(f"--out: {root} is in use by another campaign (wait for it, or choose "
                             "another directory)") from None
        try:
            self._open()
        except BaseException:
            # Not left to the garbage collector: a traceback kept (pytest's, an interactive
            # session's last one) holds this Store, and the folder stayed "in use" for the next.
            self._lock.close()
            raise

    def _open(self):
        root, campaign = self.root, self.c
        self._sweep()
        self.written = {}  # the pieces this Store wrote, by file name: open_results need not read them back
        path = os.path.join(root, MANIFEST)
        self.manifest = {"format": FORMAT, "campaign": campaign.digest, "runs": campaign.runs, "pieces": []}
        if os.path.exists(path):
            old = read_manifest(root)
            if old["campaign"] != campaign.digest:
                raise InputError(f"--out: {root} holds the results of another campaign "
                                 "(remove it or choose another directory)")
            self.manifest = old
            self._drop_unreadable()
        self.fold()

    def _sweep(self):
        # Temporaries of a campaign that was killed; nothing else writes here while we hold the lock.
        for folder in (self.root, os.path.join(self.root, "pieces")):
            for name in os.listdir(folder):
                if re.search(r"\.tmp\d+$", name):
                    os.remove(os.path.join(folder, name))

    def _drop_unreadable(self):
        """Pieces listed but missing or damaged are computed again, with a notice."""
        import xarray as xr
        keep = []
        for p in self.manifest["pieces"]:
            try:
                with xr.open_dataset(os.path.join(self.root, p["file"]), engine="netcdf4") as ds:
                    ok = [int(r) for r in ds.run.values] == p["runs"]
            except (OSError, ValueError, KeyError, RuntimeError):
                ok = False
            if ok:
                keep.append(p)
            else:
                print(f"backsub: {p['file']} is missing or damaged: its {len(p['runs'])} runs will be "
                      "computed again", file=sys.stderr)
        self.manifest["pieces"] = keep

    def close(self):
        self._lock.close()

    def done(self):
        return {r for p in self.manifest["pieces"] for r in p["runs"]}

    def add(self, piece):
        runs = [int(r) for r in piece["run"]]
        name = f"pieces/runs_{runs[0]:07d}_{len(runs)}.nc"
        ds = to_dataset(piece, {"format": FORMAT, "campaign": self.c.digest}, self.c.metrics)
        _write_atomic(os.path.join(self.root, name), lambda tmp: ds.to_netcdf(tmp, engine="netcdf4"),
                      size=ds.nbytes)
        self.written[name] = ds
        entry = {"file": name, "runs": runs}
        self._append(json.dumps(entry, separators=(",", ":")) + "\n")
        self.manifest["pieces"].append(entry)

    def _append(self, line):
        """One line onto the journal in one write: a campaign killed or out of space mid-line
        leaves a last line without its newline, which read_manifest ignores (that piece is
        computed again)."""
        data = line.encode()
        path = os.path.join(self.root, JOURNAL)
        if _free_bytes(self.root) < len(data) + _FILE_OVERHEAD:
            raise _disk_full(path)
        try:
            fd = os.open(path, os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o644)
            try:
                written = os.write(fd, data)
            finally:
                os.close(fd)
        except OSError as e:
            if e.errno == errno.ENOSPC:
                raise _disk_full(path) from None
            raise
        if written != len(data):
            raise _disk_full(path)

    def fold(self):
        """manifest.json rewritten with every piece (temporary + rename), then the journal
        removed: a kill between the two leaves pieces listed twice, which read_manifest merges."""
        _write_atomic(os.path.join(self.root, MANIFEST), self._write_manifest, size=4096)
        try:
            os.remove(os.path.join(self.root, JOURNAL))
        except FileNotFoundError:
            pass

    def _write_manifest(self, path):
        with open(path, "w", encoding="utf-8") as f:
            json.dump(self.manifest, f, separators=(",", ":"))


def _piece_violation(p):
    """(the member at fault or None for the whole entry, why) when `p` is not a manifest's piece
    entry, else None."""
    if not isinstance(p, dict) or not isinstance(p.get("file"), str) or \
       not isinstance(p.get("runs"), list) or \
       not all(isinstance(r, int) and not isinstance(r, bool) for r in p["runs"]):
        return None, "must be an object with a file name and a list of run indices"
    if not _PIECE.fullmatch(p["file"]):
        return "file", f"'{p['file']}' is not a piece of this folder (pieces/runs_*.nc)"
    return None


def read_manifest(root):
    """RESULTS/manifest.json with the pieces RESULTS/manifest.log adds, checked: InputError naming
    the file (and the journal's line) for anything malformed, or for a piece that is not a file of
    RESULTS/pieces. A piece listed twice (a kill while the journal was folded) counts once."""
    path = os.path.join(root, MANIFEST)
    m = read_json(path)
    bad = None
    if not isinstance(m, dict) or m.get("format") != FORMAT:
        bad = f"not a {FORMAT!r} manifest"
    elif not isinstance(m.get("campaign"), str) or not isinstance(m.get("pieces"), list):
        bad = "campaign must be a string and pieces an array"
    else:
        for k, p in enumerate(m["pieces"]):
            violation = _piece_violation(p)
            if violation:
                member, why = violation
                bad = f"pieces[{k}]{'.' + member if member else ''}: {why}"
                break
    if bad:
        raise InputError(f"{path}: {bad}")
    listed = {p["file"] for p in m["pieces"]}
    for p in _journal(root):
        if p["file"] not in listed:
            m["pieces"].append(p)
            listed.add(p["file"])
    return m


def _journal(root):
    """The journal's entries; a last line without its newline (a write cut short) is left out."""
    path = os.path.join(root, JOURNAL)
    try:
        with open(path, "rb") as f:
            data = f.read()
    except FileNotFoundError:
        return []
    lines = data.split(b"\n")[:-1]  # the text after the last newline is incomplete, or empty
    out = []
    for k, line in enumerate(lines, 1):
        try:
            p = json.loads(line)
        except (ValueError, UnicodeDecodeError):
            p = None
        violation = _piece_violation(p)
        if violation:
            member, why = violation
            raise InputError(f"{path}: line {k}: {member + ': ' if member else ''}{why}")
        out.append(p)
    return out


def open_results(root, written=None):
    """Every complete piece of RESULTS as one xarray Dataset along `run`, sorted by run. `written`
    (file name: Dataset, Store.written) holds pieces already in memory, used as they are instead of
    read back (the same values, types and attributes: test_results_from_memory_equal_those_read_back)."""
    import xarray as xr
    manifest = read_manifest(root)
    written = written or {}
    parts = [written[p["file"]] if p["file"] in written else
             xr.load_dataset(os.path.join(root, p["file"]), engine="netcdf4") for p in manifest["pieces"]]
    return xr.concat(parts, dim="run").sortby("run")


def with_requirements(ds, c):
    """The results with each metric's requirement (from the campaign, not from the pieces: a
    requirement is outside the digest, so it may have changed since a piece was written)."""
    for m in c.metrics.values():
        if m.name in ds:
            ds[m.name].attrs["requirement"] = m.requirement.text if m.requirement else "none"
    return ds


def worker_document(c):
    """The campaign with the base scenario inline, so that a remote worker needs no file."""
    doc = dict(c.doc)
    doc["scenario"] = json.loads(c.base_json)
    doc.pop("overrides", None)
    return json.dumps(doc, sort_keys=True)


# What the campaign's own LocalCluster leaves out of Dask's defaults: the periodic callbacks of the
# scheduler and the nannies (in this process) and of the workers that serve a dashboard or catch a
# blocked event loop (every 20 ms tick, 100 ms memory poll, 500 ms system monitor, 10 ms profile
# samples): about a tenth of a core on two workers, taken from the runs (docs/benchmarks.md).
_QUIET_CLUSTER = {"distributed.admin.tick.interval": "1s", "distributed.admin.system-monitor.interval": "10s",
                  "distributed.worker.memory.monitor-interval": "1s", "distributed.worker.profile.enabled": False,
                  "distributed.scheduler.work-stealing-interval": "1s"}


def _cluster_config():
    """_QUIET_CLUSTER, and the nannies' environment for their workers without the
    MALLOC_TRIM_THRESHOLD_ that Dask sets there: with it glibc gives back to the system every
    block over 64 KiB that is freed at the top of the heap and never raises its mmap threshold, so
    each of NumPy's reductions over a run's history (its buffers) cost a page-faulting allocation:
    a 64-run batch's summaries took 3 times as long, their largest part 20 times (docs/benchmarks.md)."""
    import dask
    env = dask.config.get("distributed.nanny.pre-spawn-environ", default={}) or {}
    env = {k: v for k, v in env.items() if k != "MALLOC_TRIM_THRESHOLD_"}
    return {**_QUIET_CLUSTER, "distributed.nanny.pre-spawn-environ": env}


def local_cluster(workers):
    """A LocalCluster of `workers` processes, one thread each, every socket on 127.0.0.1: Dask
    2022.12 binds the scheduler's HTTP server (even with the dashboard off) and each worker's to
    every interface unless given an address. Its monitoring callbacks are slowed and its workers
    keep glibc's own trimming (_cluster_config); a scheduler the user gives keeps its own settings."""
    import dask
    from distributed import LocalCluster
    with dask.config.set(_cluster_config()):  # read when the scheduler, nannies and workers start
        return LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, host="127.0.0.1",
                            dashboard_address=None,
                            scheduler_kwargs={"dashboard": False, "dashboard_address": "127.0.0.1:0"},
                            worker_dashboard_address="127.0.0.1:0", silence_logs=logging.ERROR)


class _ClusterStart:
    """local_cluster(workers) started on a thread: its processes start (imports, handshakes) while
    this one checks every run's scenario (Campaign.check_runs), instead of one after the other."""

    def __init__(self, workers):
        self.cluster, self._error = None, None
        self._thread = threading.Thread(target=self._start, args=(workers,), name="backsub cluster start",
                                        daemon=True)
        self._thread.start()

    def _start(self, workers):
        try:
            self.cluster = local_cluster(workers)
        except BaseException as e:  # raised where the cluster is wanted
            self._error = e

    def get(self):
        self._thread.join()
        if self._error is not None:
            raise self._error
        return self.cluster

    def close_soon(self):
        """Starts closing the cluster on a thread (its workers' shutdown is mostly waiting: 0.23 s
        of the end), so that the results are combined and written meanwhile; close() waits for it."""
        self._thread.join()
        self._thread = threading.Thread(target=self._close_cluster, name="backsub cluster close", daemon=True)
        self._thread.start()

    def close(self):
        self._thread.join()
        self._close_cluster()

    def _close_cluster(self):
        if self.cluster is not None:
            cluster, self.cluster = self.cluster, None
            cluster.close()


def _complete(out, c):
    """Whether `out` already holds every run of `c` (then no cluster is started ahead)."""
    try:
        m = read_manifest(out)
    except (InputError, OSError):
        return False
    return m["campaign"] == c.digest and len({r for p in m["pieces"] for r in p["runs"]}) == c.runs


def run_campaign(c, out, scheduler=None, workers=None, batch_size=None, progress=True, meanwhile=None):
    """Computes every run not yet in `out`; returns the combined results Dataset. `meanwhile`, a
    function, runs on a thread of its own once the runs are submitted (the command's imports of
    what it does after them)."""
    start = None
    if c.checks_runs() and scheduler is None and workers != 0 and not _complete(out, c):
        start = _ClusterStart(workers or os.cpu_count() or 1)
    try:
        c.check_runs()
        store = Store(out, c)
        try:
            return _run(c, store, out, scheduler, workers, batch_size, progress, start, meanwhile)
        finally:
            store.close()
    finally:
        if start is not None:
            start.close()


def split_runs(todo, size, slots=1, grain=_core.BATCH_LANES_MAX):
    """`todo` in consecutive batches of at most `size` runs, as even as they can be, their number
    a multiple of `slots` (the cluster's worker threads) where there are runs enough, so that the
    last tasks end together (10,000 runs in batches of 256 were 39 full batches and one of 16 on
    two workers: one worker computed a whole batch alone). Every batch but the last is a multiple
    of `grain` runs (the widest lane group) when `size` allows: no lane group is padded."""
    if not todo:
        return []
    g = grain if size >= grain else 1
    grains, most = -(-len(todo) // g), size // g  # the runs in groups of g; groups per batch at most
    slots = max(1, slots)
    needed = -(-grains // most)
    n = min(grains, -(-needed // slots) * slots)
    q, extra = divmod(grains, n)  # the first `extra` batches take one group more
    ends = [min(len(todo), e * g) for e in np.cumsum([q + (k < extra) for k in range(n)]).tolist()]
    return [todo[a:e] for a, e in zip([0] + ends[:-1], ends)]


def _run(c, store, out, scheduler, workers, batch_size, progress, start=None, meanwhile=None):
    from tqdm import tqdm
    done = store.done()
    todo = [r for r in range(c.runs) if r not in done]
    b = batch_size or c.batch_size
    _core.check_batch_memory(c.base, b, **c.batch_outputs())
    doc = worker_document(c)
    bar = tqdm(total=c.runs, initial=len(done), unit="run", file=sys.stderr, disable=not progress,
               smoothing=0.1)
    if todo and workers == 0 and scheduler is None:
        for runs in split_runs(todo, b):  # in-process, no Dask: the reference the distributed runs must equal
            store.add(compute_batch(doc, runs))
            bar.update(len(runs))
    elif todo:
        from distributed import Client, as_completed
        cluster = None
        if start is not None:
            client_of = start.get()  # closed by run_campaign
        elif scheduler is None:
            cluster = client_of = local_cluster(workers or os.cpu_count() or 1)
        client = Client(scheduler or client_of)
        try:
            slots = sum(w["nthreads"] for w in client.scheduler_info()["workers"].values())
            futures = [client.submit(compute_batch, doc, runs, pure=False) for runs in split_runs(todo, b, slots)]
            if meanwhile is not None:
                threading.Thread(target=meanwhile, name="backsub meanwhile", daemon=True).start()
            for future in as_completed(futures):
                piece = future.result()
                store.add(piece)
                bar.update(len(piece["run"]))
                future.release()
        finally:
            client.close()
            if cluster is not None:
                cluster.close()
            if start is not None:
                start.close_soon()
    bar.close()
    store.fold()
    results = with_requirements(open_results(out, store.written), c)
    # An empty name coordinate (a hub without effectors has no coordinate) comes back from the
    # pieces as an empty object array, which netCDF4 refuses to write: give it a string type.
    results = results.assign_coords({k: np.asarray(results[k].values, str) for k in
                                     ("parameter", "state", "coordinate") if results.sizes.get(k) == 0})
    _write_atomic(os.path.join(out, "results.nc"), lambda tmp: results.to_netcdf(tmp, engine="netcdf4"),
                  size=results.nbytes)
    return results
