"""Turns derivations into C++ source text: one joint CSE per function, rendered by Jinja2.

`generate()` is a pure function from models to {relative path: text}; only __main__ writes files.
"""
from __future__ import annotations

import importlib
import logging
import pkgutil
import time
from dataclasses import dataclass, field
from pathlib import Path

import jinja2
import sympy as sp

from generator import kane
from generator.constants import ConstantPool
from generator.model import MATRIX3, SCALAR, VECTOR3, Model
from generator.printer import ScalarPrinter

log = logging.getLogger("generator")
TEMPLATES = Path(__file__).resolve().parent.parent / "templates"
HEADER_DIR = "include/backsub/generated"
_CPP_TYPES = {SCALAR: "Scalar", VECTOR3: "Vec3<Scalar>", MATRIX3: "Mat3<Scalar>"}
_CPP_ZERO = {SCALAR: "Scalar(0)", VECTOR3: "Vec3<Scalar>::Zero()", MATRIX3: "Mat3<Scalar>::Zero()"}


def class_name(type_name: str) -> str:
    return "".join(part.capitalize() for part in type_name.split("_"))


@dataclass
class Argument:
    cpp_type: str
    name: str
    symbols: list

    def declaration(self, used: set) -> str:
        symbols = self.symbols() if callable(self.symbols) else self.symbols
        referenced = any(s in used for s in symbols)
        return f"{self.cpp_type} {self.name}" if referenced else f"{self.cpp_type} /*{self.name}*/"


@dataclass
class Function:
    name: str
    doc: str
    signature: str
    body: list = field(default_factory=list)
    ops: int = 0
    temporaries: int = 0


def load_models() -> list[Model]:
    """Every model module under generator/models, the hub first, then by (order, type name)."""
    import generator.models as package
    models = []
    for info in sorted(pkgutil.iter_modules(package.__path__), key=lambda i: i.name):
        module = importlib.import_module(f"generator.models.{info.name}")
        for model in built_models(module):
            model.check()
            model.source = f"generator/models/{info.name}.py"
            models.append(model)
    names = [m.type_name for m in models]
    twice = sorted({name for name in names if names.count(name) > 1})
    if twice:
        raise ValueError(f"type(s) declared by more than one model: {', '.join(twice)}")
    return sorted(models, key=lambda m: (not m.is_hub, m.order, m.type_name))


def built_models(module) -> list[Model]:
    """A model module's `build()`: one Model, or a list of them (a family such as chains of
    several lengths, one line each)."""
    built = module.build()
    return list(built) if isinstance(built, (list, tuple)) else [built]


def _symbol_names(model: Model) -> dict:
    names = {}
    for p in model.params:
        if p.shape == SCALAR:
            names[p.value] = f"p.{p.name}"
        elif p.shape == VECTOR3:
            for i in range(3):
                names[p.value[i]] = f"p.{p.name}({i})"
        else:
            for i in range(3):
                for j in range(3):
                    names.setdefault(p.value[i, j], f"p.{p.name}({i}, {j})")
    for i, c in enumerate(model.coordinates):
        names[c.q] = f"q({i})"
        names[c.u] = f"qDot({i})"
    for i in range(3):
        names[kane.OMEGA[i]] = f"omega_BN_B({i})"
        names[kane.V_B[i]] = f"v_BN_B({i})"
    return names


def _arguments(model: Model) -> dict:
    q = [c.q for c in model.coordinates]
    u = [c.u for c in model.coordinates]
    return {
        "p": Argument("const Params&", "p", [s for p in model.params for s in sp.Matrix([p.value])]),
        "q": Argument("const Coords&", "q", q),
        "qDot": Argument("const Coords&", "qDot", u),
        "v_BN_B": Argument("const Vec3<Scalar>&", "v_BN_B", list(kane.V_B)),
        "omega_BN_B": Argument("const Vec3<Scalar>&", "omega_BN_B", list(kane.OMEGA)),
    }


def _entries(name: str, matrix, symmetric: bool):
    """(C++ lvalue, expression, mirror lvalue or None) for each entry to compute. A scalar
    expression is a Scalar field; a matrix is an Eigen member indexed per entry."""
    if not isinstance(matrix, sp.MatrixBase):
        yield f"out->{name}", matrix, None
        return
    rows, cols = matrix.shape
    for i in range(rows):
        for j in range(cols):
            if symmetric and j < i:
                continue
            if cols == 1:
                lhs = f"out->{name}({i})"
            else:
                lhs = f"out->{name}({i}, {j})"
            mirror = f"out->{name}({j}, {i})" if symmetric and i != j else None
            yield lhs, matrix[i, j], mirror


def _emit(name, doc, outputs, symmetric, args, arg_order, printer, out_type, transposes=None,
          pool=None):
    """One function: joint CSE of every output, then assignments in declaration order.

    `symmetric` outputs are computed on and above the diagonal and mirrored; each entry of
    `transposes` ({"C": "B"}) is filled as the transpose of another output. With a constant
    `pool`, parameter-only subexpressions are taken from the precomputed constants."""
    started = time.perf_counter()
    entries = [e for out_name, matrix in outputs.items()
               for e in _entries(out_name, matrix, out_name in symmetric)]
    nonzero = [expr for _, expr, _ in entries if expr != 0]
    if pool is not None:
        nonzero = [pool.hoist(e) for e in nonzero]
        printer.name_constants(pool.symbols)
    replacements, reduced = sp.cse(nonzero, symbols=sp.numbered_symbols("tmp"), order="canonical")
    used = set().union(*(e.free_symbols for e in nonzero)) if nonzero else set()
    fn = Function(name, doc, ", ".join(
        [args[a].declaration(used) for a in arg_order] + [f"{out_type}* out"]))
    for sym, expr in replacements:
        fn.body.append(f"const Scalar {sym} = {printer.doprint(expr)};")
    reduced_iter = iter(reduced)
    mirrors = []
    for lhs, expr, mirror in entries:
        if expr != 0 and pool is not None:
            expr = pool.hoist(expr)
        value = printer.doprint(next(reduced_iter)) if expr != 0 else "Scalar(0)"
        fn.body.append(f"{lhs} = {value};")
        if mirror:
            mirrors.append(f"{mirror} = {lhs};")
    fn.body.extend(mirrors)
    for target, source in (transposes or {}).items():
        rows, cols = outputs[source].shape
        fn.body.extend(f"out->{target}({j}, {i}) = out->{source}({i}, {j});"
                       for i in range(rows) for j in range(cols))
    fn.ops = int(sum(sp.count_ops(e) for _, e in replacements) + sum(sp.count_ops(e) for e in reduced))
    fn.temporaries = len(replacements)
    log.info("  %-28s %-18s ops %5d  temporaries %4d  (%.2f s)", "", name, fn.ops,
             fn.temporaries, time.perf_counter() - started)
    return fn


def _render_model(env, model: Model, derivation: kane.Derivation) -> str:
    printer = ScalarPrinter(_symbol_names(model))
    args = _arguments(model)
    pool = ConstantPool({s for p in model.params for s in sp.Matrix([p.value])})
    args["k"] = Argument("const Constants&", "k", lambda: pool.symbols)
    hot = ["p", "k", "q", "qDot", "omega_BN_B"]
    n = len(model.coordinates)
    functions = [
        _emit("kaneTerms",
              "Kane's equations of this effector's bodies: M x = f with x = [rDDot_BN_B; "
              "omegaDot_BN_B; qDDot]; gravity excluded (it shifts rDDot uniformly).",
              derivation.kane_terms, {"M_hh", "M_qq"}, args, hot, printer,
              f"KaneTerms<Scalar, {n}>", pool=pool),
    ]
    reduced = kane.eliminate_scalar_coordinate(derivation.kane_terms)
    if reduced is not None:
        functions.append(_emit(
            "backSubstitution",
            "Kane terms with this effector's coordinate eliminated (a division by the scalar "
            "M_qq): qDDot = ab * [rDDot_BN_B; omegaDot_BN_B] + c, and the contributions to the "
            "hub's A, B, C, D, vecTrans, vecRot.",
            reduced, {"A", "D"}, args, hot, printer, f"BackSubTerms<Scalar, {n}>",
            transposes={"C": "B"}, pool=pool))
    functions.append(_emit(
        "firstMoment", "Mass and first moment about B: what the center of mass needs (gravity).",
        {"mass": derivation.mass_properties["mass"],
         "firstMoment_B": derivation.mass_properties["firstMoment_B"]},
        set(), args, ["p", "k", "q"], printer, "FirstMoment<Scalar>", pool=pool))
    functions.insert(0, _emit(
        "precompute", "Parameter-only subexpressions of the functions that take `k`.",
        {"c": pool.values()}, set(), args, ["p"], printer, "Constants"))
    functions += [
        _emit("massProperties", "Mass, first moment and inertia about B with their B-frame rates.",
              derivation.mass_properties, {"I_B", "IPrime_B"}, args, ["p", "q", "qDot"],
              printer, "MassProperties<Scalar>"),
        _emit("energyMomentum",
              "Kinetic and potential energy, linear momentum and angular momentum about B.",
              derivation.energy_momentum, set(), args, ["p", "q", "qDot", "v_BN_B", "omega_BN_B"],
              printer, "EnergyMomentum<Scalar>"),
    ]
    params = [{"name": p.name, "type": _CPP_TYPES[p.shape], "zero": _CPP_ZERO[p.shape],
               "rule": p.rule, "role": p.role, "doc": p.doc} for p in model.params]
    return env.get_template("effector.h.j2").render(
        model=model, class_name=class_name(model.type_name), num_coords=n, params=params,
        coordinates=model.coordinates, functions=functions, num_constants=len(pool.symbols),
        numeric_back_substitution=reduced is None)


def environment() -> jinja2.Environment:
    return jinja2.Environment(loader=jinja2.FileSystemLoader(str(TEMPLATES)),
                              undefined=jinja2.StrictUndefined, keep_trailing_newline=True,
                              trim_blocks=True, lstrip_blocks=True)


def generate(models: list[Model] | None = None) -> dict[str, str]:
    """Pure function: models -> {path relative to generated/: file text}."""
    models = load_models() if models is None else models
    env = environment()
    files = {}
    for model in models:
        started = time.perf_counter()
        derivation = kane.derive(model)
        log.info("%-28s derived in %.2f s", model.type_name, time.perf_counter() - started)
        files[f"{HEADER_DIR}/{model.type_name}.h"] = _render_model(env, model, derivation)
    hub = [m for m in models if m.is_hub]
    effectors = [m for m in models if not m.is_hub]
    if len(hub) != 1:
        raise ValueError(f"exactly one hub model is required, found {len(hub)}")
    files[f"{HEADER_DIR}/common.h"] = env.get_template("common.h.j2").render()
    files[f"{HEADER_DIR}/registry.h"] = env.get_template("registry.h.j2").render(
        hub=hub[0], effectors=effectors, class_name=class_name)
    return dict(sorted(files.items()))
