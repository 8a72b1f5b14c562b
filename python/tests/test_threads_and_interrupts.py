"""One Simulation from several threads, and Ctrl-C during long native calls.

Each case runs in a subprocess with a timeout, so a deadlock or an uninterruptible call
fails the test instead of hanging the test run.
"""

import signal
import subprocess
import sys
import textwrap
import time

import pytest

from conftest import P0

#: a run far longer than any test waits for (3e7 control periods of P0), inside the memory budget `check` enforces
ENDLESS = 3e5

#: Ctrl-C must end a native call within this [s] (signals are checked every 50 ms)
INTERRUPT_WITHIN = 2.0

PRELUDE = f"""
import os, signal, sys, threading, time
import numpy as np
import formation
# the default Python handler, even where the parent started us with SIGINT ignored
signal.signal(signal.SIGINT, signal.default_int_handler)
P0 = formation.Scenario.shipped({P0!r})
"""


def python(script, timeout):
    """Runs `script` (after PRELUDE) in a fresh interpreter; fails the test on a timeout."""
    try:
        return subprocess.run(
            [sys.executable, "-c", PRELUDE + textwrap.dedent(script)],
            capture_output=True,
            text=True,
            timeout=timeout,
        )
    except subprocess.TimeoutExpired as e:
        pytest.fail(f"no answer within {timeout} s (deadlock?); output so far: {e.stdout!r} {e.stderr!r}")


def interrupt(script, ready, timeout=60.0, settle=0.3):
    """Starts `script`, waits for the line `ready` on its output, lets it run `settle` s
    more, sends SIGINT and returns (its output after the signal, seconds until it exited)."""
    proc = subprocess.Popen(
        [sys.executable, "-c", PRELUDE + textwrap.dedent(script)],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        deadline = time.monotonic() + timeout
        line = ""
        while line.strip() != ready:
            line = proc.stdout.readline()
            if not line or time.monotonic() > deadline:
                proc.kill()
                pytest.fail(f"never printed {ready!r}: {proc.stderr.read()!r}")
        time.sleep(settle)
        sent = time.monotonic()
        proc.send_signal(signal.SIGINT)
        try:
            out, err = proc.communicate(timeout=10 * INTERRUPT_WITHIN)
        except subprocess.TimeoutExpired:
            proc.kill()
            pytest.fail(f"still running {10 * INTERRUPT_WITHIN} s after SIGINT")
        took = time.monotonic() - sent
        assert proc.returncode == 0, err
        return out, took
    finally:
        if proc.poll() is None:
            proc.kill()


def test_two_threads_stepping_one_simulation_finish_and_the_interpreter_stays_responsive():
    r = python(
        """
        sim = formation.Simulation(P0, duration=20.0)
        def stepper():
            for _ in range(50):
                sim.step(10)
        def reader():
            for _ in range(300):
                sim.positions()
                sim.time
        threads = [threading.Thread(target=f) for f in (stepper, stepper, reader)]
        for t in threads:
            t.start()
        ticks, gap, last = 0, 0.0, time.monotonic()
        while any(t.is_alive() for t in threads):
            time.sleep(0.001)
            now = time.monotonic()
            ticks, gap, last = ticks + 1, max(gap, now - last), now
        serial = formation.Simulation(P0, duration=20.0)
        serial.step(1000)
        same = np.array_equal(sim.positions(), serial.positions())
        print(sim.steps_done, ticks, round(gap, 3), same)
        """,
        timeout=120,
    )
    assert r.returncode == 0, r.stderr
    steps, ticks, gap, same = r.stdout.split()
    assert int(steps) == 1000  # every call of both threads, none lost or doubled
    assert same == "True"  # serialised: the same state as 1000 periods in one thread
    assert int(ticks) > 0 and float(gap) < 1.0  # the main thread ran throughout


def test_ctrl_c_interrupts_a_long_step_and_leaves_the_simulation_usable(tmp_path):
    log = tmp_path / "run.mcap"
    out, took = interrupt(
        f"""
        sim = formation.Simulation(P0, duration={ENDLESS}, log={str(log)!r})
        print("ready", flush=True)
        try:
            sim.step(2**40)
            print("returned")
        except KeyboardInterrupt:
            done = sim.steps_done
            sim.step()
            assert sim.steps_done == done + 1
            summary = sim.summary()
            frames = len(formation.read_log({str(log)!r}).times)
            print("interrupted", done, summary["simulated_time"], frames)
        """,
        ready="ready",
    )
    assert took < INTERRUPT_WITHIN
    word, done, simulated, frames = out.split()
    assert word == "interrupted"
    assert 0 < int(done) < ENDLESS * 100
    assert float(simulated) > 0 and int(frames) > 0  # the log closed and reads back


def test_ctrl_c_interrupts_a_long_run_and_closes_its_log(tmp_path):
    log = tmp_path / "run.mcap"
    out, took = interrupt(
        f"""
        print("ready", flush=True)
        try:
            formation.run(P0, duration={ENDLESS}, record_every=1000, log={str(log)!r})
            print("returned")
        except KeyboardInterrupt:
            log = formation.read_log({str(log)!r})
            print("interrupted", len(log.times), log.times[-1] > 0)
        """,
        ready="ready",
        settle=0.8,
    )
    assert took < INTERRUPT_WITHIN
    word, frames, later = out.split()
    assert (word, later) == ("interrupted", "True")
    assert int(frames) > 0  # the log closed and reads back


def test_ctrl_c_interrupts_a_thread_waiting_for_a_busy_simulation():
    out, took = interrupt(
        f"""
        sim = formation.Simulation(P0, duration={ENDLESS})
        threading.Thread(target=lambda: sim.step(2**40), daemon=True).start()
        time.sleep(0.2)
        print("waiting", flush=True)
        try:
            sim.time
            print("returned")
        except KeyboardInterrupt:
            print("interrupted", flush=True)
        os._exit(0)  # the other thread is still stepping, in Rust
        """,
        ready="waiting",
    )
    assert took < INTERRUPT_WITHIN
    assert out.split() == ["interrupted"]
