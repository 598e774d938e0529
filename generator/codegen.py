"""Turns derivations into C++ source text: one joint CSE per function, rendered by Jinja2.

What is generated is declared in generator/spec.py; this module only computes each function's
body (temporaries and output entries as printed expressions) and hands specs and bodies to the
templates, which write every line of C++ around them. `generate()` is a pure function from
models to {relative path: text}; only __main__ writes files.
"""
from __future__ import annotations

import logging
import time
from dataclasses import dataclass
from pathlib import Path

import jinja2
import sympy as sp

from generator import kane, manifest, spec
from generator.constants import ConstantPool
from generator.model import ROLES, RULES, SCALAR, VECTOR3, Model
from generator.printer import MATH_FUNCTIONS, ScalarPrinter

log = logging.getLogger("generator")
TEMPLATES = Path(__file__).resolve().parent.parent / "templates"
HEADER_DIR = "include/backsub/generated"


def class_name(type_name: str) -> str:
    return "".join(part.capitalize() for part in type_name.split("_"))


@dataclass(frozen=True)
class Body:
    """A generated function's body, every expression printed. numeric: no symbolic body; the
    template calls the numeric reduction instead (backSubstitution of several coordinates)."""
    temporaries: tuple = ()  # (name, expression)
    assignments: tuple = ()  # (field, index, expression)
    copies: tuple = ()       # (field, index, source field, source index): mirrors and transposes
    sincos: tuple = ()       # (sine name, cosine name, angle): both from one sincos() call
    unused: frozenset = frozenset()  # inputs it does not read, rendered as comments
    ops: int = 0
    numeric: bool = False


def load_models() -> list[tuple[str, Model]]:
    """(source, model) of every model file, checked, the hub first, then by (order, type name)."""
    from generator.models import declared
    models = declared()
    for _, model in models:
        model.check()
    names = [m.type_name for _, m in models]
    twice = sorted({name for name in names if names.count(name) > 1})
    if twice:
        raise ValueError(f"type(s) declared by more than one model: {', '.join(twice)}")
    return sorted(models, key=lambda d: (not d[1].is_hub, d[1].order, d[1].type_name))


def _accessors(model: Model) -> dict:
    """symbol -> (C++ name, index) of every symbol an effector's functions receive."""
    names = {}
    for p in model.params:
        if p.shape == SCALAR:
            names[p.value] = (f"p.{p.name}", ())
        elif p.shape == VECTOR3:
            names.update({p.value[i]: (f"p.{p.name}", (i,)) for i in range(3)})
        else:
            for i in range(3):
                for j in range(3):
                    names.setdefault(p.value[i, j], (f"p.{p.name}", (i, j)))
    for i, c in enumerate(model.coordinates):
        names[c.q] = ("q", (i,))
        names[c.u] = ("qDot", (i,))
    names.update({kane.OMEGA[i]: ("omega_BN_B", (i,)) for i in range(3)})
    names.update({kane.V_B[i]: ("v_BN_B", (i,)) for i in range(3)})
    return names


def _carried(model: Model) -> dict:
    """Argument.carries -> the symbols that argument brings (constants are added per function)."""
    return {"params": {s for p in model.params for s in sp.Matrix([p.value])},
            "coordinates": {c.q for c in model.coordinates},
            "rates": {c.u for c in model.coordinates},
            "v_BN_B": set(kane.V_B), "omega_BN_B": set(kane.OMEGA)}


def _checked(fn: spec.Function, field: spec.Field, source: dict, sizes: dict):
    if field.name not in source:
        raise ValueError(f"{fn.name}: the derivation's {fn.source} has no {field.name} "
                         f"(it has {', '.join(source)}): rename one to match generator/spec.py")
    value = source[field.name]
    shape = value.shape if isinstance(value, sp.MatrixBase) else (1, 1)
    expected = field.shape.bind(sizes)
    if shape != (expected.rows, expected.cols):
        raise ValueError(f"{fn.name}: {field.name} is {shape[0]} x {shape[1]}, generator/spec.py "
                         f"declares {expected.rows} x {expected.cols}")
    return value


def _entries(field: spec.Field, value):
    """(index, expression, mirror index or None) of each entry to compute: () for a scalar,
    (i,) for a column, (i, j) otherwise; a symmetric field on and above its diagonal."""
    if not isinstance(value, sp.MatrixBase):
        yield (), value, None
        return
    rows, cols = value.shape
    for i in range(rows):
        for j in range(cols):
            if field.symmetric and j < i:
                continue
            mirror = (j, i) if field.symmetric and i != j else None
            yield ((i,) if cols == 1 else (i, j)), value[i, j], mirror


def _paired_trig(exprs: list) -> tuple[dict, list]:
    """Every angle whose sine and cosine both appear: ({sin(a): s, cos(a): c}, [(s, c, a)]), in
    a fixed order. One sincos() then computes both (SIMD batches share the argument reduction and
    the polynomials between the two: about 40 % of their cost)."""
    def angles(kind):
        return {n.args[0] for e in exprs for n in sp.preorder_traversal(e) if isinstance(n, kind)}
    both = sorted(angles(sp.sin) & angles(sp.cos), key=sp.default_sort_key)
    pairs = [(sp.Symbol(f"sin{i}"), sp.Symbol(f"cos{i}"), a) for i, a in enumerate(both)]
    mapping = {}
    for s, c, a in pairs:
        mapping.update({sp.sin(a): s, sp.cos(a): c})
    return mapping, pairs


def _emit(fn: spec.Function, source: dict, sizes: dict, accessors: dict, carried: dict,
          pool: ConstantPool) -> Body:
    """One function: joint CSE of every output entry, assignments in field order, then the
    mirrors of symmetric fields and the transposed fields."""
    started = time.perf_counter()
    fields = [f for f in fn.output.fields if not f.transpose_of]
    entries = [(f.name, index, expr, mirror) for f in fields
               for index, expr, mirror in _entries(f, _checked(fn, f, source, sizes))]
    nonzero = [expr for _, _, expr, _ in entries if expr != 0]
    names = dict(accessors)
    if fn.hoists:
        nonzero = [pool.hoist(e) for e in nonzero]
        names.update({s: ("k.c", (i,)) for i, s in enumerate(pool.symbols)})
    printer = ScalarPrinter(names)
    used = set().union(*(e.free_symbols for e in nonzero))
    trig, pairs = _paired_trig(nonzero)
    nonzero = [e.xreplace(trig) for e in nonzero]
    replacements, reduced = sp.cse(nonzero, symbols=sp.numbered_symbols("tmp"), order="canonical")
    carried = dict(carried, constants=set(pool.symbols))
    reduced_iter = iter(reduced)
    assignments = tuple((name, index, printer.doprint(next(reduced_iter) if expr != 0 else expr))
                        for name, index, expr, _ in entries)
    copies = [(name, mirror, name, index) for name, index, _, mirror in entries if mirror]
    for f in fn.output.fields:
        if f.transpose_of:
            rows, cols = source[f.transpose_of].shape
            copies += [(f.name, (j, i), f.transpose_of, (i, j))
                       for i in range(rows) for j in range(cols)]
    body = Body(
        sincos=tuple((str(s), str(c), printer.doprint(a)) for s, c, a in pairs),
        temporaries=tuple((str(sym), printer.doprint(expr)) for sym, expr in replacements),
        assignments=assignments, copies=tuple(copies),
        unused=frozenset(a for a in fn.inputs if not carried[spec.ARGUMENTS[a].carries] & used),
        ops=int(len(pairs) + sum(sp.count_ops(e) for _, e in replacements)
                + sum(sp.count_ops(e) for e in reduced)))
    log.info("  %-28s %-18s ops %5d  temporaries %4d  (%.2f s)", "", fn.name, body.ops,
             len(body.temporaries), time.perf_counter() - started)
    return body


def _stage(fn: spec.Function) -> int:
    return 1 if fn.output is spec.CONSTANTS else 0 if fn.hoists else 2


def _bodies(model: Model, derivation: kane.Derivation) -> tuple[dict, int]:
    """{function name: Body} and the number of constants. The functions that hoist go first, so
    that precompute (emitted next) computes every constant they took."""
    pool = ConstantPool({s for p in model.params for s in sp.Matrix([p.value])})
    reduced = kane.eliminate_scalar_coordinate(derivation.kane_terms)
    sources = {"kane_terms": derivation.kane_terms, "back_substitution": reduced,
               "mass_properties": derivation.mass_properties,
               "energy_momentum": derivation.energy_momentum,
               "body_poses": derivation.body_poses, "load_powers": derivation.load_powers}
    sizes = {spec.N: len(model.coordinates), spec.NB: len(model.bodies)}
    accessors, carried = _accessors(model), _carried(model)
    bodies = {}
    for fn in sorted(spec.FUNCTIONS, key=_stage):
        if fn.output is spec.CONSTANTS:
            sources["constants"] = {"c": pool.values()}
            sizes[spec.K] = len(pool.symbols)
        if sources[fn.source] is None:
            bodies[fn.name] = Body(numeric=True)
        else:
            bodies[fn.name] = _emit(fn, sources[fn.source], sizes, accessors, carried, pool)
    return bodies, len(pool.symbols)


def environment() -> jinja2.Environment:
    env = jinja2.Environment(loader=jinja2.FileSystemLoader(str(TEMPLATES)),
                             undefined=jinja2.StrictUndefined, keep_trailing_newline=True,
                             trim_blocks=True, lstrip_blocks=True)
    env.globals.update(spec=spec, class_name=class_name)
    return env


def generate(models: list[tuple[str, Model]] | None = None, only: set[str] | None = None) -> dict[str, str]:
    """Pure function: (source, model) pairs -> {path relative to generated/: file text}. With
    `only` (type names), just those types' headers besides the shared ones (common.h, registry.h,
    manifest.json, which need every model's declaration but no derivation): one new or edited type
    regenerates in seconds, the same text as a whole run. A field without units is refused before
    anything is derived (generator/manifest.py)."""
    models = load_models() if models is None else models
    if only is not None:
        unknown = sorted(set(only) - {m.type_name for _, m in models})
        if unknown:
            raise ValueError(f"no model declares the type(s) {', '.join(unknown)}")
    env = environment()
    files = {manifest.PATH: manifest.render(models, HEADER_DIR, class_name)}
    for source, model in models:
        if only is not None and model.type_name not in only:
            continue
        started = time.perf_counter()
        derivation = kane.derive(model)
        log.info("%-28s derived in %.2f s", model.type_name, time.perf_counter() - started)
        bodies, num_constants = _bodies(model, derivation)
        files[f"{HEADER_DIR}/{model.type_name}.h"] = env.get_template("effector.h.j2").render(
            model=model, source=source, bodies=bodies,
            sprung=[c.q in sp.sympify(model.potential).free_symbols for c in model.coordinates],
            sizes={spec.N: len(model.coordinates), spec.K: num_constants,
                   spec.NB: len(model.bodies)})
    hub = [m for _, m in models if m.is_hub]
    if len(hub) != 1:
        raise ValueError(f"exactly one hub model is required, found {len(hub)}")
    files[f"{HEADER_DIR}/common.h"] = env.get_template("common.h.j2").render(
        math_functions=MATH_FUNCTIONS, rules=RULES, roles=ROLES)
    files[f"{HEADER_DIR}/registry.h"] = env.get_template("registry.h.j2").render(
        hub=hub[0], effectors=[m for _, m in models if not m.is_hub])
    return dict(sorted(files.items()))
