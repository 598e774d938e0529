"""generated/manifest.json: the effector types as data, for what is not C++.

One JSON document, rendered from the model declarations alone (no derivation), so `--only TYPE`
writes it as a whole run does: the rule, role and unit vocabularies (generator/model.py), then the
hub and every effector type in generalized-speed order (registry.h's EffectorTypes), each with
its names, doc, order, the model file it comes from, its header, and its parameters (name, shape,
rule, role, meaning, units) and coordinates (name, meaning, units, rate_units) as declared. CMake
reads it (tests/oracle/CMakeLists.txt: the type list), and the Python package ships it beside
_core (backsub.effector_types() joins its meanings and units to the compiled registry).

Units follow generator/model.py's convention; a field without them is refused here, so no model
file reaches generated/ without them.
"""
from __future__ import annotations

import json

from generator.model import MATRIX3, ROLES, RULES, SCALAR, UNITS, VECTOR3, Model

PATH = "manifest.json"  # relative to generated/
FORMAT = 1
SHAPES = {SCALAR: [], VECTOR3: [3], MATRIX3: [3, 3]}  # as numpy (and backsub.effector_types()) give them


def _type(source: str, model: Model, header_dir: str, class_name: str) -> dict:
    return {
        "type_name": model.type_name,
        "list_name": model.list_name,
        "class_name": class_name,
        "doc": model.doc,
        "order": model.order,
        "source": source,
        "header": f"{header_dir}/{model.type_name}.h",
        "params": [{"name": p.name, "shape": SHAPES[p.shape], "rule": p.rule, "role": p.role,
                    "meaning": p.meaning, "units": p.units} for p in model.params],
        "coordinates": [{"name": c.name, "meaning": c.meaning, "units": c.units,
                         "rate_units": c.rate_units} for c in model.coordinates],
    }


def check_units(models: list[tuple[str, Model]]):
    """Raises naming every parameter and coordinate whose units nothing determines."""
    missing = [f"{m.type_name} ({source}): {what}" for source, m in models for what in m.missing_units()]
    if missing:
        raise ValueError("no units for " + "; ".join(missing) + ". End the doc string with "
                         "', <units>' (one of generator.model.UNITS) or pass units= "
                         "(docs/adding-an-effector.md)")


def manifest(models: list[tuple[str, Model]], header_dir: str, class_name) -> dict:
    """The manifest as a dict; `models` in the generator's order (the hub first)."""
    check_units(models)
    hub = [(s, m) for s, m in models if m.is_hub]
    if len(hub) != 1:
        raise ValueError(f"exactly one hub model is required, found {len(hub)}")
    return {
        "generated_by": "the backsub generator from generator/models/ "
                        "(/usr/bin/python3 -m generator --out generated); do not edit",
        "format": FORMAT,
        "rules": [{"name": t.name, "label": t.label, "doc": t.doc} for t in RULES],
        "roles": [{"name": t.name, "label": t.label, "doc": t.doc} for t in ROLES],
        "units": list(UNITS),
        "hub": _type(*hub[0], header_dir, class_name(hub[0][1].type_name)),
        "effectors": [_type(s, m, header_dir, class_name(m.type_name)) for s, m in models if not m.is_hub],
    }


def _flat(value) -> bool:
    return not isinstance(value, (dict, list)) or (
        isinstance(value, list) and all(not isinstance(v, (dict, list)) for v in value))


def _dump(value, pad: str = "") -> str:
    """JSON with one line per leaf object (a parameter, a coordinate, a rule) or flat list, and
    keys in declaration order: a field's change is a one-line diff."""
    if _flat(value) or (isinstance(value, dict) and all(_flat(v) for v in value.values())
                        and pad.count(" ") >= 4):
        return json.dumps(value, ensure_ascii=False)
    inner = pad + "  "
    if isinstance(value, dict):
        items = [f"{inner}{json.dumps(k)}: {_dump(v, inner)}" for k, v in value.items()]
        return "{\n" + ",\n".join(items) + "\n" + pad + "}"
    return "[\n" + ",\n".join(inner + _dump(v, inner) for v in value) + "\n" + pad + "]"


def render(models: list[tuple[str, Model]], header_dir: str, class_name) -> str:
    """The file's text (what json.load reads back as manifest())."""
    return _dump(manifest(models, header_dir, class_name)) + "\n"
