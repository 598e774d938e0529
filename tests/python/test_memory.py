"""Reference counts and memory stay flat over 10,000 calls of every entry point."""

import gc
import sys

import numpy as np

import backsub
from conftest import SCENARIOS

CALLS = 10_000


def rss_bytes():
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * 4096


def test_refcounts_and_memory_are_flat():
    sc = backsub.load([p for p in SCENARIOS if p.endswith("every_type.json")][0])
    x = sc.initial_state()
    calls = {
        "derivatives": lambda: sc.derivatives(x, method="backsub"),
        "derivatives_qr": lambda: sc.derivatives(x, method="householder-qr"),
        "mass_matrix": lambda: sc.mass_matrix(x),
        "diagnostics": lambda: sc.diagnostics(x),
        "simulate": lambda: sc.simulate(duration=0.01, dt=0.01).states,
    }
    for name, call in calls.items():
        for _ in range(200):  # warm up allocator pools and caches
            call()
        gc.collect()
        refs, objects, rss = sys.getrefcount(x), len(gc.get_objects()), rss_bytes()
        for _ in range(CALLS):
            call()
        gc.collect()
        assert sys.getrefcount(x) == refs, name
        assert len(gc.get_objects()) <= objects + 10, name
        # A leak of 100 bytes per call would be 1 MB.
        assert rss_bytes() - rss < 1_000_000, (name, rss_bytes() - rss)


def test_result_views_release_the_buffer_when_the_last_view_goes():
    sc = backsub.load([p for p in SCENARIOS if p.endswith("default.json")][0])
    for _ in range(50):
        sc.simulate(duration=1.0, output_every=1).states  # ~100 rows x 92 states
    gc.collect()
    rss = rss_bytes()
    for _ in range(500):
        r = sc.simulate(duration=1.0, output_every=1)
        view = r.states[::2]
        del r
        assert view.shape[0] == 51
        del view
    gc.collect()
    assert rss_bytes() - rss < 2_000_000
    assert np.isfinite(sc.initial_state()).all()
