"""One module per effector type; each defines `build()`, returning a Model or a list of them (a
family, such as chains of several lengths). The hub is `rigid_hub`.

`declared()` is how both the generator and the oracle tests find them: it imports only model
files and generator.model, never the engine.
"""
from __future__ import annotations

import importlib
import pkgutil


def declared() -> list:
    """(source, model) for every model every file here builds, files in name order; source is
    the file's path relative to the repository."""
    out = []
    for info in sorted(pkgutil.iter_modules(__path__), key=lambda i: i.name):
        module = importlib.import_module(f"{__name__}.{info.name}")
        built = module.build()
        for model in (list(built) if isinstance(built, (list, tuple)) else [built]):
            out.append((f"generator/models/{info.name}.py", model))
    return out
