"""A campaign's requirement metrics (docs/campaign-format.md, "Metrics and requirements"): the
`metrics` member checked when the file loads, the requests handed to the C++ batch rollout (which
computes every value at every integrator step), and requirements judged with a Clopper-Pearson
interval."""

from __future__ import annotations

import re

import numpy as np

from . import _core
from ._core import InputError
from ._types import coordinate_units

# kind -> (what it names: "input", "coordinate" or None, units; None: the subject's own units),
# as the C++ rollout declares them.
KINDS = _core.metric_kinds()
# Every variable and coordinate a campaign's results hold besides the metrics: a metric of one of
# these names would overwrite it.
RESERVED = {"run", "parameter", "state", "coordinate", "time", "parameters", "final_state",
            "max_abs_coordinate", "energy_drift", "momentum_drift", "failed_step", "status",
            "states", "pointing_error", "pointing_time"}
_NAME = re.compile(r"[A-Za-z][A-Za-z0-9_]*")
_NUMBER = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?"
_REQUIREMENT = re.compile(rf"\s*(<=|>=)\s*({_NUMBER})\s*")
# The pointing-error history kept for the envelope plot: at most this many output times.
MAX_POINTING_TIMES = 200


class Requirement:
    """`<= value` or `>= value`: a run passes when its metric has a value (a failed run has NaN)
    on the right side; a settling time of +inf (never settled) fails any `<=`."""

    def __init__(self, text, where):
        m = _REQUIREMENT.fullmatch(text) if isinstance(text, str) else None
        if m is None or not np.isfinite(float(m.group(2))):
            raise InputError(f"{where}: must be a string \"<= NUMBER\" or \">= NUMBER\", is {text!r}")
        self.op, self.value = m.group(1), float(m.group(2))
        self.text = f"{self.op} {m.group(2)}"

    def passes(self, values):
        v = np.asarray(values, float)
        with np.errstate(invalid="ignore"):
            ok = v <= self.value if self.op == "<=" else v >= self.value
        return ok & ~np.isnan(v)  # a failed run (NaN) never passes; +inf compares as a number

    def margin(self, values):
        """How far inside the requirement each value is (negative: violated; NaN: -inf, worst)."""
        v = np.asarray(values, float)
        m = self.value - v if self.op == "<=" else v - self.value
        return np.where(np.isnan(m), -np.inf, m)


class Metric:
    def __init__(self, name, spec, where, input_names, input_units, state_names, state_paths, coordinates):
        self.name, self.where = name, where
        if not isinstance(spec, dict):
            raise InputError(f"{where}: must be an object with a kind")
        for key in spec:
            if key not in ("kind", "input", "coordinate", "band_deg", "requirement"):
                raise InputError(f"{where}.{key}: unknown member (expected kind, input, coordinate, "
                                 "band_deg, requirement)")
        if "kind" not in spec:
            raise InputError(f"{where}.kind: required (one of {', '.join(KINDS)})")
        self.kind = spec["kind"]
        if self.kind not in KINDS:
            raise InputError(f"{where}.kind: must be one of {', '.join(KINDS)}, is {self.kind!r}")
        subject, self.units = KINDS[self.kind]
        for key in ("input", "coordinate"):
            if key in spec and key != subject:
                raise InputError(f"{where}.{key}: {self.kind} takes no {key}")
        self.request = {"kind": self.kind}
        if subject == "input":
            name_ = spec.get("input")
            if name_ not in input_names:
                raise InputError(f"{where}.input: {'required' if name_ is None else f'unknown input {name_!r}'} "
                                 f"(the model's inputs: {', '.join(input_names)})")
            self.request["input"] = name_
            self.units = self.units or input_units[input_names.index(name_)] or "1"
        elif subject == "coordinate":
            name_ = spec.get("coordinate")
            # A CSV-style state name or its scenario path, as the batch rollout takes.
            by_name = dict(zip(state_names, state_paths))
            path = by_name.get(name_, name_) if isinstance(name_, str) else None
            if path not in coordinates:
                raise InputError(f"{where}.coordinate: {'required' if name_ is None else f'{name_!r} is not an effector coordinate'} "
                                 f"(expected one of {', '.join(coordinates)})")
            self.request["coordinate"] = path
            self.units = coordinate_units(path)  # the model file's, through manifest.json
        if self.kind == "settling_time":
            band = spec.get("band_deg")
            if not isinstance(band, (int, float)) or isinstance(band, bool) or not np.isfinite(band) or band <= 0:
                raise InputError(f"{where}.band_deg: settling_time needs a band, a number > 0 (degrees), "
                                 f"is {band!r}")
            self.request["band_deg"] = float(band)
        elif "band_deg" in spec:
            raise InputError(f"{where}.band_deg: {self.kind} takes no band")
        self.requirement = Requirement(spec["requirement"], f"{where}.requirement") \
            if "requirement" in spec else None

    def attrs(self):
        return {"units": self.units, "kind": self.kind}


def parse_metrics(spec, source, system, state_paths, coordinates):
    """{name: Metric} in file order; InputError naming metrics.<name>.<field>."""
    if not isinstance(spec, dict):
        raise InputError(f"{source}: metrics: must be an object of named metrics")
    out = {}
    for name, m in spec.items():
        where = f"{source}: metrics.{name}"
        if not _NAME.fullmatch(name):
            raise InputError(f"{where}: a metric's name must be a letter then letters, digits or _ "
                             "(it names a variable of the results)")
        if name in RESERVED:
            raise InputError(f"{where}: the results already have a variable or coordinate of this "
                             f"name (reserved: {', '.join(sorted(RESERVED))})")
        out[name] = Metric(name, m, where, system.input_names, system.input_units, system.state_names, state_paths,
                           coordinates)
    return out


def pointing_indices(outputs):
    """The output indices of the kept pointing-error history: every s-th, s the smallest stride
    that keeps at most MAX_POINTING_TIMES of them (the same for every run: one simulation)."""
    stride = -(-outputs // MAX_POINTING_TIMES)
    return np.arange(0, outputs, max(stride, 1))


def clopper_pearson(k, n, confidence=0.95):
    """The exact (Clopper & Pearson 1934, Biometrika 26(4), 404-413) two-sided interval of a
    binomial proportion from k successes in n trials: the beta quantiles of its tail equations."""
    from scipy.stats import beta
    a = 1 - confidence
    lo = 0.0 if k == 0 else float(beta.ppf(a / 2, k, n - k + 1))
    hi = 1.0 if k == n else float(beta.ppf(1 - a / 2, k + 1, n - k))
    return lo, hi
