"""Monte Carlo campaign files (docs/campaign-format.md): the base scenario, the dispersions and the
draw of one run's values, which depends only on (seed, run index).

    c = load_campaign("campaign.json")
    values = c.draw(17)           # {"hub.mass": 761.2, "hinged_rigid_bodies[3].dcm_HB": [[...]], ...}
    system = c.system(17)         # the validated dispersed scenario (InputError names run and field)
"""

from __future__ import annotations

import hashlib
import json
import os

import numpy as np

from . import _core
from ._core import InputError
from ._campaign_metrics import pointing_indices, parse_metrics

DISTRIBUTIONS = ("normal", "uniform", "inertia", "rotation")
_KEYS = {"scenario", "runs", "seed", "dispersions", "overrides", "on_invalid", "batch_size",
         "retain", "plots", "allow_failures", "metrics"}
# Members that change how results are shown or judged, not what is computed: outside the digest
# that identifies a results folder, so that fixing a plot name keeps every run.
_PRESENTATION = ("plots", "allow_failures")
_MAX_REDRAWS = 100
# Runs per task without a batch_size: 64, or for a campaign of more than 32 batches of 64 a 32nd
# of its runs, up to 256 (docs/campaign-format.md): each task costs the command a piece to write
# and read back and the manifest, about 50 ms of CPU whatever its size (docs/benchmarks.md).
DEFAULT_BATCH, MAX_DEFAULT_BATCH, DEFAULT_TASKS = 64, 256, 32
# A run index is an int64 in the results; far beyond any campaign that can finish.
MAX_RUNS = 10**9


# The path language (parsing, [*], entry names) is the library's (backsub/paths.h), through _core.
def _get(doc, path, where):
    """The value at a concrete field path of a scenario document (a dict)."""
    node = doc
    for key in _core.path_steps(path, where):
        try:
            if isinstance(key, int) != isinstance(node, list):
                raise TypeError
            node = node[key]
        except (KeyError, IndexError, TypeError):
            raise InputError(f"{where}: '{path}': no such field in the scenario") from None
    return node


def _section(path, where):
    """The scenario section a field path (with [*] or not) starts with: "hub", "control", ..."""
    return _core.path_steps(path, where, every_index=True)[0]


def _axis_angle(axis, angle):
    """Rotation matrix of `angle` about unit `axis` (Rodrigues)."""
    k = np.array([[0, -axis[2], axis[1]], [axis[2], 0, -axis[0]], [-axis[1], axis[0], 0]])
    return np.eye(3) + np.sin(angle) * k + (1 - np.cos(angle)) * k @ k


def mrp_to_dcm(s):
    """[BN] of the MRP sigma_BN (docs/conventions.md)."""
    s = np.asarray(s, float)
    k = np.array([[0, -s[2], s[1]], [s[2], 0, -s[0]], [-s[1], s[0], 0]])
    s2 = s @ s
    return np.eye(3) + (8 * k @ k - 4 * (1 - s2) * k) / (1 + s2) ** 2


def dcm_to_mrp(c):
    """The MRP (|sigma| <= 1) of a DCM, through its quaternion (Shepperd's method)."""
    tr = np.trace(c)
    q2 = np.array([1 + tr, 1 + 2 * c[0, 0] - tr, 1 + 2 * c[1, 1] - tr, 1 + 2 * c[2, 2] - tr]) / 4
    i = int(np.argmax(q2))
    q = np.empty(4)
    q[i] = np.sqrt(q2[i])
    off = {0: (c[1, 2] - c[2, 1], c[2, 0] - c[0, 2], c[0, 1] - c[1, 0]),
           1: (c[1, 2] - c[2, 1], c[0, 1] + c[1, 0], c[2, 0] + c[0, 2]),
           2: (c[2, 0] - c[0, 2], c[0, 1] + c[1, 0], c[1, 2] + c[2, 1]),
           3: (c[0, 1] - c[1, 0], c[2, 0] + c[0, 2], c[1, 2] + c[2, 1])}[i]
    others = [j for j in range(4) if j != i]
    for j, v in zip(others, off):
        q[j] = v / (4 * q[i])
    if q[0] < 0:
        q = -q  # the short rotation: |sigma| <= 1
    return q[1:] / (1 + q[0])


class Dispersion:
    """One entry of `dispersions`, expanded to concrete paths (no [*])."""

    def __init__(self, spec, k, nominal_json, nominal):
        self.where = f"dispersions[{k}]"
        if not isinstance(spec, dict) or "path" not in spec or "distribution" not in spec:
            raise InputError(f"{self.where}: must be an object with path and distribution")
        self.path, self.dist = spec["path"], spec["distribution"]
        if not isinstance(self.path, str):
            raise InputError(f"{self.where}.path: must be a string")
        where = f"{self.where} ({self.path})"
        if _section(self.path, f"{where}.path") == "simulation":
            raise InputError(f"{where}.path: the simulation settings are the batch's, not a run's "
                             "(set them with overrides)")
        if self.dist not in DISTRIBUTIONS:
            raise InputError(f"{where}.distribution: must be one of {', '.join(DISTRIBUTIONS)}, "
                             f"is {self.dist!r}")
        allowed = {"normal": {"sigma", "relative"}, "uniform": {"half_width", "relative"},
                   "inertia": {"sigma", "relative", "angle"}, "rotation": {"angle"}}[self.dist]
        for key in set(spec) - {"path", "distribution"}:
            if key not in allowed:
                raise InputError(f"{where}.{key}: not a parameter of a {self.dist} dispersion "
                                 f"(expected {', '.join(sorted(allowed))})")
        self.relative = spec.get("relative", False)
        if not isinstance(self.relative, bool):
            raise InputError(f"{where}.relative: must be true or false")
        self.size = {"normal": "sigma", "uniform": "half_width", "inertia": "sigma",
                     "rotation": "angle"}[self.dist]
        for key in ("sigma", "half_width", "angle"):
            if key in allowed and (key == self.size or key in spec):
                v = spec.get(key, 0.0 if key == "angle" else None)
                if not isinstance(v, (int, float)) or isinstance(v, bool) or not np.isfinite(v) or v < 0:
                    raise InputError(f"{where}.{key}: must be a number >= 0")
                setattr(self, key, float(v))
        self.paths = _core.expand_path(nominal_json, self.path, where)
        self.nominal = []
        for p in self.paths:
            node = _get(nominal, p, where)  # InputError (a ValueError) when there is no such field
            try:
                self.nominal.append(np.asarray(node, float))
            except (TypeError, ValueError):  # control.type, control.states, ...
                raise InputError(f"{where}: '{p}': not a number, vector or matrix") from None
        self._flat = np.concatenate([v.ravel() for v in self.nominal])  # every path's entries, in order
        self._offsets = np.cumsum([0] + [v.size for v in self.nominal]).tolist()
        shapes = {"inertia": [(3, 3)], "rotation": [(3, 3), (3,)]}.get(self.dist)
        for p, v in zip(self.paths, self.nominal):
            if shapes is not None and v.shape not in shapes:
                raise InputError(f"{where}: '{p}': a {self.dist} dispersion needs a field of shape "
                                 f"{' or '.join(map(str, shapes))}, has {v.shape}")

    def draw(self, rng):
        """[(path, value)]: the dispersed values, drawn in path order."""
        if self.dist in ("normal", "uniform"):
            # Every path's entries in one call and one expression: NumPy's Generator fills an
            # array value by value, so these are the bits of one call per path.
            x = self._scaled(self._flat, self._variates(rng, self._flat.size), getattr(self, self.size))
            return [(p, x[a] if x0.ndim == 0 else x[a:b].reshape(x0.shape))
                    for p, x0, a, b in zip(self.paths, self.nominal, self._offsets, self._offsets[1:])]
        return [(p, self._one(rng, x0)) for p, x0 in zip(self.paths, self.nominal)]

    def _variates(self, rng, shape):
        return rng.standard_normal(shape) if self.dist != "uniform" else rng.uniform(-1.0, 1.0, shape)

    def _scaled(self, x0, z, size):
        return x0 * (1 + size * z) if self.relative else x0 + size * z

    def _random_rotation(self, rng, bound):
        axis = rng.standard_normal(3)
        axis /= np.linalg.norm(axis)  # uniform on the sphere
        return _axis_angle(axis, rng.uniform(0.0, bound))

    def _one(self, rng, x0):
        """An inertia or rotation dispersion's value for one path (draw handles the others)."""
        if self.dist == "inertia":
            # Symmetric by construction: principal moments dispersed, principal axes rotated.
            moments, axes = np.linalg.eigh(x0)
            r = self._random_rotation(rng, self.angle) @ axes
            m = self._scaled(moments, self._variates(rng, moments.shape), self.sigma)
            return 0.5 * ((r * m) @ r.T + ((r * m) @ r.T).T)
        delta = self._random_rotation(rng, self.angle)
        if x0.shape == (3,):  # an MRP: rotate the attitude, stay on the short set
            return dcm_to_mrp(delta @ mrp_to_dcm(x0))
        return delta @ x0


class Campaign:
    def __init__(self, doc, source="<campaign>", base_dir="."):
        if not isinstance(doc, dict):
            raise InputError(f"{source}: must be a JSON object")
        for key in doc:
            if key not in _KEYS:
                raise InputError(f"{source}: {key}: unknown member (expected {', '.join(sorted(_KEYS))})")
        self.doc, self.source = doc, source
        for key in ("scenario", "runs"):
            if key not in doc:
                raise InputError(f"{source}: {key}: required")
        scenario = doc["scenario"]
        if isinstance(scenario, str):
            path = os.path.join(base_dir, scenario)
            base = _core.System.load(path)
        elif isinstance(scenario, dict):
            base = _core.System.from_json(json.dumps(scenario), f"{source}: scenario")
        else:
            raise InputError(f"{source}: scenario: must be a file path or a scenario object")
        if "overrides" in doc:
            base = _core.with_overrides(base, json.dumps(doc["overrides"]), f"{source}: overrides")
        self.base_json = base.to_json()
        self.base = base
        self.runs = self._int("runs", 1)
        if self.runs > MAX_RUNS:
            raise InputError(f"{source}: runs: must be at most {MAX_RUNS}, is {self.runs}")
        self.seed = self._int("seed", 0, default=0)
        self.on_invalid = doc.get("on_invalid", "error")
        if self.on_invalid not in ("error", "redraw"):
            raise InputError(f"{source}: on_invalid: must be \"error\" or \"redraw\", is {self.on_invalid!r}")
        specs = doc.get("dispersions", [])
        if not isinstance(specs, list):
            raise InputError(f"{source}: dispersions: must be an array")
        nominal = json.loads(self.base_json)  # parsed once for every dispersion's nominal values
        self.dispersions = [Dispersion(s, k, self.base_json, nominal) for k, s in enumerate(specs)]
        retain = doc.get("retain", {})
        self.retain_every = retain.get("every", 0) if isinstance(retain, dict) else None
        if not isinstance(self.retain_every, int) or isinstance(self.retain_every, bool) or self.retain_every < 0:
            raise InputError(f"{source}: retain.every: must be an integer >= 0 (0: no histories)")
        self.batch_size = self._int("batch_size", 1) if "batch_size" in doc else \
            default_batch_size(base, self.runs, self.batch_outputs())
        self.allow_failures = doc.get("allow_failures", False)
        if not isinstance(self.allow_failures, bool):
            raise InputError(f"{source}: allow_failures: must be true or false")
        self.state_paths = _core.state_paths(base)
        self.metrics = parse_metrics(doc.get("metrics", {}), source, base, self.state_paths,
                                     coordinate_paths(self.state_paths))
        # Checked now, names included, not after hours of runs.
        plots = doc.get("plots", {})
        for key, names in (plots.items() if isinstance(plots, dict) else [("", None)]):
            if key not in ("envelopes", "histograms") or not isinstance(names, list) or \
               not all(isinstance(n, str) for n in names):
                raise InputError(f"{source}: plots{'.' + key if key else ''}: must be an object of "
                                 "envelopes and histograms, each an array of names")
        summaries = summary_names(self.parameter_names(), coordinate_paths(self.state_paths), list(self.metrics))
        for n in plots.get("histograms", []) if isinstance(plots, dict) else []:
            if n not in summaries:
                raise InputError(f"{source}: plots.histograms: '{n}' is not a summary (expected one of "
                                 f"{', '.join(summaries)})")
        for n in plots.get("envelopes", []) if isinstance(plots, dict) else []:
            if not self.retain_every:
                raise InputError(f"{source}: plots.envelopes: needs retained histories (set retain.every)")
            if n not in self.state_paths:
                raise InputError(f"{source}: plots.envelopes: '{n}' is not a state (expected one of "
                                 f"{', '.join(self.state_paths)})")
        # What one batch and the whole results take, before the first run.
        _core.check_batch_memory(base, self.batch_size, **self.batch_outputs())
        # results.nc is assembled in memory: every run's summaries and retained history.
        n_states = len(self.state_paths)
        per_run = 8 * (len(self.parameter_names()) + n_states + len(coordinate_paths(self.state_paths)) + 4)
        if self.metrics:
            per_run += 8 * (len(self.metrics) + len(pointing_indices(_core.output_count(base))))
        if self.retain_every:
            per_run += 8 * n_states * (_core.output_count(base) // self.retain_every + 1)
        total, limit = per_run * self.runs, _core.max_result_bytes()
        if total > limit:
            raise InputError(f"{source}: runs: the results would take {total / 2**30:.3g} GiB "
                             f"({self.runs} runs of {per_run} bytes), more than the limit of "
                             f"{limit / 2**30:.3g} GiB; run fewer runs (or retain less often), or "
                             "raise the limit with BACKSUB_MAX_RESULT_BYTES")
        identity = {k: v for k, v in doc.items() if k not in _PRESENTATION}
        if "metrics" in identity:  # a requirement judges the values, it does not change them
            identity["metrics"] = {n: {k: v for k, v in m.items() if k != "requirement"}
                                   for n, m in doc["metrics"].items()}
        self.digest = hashlib.sha256(json.dumps([self.base_json, identity], sort_keys=True).encode()).hexdigest()

    def parameter_names(self):
        """The dispersed values' names (flattened paths), in the order of the results."""
        return [n for p, v in self.draw(0).items() for n, _ in flatten(p, v)] if self.dispersions else []

    def batch_outputs(self):
        """What a batch keeps, as batch_rollout's and check_batch_memory's arguments: the summaries
        over the outputs always, every output's history only with retain.every."""
        return {"histories": bool(self.retain_every), "summaries": True}

    def metric_requests(self):
        """The batch rollout's `metrics` argument, in the order of self.metrics."""
        return [m.request for m in self.metrics.values()]

    def check_runs(self):
        """Checks every run's controller once before the first run when a controller field is
        dispersed: a drawn period that is not a whole number of steps (or any other invalid
        controller) is refused naming the run and the field, not hours into the campaign. Only the
        control section is read and checked (`_core.check_control_overrides`, with_overrides' own
        checks of it, no System built); the rest of a run's scenario is checked where its batch
        builds it."""
        if not self.checks_runs():
            return
        control = {p for p in self.draw(0) if _section(p, "dispersions") == "control"}
        for r in range(self.runs):
            self._first_valid(r, lambda values, where: _core.check_control_overrides(
                self.base, _overrides({p: v for p, v in values.items() if p in control}), where))

    def checks_runs(self):
        """Whether check_runs builds every run (a controller field is dispersed)."""
        return any(_section(d.path, d.where) == "control" for d in self.dispersions)

    def _int(self, key, lo, default=None):
        v = self.doc.get(key, default)
        if not isinstance(v, int) or isinstance(v, bool) or v < lo:
            raise InputError(f"{self.source}: {key}: must be an integer >= {lo}, is {v!r}")
        return v

    def _rng(self, run, attempt):
        # Keyed by (seed, run, attempt) alone: no stream is shared between runs.
        return np.random.default_rng(np.random.SeedSequence(self.seed, spawn_key=(run, attempt)))

    def draw(self, run, attempt=0):
        rng = self._rng(run, attempt)
        return {p: v for d in self.dispersions for p, v in d.draw(rng)}

    def system(self, run):
        """(System, drawn values) of a run: InputError naming the run and the field when invalid,
        or a redraw (attempt 1, 2, ...) when on_invalid is "redraw"."""
        return self._first_valid(run, lambda values, where: _core.with_overrides(self.base, _overrides(values), where))

    def _first_valid(self, run, build):
        """(build(values, "runs[<run>]"), values) for the run's first draw that build accepts
        (on_invalid "redraw"), or its InputError."""
        for attempt in range(_MAX_REDRAWS if self.on_invalid == "redraw" else 1):
            values = self.draw(run, attempt)
            try:
                return build(values, f"runs[{run}]"), values
            except InputError as e:
                if self.on_invalid == "error":
                    raise
                last = e
        raise InputError(f"{last} (still invalid after {_MAX_REDRAWS} draws)")


def _overrides(values):
    """Drawn values as with_overrides' JSON text of field paths."""
    return json.dumps({p: np.asarray(v).tolist() for p, v in values.items()})


def run(campaign, out, scheduler=None, workers=None, batch_size=None, progress=False):
    """Runs (or resumes) a campaign and returns its results as an xarray Dataset, as
    `python3 -m backsub campaign` does (the same files in `out`): `campaign` is a campaign file's
    path or its dict (relative scenario paths then resolve from the current folder). workers=0
    computes in this process without Dask; None starts a LocalCluster of every core."""
    from ._campaign_run import run_campaign
    c = load_campaign(campaign) if isinstance(campaign, (str, os.PathLike)) else Campaign(campaign, "<campaign>")
    return run_campaign(c, str(out), scheduler, workers, batch_size, progress=progress)


def report(campaign, out):
    """The requirements table (text) of a campaign's results folder, computing nothing: the
    complete pieces so far, judged by the campaign's current requirements."""
    from ._campaign_report import requirements_table
    from ._campaign_run import open_results, read_manifest, with_requirements
    c = load_campaign(campaign) if isinstance(campaign, (str, os.PathLike)) else Campaign(campaign, "<campaign>")
    if read_manifest(str(out))["campaign"] != c.digest:
        raise InputError(f"--out: {out} holds the results of another campaign")
    return requirements_table(with_requirements(open_results(str(out)), c), c.metrics)


def load_campaign(path):
    return Campaign(read_json(path), path, os.path.dirname(os.path.abspath(path)))


def read_json(path):
    """A JSON file read with the scenario loader's limits (size, NUL bytes, nesting depth,
    duplicate keys): InputError naming the file for anything else."""
    text = _core.check_json_file(path)
    try:
        return json.loads(text)
    except json.JSONDecodeError as e:  # what the loader reads as a non-finite number ("01e999")
        raise InputError(f"{path}: invalid JSON: {e}") from None


def default_batch_size(base, runs, outputs):
    """The batch size of a campaign file without batch_size: DEFAULT_BATCH, or runs / DEFAULT_TASKS
    rounded up when larger, at most MAX_DEFAULT_BATCH, and halved (not below DEFAULT_BATCH) while
    one batch keeping `outputs` (Campaign.batch_outputs) would exceed the memory limit
    (check_batch_memory). The results are the same bits whatever the batch size
    (docs/campaign-format.md, Reproducibility)."""
    b = min(MAX_DEFAULT_BATCH, max(DEFAULT_BATCH, -(-runs // DEFAULT_TASKS)))
    while b > DEFAULT_BATCH:
        try:
            _core.check_batch_memory(base, b, **outputs)
            return b
        except InputError:
            b = max(DEFAULT_BATCH, b // 2)
    return b


def coordinate_paths(state_paths):
    """The effector coordinates (configuration, not rates) among the state paths."""
    return [n for n in state_paths if not n.startswith("hub.") and not n.endswith("_dot")]


def summary_names(parameter_names, coordinates, metrics=()):
    """Every per-run summary a campaign reports, by name (the statistics table's rows)."""
    return ([f"parameters {p}" for p in parameter_names] + ["energy_drift", "momentum_drift"] +
            [f"max_abs_coordinate {q}" for q in coordinates] + list(metrics))


def flatten(path, value):
    """[(path, number)]: path, path[i], path[i][j] (C order), as the batch file's parameter names."""
    v = np.asarray(value, float)
    return list(zip(_core.entry_paths(path, list(v.shape)), v.ravel().tolist()))
