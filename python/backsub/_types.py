"""The registry with the model files' meanings and units.

_core knows what is compiled (every type's names, parameters with shape, rule and role, and
coordinates, read from the generated headers); manifest.json, which the generator emits from
generator/models/ beside those headers and the build copies next to _core, knows what each field
means and its units. effector_types() and hub_fields() join the two by name and refuse to guess
when they disagree (a package assembled from a stale build or a stale copy).
"""

from __future__ import annotations

import functools
import json
import os

from . import _core

MANIFEST = os.path.join(os.path.dirname(os.path.abspath(__file__)), "manifest.json")


@functools.lru_cache(maxsize=None)
def _manifest_text() -> str:
    try:
        with open(MANIFEST, encoding="utf-8") as f:
            return f.read()
    except OSError as e:
        raise RuntimeError(f"backsub: {MANIFEST}: {e.strerror}; the package is assembled by its CMake "
                           "build (python/CMakeLists.txt copies generated/manifest.json)") from None


def manifest() -> dict:
    """generated/manifest.json as shipped with the package (a fresh copy)."""
    return json.loads(_manifest_text())


def _disagree(what: str) -> RuntimeError:
    return RuntimeError(f"backsub: the compiled registry (_core) and {MANIFEST} disagree: {what}. "
                        "Rebuild the package (cmake --build <build> --target backsub_python_stub) "
                        "after regenerating generated/")


def _params(where: str, compiled: list, declared: list, labels: dict) -> list:
    names = [p["name"] for p in compiled]
    if names != [p["name"] for p in declared]:
        raise _disagree(f"{where} parameters are {names} compiled, "
                        f"{[p['name'] for p in declared]} in the manifest")
    out = []
    for c, d in zip(compiled, declared):
        seen = (tuple(c["shape"]), c["rule"], c["role"])
        said = (tuple(d["shape"]), labels["rules"][d["rule"]], labels["roles"][d["role"]])
        if seen != said:
            raise _disagree(f"{where} parameter {c['name']} is (shape, rule, role) {seen} compiled, "
                            f"{said} in the manifest")
        out.append({**c, "meaning": d["meaning"], "units": d["units"]})
    return out


def _labels(m: dict) -> dict:
    return {vocabulary: {t["name"]: t["label"] for t in m[vocabulary]} for vocabulary in ("rules", "roles")}


def effector_types() -> list[dict]:
    """Every registered effector type, in state order, as a dict:

    type_name           what Spacecraft.add() takes
    list_name           its list in a scenario file
    doc                 what it is (the model file's description)
    coordinates         its coordinate names; add() takes each one's initial value and rate
                        (theta, theta_dot)
    coordinate_fields   per coordinate: name, meaning, units, rate_units ("rad", "rad/s")
    params              per parameter, in the scenario file's order: name, shape (() scalar,
                        (3,), (3, 3)), rule (what the loader checks: "> 0", "rotation matrix",
                        ...), role ("damper", "actuator" or ""), meaning, units ("kg",
                        "N m/rad", "1" for dimensionless)

    Meanings and units are the model files' (generator/models/, docs/effector-types.md), through
    the manifest the generator emits; RuntimeError if it and the compiled module disagree."""
    m = manifest()
    labels = _labels(m)
    compiled, declared = _core.effector_types(), m["effectors"]
    if [t["type_name"] for t in compiled] != [t["type_name"] for t in declared]:
        raise _disagree(f"the types are {[t['type_name'] for t in compiled]} compiled, "
                        f"{[t['type_name'] for t in declared]} in the manifest")
    out = []
    for c, d in zip(compiled, declared):
        name = c["type_name"]
        if c["list_name"] != d["list_name"]:
            raise _disagree(f"{name}'s list is {c['list_name']} compiled, {d['list_name']} in the manifest")
        if list(c["coordinates"]) != [x["name"] for x in d["coordinates"]]:
            raise _disagree(f"{name}'s coordinates are {list(c['coordinates'])} compiled, "
                            f"{[x['name'] for x in d['coordinates']]} in the manifest")
        out.append({"type_name": name, "list_name": c["list_name"], "doc": d["doc"],
                    "coordinates": list(c["coordinates"]),
                    "coordinate_fields": [dict(x) for x in d["coordinates"]],
                    "params": _params(name, c["params"], d["params"], labels)})
    return out


def hub_fields() -> dict:
    """The scenario file's hub section: params (as in effector_types(), with meaning and units)
    and the names of the initial state vectors (r_BN_N, v_BN_N, sigma_BN, omega_BN_B)."""
    m = manifest()
    hub = _core.hub_fields()
    return {"params": _params("the hub's", hub["params"], m["hub"]["params"], _labels(m)),
            "states": list(hub["states"])}


def coordinate_units(path: str) -> str:
    """The declared units of the effector coordinate at a scenario path
    ("hinged_rigid_bodies[3].theta" -> "rad"); KeyError for a path that names none."""
    list_name, _, rest = path.partition("[")
    coordinate = rest.partition("].")[2]
    for t in effector_types():
        if t["list_name"] == list_name:
            for f in t["coordinate_fields"]:
                if f["name"] == coordinate:
                    return f["units"]
    raise KeyError(path)
