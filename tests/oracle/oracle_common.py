"""What both oracle tests share: running oracle_dump, comparing, and the diagnostics they check."""
import json
import subprocess

import numpy as np

TOL = 1e-12  # normwise relative agreement required everywhere

# (field of oracle_dump's "diagnostics", key of the SymPy reference)
DIAG_KEYS = [
    ("totalEnergy", "T"),
    ("angularMomentum_N", "H_N"),
    ("rotationalEnergy", "Trot"),
    ("rotationalAngularMomentum_N", "Hrot_N"),
    ("orbitalEnergy", "Torb"),
    ("orbitalAngularMomentum_N", "Horb_N"),
    ("mass", "mass"),
    ("r_CN_N", "r_CN_N"),
]


def rel_err(a, b):
    a, b = np.asarray(a, dtype=float), np.asarray(b, dtype=float)
    nb = np.linalg.norm(b)
    return float(np.linalg.norm(a - b) / nb) if nb > 0 else float(np.linalg.norm(a - b))


def to_np(m):
    return np.array(m.tolist(), dtype=float)


def block_report(a, b):
    """Largest entrywise differences, for failure messages."""
    a, b = np.atleast_2d(np.asarray(a, float)), np.atleast_2d(np.asarray(b, float))
    d = np.abs(a - b)
    idx = np.dstack(np.unravel_index(np.argsort(-d, axis=None)[:6], d.shape))[0]
    return "; ".join(f"[{i},{j}] ours={a[i, j]:.17g} kane={b[i, j]:.17g}" for i, j in idx)


def run_dump(exe, desc):
    proc = subprocess.run([exe], input=json.dumps(desc), capture_output=True, text=True,
                          timeout=60)
    assert proc.returncode == 0, f"oracle_dump failed ({proc.returncode}): {proc.stderr}"
    return json.loads(proc.stdout)
