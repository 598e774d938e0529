"""Parameter tables of docs/effector-types.md, rendered from the model files.

The meaning, units, shape, loader rule and energy role of every parameter, and the meaning and
units of every coordinate, are declared once, in generator/models/*.py (`doc` strings, rules and
roles; units by generator/model.py's convention, as generated/manifest.json has them). This
module renders them as one Markdown table per effector type and writes each between markers in
docs/effector-types.md:

    <!-- BEGIN generated parameters: TYPE (python3 -m generator.docs) -->
    ...
    <!-- END generated parameters: TYPE -->

    /usr/bin/python3 -m generator.docs            # rewrite the tables in place
    /usr/bin/python3 -m generator.docs --check    # exit 1 if any table differs (what the test runs)

It reads only generator.model and the model files; it never runs the Kane engine and writes
nothing under generated/ (the generator's output is unchanged by it).
"""
from __future__ import annotations

import argparse
import re
import sys
from pathlib import Path

from generator.model import (ACTUATOR, ANY, DAMPER, INERTIA, MATRIX3, NONNEGATIVE, POSITIVE,
                             ROTATION, SCALAR, UNIT_VECTOR, VECTOR3)
from generator.models import declared

ROOT = Path(__file__).resolve().parents[1]
DOC = ROOT / "docs" / "effector-types.md"

SHAPES = {SCALAR: "scalar", VECTOR3: "3-vector", MATRIX3: "3x3"}
# The scenario loader's checks (ParamRule in common.h), as docs/scenario-format.md words them.
RULES = {ANY: "any", POSITIVE: "> 0", NONNEGATIVE: ">= 0", UNIT_VECTOR: "unit vector",
         ROTATION: "rotation", INERTIA: "inertia"}
ROLES = {DAMPER: "damper", ACTUATOR: "actuator"}

_BLOCK = re.compile(
    r"<!-- BEGIN generated parameters: (?P<type>[a-z0-9_]+) \(python3 -m generator\.docs\) -->\n"
    r"(?P<body>.*?)"
    r"<!-- END generated parameters: (?P=type) -->", re.S)


def _cell(text: str) -> str:
    return text.replace("|", "\\|")


def effector_models() -> dict:
    """type name -> Model, every effector type the model files build (the hub excluded)."""
    return {m.type_name: m for _, m in declared() if not m.is_hub}


def table(model) -> str:
    """The Markdown of one type: its parameters, then its coordinates."""
    lines = ["| field | shape | rule | role | units | meaning |", "| --- | --- | --- | --- | --- | --- |"]
    for p in model.params:
        rule = RULES[p.rule]
        lines.append(f"| `{p.name}` | {SHAPES[p.shape]} | {_cell(rule)} | {ROLES.get(p.role, '')} "
                     f"| {_cell(p.units or '?')} | {_cell(p.meaning)} |")
    lines += ["", "| coordinate | units | meaning |", "| --- | --- | --- |"]
    for c in model.coordinates:
        lines.append(f"| `{c.name}` | {_cell(c.units or '?')} | {_cell(c.meaning)} |")
    return "\n".join(lines) + "\n"


def render(text: str, models: dict) -> str:
    """text with every marked block replaced by its type's table; raises on a block naming no
    model, and on a model without a block."""
    seen = []

    def replace(match):
        name = match.group("type")
        if name not in models:
            raise ValueError(f"{DOC.name}: a parameter table names '{name}', which no model "
                             "file builds")
        seen.append(name)
        return (f"<!-- BEGIN generated parameters: {name} (python3 -m generator.docs) -->\n"
                f"\n{table(models[name])}\n"
                f"<!-- END generated parameters: {name} -->")

    out = _BLOCK.sub(replace, text)
    missing = sorted(set(models) - set(seen))
    if missing:
        raise ValueError(f"{DOC.name}: no parameter table for " + ", ".join(missing) +
                         " (add its markers to the type's section)")
    return out


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--check", action="store_true",
                        help="exit 1 if docs/effector-types.md's tables differ from the models")
    parser.add_argument("--doc", type=Path, default=DOC)
    args = parser.parse_args(argv)
    text = args.doc.read_text()
    try:
        new = render(text, effector_models())
    except ValueError as e:
        print(e, file=sys.stderr)
        return 1
    if args.check:
        if new != text:
            print(f"{args.doc}: parameter tables differ from generator/models/; run "
                  "/usr/bin/python3 -m generator.docs", file=sys.stderr)
            return 1
        return 0
    if new != text:
        args.doc.write_text(new)
        print(f"wrote {args.doc}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())
