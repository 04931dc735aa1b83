"""The timing both Python benchmarks of bench/ use (python_overhead.py, groupnet_python.py)."""

import statistics
import time


def median_ms(step, repeats, warmup=3):
    """The median wall time of `repeats` calls of step() in ms, after `warmup` calls."""
    for _ in range(warmup):
        step()
    times = []
    for _ in range(repeats):
        start = time.perf_counter()
        step()
        times.append((time.perf_counter() - start) * 1e3)
    return statistics.median(times)
