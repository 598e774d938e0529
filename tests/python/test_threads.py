"""The GIL is released during integration, and Ctrl-C stops a long run cleanly."""

import os
import signal
import subprocess
import sys
import textwrap
import threading
import time

import backsub
from conftest import SCENARIOS

DEFAULT = [p for p in SCENARIOS if p.endswith("default.json")][0]


def test_two_simulations_on_two_threads_overlap_in_time():
    sc = backsub.load(DEFAULT)
    results = [None, None]
    barrier = threading.Barrier(2)

    def run(i):
        barrier.wait()
        results[i] = sc.simulate(duration=1000.0, output_every=500)  # ~0.16 s alone

    threads = [threading.Thread(target=run, args=(i,)) for i in range(2)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    (a0, a1), (b0, b1) = (r.wall_interval for r in results)
    # Both intervals are measured inside the GIL-free region: holding the GIL would serialize them.
    overlap = min(a1, b1) - max(a0, b0)
    assert overlap > 0.5 * min(a1 - a0, b1 - b0), (results[0].wall_interval, results[1].wall_interval)
    assert (results[0].states == results[1].states).all()


def test_the_main_thread_runs_python_while_a_simulation_runs():
    sc = backsub.load(DEFAULT)
    done = threading.Event()
    ticks_during = []

    def run():
        r = sc.simulate(duration=1500.0, output_every=5000)  # ~0.25 s alone: many 1 ms ticks, even under load
        ticks_during.append(r.wall_interval)
        done.set()

    worker = threading.Thread(target=run)
    worker.start()
    ticks = []
    while not done.is_set():
        ticks.append(time.monotonic())
        time.sleep(0.001)
    worker.join()
    start, end = ticks_during[0]
    inside = [t for t in ticks if start < t < end]
    assert len(inside) >= 10, (len(inside), end - start)


def test_a_builtin_controller_runs_without_the_gil():
    """While the main thread holds the GIL without a break (a sum over a range is one C loop),
    a closed loop with backsub.MrpPd runs to its end; the same loop with a Python callback waits
    for the GIL at its next sample, so it ends only after the sum (the check can fail). Found the
    signal check of every run taking the GIL off the main thread too."""
    sc = backsub.load(DEFAULT)
    law = backsub.MrpPd(50.0, 300.0, sigma_RN=(0.0, 0.0, 0.1))
    sampled = threading.Event()

    def callback(t, x):          # holds the GIL at every sample
        sampled.set()
        return sc.default_inputs()

    # The sum's end is not measured after it returns: the main thread can wait there for the GIL
    # that the callback loop then takes and gives at every sample, until that loop has ended (it
    # did under ctest -j2). The middle of the sum, from a tenth of it timed first, is surely
    # inside it: the one loop needs the GIL there and the other not.
    t0 = time.monotonic()
    sum(range(40_000_000))
    middle = 10 * (time.monotonic() - t0) / 2
    runs, held_from = {}, {}
    for name, controller in (("builtin", law), ("callback", callback)):
        started = threading.Event()

        def run():
            started.set()
            # ~0.25 s alone: it must outlast the wait below (a 0.05 s run once ended inside it, in CI)
            r = sc.simulate(duration=1500.0, output_every=10000, control_period=0.1, controller=controller)
            runs[name] = r.wall_interval

        worker = threading.Thread(target=run)
        worker.start()
        started.wait()
        if controller is callback:
            sampled.wait()       # the loop is at its first sample of 15000
        else:
            time.sleep(0.05)     # the worker is inside simulate, past its GIL release
        held_from[name] = time.monotonic()
        sum(range(400_000_000))  # seconds of one C loop with the GIL held
        worker.join()
    (b0, b1), (_, c1) = runs["builtin"], runs["callback"]
    # The built-in loop was running without the GIL when the sum took it, and ended inside the sum.
    assert b0 < held_from["builtin"] < b1 < held_from["builtin"] + middle, (runs, held_from, middle)
    assert c1 > held_from["callback"] + middle, (runs, held_from, middle)


def _interrupt(script):
    """Runs `script` until it prints "started", sends SIGINT half a second later; returns the exit
    code, the rest of its output and the seconds from the signal to its exit."""
    p = subprocess.Popen([sys.executable, "-c", script], stdout=subprocess.PIPE, text=True, env=os.environ)
    try:
        assert p.stdout.readline().strip() == "started"
        time.sleep(0.5)
        sent = time.monotonic()
        p.send_signal(signal.SIGINT)
        out, _ = p.communicate(timeout=30)
    finally:
        if p.poll() is None:
            p.kill()
            p.wait()
    return p.returncode, out, time.monotonic() - sent


def test_ctrl_c_interrupts_a_long_run_with_keyboard_interrupt():
    script = textwrap.dedent(f"""
        import sys, time, backsub
        sc = backsub.load({DEFAULT!r})
        print("started", flush=True)
        t0 = time.monotonic()
        try:
            sc.simulate(duration=1e6, output_every=10)   # hours of work
        except KeyboardInterrupt:
            print(f"interrupted after {{time.monotonic() - t0:.3f}} s", flush=True)
            sys.exit(0)
        sys.exit(3)
    """)
    returncode, out, seconds = _interrupt(script)
    assert returncode == 0, out
    assert out.startswith("interrupted after"), out
    assert seconds < 5


def test_ctrl_c_interrupts_a_batch_rollout_with_keyboard_interrupt():
    script = textwrap.dedent(f"""
        import json, sys, backsub
        from backsub import _core
        s = _core.with_overrides(_core.System.load({DEFAULT!r}), json.dumps({{"simulation.duration": 1e6}}), "t")
        print("started", flush=True)
        try:
            _core.batch_rollout([s, s], histories=False)   # hours of work
        except KeyboardInterrupt:
            print("interrupted", flush=True)
            sys.exit(0)
        sys.exit(3)
    """)
    returncode, out, _ = _interrupt(script)
    assert returncode == 0, out
    assert out == "interrupted\n", out


def test_ctrl_c_interrupts_a_run_that_outputs_rarely():
    # Outputs only at the start and the end: the signal is seen at the next step, not output.
    script = textwrap.dedent(f"""
        import sys, backsub
        sc = backsub.load({DEFAULT!r})
        print("started", flush=True)
        try:
            sc.simulate(duration=1e5, dt=0.01, output_every=10**9)   # a minute of work
        except KeyboardInterrupt:
            print("interrupted", flush=True)
            sys.exit(0)
        sys.exit(3)
    """)
    returncode, out, seconds = _interrupt(script)
    assert returncode == 0, out
    assert out == "interrupted\n", out
    assert seconds < 5
