"""The cost of one `Simulation.step()` called from Python against the same step run in Rust.

    python python/benches/step_cost.py [--steps 2000] [--repeat 5]

"Rust" is `sim.step(n)`: one call from Python, then n steps in a Rust loop (the GIL released
once), so its per-step time is the native step of the same release build. "Python" is n
calls of `sim.step()`. Both run the P0 scenario (N = 10) and a 100-drone version of it
(a 10 x 10 grid, the ring-plus-chords topology of P0 extended to 100 drones). The overhead
is Python per step / Rust per step; the target is below 2 at N = 100.
"""

from __future__ import annotations

import argparse
import time

import numpy as np

import formation


def p0_with(n: int) -> formation.Scenario:
    """P0 with `n` drones on a grid (60 m apart), a directed ring and P0's four chords."""
    d = formation.Scenario.shipped("p0_collision_free_formation").to_dict()
    if n == len(d["agents"]):
        return formation.Scenario.from_dict(d)
    template = d["agents"][0]
    side = int(np.ceil(np.sqrt(n)))
    d["agents"] = [
        dict(template, mass=205.0 + 0.5 * i, position=[-60.0 * (i // side), 60.0 * (i % side), 1000.0 + (i % 3)])
        for i in range(n)
    ]
    ring = [{"from": i, "to": (i + 1) % n, "weight": 10.0} for i in range(n)]
    chords = [{"from": a, "to": b, "weight": 5.0} for a, b in ((0, 5), (3, 8), (7, 2), (9, 4))]
    d["network"]["topology"] = {"kind": "directed", "edges": ring + chords}
    return formation.Scenario.from_dict(d)


def long_enough(scenario: formation.Scenario, steps: int) -> float:
    """A duration [s] that holds `steps` control periods (stepping stops at the end)."""
    return max(scenario.duration, (steps + 1) * scenario.control_period)


def per_step(scenario: formation.Scenario, steps: int, repeat: int, python_loop: bool) -> float:
    """Best-of-`repeat` seconds per step, each on a fresh simulation after 50 warm-up steps."""
    best = float("inf")
    for _ in range(repeat):
        sim = formation.Simulation(scenario, duration=long_enough(scenario, steps + 50))
        sim.step(50)
        if python_loop:
            step = sim.step
            t0 = time.perf_counter()
            for _ in range(steps):
                step()
            dt = time.perf_counter() - t0
        else:
            t0 = time.perf_counter()
            sim.step(steps)
            dt = time.perf_counter() - t0
        best = min(best, dt / steps)
    return best


def per_step_commands(scenario: formation.Scenario, steps: int, repeat: int) -> float:
    """Best-of-`repeat` seconds per `step(commands=...)` with a fixed (N, 3) array."""
    best = float("inf")
    for _ in range(repeat):
        sim = formation.Simulation(scenario, duration=long_enough(scenario, steps + 1))
        sim.step()
        commands = sim.commands()
        t0 = time.perf_counter()
        for _ in range(steps):
            sim.step(commands=commands)
        best = min(best, (time.perf_counter() - t0) / steps)
    return best


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=2000)
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    print(f"{'N':>4} {'Rust step':>12} {'Python step':>12} {'overhead':>9} {'step(commands)':>15}")
    for n in (10, 100):
        scenario = p0_with(n)
        rust = per_step(scenario, args.steps, args.repeat, python_loop=False)
        python = per_step(scenario, args.steps, args.repeat, python_loop=True)
        driven = per_step_commands(scenario, args.steps, args.repeat)
        print(f"{n:>4} {rust * 1e6:>10.2f}us {python * 1e6:>10.2f}us {python / rust:>8.3f}x {driven * 1e6:>13.2f}us")


if __name__ == "__main__":
    main()
