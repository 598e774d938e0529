"""Spacecraft: a scenario (the file format's dict) and the validated C++ model built from it."""

from __future__ import annotations

import copy
import inspect
import json
import os
from typing import Any, Optional, Sequence, Union

import numpy as np

from . import _core
from ._core import InputError
from ._linear import LinearModel
from ._result import Result

# Annotation names, shared with the generated stub.
Array = np.ndarray
Vector3 = Union[Sequence[float], np.ndarray]


def _plain(value):
    """NumPy values as JSON: arrays as nested lists, scalars as Python numbers."""
    if isinstance(value, np.ndarray):
        return value.tolist()
    if isinstance(value, np.generic):
        return value.item()
    raise TypeError(f"{type(value).__name__} is not a number, vector or matrix")


def _types_by_name():
    return {t["type_name"]: t for t in _core.effector_types()}


_SETTING_TYPES = {"number": "Optional[float]", "integer": "Optional[int]", "string": "Optional[str]"}


def _simulation_keywords(func):
    """simulate()'s settings keywords, their types and documentation: the simulation section's
    fields as the C++ declares them (_core.simulation_fields()), so that they are spelt once."""
    fields = _core.simulation_fields()
    sig = inspect.signature(func)
    own = [p for p in sig.parameters.values() if p.kind is not p.VAR_KEYWORD]
    keywords = [inspect.Parameter(f["name"], inspect.Parameter.KEYWORD_ONLY, default=None,
                                  annotation=_SETTING_TYPES[f["shape"]]) for f in fields]
    func.__signature__ = sig.replace(parameters=own[:1] + keywords + own[1:])
    lines = [f"{f['name']}{' [' + f['units'] + ']' if f['units'] else ''}: {f['doc']}"
             + (f" ({f['rule']})" if f["rule"] and f["rule"] != "any finite value" else "") for f in fields]
    func.__doc__ = inspect.cleandoc(func.__doc__) + "\n\nSettings (the scenario file's simulation section):\n" + "\n".join(lines)
    return func


class Spacecraft:
    """A rigid hub with effectors, built in code or from a scenario.

    Spacecraft(**hub) takes the scenario file's hub fields (mass, r_BcB_B, I_Bc_B and the initial
    r_BN_N, v_BN_N, sigma_BN, omega_BN_B, which default to zero). Every change is validated at
    once: a bad value raises InputError naming the field and leaves the spacecraft unchanged.
    """

    # No other attribute: `sc.omega_BN_B = ...` would otherwise be accepted and change nothing.
    __slots__ = ("_system", "_scenario")

    def __init__(self, **hub):
        states = {name: [0.0, 0.0, 0.0] for name in _core.hub_fields()["states"]}
        self._set({"hub": {**states, **hub}})

    @classmethod
    def _from_system(cls, system):
        sc = cls.__new__(cls)
        sc._system = system
        sc._scenario = json.loads(system.to_json())
        return sc

    def _set(self, scenario):
        """Validates `scenario` through the C++ parser (the CLI's messages), then adopts it."""
        system = _core.System.from_json(json.dumps(scenario, default=_plain))
        self._system, self._scenario = system, scenario

    def __repr__(self) -> str:
        hub = self._scenario["hub"]
        lists = [f"{len(v)} {k}" for k, v in self._scenario.items() if isinstance(v, list) and v]
        return (f"<backsub.Spacecraft: hub {hub['mass']:g} kg" + "".join(f", {x}" for x in lists) +
                f"; {self.state_size} states>")

    def add(self, type_name: str, **params) -> int:
        """Adds an effector of a registered type (see effector_types()) and returns its index in
        its type's list. Parameters are the scenario file's names; the initial coordinates and
        rates (e.g. theta, theta_dot) default to zero."""
        types = _types_by_name()
        if type_name not in types:
            raise InputError(f"add: unknown effector type '{type_name}' "
                             f"(expected one of: {', '.join(sorted(types))})")
        t = types[type_name]
        entry = {c: 0.0 for name in t["coordinates"] for c in (name, name + "_dot")}
        entry.update(params)
        scenario = copy.deepcopy(self._scenario)
        scenario.setdefault(t["list_name"], []).append(entry)
        self._set(scenario)
        return len(scenario[t["list_name"]]) - 1

    def set_external(self, force_B: Vector3 = (0.0, 0.0, 0.0), torque_B: Vector3 = (0.0, 0.0, 0.0)) -> None:
        """Constant force through B and torque about B, B components (N, N m)."""
        self._set({**self._scenario, "external": {"force_B": force_B, "torque_B": torque_B}})

    def set_gravity(self, mu: float) -> None:
        """Point-mass gravity of parameter mu (m^3/s^2) at N; 0 turns it off."""
        self._set({**self._scenario, "gravity": {"mu": mu}})

    def set_simulation(self, **settings) -> None:
        """The scenario's simulation section: integrator, dt, duration, output_every, rel_tol, abs_tol."""
        merged = {**self._scenario.get("simulation", {}), **settings}
        self._set({**self._scenario, "simulation": merged})

    def to_dict(self) -> dict:
        """The scenario as the file format's dict (a copy)."""
        return copy.deepcopy(self._scenario)

    def to_json(self) -> str:
        """The scenario file's text; numbers round-trip exactly."""
        return self._system.to_json()

    @property
    def state_size(self) -> int:
        """Length of the state vector."""
        return self._system.state_size

    @property
    def state_names(self) -> list[str]:
        """A name for every state entry (the CLI's CSV column names)."""
        return self._system.state_names

    @property
    def layout(self) -> dict[str, slice]:
        """Named slices of the state vector: x[sc.layout["omega_BN_B"]], x[sc.layout["hinged_rigid_bodies_0_theta"]]."""
        return self._system.layout

    def initial_state(self) -> Array:
        """The scenario's initial state vector."""
        return self._system.initial_state()

    @property
    def input_names(self) -> list[str]:
        """A name for every input u: force_B[0..2], torque_B[0..2], then every actuator parameter."""
        return self._system.input_names

    def default_inputs(self) -> Array:
        """The scenario's own input values u0 (what derivatives() uses without u)."""
        return self._system.default_inputs()

    def derivatives(self, x: Optional[Array] = None, u: Optional[Array] = None,
                    method: str = "backsub") -> Array:
        """dx/dt at state x (default: the initial state) and inputs u (input_names order;
        default: the scenario's values) by `method` (see methods())."""
        return self._system.derivatives(self.initial_state() if x is None else x, u, method)

    def linearize(self, x: Optional[Array] = None) -> LinearModel:
        """The exact linear model xDot = A x + B u at state x (default: the initial state) with the
        scenario's loads and actuator values as the operating point, and its modes: the numbers of
        `backsub linearize`. The GIL is released while the eigen-decomposition runs."""
        return LinearModel(_core.linearize(self._system, x))

    def mass_matrix(self, x: Optional[Array] = None) -> tuple[Array, Array]:
        """(M, f) of the full system M a = f at state x, a = [rDDot_BN_B; omegaDot_BN_B; qDDot]."""
        return self._system.mass_matrix(self.initial_state() if x is None else x)

    def diagnostics(self, x: Optional[Array] = None) -> dict[str, Any]:
        """Energy, momenta, mass and center of mass of state x, as a dict (N components)."""
        return self._system.diagnostics(self.initial_state() if x is None else x)

    @_simulation_keywords
    def simulate(self, *, method: str = "backsub", x0: Optional[Array] = None, controller: Any = None,
                 control_period: Optional[float] = None, **settings: Any) -> Result:
        """Integrates from x0 (default: the initial state); the settings are the scenario file's
        simulation fields (below), and those left as None come from the scenario's simulation
        section. The GIL is released while it runs; Ctrl-C stops it at the next output and raises
        KeyboardInterrupt. Returns a Result.

        controller: a callable (t, x) -> u returning the whole input vector (input_names; the GIL
        is taken for each call only), a built-in backsub.LinearStateFeedback or backsub.MrpPd
        (run without the GIL), or None for the scenario's control section (open loop without
        one). It is sampled every control_period seconds and its inputs held in between."""
        unknown = sorted(set(settings) - {f["name"] for f in _core.simulation_fields()})
        if unknown:
            raise TypeError(f"simulate() got an unexpected keyword argument '{unknown[0]}'")
        history = self._system.simulate(settings, method, x0, controller, control_period)
        return Result(history, self.state_names, self._system)


def load(path: Union[str, os.PathLike]) -> Spacecraft:
    """A Spacecraft from a scenario file."""
    return Spacecraft._from_system(_core.System.load(str(path)))


def from_dict(scenario: dict) -> Spacecraft:
    """A Spacecraft from a scenario dict (the file format)."""
    sc = Spacecraft.__new__(Spacecraft)
    sc._set(copy.deepcopy(scenario))
    return sc

