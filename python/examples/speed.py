"""Environment steps per second from Python, and what one ``World.step``
call costs over the engine's own step (medians of 5 runs).

    python examples/speed.py [--quick]

Prints a markdown table: for 1, 64 and 1024 reference kites (N = 10, one
15.6 ms step per 64 Hz tick, 40 m apart), the engine's kite-steps per
second in ``World.step(n)``, and ``AngleHoldVector``'s batch steps and
kite-steps per second (each batch step: the actions in, one engine step,
the observations out as one array).
"""

from __future__ import annotations

import sys
import time

import numpy as np

import airtens
from airtens.envs import AngleHoldVector, SPACING


def median_rate(run, reps: int = 5) -> float:
    """Median over ``reps`` of ``run()``'s (count, seconds) as count / s."""
    rates = []
    for _ in range(reps):
        count, seconds = run()
        rates.append(count / seconds)
    return float(np.median(rates))


def world_of(n: int) -> airtens.World:
    w = airtens.World()
    for k in range(n):
        w.add_kite(airtens.Design.reference(), anchor=(0.0, 0.0, SPACING * k))
    w.step(5 * 64)
    return w


def timed(f) -> float:
    t = time.perf_counter()
    f()
    return time.perf_counter() - t


def call_overhead(steps: int = 2000) -> tuple[float, float]:
    """One kite: the engine's step (in one call of ``steps``) and one
    ``step(1)`` call, microseconds (medians of 5)."""
    w = world_of(1)
    engine = np.median([timed(lambda: w.step(steps)) / steps for _ in range(5)])
    single = np.median([timed(lambda: [w.step(1) for _ in range(steps)]) / steps for _ in range(5)])
    return engine * 1e6, single * 1e6


def main(quick: bool) -> None:
    steps = 20 if quick else 200
    print("| kites | engine kite-steps/s | vector env batch steps/s | vector env kite-steps/s |")
    print("|---|---|---|---|")
    for n in (1, 64, 1024):
        w = world_of(n)
        engine = median_rate(lambda: (n * steps, timed(lambda: w.step(steps))))
        env = AngleHoldVector(num_envs=n)
        env.reset(seed=0)
        zero = np.zeros((n, 1))
        batch = median_rate(lambda: (steps, timed(lambda: [env.step(zero) for _ in range(steps)])))
        print(f"| {n} | {engine:,.0f} | {batch:,.0f} | {batch * n:,.0f} |")
    engine, single = call_overhead(200 if quick else 2000)
    print()
    print(
        f"one kite: the engine's step {engine:.1f} us, one step(1) call {single:.1f} us: "
        f"{single - engine:.1f} us of overhead per call"
    )


if __name__ == "__main__":
    main("--quick" in sys.argv)
