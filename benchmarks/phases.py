"""How often a speed target is met on this shared machine, which runs in a fast and a slow phase
(docs/performance.md): each measurement taken again and again for some minutes, beside a probe of
Python's own work (0.13 us an iteration in the fast phase, 0.25-0.37 us in the slow one), and
summed up as percentiles, the share of samples within the target and the medians per phase.
Used by bench_nn.py and bench_table.py (--minutes)."""

from __future__ import annotations

import time

import numpy as np

from bench_contact_mechanics import best_time  # noqa: E402  (this folder is on sys.path)

#: [us] the probe's time an iteration that separates the phases
SLOW_PROBE = 0.18


def probe() -> float:
    """Python's own work [us an iteration]: a float conversion, a small array and a tuple join
    (best of 3 runs of 200)."""
    values = np.arange(200, dtype=float)

    def iterations():
        for i in range(200):
            float(values[i])
            np.empty(3)
            (1, 2) + (3,)

    return best_time(iterations, 3) / 200 * 1e6


def sample(measures: dict, minutes: float) -> None:
    """Take each of ``measures`` (name -> (function returning a time [us], target [us])) and the
    probe in turn until ``minutes`` have passed; print each one's 10th percentile, median and 90th
    percentile, the share of samples within its target, and its medians in either phase."""
    rows, end = [], time.time() + 60.0 * minutes
    while time.time() < end or not rows:
        rows.append([measure() for measure, _ in measures.values()] + [probe()])
    rows = np.array(rows)
    slow = rows[:, -1] >= SLOW_PROBE
    print(f"{len(rows)} samples in {minutes:g} min, {100 * slow.mean():.0f} % of them in the slow phase "
          f"(Python probe >= {SLOW_PROBE} us)")
    for column, (name, (_, target)) in enumerate(measures.items()):
        values = rows[:, column]
        phases = ", ".join(f"{label} {np.median(values[mask]):.3g}" for label, mask in (("fast", ~slow), ("slow", slow))
                           if mask.any())
        print(f"  {name}: {np.percentile(values, 10):.3g} / {np.median(values):.3g} / {np.percentile(values, 90):.3g} us "
              f"(10th percentile / median / 90th), within {target:g} us in {100 * np.mean(values <= target):.0f} % "
              f"of the samples; medians by phase: {phases}")
