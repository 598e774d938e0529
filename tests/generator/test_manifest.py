"""generated/manifest.json: the effector types as data (generator/manifest.py). It is the model
files' declarations (names, order, parameters, coordinates, rules, roles), every parameter and
coordinate has units by generator/model.py's convention, and a model without them, or with
contradicting ones, is refused before anything is derived."""
import json
from pathlib import Path

import pytest
import sympy as sp

from generator import codegen, manifest
from generator.model import (DAMPER, DIMENSIONLESS, INERTIA, NONNEGATIVE, POSITIVE, ROLES,
                             ROTATION, RULES, UNIT_VECTOR, UNITS, Model, stated_units)

ROOT = Path(__file__).resolve().parents[2]
COMMITTED = ROOT / "generated" / "manifest.json"


@pytest.fixture(scope="module")
def models():
    return codegen.load_models()


@pytest.fixture(scope="module")
def committed():
    return json.loads(COMMITTED.read_text())


def test_committed_manifest_is_what_the_model_files_render(models):
    assert COMMITTED.read_text() == manifest.render(models, codegen.HEADER_DIR, codegen.class_name), (
        "generated/manifest.json differs: regenerate with /usr/bin/python3 -m generator --out generated")


def test_manifest_lists_every_model_as_declared(models, committed):
    assert committed["format"] == manifest.FORMAT
    assert committed["hub"]["type_name"] == models[0][1].type_name and models[0][1].is_hub
    entries = [committed["hub"]] + committed["effectors"]
    assert [e["type_name"] for e in entries] == [m.type_name for _, m in models]  # registry order
    for entry, (source, model) in zip(entries, models):
        assert (entry["list_name"], entry["doc"], entry["order"], entry["source"]) == (
            model.list_name, model.doc, model.order, source)
        assert entry["class_name"] == codegen.class_name(model.type_name)
        assert (ROOT / "generated" / entry["header"]).is_file()
        assert [(p["name"], p["rule"], p["role"]) for p in entry["params"]] == [
            (p.name, p.rule, p.role) for p in model.params]
        assert [p["shape"] for p in entry["params"]] == [manifest.SHAPES[p.shape] for p in model.params]
        assert [c["name"] for c in entry["coordinates"]] == [c.name for c in model.coordinates]


def test_the_registry_header_lists_the_manifest_types_in_its_order(committed):
    registry = (ROOT / "generated" / codegen.HEADER_DIR / "registry.h").read_text()
    listed = registry.split("using EffectorTypes = EffectorTypeList<", 1)[1].split(">;", 1)[0]
    assert [c.strip() for c in listed.split(",")] == [e["class_name"] for e in committed["effectors"]]


def test_every_parameter_and_coordinate_of_every_model_has_units(models, committed):
    for _, model in models:
        assert model.missing_units() == [], model.type_name
    for entry in [committed["hub"]] + committed["effectors"]:
        for field in entry["params"] + entry["coordinates"]:
            assert field["units"] in UNITS, (entry["type_name"], field["name"])
            assert field["meaning"], (entry["type_name"], field["name"])


def test_units_of_the_hinged_rigid_body(committed):
    hinged = {e["type_name"]: e for e in committed["effectors"]}["hinged_rigid_body"]
    params = {p["name"]: p for p in hinged["params"]}
    assert (params["k"]["units"], params["k"]["meaning"]) == ("N m/rad", "torsional spring")
    assert (params["c"]["units"], params["c"]["role"]) == ("N m s/rad", DAMPER)
    assert params["I_Sc_S"]["units"] == "kg m^2"        # implied by the rule INERTIA
    assert params["dcm_HB"]["units"] == DIMENSIONLESS  # a rotation matrix
    assert hinged["coordinates"] == [{"name": "theta", "meaning": "rotation about h2 from the hinge frame",
                                      "units": "rad", "rate_units": "rad/s"}]


def test_vocabularies_are_model_py_and_common_h_renders_them(committed):
    assert committed["rules"] == [{"name": t.name, "label": t.label, "doc": t.doc} for t in RULES]
    assert committed["roles"] == [{"name": t.name, "label": t.label, "doc": t.doc} for t in ROLES]
    assert committed["units"] == list(UNITS)
    common = (ROOT / "generated" / codegen.HEADER_DIR / "common.h").read_text()
    for t in RULES:
        assert f"  {t.name}" in common and f"// {t.doc}\n" in common
    assert "enum class ParamRole { " + ", ".join(t.name for t in ROLES) + " };" in common


@pytest.mark.parametrize("doc,meaning,units", [
    ("panel mass, kg", "panel mass", "kg"),
    ("torsional spring, N m/rad", "torsional spring", "N m/rad"),
    ("gimbal mass (the wheel excluded), kg", "gimbal mass (the wheel excluded)", "kg"),
    ("wheel angle, rad (its rate is the wheel speed)", "wheel angle (its rate is the wheel speed)", "rad"),
    ("rotation, rad; singular at +-pi/2", "rotation; singular at +-pi/2", "rad"),
    ("inertia about the panel center of mass, S components", "inertia about the panel center of mass, S components", None),
    ("direction of motion, unit vector", "direction of motion, unit vector", None),
    ("hinge 1 point relative to B, m", "hinge 1 point relative to B", "m"),
    ("", "", None),
])
def test_stated_units(doc, meaning, units):
    assert stated_units(doc) == (meaning, units)


def test_a_field_without_units_is_refused_before_any_derivation(models):
    m = Model("test_bare", "test_bares", "A particle with an undocumented spring.")
    mass = m.scalar("mass", POSITIVE, "bead mass, kg")
    k = m.scalar("k", NONNEGATIVE, "spring stiffness")      # no units
    x = m.coordinate("x")                                   # none either
    m.particle("bead", mass, sp.Matrix([x.q, 0, 0]))
    m.add_potential(k * x.q**2 / 2)
    assert m.missing_units() == ["parameter k", "coordinate x"]
    with pytest.raises(ValueError, match=r"no units for test_bare \(tests/x\.py\): parameter k; "
                                         r"test_bare \(tests/x\.py\): coordinate x"):
        codegen.generate([models[0], ("tests/x.py", m)])


def test_units_given_another_way_or_contradicting_the_rule():
    m = Model("t", "ts", "test")
    m.scalar("q", units="rad")  # no doc: units= says them
    m.vector3("p_hat", UNIT_VECTOR, "an axis")
    m.matrix3("I", INERTIA, "an inertia, kg m^2")  # stated and implied agree
    assert [p.units for p in m.params] == ["rad", DIMENSIONLESS, "kg m^2"]
    assert m.coordinate("s", "an arc", units="m").units == "m"
    with pytest.raises(ValueError, match="contradict rule kInertia"):
        m.matrix3("J", INERTIA, "an inertia, m")
    with pytest.raises(ValueError, match="contradict rule kRotation"):
        m.matrix3("dcm", ROTATION, units="rad")
    with pytest.raises(ValueError, match="given twice"):
        m.scalar("mass", POSITIVE, "a mass, kg", units="kg")
    with pytest.raises(ValueError, match="not in generator.model.UNITS"):
        m.scalar("speed", doc="a speed", units="furlong/fortnight")
    with pytest.raises(ValueError, match="states units twice"):
        m.scalar("d", doc="a length, m; or a mass, kg")
    assert [p.name for p in m.params] == ["q", "p_hat", "I"]  # the refused ones were not added
