"""Viewer pages of campaign runs (docs/viewer.md): run I of a campaign, rebuilt from the campaign
file (the same draw as the campaign's, keyed by seed and run index) and its retained history in
RESULTS, through the page writer of `backsub view`."""

from __future__ import annotations

import os

import numpy as np

from . import _core


def view_campaign_run(campaign_path: str, results: str, index: int, out: str,
                      frames: int = 2000, magnify: float = 1.0) -> int:
    """Writes the page of run `index` of the campaign whose results are in `results`; returns its
    size in bytes. InputError (nothing written) for an index out of range, a run not completed,
    results of another campaign, or a campaign that kept no histories (retain.every = 0)."""
    from .campaign import load_campaign
    from ._campaign_run import open_results, read_manifest
    c = load_campaign(campaign_path)
    if isinstance(index, bool) or not isinstance(index, int) or not 0 <= index < c.runs:
        raise _core.InputError(f"--index: {index} is not a run of {campaign_path} "
                               f"(it has {c.runs} runs, 0 to {c.runs - 1})")
    try:
        manifest = read_manifest(results)
    except (OSError, _core.InputError) as e:
        raise _core.InputError(f"--campaign: {results} is not a campaign's results ({e})") from None
    if manifest.get("campaign") != c.digest:
        raise _core.InputError(f"--campaign: {results} holds the results of another campaign "
                               f"than {campaign_path}")
    if not any(index in p["runs"] for p in manifest.get("pieces", [])):
        raise _core.InputError(f"--index: run {index} of {campaign_path} has not completed in {results}")
    if not c.retain_every:
        raise _core.InputError(f"{campaign_path}: retain.every is 0: the campaign kept no state "
                               "histories to draw (set retain.every and run it again)")
    ds = open_results(results)
    states = np.ascontiguousarray(ds["states"].sel(run=index).values, dtype=float)
    t = [float(v) for v in ds["time"].values]
    system, _ = c.system(index)
    title = f"{os.path.basename(campaign_path)}, run {index}"
    return _core.view_run(system, t, states, out, title, frames, magnify)
